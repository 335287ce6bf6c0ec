"""One driven wheelset passage in the time domain (paper Sects. 4 and 6).

A moving-mass model: half a driven wheelset (mass ``m``, polar inertia
``J``, radius ``R``) rolls at constant speed ``v`` over the FE track of
:mod:`railcorr.track`, loaded by half the axle load ``P0`` and driven by a
constant torque ``T = F_traction R``.  With displacements positive downward
(wheel ``z``, rail ``w``), roughness ``r`` positive up and ``x_w = x_0 + v t``:

.. math::

    m \\ddot z = P_0 - N, \\qquad J \\dot\\Omega = T - R F, \\qquad
    \\mathbf M \\ddot{\\mathbf u} + \\mathbf C \\dot{\\mathbf u}
    + \\mathbf K \\mathbf u = \\mathbf N_w(x_w)\\, N
    - h\\,\\mathbf N_\\psi(x_w)\\, F,

    N = C_H(\\kappa)\\, \\langle z - w(x_w) + \\tilde r(x_w) \\rangle^{3/2},
    \\qquad F = F_{SHE}(\\gamma, N), \\qquad
    \\gamma = \\frac{\\Omega R - v + h\\dot\\psi(x_w)}{v}.

``N_w``/``N_psi`` are the rail's displacement/rotation shape functions,
``tilde r`` the roughness averaged over the Hertz patch
(:func:`railcorr.roughness.patch_filter`), ``kappa = 1/R - tilde r''`` the
along-rail curvature that sets the patch, and ``h psi_dot`` the longitudinal
velocity of the rail-head surface from the section rotation (positive in the
direction of travel, :mod:`railcorr.track`), which enters the creepage and
whose reaction ``-F`` acting at height ``h`` loads the rail rotation.  The
wear after the passage follows from :mod:`railcorr.wear`.

Two solvers integrate the same equations; they differ only in the track:

``"reference"``
    The full FE system, average-acceleration Newmark, a sparse LU of the
    effective stiffness factorised once; plain Python, obviously correct.
``"fast"``
    Complex-mode superposition: the undamped modes below ``f_max_hz``
    reduce the track, the non-proportional damping is kept by
    diagonalising the reduced first-order system, and every complex mode is
    advanced by its exact discrete-time update for a force varying
    linearly over the step (first-order hold).  The static flexibility of
    the truncated modes at the contact point is added back
    (residual-flexibility correction).  The loop is compiled with numba.

In both the wheel (a rigid mass and a rotor) is advanced with the exact
first-order-hold update, and the contact force and creep force at the end
of each step are solved implicitly (Newton on the Hertz law and the creep
law, with the track's instantaneous flexibility).  The roughness under the
patch uses the patch size of the previous step.

References
----------
.. [1] Paper Sect. 4 (model, Fig. 2), Sect. 6 (wear), Table 1.
.. [2] A. Igeland, Proc. IMechE F 210 (1996) 11-20; J.C.O. Nielsen and
   A. Igeland, J. Sound Vib. 187 (1995) 825-839 (moving-mass model, modal
   superposition with complex modes).
.. [3] docs/model.md Sects. 3, 5 and 9 (conventions filled in where the paper is
   silent).
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import scipy.linalg
import scipy.sparse.linalg as spla

from railcorr import checks
from railcorr import contact as hz
from railcorr import roughness as rough
from railcorr import track as trk
from railcorr import wear as wr
from railcorr.params import (CONTACT, ICM3_PASSENGER, LOCO1700_FREIGHT, WEAR,
                             Contact, Track, Wear, Wheelset, kmh, to_kmh)

try:  # the compiled kernel; without numba the fast solver runs interpreted
    import numba
    _njit = numba.njit(cache=True, fastmath=True)
except ImportError:  # pragma: no cover
    numba = None

    def _njit(f):
        return f

__all__ = ["Numerics", "PassageResult", "simulate", "wear_spectrum",
           "startup_transient", "max_time_step", "DT_MAX",
           "DT_STEPS_PER_WAVELENGTH", "DT_SHORTEST_WAVELENGTH",
           "evaluation_window", "contact_period", "element_flexibility",
           "Case", "PAPER_CASES", "profiles", "run_cases"]


# --------------------------------------------------------------------------
# Numerical settings
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class Numerics:
    """Numerical settings of a passage (defaults: the paper; docs/model.md §9).

    Parameters
    ----------
    dt : float, s
        Time step (the paper's 0.01 ms), in (0, 1 ms]; a passage also
        checks it against the time-step rule at its speed
        (:func:`max_time_step`: 10 us holds up to 300 km/h).
    evaluated_bays : int
        Bays in the middle of the model over which the wear is evaluated.
    run_in_bays : float
        Distance the wheel runs before the evaluated bays, in bays.
    taper_bays : float
        The roughness is faded in (raised cosine) over this length at the
        start of the run-in, so that it does not start with a step.
    run_out : float, m
        Distance run beyond the evaluated bays (covers the wear-centre
        offset and the averaging window).
    f_max_hz : float, Hz, or None
        Highest undamped mode kept by the fast solver; ``None`` (default)
        keeps every mode of the FE model, so that the fast solver integrates
        exactly the system the reference solver does.  A truncated basis is
        corrected by the residual static flexibility of the dropped modes
        (displacement and rotation under the wheel); at 16 kHz it gives the
        normal force within 0.1 % but the rail-surface velocity, hence the
        creep force, less well (up to 0.7 dB in one band of a short record).
    enrich_elements : bool
        Add the in-element static flexibility under the wheel (removes the
        mesh-passing artefact at ``v / Le``; see
        :func:`_element_flexibility_table`).
    rail_surface_velocity : bool
        Include the rail-head surface velocity ``h psi_dot`` in the
        creepage and the reaction moment on the rail (docs/model.md §9: on).
    wear_offset : {"carter", "none"} or float
        Offset of the wear centre from the contact centre
        (:func:`railcorr.wear.wear_offset`).
    contact_shift : bool
        Shift the wear position by the contact-point shift ``R r'``.
    roughness_curvature : bool
        Let the curvature of the filtered roughness change the along-rail
        curvature ``1/R - r''`` that sets the patch dimensions ``a``, ``b``
        (and Kalker's C11) at every instant (the paper, Sect. 4: on).
    curvature_in_stiffness : bool
        Let that curvature also change the Hertz constant ``C_H`` of the
        normal contact (off by default).  Read literally, Hertz theory with
        the local curvature gives both; but at wavelengths comparable to
        the patch (2a = 15 mm) the local curvature is outside Hertz's
        assumptions, and the finite patch is already accounted for by the
        patch filter.  Linearised, the term turns the roughness input into
        ``r (1 - k^2 d(approach)/d(curvature))``: -3.8 dB at 31.5 mm,
        -17.7 dB at 20 mm, a sign change near 17 mm.  With it on, the
        passenger peak at 80 km/h moves from the paper's 20 mm band to
        80 mm (notebook 03 shows both); the paper's "non-linear compressive
        stiffness ... according to Hertz" with the patch "calculated at
        each instant" reads as this default.
    contact_speed : bool
        Use the contact-point speed ``v / (1 - R r'')`` in the dwell time
        of Eq. (8) (on) or the train speed ``v`` (off).
    averaging_window : float, s
        Span of the paper's 20-evaluation mean (0.2 ms).
    curvature_floor : float, -
        Floor of ``(1/R - r'') R``, where a trough is sharper than the wheel.
    wear_dx : float, m
        Spacing of the wear grid (the paper's 0.5 mm).
    """

    dt: float = 1e-5
    evaluated_bays: int = 20
    run_in_bays: float = 6.0
    taper_bays: float = 2.0
    run_out: float = 0.03
    f_max_hz: float | None = None
    enrich_elements: bool = True
    rail_surface_velocity: bool = True
    wear_offset: object = "carter"
    contact_shift: bool = True
    roughness_curvature: bool = True
    curvature_in_stiffness: bool = False
    contact_speed: bool = True
    averaging_window: float = wr.AVERAGING_WINDOW
    curvature_floor: float = 0.05
    wear_dx: float = 0.5e-3

    def __post_init__(self):
        def put(name, value):
            object.__setattr__(self, name, value)

        for name, lo, hi, unit in (("dt", 0, 1e-3, "s"),
                                   ("run_in_bays", 0, 20, "bays"),
                                   ("run_out", 0, 5, "m"),
                                   ("averaging_window", 0, 0.01, "s"),
                                   ("curvature_floor", 0, 1, "-"),
                                   ("wear_dx", 0, 0.01, "m")):
            put(name, checks.number(f"Numerics.{name}", getattr(self, name),
                                    lo, hi, lo_open=True, unit=unit))
        put("taper_bays", checks.number(
            "Numerics.taper_bays", self.taper_bays, 0, self.run_in_bays,
            unit="bays"))
        put("evaluated_bays", checks.whole(
            "Numerics.evaluated_bays", self.evaluated_bays, 1, 2000))
        if self.f_max_hz is not None:
            put("f_max_hz", checks.number(
                "Numerics.f_max_hz (None: all modes)", self.f_max_hz, 100,
                1e7, lo_open=True, unit="Hz"))
        for name in ("enrich_elements", "rail_surface_velocity",
                     "contact_shift", "roughness_curvature",
                     "curvature_in_stiffness", "contact_speed"):
            put(name, checks.flag(f"Numerics.{name}", getattr(self, name)))
        if not isinstance(self.wear_offset, str):
            put("wear_offset", checks.number(
                "Numerics.wear_offset ('carter', 'none' or a fraction of a)",
                self.wear_offset, -1, 1))
        wr.wear_offset(self.wear_offset, np.zeros(1), np.zeros(1), np.ones(1), 1.0)


def evaluation_window(track: Track, numerics: Numerics = Numerics()):
    """The evaluated stretch of rail, centred in the model, m.

    Returns
    -------
    (float, float)
        Start and end of the ``numerics.evaluated_bays`` bays in the middle
        of the model (from midspan to midspan).
    """
    n_eval = int(numerics.evaluated_bays)
    if n_eval + 2 * numerics.run_in_bays > track.n_bays - 2:
        raise ValueError(
            f"Numerics.evaluated_bays = {n_eval} plus twice run_in_bays = "
            f"{numerics.run_in_bays:g} does not fit in the track model of "
            f"{track.n_bays} bays (allowed: at most n_bays - 2 in all)")
    s = track.sleeper.spacing
    start = 0.5 * (track.n_bays - n_eval) * s
    start = round(start / s) * s  # a bay boundary (midspan) of the model
    return start, start + n_eval * s


def contact_period(wheelset: Wheelset, contact: Contact = CONTACT) -> float:
    """Period of the wheel mass on the linearised static Hertz spring, s."""
    k = hz.hertz_stiffness(wheelset.static_load, wheelset.wheel_radius, contact)
    return 2.0 * math.pi * math.sqrt(wheelset.wheel_mass / float(k))


# --------------------------------------------------------------------------
# The time-step rule
# --------------------------------------------------------------------------

#: Shortest roughness wavelength the rule protects, m (the 10 mm band).
DT_SHORTEST_WAVELENGTH = 0.010
#: Time steps the wheel takes over that wavelength, at least.
DT_STEPS_PER_WAVELENGTH = 12
#: Longest time step at any speed, s.
DT_MAX = 40e-6


def max_time_step(speed_kmh: float,
                  averaging_window: float = wr.AVERAGING_WINDOW) -> float:
    """The longest time step that keeps the wear accurate at a speed, s.

    The rule, checked when a passage is set up (:func:`simulate`):

    1. ``v dt <= DT_SHORTEST_WAVELENGTH / DT_STEPS_PER_WAVELENGTH``: at
       least 12 steps while the wheel runs over the 10 mm wavelength at the
       running speed ``v``;
    2. ``dt <= DT_MAX`` = 40 us at any speed;
    3. the averaging window (the paper's 0.2 ms mean) is a whole number of
       steps, so that the window averaged is the one asked for.

    Its accuracy target: the wear spectrum of one passage within 0.5 dB of
    the one at dt = 5 us in every 1/3-octave band from 10 to 100 mm.
    Measured on the 20-bay Silent Track, ICM-III wheelset, one realisation
    of the initial spectrum, 4 evaluated bays, 10-225 km/h: the steps the
    rule allows stay within 0.3 dB.  Beyond it the error grows fast: at
    130 km/h 0.8 dB at 50 us, 2-3 dB at 100 us, 9-12 dB at 200 us; at
    20 km/h, where 12 steps per wavelength still hold, 3 dB at 100 us
    (hence the cap); a window of a fractional number of steps (rounded to
    a whole one) shifts the 10 mm band by up to 0.9 dB at 130 km/h
    (dt = 30 us: 7 steps, 0.21 ms).  The default ``dt`` = 10 us satisfies
    the rule up to 300 km/h.  ``tests/test_passage.py`` shows the error
    against dt.

    Parameters
    ----------
    speed_kmh : float, km/h
        Running speed, in (0, 500].
    averaging_window : float, s
        :attr:`Numerics.averaging_window`.

    Returns
    -------
    float, s
        The largest dt of the rule: ``averaging_window / n`` for the
        smallest whole ``n`` that meets 1 and 2.
    """
    v = kmh(checks.number("speed_kmh", speed_kmh, 0, 500, lo_open=True,
                          unit="km/h"))
    window = checks.number("averaging_window", averaging_window, 0, 0.01,
                           lo_open=True, unit="s")
    dt = min(DT_MAX, DT_SHORTEST_WAVELENGTH / (DT_STEPS_PER_WAVELENGTH * v))
    return window / math.ceil(window / dt * (1 - 1e-9))


def _check_time_step(numerics, speed):
    """The time-step rule of :func:`max_time_step`; ValueError if broken."""
    dt, window = numerics.dt, numerics.averaging_window
    dt_max = max_time_step(to_kmh(speed), window)
    steps = window / dt
    if dt > dt_max * (1 + 1e-9) or abs(steps - round(steps)) > 1e-6 * steps:
        raise ValueError(
            f"Numerics.dt = {dt:g} s breaks the time-step rule at "
            f"{to_kmh(speed):g} km/h: allowed dt <= {dt_max:.3g} s (at least "
            f"{DT_STEPS_PER_WAVELENGTH} steps over the "
            f"{DT_SHORTEST_WAVELENGTH * 1e3:g} mm wavelength, at most "
            f"{DT_MAX * 1e6:g} us) and the averaging window "
            f"{window * 1e3:g} ms a whole number of steps (it is "
            f"{steps:.4g}); see railcorr.passage.max_time_step")


# --------------------------------------------------------------------------
# Result
# --------------------------------------------------------------------------

@dataclass
class PassageResult:
    """Time series and wear of one passage.

    Attributes
    ----------
    time : numpy.ndarray, s
    x : numpy.ndarray, m
        Wheel-centre position (model coordinate).
    normal_force, creep_force : numpy.ndarray, N
        ``N`` (>= 0, zero in loss of contact) and ``F`` (positive driving).
    creepage : numpy.ndarray, -
        Longitudinal creepage (positive in traction).
    a, b : numpy.ndarray, m
        Patch semi-axes along and across the rail.
    contact_speed : numpy.ndarray, m/s
        Speed of the contact point along the rail, ``v / (1 - R r'')``.
    wheel_displacement, rail_displacement : numpy.ndarray, m (downward)
    rail_surface_velocity : numpy.ndarray, m/s
        ``h psi_dot`` at the contact point (zero when switched off).
    roughness : numpy.ndarray, m
        Contact-filtered roughness under the wheel.
    frictional_power : numpy.ndarray, W
        ``v F gamma``.
    wear_x, wear_depth : numpy.ndarray, m
        The wear grid (``numerics.wear_dx``) over the evaluated bays and the
        depth worn there by this passage (>= 0).
    diagnostics : dict
        Counts of loss-of-contact steps, floored curvatures, patch sizes
        outside the filter table, wear-position reversals; wall time.
    """

    time: np.ndarray
    x: np.ndarray
    normal_force: np.ndarray
    creep_force: np.ndarray
    creepage: np.ndarray
    a: np.ndarray
    b: np.ndarray
    contact_speed: np.ndarray
    wheel_displacement: np.ndarray
    rail_displacement: np.ndarray
    rail_surface_velocity: np.ndarray
    roughness: np.ndarray
    frictional_power: np.ndarray
    wear_x: np.ndarray
    wear_depth: np.ndarray
    speed: float
    track: Track
    wheelset: Wheelset
    solver: str
    numerics: Numerics
    diagnostics: dict = field(default_factory=dict)

    def series(self):
        """The time series as a pandas DataFrame indexed by time (s)."""
        import pandas as pd

        return pd.DataFrame({
            "x_m": self.x, "normal_force_N": self.normal_force,
            "creep_force_N": self.creep_force, "creepage": self.creepage,
            "a_m": self.a, "b_m": self.b,
            "contact_speed_m_per_s": self.contact_speed,
            "frictional_power_W": self.frictional_power,
        }, index=pd.Index(self.time, name="time_s"))

    def wear_profile(self) -> rough.Profile:
        """The wear depth as a :class:`railcorr.roughness.Profile`."""
        return rough.Profile(x=self.wear_x, r=self.wear_depth)


# --------------------------------------------------------------------------
# Contact and wheel at the end of a step (shared by both solvers)
# --------------------------------------------------------------------------

@_njit
def _interp_uniform(x0, dx, table, x):
    """Linear interpolation in a table on a uniform grid (clamped)."""
    s = (x - x0) / dx
    n = table.shape[0]
    if s <= 0.0:
        return table[0]
    if s >= n - 1:
        return table[n - 1]
    i = int(s)
    f = s - i
    return table[i] * (1.0 - f) + table[i + 1] * f


# the creep law of railcorr.contact, compiled there
_she = hz.creep_force_kernel
_she_dn = hz.creep_force_kernel_dn


@_njit
def _solve_contact(d0, c_n, c_nf, gam0, c_g, c_gn, k_h, kc_unit, mu,
                   n_guess, f_guess):
    """Normal and creep force at the end of a step (2x2 Newton).

    Unknowns: the approach ``d`` and the creep force ``F``, with

        d = d0 - c_n N(d) - c_nf F,           N(d) = k_h max(d, 0)^1.5
        F = F_SHE(gamma, kc_unit N^(2/3), mu N),
        gamma = gam0 + c_gn N - c_g F,

    ``c_n`` being the sum of the wheel's and the track's instantaneous
    flexibilities.  Damped Newton from the previous step's state, with
    backtracking; returns ``(N, F, converged)``.
    """
    d = (max(n_guess, 0.0) / k_h) ** (2.0 / 3.0)
    f = f_guess
    # fixed residual scales: approach and the friction limit of the last step
    scale_d = max(abs(d0), d, 1e-9)
    dpos = max(d0, 0.0)
    scale_f = max(mu * n_guess, abs(f_guess), mu * k_h * dpos * math.sqrt(dpos),
                  1.0)
    for it in range(60):
        dp = max(d, 0.0)
        n = k_h * dp * math.sqrt(dp)
        dn = 1.5 * k_h * math.sqrt(dp)
        kc = kc_unit * n ** (2.0 / 3.0) if n > 0.0 else 0.0
        lim = mu * n
        g = gam0 + c_gn * n - c_g * f
        fs, fg = _she(g, kc, lim)
        fn = _she_dn(g, kc, lim, n)
        r1 = d - d0 + c_n * n + c_nf * f
        r2 = f - fs
        err = abs(r1) / scale_d + abs(r2) / scale_f
        if err < 1e-12:
            return n, f, True
        j11 = 1.0 + c_n * dn
        j12 = c_nf
        j21 = -(fg * c_gn + fn) * dn
        j22 = 1.0 + fg * c_g
        det = j11 * j22 - j12 * j21
        if det == 0.0:
            break
        sd = (r1 * j22 - r2 * j12) / det
        sf = (j11 * r2 - j21 * r1) / det
        # backtracking on the scaled residual
        t = 1.0
        for _ in range(30):
            d_new = d - t * sd
            f_new = f - t * sf
            dq = max(d_new, 0.0)
            n2 = k_h * dq * math.sqrt(dq)
            kc2 = kc_unit * n2 ** (2.0 / 3.0) if n2 > 0.0 else 0.0
            g2 = gam0 + c_gn * n2 - c_g * f_new
            fs2, _ = _she(g2, kc2, mu * n2)
            e2 = (abs(d_new - d0 + c_n * n2 + c_nf * f_new) / scale_d
                  + abs(f_new - fs2) / scale_f)
            if e2 < err or t < 1e-6:
                break
            t *= 0.5
        d = d_new
        f = f_new
    dp = max(d, 0.0)
    n = k_h * dp * math.sqrt(dp)
    if n <= 0.0:
        return 0.0, 0.0, True
    return n, f, False


# --------------------------------------------------------------------------
# Inputs shared by both solvers
# --------------------------------------------------------------------------

@dataclass
class _Setup:
    x: np.ndarray            # wheel positions at the step ends, m
    x_load: np.ndarray       # where the load acts on the rail, m
    speed: float
    dt: float
    dofs: np.ndarray         # (n, 4) rail DOFs under the wheel
    nw: np.ndarray           # (n, 4) displacement shape functions
    npsi: np.ndarray         # (n, 4) rotation shape functions
    g_el: np.ndarray         # (n,) in-element flexibility, m/N
    a_grid: np.ndarray       # semi-axes of the filter table, m
    r_tab: np.ndarray        # (n, n_a) filtered roughness
    r1_tab: np.ndarray       # (n, n_a) its slope
    r2_tab: np.ndarray       # (n, n_a) its curvature
    k0: float                # curvature grid start, 1/m (log-uniform)
    dk: float
    tab_alpha: np.ndarray    # Hertz coefficients over ln(curvature_along)
    tab_beta: np.ndarray
    tab_ch: np.ndarray
    tab_c11: np.ndarray
    p0: float
    torque: float
    mass: float
    inertia: float
    radius: float
    head: float              # h, or 0 with the surface-velocity term off
    shear_modulus: float
    mu: float
    curv_floor: float        # floor of the along-rail curvature, 1/m
    c_r2: float              # 1: roughness curvature enters Hertz, 0: not
    ch_fixed: float          # > 0: Hertz constant held at this value
    n0: float                # static normal force, N
    f0: float                # steady creep force, N
    gamma0: float            # steady creepage


def _hertz_tables(wheelset, contact, floor):
    """The node arrays of a :class:`railcorr.contact.HertzTable` for the kernel.

    Uniform in ln(curvature_along) from ``floor / R`` to ``40 / R``; columns
    alpha, beta, C_H (= gamma^-3/2) and C11.
    """
    table = hz.HertzTable(contact, wheelset.wheel_radius,
                          curvature_range=(floor, 40.0), n_nodes=1201)
    alpha, beta, gamma, c11 = (np.ascontiguousarray(c) for c in table.nodes.T)
    return table.log_k0, table.log_step, alpha, beta, gamma ** -1.5, c11


def _prepare(track, wheelset, profile, speed, contact, numerics,
             fixed_load_x=None):
    model = trk.build(track)
    x_start, x_end = evaluation_window(track, numerics)
    s = track.sleeper.spacing
    x0 = x_start - numerics.run_in_bays * s
    x1 = x_end + numerics.run_out
    n_steps = int(math.ceil((x1 - x0) / (speed * numerics.dt)))
    x = x0 + speed * numerics.dt * np.arange(n_steps + 1)

    period = contact_period(wheelset, contact)
    if numerics.dt > period / 20.0:
        raise ValueError(
            f"Numerics.dt = {numerics.dt:g} s is too large for the contact "
            f"stiffness: the wheel on the linearised Hertz spring has a "
            f"period of {period:.3g} s; allowed dt <= {period / 20:.3g} s "
            "(20 steps per period)")
    _check_time_step(numerics, speed)
    if numerics.averaging_window < numerics.dt:
        raise ValueError(
            f"Numerics.averaging_window = {numerics.averaging_window:g} s is "
            f"shorter than the time step dt = {numerics.dt:g} s")

    # the load moves with the wheel, or stays put while the roughness moves
    # under it (a moving-irregularity model, for validation)
    x_load = x if fixed_load_x is None else np.full(x.size, fixed_load_x)
    dofs, nw, npsi = model.rail_shape(x_load)

    # Hertz at the static load sets the range of the filter table
    co = hz.hertz_coefficients(1.0 / wheelset.wheel_radius,
                               hz.curvature_sum_across(contact), contact)
    a_static = float(co.alpha) * wheelset.static_load ** (1.0 / 3.0)
    a_grid = a_static * np.array([0.02, 0.2, 0.4, 0.55, 0.7, 0.8, 0.9, 1.0,
                                  1.1, 1.2, 1.3, 1.45, 1.6, 1.8, 2.1, 2.5])
    rp = _taper(profile, x0, numerics.taper_bays * s)
    need_lo, need_hi = x[0] - a_grid[-1] - 2e-3, x[-1] + a_grid[-1] + 2e-3
    if rp.x[0] > need_lo or rp.x[-1] < need_hi:
        raise ValueError(
            f"profile covers [{rp.x[0]:.4f}, {rp.x[-1]:.4f}] m but the "
            f"passage needs [{need_lo:.4f}, {need_hi:.4f}] m (run-in, "
            "evaluated bays, run-out and the patch half-length)")
    r_tab, r1_tab, r2_tab = _filter_tables(rp, x, a_grid)

    k0, dk, ta, tb, tch, tc11 = _hertz_tables(wheelset, contact,
                                              numerics.curvature_floor)
    g_mod = hz.shear_modulus(contact)
    n0 = wheelset.static_load
    f0 = wheelset.traction_per_wheel
    a0 = float(co.alpha) * n0 ** (1 / 3)
    b0 = float(co.beta) * n0 ** (1 / 3)
    if f0 >= contact.friction * n0:
        raise ValueError(
            f"Wheelset.traction_per_wheel = {f0:g} N is not below the "
            f"friction limit mu N = {contact.friction * n0:g} N: the wheel "
            "would spin")
    gamma0 = float(hz.creepage_from_force(f0, n0, a0, b0, contact))
    head = track.rail.head_height if numerics.rail_surface_velocity else 0.0
    return _Setup(
        x=x, x_load=x_load, speed=speed, dt=numerics.dt,
        dofs=np.ascontiguousarray(dofs),
        nw=np.ascontiguousarray(nw), npsi=np.ascontiguousarray(npsi),
        g_el=(element_flexibility(model, x_load) if numerics.enrich_elements
              else np.zeros(x.size)),
        a_grid=a_grid, r_tab=r_tab, r1_tab=r1_tab, r2_tab=r2_tab,
        k0=k0, dk=dk, tab_alpha=ta, tab_beta=tb, tab_ch=tch, tab_c11=tc11,
        p0=n0, torque=wheelset.driving_torque, mass=wheelset.wheel_mass,
        inertia=wheelset.wheel_inertia, radius=wheelset.wheel_radius,
        head=head, shear_modulus=g_mod, mu=contact.friction,
        curv_floor=numerics.curvature_floor / wheelset.wheel_radius,
        c_r2=1.0 if numerics.roughness_curvature else 0.0,
        ch_fixed=(0.0 if numerics.curvature_in_stiffness
                  else float(co.hertz_constant)),
        n0=n0, f0=f0, gamma0=gamma0)


def _filter_tables(profile, x, a_grid):
    """Patch-filtered roughness, slope and curvature along the wheel path.

    For each patch semi-axis of ``a_grid`` the filter of
    :func:`railcorr.roughness.patch_filter` is applied on the profile's own
    grid -- there it is a fixed set of weights, obtained from
    ``patch_filter`` itself applied to a unit impulse, so the definition is
    shared -- and the result is carried to the wheel positions by 4-point
    (cubic) Lagrange interpolation, which also gives the slope and the
    curvature (errors O(dx^4), O(dx^3), O(dx^2) for the smooth filtered
    profile).

    Returns
    -------
    r, r1, r2 : numpy.ndarray, shape (x.size, a_grid.size)
        Filtered roughness (m), slope (-) and curvature (1/m).
    """
    dx = profile.dx
    k_max = int(np.ceil(a_grid.max() / dx)) + 2
    i0 = int(np.floor((x[0] - profile.x[0]) / dx)) - 2
    i1 = int(np.floor((x[-1] - profile.x[0]) / dx)) + 4
    if i0 - k_max < 0 or i1 + k_max > profile.x.size:
        raise ValueError("profile too short for the patch filter near the "
                         "ends of the wheel path")
    seg = profile.r[i0 - k_max:i1 + k_max]
    ximp = dx * np.arange(-2 * k_max - 2, 2 * k_max + 3)
    impulse = rough.Profile(x=ximp, r=(np.abs(ximp) < 0.5 * dx).astype(float))
    offsets = dx * np.arange(-k_max, k_max + 1)
    rf = np.empty((i1 - i0, a_grid.size))
    for j, a in enumerate(a_grid):
        # weight of the profile sample at offset +k dx for a query at 0
        w = rough.patch_filter(impulse, -offsets, a)
        rf[:, j] = np.correlate(seg, w, mode="valid")
    # 4-point Lagrange on nodes i-1, i, i+1, i+2 around each position
    s = (x - profile.x[0]) / dx - i0
    i = np.floor(s).astype(np.intp)
    t = (s - i)[:, None]
    nodes = np.stack([rf[i - 1], rf[i], rf[i + 1], rf[i + 2]])
    w0 = np.stack([-t * (t - 1) * (t - 2) / 6, (t + 1) * (t - 1) * (t - 2) / 2,
                   -(t + 1) * t * (t - 2) / 2, (t + 1) * t * (t - 1) / 6])
    w1 = np.stack([-(3 * t**2 - 6 * t + 2) / 6, (3 * t**2 - 4 * t - 1) / 2,
                   -(3 * t**2 - 2 * t - 2) / 2, (3 * t**2 - 1) / 6]) / dx
    w2 = np.stack([-(t - 1), 3 * t - 2, -(3 * t - 1), t]) / dx**2
    return [np.einsum("kna,kn->na", nodes, wk[..., 0]) for wk in (w0, w1, w2)]


@functools.lru_cache(maxsize=1024)
def _element_flexibility_table(rail, le, n=401):
    """In-element static flexibility of the rail under a load, on [0, 1].

    The FE interpolation of ``w`` inside an element cannot represent the
    kink (shear) and the local bending that a point load causes between two
    nodes.  What it misses is exactly the deflection under the load of the
    element clamped at both nodes: computed here by splitting the element at
    the load point into two IIE elements (nodally exact in statics) and
    solving for the middle node.  Adding ``G(xi) N`` to the rail deflection
    under the wheel removes the spurious force at the element-passing
    frequency ``v / Le`` (a quasi-static enrichment, valid far below the
    element's own local modes).

    Returns
    -------
    numpy.ndarray, m/N
        ``G`` at ``xi = linspace(0, 1, n)`` (zero at both ends).
    """
    xi = np.linspace(0.0, 1.0, n)
    g = np.zeros(n)
    ei, kga = rail.bending_stiffness, rail.shear_stiffness
    # middle node (w, psi) of the two parts, ends clamped: Przemieniecki's
    # closed-form stiffness, the blocks at the shared node
    l1, l2 = xi[1:-1] * le, (1.0 - xi[1:-1]) * le
    p1, p2 = 12 * ei / (kga * l1**2), 12 * ei / (kga * l2**2)
    c1, c2 = ei / ((1 + p1) * l1**3), ei / ((1 + p2) * l2**3)
    kww = 12 * (c1 + c2)
    kwp = 6 * (c2 * l2 - c1 * l1)
    kpp = c1 * (4 + p1) * l1**2 + c2 * (4 + p2) * l2**2
    g[1:-1] = kpp / (kww * kpp - kwp**2)
    return g


def element_flexibility(model, x):
    """In-element flexibility at wheel positions ``x``, m/N.

    What the FE interpolation misses under a point load between two nodes
    (:func:`_element_flexibility_table`), interpolated from a 401-point
    table per element length.

    One table per distinct element length (one on a regular track).
    """
    node_x = model.node_x
    e = np.clip(np.searchsorted(node_x, x, side="right") - 1, 0,
                node_x.size - 2)
    le = node_x[e + 1] - node_x[e]
    xi = np.clip((x - node_x[e]) / le, 0.0, 1.0)
    key = np.round(le, 12)
    out = np.empty(x.size)
    for length in np.unique(key):
        sel = key == length
        table = _element_flexibility_table(model.track.rail, float(length))
        out[sel] = np.interp(xi[sel], np.linspace(0.0, 1.0, table.size),
                             table)
    return out


def _taper(profile, x0, length):
    """The profile with its roughness faded in from ``x0`` over ``length``."""
    if length <= 0:
        return profile
    s = np.clip((profile.x - x0) / length, 0.0, 1.0)
    w = 0.5 - 0.5 * np.cos(np.pi * s)
    return rough.Profile(x=profile.x, r=profile.r * w)


# --------------------------------------------------------------------------
# The time loop (generic over the track integrator)
# --------------------------------------------------------------------------

@_njit
def _contact_inputs(i, a_prev, S_a_grid, r_tab, r1_tab, r2_tab, k0, dk,
                    tab_alpha, tab_beta, tab_ch, tab_c11, radius, floor,
                    c_r2, ch_fixed):
    """Roughness under the patch and Hertz coefficients at step ``i``."""
    na = S_a_grid.shape[0]
    # locate a_prev in the (non-uniform) a grid
    if a_prev <= S_a_grid[0]:
        j, f, out = 0, 0.0, 1
    elif a_prev >= S_a_grid[na - 1]:
        j, f, out = na - 2, 1.0, 1
    else:
        j = 0
        while S_a_grid[j + 1] < a_prev:
            j += 1
        f = (a_prev - S_a_grid[j]) / (S_a_grid[j + 1] - S_a_grid[j])
        out = 0
    r = r_tab[i, j] * (1 - f) + r_tab[i, j + 1] * f
    r1 = r1_tab[i, j] * (1 - f) + r1_tab[i, j + 1] * f
    r2 = r2_tab[i, j] * (1 - f) + r2_tab[i, j + 1] * f
    kx = 1.0 / radius - c_r2 * r2
    floored = 0
    if kx < floor:
        kx = floor
        floored = 1
    lk = math.log(kx)
    alpha = _interp_uniform(k0, dk, tab_alpha, lk)
    beta = _interp_uniform(k0, dk, tab_beta, lk)
    if ch_fixed > 0.0:
        ch = ch_fixed
    else:
        ch = _interp_uniform(k0, dk, tab_ch, lk)
    c11 = _interp_uniform(k0, dk, tab_c11, lk)
    return r, r1, r2, kx, alpha, beta, ch, c11, floored, out


# ---- fast solver: complex modes ------------------------------------------

@dataclass(frozen=True, eq=False)
class _ComplexModes:
    lam: np.ndarray      # (k,) eigenvalues kept (upper half-plane + real)
    weight: np.ndarray   # (k,) 2 for a conjugate pair, 1 for a real one
    Lin: np.ndarray      # (n_dof, k) input: z' = lam z + Lin[dof] . force
    Rw: np.ndarray       # (n_dof, k) displacement output
    Rv: np.ndarray       # (n_dof, k) velocity output
    Vinv: np.ndarray     # (k, 2 m) modal state -> complex-mode state
    Rw_weighted: np.ndarray  # Rw * weight (the kernel's outputs)
    Rv_weighted: np.ndarray
    g_res_x: np.ndarray  # positions in one bay for the residual flexibility
    g_res: np.ndarray    # (3, n) residual static flexibility there:
                         # w/force (m/N), psi/force = w/moment (1/N),
                         # psi/moment (1/(N m))
    spacing: float
    n_modes: int


@functools.lru_cache(maxsize=8)
def _modes(track: Track, f_max_hz: float):
    """:func:`railcorr.track.modes`, cached (``inf``: all of them)."""
    return trk.modes(track, f_max_hz)


@functools.lru_cache(maxsize=8)
def complex_modes(track: Track, f_max_hz: float) -> _ComplexModes:
    """Complex modes of the track reduced to its undamped modes < f_max_hz.

    Cached per (track, f_max_hz): every passage on the same track reuses
    them.
    """
    model = trk.build(track)
    md = _modes(track, f_max_hz)
    phi = md.shapes
    m = phi.shape[1]
    om2 = md.omega ** 2
    Cm = phi.T @ (model.C @ phi)
    A = np.zeros((2 * m, 2 * m))
    A[:m, m:] = np.eye(m)
    A[m:, :m] = -np.diag(om2)
    A[m:, m:] = -Cm
    lam, V = scipy.linalg.eig(A)
    Vinv = np.linalg.inv(V)
    tol = 1e-9 * np.abs(lam)
    upper = lam.imag > tol
    real = np.abs(lam.imag) <= tol
    if 2 * upper.sum() + real.sum() == 2 * m:
        keep = upper | real
        weight = np.where(real[keep], 1.0, 2.0)
    else:  # pragma: no cover - pairing failed: keep everything
        keep = np.ones(2 * m, bool)
        weight = np.ones(2 * m)
    lam = lam[keep]
    Lin = (Vinv[keep][:, m:] @ phi.T).T          # (n_dof, k)
    Rw = phi @ V[:m, keep]
    Rv = phi @ V[m:, keep]

    # residual static flexibility at the contact point, over one bay
    s = track.sleeper.spacing
    xc = model.centre_sleeper_x
    xr = xc + np.linspace(0.0, s, 32 * track.elements_per_bay + 1)
    dofs, nw, npsi = model.rail_shape(xr)
    cols = np.arange(xr.size)[:, None]
    res = []
    for shp in (nw, npsi):
        B = np.zeros((model.n_dof, xr.size))
        for k in range(xr.size):
            np.add.at(B[:, k], dofs[k], shp[k])
        res.append(_static_lu(model).solve(B)[dofs, cols])   # (n, 4)
    ph_w = np.einsum("kj,kjm->km", nw, phi[dofs])
    ph_p = np.einsum("kj,kjm->km", npsi, phi[dofs])
    g_res = np.array([
        np.einsum("kj,kj->k", nw, res[0]) - (ph_w**2) @ (1.0 / om2),
        np.einsum("kj,kj->k", npsi, res[0]) - (ph_w * ph_p) @ (1.0 / om2),
        np.einsum("kj,kj->k", npsi, res[1]) - (ph_p**2) @ (1.0 / om2)])
    return _ComplexModes(lam=lam, weight=weight,
                         Lin=np.ascontiguousarray(Lin),
                         Rw=np.ascontiguousarray(Rw),
                         Rv=np.ascontiguousarray(Rv),
                         Vinv=np.ascontiguousarray(Vinv[keep]),
                         Rw_weighted=np.ascontiguousarray(Rw * weight),
                         Rv_weighted=np.ascontiguousarray(Rv * weight),
                         g_res_x=xr - xc, g_res=np.ascontiguousarray(g_res),
                         spacing=s, n_modes=m)


@_njit
def _fast_loop(x, dt, speed, dofs, nw, npsi, elem, Gw, Gv, lam, Lin, Rw, Rv,
               g_res, g_res_dx, spacing, x_ref, g_el,
               a_grid, r_tab, r1_tab, r2_tab, k0, dk, tab_alpha, tab_beta,
               tab_ch, tab_c11, p0, torque, mass, inertia, radius, head,
               shear_mod, mu, curv_floor, c_r2, ch_fixed, n0, f0, gamma0, z0,
               vw0, out):
    """Time loop of the fast solver.

    ``Rw`` and ``Rv`` come multiplied by the modes' weights (2 for a
    conjugate pair).  Two passes over the complex modes per step: (A) the displacement and
    rotation-velocity outputs of the predicted state at the element's four
    DOFs (real parts of dot products); (B) once the contact forces are
    known, the modal input ``p``, the end-of-step state ``z = wz + G1 p``
    and its prediction for the next step, ``wz = e z + (G0 - G1) p``.  The
    instantaneous flexibilities ``sum G1 R L`` are element tables
    (``Gw``, ``Gv``: 4 x 4 per element), contracted with the shape
    functions.
    """
    n_steps = x.shape[0]
    k = lam.shape[0]
    e = np.exp(lam * dt)
    gam0_c = (e - 1.0) / lam
    gam1 = (e - 1.0 - lam * dt) / (lam * lam * dt)
    g0m1 = gam0_c - gam1
    wz = np.zeros(k, dtype=np.complex128)    # predicted state for the step
    cin = np.zeros(4)
    dd = np.zeros(4, dtype=np.int64)

    # ---- start: state z0, input at x[0] under the static load and creep
    for j in range(4):
        dd[j] = max(dofs[0, j], 0)
        cin[j] = (nw[0, j] * n0 - head * npsi[0, j] * f0) if dofs[0, j] >= 0 \
            else 0.0
    w_r = 0.0
    for j in range(4):
        if dofs[0, j] < 0:
            continue
        sw = 0.0
        for q in range(k):
            sw += (Rw[dofs[0, j], q] * z0[q]).real
        w_r += nw[0, j] * sw
    for q in range(k):
        p = (Lin[dd[0], q] * cin[0] + Lin[dd[1], q] * cin[1]
             + Lin[dd[2], q] * cin[2] + Lin[dd[3], q] * cin[3])
        wz[q] = e[q] * z0[q] + g0m1[q] * p
    xb = (x[0] - x_ref) % spacing
    gres = _interp_uniform(0.0, g_res_dx, g_res[0], xb) + g_el[0]
    gres_pw = _interp_uniform(0.0, g_res_dx, g_res[1], xb)
    gres_pp = _interp_uniform(0.0, g_res_dx, g_res[2], xb)
    psi_res = gres_pw * n0 - head * gres_pp * f0
    w_r += gres * n0 - head * gres_pw * f0
    res = _contact_inputs(0, 0.0, a_grid, r_tab, r1_tab, r2_tab, k0, dk,
                          tab_alpha, tab_beta, tab_ch, tab_c11, radius,
                          curv_floor, c_r2, ch_fixed)
    r, r1, r2, kx, alpha, beta, ch, c11 = res[:8]
    d_static = (n0 / ch) ** (2.0 / 3.0)
    zw = w_r + d_static - r
    vw = vw0
    omega = speed * (1.0 + gamma0) / radius
    n_c = n0
    f_c = f0
    a_prev = alpha * n0 ** (1.0 / 3.0)
    _store(out, 0, n_c, f_c, gamma0, a_prev, beta * n0 ** (1 / 3), zw, w_r,
           0.0, r, r1, r2, kx)
    lost = 0
    floored = 0
    outside = 0
    unconverged = 0
    for i in range(1, n_steps):
        # -- pass A: outputs of the predicted state at the element's DOFs
        for j in range(4):
            dd[j] = max(dofs[i, j], 0)
        sw0 = sw1 = sw2 = sw3 = 0.0
        sv0 = sv1 = sv2 = sv3 = 0.0
        rw0 = Rw[dd[0]]
        rw1 = Rw[dd[1]]
        rw2 = Rw[dd[2]]
        rw3 = Rw[dd[3]]
        rv0 = Rv[dd[0]]
        rv1 = Rv[dd[1]]
        rv2 = Rv[dd[2]]
        rv3 = Rv[dd[3]]
        for q in range(k):
            zr = wz[q].real
            zi = wz[q].imag
            a0 = rw0[q]
            a1 = rw1[q]
            a2 = rw2[q]
            a3 = rw3[q]
            b0 = rv0[q]
            b1 = rv1[q]
            b2 = rv2[q]
            b3 = rv3[q]
            sw0 += a0.real * zr - a0.imag * zi
            sw1 += a1.real * zr - a1.imag * zi
            sw2 += a2.real * zr - a2.imag * zi
            sw3 += a3.real * zr - a3.imag * zi
            sv0 += b0.real * zr - b0.imag * zi
            sv1 += b1.real * zr - b1.imag * zi
            sv2 += b2.real * zr - b2.imag * zi
            sv3 += b3.real * zr - b3.imag * zi
        rw_z = (nw[i, 0] * sw0 + nw[i, 1] * sw1 + nw[i, 2] * sw2
                + nw[i, 3] * sw3)
        rv_z = (npsi[i, 0] * sv0 + npsi[i, 1] * sv1 + npsi[i, 2] * sv2
                + npsi[i, 3] * sv3)
        g_ww = 0.0
        g_wf = 0.0
        g_pw = 0.0
        g_pf = 0.0
        el = elem[i]
        for j in range(4):
            for l in range(4):
                g_ww += nw[i, j] * Gw[el, j, l] * nw[i, l]
                g_wf += nw[i, j] * Gw[el, j, l] * npsi[i, l]
                g_pw += npsi[i, j] * Gv[el, j, l] * nw[i, l]
                g_pf += npsi[i, j] * Gv[el, j, l] * npsi[i, l]
        # residual (truncated modes, quasi-static) and in-element parts:
        # w = rw_z + (g_ww + gres) N - head (g_wf + gres_pw) F
        # psi_dot = rv_z + g_pw N - head g_pf F + d/dt(psi_res)
        xb = (x[i] - x_ref) % spacing
        gres = _interp_uniform(0.0, g_res_dx, g_res[0], xb) + g_el[i]
        gres_pw = _interp_uniform(0.0, g_res_dx, g_res[1], xb)
        gres_pp = _interp_uniform(0.0, g_res_dx, g_res[2], xb)
        res = _contact_inputs(i, a_prev, a_grid, r_tab, r1_tab, r2_tab, k0,
                              dk, tab_alpha, tab_beta, tab_ch, tab_c11,
                              radius, curv_floor, c_r2, ch_fixed)
        r, r1, r2, kx, alpha, beta, ch, c11 = res[:8]
        floored += res[8]
        outside += res[9]
        n_c, f_c, zw, vw, omega, gam, w_r, psid, ok = _wheel_step(
            dt, speed, zw, vw, omega, n_c, f_c, rw_z, g_ww + gres,
            -head * (g_wf + gres_pw), rv_z - psi_res / dt,
            g_pw + gres_pw / dt, -head * (g_pf + gres_pp / dt), r, ch, alpha,
            beta, c11, shear_mod, mu, p0, torque, mass, inertia, radius, head)
        psi_res = gres_pw * n_c - head * gres_pp * f_c
        # -- pass B: modal input p at the end of the step; the state at the
        #    end of this step, z = wz + G1 p, predicted on to the next one
        for j in range(4):
            cin[j] = (nw[i, j] * n_c - head * npsi[i, j] * f_c) \
                if dofs[i, j] >= 0 else 0.0
        c0 = cin[0]
        c1 = cin[1]
        c2 = cin[2]
        c3 = cin[3]
        l0 = Lin[dd[0]]
        l1 = Lin[dd[1]]
        l2 = Lin[dd[2]]
        l3 = Lin[dd[3]]
        for q in range(k):
            p = l0[q] * c0 + l1[q] * c1 + l2[q] * c2 + l3[q] * c3
            wz[q] = e[q] * (wz[q] + gam1[q] * p) + g0m1[q] * p
        a_prev = _end_of_step(out, i, n_c, f_c, gam, alpha, beta, zw, w_r,
                              head * psid, r, r1, r2, kx)
        lost += n_c <= 0.0
        unconverged += not ok
    return lost, floored, outside, unconverged


@_njit
def _end_of_step(out, i, n_c, f_c, gam, alpha, beta, zw, w_r, us, r, r1, r2,
                 kx):
    """Store step ``i`` and return the patch semi-axis for the next step."""
    n_pos = max(n_c, 0.0)
    a = alpha * n_pos ** (1.0 / 3.0)
    _store(out, i, n_c, f_c, gam, a, beta * n_pos ** (1.0 / 3.0), zw, w_r,
           us, r, r1, r2, kx)
    return a


@_njit
def _store(out, i, n_c, f_c, gam, a, b, zw, w_r, us, r, r1, r2, kx):
    out[0, i] = n_c
    out[1, i] = f_c
    out[2, i] = gam
    out[3, i] = a
    out[4, i] = b
    out[5, i] = zw
    out[6, i] = w_r
    out[7, i] = us
    out[8, i] = r
    out[9, i] = r1
    out[10, i] = r2
    out[11, i] = kx


@_njit
def _wheel_step(dt, speed, zw, vw, omega, n_prev, f_prev, w_star, c_ww,
                c_wf, p_star, c_pw, c_pf, r, ch, alpha, beta, c11, shear_mod,
                mu, p0, torque, mass, inertia, radius, head):
    """Advance the wheel and solve the contact at the end of one step.

    Rail at the end of the step: ``w = w_star + c_ww N + c_wf F`` and
    ``psi_dot = p_star + c_pw N + c_pf F``.  Wheel: exact first-order-hold
    update of a free mass and a free rotor.
    """
    f_prev_v = p0 - n_prev
    z_star = zw + dt * vw + dt * dt / mass * (f_prev_v / 3.0 + p0 / 6.0)
    cz = dt * dt / (6.0 * mass)
    om_star = omega + dt / (2.0 * inertia) * (2.0 * torque - radius * f_prev)
    c_om = dt * radius / (2.0 * inertia)
    # approach d = z - w + r = d0 - (cz + c_ww) N - c_wf F
    d0 = z_star - w_star + r
    # creepage = (R Omega - v + head psi_dot) / v
    gam0 = (radius * om_star - speed + head * p_star) / speed
    c_g = (radius * c_om - head * c_pf) / speed
    c_gn = head * c_pw / speed
    kc_unit = shear_mod * alpha * beta * c11
    n_c, f_c, ok = _solve_contact(d0, cz + c_ww, c_wf, gam0, c_g, c_gn, ch,
                                  kc_unit, mu, n_prev, f_prev)
    zw_new = z_star - cz * n_c
    vw_new = vw + dt / (2.0 * mass) * (2.0 * p0 - n_prev - n_c)
    om_new = om_star - c_om * f_c
    w_r = w_star + c_ww * n_c + c_wf * f_c
    psid = p_star + c_pw * n_c + c_pf * f_c
    gam = (radius * om_new - speed + head * psid) / speed
    return n_c, f_c, zw_new, vw_new, om_new, gam, w_r, psid, ok


def _quasi_static_start(S: _Setup, model):
    """Track state of a load moving steadily through ``x_load[0]``.

    Displacements: the static solution under the static wheel load and the
    steady creep force; velocities: ``v`` times its derivative with respect
    to the load position (zero for a fixed load).  Starting from this state
    instead of rest removes the start-up transient of the lightly damped
    first track resonance.

    Returns
    -------
    u0, v0 : numpy.ndarray
        Track displacements and velocities (free DOFs).
    wheel_velocity : float, m/s
        Vertical velocity of the rail under the wheel, which the wheel
        shares at the start.
    """
    lu = _static_lu(model)
    x0, x1 = S.x_load[0], S.x_load[1]
    dofs, nw, npsi = model.rail_shape(np.array([x0, x1]))
    g_el = S.g_el[:2]
    u, w = [], []
    for j in range(2):
        f = np.zeros(model.n_dof)
        np.add.at(f, dofs[j], nw[j] * S.n0 - S.head * npsi[j] * S.f0)
        u.append(lu.solve(f))
        w.append(float(nw[j] @ u[j][dofs[j]]) + g_el[j] * S.n0)
    return u[0], (u[1] - u[0]) / S.dt, (w[1] - w[0]) / S.dt


@functools.lru_cache(maxsize=8)
def _static_lu_cached(track):
    return spla.splu(trk.build(track).K.tocsc())


def _static_lu(model):
    return _static_lu_cached(model.track)


def _element_tables(dofs, cm, dt):
    """Instantaneous-flexibility tables of the elements the wheel crosses.

    For the element with DOFs ``d`` (4 of them) and the end-of-step weight
    ``G1 = (e^{lam dt} - 1 - lam dt) / (lam^2 dt)`` of each complex mode,
    ``Gw[j, l] = sum_q weight_q Re(G1_q Rw[d_j, q] Lin[d_l, q])`` (and
    ``Gv`` with the velocity output ``Rv``): contracted with the shape
    functions they give the rail displacement / rotation velocity at the
    wheel per unit force or moment applied there during the step.

    Returns
    -------
    elem : numpy.ndarray of int, (n_steps,)
        Row of the tables for each step.
    Gw, Gv : numpy.ndarray, (n_elements, 4, 4)
    """
    uniq, elem = np.unique(dofs, axis=0, return_inverse=True)
    lam = cm.lam
    g1 = (np.exp(lam * dt) - 1.0 - lam * dt) / (lam * lam * dt)
    wg = cm.weight * g1
    ok = (uniq >= 0)[:, :, None]
    L = np.where(ok, cm.Lin[uniq], 0.0)          # (n_el, 4, k)
    Rw = np.where(ok, cm.Rw[uniq], 0.0)
    Rv = np.where(ok, cm.Rv[uniq], 0.0)
    Gw = np.einsum("ejq,elq,q->ejl", Rw, L, wg).real
    Gv = np.einsum("ejq,elq,q->ejl", Rv, L, wg).real
    return (np.ascontiguousarray(elem.ravel()), np.ascontiguousarray(Gw),
            np.ascontiguousarray(Gv))


def _run_fast(S: _Setup, track: Track, numerics: Numerics):
    f_max = numerics.f_max_hz if numerics.f_max_hz is not None else math.inf
    cm = complex_modes(track, f_max)
    model = trk.build(track)
    out = np.zeros((12, S.x.size))
    u0, v0, vw0 = _quasi_static_start(S, model)
    md = _modes(track, f_max)
    mu0 = md.shapes.T @ (model.M @ u0)
    mv0 = md.shapes.T @ (model.M @ v0)
    z0 = cm.Vinv @ np.concatenate([mu0, mv0])
    elem, Gw, Gv = _element_tables(S.dofs, cm, S.dt)
    counts = _fast_loop(
        S.x_load, S.dt, S.speed, S.dofs, S.nw, S.npsi, elem, Gw, Gv, cm.lam,
        cm.Lin, cm.Rw_weighted, cm.Rv_weighted, cm.g_res,
        cm.g_res_x[1] - cm.g_res_x[0], cm.spacing,
        model.centre_sleeper_x, S.g_el, S.a_grid, S.r_tab, S.r1_tab, S.r2_tab, S.k0,
        S.dk, S.tab_alpha, S.tab_beta, S.tab_ch, S.tab_c11, S.p0, S.torque,
        S.mass, S.inertia, S.radius, S.head, S.shear_modulus, S.mu,
        S.curv_floor, S.c_r2, S.ch_fixed, S.n0, S.f0, S.gamma0,
        np.ascontiguousarray(z0), vw0, out)
    return out, counts, {"modes": cm.n_modes}


# ---- reference solver: Newmark on the full FE system ---------------------

def _run_reference(S: _Setup, track: Track, numerics: Numerics):
    model = trk.build(track)
    M, C, K = model.M, model.C, model.K
    dt = S.dt
    keff = (K + (2.0 / dt) * C + (4.0 / dt**2) * M).tocsc()
    lu = spla.splu(keff)
    n_dof = model.n_dof
    out = np.zeros((12, S.x.size))

    # quasi-static start (as the fast solver), consistent acceleration
    u, v, vw0 = _quasi_static_start(S, model)
    a = spla.splu(M.tocsc()).solve(-(C @ v))
    res = _contact_inputs(0, 0.0, S.a_grid, S.r_tab, S.r1_tab, S.r2_tab,
                          S.k0, S.dk, S.tab_alpha, S.tab_beta, S.tab_ch,
                          S.tab_c11, S.radius, S.curv_floor, S.c_r2,
                          S.ch_fixed)
    r, r1, r2, kx, alpha, beta, ch, c11 = res[:8]
    w_r = float(S.nw[0] @ u[S.dofs[0]]) + S.g_el[0] * S.n0
    zw = w_r + (S.n0 / ch) ** (2 / 3) - r
    vw = vw0
    omega = S.speed * (1 + S.gamma0) / S.radius
    n_c, f_c = S.n0, S.f0
    a_prev = alpha * S.n0 ** (1 / 3)
    _store(out, 0, n_c, f_c, S.gamma0, a_prev, beta * S.n0 ** (1 / 3), zw,
           w_r, 0.0, r, r1, r2, kx)
    lost = floored = outside = unconverged = 0
    rhs = np.zeros((n_dof, 3))
    for i in range(1, S.x.size):
        dofs, nw, npsi = S.dofs[i], S.nw[i], S.npsi[i]
        rhs[:, 0] = M @ ((4 / dt**2) * u + (4 / dt) * v + a) + C @ (
            (2 / dt) * u + v)
        rhs[:, 1] = 0.0
        rhs[:, 2] = 0.0
        np.add.at(rhs[:, 1], dofs, nw)
        np.add.at(rhs[:, 2], dofs, npsi)
        sol = lu.solve(rhs)
        us, un, um = sol[:, 0], sol[:, 1], sol[:, 2]
        # psi_dot^{n+1} = 2/dt (u^{n+1} - u^n) - v^n at the contact point
        w_star = nw @ us[dofs]
        c_ww, c_wm = nw @ un[dofs], nw @ um[dofs]
        p_star = npsi @ ((2 / dt) * (us[dofs] - u[dofs]) - v[dofs])
        c_pw = (2 / dt) * (npsi @ un[dofs])
        c_pm = (2 / dt) * (npsi @ um[dofs])
        res = _contact_inputs(i, a_prev, S.a_grid, S.r_tab, S.r1_tab,
                              S.r2_tab, S.k0, S.dk, S.tab_alpha, S.tab_beta,
                              S.tab_ch, S.tab_c11, S.radius, S.curv_floor,
                              S.c_r2, S.ch_fixed)
        r, r1, r2, kx, alpha, beta, ch, c11 = res[:8]
        floored += res[8]
        outside += res[9]
        n_c, f_c, zw, vw, omega, gam, w_r, psid, ok = _wheel_step(
            dt, S.speed, zw, vw, omega, n_c, f_c, w_star, c_ww + S.g_el[i],
            -S.head * c_wm, p_star, c_pw, -S.head * c_pm, r, ch, alpha, beta,
            c11, S.shear_modulus, S.mu, S.p0, S.torque, S.mass, S.inertia,
            S.radius, S.head)
        u_new = us + un * n_c - S.head * um * f_c
        a_new = (4 / dt**2) * (u_new - u) - (4 / dt) * v - a
        v = v + 0.5 * dt * (a + a_new)
        u, a = u_new, a_new
        a_prev = _end_of_step(out, i, n_c, f_c, gam, alpha, beta, zw, w_r,
                              S.head * psid, r, r1, r2, kx)
        lost += n_c <= 0
        unconverged += not ok
    return out, (lost, floored, outside, unconverged), {"dofs": n_dof}


# --------------------------------------------------------------------------
# Public entry point
# --------------------------------------------------------------------------

def simulate(track: Track, wheelset: Wheelset, profile: rough.Profile,
             speed_kmh: float | None = None, solver: str = "fast",
             contact: Contact = CONTACT, wear: Wear = WEAR,
             numerics: Numerics = Numerics(),
             fixed_load_x_m: float | None = None) -> PassageResult:
    """Simulate one driven wheelset passage and the wear it leaves.

    Parameters
    ----------
    track : railcorr.params.Track
    wheelset : railcorr.params.Wheelset
    profile : railcorr.roughness.Profile
        Roughness along the rail (m, positive up) in model coordinates,
        covering the run-in, the evaluated bays and the run-out
        (:func:`evaluation_window`); e.g. from
        :func:`railcorr.roughness.synthesize` or a CSV.
    speed_kmh : float, km/h, optional
        Running speed; ``None`` takes ``wheelset.nominal_speed``.
    solver : {"fast", "reference"}
    contact : railcorr.params.Contact
    wear : railcorr.params.Wear
    numerics : Numerics
    fixed_load_x_m : float, m, optional
        Validation mode: the wheel load stays at this model position while
        the roughness moves under it at the running speed (the linearised
        frequency-domain models' "moving irregularity"); ``None`` (default)
        is the moving-mass model.

    Returns
    -------
    PassageResult

    Notes
    -----
    The wheel starts at ``run_in_bays`` before the evaluated bays from the
    static equilibrium of the track under the static wheel load and the
    steady creep force, with the steady-state creepage; the roughness is
    faded in over the first ``taper_bays`` of the run-in.  Loss of contact
    gives ``N = 0`` and ``F = 0`` (counted in ``diagnostics``).
    """
    checks.choice("solver", solver, ("fast", "reference"))
    checks.instance("track", track, Track)
    checks.instance("wheelset", wheelset, Wheelset)
    checks.instance("profile", profile, rough.Profile)
    checks.instance("contact", contact, Contact)
    checks.instance("wear", wear, Wear)
    checks.instance("numerics", numerics, Numerics)
    if speed_kmh is None:
        speed = wheelset.nominal_speed
    else:
        speed = kmh(float(checks.number("speed_kmh", speed_kmh, 0, 500,
                                        lo_open=True, unit="km/h")))
    if (solver == "fast" and numerics.f_max_hz is not None
            and not track.regular):
        raise ValueError(
            f"Numerics.f_max_hz = {numerics.f_max_hz!r} Hz: truncated modes "
            "take their residual flexibility from one bay, which needs a "
            "regular track; an irregular track (Track.sleeper_spacings) "
            "needs f_max_hz = None (all modes)")
    t_start = time.perf_counter()
    if fixed_load_x_m is not None:
        fixed_load_x_m = trk.build(track).position_x(float(fixed_load_x_m))
    S = _prepare(track, wheelset, profile, speed, contact, numerics,
                 fixed_load_x_m)
    t_prep = time.perf_counter()
    run = _run_fast if solver == "fast" else _run_reference
    out, (lost, floored, outside, unconverged), info = run(S, track,
                                                            numerics)
    t_loop = time.perf_counter()
    result = _finish(S, out, track, wheelset, contact, wear, numerics, solver)
    result.diagnostics.update(
        lost_contact_steps=int(lost), floored_curvature_steps=int(floored),
        patch_outside_filter_table=int(outside),
        unconverged_contact_steps=int(unconverged), steps=int(S.x.size - 1),
        prepare_s=t_prep - t_start, loop_s=t_loop - t_prep,
        total_s=time.perf_counter() - t_start, **info)
    return result


def _finish(S, out, track, wheelset, contact, wear, numerics, solver):
    N, F, gam, a, b, zw, w_r, us, r, r1, r2, kx = out
    R = wheelset.wheel_radius
    # contact-point speed v / (1 - R r''), with the same floor as Hertz
    if numerics.contact_speed:
        vc = S.speed / np.maximum(1.0 - R * r2, numerics.curvature_floor)
    else:
        vc = np.full(S.x.size, S.speed)
    depth = wr.depth_rate(S.speed, F, gam, b, vc, wear)
    n_avg = max(1, int(round(numerics.averaging_window / S.dt)))
    depth_avg = wr.moving_mean(depth, n_avg)
    x_wear = S.x.copy()
    if numerics.contact_shift:
        x_wear = x_wear + R * r1
    x_wear = x_wear + wr.wear_offset(numerics.wear_offset, a, F, N,
                                     contact.friction)
    x_start, x_end = evaluation_window(track, numerics)
    n_grid = int(round((x_end - x_start) / numerics.wear_dx))
    grid = x_start + numerics.wear_dx * np.arange(n_grid)
    depth_grid, reversals = wr.deposit(x_wear, depth_avg, grid)
    res = PassageResult(
        time=S.dt * np.arange(S.x.size), x=S.x, normal_force=N,
        creep_force=F, creepage=gam, a=a, b=b, contact_speed=vc,
        wheel_displacement=zw, rail_displacement=w_r,
        rail_surface_velocity=us, roughness=r,
        frictional_power=S.speed * F * gam, wear_x=grid,
        wear_depth=depth_grid, speed=S.speed, track=track,
        wheelset=wheelset, solver=solver, numerics=numerics)
    res.diagnostics["wear_position_reversals"] = reversals
    return res


def wear_spectrum(results: Sequence[PassageResult], lambda_min_m=0.008,
                  lambda_max_m=0.125):
    """1/3-octave spectrum of the wear after one passage (Fig. 4(a)).

    Parameters
    ----------
    results : sequence of PassageResult
        One per roughness realisation.

    Returns
    -------
    pandas.Series
        Energy average over the realisations of the band levels of the wear
        depth, dB re 1 um, indexed by centre wavelength (m).
    """
    if len(results) == 0:
        raise ValueError("wear_spectrum needs at least one passage result")
    spectra = [rough.band_levels(res.wear_x, res.wear_depth,
                                 lambda_min_m=lambda_min_m,
                                 lambda_max_m=lambda_max_m)
               for res in results]
    return rough.average_spectra(spectra)


def startup_transient(result: PassageResult):
    """Bay-to-bay periodicity of the normal force along a passage.

    On a smooth rail the steady response to the sleeper passing repeats
    every bay; what does not repeat is the start-up transient.  For each bay
    from the start of the run this returns the largest change of the normal
    force from that bay to the next, so a reader sees where the transient
    has died out relative to the evaluated bays.

    Returns
    -------
    pandas.DataFrame
        Indexed by bay number from the start; columns ``x_start_m``,
        ``evaluated`` (bool), ``periodicity_error_N`` and
        ``sleeper_modulation_N`` (peak to peak within the bay).
    """
    import pandas as pd

    s = result.track.sleeper.spacing
    x, n = result.x, result.normal_force
    nxt = np.interp(x + s, x, n)
    rows = []
    n_bays = int((x[-1] - x[0]) // s) - 1
    for k in range(n_bays):
        sel = (x >= x[0] + k * s) & (x < x[0] + (k + 1) * s)
        x0 = x[0] + k * s
        rows.append({"x_start_m": x0,
                     "evaluated": bool(x0 >= result.wear_x[0] - 1e-9),
                     "periodicity_error_N": float(np.abs(nxt[sel] - n[sel]).max()),
                     "sleeper_modulation_N": float(n[sel].max() - n[sel].min())})
    return pd.DataFrame(rows).rename_axis("bay")


# --------------------------------------------------------------------------
# Cases and their runs: the paper's four cases of Fig. 4(a)
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class Case:
    """One passage case: a wheelset at a speed (km/h), with a label.

    Attributes
    ----------
    label : str
    wheelset : railcorr.params.Wheelset
    speed_kmh : float, km/h
    target_key : str
        The key of the paper's value for this case in
        :func:`railcorr.paper_targets` (its peak wear band), or ``""``.
    """

    label: str
    wheelset: Wheelset
    speed_kmh: float
    target_key: str = ""


#: The paper's four cases of Fig. 4(a) -- passenger (ICM-III) and freight
#: (loco 1700) at 130 and 80 km/h -- with the keys of their peak wear bands
#: in :func:`railcorr.paper_targets`.  The one definition used by
#: :mod:`railcorr.linear`, :mod:`railcorr.reproduce` and the notebooks.
PAPER_CASES = (
    Case("passenger 130", ICM3_PASSENGER, 130.0, "wear_peak_passenger_130_mm"),
    Case("passenger 80", ICM3_PASSENGER, 80.0, "wear_peak_passenger_80_mm"),
    Case("freight 80", LOCO1700_FREIGHT, 80.0, "wear_peak_freight_80_mm"),
    Case("freight 130", LOCO1700_FREIGHT, 130.0, "wear_peak_freight_130_mm"))


def profiles(track: Track, seeds: Sequence[int]) -> list:
    """The initial-roughness profiles (Eq. 4) over the whole model, one per
    seed."""
    return [rough.synthesize(rough.initial_spectrum(), length_m=track.length,
                             seed=int(s)) for s in seeds]


def run_cases(track: Track, cases: Sequence[Case], profiles_: Sequence,
              numerics: Numerics = Numerics(), contact: Contact = CONTACT,
              progress: bool = True) -> dict:
    """Simulate every case over every profile.

    Parameters
    ----------
    track : railcorr.params.Track
    cases : sequence of Case
    profiles_ : sequence of railcorr.roughness.Profile
        One per realisation (e.g. :func:`profiles`).
    numerics : Numerics
    contact : railcorr.params.Contact
    progress : bool
        Show a tqdm bar over the runs.

    Returns
    -------
    dict
        ``{case.label: [PassageResult, ...]}`` in the order of ``profiles_``.
    """
    runs = [(c, p) for c in cases for p in profiles_]
    if progress:
        from tqdm.auto import tqdm
        runs = tqdm(runs, desc="passages")
    out = {c.label: [] for c in cases}
    for c, p in runs:
        out[c.label].append(simulate(track, c.wheelset, p,
                                     speed_kmh=c.speed_kmh, contact=contact,
                                     numerics=numerics))
    return out
