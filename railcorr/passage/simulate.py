"""Simulate one driven wheelset passage in the time domain (paper Sects. 4, 6).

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

import time
import warnings
from collections.abc import Sequence

import numpy as np

from railcorr import checks
from railcorr import roughness as rough
from railcorr import track as trk
from railcorr import wear as wr
from railcorr.params import (CONTACT, WEAR, Contact, Track, Wear, Wheelset,
                             kmh)
from railcorr.passage import finish as fin
from railcorr.passage.envelope import bridged_gaps
from railcorr.passage.fast import _run_fast
from railcorr.passage.reference import _run_reference
from railcorr.passage.result import PassageResult
from railcorr.passage.settings import Model, Numerics, evaluation_window
from railcorr.passage.setup import _prepare
from railcorr.validity import VALIDITY, RailcorrWarning, Validity, step_verdict

#: With ``Model.contact_geometry = "envelope"``: a move of the contact
#: point longer than this many wheel steps ``v dt`` in one step is a jump
#: across a bridged trough, and the rail inside gets no wear.  A contact
#: point moving smoothly goes ``v dt / (1 - R r'')``: four steps are
#: ``R r'' > 3/4``, within a quarter of bridging (the dwell and so the
#: wear there are at most a quarter of a flat rail's).
BRIDGE_JUMP_STEPS = 4.0


def simulate(track: Track, wheelset: Wheelset, profile: rough.Profile,
             speed_kmh: float | None = None, solver: str = "fast",
             contact: Contact = CONTACT, wear: Wear = WEAR,
             numerics: Numerics = Numerics(), model: Model = Model(),
             fixed_load_x_m: float | None = None,
             validity: Validity | None = VALIDITY) -> PassageResult:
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
        The numerical settings.
    model : Model
        The physics choices (default: the paper's model).
    fixed_load_x_m : float, m, optional
        Validation mode: the wheel load stays at this model position while
        the roughness moves under it at the running speed (the linearised
        frequency-domain models' "moving irregularity"); ``None`` (default)
        is the moving-mass model.
    validity : railcorr.validity.Validity or None
        The model's range of validity: a passage whose counts of lost
        contact, unconverged contact solves, floored curvatures, patches
        outside the filter table or wear-position folds exceed its
        thresholds emits a :class:`railcorr.validity.RailcorrWarning`
        naming them (the result is returned as computed, nothing is
        clipped).  ``None``: no check (a growth step checks its passages
        itself).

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
    return _simulate(track, wheelset, [profile], speed_kmh, solver, contact,
                     wear, numerics, model, fixed_load_x_m, validity)[0]


def simulate_many(track: Track, wheelset: Wheelset,
                  profiles: Sequence[rough.Profile],
                  speed_kmh: float | None = None, contact: Contact = CONTACT,
                  wear: Wear = WEAR, numerics: Numerics = Numerics(),
                  model: Model = Model(),
                  fixed_load_x_m: float | None = None,
                  validity: Validity | None = VALIDITY
                  ) -> list[PassageResult]:
    """The passages of one wheelset over several rails, in one compiled loop.

    The passages share the track, its modes, the wheel path, the contact
    tables, the speed and the time step; only the roughness differs (e.g.
    the realisations of a growth step).  The fast solver advances them
    together: per time step, one pass over the track's modes serves every
    profile (:func:`railcorr.passage.kernel._fast_loop`).  Each result is
    the one :func:`simulate` gives for that profile (the same arithmetic,
    bit for bit); the wall times in each result's ``diagnostics`` are the
    batch's, divided by the number of profiles (``batch`` says how many).

    Parameters
    ----------
    profiles : sequence of railcorr.roughness.Profile
        At least one.
    track, wheelset, speed_kmh, contact, wear, numerics, model, \
fixed_load_x_m, validity
        As for :func:`simulate` (the fast solver).

    Returns
    -------
    list of PassageResult
        In the order of ``profiles``.
    """
    if isinstance(profiles, rough.Profile):
        raise TypeError("profiles must be a sequence of railcorr.roughness."
                        "Profile, got one Profile (use simulate)")
    profiles = list(profiles)
    if not profiles:
        raise ValueError("profiles must hold at least one "
                         "railcorr.roughness.Profile, got none")
    return _simulate(track, wheelset, profiles, speed_kmh, "fast", contact,
                     wear, numerics, model, fixed_load_x_m, validity)


def _simulate(track, wheelset, profiles, speed_kmh, solver, contact, wear,
              numerics, model, fixed_load_x_m, validity):
    """:func:`simulate` over a list of profiles (the reference: one)."""
    checks.choice("solver", solver, ("fast", "reference"))
    checks.instance("model", model, Model)
    if solver == "reference" and model.tangential_contact == "transient":
        raise ValueError(
            "solver = 'reference' with Model.tangential_contact = "
            "'transient': the patch with memory runs in the fast solver "
            "only; allowed: solver = 'fast', or tangential_contact = "
            "'steady'")
    checks.instance("track", track, Track)
    checks.instance("wheelset", wheelset, Wheelset)
    for j, profile in enumerate(profiles):
        checks.instance("profile" if len(profiles) == 1 else f"profiles[{j}]",
                        profile, rough.Profile)
    checks.instance("contact", contact, Contact)
    checks.instance("wear", wear, Wear)
    checks.instance("numerics", numerics, Numerics)
    if validity is not None:
        checks.instance("validity", validity, Validity)
    if speed_kmh is None:
        speed = wheelset.nominal_speed
    else:
        speed = kmh(float(checks.number("speed_kmh", speed_kmh, 0, 500,
                                        lo_open=True, unit="km/h")))
    t_start = time.perf_counter()
    if fixed_load_x_m is not None:
        fixed_load_x_m = trk.build(track).position_x(float(fixed_load_x_m))
    S = _prepare(track, wheelset, profiles, speed, contact, numerics, model,
                 fixed_load_x_m)
    t_prep = time.perf_counter()
    if solver == "fast":
        outs, counts, info = _run_fast(S, track, numerics, model)
    else:
        outs, counts, info = _run_reference(S, track, numerics)
    t_loop = time.perf_counter()
    transient = info.pop("transient", None)
    if transient is None:
        results = [_finish(S, out, track, wheelset, contact, wear, numerics,
                           model, solver) for out in outs]
    else:
        x_rail, wb, cut, calls, bisected, exact = transient
        results = [_finish_transient(S, out, x_rail, wb[j], track, wheelset,
                                     wear, numerics, model, solver)
                   for j, out in enumerate(outs)]
        for result, c, k, b, e in zip(results, cut, calls, bisected, exact):
            result.diagnostics["transient_patch_cut_steps"] = int(c)
            result.diagnostics["transient_bisected_steps"] = int(b)
            result.diagnostics["transient_exact_geometry_steps"] = int(e)
            result.diagnostics["transient_calls_per_step"] = float(
                k / (S.x.size - 1))
    n = len(results)
    total = time.perf_counter() - t_start
    for result, (lost, floored, outside, unconverged) in zip(results, counts):
        result.diagnostics.update(
            lost_contact_steps=int(lost),
            floored_curvature_steps=int(floored),
            patch_outside_filter_table=int(outside),
            unconverged_contact_steps=int(unconverged),
            steps=int(S.x.size - 1), prepare_s=(t_prep - t_start) / n,
            loop_s=(t_loop - t_prep) / n, total_s=total / n, batch=n, **info)
        if validity is not None:
            _warn_outside(result, validity)
    return results


def _warn_outside(result: PassageResult, validity: Validity):
    """A :class:`RailcorrWarning` naming the counts outside ``validity``."""
    steps = result.diagnostics["steps"]
    broken = step_verdict([dict(result.diagnostics, passage_steps=steps)],
                          validity)
    if broken:
        counts = ", ".join(f"{k} {v}" for k, v in broken.items())
        warnings.warn(RailcorrWarning(
            f"the passage left the model's range of validity: {counts} of "
            f"{steps} time steps (thresholds: railcorr.validity)"),
            stacklevel=4)


def _finish(S, out, track, wheelset, contact, wear, numerics, model, solver,
            compiled=True):
    """The result of one rail's passage from its outputs ``out`` (12, n):
    the wear by the paper's rules through the compiled twin
    (:func:`railcorr.passage.finish.wear_centres`, bit for bit the numpy
    composition that ``compiled=False`` and the other rules use)."""
    envelope = model.contact_geometry == "envelope"
    if (compiled and not envelope and model.wear_spreading == "centre"
            and model.wear_products == "full"):
        return _finish_compiled(S, out, track, wheelset, contact, wear,
                                numerics, model, solver)
    N, F, gam, a, b, zw, w_r, us, r, r1, r2, kx = out
    R = wheelset.wheel_radius
    # contact-point speed v / (1 - R r''), with the same floor as Hertz
    if model.contact_speed:
        vc = S.speed / np.maximum(1.0 - R * r2, numerics.curvature_floor)
    else:
        vc = np.full(S.x.size, S.speed)
    if model.wear_products == "linear":
        depth = wr.depth_rate_linearised(S.speed, F, gam, b, vc, wear,
                                         (S.f0, S.gamma0, b[0], S.speed))
    else:
        depth = wr.depth_rate(S.speed, F, gam, b, vc, wear)
    if envelope:
        # the contact point of the envelope: r1 is the slope there.  Each
        # column of the filter table has its own, never decreasing; their
        # blend at the patch size of the instant can step back by the
        # difference of two columns' contact points (one has jumped a
        # trough, the other not yet): a rolling wheel's contact point
        # does not move back, so the running maximum is taken
        x_contact = np.maximum.accumulate(S.x + R * r1
                                          / np.sqrt(1.0 + r1 * r1))
    elif model.contact_shift:
        x_contact = S.x + R * r1
    else:
        x_contact = S.x.copy()
    grid = _wear_grid(track, numerics)
    max_gap = BRIDGE_JUMP_STEPS * S.speed * S.dt if envelope else None
    if model.wear_spreading == "centre":
        # the paper: the 0.2 ms mean, put at the wear centre
        n_avg = _averaging_steps(numerics, S.dt)
        x_wear = x_contact + wr.wear_offset(model.wear_offset, a, F, N,
                                            contact.friction)
        depth_grid, reversals = wr.deposit(x_wear, wr.moving_mean(
            depth, n_avg), grid, max_gap)
    else:
        q = wr.traction_ratio(F, N, contact.friction)
        x_wear = x_contact
        depth_grid = wr.spread(x_contact, depth, vc * S.dt, a, q, grid,
                               model.wear_spreading)
        reversals = int(np.count_nonzero(np.diff(x_contact) <= 0))
    res = _result(S, out, vc, grid, depth_grid, track, wheelset, solver,
                  numerics, model)
    res.diagnostics["wear_position_reversals"] = reversals
    if envelope:
        # a contact point at rest (the running maximum) is no fold: only
        # a wear position that moves back counts
        res.diagnostics["wear_position_reversals"] = int(
            np.count_nonzero(np.diff(x_wear) < 0))
        # the rail the contact point jumps over, in wheel steps: its share
        # of the passage's steps is the bridged share of the rail
        lo, hi = bridged_gaps(x_contact, max_gap)
        res.diagnostics["bridged_rail_steps"] = int(round(
            float(np.sum(hi - lo)) / (S.speed * S.dt)))
    return res


def _finish_transient(S, out, x_rail, wb, track, wheelset, wear, numerics,
                      model, solver):
    """The result of one rail's passage with the patch with memory: the
    depth of each rail point ``depth_scale x W / b`` from the frictional
    work over ``b`` it received in the patch (``wb``, J/m, on the rail
    points ``x_rail``, ``v dt`` apart), moved conservatively to the wear
    grid (:func:`railcorr.wear.deposit_cells`)."""
    grid = _wear_grid(track, numerics)
    depth_grid = wr.deposit_cells(x_rail, wr.depth_scale(wear) * wb, grid)
    vc = np.full(S.x.size, S.speed)
    res = _result(S, out, vc, grid, depth_grid, track, wheelset, solver,
                  numerics, model)
    res.diagnostics["wear_position_reversals"] = 0
    return res


def _averaging_steps(numerics, dt):
    """Steps of the paper's mean before the wear centre (0.2 ms), >= 1."""
    return max(1, int(round(numerics.averaging_window / dt)))


def _wear_grid(track, numerics):
    """The rail positions the wear is put on (the evaluated bays)."""
    x_start, x_end = evaluation_window(track, numerics)
    n_grid = int(round((x_end - x_start) / numerics.wear_dx))
    return x_start + numerics.wear_dx * np.arange(n_grid)


def _result(S, out, vc, grid, depth_grid, track, wheelset, solver, numerics,
            model):
    """The PassageResult of the outputs ``out`` (12, n), the contact speed
    ``vc`` and the wear ``depth_grid`` on ``grid``."""
    N, F, gam, a, b, zw, w_r, us, r, r1, r2, kx = out
    return PassageResult(
        time=S.dt * np.arange(S.x.size), x=S.x, normal_force=N,
        creep_force=F, creepage=gam, a=a, b=b, contact_speed=vc,
        wheel_displacement=zw, rail_displacement=w_r,
        rail_surface_velocity=us, roughness=r,
        frictional_power=S.speed * F * gam, wear_x=grid,
        wear_depth=depth_grid, speed=S.speed, track=track,
        wheelset=wheelset, solver=solver, numerics=numerics,
        model=model)


def _finish_compiled(S, out, track, wheelset, contact, wear, numerics,
                     model, solver):
    """:func:`_finish` by the paper's rules, the wear centres and their
    averaged depth in one compiled pass (:mod:`railcorr.passage.finish`)."""
    rows = out.T                       # (n, 12): a step's outputs together
    if not rows.flags.c_contiguous:
        rows = np.ascontiguousarray(rows)
    offset = model.wear_offset
    if isinstance(offset, str):
        kind = fin.CARTER if offset == "carter" else fin.NONE
        factor = 0.0
    else:
        kind, factor = fin.FIXED, float(offset)
    q_table, off_table = wr._carter_table()
    n = S.x.size
    vc, x_wear, depth = np.empty(n), np.empty(n), np.empty(n)
    fin.wear_centres(
        rows, S.x, float(S.speed), float(wheelset.wheel_radius),
        float(numerics.curvature_floor), wr.depth_scale(wear),
        float(contact.friction), kind, factor, q_table, off_table,
        bool(model.contact_shift), bool(model.contact_speed),
        _averaging_steps(numerics, S.dt), vc, x_wear, depth)
    grid = _wear_grid(track, numerics)
    depth_grid, reversals = wr.deposit(x_wear, depth, grid)
    res = _result(S, out, vc, grid, depth_grid, track, wheelset, solver,
                  numerics, model)
    res.diagnostics["wear_position_reversals"] = reversals
    return res
