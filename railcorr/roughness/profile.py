"""A roughness profile sampled along the rail: :class:`Profile`.

Roughness ``r`` is in m, positive = rail surface higher (a bump), x along
the rail in the direction of travel, on a uniform grid (docs/model.md
section 9).  Micrometres appear only in the CSV files and in names
(``roughness_um``).

References
----------
Paper, section 5 (the roughness profile r(x)); docs/model.md section 9.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np


#: Allowed deviation of a profile's x from a uniform grid, as a fraction of
#: the spacing dx.
GRID_TOLERANCE = 1e-3

#: The grids of existing profiles (read-only, checked), by id: a profile
#: made on another profile's ``x`` (``dataclasses.replace(p, r=...)``, a
#: growth step's worn profiles) shares it without a copy or a new check.
_CHECKED_GRIDS = weakref.WeakValueDictionary()


def _grid_problem(x: np.ndarray) -> tuple[int, str] | None:
    """First problem of a sampling grid as (index, message), or None."""
    d = np.diff(x)
    bad = np.flatnonzero(~(d > 0))
    if bad.size:
        i = int(bad[0])
        return i + 1, (f"x is not increasing: x[{i + 1}] = {x[i + 1]:.10g} m"
                       f" follows x[{i}] = {x[i]:.10g} m")
    step = float(np.median(d))          # names the row where a gap sits
    bad = np.flatnonzero(np.abs(d - step) > GRID_TOLERANCE * step)
    if bad.size:
        i = int(bad[0])
        return i + 1, (f"x is not uniformly spaced: x[{i + 1}] - x[{i}] = "
                       f"{d[i]:.10g} m, expected {step:.10g} m (tolerance "
                       f"{GRID_TOLERANCE:g} dx)")
    dx = (x[-1] - x[0]) / (x.size - 1)
    dev = np.abs(x - (x[0] + dx * np.arange(x.size)))
    bad = np.flatnonzero(dev > GRID_TOLERANCE * dx)
    if bad.size:
        i = int(bad[0])
        return i, (f"x is not uniformly spaced: x[{i}] = {x[i]:.10g} m is "
                   f"{dev[i]:.3g} m off the uniform grid of spacing "
                   f"{dx:.10g} m")
    return None


@dataclass(frozen=True, eq=False)
class Profile:
    """A roughness profile sampled on a uniform grid along the rail.

    Parameters
    ----------
    x : numpy.ndarray of float, m
        Positions along the rail, uniformly spaced (within
        :data:`GRID_TOLERANCE` of the spacing) and increasing.
    r : numpy.ndarray of float, m
        Roughness at ``x``; positive = rail surface higher (a bump).

    Notes
    -----
    Both arrays are stored as read-only float copies.  Computations use the
    grid ``x[0] + i * dx``.  Variants: ``dataclasses.replace(p, r=new_r)``.

    Raises
    ------
    ValueError
        If the arrays are not 1-D of the same length, have fewer than 2
        points, hold non-finite values, or ``x`` is not uniform and
        increasing (the message names the first offending index).
    """

    x: np.ndarray
    r: np.ndarray

    def __post_init__(self) -> None:
        arrays = {}
        shared = _CHECKED_GRIDS.get(id(self.x)) is self.x
        for name in ("x", "r"):
            if name == "x" and shared:
                arrays["x"] = self.x
                continue
            try:
                a = np.array(getattr(self, name), dtype=float)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"Profile.{name} must be numeric: {exc}") \
                    from None
            if a.ndim != 1:
                raise ValueError(f"Profile.{name} must be 1-D, got shape "
                                 f"{a.shape}")
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                raise ValueError(f"Profile.{name}[{bad[0]}] = "
                                 f"{float(a[bad[0]])} is not finite")
            a.setflags(write=False)
            arrays[name] = a
        x, r = arrays["x"], arrays["r"]
        if x.size != r.size:
            raise ValueError(f"Profile.x has {x.size} points but Profile.r "
                             f"has {r.size}")
        if x.size < 2:
            raise ValueError(f"a Profile needs at least 2 points, got "
                             f"{x.size}")
        if not shared:
            problem = _grid_problem(x)
            if problem is not None:
                raise ValueError(f"Profile.{problem[1]}")
            _CHECKED_GRIDS[id(x)] = x
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "r", r)

    @property
    def dx(self) -> float:
        """Sample spacing, m."""
        return float((self.x[-1] - self.x[0]) / (self.x.size - 1))

    @property
    def length(self) -> float:
        """Record length n * dx, m (the span x[-1] - x[0] plus one spacing).

        The length the spectrum analysis and the L/4 rule use: 24,000
        samples at 0.5 mm are a 12 m record.
        """
        return float(self.x.size * self.dx)

    def __len__(self) -> int:
        return int(self.x.size)

    def __repr__(self) -> str:
        return (f"Profile({self.x.size} points, x = {self.x[0]:g} .. "
                f"{self.x[-1]:g} m, dx = {self.dx * 1e3:g} mm, rms = "
                f"{np.sqrt(np.mean(self.r ** 2)) * 1e6:.3g} um)")


# Its public home: error messages (checks.instance) and pickles name it
# railcorr.roughness.Profile, wherever in the subpackage it is defined.
Profile.__module__ = "railcorr.roughness"


def _as_profile(x, r) -> Profile:
    if isinstance(x, Profile):
        if r is not None:
            raise ValueError("give either a Profile or the arrays x and r, "
                             "not both")
        return x
    if r is None:
        raise ValueError("r is missing: give a Profile or both x and r")
    return Profile(np.asarray(x), np.asarray(r))
