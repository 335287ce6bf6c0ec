"""Characteristic frequencies of the track (paper Sect. 4).

The resonances and antiresonances of the FE model read from its receptance
magnitude above the centre sleeper and at the midspan (:func:`resonances`,
in the windows :data:`RESONANCE_WINDOWS`), and the closed-form natural
frequency of a simply supported span (:func:`pinned_pinned_frequency`), the
estimate the FE model's pinned-pinned peak is checked against.

References
----------
.. [1] Paper Sect. 4 (first resonance ~70 Hz, second ~1000 Hz,
   pinned-pinned 990 Hz, low receptance near the sleepers ~1200 Hz).
.. [2] S.P. Timoshenko, D.H. Young, W. Weaver, *Vibration Problems in
   Engineering*, 4th ed., Wiley, 1974, Ch. 5, "effect of rotatory inertia
   and shearing deformation" (frequency equation of the simply supported
   Timoshenko beam).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from railcorr import checks
from railcorr.params import Rail, Track
from railcorr.track.model import TrackModel, build

#: Search windows for :func:`resonances`: key -> (position, extremum, Hz band).
#: Chosen from the receptance of the Table 1 track and its variants in
#: notebook 01 (including 122 kg sleepers and distributed pads).
RESONANCE_WINDOWS = {
    "first_resonance_hz": ("sleeper", "max", (20.0, 300.0)),
    "sleeper_antiresonance_hz": ("sleeper", "min", (200.0, 800.0)),
    "pad_resonance_hz": ("sleeper", "max", (600.0, 1500.0)),
    "pinned_pinned_hz": ("midspan", "max", (700.0, 1500.0)),
    "sleeper_min_pp_hz": ("sleeper", "min", (900.0, 1600.0)),
}

_RES_DOC = {
    "first_resonance_hz": "first resonance (max |alpha| above the sleeper)",
    "sleeper_antiresonance_hz": "sleeper antiresonance (min above sleeper)",
    "pad_resonance_hz": "pad resonance (max above the sleeper)",
    "pinned_pinned_hz": "pinned-pinned peak (max at midspan)",
    "sleeper_min_pp_hz": "receptance minimum above the sleeper near p-p",
}


@dataclass(frozen=True)
class Resonances:
    """Characteristic frequencies read from the receptance magnitude, Hz.

    ``nan`` means that the extremum of ``|alpha|`` in the search window lies
    on the window's edge (no interior peak or trough there).  See
    :data:`RESONANCE_WINDOWS` for the windows.
    """

    first_resonance_hz: float
    sleeper_antiresonance_hz: float
    pad_resonance_hz: float
    pinned_pinned_hz: float
    sleeper_min_pp_hz: float

    def as_series(self):
        """The frequencies as a pandas Series indexed by paper-target keys."""
        import pandas as pd

        return pd.Series(dataclasses.asdict(self), name="model_hz")

    @staticmethod
    def descriptions() -> dict:
        """One-line description of each key."""
        return dict(_RES_DOC)


def resonances(track: Track, f_min_hz: float = 10.0, f_max_hz: float = 2000.0,
               step_hz: float = 1.0, windows: dict | None = None
               ) -> Resonances:
    """Characteristic frequencies of a track from its receptance magnitude.

    ``|alpha|`` above the centre sleeper and at the midspan is computed on a
    grid of ``step_hz``; in each window the grid extremum is refined on a
    zoom grid (+-2 steps, 81 points: the point-pad pinned-pinned peak at
    midspan is only ~0.3 Hz wide), a second zoom and a parabolic vertex, to
    well below 1 mHz.  Default windows
    (:data:`RESONANCE_WINDOWS`):

    * ``first_resonance_hz``: max above the sleeper in 20-300 Hz (rail and
      sleepers in phase on the ballast);
    * ``sleeper_antiresonance_hz``: min above the sleeper in 200-800 Hz (the
      sleeper vibrating between pad and ballast, near
      ``sqrt((k_pad + k_ballast) / m_sleeper) / 2 pi``);
    * ``pad_resonance_hz``: max above the sleeper in 600-1500 Hz (rail and
      sleeper out of phase on the pad), searched only above the sleeper
      antiresonance when that was found (so that wide windows, for soft
      or stiff pads, do not catch the tail of the first resonance);
    * ``pinned_pinned_hz``: max at the midspan in 700-1500 Hz;
    * ``sleeper_min_pp_hz``: min above the sleeper in 900-1600 Hz.

    Parameters
    ----------
    track : railcorr.params.Track
    f_min_hz, f_max_hz : float, Hz
        Grid limits (must cover the windows).
    step_hz : float, Hz
        Grid step before refinement.
    windows : dict, optional
        Replacement windows, same layout as :data:`RESONANCE_WINDOWS`
        (missing keys take the defaults).

    Returns
    -------
    Resonances

    References
    ----------
    Paper Sect. 4 (first resonance ~70 Hz, second ~1000 Hz, pinned-pinned
    990 Hz, low receptance near the sleepers ~1200 Hz); docs/model.md Sect. 1.
    """
    f_min_hz, f_max_hz, step_hz = (
        checks.number(name, value, 0.0, lo_open=True, unit="Hz")
        for name, value in (("f_min_hz", f_min_hz), ("f_max_hz", f_max_hz),
                            ("step_hz", step_hz)))
    if f_max_hz <= f_min_hz + 4 * step_hz:
        raise ValueError(
            f"f_max_hz = {f_max_hz!r} Hz must exceed f_min_hz = {f_min_hz!r} "
            f"Hz by more than 4 steps of {step_hz!r} Hz")
    win = dict(RESONANCE_WINDOWS)
    if windows:
        unknown = set(windows) - set(win)
        if unknown:
            raise ValueError(f"windows has unknown keys {sorted(unknown)}; "
                             f"allowed: {sorted(win)}")
        win.update(windows)
    model = build(track)
    xs = {"sleeper": model.centre_sleeper_x, "midspan": model.midspan_x}
    f = np.arange(f_min_hz, f_max_hz + 0.5 * step_hz, step_hz)
    H = model.frf(f, [xs["sleeper"], xs["midspan"]],
                  [xs["sleeper"], xs["midspan"]])
    mag = {"sleeper": np.abs(H[:, 0, 0]), "midspan": np.abs(H[:, 1, 1])}
    out = {}
    for key, (pos, kind, (lo, hi)) in win.items():
        if pos not in xs or kind not in ("max", "min"):
            raise ValueError(f"windows[{key!r}] = {win[key]!r}: position must "
                             "be 'sleeper' or 'midspan', extremum 'max' or "
                             "'min'")
        if key == "pad_resonance_hz" and np.isfinite(
                out.get("sleeper_antiresonance_hz", math.nan)):
            # the pad resonance lies above the sleeper antiresonance; below
            # it the tail of the first resonance may be higher still
            lo = max(lo, out["sleeper_antiresonance_hz"])
        sel = np.flatnonzero((f >= lo) & (f <= hi))
        if sel.size < 5:
            raise ValueError(
                f"window {key} = ({lo:g}, {hi:g}) Hz holds fewer than 5 "
                f"points of the grid [{f_min_hz:g}, {f_max_hz:g}] Hz, step "
                f"{step_hz:g} Hz")
        sign = -1.0 if kind == "max" else 1.0
        i = sel[np.argmin(sign * mag[pos][sel])]
        if i in (sel[0], sel[-1]):
            out[key] = math.nan
            continue
        out[key] = _refine(model, xs[pos], sign, f[max(i - 2, 0)],
                           f[min(i + 2, f.size - 1)])
    return Resonances(**out)


def _refine(model: TrackModel, x: float, sign: float, lo: float, hi: float
            ) -> float:
    """Extremum of ``sign * |alpha(x)|`` in [lo, hi].

    Two zoom grids (81 points over [lo, hi], then 41 points over +-1 step of
    the first), then the vertex of the parabola through the three best
    points of the second: resolution well below 1 mHz for a 1 Hz grid.
    """
    for n in (81, 41):
        fz = np.linspace(lo, hi, n)
        mz = sign * np.abs(model.frf(fz, [x], [x])[:, 0, 0])
        j = int(np.clip(np.argmin(mz), 1, n - 2))
        lo, hi = fz[j - 1], fz[j + 1]
    y0, y1, y2 = mz[j - 1], mz[j], mz[j + 1]
    h = fz[1] - fz[0]
    den = y0 - 2.0 * y1 + y2
    shift = 0.5 * h * (y0 - y2) / den if den > 0 else 0.0
    return float(fz[j] + np.clip(shift, -h, h))


def pinned_pinned_frequency(rail: Rail, spacing: float,
                            theory: str = "timoshenko", mode: int = 1
                            ) -> float:
    """Natural frequency of a simply supported span (the pinned-pinned mode).

    With wavenumber ``k = n pi / l`` the Timoshenko frequency equation of a
    simply supported beam is

    .. math::

        \\rho A\\, \\rho I\\, \\omega^4
        - \\left(\\rho A\\, EI k^2 + \\rho A\\, kGA + \\rho I\\, kGA\\, k^2
          \\right)\\omega^2 + kGA\\, EI\\, k^4 = 0 ,

    whose lower root is the bending mode.  ``"rayleigh"`` drops shear
    (``omega^2 = EI k^4 / (rho A + rho I k^2)``), ``"euler-bernoulli"`` also
    drops rotary inertia (``omega^2 = EI k^4 / rho A``).

    Parameters
    ----------
    rail : railcorr.params.Rail
    spacing : float, m
        Span length (the sleeper spacing).
    theory : {"timoshenko", "rayleigh", "euler-bernoulli"}
    mode : int
        Mode number ``n`` (1: the pinned-pinned mode).

    Returns
    -------
    float, Hz
        For Table 1's UIC54 over 0.60 m: ~990 Hz (Timoshenko), 1255 Hz
        (Euler-Bernoulli).

    References
    ----------
    Timoshenko, Young & Weaver (1974) Ch. 5; paper Sect. 4 (990 Hz).
    """
    spacing = checks.number("spacing", spacing, 0.0, lo_open=True, unit="m")
    mode = checks.whole("mode", mode, 1)
    k = mode * np.pi / spacing
    EI, GA = rail.bending_stiffness, rail.shear_stiffness
    m, J = rail.mass_per_length, rail.rotary_inertia
    if theory == "euler-bernoulli":
        w2 = EI * k**4 / m
    elif theory == "rayleigh":
        w2 = EI * k**4 / (m + J * k**2)
    elif theory == "timoshenko":
        a = m * J
        b = m * EI * k**2 + m * GA + J * GA * k**2
        c = GA * EI * k**4
        # lower root, in the cancellation-free form 2c / (b + sqrt(b^2 - 4ac))
        w2 = 2.0 * c / (b + math.sqrt(b * b - 4.0 * a * c))
    else:
        raise ValueError(f"theory = {theory!r} is not one of 'timoshenko', "
                         "'rayleigh', 'euler-bernoulli'")
    return math.sqrt(w2) / (2.0 * np.pi)
