"""The compiled time loop (numba), and the step both solvers share.

The fast solver's loop (:func:`_fast_loop`): complex-mode superposition of
the track (paper Sect. 4; Igeland 1996, Nielsen and Igeland 1995), every
complex mode advanced by its exact first-order-hold update, the residual of
the truncated modes and the in-element flexibility added at the contact
point.  The wheel and the contact at the end of each step, used
by both solvers: the roughness under the patch and the Hertz coefficients
at the along-rail curvature (:func:`_contact_inputs`), the exact
first-order-hold update of the wheel mass and rotor with the contact
solved at the end of the step (:func:`_wheel_step`) and the store of one
step's outputs.  The rest of the loop, one job a file:

- :mod:`railcorr.passage.kernel_args` -- the loop's arguments, in named
  groups (``_Path``, ``_TrackModes``, ... ``_ContactAt``);
- :mod:`railcorr.passage.contact_solve` -- the normal law and the implicit
  solution of the Hertz law and the Shen-Hedrick-Elkins creep law
  (``_solve_contact``);
- :mod:`railcorr.passage.transient_solve` -- that solution with the patch
  with memory (``_solve_contact_transient`` on a geometry held through
  the step; ``_solve_contact_exact`` and its bisection where that does
  not settle) and the patch's state through the loop;
- :mod:`railcorr._jit` -- the decorators, with the fast-math rule
  below.

Every name of those is importable from here too
(``kernel._solve_contact_transient``).

numba caches compiled functions per file and checks only that file's
source: a function loaded from the cache runs the callees it was compiled
with, even where the callee's file has changed since (the modules above,
or the creep law and the transient step compiled in
:mod:`railcorr.contact`).  So ``import railcorr`` removes every cached
compiled function of the package whenever one compiled source changed
(:mod:`railcorr._compiled_cache`).

Only :func:`_fast_loop` is compiled with fast-math (its mode pass,
:func:`_advance`, is inlined into it: the vectorised sums over the modes).
A compiled function that another one calls exists twice in a process: in
its own library and linked into the caller's, each optimised on its own;
which one the caller runs depends on whether the callee's own library was
loaded first (a loop compiled in this process calls it, one loaded from
numba's disk cache calls its own copy).  Under fast-math the two copies
may round differently (a growth spectrum then differs by about 2e-7
between a dask worker that loaded the cache and the process that compiled
it), so every called function keeps IEEE arithmetic, which rounds the
same in any copy, and the fast-math code has no second copy
(tests/test_passage.py runs the loop loaded and compiled).  The callees
say ``fastmath=False``: numba gives a function that does not set the flag
the flag of the function being compiled when it is compiled, so left
unset, a callee first compiled for this loop would be fast-math too, and
be cached so.
"""

from __future__ import annotations

import math

import numpy as np

# the loop's callees and arguments, and the other names of their files:
# each is kernel.NAME as well
from railcorr._jit import inline as _inline
from railcorr._jit import njit as _njit
from railcorr._jit import njit_loop as _njit_loop
from railcorr._jit import numba
from railcorr.passage.contact_solve import (_approach, _creep, _newton_start,
                                            _normal_law, _she, _she_dn,
                                            _solve_contact)
from railcorr.passage.kernel_args import (_ContactAt, _HertzTables, _Path,
                                          _PatchRoughness, _RailAtWheel,
                                          _Start, _TrackModes, _Transient,
                                          _Wheel, _WheelState)
from railcorr.passage.transient_solve import (_BRACKET_CALLS,
                                              _TRANSIENT_CALLS,
                                              _TRANSIENT_TOL, _approach_at,
                                              _solve_contact_exact,
                                              _solve_contact_transient,
                                              _tr_step, _transient_accept,
                                              _transient_bracket,
                                              _transient_start)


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


@_njit
def _contact_inputs(i, a_prev, p, roughness, hertz, radius):
    """Roughness under the patch and Hertz coefficients at step ``i``.

    Profile ``p``'s tables of ``roughness`` (:class:`_PatchRoughness`) at
    the patch semi-axis ``a_prev`` of the last step; ``hertz``
    (:class:`_HertzTables`) at the along-rail curvature ``1/R - r''``.
    (The tables are indexed, not sliced: a slice per step and profile
    costs its reference counting.)
    """
    S_a_grid, group, base_all, w_all, r_tab, r1_tab, r2_tab = roughness
    g = group[p]
    k0, dk, tab_alpha, tab_beta = hertz[0], hertz[1], hertz[2], hertz[3]
    tab_ch, tab_c11, floor, c_r2 = hertz[4], hertz[5], hertz[6], hertz[7]
    ch_fixed = hertz[8]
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
    # the columns j and j + 1 at the wheel, each summed in node order
    b = base_all[g, i]
    v0 = v1 = s0 = s1 = c0 = c1 = 0.0
    for l in range(w_all.shape[3]):
        wv, ws, wc = w_all[g, 0, i, l], w_all[g, 1, i, l], w_all[g, 2, i, l]
        v0 += wv * r_tab[p, j, b + l]
        v1 += wv * r_tab[p, j + 1, b + l]
        s0 += ws * r1_tab[p, j, b + l]
        s1 += ws * r1_tab[p, j + 1, b + l]
        c0 += wc * r2_tab[p, j, b + l]
        c1 += wc * r2_tab[p, j + 1, b + l]
    r = v0 * (1 - f) + v1 * f
    r1 = s0 * (1 - f) + s1 * f
    r2 = c0 * (1 - f) + c1 * f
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


#: Modes per block of the mode loop: the block's shared rows (9 x 384
#: values) stay in the L1 cache while every profile's states stream past
#: them.  Each block costs every profile two horizontal sums and a loop
#: set-up, so fewer, larger blocks pay while the rows still fit (the block
#: sizes measured are in docs/performance.md).
_BLOCK = 384


@_njit_loop
def _fast_loop(path, modes, roughness, hertz, wheel, start, out, counts,
               tr):
    """Time loop of the fast solver, for one or several profiles at once.

    The wheel runs along ``path`` (:class:`_Path`) over the track of
    ``modes`` (:class:`_TrackModes`), with the Hertz tables ``hertz``, the
    ``wheel`` (:class:`_Wheel`) starting from ``start`` (:class:`_Start`),
    once over each profile's roughness of ``roughness``
    (:class:`_PatchRoughness`, ``r[j]`` for profile ``j``).  The outputs of
    step ``i`` go in ``out[j, i]`` (12 values), the counts of lost contact,
    floored curvature, patches outside the filter table and unconverged
    solves in ``counts[j]``.  With ``tr.on`` (:class:`_Transient`) the
    creep force is the patch with memory's, one state per profile, and the
    work it leaves on the rail goes to ``tr.wb``.

    The profiles share the path, the modes and the tables; only the
    roughness, hence the forces and the states, differ.  Per step: the
    contact of every profile (the rail under the wheel is linear in N and
    F, :class:`_RailAtWheel`), then one pass over the modes (:func:`_advance`)
    that takes each profile's state to the end of the step, predicts it to
    the next one and forms the outputs there.  A profile's arithmetic does
    not depend on the others, nor on how many run together.
    """
    x, dt, speed, dofs, nw, npsi, dnpsi, g_el = path
    elem, Gw, Gv, Gr = modes.elem, modes.Gw, modes.Gv, modes.Gr
    r_all = roughness.r
    radius, head = wheel.radius, wheel.head
    n0, f0, gamma0, vw0 = start.n0, start.f0, start.gamma0, start.vw0
    n_prof = r_all.shape[0]
    n_steps = x.shape[0]
    k = modes.e_re.shape[0]
    # the state predicted for the step, in the precision of the modes'
    # transition (modes.e_re: float32 or float64, docs/model.md §9.3)
    wz_re = np.empty((n_prof, k), modes.e_re.dtype)
    wz_im = np.empty((n_prof, k), modes.e_re.dtype)
    for j in range(n_prof):
        wz_re[j] = start.wz_re
        wz_im[j] = start.wz_im
    zw = np.empty(n_prof)
    vw = np.full(n_prof, vw0)
    omega = np.full(n_prof, speed * (1.0 + gamma0) / radius)
    n_c = np.full(n_prof, n0)
    f_c = np.full(n_prof, f0)
    n_c2 = np.full(n_prof, n0)               # the forces a step earlier
    f_c2 = np.full(n_prof, f0)
    a_prev = np.empty(n_prof)
    rw_z = np.zeros(n_prof)                  # modal outputs at the wheel
    rv_z = np.zeros(n_prof)
    scratch = np.zeros((9, _BLOCK), modes.e_re.dtype)  # a block's rows
    counts[:, :] = 0
    # C_H^(2/3) of the normal law, once a passage where C_H is held fixed
    k23_fixed = hertz.ch_fixed ** (2.0 / 3.0) if hertz.ch_fixed > 0.0 else 0.0

    # ---- start: the static load and creep at x[0], the same on every rail
    r_ww, r_wp, r_pw, r_pp, _, _ = _residual(0, elem, Gr, nw, npsi, dnpsi)
    psi_res = np.full(n_prof, r_pw * n0 - head * r_pp * f0)
    w_r = start.w0 + (r_ww + g_el[0]) * n0 - head * r_wp * f0
    for j in range(n_prof):
        res = _contact_inputs(0, 0.0, j, roughness, hertz, radius)
        r, r1, r2, kx, alpha, beta, ch, c11 = res[:8]
        zw[j] = w_r + (n0 / ch) ** (2.0 / 3.0) - r
        a_prev[j] = alpha * n0 ** (1.0 / 3.0)
        _store(out, j, 0, n0, f0, gamma0, a_prev[j],
               beta * n0 ** (1 / 3), zw[j], w_r, 0.0, r, r1, r2, kx)
        if tr.on:
            _transient_start(tr, j, gamma0, n0, a_prev[j],
                             beta * n0 ** (1 / 3), wheel.shear_modulus
                             * alpha * beta * c11 * n0 ** (2.0 / 3.0),
                             wheel.mu)
    if n_steps > 1:   # outputs of the predicted state at step 1
        _advance(-1, 1, dofs, nw, npsi, head, modes, n_c, f_c, wz_re,
                 wz_im, rw_z, rv_z, scratch)
    for i in range(1, n_steps):
        # instantaneous flexibilities of the element (the kept modes' and
        # the residual's), contracted with the shape functions, and the
        # in-element flexibility, the same for every profile:
        # w = rw_z + (g_ww + g_el) N - head g_wf F
        # psi_dot = rv_z + g_pw N - head g_pf F - psi_res / dt
        #           - v (a_pw N - head a_pp F)
        # (psi_res: the residual's rotation at the last step; the last
        # term takes out its change with the point it is read at)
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
        _, _, r_pw, r_pp, a_pw, a_pp = _residual(i, elem, Gr, nw, npsi,
                                                 dnpsi)
        v_load = (x[i] - x[i - 1]) / dt   # 0 for a fixed load
        c_ww = g_ww + g_el[i]
        c_pw = g_pw - v_load * a_pw
        c_pf = -head * (g_pf - v_load * a_pp)
        for j in range(n_prof):
            res = _contact_inputs(i, a_prev[j], j, roughness, hertz,
                                  radius)
            r, r1, r2, kx, alpha, beta, ch, c11 = res[:8]
            counts[j, 1] += res[8]
            counts[j, 2] += res[9]
            rail = _RailAtWheel(
                w_star=rw_z[j], c_ww=c_ww, c_wf=-head * g_wf,
                p_star=rv_z[j] - psi_res[j] / dt, c_pw=c_pw, c_pf=c_pf)
            # the Newton solve starts from the forces extrapolated linearly
            # from the last two steps
            k23 = k23_fixed if k23_fixed > 0.0 else ch ** (2.0 / 3.0)
            state = _WheelState(zw=zw[j], vw=vw[j], omega=omega[j],
                                n_prev=n_c[j], f_prev=f_c[j])
            patch = _ContactAt(r=r, ch=ch, alpha=alpha, beta=beta, c11=c11,
                               k23=k23)
            n_guess = 2.0 * n_c[j] - n_c2[j]
            f_guess = 2.0 * f_c[j] - f_c2[j]
            if tr.on:
                (nj, fj, zw[j], vw[j], omega[j], gam, w_rj, psid, ok,
                 n23) = _wheel_step(dt, speed, state, n_guess, f_guess,
                                    rail, patch, wheel, hertz, tr, j)
                n13 = math.sqrt(n23)
                _transient_accept(tr, j, i, alpha * n13, beta * n13, r1)
            else:
                (nj, fj, zw[j], vw[j], omega[j], gam, w_rj, psid, ok,
                 n23) = _wheel_step(dt, speed, state, n_guess, f_guess,
                                    rail, patch, wheel, hertz)
            n_c2[j] = n_c[j]
            f_c2[j] = f_c[j]
            n_c[j] = nj
            f_c[j] = fj
            psi_res[j] = r_pw * nj - head * r_pp * fj
            a_prev[j] = _end_of_step(out, j, i, nj, fj, n23, gam, alpha,
                                     beta, zw[j], w_rj, head * psid, r, r1,
                                     r2, kx)
            counts[j, 0] += nj <= 0.0
            counts[j, 3] += not ok
        if i + 1 < n_steps:
            _advance(i, i + 1, dofs, nw, npsi, head, modes, n_c, f_c, wz_re,
                     wz_im, rw_z, rv_z, scratch)


@_njit
def _residual(i, elem, Gr, nw, npsi, dnpsi):
    """The residual flexibility ``Gr`` of the element at step ``i``,
    contracted with the shape functions there: ``w`` and ``psi`` per force
    and per moment (``r_ww, r_wp, r_pw, r_pp``) and the change of ``psi``
    per force and per moment with the point it is read at
    (``a_pw, a_pp``, with ``d N_psi / dx``)."""
    el = elem[i]
    r_ww = r_wp = r_pw = r_pp = a_pw = a_pp = 0.0
    for l in range(4):
        gn = 0.0    # Gr N_w: the residual's DOFs per unit force
        gm = 0.0    # Gr N_psi: per unit moment
        for j in range(4):
            gn += Gr[el, l, j] * nw[i, j]
            gm += Gr[el, l, j] * npsi[i, j]
        r_ww += nw[i, l] * gn
        r_wp += nw[i, l] * gm
        r_pw += npsi[i, l] * gn
        r_pp += npsi[i, l] * gm
        a_pw += dnpsi[i, l] * gn
        a_pp += dnpsi[i, l] * gm
    return r_ww, r_wp, r_pw, r_pp, a_pw, a_pp


@_inline
def _advance(i, i_next, dofs, nw, npsi, head, modes, n_c, f_c, wz_re, wz_im,
             rw_z, rv_z, scratch):
    """One pass over the modes: end of step ``i``, outputs at ``i_next``.

    With the forces ``n_c``, ``f_c`` of step ``i`` (``i < 0``: none yet)
    and the weighted state ``y`` (weight times the complex-mode state), the
    state at the end of the step and its prediction for the next step,
    ``y <- e y + N a + F b`` with ``a = g l_N``, ``b = g l_F`` (``l_N``,
    ``l_F`` the input rows of the element's DOFs weighted with the shape
    functions and the rail head, ``g`` the weighted input weight); then the
    outputs of the predicted state at the wheel of step ``i_next``,
    ``rw_z = Re(c_w . y)`` and ``rv_z = Re(lam c_v . y)`` (``c_w``, ``c_v``
    the output rows weighted with the shape functions of ``w`` and
    ``psi``).  ``a``, ``b``, ``c_w`` and ``lam c_v`` are formed once per
    block of modes for all profiles, which then run over the block in turn.
    """
    e_re, e_im, g_re, g_im = modes.e_re, modes.e_im, modes.g_re, modes.g_im
    lam_re, lam_im = modes.lam_re, modes.lam_im
    R_re, R_im, L_re, L_im = modes.R_re, modes.R_im, modes.L_re, modes.L_im
    n_prof = wz_re.shape[0]
    k = e_re.shape[0]
    b = _BLOCK
    an_re, an_im, af_re, af_im = scratch[0], scratch[1], scratch[2], scratch[3]
    cw_re, cw_im, cv_re, cv_im = scratch[4], scratch[5], scratch[6], scratch[7]
    # the shape functions (0 at a DOF that is not free)
    d0 = d1 = d2 = d3 = 0
    un0 = un1 = un2 = un3 = 0.0
    uf0 = uf1 = uf2 = uf3 = 0.0
    if i >= 0:
        d0, d1, d2, d3 = _row_dofs(dofs, i)
        un0, un1, un2, un3 = _free_row(dofs, nw, i, 1.0)
        uf0, uf1, uf2, uf3 = _free_row(dofs, npsi, i, -head)
    m = i_next
    o0, o1, o2, o3 = _row_dofs(dofs, m)
    vn0, vn1, vn2, vn3 = _free_row(dofs, nw, m, 1.0)
    vp0, vp1, vp2, vp3 = _free_row(dofs, npsi, m, 1.0)
    for j in range(n_prof):
        rw_z[j] = 0.0
        rv_z[j] = 0.0
    # the profiles' forces and sums in the state's precision (a store in a
    # typed row casts; a float64 operand would make the loop float64)
    cast = scratch[8]
    cast[2] = 0.0
    zero = cast[2]      # (from the row: e_re[0] is out of range with no mode)
    for q0 in range(0, k, b):
        q1 = min(q0 + b, k)
        nb = q1 - q0
        # row slices of the block: contiguous, indexed from 0 (vectorises)
        lr0, lr1, lr2, lr3 = (L_re[d0, q0:q1], L_re[d1, q0:q1],
                              L_re[d2, q0:q1], L_re[d3, q0:q1])
        li0, li1, li2, li3 = (L_im[d0, q0:q1], L_im[d1, q0:q1],
                              L_im[d2, q0:q1], L_im[d3, q0:q1])
        rr0, rr1, rr2, rr3 = (R_re[o0, q0:q1], R_re[o1, q0:q1],
                              R_re[o2, q0:q1], R_re[o3, q0:q1])
        ri0, ri1, ri2, ri3 = (R_im[o0, q0:q1], R_im[o1, q0:q1],
                              R_im[o2, q0:q1], R_im[o3, q0:q1])
        gr = g_re[q0:q1]
        gi = g_im[q0:q1]
        for t in range(nb):
            lnr = un0 * lr0[t] + un1 * lr1[t] + un2 * lr2[t] + un3 * lr3[t]
            lni = un0 * li0[t] + un1 * li1[t] + un2 * li2[t] + un3 * li3[t]
            lfr = uf0 * lr0[t] + uf1 * lr1[t] + uf2 * lr2[t] + uf3 * lr3[t]
            lfi = uf0 * li0[t] + uf1 * li1[t] + uf2 * li2[t] + uf3 * li3[t]
            an_re[t] = gr[t] * lnr - gi[t] * lni
            an_im[t] = gr[t] * lni + gi[t] * lnr
            af_re[t] = gr[t] * lfr - gi[t] * lfi
            af_im[t] = gr[t] * lfi + gi[t] * lfr
        lmr = lam_re[q0:q1]
        lmi = lam_im[q0:q1]
        for t in range(nb):      # (few streams per loop: they prefetch)
            wr = vn0 * rr0[t] + vn1 * rr1[t] + vn2 * rr2[t] + vn3 * rr3[t]
            wi = vn0 * ri0[t] + vn1 * ri1[t] + vn2 * ri2[t] + vn3 * ri3[t]
            pr = vp0 * rr0[t] + vp1 * rr1[t] + vp2 * rr2[t] + vp3 * rr3[t]
            pi = vp0 * ri0[t] + vp1 * ri1[t] + vp2 * ri2[t] + vp3 * ri3[t]
            cw_re[t] = wr
            cw_im[t] = wi
            cv_re[t] = lmr[t] * pr - lmi[t] * pi
            cv_im[t] = lmr[t] * pi + lmi[t] * pr
        er = e_re[q0:q1]
        ei = e_im[q0:q1]
        for j in range(n_prof):
            zr_j = wz_re[j, q0:q1]
            zi_j = wz_im[j, q0:q1]
            sw = zero
            sv = zero
            if i < 0:   # the start: outputs of the given state only
                for t in range(nb):
                    sw += cw_re[t] * zr_j[t] - cw_im[t] * zi_j[t]
                    sv += cv_re[t] * zr_j[t] - cv_im[t] * zi_j[t]
                rw_z[j] += sw
                rv_z[j] += sv
                continue
            cast[0] = n_c[j]
            cast[1] = f_c[j]
            nj = cast[0]
            fj = cast[1]
            for t in range(nb):
                zr = zr_j[t]
                zi = zi_j[t]
                nr = er[t] * zr - ei[t] * zi + nj * an_re[t] + fj * af_re[t]
                ni = er[t] * zi + ei[t] * zr + nj * an_im[t] + fj * af_im[t]
                zr_j[t] = nr
                zi_j[t] = ni
                sw += cw_re[t] * nr - cw_im[t] * ni
                sv += cv_re[t] * nr - cv_im[t] * ni
            rw_z[j] += sw
            rv_z[j] += sv


@_njit
def _free(dof, value):
    """``value`` at a free DOF (index >= 0), else 0."""
    return value if dof >= 0 else 0.0


@_njit
def _row_dofs(dofs, i):
    """The four DOFs of the element at step ``i`` (0 where not free)."""
    return (max(dofs[i, 0], 0), max(dofs[i, 1], 0), max(dofs[i, 2], 0),
            max(dofs[i, 3], 0))


@_njit
def _free_row(dofs, shape, i, scale):
    """``scale`` times the four shape functions of step ``i``, 0 at a DOF
    that is not free."""
    return (_free(dofs[i, 0], scale * shape[i, 0]),
            _free(dofs[i, 1], scale * shape[i, 1]),
            _free(dofs[i, 2], scale * shape[i, 2]),
            _free(dofs[i, 3], scale * shape[i, 3]))


@_njit
def _end_of_step(out, p, i, n_c, f_c, n23, gam, alpha, beta, zw, w_r, us, r,
                 r1, r2, kx):
    """Store profile ``p``'s step ``i`` and return the patch semi-axis for
    the next step (``n23 = |N|^(2/3)`` from the contact solve: the square
    root, not a power, gives ``|N|^(1/3)``)."""
    n13 = math.sqrt(n23)
    a = alpha * n13
    _store(out, p, i, n_c, f_c, gam, a, beta * n13, zw, w_r, us, r, r1, r2,
           kx)
    return a


@_njit
def _store(out, p, i, n_c, f_c, gam, a, b, zw, w_r, us, r, r1, r2, kx):
    """Profile ``p``'s step ``i`` in ``out[p, i]``: a step's 12 values are
    adjacent (one write stream per rail; 12 rows of a (12, n) array, one
    stream each, made seven rails' stores cost a third of their contact
    work), written by index (a slice per step costs its reference
    counting)."""
    out[p, i, 0] = n_c
    out[p, i, 1] = f_c
    out[p, i, 2] = gam
    out[p, i, 3] = a
    out[p, i, 4] = b
    out[p, i, 5] = zw
    out[p, i, 6] = w_r
    out[p, i, 7] = us
    out[p, i, 8] = r
    out[p, i, 9] = r1
    out[p, i, 10] = r2
    out[p, i, 11] = kx


@_njit
def _wheel_step(dt, speed, state, n_guess, f_guess, rail, patch, wheel,
                hertz, tr=None, j=0):
    """Advance the wheel and solve the contact at the end of one step.

    The wheel starts from ``state`` (:class:`_WheelState`); the rail at
    the end of the step is ``rail`` (:class:`_RailAtWheel`): ``w = w_star
    + c_ww N + c_wf F``, ``psi_dot = p_star + c_pw N + c_pf F``; the patch
    is ``patch`` (:class:`_ContactAt`); ``hertz.lin_load`` and
    ``hertz.tension`` (:class:`_HertzTables`) select the normal law
    (:func:`_normal_law`); ``n_guess``, ``f_guess`` start the contact's
    Newton solve (the last step's forces, or their extrapolation).  Wheel
    (:class:`_Wheel`): exact first-order-hold update of a free mass and a
    free rotor.  With ``tr`` (:class:`_Transient`) the creep force is
    profile ``j``'s patch with memory (:func:`_solve_contact_transient`;
    the new state goes to the buffer not holding the last one, the caller
    swaps them); without it (a branch numba prunes) the steady law.
    """
    zw, vw, omega, n_prev, f_prev = state
    w_star, c_ww, c_wf, p_star, c_pw, c_pf = rail
    r, ch, alpha, beta, c11, k23 = patch
    p0, torque, mass, inertia = wheel.p0, wheel.torque, wheel.mass, \
        wheel.inertia
    radius, head = wheel.radius, wheel.head
    shear_mod, mu = wheel.shear_modulus, wheel.mu
    lin_load, tension = hertz.lin_load, hertz.tension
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
    if tr is None:
        n_c, f_c, ok, n23 = _solve_contact(d0, cz + c_ww, c_wf, gam0, c_g,
                                           c_gn, ch, k23, kc_unit, mu,
                                           n_guess, f_guess, lin_load,
                                           tension)
    else:
        old = tr.cur[j]
        n_c, f_c, ok, n23, calls, how = _solve_contact_transient(
            d0, cz + c_ww, c_wf, gam0, c_g, c_gn, ch, k23, kc_unit, mu,
            n_guess, f_guess, lin_load, tension, alpha, beta, tr.u[j, old],
            tr.aux[j, old], tr.u[j, 1 - old], tr.aux[j, 1 - old], tr.work,
            tr.sh, tr.es, tr.eta, tr.x, tr.geometry_tol)
        tr.calls[j] += calls
        tr.bisected[j] += how == 2
        tr.exact[j] += how > 0
    zw_new = z_star - cz * n_c
    vw_new = vw + dt / (2.0 * mass) * (2.0 * p0 - n_prev - n_c)
    om_new = om_star - c_om * f_c
    w_r = w_star + c_ww * n_c + c_wf * f_c
    psid = p_star + c_pw * n_c + c_pf * f_c
    gam = (radius * om_new - speed + head * psid) / speed
    return n_c, f_c, zw_new, vw_new, om_new, gam, w_r, psid, ok, n23

