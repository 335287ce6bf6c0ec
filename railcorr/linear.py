"""Linear frequency-domain growth-rate model (Frederick; Hempelmann & Knothe).

The time-domain model (:func:`railcorr.passage.simulate`) is the truth but
costs seconds per case.  Linearised about the static, steady-creep state,
the same physics gives the wear of one passage per unit roughness amplitude
in closed form, wavelength by wavelength: a *moving-irregularity* model in
which the wheel stands at a position ``x_p`` of a sleeper bay and the
roughness ``r(x) = Re[r^ e^{ikx}]`` runs under it at the train speed ``v``
(excitation at ``omega = k v``, time dependence ``e^{i omega t}``, as in
:mod:`railcorr.track`).  Every term below is the linearisation of a term of
:mod:`railcorr.passage` (same signs: displacements positive downward,
roughness positive up, ``x`` in the direction of travel, creep force ``F`` of
the rail on the wheel positive forward).

Operating point (the passage's start state)
-------------------------------------------
``N0 = P0`` (half the axle load), ``F0 = T/R`` (traction per wheel),
``a0 = alpha(kappa0) N0^{1/3}``, ``b0 = beta(kappa0) N0^{1/3}``,
``kappa0 = 1/R``, ``gamma0`` from :func:`railcorr.contact.creepage_from_force`,
``delta0 = (N0/C_H)^{2/3}``.

Linearised equations (hats: complex amplitudes per unit ``r^``)
----------------------------------------------------------------
Contact filter (:func:`railcorr.roughness.patch_filter`: parabolic weight
over ``|xi| <= a``; its transfer is real).  The patch size changes with
``N``, but that changes the filtered roughness only at second order:

.. math::

    \\tilde r = H_f(k a_0)\\, r, \\quad H_f(q) = 3(\\sin q - q\\cos q)/q^3,
    \\qquad \\hat\\kappa = -\\tilde r'' = k^2 \\tilde r
    \\ \\ (\\texttt{roughness\\_curvature}).

Hertz, linearised (``k_H = 1.5 C_H delta0^{1/2}``; the curvature term only
with ``curvature_in_stiffness``):

.. math::

    \\hat N = k_H\\,(\\hat z - \\hat w + \\tilde r)
    + N_0\\,\\frac{\\partial \\ln C_H}{\\partial\\kappa}\\,\\hat\\kappa .

Wheel (mass ``m``; rotor ``J`` at constant torque):

.. math::

    -m\\omega^2 \\hat z = -\\hat N, \\qquad
    i\\omega J\\,\\hat\\Omega = -R\\,\\hat F .

Track at the wheel, from the FE model with the passage's load vector
``N_w N - h N_psi F`` (vertical force and the moment of the creep force's
reaction about the neutral axis); ``A`` are the receptances at ``x_p``
(``ww``: displacement per force, m/N; ``wp = pw``: displacement per moment
= rotation per force, 1/N; ``pp``: rotation per moment, 1/(N m)), with the
in-element static flexibility ``g_el`` of the passage's enrichment added to
``A_ww``:

.. math::

    \\hat w = A_{ww}\\hat N - h A_{w\\psi}\\hat F, \\qquad
    \\hat\\psi = A_{\\psi w}\\hat N - h A_{\\psi\\psi}\\hat F .

Creepage with the rail-head surface velocity ``u_s' = h psi'``, and the
creep law (Kalker + Shen-Hedrick-Elkins of :mod:`railcorr.contact`) at the
operating point, ``F = F(gamma, N, kappa)``:

.. math::

    \\hat\\gamma = \\frac{R\\hat\\Omega + i\\omega h\\hat\\psi}{v},
    \\qquad
    \\hat F = F_\\gamma\\hat\\gamma + F_N\\hat N + F_\\kappa\\hat\\kappa,

with ``F_gamma = G a b C11 (1 - beta/3)^2``,
``F_N = (2/3) F_gamma gamma0 / N0 + mu (beta^2/3 - 2 beta^3/27)`` (patch
``~ N^{1/3}`` and the friction limit ``mu N``),
``F_kappa = F_gamma gamma0 d ln(alpha beta C11)/d kappa``.  Eliminating
``z``, ``w``, ``Omega``, ``psi`` leaves two equations for ``N^``, ``F^``:

.. math::

    \\left[1 + k_H\\left(A_{ww} - \\frac{1}{m\\omega^2}\\right)\\right]\\hat N
    - k_H h A_{w\\psi}\\hat F = k_H \\tilde r + C_\\kappa \\hat\\kappa,

    -\\left[F_N + \\frac{i\\omega h}{v} F_\\gamma A_{\\psi w}\\right]\\hat N
    + \\left[1 + \\frac{F_\\gamma}{v}\\left(\\frac{R^2}{i\\omega J}
    + i\\omega h^2 A_{\\psi\\psi}\\right)\\right]\\hat F = F_\\kappa\\hat\\kappa .

Wear, Eq. (8) linearised: the depth rate
``D = (2 C_w/(pi rho)) F gamma (1 - R r~'') / b`` (``v_c = v/(1 - R r~'')``,
``b = beta(kappa) N^{1/3}``) gives

.. math::

    \\frac{\\hat D}{D_0} = \\frac{\\hat F}{F_0} + \\frac{\\hat\\gamma}{\\gamma_0}
    - \\frac{\\hat N}{3N_0} - \\frac{\\partial\\ln\\beta}{\\partial\\kappa}
    \\hat\\kappa + R k^2 \\tilde r ,

the last term with ``contact_speed``.  The passage's centred mean over
``n = averaging_window/dt`` samples multiplies by
``M(omega) = (1/n) sum_{j=-lo}^{hi} e^{i omega j dt}``
(``lo = (n-1)//2``, ``hi = n-1-lo``).  The depth of the instant at which
the wear centre ``x + R r~' + e`` passes a rail point is put there; with the
wheel standing still the steady depth ``D0`` is uniform, so the shifts
``R r~'`` and ``e^`` move a constant and act only at second order, and the
steady Carter offset ``e0 = c(F0/(mu N0)) a0`` (:func:`railcorr.wear.wear_offset`)
is a pure delay.  The wear transfer, depth worn per passage per unit
roughness amplitude, is

.. math::

    W(k, x_p) = \\frac{\\Delta\\hat r}{\\hat r}
    = D_0\\,\\frac{\\hat D}{D_0}\\,M(kv)\\,e^{-ik e_0} .

The new profile ``r - n Delta r`` has the amplitude ``(1 - n W) r^``: the
band grows where ``Re W < 0`` (wear in the troughs) and decays where
``Re W > 0``.

Discrete supports: the bay, its mean and its sidebands
------------------------------------------------------
``W(k, x_p)`` is computed at ``n_positions`` load positions equally spaced
over the centre bay of the model, from the centre sleeper (``x_p = x_c +
p s / P``).  A wheel rolling over the bay meets ``W(k, x)`` periodic in
``x``; with the bay harmonics

.. math::

    W(k, x) = \\sum_m W_m(k)\\, e^{2\\pi i m (x - x_c)/s}, \\qquad
    W_m = \\frac{1}{P}\\sum_p W(k, x_p)\\, e^{-2\\pi i m p/P},

the roughness component at ``k`` is worn in place by the bay mean
``W_0 = W_bar = <W>_p`` (the complex ``transfer`` of :func:`wear_transfer`:
what a wheel passing uniformly sees to first order), and the harmonics
``m != 0`` put wear at the sidebands ``k + 2 pi m / s``, incoherent with
the roughness there.  On the Silent Track the rotation transfer ``A_wpsi``
changes sign across the bay, the u_s term of the creepage with it, and
``|W_bar|`` is some 40 dB below ``|W|``: the wear of a passage is almost all
sidebands, which is why

- band spectra (:func:`wear_spectrum`) put each harmonic in the band that
  holds its wavenumber, weighted by the roughness it comes from, and
- the growth of a band over a year (:func:`growth_rate`) is
  ``|1 - n W_0|^2`` for the band's own content plus ``n^2 |W_m|^2`` of the
  sidebands that land in it -- second order in ``n W``, but dominant.

The moving wheel (optional, ``harmonics=M``)
--------------------------------------------
The frozen positions above treat every sideband at the roughness's
frequency.  In the moving-mass model the wheel meets the bay at
``Omega = 2 pi v / s`` and the sideband ``l`` oscillates at
``omega + l Omega``.  ``harmonics=M`` solves the harmonic balance of that
periodically time-varying system for ``|l| <= M``: ``w_l = sum_m
A_{l-m}(omega_m) N_m`` with ``A_j`` the bay harmonics of the receptance,
the same for the rotation, ``psi_dot_l = sum_m i omega_m A^psi_{l-m}
(omega_m) (...)_m``.  What neither form includes is the convection of the
track's response behind the moving load (a first-order correction in ``v``
diverges near the lightly damped pinned-pinned waves).

Validation (notebook 06, tests/test_linear.py)
-----------------------------------------------
- Wheel standing still: :func:`railcorr.passage.simulate` with
  ``fixed_load_x_m`` (the passage's moving-irregularity mode) gives the
  transfer of :func:`transfer_by_position` within 0.05 dB and 0.1 degree
  at 20-80 mm (0.3 dB next to the contact filter's zero at 10 mm), every
  term and switch included.
- Moving wheel, small roughness (the initial spectrum 40 dB down, 4
  profiles x 20 bays of the 50-bay model, the linear wear field computed
  for the same profiles): in the bands whose transfer is within 10 dB of
  the largest the frozen model agrees with the time domain within 0.8 dB
  for passenger at 130 and 80 km/h and freight at 130 km/h; for freight at
  80 km/h within 0.5 dB except the 63 mm band (1.5 dB low, at the edge of
  the 10 dB window).  The long waves (63-100 mm) come out 1-2 dB low; the
  harmonic balance recovers them at 80 km/h but over-predicts the
  pinned-pinned band by 2-3 dB.  At 10 mm, next to the contact filter's
  zero and 30-40 dB below the peak, the time domain is 1-9 dB higher.

References
----------
.. [1] C.O. Frederick, "A rail corrugation theory", Proc. Int. Symp.
   Contact Mechanics and Wear of Rail/Wheel Systems II, Kingston RI, 1986.
.. [2] K. Hempelmann, K. Knothe, "An extended linear model for the
   prediction of short pitch corrugation", Wear 191 (1996) 161-169.
.. [3] The paper, Sects. 4, 6 (Eq. 8); docs/model.md Sects. 3, 5, 9;
   :mod:`railcorr.passage` for every sign and convention.
"""

from __future__ import annotations

import collections
import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from railcorr import _banded
from railcorr import checks
from railcorr import contact as hz
from railcorr import params
from railcorr import passage as psg
from railcorr import roughness as rough
from railcorr import track as trk
from railcorr import wear as wr
from railcorr.params import (CONTACT, WEAR, Contact, Track, Traffic, Wear,
                             Wheelset, kmh)

__all__ = ["Receptances", "OperatingPoint", "receptances", "operating_point",
           "bay_positions", "fixed_load_check",
           "wear_transfer", "transfer_by_position", "band_transfer",
           "wear_spectrum", "transfer_terms", "growth_rate", "sweep",
           "time_domain_transfer", "compare_time_domain", "read_comparison",
           "PAPER_CASES", "COMPARISON_NAME", "FULL_COMPARISON"]

# --------------------------------------------------------------------------
# Track receptances at the wheel, several positions across a bay
# --------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Receptances:
    """Track receptances at positions across the centre bay of the model.

    Attributes
    ----------
    freqs_hz : numpy.ndarray, Hz, (n_f,)
    positions_m : numpy.ndarray, m, (n_p,)
        Distance of each load position from the centre sleeper, in the
        direction of travel (0 = above the sleeper, ``s/2`` = midspan).
    x_m : numpy.ndarray, m, (n_p,)
        The same positions as model coordinates.
    ww : numpy.ndarray, complex, m/N, (n_f, n_p)
        Rail displacement per vertical force (both downward) at the point.
    wp : numpy.ndarray, complex, 1/N, (n_f, n_p)
        Rail displacement per unit moment on the section rotation ``psi``
        (by reciprocity also rotation per unit force).
    pw : numpy.ndarray, complex, 1/N, (n_f, n_p)
        Rotation per unit vertical force (equal to ``wp``; kept separate as
        a check of reciprocity).
    pp : numpy.ndarray, complex, 1/(N m), (n_f, n_p)
        Rotation per unit moment.
    g_el : numpy.ndarray, m/N, (n_p,)
        In-element static flexibility at each position (the passage's
        enrichment, ``Numerics.enrich_elements``); not included in ``ww``.
    """

    freqs_hz: np.ndarray
    positions_m: np.ndarray
    x_m: np.ndarray
    ww: np.ndarray
    wp: np.ndarray
    pw: np.ndarray
    pp: np.ndarray
    g_el: np.ndarray


def _check_positions(n_positions) -> int:
    return checks.whole("n_positions", n_positions, 1, 64)


def bay_positions(track: Track, n_positions: int = 8):
    """Load positions from the centre sleeper across its bay, m.

    The bay is the one from the centre sleeper to the next (its actual
    length on an irregular track).

    Returns
    -------
    offsets, x : numpy.ndarray, m
        Distances from the centre sleeper (``j s / n_positions``) and the
        same positions as model coordinates.
    """
    n_positions = _check_positions(n_positions)
    model = trk.build(track)
    c = model.centre_sleeper_index
    s = float(model.sleeper_x[c + 1] - model.sleeper_x[c])
    offsets = s * np.arange(n_positions) / n_positions
    return offsets, model.centre_sleeper_x + offsets


def receptances(track: Track, freqs_hz, n_positions: int = 8
                ) -> Receptances:
    """Direct and rotation receptances at ``n_positions`` across a bay.

    The load positions are ``x_c + j s / n_positions``, ``j = 0 ..
    n_positions - 1``, from the centre sleeper ``x_c`` of the FE model of
    :mod:`railcorr.track` (the same model, mesh and boundary conditions the
    passage runs on).  At each position a unit vertical force (load vector
    ``N_w``) and a unit moment on the section rotation (``N_psi``) are
    applied and the displacement ``w = N_w . u`` and rotation
    ``psi = N_psi . u`` read there.

    Parameters
    ----------
    track : railcorr.params.Track
    freqs_hz : array_like, Hz
        Frequencies (finite, > 0).
    n_positions : int
        Positions per bay, 1-64 (default 8).

    Returns
    -------
    Receptances

    Notes
    -----
    The model outside the centre bay is condensed exactly onto it per
    frequency, then the bay is solved for all loads at once
    (:meth:`railcorr.track.TrackModel.solve`: unpivoted symmetric
    elimination along the band from both rail ends, compiled with numba;
    a frequency with a small pivot is redone with a pivoted banded LU of
    the whole model).  Cost: ~0.03 ms per frequency for the 50-bay model.
    """
    n_positions = _check_positions(n_positions)
    f = _banded.check_freqs(freqs_hz)
    model = trk.build(track)
    offsets, xs = bay_positions(track, n_positions)
    dofs, nw, npsi = model.rail_shape(xs)
    n = model.n_dof
    B = np.zeros((n, 2 * n_positions))
    for j in range(n_positions):
        np.add.at(B[:, j], dofs[j], nw[j])
        np.add.at(B[:, n_positions + j], dofs[j], npsi[j])
    kl = model.bandwidth
    valid = dofs[dofs >= 0]
    lo = max(0, int(valid.min()) - kl)
    hi = min(n - 1, int(valid.max()) + kl)
    u = model.solve(2.0 * np.pi * f, B, window=(lo, hi))
    # shape matrices of the outputs on the window rows
    Sw = np.zeros((hi - lo + 1, n_positions))
    Sp = np.zeros_like(Sw)
    for j in range(n_positions):
        ok = dofs[j] >= 0
        np.add.at(Sw[:, j], dofs[j][ok] - lo, nw[j][ok])
        np.add.at(Sp[:, j], dofs[j][ok] - lo, npsi[j][ok])
    uf, um = u[:, :, :n_positions], u[:, :, n_positions:]
    ww = np.einsum("frj,rj->fj", uf, Sw)
    pw = np.einsum("frj,rj->fj", uf, Sp)
    wp = np.einsum("frj,rj->fj", um, Sw)
    pp = np.einsum("frj,rj->fj", um, Sp)
    g_el = psg.element_flexibility(model, np.asarray(xs, dtype=float))
    return Receptances(freqs_hz=f, positions_m=offsets, x_m=xs, ww=ww, wp=wp,
                       pw=pw, pp=pp, g_el=np.asarray(g_el, dtype=float))


_MEMO: "collections.OrderedDict" = collections.OrderedDict()
_MEMO_SIZE = 32


def _receptances_at(track, freqs, n_positions):
    """:func:`receptances` at ``freqs`` (any shape), memoised.

    The exact receptances at exactly the frequencies asked for (a cached
    grid with interpolation was tried and refused: the point-supported
    rail has nearly undamped modes -- pinned-pinned modes have their nodes
    on the pads -- near which no grid interpolates, up to 0.6 dB in a
    band).  The last :data:`_MEMO_SIZE` requests are kept, keyed by the
    (frozen) track, the positions and the frequencies, so a spectrum asked
    for again at the same speed costs nothing.
    """
    f = np.asarray(freqs, dtype=float)
    key = (track, int(n_positions), f.shape, f.tobytes())
    hit = _MEMO.get(key)
    if hit is not None:
        _MEMO.move_to_end(key)
        return hit
    rec = receptances(track, f.ravel(), n_positions)
    shape = f.shape + (rec.positions_m.size,)
    out = Receptances(freqs_hz=f, positions_m=rec.positions_m, x_m=rec.x_m,
                      ww=rec.ww.reshape(shape), wp=rec.wp.reshape(shape),
                      pw=rec.pw.reshape(shape), pp=rec.pp.reshape(shape),
                      g_el=rec.g_el)
    _MEMO[key] = out
    while len(_MEMO) > _MEMO_SIZE:
        _MEMO.popitem(last=False)
    return out


# --------------------------------------------------------------------------
# Operating point and the contact derivatives
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class OperatingPoint:
    """The static, steady-creep state and the derivatives about it.

    Attributes
    ----------
    normal_force, creep_force : float, N
        ``N0`` (static wheel load) and ``F0`` (traction per wheel).
    creepage : float, -
        ``gamma0``, from :func:`railcorr.contact.creepage_from_force`.
    a, b : float, m
        Patch semi-axes along and across the rail.
    c11 : float, -
    approach : float, m
        ``delta0 = (N0/C_H)^(2/3)``.
    hertz_stiffness : float, N/m
        ``k_H = 1.5 C_H delta0^(1/2)``.
    dF_dgamma, dF_dN, dF_dkappa : float, N, -, N m
        Partial derivatives of the creep force (at fixed N and curvature;
        fixed creepage and curvature; fixed creepage and N).
    dlnb_dkappa, dlna_dkappa, dlnch_dkappa : float, m
        ``d ln(beta)/d kappa``, ``d ln(alpha)/d kappa``,
        ``d ln(C_H)/d kappa`` at the nominal curvature ``1/R``.
    traction_ratio : float, -
        ``F0 / (mu N0)``.
    """

    normal_force: float
    creep_force: float
    creepage: float
    a: float
    b: float
    c11: float
    approach: float
    hertz_stiffness: float
    dF_dgamma: float
    dF_dN: float
    dF_dkappa: float
    dlnb_dkappa: float
    dlna_dkappa: float
    dlnch_dkappa: float
    traction_ratio: float


@functools.lru_cache(maxsize=256)
def operating_point(wheelset: Wheelset, contact: Contact = CONTACT,
                    traction_force: float | None = None) -> OperatingPoint:
    """The passage's start state and the contact derivatives about it.

    Parameters
    ----------
    wheelset : railcorr.params.Wheelset
    contact : railcorr.params.Contact
    traction_force : float, N, optional
        Traction per wheel; default ``wheelset.traction_per_wheel``.

    Returns
    -------
    OperatingPoint
    """
    n0 = wheelset.static_load
    mu = contact.friction
    f0 = float(checks.number(
        "traction_force (below the friction limit mu N)",
        wheelset.traction_per_wheel if traction_force is None
        else traction_force, 0.0, mu * n0, hi_open=True, unit="N"))
    k0 = 1.0 / wheelset.wheel_radius
    ky = hz.curvature_sum_across(contact)
    co = hz.hertz_coefficients(k0, ky, contact)
    a0 = float(co.alpha) * n0 ** (1 / 3)
    b0 = float(co.beta) * n0 ** (1 / 3)
    c11 = float(co.c11)
    ch = float(co.hertz_constant)
    delta0 = (n0 / ch) ** (2 / 3)
    k_h = 1.5 * ch * math.sqrt(delta0)
    if f0 > 0:
        gamma0 = float(hz.creepage_from_force(f0, n0, a0, b0, contact,
                                              c11=c11))
    else:
        gamma0 = 0.0
    _, f_gam = hz.creep_force_and_derivative(gamma0, n0, a0, b0, contact,
                                             c11=c11)
    f_gam = float(f_gam)
    kc = hz.shear_modulus(contact) * a0 * b0 * c11
    beta = kc * gamma0 / (mu * n0)
    f_n = (2.0 / 3.0) * f_gam * gamma0 / n0 + mu * (beta**2 / 3
                                                    - 2 * beta**3 / 27)
    # curvature derivatives of the Hertz coefficients (central, relative)
    eps = 1e-4
    cp = hz.hertz_coefficients(k0 * (1 + eps), ky, contact)
    cm = hz.hertz_coefficients(k0 * (1 - eps), ky, contact)

    def dln(attr):
        return float((math.log(getattr(cp, attr)) - math.log(getattr(cm, attr)))
                     / (2 * eps * k0))

    dlna, dlnb, dlnc = dln("alpha"), dln("beta"), dln("c11")
    dlnch = -1.5 * dln("gamma")
    f_k = f_gam * gamma0 * (dlna + dlnb + dlnc)
    return OperatingPoint(
        normal_force=n0, creep_force=f0, creepage=gamma0, a=a0, b=b0,
        c11=c11, approach=delta0, hertz_stiffness=k_h, dF_dgamma=f_gam,
        dF_dN=float(f_n), dF_dkappa=float(f_k), dlnb_dkappa=dlnb,
        dlna_dkappa=dlna, dlnch_dkappa=dlnch,
        traction_ratio=f0 / (mu * n0))


# --------------------------------------------------------------------------
# The transfer
# --------------------------------------------------------------------------

def _check_speed(speed_kmh) -> float:
    return kmh(checks.number("speed_kmh", speed_kmh, 0, 500, lo_open=True,
                             unit="km/h"))


def _check_wavelengths(wavelengths_m) -> np.ndarray:
    if wavelengths_m is None:
        return rough.bands(0.010, 0.100)["centre_m"].to_numpy()
    return checks.array("wavelengths_m", wavelengths_m, 0.002, 2.0, unit="m",
                        what="wavelengths")


def _check_numerics(numerics):
    return checks.instance("numerics", numerics, psg.Numerics)


def _check_harmonics(harmonics):
    if harmonics is None:
        return None
    return checks.whole("harmonics (None: frozen positions)", harmonics, 0,
                        12)


def _averaging_factor(omega, numerics):
    """Transfer of the passage's centred moving mean over 0.2 ms."""
    dt = numerics.dt
    n = max(1, int(round(numerics.averaging_window / dt)))
    lo = (n - 1) // 2
    j = np.arange(-lo, n - lo)
    return np.exp(1j * np.multiply.outer(omega, j) * dt).mean(axis=-1)


def _offset(numerics, op, contact):
    """Steady wear-centre offset from the contact centre, m."""
    return float(wr.wear_offset(numerics.wear_offset, np.array([op.a]),
                                np.array([op.creep_force]),
                                np.array([op.normal_force]),
                                contact.friction)[0])


def _inputs(k, op, numerics):
    """Filtered roughness and curvature per unit roughness amplitude."""
    rt = rough.patch_transfer(k * op.a)
    kap = k**2 * rt if numerics.roughness_curvature else 0.0 * rt
    return rt, kap


def _wear_terms(k_l, n_hat, f_hat, g_hat, rt, kap, centre, op, numerics,
                wear, contact, om_l, R):
    """Linearised Eq. 8 per harmonic; ``centre`` marks the roughness's own."""
    n0, f0, g0 = op.normal_force, op.creep_force, op.creepage
    c_w = 2.0 * wear.coefficient / (math.pi * wear.rail_density)
    d0 = c_w * f0 * g0 / op.b
    terms = {
        "creep_force": c_w * g0 / op.b * f_hat,
        "creepage": c_w * f0 / op.b * g_hat,
        "patch_width": -d0 * (n_hat / (3 * n0)
                              + centre * op.dlnb_dkappa * kap),
        "contact_speed": centre * (d0 * R * k_l**2 * rt
                                   if numerics.contact_speed else 0.0 * rt)
        * np.ones_like(n_hat),
    }
    delay = (_averaging_factor(om_l, numerics)
             * np.exp(-1j * k_l * _offset(numerics, op, contact)))
    return {key: val * delay for key, val in terms.items()}


def _solve(k, speed, rec, track, wheelset, op, numerics, wear, contact):
    """Frozen-position solution per unit roughness amplitude.

    ``rec`` holds receptances at ``f = k v / 2 pi``, arrays (n_k, n_p).
    Returns a dict of (n_k, n_p) arrays: ``W`` (wear, m/m), ``N`` (N/m),
    ``F`` (N/m), ``gamma`` (1/m), ``filtered`` (-) and the wear ``terms``.
    """
    k = np.asarray(k, dtype=float)[:, None]
    v = speed
    om = k * v
    m = wheelset.wheel_mass
    J = wheelset.wheel_inertia
    R = wheelset.wheel_radius
    h = track.rail.head_height if numerics.rail_surface_velocity else 0.0
    a_ww = rec.ww + (rec.g_el[None, :] if numerics.enrich_elements else 0.0)
    a_wp, a_pw, a_pp = rec.wp, rec.pw, rec.pp
    rt, kap = _inputs(k, op, numerics)
    c_kap = (op.normal_force * op.dlnch_dkappa
             if numerics.curvature_in_stiffness else 0.0)
    kh = op.hertz_stiffness
    fg, fn, fk = op.dF_dgamma, op.dF_dN, op.dF_dkappa
    # the 2 x 2 system for N^, F^
    a11 = 1.0 + kh * (a_ww - 1.0 / (m * om**2))
    a12 = -kh * h * a_wp
    b1 = kh * rt + c_kap * kap
    a21 = -(fn + 1j * om * h / v * fg * a_pw)
    a22 = 1.0 + fg / v * (R**2 / (1j * om * J) + 1j * om * h**2 * a_pp)
    b2 = fk * kap
    det = a11 * a22 - a12 * a21
    n_hat = (b1 * a22 - a12 * b2) / det
    f_hat = (a11 * b2 - a21 * b1) / det
    omega_hat = -R * f_hat / (1j * om * J)
    psi_hat = a_pw * n_hat - h * a_pp * f_hat
    g_hat = (R * omega_hat + 1j * om * h * psi_hat) / v
    terms = _wear_terms(k, n_hat, f_hat, g_hat, rt, kap, 1.0, op, numerics,
                        wear, contact, om[:, 0][:, None], R)
    W = sum(terms.values())
    return {"W": W, "N": n_hat, "F": f_hat, "gamma": g_hat,
            "filtered": rt * np.ones_like(n_hat), "terms": terms}


def _solve_harmonic(k, speed, track, wheelset, op, numerics, wear, contact,
                    n_harm, n_positions):
    """Harmonic balance of the periodically time-varying (moving) system.

    The wheel moving at ``v`` meets the bay's receptances periodically, at
    ``Omega = 2 pi v / s``; the response to the roughness at ``k`` then
    holds the harmonics ``k_l = k + 2 pi l / s`` (frequency
    ``omega_l = omega + l Omega``), ``|l| <= n_harm``.  The track at the
    contact point is the Fourier series over the bay of the frozen
    receptance, each harmonic of the force seeing it at its own frequency:
    ``w_l = sum_m A_{l-m}(omega_m) N_m`` (and ``psi_dot_l = sum_m i omega_m
    A^psi_{l-m}(omega_m) (...)_m``).  The convection of the track's
    response behind the moving load is not included.

    Returns ``(W, k_l)``, (n_k, 2 n_harm + 1) each: wear harmonics per unit
    roughness amplitude and their wavenumbers.
    """
    k = np.asarray(k, dtype=float)
    s = track.sleeper.spacing
    H = 2 * n_harm + 1
    ls = np.arange(-n_harm, n_harm + 1)
    kl = k[:, None] + 2.0 * np.pi * ls[None, :] / s
    ok = kl > 0
    klc = np.where(ok, kl, 2.0 * np.pi)
    om = klc * speed
    rec = _receptances_at(track, om / (2.0 * np.pi), n_positions)
    ww = rec.ww + (rec.g_el if numerics.enrich_elements else 0.0)
    P = n_positions
    Aww, Awp, Apw, App = (np.fft.fft(a, axis=-1) / P
                          for a in (ww, rec.wp, rec.pw, rec.pp))
    m_w = wheelset.wheel_mass
    J = wheelset.wheel_inertia
    R = wheelset.wheel_radius
    h = track.rail.head_height if numerics.rail_surface_velocity else 0.0
    v = speed
    kh, fg, fn, fk = op.hertz_stiffness, op.dF_dgamma, op.dF_dN, op.dF_dkappa
    j = (ls[:, None] - ls[None, :]) % P
    src = np.broadcast_to(np.arange(H)[None, :], (H, H))

    def coupling(A):                      # (n_k, l, m) = A_{l-m}(omega_m)
        return A[:, src, j]

    cww, cwp, cpw, cpp = (coupling(A) for A in (Aww, Awp, Apw, App))
    eye = np.eye(H)[None]
    om_l = om[:, :, None]
    om_m = om[:, None, :]
    NN = eye * (1.0 - kh / (m_w * om_l**2)) + kh * cww
    NF = -kh * h * cwp
    FN = -eye * fn - (fg * h / v) * 1j * om_m * cpw
    FF = eye * (1.0 + fg * R**2 / (1j * om_l * J * v)) \
        + (fg * h**2 / v) * 1j * om_m * cpp
    pair = ok[:, None, :] & ok[:, :, None]
    for A in (NN, NF, FN, FF):
        A[~pair] = 0.0
    for A in (NN, FF):
        diag = np.einsum("kll->kl", A)
        diag[~ok] = 1.0
    system = np.block([[NN, NF], [FN, FF]])
    rt, kap = _inputs(k, op, numerics)
    c_kap = (op.normal_force * op.dlnch_dkappa
             if numerics.curvature_in_stiffness else 0.0)
    rhs = np.zeros((k.size, 2 * H), dtype=complex)
    rhs[:, n_harm] = kh * rt + c_kap * kap
    rhs[:, H + n_harm] = fk * kap
    u = np.linalg.solve(system, rhs[..., None])[..., 0]
    n_hat, f_hat = u[:, :H], u[:, H:]
    omega_hat = -R * f_hat / (1j * om * J)
    psid = (np.einsum("klm,km->kl", cpw * 1j * om_m, n_hat)
            - h * np.einsum("klm,km->kl", cpp * 1j * om_m, f_hat))
    g_hat = (R * omega_hat + h * psid) / v
    centre = (ls == 0).astype(float)[None, :]
    terms = _wear_terms(klc, n_hat, f_hat, g_hat, rt[:, None], kap[:, None],
                        centre, op, numerics, wear, contact, om, R)
    W = sum(terms.values())
    W[~ok] = 0.0
    return W, kl


def _case(track, wheelset, speed_kmh, contact, wear, traction_force,
          n_positions, numerics):
    """Validated inputs of one (track, wheelset, speed) case."""
    checks.instance("track", track, Track)
    checks.instance("wheelset", wheelset, Wheelset)
    checks.instance("contact", contact, Contact)
    checks.instance("wear", wear, Wear)
    speed = _check_speed(speed_kmh)
    n_positions = _check_positions(n_positions)
    numerics = _check_numerics(numerics)
    op = operating_point(wheelset, contact, None if traction_force is None
                         else float(traction_force))
    return speed, n_positions, numerics, op


def _transfer_at(track, wheelset, speed, k, op, contact, wear, n_positions,
                 numerics):
    """The frozen solution of :func:`_solve` at wavenumbers ``k`` (1-D)."""
    rec = _receptances_at(track, k * speed / (2.0 * np.pi), n_positions)
    return _solve(k, speed, rec, track, wheelset, op, numerics, wear,
                  contact), rec


def _transfer_case(track, wheelset, speed_kmh, contact, wear,
                   traction_force, n_positions, numerics, wavelengths_m):
    """Validate one case and solve it at the wavelengths asked for.

    Returns ``(speed, wavelengths, solution, receptances)``.
    """
    speed, n_positions, numerics, op = _case(
        track, wheelset, speed_kmh, contact, wear, traction_force,
        n_positions, numerics)
    wl = _check_wavelengths(wavelengths_m)
    sol, rec = _transfer_at(track, wheelset, speed, 2.0 * np.pi / wl, op,
                            contact, wear, n_positions, numerics)
    return speed, wl, sol, rec


def _db(x):
    with np.errstate(divide="ignore"):
        return 10.0 * np.log10(x)


# --------------------------------------------------------------------------
# Public transfers
# --------------------------------------------------------------------------

def wear_transfer(track: Track, wheelset: Wheelset, speed_kmh: float, *,
                  contact: Contact = CONTACT, wear: Wear = WEAR,
                  traction_force: float | None = None, n_positions: int = 8,
                  wavelengths_m=None,
                  numerics: psg.Numerics = psg.Numerics()) -> pd.DataFrame:
    """Wear of one passage per unit roughness amplitude, by wavelength.

    Parameters
    ----------
    track : railcorr.params.Track
    wheelset : railcorr.params.Wheelset
    speed_kmh : float, km/h
        Running speed, (0, 500] km/h.
    contact : railcorr.params.Contact
    wear : railcorr.params.Wear
    traction_force : float, N, optional
        Traction per wheel, [0, mu N0); default the wheelset's.
    n_positions : int
        Load positions across the bay (1-64), from the centre sleeper.
    wavelengths_m : array_like, m, optional
        Default: the EN 15610 band centres 10-100 mm
        (:func:`railcorr.roughness.bands`); allowed 2 mm - 2 m.
    numerics : railcorr.passage.Numerics
        The passage's switches: ``rail_surface_velocity``, ``wear_offset``,
        ``roughness_curvature``, ``curvature_in_stiffness``,
        ``contact_speed``, ``enrich_elements``, ``averaging_window`` and
        ``dt`` (the 20-sample mean) act as in the passage;
        ``contact_shift`` has no first-order effect with the wheel standing
        still (module docstring); ``f_max_hz`` is ignored (the receptance
        is the exact FE one).

    Returns
    -------
    pandas.DataFrame
        Indexed by ``wavelength_m``, columns

        - ``frequency_hz`` -- ``v / lambda``;
        - ``transfer`` (complex) -- ``W_bar``, the mean over the bay
          positions of the complex transfer: depth worn per passage per
          unit roughness amplitude (m/m), the part of the wear in phase
          with the roughness at its own wavelength, for a wheel passing
          uniformly over the bay;
        - ``magnitude_db`` -- ``20 log10 |W_bar|``, dB re 1 (m/m);
        - ``phase_deg`` -- phase of ``W_bar`` (0: wear on the crests,
          decay; +-180: wear in the troughs, growth);
        - ``min_db``, ``max_db`` -- ``20 log10 |W|`` over the positions;
        - ``energy_db`` -- ``10 log10 <|W|^2>`` over the positions: the
          wear energy, coherent part plus the sidebands the bay
          variation scatters to ``k +- 2 pi m / s`` (on this track the
          sidebands dominate: ``W`` changes sign across the bay).

    Notes
    -----
    The receptances at the ``v / lambda`` asked for are computed exactly
    (~0.03 ms per frequency for the 50-bay model) and memoised per (frozen)
    track, positions and frequencies: a second call at the same speed costs
    about a millisecond.
    """
    speed, wl, sol, _ = _transfer_case(
        track, wheelset, speed_kmh, contact, wear, traction_force,
        n_positions, numerics, wavelengths_m)
    W = sol["W"]
    mean = W.mean(axis=1)
    mag = np.abs(W)
    return pd.DataFrame({
        "frequency_hz": speed / wl,
        "transfer": mean,
        "magnitude_db": 2 * _db(np.abs(mean)),
        "phase_deg": np.degrees(np.angle(mean)),
        "min_db": 2 * _db(mag.min(axis=1)),
        "max_db": 2 * _db(mag.max(axis=1)),
        "energy_db": _db(np.mean(mag**2, axis=1)),
    }, index=pd.Index(wl, name="wavelength_m"))


def transfer_by_position(track: Track, wheelset: Wheelset, speed_kmh: float,
                         *, contact: Contact = CONTACT, wear: Wear = WEAR,
                         traction_force: float | None = None,
                         n_positions: int = 8, wavelengths_m=None,
                         numerics: psg.Numerics = psg.Numerics(),
                         quantity: str = "W") -> pd.DataFrame:
    """The complex transfer at each load position of the bay.

    What :func:`railcorr.passage.simulate` with ``fixed_load_x_m`` at that
    position gives for a small sine (tests/test_linear.py).

    Parameters
    ----------
    As :func:`wear_transfer`; ``quantity`` is ``"W"`` (wear, m/m),
    ``"N"`` (normal force, N/m), ``"F"`` (creep force, N/m), ``"gamma"``
    (creepage, 1/m), ``"filtered"`` (-) or a wear term
    (``"creep_force"``, ``"creepage"``, ``"patch_width"``,
    ``"contact_speed"``), all per unit roughness amplitude.

    Returns
    -------
    pandas.DataFrame, complex
        Index ``wavelength_m``; columns the positions' distance from the
        centre sleeper (``position_m``, m).
    """
    speed, wl, sol, rec = _transfer_case(
        track, wheelset, speed_kmh, contact, wear, traction_force,
        n_positions, numerics, wavelengths_m)
    if quantity in sol["terms"]:
        data = sol["terms"][quantity]
    elif quantity in ("W", "N", "F", "gamma", "filtered"):
        data = sol[quantity]
    else:
        raise ValueError(
            f"quantity = {quantity!r} is not one of 'W', 'N', 'F', 'gamma', "
            f"'filtered', {', '.join(map(repr, sol['terms']))}")
    return pd.DataFrame(data, index=pd.Index(wl, name="wavelength_m"),
                        columns=pd.Index(rec.positions_m, name="position_m"))


def transfer_terms(track: Track, wheelset: Wheelset, speed_kmh: float, *,
                   contact: Contact = CONTACT, wear: Wear = WEAR,
                   traction_force: float | None = None, n_positions: int = 8,
                   wavelengths_m=None,
                   numerics: psg.Numerics = psg.Numerics()) -> pd.DataFrame:
    """The wear transfer split into the terms of linearised Eq. 8.

    ``W = W_F + W_gamma + W_b + W_vc``: the creep-force (``gamma0 F^``),
    creepage (``F0 gamma^``), patch-width (``-b^/b0``) and contact-speed
    (``R k^2 r~``) terms of the module docstring, each with the averaging
    and the offset delay.

    Returns
    -------
    pandas.DataFrame
        Index ``wavelength_m``; columns ``<term>_db`` (``10 log10`` of the
        bay mean of ``|term|^2``, dB re 1 (m/m)) for each term and
        ``total_db`` (of ``W``, = ``energy_db`` of :func:`wear_transfer`).
        The terms interfere, so their energies do not add up to the total.
    """
    speed, wl, sol, _ = _transfer_case(
        track, wheelset, speed_kmh, contact, wear, traction_force,
        n_positions, numerics, wavelengths_m)
    out = {f"{key}_db": _db(np.mean(np.abs(val) ** 2, axis=1))
           for key, val in sol["terms"].items()}
    out["total_db"] = _db(np.mean(np.abs(sol["W"]) ** 2, axis=1))
    return pd.DataFrame(out, index=pd.Index(wl, name="wavelength_m"))


# --------------------------------------------------------------------------
# Band spectra: sidebands put where they land
# --------------------------------------------------------------------------

def _band_nodes(centres, n_points):
    """Wavenumber midpoint nodes uniform over each band, (n_band, n_points).

    The same nodes as the sines of :func:`railcorr.roughness.synthesize`
    when ``n_points`` equals its ``n_per_band``.
    """
    lower = centres / 10.0 ** (1 / 20)
    upper = centres * 10.0 ** (1 / 20)
    k_lo, k_hi = 2 * np.pi / upper, 2 * np.pi / lower
    t = (np.arange(n_points) + 0.5) / n_points
    return k_lo[:, None] + t[None, :] * (k_hi - k_lo)[:, None]


def _check_points(n_points) -> int:
    return checks.whole("n_points", n_points, 1, 256)


def _band_index(kappa, centres):
    """Band (row of ``centres``) holding each wavenumber; -1 outside."""
    order = np.argsort(centres)[::-1]                 # longest first
    c = centres[order]
    edges = np.concatenate([[2 * np.pi / (c[0] * 10 ** (1 / 20))],
                            2 * np.pi / (c * 10 ** (-1 / 20))])
    idx = np.searchsorted(edges, kappa, side="right") - 1
    inside = (idx >= 0) & (idx < c.size)
    out = np.full(np.shape(kappa), -1)
    out[inside] = order[idx[inside]]
    return out


def _frozen_harmonics(W):
    """Bay harmonics ``W_m`` of ``W(.., x_p)`` and their orders ``m``.

    ``W_m = (1/P) sum_p W_p e^{-2 pi i m p / P}``; the Nyquist order of an
    even ``P`` is split half to ``-P/2`` and half to ``+P/2``.
    """
    P = W.shape[-1]
    Wm = np.fft.fft(W, axis=-1) / P
    m = np.fft.fftfreq(P, 1.0 / P)
    if P % 2 == 0 and P > 1:
        ny = P // 2
        Wm = np.concatenate([Wm, 0.5 * Wm[..., ny:ny + 1]], axis=-1)
        Wm[..., ny] *= 0.5
        m = np.concatenate([m, [ny]])
    return Wm, m


def _band_power(Tm, k_l, centres, power, n_points):
    """Band powers of a field with harmonics ``Tm`` at wavenumbers ``k_l``.

    ``Tm``, ``k_l`` (n_band * n_points, n_harm): per unit amplitude of the
    roughness component at node ``(band, point)``, whose band mean square
    ``power`` is spread evenly over the band's nodes.  Each harmonic lands
    in the band holding its wavenumber.  Returns ``(total, own)`` per band:
    all harmonics, and the harmonic at the roughness's own wavenumber.
    """
    n_band = centres.size
    pw = np.abs(Tm) ** 2 * (np.repeat(power, n_points) / n_points)[:, None]
    band = _band_index(k_l, centres)
    ok = band >= 0
    total = np.bincount(band[ok], weights=pw[ok], minlength=n_band)
    return total


def _field_harmonics(track, wheelset, speed, k, op, contact, wear,
                     n_positions, numerics, harmonics):
    """Wear harmonics per unit roughness at nodes ``k`` and wavenumbers."""
    s = track.sleeper.spacing
    if harmonics is None:
        sol, _ = _transfer_at(track, wheelset, speed, k, op, contact, wear,
                              n_positions, numerics)
        Wm, m = _frozen_harmonics(sol["W"])
        return Wm, k[:, None] + 2 * np.pi * m[None, :] / s, m == 0
    W, kl = _solve_harmonic(k, speed, track, wheelset, op, numerics, wear,
                            contact, harmonics, n_positions)
    ls = np.arange(-harmonics, harmonics + 1)
    return W, kl, ls == 0


def _spectrum_arg(spectrum, name):
    spec = rough.initial_spectrum() if spectrum is None else spectrum
    rough.check_spectrum(spec, name)
    centres = np.array([rough.band_centre(w) for w in spec.index])
    return spec, centres


def band_transfer(track: Track, wheelset: Wheelset, speed_kmh: float, *,
                  contact: Contact = CONTACT, wear: Wear = WEAR,
                  traction_force: float | None = None, n_positions: int = 16,
                  numerics: psg.Numerics = psg.Numerics(),
                  lambda_min_m: float = 0.010, lambda_max_m: float = 0.100,
                  n_points: int = 20) -> pd.DataFrame:
    """The wear transfer averaged over each 1/3-octave band, dB.

    Means of ``|W|^2`` over ``n_points`` wavenumbers uniform across the
    band (the sines of :func:`railcorr.roughness.synthesize` sit at the
    same nodes for ``n_points = n_per_band``) and over the bay positions.
    All of a band's wear is counted in the band here; :func:`wear_spectrum`
    puts the sidebands where they land.

    Returns
    -------
    pandas.DataFrame
        Indexed by band centre (``wavelength_m``); columns ``nominal_mm``,
        ``energy_db`` (bay and band mean of ``|W|^2``), ``coherent_db``
        (band mean of ``|W_bar|^2``), ``min_db``, ``max_db`` (band mean of
        ``|W|^2`` at the least and most wearing position), all dB re 1
        (m/m per passage), and ``re_transfer`` (band mean of ``Re W_bar``,
        m/m: negative grows).
    """
    speed, n_positions, numerics, op = _case(
        track, wheelset, speed_kmh, contact, wear, traction_force,
        n_positions, numerics)
    n_points = _check_points(n_points)
    centres = rough.bands(lambda_min_m, lambda_max_m)["centre_m"].to_numpy()
    k = _band_nodes(centres, n_points)
    sol, _ = _transfer_at(track, wheelset, speed, k.ravel(), op, contact,
                          wear, n_positions, numerics)
    W = sol["W"].reshape(k.shape + (n_positions,))
    mean = W.mean(axis=2)
    per_pos = np.mean(np.abs(W) ** 2, axis=1)             # (band, pos)
    return pd.DataFrame({
        "nominal_mm": rough.nominal_mm(centres),
        "energy_db": _db(per_pos.mean(axis=1)),
        "coherent_db": _db(np.mean(np.abs(mean) ** 2, axis=1)),
        "min_db": _db(per_pos.min(axis=1)),
        "max_db": _db(per_pos.max(axis=1)),
        "re_transfer": mean.real.mean(axis=1),
    }, index=pd.Index(centres, name="wavelength_m"))


def wear_spectrum(track: Track, wheelset: Wheelset, speed_kmh: float, *,
                  roughness: pd.Series | None = None,
                  contact: Contact = CONTACT, wear: Wear = WEAR,
                  traction_force: float | None = None,
                  n_positions: int = 16,
                  numerics: psg.Numerics = psg.Numerics(),
                  n_points: int = 20,
                  harmonics: int | None = None) -> pd.DataFrame:
    """Band spectrum of the wear of one passage over a roughness spectrum.

    The linear model's prediction of the band levels of the wear that the
    roughness causes (the time domain's wear minus the smooth rail's,
    :func:`time_domain_transfer`).  The bay variation of ``W(k, x)`` moves
    wear from ``k`` to the sidebands ``k + 2 pi m / s``: each harmonic is
    put in the band that holds its wavenumber, weighted by the roughness of
    the band it comes from (near a strong band, and where bands are narrow
    in wavenumber -- the long waves -- the neighbours' sidebands count).

    Parameters
    ----------
    roughness : pandas.Series, optional
        Band spectrum, dB re 1 um (default
        :func:`railcorr.roughness.initial_spectrum`).
    n_positions : int
        Bay positions (default 16: harmonics ``|m| <= 8`` resolved; 8
        positions change some bands by up to 1 dB, 32 by < 0.1 dB).
    n_points : int
        Wavenumbers per band.
    harmonics : int, optional
        ``None`` (default): the frozen-position harmonics of ``W``.  An
        integer ``M``: the harmonic balance of the moving system
        (:func:`_solve_harmonic`) with ``|l| <= M``, in which each sideband
        sees the receptance at its own frequency ``omega + l 2 pi v / s``
        -- better for the long waves at 80 km/h, worse near the
        pinned-pinned frequency (notebook 06 shows both).
    Others as :func:`band_transfer`.

    Returns
    -------
    pandas.DataFrame
        Indexed by band centre: ``nominal_mm``, ``roughness_db``,
        ``wear_db`` (dB re 1 um, sidebands where they land),
        ``same_band_db`` (all of a band's wear kept in it),
        ``coherent_db`` (the wear at the roughness's own wavenumbers),
        ``transfer_db`` (``wear_db - roughness_db``, dB re 1 (m/m)).
    """
    speed, n_positions, numerics, op = _case(
        track, wheelset, speed_kmh, contact, wear, traction_force,
        n_positions, numerics)
    n_points = _check_points(n_points)
    harmonics = _check_harmonics(harmonics)
    spec, centres = _spectrum_arg(roughness, "roughness")
    power = 10 ** (spec.to_numpy(dtype=float) / 10)
    k = _band_nodes(centres, n_points).ravel()
    Tm, kl, own = _field_harmonics(track, wheelset, speed, k, op, contact,
                                   wear, n_positions, numerics, harmonics)
    total = _band_power(Tm, kl, centres, power, n_points)
    per_node = np.repeat(power, n_points) / n_points
    same = np.bincount(np.repeat(np.arange(centres.size), n_points),
                       weights=per_node * np.sum(np.abs(Tm) ** 2, axis=1),
                       minlength=centres.size)
    coherent = np.bincount(np.repeat(np.arange(centres.size), n_points),
                           weights=per_node * np.sum(
                               np.abs(Tm[:, own]) ** 2, axis=1),
                           minlength=centres.size)
    out = pd.DataFrame({
        "nominal_mm": rough.nominal_mm(centres),
        "roughness_db": spec.to_numpy(dtype=float),
        "wear_db": _db(total),
        "same_band_db": _db(same),
        "coherent_db": _db(coherent),
    }, index=pd.Index(centres, name="wavelength_m"))
    out["transfer_db"] = out["wear_db"] - out["roughness_db"]
    return out


# --------------------------------------------------------------------------
# Growth of a spectrum
# --------------------------------------------------------------------------

def _traffic_list(traffic):
    if isinstance(traffic, Traffic):
        traffic = [traffic]
    try:
        traffic = list(traffic)
    except TypeError:
        traffic = []
    if not traffic or not all(isinstance(t, Traffic) for t in traffic):
        raise ValueError("traffic must be a railcorr.params.Traffic or a "
                         "non-empty list of them")
    return traffic


def _check_years(years) -> float:
    return float(checks.number("years", years, 0, 100, lo_open=True,
                               unit="years"))


def growth_rate(track: Track, traffic, *, initial: pd.Series | None = None,
                years: float = 1.0, contact: Contact = CONTACT,
                wear: Wear = WEAR, traction_force: float | None = None,
                n_positions: int = 16,
                numerics: psg.Numerics = psg.Numerics(),
                n_points: int = 20,
                harmonics: int | None = None) -> pd.DataFrame:
    """Band growth of a roughness spectrum under a traffic, linear model.

    One growth step of ``years`` (as :func:`railcorr.growth.grow` with
    ``n_steps=1``): the rail is lowered by the wear of every passage of
    every class, ``r -> r - years sum_i n_i Delta r_i``, so the roughness
    component at wavenumber ``k`` becomes

    .. math::

        G(k, x)\\,\\hat r, \\qquad
        G(k, x) = 1 - \\text{years}\\sum_i n_i\\, W_i(k, x),

    ``n_i`` the passages per year and ``W_i`` the wear transfer
    (:func:`wear_transfer`) of traffic class ``i`` at its speed, ``x`` the
    position in the bay.  The bay mean ``G_0 = 1 - years sum n_i W_bar_i``
    multiplies the component in place; the bay harmonics ``G_m``
    (``m != 0``) add wear at ``k + 2 pi m / s`` that is incoherent with the
    roughness there.  The band's mean square after the step is

    .. math::

        \\overline{r^2}_b' = \\sum_{k \\in b} |G_0(k)|^2 P(k)
        + \\sum_{k,\\, m \\ne 0:\\ k + 2\\pi m/s \\in b} |G_m(k)|^2 P(k),

    ``P(k)`` the roughness power at the band nodes (flat over each band),
    and the growth ``10 log10(r^2_b' / r^2_b)``.  To first order in ``n W``
    only ``G_0`` counts, ``-20 log10(e) n Re W_bar``: growth where
    ``Re W_bar < 0``; on the Silent Track the sideband term, second order
    in ``n W`` but with ``|W| >> |W_bar|``, dominates a year of traffic.

    Parameters
    ----------
    track : railcorr.params.Track
    traffic : railcorr.params.Traffic or list of Traffic
    initial : pandas.Series, optional
        Band spectrum (dB re 1 um, indexed by band centre);
        default :func:`railcorr.roughness.initial_spectrum`.
    years : float, year
        (0, 100].
    contact, wear, traction_force, numerics
        As :func:`wear_transfer` (``traction_force`` overrides every
        class's).
    n_positions, n_points, harmonics
        As :func:`wear_spectrum`.

    Returns
    -------
    pandas.DataFrame
        Indexed by band centre (m), columns ``nominal_mm``, ``initial_db``,
        ``after_db`` (dB re 1 um), ``growth_db_per_year`` (the growth of
        the formula above over ``years``), ``growth_coherent_db_per_year``
        (``|G_0|^2`` alone, the first-order growth), and
        ``growth_min_db_per_year``, ``growth_max_db_per_year`` (band mean
        of ``|G(k, x_p)|^2`` at the positions that give the least and the
        most: the range across the bay, as if every wheel met the track as
        it is there).
    """
    traffic = _traffic_list(traffic)
    years = _check_years(years)
    n_points = _check_points(n_points)
    n_positions = _check_positions(n_positions)
    harmonics = _check_harmonics(harmonics)
    spec, centres = _spectrum_arg(initial, "initial")
    power = 10 ** (spec.to_numpy(dtype=float) / 10)
    k = _band_nodes(centres, n_points).ravel()
    T = None
    T_pos = 0.0
    s_bay = track.sleeper.spacing
    for t in traffic:
        speed, n_positions, numerics_, op = _case(
            track, t.wheelset, t.speed_kmh, contact, wear, traction_force,
            n_positions, numerics)
        sol, _ = _transfer_at(track, t.wheelset, speed, k, op, contact, wear,
                              n_positions, numerics_)
        if harmonics is None:
            Tm, m = _frozen_harmonics(sol["W"])
            kl = k[:, None] + 2 * np.pi * m[None, :] / s_bay
            own = m == 0
        else:
            Tm, kl = _solve_harmonic(k, speed, track, t.wheelset, op,
                                     numerics_, wear, contact, harmonics,
                                     n_positions)
            own = np.arange(-harmonics, harmonics + 1) == 0
        scale = years * t.passages_per_year
        T = scale * Tm if T is None else T + scale * Tm
        T_pos = T_pos + scale * sol["W"]
    G = -T
    G[:, own] += 1.0
    after = _band_power(G, kl, centres, power, n_points)
    rows = np.repeat(np.arange(centres.size), n_points)
    per_node = np.repeat(power, n_points) / n_points
    coherent = np.bincount(rows, weights=per_node * np.abs(G[:, own][:, 0])
                           ** 2, minlength=centres.size)
    g_pos = np.abs(1.0 - T_pos) ** 2                      # (node, pos)
    per_pos = np.stack([np.bincount(rows, weights=per_node * g_pos[:, p],
                                    minlength=centres.size)
                        for p in range(g_pos.shape[1])], axis=1)
    growth = _db(after / power)
    return pd.DataFrame({
        "nominal_mm": rough.nominal_mm(centres),
        "initial_db": spec.to_numpy(dtype=float),
        "after_db": spec.to_numpy(dtype=float) + growth,
        "growth_db_per_year": growth / years,
        "growth_coherent_db_per_year": _db(coherent / power) / years,
        "growth_min_db_per_year": _db(per_pos.min(axis=1) / power) / years,
        "growth_max_db_per_year": _db(per_pos.max(axis=1) / power) / years,
    }, index=pd.Index(centres, name="wavelength_m"))


def sweep(designs, traffic, speeds_kmh=None, *, years: float = 1.0,
          initial: pd.Series | None = None, contact: Contact = CONTACT,
          wear: Wear = WEAR, traction_force: float | None = None,
          n_positions: int = 16, numerics: psg.Numerics = psg.Numerics(),
          n_points: int = 20) -> pd.DataFrame:
    """Growth rates for many track designs and speeds, as one tidy table.

    Parameters
    ----------
    designs : mapping of str to Track, or sequence of Track
        The track variants (e.g. ``dataclasses.replace`` of
        :data:`railcorr.params.SILENT_TRACK`); a sequence is labelled by
        position.
    traffic : railcorr.params.Traffic or list of Traffic
        The traffic; with ``speeds_kmh`` every class runs at each speed in
        turn (its passages unchanged).
    speeds_kmh : sequence of float, km/h, optional
        Default: each class's own speed.
    years, initial, contact, wear, traction_force, n_positions, numerics,
    n_points
        As :func:`growth_rate`.

    Returns
    -------
    pandas.DataFrame
        One row per (design, speed, band): columns ``design``,
        ``speed_kmh``, ``wavelength_m``, ``nominal_mm``,
        ``growth_db_per_year``, ``growth_coherent_db_per_year``,
        ``growth_min_db_per_year``, ``growth_max_db_per_year``.

    Notes
    -----
    Each new track costs one receptance computation (about 0.1-0.3 s for
    the 50-bay model, cached per track); each (track, speed) after that a
    few milliseconds (``benchmarks/bench_linear.py``).
    """
    if isinstance(designs, Mapping):
        items = list(designs.items())
    elif isinstance(designs, Track):
        items = [(0, designs)]
    else:
        try:
            items = list(enumerate(designs))
        except TypeError:
            items = []
    if not items or not all(isinstance(d, Track) for _, d in items):
        raise ValueError("designs must be a non-empty mapping or sequence of "
                         "railcorr.params.Track")
    traffic = _traffic_list(traffic)
    if speeds_kmh is None:
        speed_sets = [(None, traffic)]
    else:
        speeds = [_check_speed(s) for s in np.atleast_1d(speeds_kmh)]
        speed_sets = [(s * 3.6, [dataclasses.replace(t, speed=s)
                                 for t in traffic]) for s in speeds]
    frames = []
    for label, design in items:
        for speed_kmh, tr in speed_sets:
            g = growth_rate(design, tr, initial=initial, years=years,
                            contact=contact, wear=wear,
                            traction_force=traction_force,
                            n_positions=n_positions, numerics=numerics,
                            n_points=n_points)
            g = g.drop(columns=["initial_db", "after_db"]).reset_index()
            g.insert(0, "speed_kmh", float(round(
                speed_kmh if speed_kmh is not None else tr[0].speed_kmh, 9)))
            g.insert(0, "design", label)
            frames.append(g)
    return pd.concat(frames, ignore_index=True)


# --------------------------------------------------------------------------
# The time-domain reference
# --------------------------------------------------------------------------

def _predict_wear(x, kap, amp, phase, Tm, kl, block=256):
    """Wear field ``Re sum_j sum_l Tm_jl r^_j e^{i k_jl x}`` on a uniform ``x``.

    Block-wise angle addition, as :func:`railcorr.roughness.synthesize`:
    ``e^{ik(x_b + xi)} = e^{ik x_b} e^{ik xi}`` with the ``e^{ik xi}`` table
    shared by all blocks.
    """
    rhat = -1j * amp * np.exp(1j * phase)      # a sin(kx + p) = Re[rhat e^ikx]
    kk = kl.ravel()
    coef = (Tm * rhat[:, None]).ravel()
    n = x.size
    dx = (x[-1] - x[0]) / (n - 1) if n > 1 else 0.0
    b = min(block, n)
    table = np.exp(1j * np.multiply.outer(dx * np.arange(b), kk))    # (b, K)
    out = np.empty(n)
    for lo in range(0, n, b):
        m = min(b, n - lo)
        c = coef * np.exp(1j * kk * x[lo])
        out[lo:lo + m] = (table[:m] @ c).real
    return out


def _linear_field(track, wheelset, speed, x, sines, op, contact, wear,
                  n_positions, numerics, harmonics, fixed_offset=None):
    """The linear model's wear field on ``x`` for one profile's sines."""
    kap, amp, phase = sines
    if fixed_offset is None:
        Tm, kl, _ = _field_harmonics(track, wheelset, speed, kap, op,
                                     contact, wear, n_positions, numerics,
                                     harmonics)
        x_ref = trk.build(track).centre_sleeper_x
        Tm = Tm * np.exp(-1j * (kl - kap[:, None]) * x_ref)
    else:
        sol, _ = _transfer_at(track, wheelset, speed, kap, op, contact, wear,
                              n_positions, numerics)
        Tm, kl = sol["W"][:, fixed_offset:fixed_offset + 1], kap[:, None]
    return _predict_wear(x, kap, amp, phase, Tm, kl)


def _time_domain_runs(track, wheelset, speed_kmh, spec, seeds, contact, wear,
                      numerics, fixed_load_x_m, bl):
    """Band powers of the roughness, the wear it causes and the smooth wear."""
    n_per_band = rough.DEFAULT_N_PER_BAND
    base = rough.synthesize(spec, length_m=track.length, seed=seeds[0],
                            n_per_band=n_per_band)
    smooth = rough.Profile(x=base.x, r=np.zeros_like(base.x))
    kw = dict(speed_kmh=speed_kmh, contact=contact, wear=wear,
              numerics=numerics, fixed_load_x_m=fixed_load_x_m)
    ref = psg.simulate(track, wheelset, smooth, **kw)
    acc = {"wear": 0.0, "rough": 0.0}
    for seed in seeds:
        prof = (base if seed == seeds[0] else
                rough.synthesize(spec, length_m=track.length, seed=seed,
                                 n_per_band=n_per_band))
        res = psg.simulate(track, wheelset, prof, **kw)
        diff = res.wear_depth - ref.wear_depth
        r_here = np.interp(res.wear_x, prof.x, prof.r)
        for key, y in (("wear", diff), ("rough", r_here)):
            acc[key] = acc[key] + 10 ** (rough.band_levels(res.wear_x, y,
                                                           **bl) / 10)
    smooth_db = rough.band_levels(ref.wear_x, ref.wear_depth, **bl)
    out = pd.DataFrame({
        "roughness_db": 10 * np.log10(acc["rough"] / len(seeds)),
        "wear_db": 10 * np.log10(acc["wear"] / len(seeds)),
        "smooth_wear_db": smooth_db})
    out.index.name = "wavelength_m"
    return out, ref.wear_x


def _linear_levels(track, wheelset, speed_kmh, spec, seeds, x, contact, wear,
                   numerics, n_positions, harmonics, bl, fixed_offset=None):
    """Band levels of the linear wear field on the same profiles, dB."""
    speed, n_positions, numerics, op = _case(
        track, wheelset, speed_kmh, contact, wear, None, n_positions,
        numerics)
    acc = 0.0
    for seed in seeds:
        sines = rough.sine_components(spec, rough.DEFAULT_N_PER_BAND, seed)
        y = _linear_field(track, wheelset, speed, x, sines, op, contact,
                          wear, n_positions, numerics, harmonics,
                          fixed_offset)
        acc = acc + 10 ** (rough.band_levels(x, y, **bl) / 10)
    return 10 * np.log10(acc / len(seeds))


def time_domain_transfer(track: Track, wheelset: Wheelset,
                         speed_kmh: float, *, level_offset_db: float = -20.0,
                         spectrum: pd.Series | None = None,
                         seeds: Sequence[int] = (0,),
                         contact: Contact = CONTACT, wear: Wear = WEAR,
                         numerics: psg.Numerics = psg.Numerics(),
                         n_positions: int = 16,
                         harmonics: int | None = None,
                         fixed_load_x_m: float | None = None,
                         lambda_min_m: float = 0.010,
                         lambda_max_m: float = 0.100) -> pd.DataFrame:
    """The time-domain model's wear caused by a small roughness, and ours.

    For each seed a profile of ``spectrum + level_offset_db`` (default the
    initial spectrum 20 dB down: small roughness) is synthesised over the
    model and one passage simulated (:func:`railcorr.passage.simulate`);
    the passage over a smooth rail is simulated once.  The smooth rail's
    sleeper-passing (parametric) wear is subtracted, so the difference is
    the response to the roughness.  Its band levels over the evaluated bays
    are compared with the linear model's wear field for *the same
    profiles* -- every sine of the profile times its transfer harmonics,
    summed on the same grid -- so the comparison carries no statistical
    scatter, only model differences (which still depend on the phases).
    Energy means over the seeds.

    Parameters
    ----------
    track, wheelset, speed_kmh, contact, wear, numerics
        As :func:`railcorr.passage.simulate`.
    level_offset_db : float, dB
        Added to every band of ``spectrum``.
    spectrum : pandas.Series, optional
        Default :func:`railcorr.roughness.initial_spectrum` over the band
        range.
    seeds : sequence of int
        Random phases of the profiles.
    n_positions, harmonics
        Of the linear prediction, as :func:`wear_spectrum`.
    fixed_load_x_m : float, m, optional
        Run the passage's moving-irregularity mode with the load at this
        model position, which must be one of the bay positions of
        ``n_positions`` (compare with :func:`transfer_by_position`).

    Returns
    -------
    pandas.DataFrame
        Indexed by band centre; columns ``nominal_mm``, ``roughness_db``,
        ``wear_db`` (the time domain's wear minus the smooth rail's),
        ``linear_db`` (the linear model on the same profiles),
        ``smooth_wear_db`` (the smooth rail's wear, the parametric part
        that was removed), all dB re 1 um, and ``transfer_db`` (``wear_db -
        roughness_db``), ``linear_transfer_db``, ``difference_db``
        (``wear_db - linear_db``) in dB.
    """
    spec = (rough.initial_spectrum(lambda_min_m, lambda_max_m)
            if spectrum is None else spectrum) + float(level_offset_db)
    seeds = [int(s) for s in seeds]
    if not seeds:
        raise ValueError("seeds must hold at least one seed")
    _case(track, wheelset, speed_kmh, contact, wear, None, n_positions,
          numerics)
    harmonics = _check_harmonics(harmonics)
    fixed_offset = None
    if fixed_load_x_m is not None:
        model = trk.build(track)
        offsets, xs = bay_positions(track, int(n_positions))
        xf = model.position_x(fixed_load_x_m)
        hit = np.flatnonzero(np.isclose(xs, xf, rtol=0, atol=1e-9))
        if hit.size != 1:
            raise ValueError(
                f"fixed_load_x_m = {fixed_load_x_m!r} m must be one of the "
                f"bay positions {np.round(xs, 6).tolist()} m")
        fixed_offset = int(hit[0])
    bl = dict(lambda_min_m=lambda_min_m, lambda_max_m=lambda_max_m)
    td, x = _time_domain_runs(track, wheelset, speed_kmh, spec, seeds,
                              contact, wear, numerics, fixed_load_x_m, bl)
    lin_db = _linear_levels(track, wheelset, speed_kmh, spec, seeds, x,
                            contact, wear, numerics, n_positions, harmonics,
                            bl, fixed_offset)
    out = pd.DataFrame({"nominal_mm": rough.nominal_mm(td.index),
                        "roughness_db": td["roughness_db"].to_numpy(),
                        "wear_db": td["wear_db"].to_numpy(),
                        "linear_db": lin_db.to_numpy(),
                        "smooth_wear_db": td["smooth_wear_db"].to_numpy()},
                       index=pd.Index(td.index, name="wavelength_m"))
    out["transfer_db"] = out["wear_db"] - out["roughness_db"]
    out["linear_transfer_db"] = out["linear_db"] - out["roughness_db"]
    out["difference_db"] = out["wear_db"] - out["linear_db"]
    return out


def fixed_load_check(track: Track, wheelset: Wheelset, speed_kmh: float,
                     wavelength_m: float, position: int, *,
                     n_positions: int = 8, amplitude_m: float = 0.05e-6,
                     contact: Contact = CONTACT, wear: Wear = WEAR,
                     numerics: psg.Numerics = psg.Numerics()):
    """The wear transfer of a sine with the wheel standing still, both ways.

    The passage's moving-irregularity mode (:func:`railcorr.passage.simulate`
    with ``fixed_load_x_m`` at bay position ``position`` of
    :func:`bay_positions`) over a sine of ``amplitude_m``: the complex
    amplitude of the wear at the sine's wavenumber (least squares, with a
    constant for the steady wear) over the roughness amplitude, next to
    :func:`transfer_by_position` there.

    Returns
    -------
    (complex, complex)
        Time domain and linear model, m/m per passage.
    """
    x_load = bay_positions(track, n_positions)[1][int(position)]
    wl = float(_check_wavelengths([wavelength_m])[0])
    x = np.arange(0.0, track.length + 0.25e-3, 0.5e-3)
    prof = rough.Profile(x=x, r=amplitude_m * np.sin(2 * np.pi * x / wl))
    res = psg.simulate(track, wheelset, prof, speed_kmh=speed_kmh,
                       contact=contact, wear=wear, numerics=numerics,
                       fixed_load_x_m=x_load)
    k = 2 * np.pi / wl
    basis = np.c_[np.cos(k * res.wear_x), np.sin(k * res.wear_x),
                  np.ones_like(res.wear_x)]
    c = np.linalg.lstsq(basis, res.wear_depth, rcond=None)[0]
    td = (c[0] - 1j * c[1]) / (-1j * amplitude_m)    # r = Re[-i A e^{ikx}]
    ours = transfer_by_position(track, wheelset, speed_kmh, contact=contact,
                                wear=wear, n_positions=n_positions,
                                wavelengths_m=[wl], numerics=numerics)
    return td, complex(ours.iloc[0, int(position)])


#: The paper's four cases of Fig. 4(a), :data:`railcorr.passage.PAPER_CASES`
#: (the one definition; :class:`railcorr.passage.Case` objects).
PAPER_CASES = psg.PAPER_CASES

#: Name of the stored full-fidelity comparison (``data/results/``).
COMPARISON_NAME = "06_linear_vs_time_domain"

#: Settings of the full-fidelity comparison: the 50-bay model, 20 evaluated
#: bays (the paper's), 4 profiles of the initial spectrum 40 dB down.
FULL_COMPARISON = dict(seeds=(0, 1, 2, 3), level_offset_db=-40.0,
                       numerics=psg.Numerics(evaluated_bays=20))


def compare_time_domain(track: Track, cases=PAPER_CASES, *,
                        seeds: Sequence[int] = (0,),
                        level_offset_db: float = -40.0,
                        contact: Contact = CONTACT, wear: Wear = WEAR,
                        numerics: psg.Numerics = psg.Numerics(),
                        n_positions: int = 16, harmonics: int = 4,
                        name: str | None = None, compute: bool = True,
                        directory=None) -> pd.DataFrame | None:
    """The linear model against the time domain for several cases.

    :func:`time_domain_transfer` for each case, with two linear
    predictions on the same profiles: the frozen positions (the default
    model) and the harmonic balance with ``harmonics`` sidebands.  With a
    ``name`` the time-domain part is cached under ``data/results/`` by
    :func:`railcorr.cache.cached_table` (parameters and hash in the JSON
    sidecar); the linear part is always recomputed.

    Parameters
    ----------
    track : railcorr.params.Track
    cases : sequence of railcorr.passage.Case or (label, Wheelset, speed_kmh)
        Default :data:`PAPER_CASES`.
    seeds, level_offset_db, contact, wear, numerics, n_positions
        As :func:`time_domain_transfer`.
    harmonics : int
        Sidebands of the harmonic-balance prediction.
    name : str, optional
        Cache name.
    compute : bool
        With a name: ``False`` returns ``None`` instead of computing when
        no cache of these parameters exists, and raises
        :class:`railcorr.cache.CacheError` when the cache does not prove
        its contents.

    Returns
    -------
    pandas.DataFrame or None
        One row per (case, band): ``case``, ``wavelength_m``,
        ``nominal_mm``, ``roughness_db``, ``wear_db``, ``smooth_wear_db``,
        ``linear_db``, ``harmonic_db`` (dB re 1 um), ``transfer_db``,
        ``linear_transfer_db``, ``difference_db`` (time domain - frozen),
        ``harmonic_difference_db`` (time domain - harmonic balance), and
        ``near_peak`` (the band's transfer within 10 dB of the case's
        largest).
    """
    from railcorr import cache

    cases = [(str(c.label), c.wheelset, float(c.speed_kmh))
             if isinstance(c, psg.Case) else (str(c[0]), c[1], float(c[2]))
             for c in cases]
    seeds = [int(s) for s in seeds]
    spec = rough.initial_spectrum() + float(level_offset_db)
    bl = dict(lambda_min_m=0.010, lambda_max_m=0.100)
    cols = ("roughness_db", "wear_db", "smooth_wear_db")

    def run():
        parts = []
        for label, ws, v in cases:
            td, _ = _time_domain_runs(track, ws, v, spec, seeds, contact,
                                      wear, numerics, None, bl)
            parts.append(td[list(cols)].add_prefix(f"{label}|"))
        return pd.concat(parts, axis=1)

    if name is None:
        table = run()
    else:
        record = {"track": cache.plain(track), "cases": [
            {"label": lab, "wheelset": cache.plain(ws), "speed_kmh": v}
            for lab, ws, v in cases], "seeds": seeds,
            "level_offset_db": float(level_offset_db),
            "numerics": cache.plain(numerics),
            "contact": cache.plain(contact), "wear": cache.plain(wear),
            "n_per_band": rough.DEFAULT_N_PER_BAND}
        if not compute:
            # read only: absent or of other parameters -> None; a pair
            # that does not prove its contents -> CacheError
            got = cache.read_table(name, directory)
            if got is None or got[1]["hash"] != cache.parameter_hash(record):
                return None
            table = got[0]
        else:
            table, _, _ = cache.cached_table(name, record, run, directory)
    x0, x1 = psg.evaluation_window(track, numerics)
    x = x0 + numerics.wear_dx * np.arange(
        int(round((x1 - x0) / numerics.wear_dx)))
    rows = []
    for label, ws, v in cases:
        td = table[[f"{label}|{c}" for c in cols]].copy()
        td.columns = list(cols)
        idx = np.array([rough.band_centre(w) for w in td.index])
        frame = pd.DataFrame({"case": label, "wavelength_m": idx,
                              "nominal_mm": rough.nominal_mm(idx)})
        for c in cols:
            frame[c] = td[c].to_numpy()
        for key, harm in (("linear_db", None), ("harmonic_db", harmonics)):
            frame[key] = _linear_levels(
                track, ws, v, spec, seeds, x, contact, wear, numerics,
                n_positions, harm, bl).to_numpy()
        frame["transfer_db"] = frame["wear_db"] - frame["roughness_db"]
        frame["linear_transfer_db"] = frame["linear_db"] - frame[
            "roughness_db"]
        frame["difference_db"] = frame["wear_db"] - frame["linear_db"]
        frame["harmonic_difference_db"] = (frame["wear_db"]
                                           - frame["harmonic_db"])
        frame["near_peak"] = (frame["transfer_db"]
                              >= frame["transfer_db"].max() - 10.0)
        rows.append(frame)
    return pd.concat(rows, ignore_index=True)


def read_comparison(directory=None) -> pd.DataFrame | None:
    """The stored full-fidelity comparison of notebook 06, if valid.

    :func:`compare_time_domain` on :data:`railcorr.params.SILENT_TRACK`
    with :data:`FULL_COMPARISON`, reading the cache only (``None`` when it
    is absent or its parameters differ; :class:`railcorr.cache.CacheError`
    when it does not prove its contents).
    """
    return compare_time_domain(params.SILENT_TRACK, PAPER_CASES,
                               name=COMPARISON_NAME, compute=False,
                               directory=directory, **FULL_COMPARISON)
