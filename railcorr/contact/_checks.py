"""Input checks shared by the contact files (private to railcorr.contact).

Finite and positive arrays with a ValueError naming the parameter, radii that
may be infinite (a flat profile), the Contact argument, and 0-d results
returned as numpy scalars.
"""

from __future__ import annotations

import math

import numpy as np

from railcorr import checks
from railcorr.params import Contact


def _finite(value, name: str) -> np.ndarray:
    """``value`` as a float array; ValueError naming ``name`` if not finite."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numeric, got {value!r}") from None
    ok = math.isfinite(arr) if arr.ndim == 0 else np.isfinite(arr).all()
    if not ok:
        bad = int(np.count_nonzero(~np.isfinite(arr)))
        shown = f" in {value!r}" if arr.size <= 8 else ""
        raise ValueError(
            f"{name} must be finite: {bad} non-finite value(s){shown}")
    return arr


def _positive(value, name: str, unit: str) -> np.ndarray:
    """Finite and strictly positive, as a float array."""
    arr = _finite(value, name)
    if not (arr > 0.0).all():
        raise ValueError(f"{name} must be positive (in {unit}), got "
                         f"min {arr.min()!r}")
    return arr


def _radius(value, name: str) -> float:
    """A radius: positive, ``inf`` allowed (flat); returns its curvature."""
    r = checks.number(f"{name} (inf: a flat profile)", value, 0.0,
                      lo_open=True, allow_inf=True, unit="m")
    return 0.0 if math.isinf(r) else 1.0 / r


def _wheel_radius(value) -> float:
    return float(checks.number("wheel_radius", value, 0.0, lo_open=True,
                               unit="m"))


def _contact(contact) -> Contact:
    return checks.instance("contact", contact, Contact)


def _out(arr: np.ndarray):
    """0-d arrays as numpy scalars, others unchanged."""
    return arr[()] if arr.ndim == 0 else arr
