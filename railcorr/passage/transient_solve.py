"""The contact solve with the patch with memory, compiled (private).

The contact solve of :mod:`railcorr.passage.contact_solve` with the creep
force of the non-steady contact (:mod:`railcorr.contact.transient`)
instead of the steady law: Newton on the step's linear model, on a patch
geometry held through the step (:func:`_solve_contact_transient`); the
same with the geometry following N at every call where that does not
settle (:func:`_solve_contact_exact`), and bisection on the creep force
where Newton does not (:func:`_transient_bracket`); the patch's start in
steady rolling (:func:`_transient_start`) and, once a step is accepted,
the swap of its state buffers and the work it leaves on the rail
(:func:`_transient_accept`), all compiled.  The state is
:class:`railcorr.passage.kernel_args._Transient`.  Every function keeps
IEEE arithmetic (``fastmath=False``: see :mod:`railcorr.passage.kernel`).
"""

from __future__ import annotations

import math

from railcorr.contact.transient import patch_shape as _tr_shape
from railcorr.contact.transient import patch_step as _tr_patch
from railcorr.contact.transient import transient_step as _tr_step
from railcorr._jit import njit as _njit
from railcorr._jit import njit_inline as _njit_inline
from railcorr.passage.contact_solve import _newton_start, _normal_law

#: Most calls of the transient step in one step's contact solve.
_TRANSIENT_CALLS = 8
#: The transient contact solve is accepted when the solution of the linear
#: model moves the point called at by less than this (scaled as the
#: residual of :func:`railcorr.passage.contact_solve._solve_contact`;
#: 1e-6 of mu N is a few 1e-2 N: the creepage written then differs from
#: the wheel's by c_g dF, about 1e-7 of it).  A node may change between
#: adhesion and slip, and (in :func:`_solve_contact_exact`) the patch's
#: size follows N^(1/3): the linear model about a trial point is then
#: exact only to first order.
_TRANSIENT_TOL = 1e-6
#: Most calls of the transient step in the bisection that takes over where
#: the Newton iteration of the transient contact solve did not settle.
_BRACKET_CALLS = 80
#: Most geometries made in one step before the exact solve takes over.
_GEOMETRY_TRIES = 3


@_njit
def _solve_contact_transient(d0, c_n, c_nf, gam0, c_g, c_gn, k_h, k23,
                             kc_unit, mu, n_guess, f_guess, lin_load, tension,
                             alpha, beta, u_old, aux_old, u_new, aux_new,
                             work, sh, es, eta, x, geometry_tol):
    """:func:`railcorr.passage.contact_solve._solve_contact` with the patch
    with memory, on a geometry held through the step.

    The patch's semi-axes and stiffness are made once
    (:func:`railcorr.contact.transient.patch_shape`) at the normal force
    the solve starts from (the last two steps' forces extrapolated), and
    the step is solved on that geometry
    (:func:`railcorr.contact.transient.patch_step`).  At a fixed geometry
    and state the creep force is piecewise linear in the creepage and in
    N, so the 2x2 Newton on its linear model (:func:`_linear_solve`) is
    exact unless a node changes between adhesion and slip: the first call
    is a trial at the start, the second, booking the work, as a rule the
    solution, accepted when the solution of its own linear model is the
    point called at (within :data:`_TRANSIENT_TOL`).  The geometry is
    kept if the solved N is within ``geometry_tol`` (a share) of the one
    it was made at (:data:`railcorr.passage.fast.TRANSIENT_GEOMETRY_TOL`;
    0: never), else made again at the solved N (at most
    :data:`_GEOMETRY_TRIES` geometries); where that does not settle, the
    solve whose geometry follows N at every call takes over
    (:func:`_solve_contact_exact`).  Returns ``(N, F, converged,
    |N_g|^(2/3), calls, how)``: ``N_g`` the normal force of the geometry
    used (the patch's ``a`` and ``b``), ``calls`` the calls of the node
    pass, ``how`` 0 on the held geometry, 1 on the geometry of N, 2 by
    that solve's bisection.
    """
    d, scale_d, scale_f, n, dn, n23 = _newton_start(
        d0, k_h, k23, mu, n_guess, f_guess, lin_load, tension)
    f = f_guess
    n_geo = n
    n23_geo = n23
    calls = 0
    for _ in range(_GEOMETRY_TRIES):
        if not n_geo > 0.0:
            break
        n13 = math.sqrt(n23_geo)
        a_g = alpha * n13
        b_g = beta * n13
        shape_sum, flex = _tr_shape(sh, eta, x, a_g, b_g, kc_unit * n23_geo)
        if not shape_sum > 0.0:
            break
        settled = False
        for call in range(_TRANSIENT_CALLS):
            g = gam0 + c_gn * n - c_g * f
            # the first call a trial (no work booked): on a held geometry
            # the second is, as a rule, the solution
            booked = call > 0
            ft, slope, slip, _ = _tr_patch(
                u_old, aux_old, u_new, aux_new, work, sh, es, eta, x, g, n,
                a_g, b_g, mu, shape_sum, flex, booked)
            calls += 1
            dd, ff = _linear_solve(d, f, n, dn, g, ft, slope, slip, d0, c_n,
                                   c_nf, gam0, c_g, c_gn, k_h, k23, lin_load,
                                   tension, scale_d, scale_f)
            if abs(dd - d) / scale_d + abs(ff - f) / scale_f < _TRANSIENT_TOL:
                if booked:
                    settled = True
                    break
                # accepted at once: the same point again, booking its work
                # (the same force, bit for bit)
                continue
            d = dd
            f = ff
            n, dn, n23 = _normal_law(d, k_h, k23, lin_load, tension)
        if not settled:
            break
        if abs(n - n_geo) <= geometry_tol * n_geo:
            return n, ft, True, n23_geo, calls, 0
        n_geo = n
        n23_geo = n23
    n, f, ok, n23, more, bisected = _solve_contact_exact(
        d0, c_n, c_nf, gam0, c_g, c_gn, k_h, k23, kc_unit, mu, n_guess,
        f_guess, lin_load, tension, alpha, beta, u_old, aux_old, u_new,
        aux_new, work, sh, es, eta, x)
    return n, f, ok, n23, calls + more, 2 if bisected else 1


@_njit
def _solve_contact_exact(d0, c_n, c_nf, gam0, c_g, c_gn, k_h, k23, kc_unit,
                         mu, n_guess, f_guess, lin_load, tension, alpha,
                         beta, u_old, aux_old, u_new, aux_new, work, sh, es,
                         eta, x):
    """:func:`railcorr.passage.contact_solve._solve_contact` with the patch
    with memory (:func:`railcorr.contact.transient.transient_step`), its
    geometry following N exactly.

    Each call of the step at a trial ``(gamma, N)`` gives the force and,
    at the fixed state, its slope in the creepage and its slip part (the
    force carried at the bound, growing as N: ``dF/dN = slip/N``); the
    2x2 Newton of the steady solve is solved on that linear model (the
    normal law exact), and the step is called again at the solution, until the
    solution is the point called at: the force is then exactly the step's
    at the state it wrote.  Piecewise linear at fixed state, the model is
    exact unless a node changes between adhesion and slip: two calls a
    step as a rule.  Where it does not settle within
    :data:`_TRANSIENT_CALLS` calls (the force at fixed state jumps where
    the patch's size moves a node past the trailing edge, and the
    iteration cycles across the jump), bisection takes over
    (:func:`_transient_bracket`).  Returns ``(N, F, converged,
    |N|^(2/3), calls, bisected)``.
    """
    d, scale_d, scale_f, n, dn, n23 = _newton_start(
        d0, k_h, k23, mu, n_guess, f_guess, lin_load, tension)
    f = f_guess
    ft = 0.0
    # the called points on either side of the solution: the creep force
    # with a residual f - F < 0 and > 0 (from the second call on, where
    # the normal equation holds at the point called)
    f_neg = f_pos = 0.0
    has_neg = has_pos = False
    for call in range(_TRANSIENT_CALLS):
        g = gam0 + c_gn * n - c_g * f
        n13 = math.sqrt(n23)
        # the first call a trial (no work booked): as a rule the second
        # is the accepted one
        ft, slope, slip, _ = _tr_step(
            u_old, aux_old, u_new, aux_new, work, sh, es, eta, x, g, n,
            alpha * n13, beta * n13, kc_unit * n23, mu, call > 0)
        if call > 0:
            if f < ft:
                f_neg = f
                has_neg = True
            else:
                f_pos = f
                has_pos = True
        dd, ff = _linear_solve(d, f, n, dn, g, ft, slope, slip, d0, c_n, c_nf,
                               gam0, c_g, c_gn, k_h, k23, lin_load, tension,
                               scale_d, scale_f)
        if abs(dd - d) / scale_d + abs(ff - f) / scale_f < _TRANSIENT_TOL:
            if call == 0:       # accepted at once: book its work
                _tr_step(u_old, aux_old, u_new, aux_new, work, sh, es, eta,
                         x, g, n, alpha * n13, beta * n13, kc_unit * n23,
                         mu, True)
            if n <= 0.0 and tension == 0.0:
                return 0.0, 0.0, True, 0.0, call + 1, False
            return n, ft, True, n23, call + 1, False
        d = dd
        f = ff
        n, dn, n23 = _normal_law(d, k_h, k23, lin_load, tension)
    n, f, ok, n23, calls = _transient_bracket(
        d0, c_n, c_nf, gam0, c_g, c_gn, k_h, k23, kc_unit, mu, lin_load,
        tension, alpha, beta, u_old, aux_old, u_new, aux_new, work, sh, es,
        eta, x, scale_d, scale_f, d, f, f_neg, f_pos, has_neg, has_pos)
    if n <= 0.0 and tension == 0.0:
        return 0.0, 0.0, ok, 0.0, _TRANSIENT_CALLS + calls, True
    return n, f, ok, n23, _TRANSIENT_CALLS + calls, True


@_njit_inline
def _linear_solve(d, f, n, dn, g, ft, slope, slip, d0, c_n, c_nf, gam0, c_g,
                  c_gn, k_h, k23, lin_load, tension, scale_d, scale_f):
    """The step's equations solved on the linear model of the creep force
    about the point called at ``(d, f)`` (normal force ``n``, creepage
    ``g``, force ``ft`` with its ``slope`` and ``slip`` part), the normal
    law exact: 2x2 Newton.  Returns the solution ``(d, f)``."""
    # dF/dN: the force at the bound grows as N; the adhering part
    # keeps its displacements, and its stiffness b/L does not change
    fn = slip / n if n > 0.0 else 0.0
    dd = d
    ff = f
    nn, dnn = n, dn
    for it in range(40):
        gg = gam0 + c_gn * nn - c_g * ff
        r1 = dd - d0 + c_n * nn + c_nf * ff
        r2 = ff - (ft + slope * (gg - g) + fn * (nn - n))
        if abs(r1) / scale_d + abs(r2) / scale_f < 1e-13:
            break
        j11 = 1.0 + c_n * dnn
        j21 = -(slope * c_gn + fn) * dnn
        j22 = 1.0 + slope * c_g
        det = j11 * j22 - c_nf * j21
        if det == 0.0:
            break
        dd -= (r1 * j22 - r2 * c_nf) / det
        ff -= (j11 * r2 - j21 * r1) / det
        nn, dnn, _ = _normal_law(dd, k_h, k23, lin_load, tension)
    return dd, ff


@_njit
def _approach_at(f, d, d0, c_n, c_nf, k_h, k23, lin_load, tension, scale_d):
    """The approach that balances the normal equation at the creep force
    ``f``: ``d - d0 + c_n N(d) + c_nf f = 0`` (Newton from ``d``; the
    left side grows with ``d``, convex, so the root is unique)."""
    for _ in range(60):
        n, dn, _ = _normal_law(d, k_h, k23, lin_load, tension)
        r = d - d0 + c_n * n + c_nf * f
        if abs(r) / scale_d < 1e-14:
            break
        d -= r / (1.0 + c_n * dn)
    return d


@_njit
def _transient_bracket(d0, c_n, c_nf, gam0, c_g, c_gn, k_h, k23, kc_unit, mu,
                       lin_load, tension, alpha, beta, u_old, aux_old, u_new,
                       aux_new, work, sh, es, eta, x, scale_d, scale_f, d, f,
                       f_neg, f_pos, has_neg, has_pos):
    """The contact solve of :func:`_solve_contact_transient` by bisection
    on the creep force, where its Newton iteration did not settle.

    On one unknown, ``f``: the normal equation is solved for the approach
    at ``f`` (:func:`_approach_at`), the step is called at the creepage
    and load that follow, and the residual is ``f - F``.  Starting from
    the points the Newton iteration called (``f_neg`` with a residual
    < 0, ``f_pos`` > 0, where known), a bracket is found by steps that
    double, then halved until it is shorter than :data:`_TRANSIENT_TOL`
    of ``scale_f``.  At a fixed state the force jumps where a node of the
    grid passes the trailing edge as the patch changes size with N: the
    bracket then closes on the jump, and the point called last (the state
    written) is accepted with its own creep force ``f`` (the force of the
    wheel's equations, within the jump of the step's).  Returns ``(N, F,
    converged, |N|^(2/3), calls)``.
    """
    calls = 0
    n = 0.0
    n23 = 0.0
    step = max(abs(f_pos - f_neg), _TRANSIENT_TOL * scale_f)
    for _ in range(_BRACKET_CALLS):
        if has_neg and has_pos:
            if calls > 0 and abs(f_pos - f_neg) < _TRANSIENT_TOL * scale_f:
                return n, f, True, n23, calls
            f = 0.5 * (f_neg + f_pos)
        d = _approach_at(f, d, d0, c_n, c_nf, k_h, k23, lin_load, tension,
                         scale_d)
        n, _, n23 = _normal_law(d, k_h, k23, lin_load, tension)
        n13 = math.sqrt(n23)
        g = gam0 + c_gn * n - c_g * f
        ft, _, _, _ = _tr_step(u_old, aux_old, u_new, aux_new, work, sh, es,
                               eta, x, g, n, alpha * n13, beta * n13,
                               kc_unit * n23, mu, True)
        calls += 1
        res = f - ft
        if res < 0.0:
            f_neg = f
            has_neg = True
        else:
            f_pos = f
            has_pos = True
        if not (has_neg and has_pos):    # no bracket yet: step outwards
            f -= step if res > 0.0 else -step
            step *= 2.0
    return n, f, False, n23, calls


@_njit
def _transient_start(tr, j, gamma0, n0, a0, b0, kc0, mu):
    """Profile ``j``'s patch in steady rolling at the start: the constant
    creepage and load marched over the window (the work is not kept)."""
    for _ in range(tr.x.shape[0] + 2):
        old = tr.cur[j]
        _tr_step(tr.u[j, old], tr.aux[j, old], tr.u[j, 1 - old],
                 tr.aux[j, 1 - old], tr.work, tr.sh, tr.es, tr.eta, tr.x,
                 gamma0, n0, a0, b0, kc0, mu)
        tr.cur[j] = 1 - old


@_njit
def _transient_accept(tr, j, i, a, b, r1):
    """Swap profile ``j``'s buffers and add the work of step ``i`` (over
    ``b``) to the rail points, moved by the contact shift ``shift r1``
    (split linearly between the two rail points about it: conservative)."""
    tr.cur[j] = 1 - tr.cur[j]
    if a > tr.a_max:
        tr.cut[j] += 1
    if b <= 0.0:
        return
    h = tr.x[1] - tr.x[0]
    s = tr.shift * r1 / h
    pad = tr.pad
    s = min(max(s, 1.0 - pad), pad - 2.0)
    k0 = int(math.floor(s))
    f1 = s - k0
    f0 = 1.0 - f1
    base = i + pad + k0
    inv_b = 1.0 / b
    wb = tr.wb
    work = tr.work
    # rail point base + c takes f1 of node c - 1's work, then f0 of node
    # c's (in that order: one pass, no point read after it is written)
    m = work.shape[0]
    w_prev = 0.0
    for c in range(m):
        w = work[c] * inv_b
        wb[j, base + c] = (wb[j, base + c] + f1 * w_prev) + f0 * w
        w_prev = w
    wb[j, base + m] += f1 * w_prev


