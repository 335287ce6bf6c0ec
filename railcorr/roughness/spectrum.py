"""Band spectra of rail roughness: their format, checks and constructors.

A spectrum is a :class:`pandas.Series` named ``"level_db"`` (dB re 1 um),
indexed by the *exact* band-centre wavelength in m (index name
``"wavelength_m"``), longest wavelength first as in the EN 15610 and
ISO 3095 tables; the nominal labels (..., 31.5, 25, 20, ... mm) are for
display only (:func:`railcorr.roughness.nominal_mm`).
:func:`check_spectrum` checks that format; :func:`initial_spectrum` is the
initial spectrum of a smooth rail, Eq. (4), :func:`spectrum_from_table` any
other band table; :func:`sine_level_db` and :func:`peak_to_peak_from_band`
convert levels; :func:`average_spectra` is the energy average of spectra.

References
----------
Paper, section 5, Eqs. (1) and (4), and section 7, step 5 (the average of
spectra).  EN 15610:2019 (level re 1 um, band definition).  docs/model.md
sections 4 and 9.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import pandas as pd

from railcorr import checks
from railcorr.roughness.bands import (
    _band_number, _band_table, _centre, _nominal_mm, bands)

#: Reference roughness of the level, m (1 um; paper Eq. 1, EN 15610).
R_REF = 1e-6

# Accepted distance of a table wavelength from a band's nominal label or
# exact centre (relative); neighbouring bands are 26 % apart.
_SNAP_TOLERANCE = 0.01


def _spectrum(centres: np.ndarray, levels: np.ndarray) -> pd.Series:
    """A spectrum Series in the house format."""
    return pd.Series(np.asarray(levels, dtype=float),
                     index=pd.Index(np.asarray(centres, dtype=float),
                                    name="wavelength_m"),
                     name="level_db")


#: Wavelengths a spectrum may hold, m: 1 mm to 1 m (an index in mm, 10 to
#: 100 "m", is refused with a hint).
WAVELENGTH_RANGE_M = (1e-3, 1.0)
#: Levels a roughness spectrum may hold, dB re 1 um (a band of 1 nm to
#: 1 mm rms; the paper's spectra lie within -20 ... +20 dB).
LEVEL_RANGE_DB = (-60.0, 60.0)


def check_spectrum(spectrum: pd.Series, name: str = "spectrum",
                   empty_bands: bool = False,
                   level_range=LEVEL_RANGE_DB) -> pd.DataFrame:
    """Validate a spectrum; return its rows of :func:`bands` with ``level_db``.

    The index must hold exact band centres in m within
    :data:`WAVELENGTH_RANGE_M`; the levels must be finite dB re 1 um within
    ``level_range`` (default :data:`LEVEL_RANGE_DB`, the range of a
    roughness; ``None``: any finite level, e.g. a wear spectrum).
    ``empty_bands=True`` accepts -inf levels (a band without power, as
    :func:`band_levels` reports it).

    Parameters
    ----------
    spectrum : pandas.Series
        Band levels, dB re 1 um, indexed by exact band centres, m.
    name : str
        The parameter's name in error messages.
    empty_bands : bool
        Accept -inf levels.
    level_range : (float, float) or None, dB re 1 um
        Allowed levels; ``None``: any finite level.

    Returns
    -------
    pandas.DataFrame
        The spectrum's rows of :func:`bands`, in its order, with a column
        ``level_db``.

    Raises
    ------
    TypeError
        If ``spectrum`` is not a Series of numbers.
    ValueError
        On an empty spectrum, a wavelength that is not an exact band centre
        or outside :data:`WAVELENGTH_RANGE_M`, a band given twice, or a
        level that is not finite or outside ``level_range``.
    """
    if not isinstance(spectrum, pd.Series):
        raise checks.InputTypeError(
            f"{name} must be a pandas Series of band levels (dB re 1 um) "
            f"indexed by wavelength in m, got {type(spectrum).__name__}")
    if len(spectrum) == 0:
        raise ValueError(f"{name} is empty: it has no band levels")
    try:
        levels = np.asarray(spectrum.to_numpy(), dtype=float)
        wl = np.asarray(spectrum.index, dtype=float)
    except (TypeError, ValueError):
        raise checks.InputTypeError(
            f"{name} must hold numbers: levels in dB re 1 um indexed by "
            "wavelength in m") from None
    if not np.all(np.isfinite(wl) & (wl > 0)):
        raise ValueError(f"{name} index must hold positive wavelengths in m")
    lo, hi = WAVELENGTH_RANGE_M
    out = (wl < lo * (1 - 1e-9)) | (wl > hi * (1 + 1e-9))
    if out.any():
        bad = float(wl[out][0])
        hint = (" -- it looks like millimetres: index the spectrum by "
                "wavelength in m" if bad > hi and np.all(wl >= 1.0) else "")
        raise ValueError(
            f"{name} index {bad:.6g} m is outside the allowed wavelength "
            f"range [{lo * 1e3:g} mm, {hi:g} m]{hint}")
    ok = np.isfinite(levels) | (empty_bands & (levels == -np.inf))
    if not np.all(ok):
        bad = spectrum.index[~ok][0]
        raise ValueError(f"{name} has a non-finite level "
                         f"{float(levels[~ok][0])!r} dB at wavelength "
                         f"{float(bad):.5g} m")
    if level_range is not None:
        lo_db, hi_db = level_range
        out = np.isfinite(levels) & ((levels < lo_db) | (levels > hi_db))
        if out.any():
            i = int(np.flatnonzero(out)[0])
            raise ValueError(
                f"{name} level {float(levels[i]):g} dB re 1 um at wavelength "
                f"{float(wl[i]):.5g} m is outside the allowed range "
                f"[{lo_db:g}, {hi_db:g}] dB re 1 um (levels in dB re 1 um, "
                "not um or m)")
    n = np.array([_band_number(v) for v in wl])
    centre = _centre(n)
    off = np.abs(wl / centre - 1.0) > 1e-9
    if off.any():
        raise ValueError(
            f"{name} index {wl[off][0]:.6g} m is not an exact 1/3-octave band "
            f"centre (nearest {centre[off][0]:.6g} m); build spectra with "
            "railcorr.roughness functions or spectrum_from_table")
    if len(set(n)) != len(n):
        raise ValueError(f"{name} lists a band twice")
    table = _band_table(n)
    table["level_db"] = levels
    return table


def initial_spectrum(lambda_min_m: float = 0.010, lambda_max_m: float = 0.100,
                     *, level_at_10mm_db: float = -11.0,
                     slope_db_per_decade: float = 22.1) -> pd.Series:
    """The initial roughness spectrum of a new or recently ground rail.

    L_i = 22.1 log10(lambda_i / 0.01 m) - 11.0 dB re 1 um, evaluated at the
    *exact* band centre lambda_i = 10^(n/10) m (0 dB at 31.62 mm; the
    nominal 31.5 mm would give 0.01 dB less -- the choice is immaterial to
    the paper's precision but must be one: exact centres everywhere).

    Parameters
    ----------
    lambda_min_m, lambda_max_m : float, m
        Band range (the paper: 10-100 mm), see :func:`bands`.
    level_at_10mm_db : float, dB re 1 um
        Level of the line at 10 mm (paper: -11.0).
    slope_db_per_decade : float, dB per decade of wavelength
        Slope of the line (paper: 22.1, i.e. 2.2 dB per band).

    Returns
    -------
    pandas.Series
        Spectrum, see the module conventions.

    References
    ----------
    Paper, Eq. (4) (after measurements on a smooth rail, its Ref. [4]).
    """
    table = bands(lambda_min_m, lambda_max_m)
    centre = table["centre_m"].to_numpy()
    level = slope_db_per_decade * np.log10(centre / 0.01) + level_at_10mm_db
    return _spectrum(centre, level)


def spectrum_from_table(wavelength_mm: Sequence[float],
                        level_db: Sequence[float]) -> pd.Series:
    """A spectrum from a table of band wavelengths (mm) and levels (dB).

    Each wavelength is snapped to the standard band whose nominal label or
    exact centre lies within 1 % of it (31.5 and 31.62 both give the exact
    centre 0.031623 m).

    Parameters
    ----------
    wavelength_mm : sequence of float, mm
        Band wavelengths, nominal or exact, in any order.
    level_db : sequence of float, dB re 1 um
        The band levels, same length.

    Returns
    -------
    pandas.Series
        Spectrum, longest wavelength first.

    Raises
    ------
    ValueError
        On an empty table, different lengths, non-numeric or non-finite
        values, a wavelength that is not a standard band, or a band given
        twice.
    """
    try:
        wl = np.asarray(wavelength_mm, dtype=float).ravel()
        lv = np.asarray(level_db, dtype=float).ravel()
    except (TypeError, ValueError) as exc:
        raise ValueError(f"wavelength_mm and level_db must be numbers: "
                         f"{exc}") from None
    if wl.size == 0:
        raise ValueError("the spectrum table is empty: no wavelengths given")
    if wl.size != lv.size:
        raise ValueError(f"wavelength_mm has {wl.size} values but level_db "
                         f"has {lv.size}")
    for i, (w, v) in enumerate(zip(wl, lv)):
        if not (math.isfinite(w) and w > 0):
            raise ValueError(f"wavelength_mm[{i}] = {float(w)} is not a "
                             "positive finite number")
        lo_mm, hi_mm = (1e3 * v_ for v_ in WAVELENGTH_RANGE_M)
        if not lo_mm * (1 - _SNAP_TOLERANCE) <= w <= hi_mm * (
                1 + _SNAP_TOLERANCE):
            hint = " (given in m? the table is in mm)" if w < lo_mm else ""
            raise ValueError(f"wavelength_mm[{i}] = {float(w):g} mm is "
                             f"outside the allowed range [{lo_mm:g}, "
                             f"{hi_mm:g}] mm{hint}")
        if not math.isfinite(v):
            raise ValueError(f"level_db[{i}] = {float(v)} (at {w:g} mm) is "
                             "not finite")
    n = np.array([_band_number(w * 1e-3) for w in wl])
    centre_mm = _centre(n) * 1e3
    nominal = _nominal_mm(n)
    for i, w in enumerate(wl):
        if min(abs(w / centre_mm[i] - 1), abs(w / nominal[i] - 1)) \
                > _SNAP_TOLERANCE:
            raise ValueError(
                f"wavelength_mm[{i}] = {w:g} mm is not a standard 1/3-octave "
                f"band (nearest: {nominal[i]:g} mm, exact "
                f"{centre_mm[i]:.4g} mm)")
    values, counts = np.unique(n, return_counts=True)
    if (counts > 1).any():
        dup = _nominal_mm(values[counts > 1][0])
        raise ValueError(f"wavelength_mm gives the {dup:g} mm band twice")
    order = np.argsort(-n)
    return _spectrum(_centre(n[order]), lv[order])


def sine_level_db(amplitude_m: float | np.ndarray) -> float | np.ndarray:
    """Band level of a sine of amplitude A, 20 log10(A/sqrt(2)/1 um), dB."""
    return 20.0 * np.log10(np.asarray(amplitude_m) / math.sqrt(2.0) / R_REF)


def peak_to_peak_from_band(level_db: float | np.ndarray) -> float | np.ndarray:
    """Peak-to-peak depth of a band as if it were one sinusoid, m.

    2 sqrt(2) times the band rms 10^(L/20) um: the ratio of a sinusoid's
    peak-to-peak to its rms.  A random profile's peak-to-peak over a record
    is larger; this is the convention of docs/model.md section 9, stated as such
    wherever it is used.

    Parameters
    ----------
    level_db : float or array_like, dB re 1 um
        Band level, e.g. of the dominant band.

    Returns
    -------
    float or numpy.ndarray, m
    """
    return 2.0 * math.sqrt(2.0) * R_REF * 10.0 ** (np.asarray(level_db) / 20.0)


def average_spectra(spectra: Sequence[pd.Series]) -> pd.Series:
    """Energy average of spectra: 10 log10(mean of 10^(L/10)).

    Parameters
    ----------
    spectra : sequence of pandas.Series
        Spectra on the same bands (e.g. the paper's 7 realisations).

    Returns
    -------
    pandas.Series
        Spectrum.

    References
    ----------
    Paper, section 7, step 5 ("the average of spectra"); section 3 (the
    field's spectral average of 10 lines).
    """
    spectra = list(spectra)
    if not spectra:
        raise ValueError("spectra is empty: nothing to average")
    first = spectra[0]
    check_spectrum(first, "spectra[0]", empty_bands=True, level_range=None)
    for i, s in enumerate(spectra[1:], start=1):
        if not isinstance(s, pd.Series) or not s.index.equals(first.index):
            raise ValueError(f"spectra[{i}] is not on the same bands as "
                             "spectra[0]")
    energy = np.mean([10.0 ** (s.to_numpy(dtype=float) / 10.0)
                      for s in spectra], axis=0)
    with np.errstate(divide="ignore"):
        return _spectrum(first.index.to_numpy(), 10.0 * np.log10(energy))


