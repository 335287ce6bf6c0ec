"""Kalker's linear creep coefficient C11 of an elliptical contact patch.

Kalker's linear theory gives the longitudinal creep force
``F_lin = G a b C11 gamma_x`` (the paper's tangential contact, its Sect. 4;
docs/model.md section 3).  This file holds his Table E.3 (:data:`C11_A_LE_B`,
:data:`C11_A_GT_B`) and :func:`kalker_c11`, the interpolation in the ellipse
ratio a/b (a along the rail, b across) and in Poisson's ratio, with the
limits beyond the table.

References
----------
.. [1] J. J. Kalker, *Three-dimensional Elastic Bodies in Rolling Contact*,
   Kluwer, 1990, Appendix E, Table E.3 (creepage coefficients C_ij) and the
   asymptotes for slender ellipses.
.. [2] E. A. H. Vollebregt, CONTACT (Apache-2.0), ``src/m_hertz.f90``,
   subroutine ``linrol``: Table E.3 as used here, the interpolation in the
   ellipse ratio and the quadratic interpolation of 1/C in Poisson's ratio.
"""

from __future__ import annotations

import math

import numpy as np

from railcorr.contact._checks import _out, _positive

__all__ = ["kalker_c11", "C11_POISSON", "C11_RATIO", "C11_A_LE_B",
           "C11_A_GT_B"]


#: Poisson ratios of Kalker's Table E.3.
C11_POISSON = np.array([0.0, 0.25, 0.5])
#: Ellipse ratio g of the table columns: a/b for a <= b (C11_A_LE_B) and
#: b/a for a > b (C11_A_GT_B); a along the rail (rolling direction).
C11_RATIO = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
#: Kalker (1990) Table E.3, C11 for a <= b: rows nu = 0, 0.25, 0.5; columns
#: a/b = 0.1 ... 1.0.  As tabulated in CONTACT ``src/m_hertz.f90``
#: (subroutine ``linrol``), checked against docs/reference_data.md.
C11_A_LE_B = np.array([
    [2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40],
    [3.31, 3.37, 3.44, 3.53, 3.62, 3.72, 3.81, 3.91, 4.01, 4.12],
    [4.85, 4.81, 4.80, 4.82, 4.83, 4.91, 4.97, 5.05, 5.12, 5.20],
])
#: Kalker (1990) Table E.3, C11 for a > b: rows nu = 0, 0.25, 0.5; columns
#: b/a = 0.1 ... 1.0 (same source).
C11_A_GT_B = np.array([
    [10.7, 6.96, 5.57, 4.84, 4.37, 4.06, 3.82, 3.65, 3.51, 3.40],
    [11.7, 7.78, 6.34, 5.57, 5.10, 4.78, 4.54, 4.36, 4.22, 4.12],
    [12.9, 8.82, 7.34, 6.57, 6.11, 5.80, 5.58, 5.42, 5.30, 5.20],
])

# a <= b half with the exact limit at a/b -> 0, pi^2 / (4 (1 - nu)), as an
# extra column: 1/C is linear in nu there, so the quadratic interpolation in
# nu reproduces the limit exactly for every nu.
_G_LE = np.concatenate([[0.0], C11_RATIO])
_C_LE = np.column_stack([np.pi ** 2 / (4.0 * (1.0 - C11_POISSON)),
                         C11_A_LE_B])


def _nu_weights(nu: float) -> np.ndarray:
    """Lagrange weights through nu = 0, 0.25, 0.5 (CONTACT ``linrol``)."""
    return np.array([8.0 * (nu - 0.25) * (nu - 0.5),
                     -16.0 * nu * (nu - 0.5),
                     8.0 * nu * (nu - 0.25)])


def _c11_slender(g: np.ndarray, nu: float) -> np.ndarray:
    """Kalker's asymptote of C11 for b/a = g -> 0 (a > b), CONTACT linrol."""
    lam = np.log(16.0 / g ** 2) - 2.0 * nu
    return 2.0 * np.pi / (lam * g) * (1.0 + (3.0 - math.log(4.0)) / lam)


def kalker_c11(a_over_b, poisson: float, slender: str = "asymptote"):
    """Kalker's linear longitudinal creep coefficient C11.

    Parameters
    ----------
    a_over_b : float or array_like, -
        Ellipse ratio a/b, **a along the rail** (rolling direction), b
        across; > 0.
    poisson : float, -
        Poisson's ratio, 0 <= nu <= 0.5.
    slender : {"asymptote", "raise"}
        What to do for b/a < 0.1 (patch more than 10 times longer than wide,
        beyond Kalker's table): use Kalker's asymptote, scaled to meet the
        table at b/a = 0.1 (default), or raise ValueError.

    Returns
    -------
    float or ndarray, -
        C11, so that ``F_lin = G a b C11 gamma_x``.

    Notes
    -----
    Kalker tabulates C11 against g = a/b for a <= b and g = b/a for a > b,
    for nu = 0, 0.25, 0.5 (:data:`C11_A_LE_B`, :data:`C11_A_GT_B`).  As in
    CONTACT: linear interpolation in g on each half (continuous at
    a/b = 1, where both halves meet), then quadratic interpolation of 1/C11
    in nu through the three rows (nu = 0.3, a/b = 1 gives 4.300).
    Beyond the table:

    * a/b < 0.1: linear in a/b to the exact limit pi^2/(4(1 - nu)) at
      a/b = 0 (CONTACT switches to the limit abruptly below 0.101; this
      version is continuous and equal to it at 0 and at >= 0.1);
    * b/a < 0.1: Kalker's slender-ellipse asymptote
      ``2 pi / (L g) (1 + (3 - ln 4)/L)``, ``L = ln(16/g^2) - 2 nu``, times
      the factor (1.031, 1.037, 1.045 for nu = 0, 0.25, 0.5) that makes
      it continuous at b/a = 0.1.

    References
    ----------
    Kalker (1990), Table E.3 and Appendix E; CONTACT ``src/m_hertz.f90``,
    subroutine ``linrol`` (Vollebregt, Apache-2.0).
    """
    try:
        nu = float(poisson)
    except (TypeError, ValueError):
        raise ValueError(f"poisson must be a number, got {poisson!r}") \
            from None
    if not 0.0 <= nu <= 0.5:
        raise ValueError(f"poisson = {poisson!r} must be in [0, 0.5]")
    if slender not in ("asymptote", "raise"):
        raise ValueError(f"slender = {slender!r} is not 'asymptote' or "
                         "'raise'")
    aob = _positive(a_over_b, "a_over_b", "-")
    le = aob <= 1.0
    g = np.where(le, aob, 1.0 / aob)
    slim = ~le & (g < C11_RATIO[0])
    if slender == "raise" and slim.any():
        raise ValueError(
            f"a_over_b = {float(aob[slim].max()):.4g} gives b/a < 0.1, "
            "beyond Kalker's table (slender='raise')")
    w = _nu_weights(nu)
    inv = np.zeros(aob.shape)
    for j in range(3):
        c_le = np.interp(g, _G_LE, _C_LE[j])
        c_gt = np.interp(g, C11_RATIO, C11_A_GT_B[j])
        inv = inv + w[j] / np.where(le, c_le, c_gt)
    c = 1.0 / inv
    if slim.any():
        g0 = C11_RATIO[0]
        c = np.where(slim, c * _c11_slender(np.where(slim, g, g0), nu)
                     / _c11_slender(np.asarray(g0), nu), c)
    return _out(np.asarray(c))
