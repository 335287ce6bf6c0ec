"""Wheel-rail contact: 3D Hertz, Kalker's creep coefficient, saturation.

The contact model of the paper's section on train-track interaction
(docs/model.md sections 3 and 9):

* **Normal contact** -- Hertz's elliptical point contact, solved exactly with
  complete elliptic integrals (Carlson's R_F and R_D,
  ``scipy.special.elliprf/elliprd``: K = R_F, K - E = m R_D / 3, which avoids
  the cancellation of K - E near a circle; the tests check them against
  ``ellipk/ellipe``).  The patch has semi-axes ``a`` **along the
  rail** (rolling direction x) and ``b`` **across the rail** (y); either may
  be the larger.  The geometry enters through two *sums of principal
  curvatures* of wheel and rail (1/m):

  - along the rail: ``curvature_along = 1/R - r''`` (wheel rolling radius R,
    roughness r(x) positive up, so a crest, r'' < 0, adds curvature and
    shortens the patch);
  - across the rail: ``curvature_across = 1/R_crown + 1/R_tread`` (an
    infinite radius is a flat profile).

  Hertz's half-curvatures are A = curvature_along / 2 and
  B = curvature_across / 2 (gap h = A x^2 + B y^2).  The major axis of the
  ellipse lies along the direction of the *smaller* curvature.
  For a curvature ratio fixed, ``a = alpha N^(1/3)``, ``b = beta N^(1/3)``,
  ``approach = gamma N^(2/3)`` and ``N = C_H approach^(3/2)`` with
  ``C_H = gamma^(-3/2)`` (:class:`HertzCoefficients`).
* **Tangential contact** -- longitudinal creep force
  ``F_lin = G a b C11 gamma_x`` (Kalker's linear theory, C11 from his Table
  E.3, :func:`kalker_c11`), saturated with Shen, Hedrick & Elkins
  (:func:`saturate`, :func:`creep_force`).

Conventions
-----------
* Creepage ``gamma_x = (Omega R - v + u_s')/v`` is positive in traction
  (the wheel surface runs faster than the rail surface; docs/model.md section
  9), with ``u_s'`` the velocity of the rail-head surface **in the direction
  of travel** (``+h psi_dot``, :mod:`railcorr.track`): wheel material moves
  at ``v - Omega R``, rail material at ``u_s'``, and a locked wheel on a rail
  whose surface moves forward at ``v`` does not slip.
* The creep force ``F`` returned by :func:`creep_force` is the longitudinal
  force that the **rail exerts on the wheel**, positive **in the direction
  of travel**.  It has the sign of the creepage: positive (driving) for
  positive creepage.  The rail receives ``-F``.  The wheel equation is then
  ``J dOmega/dt = T - R F``.
* ``N <= 0`` is loss of contact: the vectorised routines return zero patch,
  zero approach and zero forces for those entries (no NaN).  Non-finite
  inputs, non-positive radii or curvatures raise ``ValueError`` naming the
  parameter.
* SI units throughout (N, m, Pa).

The time-domain solver evaluates the contact every time step with the
along-rail curvature changing with the roughness: :class:`HertzTable`
tabulates everything that depends only on the curvature (alpha, beta, gamma,
C_H, C11) once per wheel and contact, and interpolates (relative error
< 1e-6 against the exact solution).

References
----------
.. [1] K. L. Johnson, *Contact Mechanics*, Cambridge University Press, 1985,
   sections 3.7 (pressure on an elliptical region) and 4.2 (Hertz
   theory of elastic contact).
.. [2] J. J. Kalker, *Three-dimensional Elastic Bodies in Rolling Contact*,
   Kluwer, 1990, Appendix E, Table E.3 (creepage coefficients C_ij) and the
   asymptotes for slender ellipses.
.. [3] E. A. H. Vollebregt, CONTACT (Apache-2.0), ``src/m_hertz.f90``,
   subroutines ``hzcalc3d`` and ``linrol``: Table E.3 as used here, the
   interpolation in the ellipse ratio and the quadratic interpolation of
   1/C in Poisson's ratio.
.. [4] Z. Y. Shen, J. K. Hedrick, J. A. Elkins, "A comparison of alternative
   creep force models for rail vehicle dynamic analysis", *Vehicle System
   Dynamics* 12 (1983) 79-83.
.. [5] B. C. Carlson, "Numerical computation of real or complex elliptic
   integrals", *Numerical Algorithms* 10 (1995) 13-26 (R_F, R_D used for
   K and K - E without cancellation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import elliprd, elliprf

from railcorr import checks
from railcorr.params import Contact

try:  # the compiled twin of the creep law; without numba it runs as Python
    import numba
    _njit = numba.njit(cache=True, fastmath=True)
except ImportError:  # pragma: no cover
    def _njit(f):
        return f

__all__ = [
    "HertzCoefficients", "HertzResult", "HertzTable",
    "effective_modulus", "shear_modulus",
    "curvature_sum_along", "curvature_sum_across", "floor_curvature",
    "hertz_coefficients", "hertz_curvatures", "hertz", "hertz_constant",
    "force_from_approach", "hertz_stiffness",
    "kalker_c11", "saturate", "creep_force", "creep_force_derivative",
    "creep_force_and_derivative", "creepage_from_force",
    "creep_force_kernel", "creep_force_kernel_dn",
    "C11_POISSON", "C11_RATIO", "C11_A_LE_B", "C11_A_GT_B",
]


# --------------------------------------------------------------------------
# Input checks
# --------------------------------------------------------------------------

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


# --------------------------------------------------------------------------
# Elastic constants and curvatures
# --------------------------------------------------------------------------

def effective_modulus(contact: Contact) -> float:
    """Hertz's contact modulus of two identical elastic bodies.

    Parameters
    ----------
    contact : Contact
        Elastic constants (``youngs_modulus``, ``poisson``).

    Returns
    -------
    float, Pa
        ``E* = E / (2 (1 - nu^2))`` (= G / (1 - nu), Kalker's ``e_star``).

    References
    ----------
    Johnson (1985), section 4.2: 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2
    with E1 = E2, nu1 = nu2.
    """
    c = _contact(contact)
    return c.youngs_modulus / (2.0 * (1.0 - c.poisson ** 2))


def shear_modulus(contact: Contact) -> float:
    """Shear modulus ``G = E / (2 (1 + nu))``, Pa, of wheel and rail."""
    c = _contact(contact)
    return c.youngs_modulus / (2.0 * (1.0 + c.poisson))


def curvature_sum_along(wheel_radius: float, roughness_curvature=0.0):
    """Sum of the principal curvatures of wheel and rail along the rail.

    Parameters
    ----------
    wheel_radius : float, m
        Wheel rolling radius R.
    roughness_curvature : float or array_like, 1/m
        Second derivative r'' of the (contact-filtered) roughness, r positive
        up.  A crest (r'' < 0) adds curvature.

    Returns
    -------
    float or ndarray, 1/m
        ``1/R - r''`` (Hertz's A is half of it).  Not floored: a trough
        sharper than the wheel gives a value <= 0, which the Hertz routines
        reject -- floor it explicitly with :func:`floor_curvature`.
    """
    r = _wheel_radius(wheel_radius)
    rc = _finite(roughness_curvature, "roughness_curvature")
    return _out(1.0 / r - rc)


def curvature_sum_across(contact: Contact) -> float:
    """Sum of the principal curvatures of wheel and rail across the rail.

    Parameters
    ----------
    contact : Contact
        ``rail_crown_radius`` and ``wheel_transverse_radius``, m (``inf`` is
        flat).

    Returns
    -------
    float, 1/m
        ``1/R_crown + 1/R_tread`` (Hertz's B is half of it).

    Raises
    ------
    ValueError
        If both profiles are flat (line contact: 3D Hertz does not apply).
    """
    c = _contact(contact)
    k = (_radius(c.rail_crown_radius, "Contact.rail_crown_radius")
         + _radius(c.wheel_transverse_radius,
                   "Contact.wheel_transverse_radius"))
    if not k > 0.0:
        raise ValueError(
            "Contact.rail_crown_radius and Contact.wheel_transverse_radius "
            "are both infinite: a flat rail under a flat tread is a line "
            "contact, 3D Hertz needs a finite transverse radius")
    return k


def floor_curvature(curvature, floor: float):
    """Floor the along-rail curvature sum, reporting where it was floored.

    Where a roughness trough is sharper than the wheel (r'' >= 1/R) Hertz
    theory does not apply; docs/model.md section 9 floors the curvature at a small
    positive value and asks that the events be counted, never silent.

    Parameters
    ----------
    curvature : float or array_like, 1/m
        ``1/R - r''`` (:func:`curvature_sum_along`).
    floor : float, 1/m
        Smallest curvature kept, > 0 (for example 0.02/R).

    Returns
    -------
    floored : float or ndarray, 1/m
        ``max(curvature, floor)``.
    mask : bool or ndarray of bool
        True where the floor was applied (count with ``np.count_nonzero``).
    """
    k = _finite(curvature, "curvature")
    fl = float(_positive(floor, "floor", "1/m"))
    mask = k < fl
    return _out(np.where(mask, fl, k)), _out(mask)


# --------------------------------------------------------------------------
# Hertz: exact solution
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class HertzCoefficients:
    """What a Hertz contact depends on besides the normal force.

    For given curvatures the patch and approach scale with the normal force
    N as ``a = alpha N^(1/3)``, ``b = beta N^(1/3)``,
    ``approach = gamma N^(2/3)``; inversely ``N = C_H approach^(3/2)``.

    Attributes
    ----------
    alpha : float or ndarray, m N^(-1/3)
        Semi-axis **along the rail** per N^(1/3).
    beta : float or ndarray, m N^(-1/3)
        Semi-axis **across the rail** per N^(1/3).
    gamma : float or ndarray, m N^(-2/3)
        Approach (mutual compression) per N^(2/3).
    c11 : float or ndarray, -
        Kalker's C11 at a/b = alpha/beta and the contact's Poisson ratio.
    """

    alpha: np.ndarray
    beta: np.ndarray
    gamma: np.ndarray
    c11: np.ndarray

    @property
    def hertz_constant(self):
        """``C_H = gamma^(-3/2)``, N m^(-3/2): ``N = C_H approach^1.5``."""
        return self.gamma ** -1.5

    @property
    def aspect_ratio(self):
        """``a/b`` (along / across), -."""
        return self.alpha / self.beta

    def force_from_approach(self, approach):
        """Normal force ``C_H max(approach, 0)^1.5``, N (approach in m)."""
        d = _finite(approach, "approach")
        return _out(np.asarray((np.maximum(d, 0.0) / self.gamma) ** 1.5))

    def stiffness(self, normal_force):
        """Linearised stiffness ``dN/d(approach) = 1.5 N^(1/3) / gamma``, N/m.

        0 where ``normal_force <= 0`` (normal force in N).
        """
        n = _finite(normal_force, "normal_force")
        return _out(np.asarray(1.5 * np.cbrt(np.maximum(n, 0.0))
                               / self.gamma))

    def patch(self, normal_force) -> "HertzResult":
        """The :class:`HertzResult` for ``normal_force`` (N, <= 0: none)."""
        return _patch(_finite(normal_force, "normal_force"), self.alpha,
                      self.beta, self.gamma)


@dataclass(frozen=True)
class HertzResult:
    """Hertz solution for one or many contacts (arrays broadcast together).

    Attributes
    ----------
    a : float or ndarray, m
        Semi-axis **along the rail** (rolling direction).
    b : float or ndarray, m
        Semi-axis **across the rail**.
    approach : float or ndarray, m
        Mutual approach of distant points of wheel and rail (0 where N <= 0).
    p0 : float or ndarray, Pa
        Peak pressure ``3 N / (2 pi a b)`` (0 where N <= 0).
    """

    a: np.ndarray
    b: np.ndarray
    approach: np.ndarray
    p0: np.ndarray

    @property
    def area(self):
        """Patch area ``pi a b``, m^2."""
        return np.pi * self.a * self.b


def _log_curvature_ratio(t: np.ndarray) -> np.ndarray:
    """ln(min/max curvature) of a Hertz ellipse with axis ratio g = exp(t).

    With g = minor/major axis and m = 1 - g^2 (elliptic parameter),
    ``D = (K - E)/m = R_D(0, g^2, 1)/3`` and ``K = R_F(0, g^2, 1)``, the
    ratio of curvatures is ``g^2 D / (K - D)`` (Johnson 1985, section 3.7,
    written without the cancellation of K - E near g = 1).
    """
    g2 = np.exp(2.0 * t)
    k = elliprf(0.0, g2, 1.0)
    d = elliprd(0.0, g2, 1.0) / 3.0
    return 2.0 * t + np.log(d) - np.log(k - d)


def _axis_ratio(q: np.ndarray) -> np.ndarray:
    """Minor/major axis ratio g for a min/max curvature ratio q in (0, 1].

    Newton iteration on ln g (initial guess g = q^(2/3), exact near g = 1),
    to machine precision.
    """
    lq = np.log(q)
    t = (2.0 / 3.0) * lq
    h = 1e-7
    for _ in range(60):
        f = _log_curvature_ratio(t)
        fp = (f - _log_curvature_ratio(t - h)) / h
        step = np.clip(-(f - lq) / fp, -2.0, 2.0)
        t = np.minimum(t + step, 0.0)
        if np.all(np.abs(step) < 1e-13):
            break
    else:  # pragma: no cover - the iteration converges in < 10 steps
        raise RuntimeError("Hertz axis-ratio iteration did not converge")
    return np.exp(t)


def hertz_coefficients(curvature_along, curvature_across,
                       contact: Contact) -> HertzCoefficients:
    """Exact Hertz coefficients for given sums of principal curvatures.

    Parameters
    ----------
    curvature_along : float or array_like, 1/m
        Sum of wheel and rail curvatures along the rail, ``1/R - r''``, > 0.
    curvature_across : float or array_like, 1/m
        Sum of wheel and rail curvatures across the rail, > 0.
    contact : Contact
        Elastic constants (E, nu).

    Returns
    -------
    HertzCoefficients
        alpha, beta (m N^-1/3; a along, b across), gamma (m N^-2/3), C11.

    Notes
    -----
    With k_min <= k_max the two curvature sums, g = minor/major axis from
    ``g^2 D(g)/(K(g) - D(g)) = k_min/k_max`` and E* from
    :func:`effective_modulus`::

        major^3  = 3 N D / (pi E* k_min)
        minor    = g major
        approach = 3 N K / (2 pi E* major)

    The major axis lies along the direction of the smaller curvature
    (along the rail when ``curvature_along < curvature_across``).  For equal
    curvatures 1/R this is ``a = b = (3 N R / (4 E*))^(1/3)``,
    ``approach = a^2 / R``.  Cost: about 5-10 Newton steps of two Carlson
    integrals, ~0.13 ms for a scalar, ~2.8 ms for 1000 values.

    References
    ----------
    Johnson (1985), sections 3.7 and 4.2; Carlson (1995); CONTACT
    ``hzcalc3d``.
    """
    c = _contact(contact)
    kx = _positive(curvature_along, "curvature_along", "1/m")
    ky = _positive(curvature_across, "curvature_across", "1/m")
    kx, ky = np.broadcast_arrays(kx, ky)
    kmin = np.minimum(kx, ky)
    kmax = np.maximum(kx, ky)
    g = _axis_ratio(kmin / kmax)
    g2 = g * g
    kk = elliprf(0.0, g2, 1.0)
    dd = elliprd(0.0, g2, 1.0) / 3.0
    e_star = effective_modulus(c)
    major = np.cbrt(3.0 * dd / (np.pi * e_star * kmin))
    minor = g * major
    gamma = 3.0 * kk / (2.0 * np.pi * e_star * major)
    along_is_major = kx <= ky
    alpha = np.where(along_is_major, major, minor)
    beta = np.where(along_is_major, minor, major)
    c11 = kalker_c11(alpha / beta, c.poisson)
    return HertzCoefficients(_out(alpha), _out(beta), _out(gamma),
                             _out(np.asarray(c11)))


def _patch(n: np.ndarray, alpha, beta, gamma) -> HertzResult:
    """Semi-axes, approach and peak pressure from N and the coefficients.

    alpha, beta > 0 always, so p0 = 3 N^(1/3) / (2 pi alpha beta) is 0
    (not NaN) where N <= 0.
    """
    n13 = np.cbrt(np.maximum(n, 0.0))
    return HertzResult(_out(np.asarray(alpha * n13)),
                       _out(np.asarray(beta * n13)),
                       _out(np.asarray(gamma * n13 * n13)),
                       _out(np.asarray(1.5 / np.pi * n13 / (alpha * beta))))


def hertz_curvatures(normal_force, curvature_along, curvature_across,
                     contact: Contact) -> HertzResult:
    """Exact Hertz solution from the normal force and the curvature sums.

    Parameters
    ----------
    normal_force : float or array_like, N
        Normal force; N <= 0 is no contact (a = b = approach = p0 = 0).
    curvature_along : float or array_like, 1/m
        ``1/R - r''``, > 0 (see :func:`curvature_sum_along`).
    curvature_across : float or array_like, 1/m
        ``1/R_crown + 1/R_tread``, > 0 (see :func:`curvature_sum_across`).
    contact : Contact
        Elastic constants.

    Returns
    -------
    HertzResult
        a (along the rail), b (across), approach, p0; arrays broadcast.

    References
    ----------
    Johnson (1985), section 4.2.
    """
    n = _finite(normal_force, "normal_force")
    co = hertz_coefficients(curvature_along, curvature_across, contact)
    return _patch(n, co.alpha, co.beta, co.gamma)


def hertz(normal_force, wheel_radius: float, contact: Contact,
          roughness_curvature=0.0) -> HertzResult:
    """Exact 3D Hertz contact of a wheel on the rail.

    Parameters
    ----------
    normal_force : float or array_like, N
        Normal force; N <= 0 is loss of contact (all outputs 0).
    wheel_radius : float, m
        Wheel rolling radius R.
    contact : Contact
        E, nu and the transverse radii (rail crown, wheel tread).
    roughness_curvature : float or array_like, 1/m
        r'' of the contact-filtered roughness (r positive up); the along-rail
        curvature sum is ``1/R - r''`` and must stay positive (floor it with
        :func:`floor_curvature` first).

    Returns
    -------
    HertzResult
        a (m, along the rail), b (m, across), approach (m), p0 (Pa).

    Examples
    --------
    >>> from railcorr.params import CONTACT
    >>> h = hertz(100e3, 0.475, CONTACT)
    >>> round(float(h.a) * 1e3, 2), round(float(h.b) * 1e3, 2)
    (7.27, 5.36)

    References
    ----------
    Johnson (1985), section 4.2; docs/model.md section 3.
    """
    kx = curvature_sum_along(wheel_radius, roughness_curvature)
    return hertz_curvatures(normal_force, kx, curvature_sum_across(contact),
                            contact)


def hertz_constant(wheel_radius: float, contact: Contact,
                   roughness_curvature=0.0):
    """Hertz constant C_H of ``N = C_H approach^(3/2)``, N m^(-3/2).

    Parameters
    ----------
    wheel_radius : float, m
        Wheel rolling radius.
    contact : Contact
        Elastic constants and transverse radii.
    roughness_curvature : float or array_like, 1/m
        r'' of the roughness (r positive up).

    Returns
    -------
    float or ndarray, N m^(-3/2)
    """
    kx = curvature_sum_along(wheel_radius, roughness_curvature)
    co = hertz_coefficients(kx, curvature_sum_across(contact), contact)
    return co.hertz_constant


def force_from_approach(approach, wheel_radius: float, contact: Contact,
                        roughness_curvature=0.0):
    """Normal force from the approach, ``N = C_H max(approach, 0)^(3/2)``.

    Parameters
    ----------
    approach : float or array_like, m
        Contact compression (docs/model.md section 9: w_wheel - w_rail + r);
        <= 0 is loss of contact (N = 0).
    wheel_radius : float, m
        Wheel rolling radius.
    contact : Contact
        Elastic constants and transverse radii.
    roughness_curvature : float or array_like, 1/m
        r'' of the roughness (r positive up).

    Returns
    -------
    float or ndarray, N
    """
    d = _finite(approach, "approach")
    ch = hertz_constant(wheel_radius, contact, roughness_curvature)
    return _out(ch * np.maximum(d, 0.0) ** 1.5)


def hertz_stiffness(normal_force, wheel_radius: float, contact: Contact,
                    roughness_curvature=0.0):
    """Linearised contact stiffness dN/d(approach) at a normal force.

    Parameters
    ----------
    normal_force : float or array_like, N
        Operating normal force (<= 0 gives 0).
    wheel_radius : float, m
        Wheel rolling radius.
    contact : Contact
        Elastic constants and transverse radii.
    roughness_curvature : float or array_like, 1/m
        r'' of the roughness (r positive up).

    Returns
    -------
    float or ndarray, N/m
        ``1.5 C_H approach^(1/2) = 1.5 C_H^(2/3) N^(1/3)``.
    """
    n = _finite(normal_force, "normal_force")
    ch = hertz_constant(wheel_radius, contact, roughness_curvature)
    return _out(1.5 * ch ** (2.0 / 3.0) * np.cbrt(np.maximum(n, 0.0)))


# --------------------------------------------------------------------------
# Hertz: tabulated fast path
# --------------------------------------------------------------------------

class HertzTable:
    """Tabulated Hertz coefficients and C11 for one wheel and contact.

    The transverse curvature is fixed by the contact; the along-rail
    curvature ``k = 1/R - r''`` changes with the roughness at every time
    step.  The table holds alpha, beta, gamma and C11 (see
    :class:`HertzCoefficients`) on nodes uniform in ``ln k`` and
    interpolates linearly in ``ln k``.

    Parameters
    ----------
    contact : Contact
        Elastic constants and transverse radii.
    wheel_radius : float, m
        Wheel rolling radius R.
    curvature_range : tuple of float, -
        Range of ``k R`` tabulated (default 0.02 ... 20, i.e. r'' from
        -19/R to +0.98/R).  Curvatures outside it are computed with the exact
        routine (correct, but ~0.15 ms per call).
    n_nodes : int
        Number of nodes (default 2049).

    Attributes
    ----------
    log_k0 : float
        ln of the first node's curvature (k in 1/m).
    log_step : float
        Node spacing in ln k.
    nodes : ndarray, shape (n_nodes, 4)
        Columns alpha (m N^-1/3), beta (m N^-1/3), gamma (m N^-2/3), C11 at
        ``k_i = exp(log_k0 + i log_step)`` -- enough for a jitted solver to
        interpolate itself.
    curvature_across : float, 1/m
        The fixed transverse curvature sum.

    Notes
    -----
    Accuracy against the exact solution (tests/test_contact.py): relative
    error < 5e-7 in alpha, beta, gamma and C_H over the whole default table
    (largest in alpha near k R = 0.1).  C11 is tabulated too; because
    Kalker's table is piecewise linear in the ellipse ratio, the linear
    interpolation in ln k rounds its kinks, by < 5e-4 relative (his values
    carry three digits).

    Cost (CPU time per call, numpy 2.4, Python 3.11, the 2-core build
    machine; wall time on a loaded machine can be twice that):
    ``coefficients`` and ``hertz`` on arrays of 7 values (realisations)
    ~20 us and ~30 us, on 1000 values ~45 us and ~70 us.  The exact routine
    costs ~130 us (one value) and ~2.8 ms (1000 values); building a table
    ~16 ms.  The time-domain kernel (:mod:`railcorr.passage`) interpolates
    :attr:`nodes` itself, compiled.
    """

    def __init__(self, contact: Contact, wheel_radius: float,
                 curvature_range: tuple = (0.02, 20.0),
                 n_nodes: int = 2049) -> None:
        self.contact = _contact(contact)
        self.wheel_radius = _wheel_radius(wheel_radius)
        try:
            lo, hi = (float(v) for v in curvature_range)
        except (TypeError, ValueError):
            raise ValueError("curvature_range must be two numbers (k R), got "
                             f"{curvature_range!r}") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
            raise ValueError("curvature_range must satisfy 0 < low < high "
                             f"(finite), got {curvature_range!r}")
        if int(n_nodes) != n_nodes or n_nodes < 16:
            raise ValueError(f"n_nodes must be a whole number >= 16, got "
                             f"{n_nodes!r}")
        n_nodes = int(n_nodes)
        self.curvature_across = curvature_sum_across(self.contact)
        r = self.wheel_radius
        self.log_k0 = math.log(lo / r)
        self.log_step = (math.log(hi / r) - self.log_k0) / (n_nodes - 1)
        self._n = n_nodes
        k = np.exp(self.log_k0 + self.log_step * np.arange(n_nodes))
        co = hertz_coefficients(k, self.curvature_across, self.contact)
        self.nodes = np.column_stack([co.alpha, co.beta, co.gamma, co.c11])
        self.nodes.setflags(write=False)
        self._diff = np.diff(self.nodes, axis=0)
        self._diff.setflags(write=False)
        self._inv_step = 1.0 / self.log_step

    @property
    def curvature_nodes(self) -> np.ndarray:
        """Along-rail curvature sums of the nodes, 1/m."""
        return np.exp(self.log_k0 + self.log_step * np.arange(self._n))

    def __repr__(self) -> str:
        k = self.curvature_nodes
        return (f"HertzTable(wheel_radius={self.wheel_radius!r}, "
                f"k R in [{k[0] * self.wheel_radius:.3g}, "
                f"{k[-1] * self.wheel_radius:.3g}], {self._n} nodes)")

    # -- curvature argument -------------------------------------------------

    def _k(self, roughness_curvature, curvature_along_) -> np.ndarray:
        """Curvature array; validated lazily in :meth:`_lookup`."""
        if curvature_along_ is not None:
            if roughness_curvature is not None:
                raise ValueError("give either roughness_curvature or "
                                 "curvature_along, not both")
            return np.asarray(curvature_along_, dtype=float)
        if roughness_curvature is None:
            return np.asarray(1.0 / self.wheel_radius)
        return 1.0 / self.wheel_radius - np.asarray(roughness_curvature,
                                                    dtype=float)

    def _validate_k(self, k: np.ndarray, from_roughness: bool) -> None:
        """Raise for non-finite or non-positive curvature (slow path only)."""
        name = "curvature_along"
        if from_roughness:
            name = "roughness_curvature"
        _finite(k, name)
        if not (k > 0.0).all():
            if from_roughness:
                raise ValueError(
                    "1/R - roughness_curvature must be positive (a trough "
                    "sharper than the wheel); floor it with floor_curvature")
            raise ValueError("curvature_along must be positive (in 1/m), "
                             f"got min {k.min()!r}")

    # -- interpolation ------------------------------------------------------

    def _lookup(self, k: np.ndarray, from_roughness: bool = False
                ) -> np.ndarray:
        """Interpolated nodes at curvature k, shape k.shape + (4,).

        Fast path: every s = (ln k - ln k0)/step inside the table.  NaN, inf
        and k <= 0 (mapped to ln(1e-300)) all fail that test and go to the
        slow path, which validates (raising ValueError) and evaluates any
        in-range curvature outside the table exactly.
        """
        s = np.log(np.maximum(k, 1e-300))
        s -= self.log_k0
        s *= self._inv_step
        if s.size == 0 or not (s.min() >= 0.0 and s.max() < self._n - 1):
            return self._lookup_slow(k, s, from_roughness)
        i = s.astype(np.intp)   # truncation == floor for s >= 0
        w = (s - i)[..., None]
        return self.nodes.take(i, axis=0) + w * self._diff.take(i, axis=0)

    def _lookup_slow(self, k, s, from_roughness):
        self._validate_k(k, from_roughness)
        outside = (s < 0.0) | (s >= self._n - 1)
        vals = np.empty(k.shape + (4,))
        inside = ~outside
        if inside.any():
            vals[inside] = self._lookup(k[inside])
        if outside.any():
            co = hertz_coefficients(k[outside], self.curvature_across,
                                    self.contact)
            vals[outside] = np.stack(np.broadcast_arrays(
                co.alpha, co.beta, co.gamma, co.c11), axis=-1)
        return vals

    # -- public evaluation --------------------------------------------------

    def coefficients(self, roughness_curvature=None, *,
                     curvature_along=None) -> HertzCoefficients:
        """Interpolated alpha, beta, gamma, C11 at the current curvature.

        Parameters
        ----------
        roughness_curvature : float or array_like, 1/m, optional
            r'' (r positive up); the curvature is ``1/R - r''``.  Default 0.
        curvature_along : float or array_like, 1/m, optional
            The (floored) curvature sum ``1/R - r''`` itself; give this or
            ``roughness_curvature``, not both.

        Returns
        -------
        HertzCoefficients
            Numpy scalars for a scalar argument, arrays otherwise.
        """
        v = self._lookup(self._k(roughness_curvature, curvature_along),
                         curvature_along is None)
        return HertzCoefficients(_out(v[..., 0]), _out(v[..., 1]),
                                 _out(v[..., 2]), _out(v[..., 3]))

    def hertz(self, normal_force, roughness_curvature=None, *,
              curvature_along=None) -> HertzResult:
        """Hertz solution from the table (see :func:`hertz`).

        Parameters
        ----------
        normal_force : float or array_like, N
            N <= 0 is loss of contact (all outputs 0).
        roughness_curvature, curvature_along : float or array_like, 1/m
            As in :meth:`coefficients`.

        Returns
        -------
        HertzResult
            a (along the rail), b (across), approach, p0.
        """
        n = _finite(normal_force, "normal_force")
        v = self._lookup(self._k(roughness_curvature, curvature_along),
                         curvature_along is None)
        return _patch(n, v[..., 0], v[..., 1], v[..., 2])

    def force_from_approach(self, approach, roughness_curvature=None, *,
                            curvature_along=None):
        """Normal force ``C_H max(approach, 0)^1.5``, N (approach in m)."""
        co = self.coefficients(roughness_curvature,
                               curvature_along=curvature_along)
        return co.force_from_approach(approach)

    def hertz_constant(self, roughness_curvature=None, *,
                       curvature_along=None):
        """C_H, N m^(-3/2), at the current curvature."""
        return self.coefficients(roughness_curvature,
                                 curvature_along=curvature_along
                                 ).hertz_constant

    def stiffness(self, normal_force, roughness_curvature=None, *,
                  curvature_along=None):
        """Linearised stiffness dN/d(approach), N/m, at ``normal_force``."""
        co = self.coefficients(roughness_curvature,
                               curvature_along=curvature_along)
        return co.stiffness(normal_force)

    def c11(self, roughness_curvature=None, *, curvature_along=None):
        """Kalker's C11 at the current patch shape, -."""
        return self.coefficients(roughness_curvature,
                                 curvature_along=curvature_along).c11


# --------------------------------------------------------------------------
# Kalker's C11
# --------------------------------------------------------------------------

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


# --------------------------------------------------------------------------
# Shen-Hedrick-Elkins saturation and the creep force
# --------------------------------------------------------------------------

def saturate(linear_force, limit):
    """Shen-Hedrick-Elkins saturation of a linear creep force.

    Parameters
    ----------
    linear_force : float or array_like, N
        Kalker's linear force F_lin.
    limit : float or array_like, N
        Friction limit mu N (<= 0: no contact, force 0).

    Returns
    -------
    float or ndarray, N
        With ``beta = |F_lin| / (mu N)``:
        ``F = F_lin (1 - beta/3 + beta^2/27)`` for beta <= 3 (that is
        ``mu N (beta - beta^2/3 + beta^3/27) sign(F_lin)``), and
        ``F = mu N sign(F_lin)`` beyond.  At beta = 3 the curve reaches mu N
        with zero slope.

    References
    ----------
    Shen, Hedrick & Elkins (1983).
    """
    f = _finite(linear_force, "linear_force")
    lim = _finite(limit, "limit")
    return _out(_she(f, lim)[0])


def _she(f: np.ndarray, lim: np.ndarray):
    """SHE force and its derivative dF/dF_lin for arrays, no NaN for lim = 0.

    With b3 = min(beta, 3): ``F = sign(f) mu N b3 (1 - b3/3 + b3^2/27)``
    (= F_lin (1 - beta/3 + beta^2/27) below 3, mu N sign(f) beyond) and
    ``dF/dF_lin = (1 - b3/3)^2``.  Where lim <= 0 (no contact) b3 is set to
    3, so that F = 0 and the slope is 0.
    """
    # a limit below 1e-30 N is no contact; F stays <= mu N in any case
    b3 = np.where(lim > 0.0,
                  np.minimum(np.abs(f) / np.maximum(lim, 1e-30), 3.0), 3.0)
    u = 1.0 - b3 / 3.0
    force = np.copysign(np.maximum(lim, 0.0) * b3 * (u + b3 * b3 / 27.0), f)
    return force, u * u


# The numba twin of _she for compiled kernels (railcorr.passage): the same
# law for one contact, written out in plain floats; a test binds the two.
# numba caches a kernel per file: after editing these, clear the kernels'
# caches (__pycache__/*.nbi, *.nbc of railcorr.passage) or touch
# railcorr/passage/kernel.py.

@_njit
def creep_force_kernel(creepage, kc, limit):
    """Creep force and ``dF/dgamma`` of one contact, compiled (numba).

    The Shen-Hedrick-Elkins law of :func:`creep_force` for plain floats,
    for kernels compiled with numba (without numba, plain Python).

    Parameters
    ----------
    creepage : float, -
        Longitudinal creepage ``gamma``.
    kc : float, N
        Kalker's linear stiffness ``G a b C11`` (<= 0: no contact).
    limit : float, N
        Friction limit ``mu N`` (<= 0: no contact).

    Returns
    -------
    force : float, N
        ``F = F_lin (1 - beta/3 + beta^2/27)`` with ``F_lin = kc gamma``,
        ``beta = |F_lin| / limit``; ``limit sign(F_lin)`` for beta >= 3;
        0 without contact.
    derivative : float, N
        ``dF/dgamma = kc (1 - beta/3)^2`` (0 beyond beta = 3 and without
        contact).
    """
    if limit <= 0.0 or kc <= 0.0:
        return 0.0, 0.0
    f = kc * creepage
    beta = abs(f) / limit
    if beta >= 3.0:
        return math.copysign(limit, f), 0.0
    s = 1.0 - beta / 3.0 + beta * beta / 27.0
    # F = f * s(beta); dF/dgamma = kc * (s + beta * ds/dbeta)
    ds = -1.0 / 3.0 + 2.0 * beta / 27.0
    return f * s, kc * (s + beta * ds)


@_njit
def creep_force_kernel_dn(creepage, kc, limit, n):
    """``dF/dN`` of :func:`creep_force_kernel` at fixed creepage, compiled.

    With the patch growing with the load, ``kc ~ N^(2/3)`` and
    ``limit = mu N``: ``dF/dN = (F_lin / N) (2/3 s - beta s'(beta) / 3)``,
    ``s = 1 - beta/3 + beta^2/27``; ``limit sign(F_lin) / N`` for
    beta >= 3; 0 without contact.

    Parameters
    ----------
    creepage : float, -
    kc : float, N
        ``G a b C11`` at the load ``n``.
    limit : float, N
        ``mu n``.
    n : float, N
        Normal force (<= 0: no contact).

    Returns
    -------
    float, -
    """
    if limit <= 0.0 or kc <= 0.0 or n <= 0.0:
        return 0.0
    f = kc * creepage
    beta = abs(f) / limit
    if beta >= 3.0:
        return math.copysign(limit / n, f)
    s = 1.0 - beta / 3.0 + beta * beta / 27.0
    ds = -1.0 / 3.0 + 2.0 * beta / 27.0
    return (f / n) * (2.0 / 3.0 * s - beta * ds / 3.0)


def _creep_prepare(creepage, normal_force, a, b, c: Contact, c11):
    """Arrays: linear force G a b C11 gamma, its stiffness and mu N.

    No contact gives a zero force and slope: a = 0 or b = 0 makes k = 0,
    N <= 0 makes mu N <= 0 (see :func:`_she`).  Validation is one finiteness
    test of F_lin + mu N (an inf or NaN in any input makes it non-finite);
    the per-argument check that names the culprit runs only when it fails.
    """
    gam = np.asarray(creepage, dtype=float)
    n = np.asarray(normal_force, dtype=float)
    aa = np.asarray(a, dtype=float)
    bb = np.asarray(b, dtype=float)
    if c11 is None:
        both = (aa > 0.0) & (bb > 0.0)
        ratio = np.where(both, aa, 1.0) / np.where(both, bb, 1.0)
        if not np.isfinite(ratio).all():
            _finite(aa, "a")
            _finite(bb, "b")
        c11v = np.asarray(kalker_c11(ratio, c.poisson))
    else:
        c11v = np.asarray(c11, dtype=float)
    k = (c.youngs_modulus / (2.0 * (1.0 + c.poisson))) * aa * bb * c11v
    lim = c.friction * n
    lin = k * gam
    if not np.isfinite(lin + lim).all():
        _finite(gam, "creepage")
        _finite(n, "normal_force")
        _finite(aa, "a")
        _finite(bb, "b")
        _finite(c11v, "c11")
        raise ValueError("creep force inputs overflow")  # pragma: no cover
    if aa.size and bb.size and min(aa.min(), bb.min()) < 0.0:
        raise ValueError("semi-axes a and b must be >= 0 (m)")
    if c11 is not None and not (c11v > 0.0).all():
        raise ValueError("c11 must be positive")
    return lin, k, lim


def creep_force_and_derivative(creepage, normal_force, a, b,
                               contact: Contact, c11=None):
    """Saturated longitudinal creep force and its derivative dF/dgamma.

    Parameters and conventions as :func:`creep_force`.

    Returns
    -------
    force : float or ndarray, N
        Force of the rail on the wheel, positive in the travel direction.
    derivative : float or ndarray, N
        ``dF/dgamma`` at fixed N, a, b: ``G a b C11 (1 - beta/3)^2`` for
        beta <= 3, 0 beyond (and 0 without contact).
    """
    c = _contact(contact)
    lin, k, lim = _creep_prepare(creepage, normal_force, a, b, c, c11)
    force, slope = _she(lin, lim)
    return _out(force), _out(k * slope)


def creep_force(creepage, normal_force, a, b, contact: Contact, c11=None):
    """Longitudinal creep force, Kalker linear + Shen-Hedrick-Elkins.

    Parameters
    ----------
    creepage : float or array_like, -
        Longitudinal creepage ``gamma = (Omega R - v + u_s')/v``, positive in
        traction (wheel surface faster than rail surface).
    normal_force : float or array_like, N
        Normal force; N <= 0 is no contact (force 0).
    a : float or array_like, m
        Patch semi-axis **along the rail** (:class:`HertzResult` ``a``).
    b : float or array_like, m
        Patch semi-axis across the rail.
    contact : Contact
        E, nu (G = E/(2(1+nu)), C11) and the friction coefficient mu.
    c11 : float or array_like, -, optional
        Kalker's C11 if already known (for example from
        :meth:`HertzTable.coefficients`); default: :func:`kalker_c11` at
        a/b and ``contact.poisson``.

    Returns
    -------
    float or ndarray, N
        The longitudinal force that the **rail exerts on the wheel**,
        positive **in the direction of travel** -- the traction force.  It
        has the sign of the creepage: F > 0 for gamma > 0 (driving: the wheel
        slips backwards over the rail, friction pushes it forwards).  The
        rail receives -F.  With ``F_lin = G a b C11 gamma`` and
        ``beta = |F_lin|/(mu N)``: ``F = F_lin (1 - beta/3 + beta^2/27)`` for
        beta <= 3, ``F = mu N sign(gamma)`` beyond.

    Notes
    -----
    Arguments broadcast together (7 values: ~40 us CPU time with ``c11``
    given, ~90 us without -- pass the table's C11 in a time loop).  The
    compiled kernels take :func:`creep_force_kernel`, the same law.

    References
    ----------
    Kalker (1990) Table E.3; Shen, Hedrick & Elkins (1983); docs/model.md
    section 3.
    """
    return creep_force_and_derivative(creepage, normal_force, a, b, contact,
                                      c11)[0]


def creep_force_derivative(creepage, normal_force, a, b, contact: Contact,
                           c11=None):
    """Derivative dF/dgamma of :func:`creep_force`, N (per unit creepage).

    ``G a b C11 (1 - beta/3)^2`` for beta <= 3, 0 beyond and without
    contact; at fixed N, a, b.  Parameters as :func:`creep_force`.
    """
    return creep_force_and_derivative(creepage, normal_force, a, b,
                                      contact, c11)[1]


def creepage_from_force(force, normal_force, a, b, contact: Contact,
                        c11=None):
    """Creepage that gives a creep force (inverse of :func:`creep_force`).

    Parameters
    ----------
    force : float or array_like, N
        Force of the rail on the wheel in the travel direction (e.g. the
        steady traction force T/R); |force| < mu N.
    normal_force, a, b, contact, c11
        As in :func:`creep_force`; N > 0 and a, b > 0 required.

    Returns
    -------
    float or ndarray, -
        ``gamma = sign(F) 3 mu N (1 - (1 - |F|/(mu N))^(1/3)) / (G a b C11)``
        (from ``F = mu N (1 - (1 - beta/3)^3)``).

    Raises
    ------
    ValueError
        If |force| >= mu N (full sliding: no unique creepage) or there is no
        contact.
    """
    c = _contact(contact)
    f = _finite(force, "force")
    _, k, lim = _creep_prepare(0.0, normal_force, a, b, c, c11)
    if not ((lim > 0.0) & (k > 0.0)).all():
        raise ValueError("creepage_from_force needs contact: normal_force, "
                         "a and b must be positive")
    if not (np.abs(f) < lim).all():
        raise ValueError("|force| must be below the friction limit mu N "
                         "(full sliding has no unique creepage)")
    beta = 3.0 * (1.0 - np.cbrt(1.0 - np.abs(f) / lim))
    return _out(np.asarray(np.sign(f) * beta * lim / k))
