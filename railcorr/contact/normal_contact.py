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

from railcorr.contact._checks import (_contact, _finite, _out, _positive,
                                     _radius, _wheel_radius)
from railcorr.contact.kalker import kalker_c11
from railcorr.params import Contact

__all__ = [
    "HertzCoefficients", "HertzResult", "HertzTable",
    "effective_modulus", "shear_modulus",
    "curvature_sum_along", "curvature_sum_across", "floor_curvature",
    "hertz_coefficients", "hertz_curvatures", "hertz", "hertz_constant",
    "force_from_approach", "hertz_stiffness",
]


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
