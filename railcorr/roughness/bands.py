"""The 1/3-octave wavelength bands: one band system for all of railcorr.

The EN 15610 / IEC 61260 base-10 bands -- exact centres 10^(n/10) m, edges
at 10^(+-1/20) of the centre -- with their nominal labels (31.5 mm for the
exact 31.62 mm), the EN 15610 record-length rule (a record of length L
resolves lambda <= L/4) and the Nyquist rule for a sample spacing.

References
----------
EN 15610:2019 (band definition, L/4 record-length rule); IEC 61260-1;
docs/model.md section 9.
"""

from __future__ import annotations

import math
from typing import Iterable

import numpy as np
import pandas as pd

from railcorr import checks

# EN 15610 / IEC 61260 base-10 band system: centres 10^(n/10) m, edges at
# centre * 10^(-+1/20) (docs/model.md section 9).  A base-2 system, edges at
# centre * 2^(-+1/6), differs from it by 0.04 %.
_HALF_BAND = 10.0 ** (1.0 / 20.0)
# Preferred numbers (R10 series) for the nominal labels.
_R10 = (1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0)
# EN 15610: a record of length L resolves wavelengths lambda <= L / 4.
_RECORD_WAVELENGTHS = 4.0


def _band_number(wavelength_m: float) -> int:
    """Index n of the band whose exact centre 10^(n/10) m is nearest."""
    return int(round(10.0 * math.log10(wavelength_m)))


def _centre(n: np.ndarray | int) -> np.ndarray:
    """Exact centre wavelength of band n, m (the one formula for centres)."""
    return 10.0 ** (np.asarray(n, dtype=float) / 10.0)


def _nominal_mm(n: np.ndarray) -> np.ndarray:
    """Nominal label in mm of band n (preferred numbers)."""
    k = np.asarray(n) + 30                       # centre in mm = 10^(k/10)
    mantissa = np.asarray(_R10)[np.mod(k, 10)]
    return np.round(mantissa * 10.0 ** np.floor_divide(k, 10), 6)


def _check_positive(name: str, value: float) -> float:
    return float(checks.number(name, value, 0.0, lo_open=True, unit="m"))


def bands(lambda_min_m: float = 0.010,
          lambda_max_m: float = 0.100) -> pd.DataFrame:
    """The 1/3-octave wavelength bands, longest first.

    Parameters
    ----------
    lambda_min_m : float, m
        Shortest band; snapped to the nearest band centre (0.0315 and
        0.03162 both mean the 31.5 mm band).
    lambda_max_m : float, m
        Longest band, snapped the same way.

    Returns
    -------
    pandas.DataFrame
        One row per band, longest wavelength first, with columns

        - ``n`` : int, band number, exact centre = 10^(n/10) m;
        - ``nominal_mm`` : float, the nominal label (100, 80, 63, 50, 40,
          31.5, 25, 20, 16, 12.5, 10, 8, 6.3, 5 ... mm);
        - ``centre_m`` : float, m, the exact centre 10^(n/10) (31.62 mm for
          the nominal 31.5 mm band);
        - ``lower_m``, ``upper_m`` : float, m, the band edges
          centre * 10^(-1/20) and centre * 10^(+1/20).

    Raises
    ------
    ValueError
        If a limit is not positive or ``lambda_min_m > lambda_max_m``.

    References
    ----------
    EN 15610:2019 (and IEC 61260-1 base-10 system): exact centres
    10^(n/10), edges at 10^(+-1/20); docs/model.md section 9.
    """
    lo = _check_positive("lambda_min_m", lambda_min_m)
    hi = _check_positive("lambda_max_m", lambda_max_m)
    n_lo, n_hi = _band_number(lo), _band_number(hi)
    if n_lo > n_hi:
        raise ValueError(f"lambda_min_m = {lambda_min_m!r} m is longer than "
                         f"lambda_max_m = {lambda_max_m!r} m")
    return _band_table(np.arange(n_hi, n_lo - 1, -1))


def _band_table(n: np.ndarray) -> pd.DataFrame:
    """Rows of :func:`bands` for the band numbers ``n``, in that order."""
    n = np.asarray(n, dtype=int)
    centre = _centre(n)
    return pd.DataFrame({"n": n, "nominal_mm": _nominal_mm(n),
                         "centre_m": centre,
                         "lower_m": centre / _HALF_BAND,
                         "upper_m": centre * _HALF_BAND})


def band_centre(wavelength_m: float) -> float:
    """Exact centre of the band nearest to ``wavelength_m``, m.

    ``spectrum.loc[band_centre(0.0315)]`` picks the 31.5 mm band (0.031623 m).
    """
    return float(_centre(_band_number(_check_positive("wavelength_m",
                                                      wavelength_m))))


def nominal_mm(wavelength_m: Iterable[float]) -> np.ndarray:
    """Nominal band labels in mm of exact band-centre wavelengths.

    Parameters
    ----------
    wavelength_m : array_like of float, m
        Band centres, e.g. a spectrum's index.

    Returns
    -------
    numpy.ndarray of float
        The nominal labels (31.5 for 0.03162 m).
    """
    w = np.asarray(list(wavelength_m), dtype=float)
    if w.size == 0:
        return np.zeros(0)
    n = np.array([_band_number(v) for v in w])
    return _nominal_mm(n)


def nearest_band(wavelength_m: Iterable[float], mm: float) -> int:
    """Position of the band whose nominal label is nearest ``mm``.

    Parameters
    ----------
    wavelength_m : array_like of float, m
        Band centres, e.g. a spectrum's index.
    mm : float, mm
        A nominal label, e.g. 31.5.
    """
    return int(np.argmin(np.abs(nominal_mm(wavelength_m) - mm)))


def min_record_length(lambda_max_m: float) -> float:
    """Shortest record that resolves the band of ``lambda_max_m``, m.

    The EN 15610 rule "a record of length L resolves lambda <= L/4" applied
    to the band's *upper edge* (its longest wavelength): L >= 4 * upper
    edge.  At that length a 1/3-octave band is 4 * 10^(1/20) * 0.2306 = 1.03
    periodogram bins wide, so it always contains at least one bin.

    Parameters
    ----------
    lambda_max_m : float, m
        The longest band (snapped to a band centre).

    Returns
    -------
    float, m

    References
    ----------
    EN 15610:2019 (docs/reference_data.md: "a record resolves lambda <= L/4").
    """
    upper = bands(lambda_max_m, lambda_max_m)["upper_m"].iloc[0]
    return _RECORD_WAVELENGTHS * float(upper)


def longest_resolvable_band(length_m: float) -> float:
    """Exact centre of the longest band a record of ``length_m`` resolves, m.

    The inverse of :func:`min_record_length` (upper band edge <= L/4).
    """
    length = _check_positive("length_m", length_m)
    upper_max = length / _RECORD_WAVELENGTHS
    # largest n with 10^(n/10) * 10^(1/20) <= upper_max
    n = math.floor(10.0 * math.log10(upper_max) - 0.5 + 1e-9)
    return float(_centre(n))


def _check_nyquist(table: pd.DataFrame, dx: float, what: str) -> None:
    """Refuse a spacing coarser than half the shortest band's lower edge."""
    i = int(np.argmin(table["lower_m"].to_numpy()))
    shortest = float(table["lower_m"].iloc[i])
    if shortest < 2.0 * dx * (1.0 - 1e-9):
        raise ValueError(
            f"{what} = {dx * 1e3:.4g} mm is too coarse for the "
            f"{table['nominal_mm'].iloc[i]:g} mm band: its lower edge "
            f"{shortest * 1e3:.4g} mm needs a spacing <= "
            f"{shortest / 2 * 1e3:.4g} mm (Nyquist); raise lambda_min_m or "
            "sample finer")
