"""The compiled time loop (numba), and the step both solvers share.

The fast solver's loop (:func:`_fast_loop`): complex-mode superposition of
the track (paper Sect. 4; Igeland 1996, Nielsen and Igeland 1995), every
complex mode advanced by its exact first-order-hold update, the residual
flexibility of the truncated modes and the in-element flexibility added at
the contact point.  The wheel and the contact at the end of each step, used
by both solvers: the roughness under the patch and the Hertz coefficients
at the along-rail curvature (:func:`_contact_inputs`), the implicit solution
of the Hertz law and the Shen-Hedrick-Elkins creep law
(:func:`_solve_contact`), the exact first-order-hold update of the wheel
mass and rotor (:func:`_wheel_step`) and the store of one step's outputs.

numba caches compiled functions per file and checks only that file's
time stamp, so the loop and the functions it calls live in this one file:
an edit to any of them recompiles all.  The creep law it calls is compiled
in :mod:`railcorr.contact` (see the note there).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from railcorr import contact as hz

try:  # the compiled kernel; without numba the fast solver runs interpreted
    import numba
    _njit = numba.njit(cache=True, fastmath=True)
except ImportError:  # pragma: no cover
    numba = None

    def _njit(f):
        return f


# --------------------------------------------------------------------------
# The kernel's arguments, in named groups (numba compiles namedtuples)
# --------------------------------------------------------------------------

class _Path(NamedTuple):
    """Where the load acts on the rail at the end of each step."""

    x: np.ndarray        # (n,) load position, m
    dt: float            # time step, s
    speed: float         # train speed v, m/s
    dofs: np.ndarray     # (n, 4) rail DOFs of the element under the load
    nw: np.ndarray       # (n, 4) displacement shape functions N_w
    npsi: np.ndarray     # (n, 4) rotation shape functions N_psi
    g_el: np.ndarray     # (n,) in-element flexibility, m/N


class _TrackModes(NamedTuple):
    """The track reduced to complex modes (:mod:`railcorr.passage.modes`)."""

    lam: np.ndarray      # (k,) eigenvalues
    Lin: np.ndarray      # (n_dof, k) modal input per DOF
    Rw: np.ndarray       # (n_dof, k) displacement output, times the weight
    Rv: np.ndarray       # (n_dof, k) velocity output, times the weight
    elem: np.ndarray     # (n,) row of the element tables at each step
    Gw: np.ndarray       # (n_el, 4, 4) instantaneous flexibility: w
    Gv: np.ndarray       # (n_el, 4, 4) and psi_dot, per force
    g_res: np.ndarray    # (3, m) residual flexibility over one bay
    g_res_dx: float      # its spacing, m
    spacing: float       # bay length, m
    x_ref: float         # the bay's origin (a sleeper), m


class _PatchRoughness(NamedTuple):
    """Patch-filtered roughness along the path, per patch semi-axis."""

    a_grid: np.ndarray   # (n_a,) semi-axes a, m
    r: np.ndarray        # (n, n_a) filtered roughness, m
    r1: np.ndarray       # (n, n_a) its slope
    r2: np.ndarray       # (n, n_a) its curvature, 1/m


class _HertzTables(NamedTuple):
    """Hertz coefficients over ln(along-rail curvature), uniform grid."""

    log_k0: float        # grid start, ln(1/m)
    log_dk: float        # grid step
    alpha: np.ndarray    # a = alpha N^(1/3)
    beta: np.ndarray     # b = beta N^(1/3)
    ch: np.ndarray       # C_H, N = C_H d^(3/2)
    c11: np.ndarray      # Kalker's C11
    curv_floor: float    # floor of the along-rail curvature, 1/m
    c_r2: float          # 1: roughness curvature enters, 0: not
    ch_fixed: float      # > 0: C_H held at this value
    lin_load: float      # > 0: Hertz linearised about this load, N (0: Hertz)
    tension: float       # 1: the contact may carry tension, 0: not


class _Wheel(NamedTuple):
    """Half the driven wheelset, the rail head and the friction."""

    p0: float            # static load P0, N
    torque: float        # driving torque T, N m
    mass: float          # m, kg
    inertia: float       # J, kg m^2
    radius: float        # R, m
    head: float          # h (or 0: no rail-surface velocity), m
    shear_modulus: float  # G, Pa
    mu: float            # friction coefficient


class _Start(NamedTuple):
    """The steady state the passage starts from."""

    n0: float            # normal force, N
    f0: float            # creep force, N
    gamma0: float        # creepage
    vw0: float           # vertical velocity of the wheel (and rail), m/s


class _RailAtWheel(NamedTuple):
    """The rail under the wheel at the end of the step, linear in N and F.

    ``w = w_star + c_ww N + c_wf F``,
    ``psi_dot = p_star + c_pw N + c_pf F``.
    """

    w_star: float
    c_ww: float
    c_wf: float
    p_star: float
    c_pw: float
    c_pf: float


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
def _normal_law(d, k_h, lin_load, tension):
    """Normal force and its derivative at the approach ``d``.

    Hertz (``lin_load`` = 0): ``N = k_h d^(3/2)``; linearised Hertz
    (``lin_load`` = P > 0): the tangent at the static approach
    ``d_s = (P/k_h)^(2/3)``, ``N = P + 1.5 k_h^(2/3) P^(1/3) (d - d_s)``.
    Without ``tension`` N is floored at 0 (loss of contact); with it the
    law continues below zero (Hertz: ``k_h sign(d) |d|^(3/2)``).
    """
    if lin_load > 0.0:
        k_lin = 1.5 * k_h ** (2.0 / 3.0) * lin_load ** (1.0 / 3.0)
        n = lin_load + k_lin * (d - (lin_load / k_h) ** (2.0 / 3.0))
        if n < 0.0 and tension == 0.0:
            return 0.0, 0.0
        return n, k_lin
    if tension != 0.0 and d < 0.0:
        dm = -d
        return -k_h * dm * math.sqrt(dm), 1.5 * k_h * math.sqrt(dm)
    dp = max(d, 0.0)
    return k_h * dp * math.sqrt(dp), 1.5 * k_h * math.sqrt(dp)


@_njit
def _approach(n, k_h, lin_load, tension):
    """The approach of :func:`_normal_law` at the force ``n`` (its inverse)."""
    if lin_load > 0.0:
        k_lin = 1.5 * k_h ** (2.0 / 3.0) * lin_load ** (1.0 / 3.0)
        return (lin_load / k_h) ** (2.0 / 3.0) + (n - lin_load) / k_lin
    if tension != 0.0 and n < 0.0:
        return -(-n / k_h) ** (2.0 / 3.0)
    return (max(n, 0.0) / k_h) ** (2.0 / 3.0)


@_njit
def _creep(g, n, kc_unit, mu):
    """Creep force, dF/dgamma and dF/dN at the normal force ``n``.

    Below zero (a contact carrying tension) the law is continued as an odd
    function of ``n``: ``F(-n) = -F(n)``.
    """
    s = 1.0 if n >= 0.0 else -1.0
    na = abs(n)
    kc = kc_unit * na ** (2.0 / 3.0) if na > 0.0 else 0.0
    fs, fg = _she(g, kc, mu * na)
    return s * fs, s * fg, _she_dn(g, kc, mu * na, na)


@_njit
def _solve_contact(d0, c_n, c_nf, gam0, c_g, c_gn, k_h, kc_unit, mu,
                   n_guess, f_guess, lin_load, tension):
    """Normal and creep force at the end of a step (2x2 Newton).

    Unknowns: the approach ``d`` and the creep force ``F``, with

        d = d0 - c_n N(d) - c_nf F,           N(d) = k_h max(d, 0)^1.5
        F = F_SHE(gamma, kc_unit N^(2/3), mu N),
        gamma = gam0 + c_gn N - c_g F,

    ``c_n`` being the sum of the wheel's and the track's instantaneous
    flexibilities; ``N(d)`` is :func:`_normal_law` (Hertz, or linearised
    with ``lin_load`` > 0; floored at zero unless ``tension``).  Damped
    Newton from the previous step's state, with backtracking; returns
    ``(N, F, converged)``.
    """
    d = _approach(n_guess, k_h, lin_load, tension)
    f = f_guess
    # fixed residual scales: approach and the friction limit of the last step
    scale_d = max(abs(d0), abs(d), 1e-9)
    n_d0, _ = _normal_law(d0, k_h, lin_load, tension)
    scale_f = max(mu * abs(n_guess), abs(f_guess), mu * abs(n_d0), 1.0)
    for it in range(60):
        n, dn = _normal_law(d, k_h, lin_load, tension)
        g = gam0 + c_gn * n - c_g * f
        fs, fg, fn = _creep(g, n, kc_unit, mu)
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
            n2, _ = _normal_law(d_new, k_h, lin_load, tension)
            g2 = gam0 + c_gn * n2 - c_g * f_new
            fs2, _, _ = _creep(g2, n2, kc_unit, mu)
            e2 = (abs(d_new - d0 + c_n * n2 + c_nf * f_new) / scale_d
                  + abs(f_new - fs2) / scale_f)
            if e2 < err or t < 1e-6:
                break
            t *= 0.5
        d = d_new
        f = f_new
    n, _ = _normal_law(d, k_h, lin_load, tension)
    if n == 0.0 or (n < 0.0 and tension == 0.0):
        return 0.0, 0.0, True
    return n, f, False


@_njit
def _contact_inputs(i, a_prev, roughness, hertz, radius):
    """Roughness under the patch and Hertz coefficients at step ``i``.

    ``roughness`` (:class:`_PatchRoughness`) at the patch semi-axis
    ``a_prev`` of the last step; ``hertz`` (:class:`_HertzTables`) at the
    along-rail curvature ``1/R - r''``.
    """
    S_a_grid, r_tab, r1_tab, r2_tab = roughness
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


@_njit
def _fast_loop(path, modes, z0, roughness, hertz, wheel, start, out):
    """Time loop of the fast solver.

    The wheel runs along ``path`` (:class:`_Path`) over the track of
    ``modes`` (:class:`_TrackModes`, complex-mode state ``z0`` at the
    start), with the roughness and the Hertz tables of ``roughness`` and
    ``hertz``, the ``wheel`` (:class:`_Wheel`) starting from ``start``
    (:class:`_Start`); the outputs of every step go in ``out`` (12 rows).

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
    x, dt, speed, dofs, nw, npsi, g_el = path
    lam, Lin, Rw, Rv, elem, Gw, Gv, g_res, g_res_dx, spacing, x_ref = modes
    radius, head = wheel.radius, wheel.head
    n0, f0, gamma0, vw0 = start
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
    res = _contact_inputs(0, 0.0, roughness, hertz, radius)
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
        res = _contact_inputs(i, a_prev, roughness, hertz, radius)
        r, r1, r2, kx, alpha, beta, ch, c11 = res[:8]
        floored += res[8]
        outside += res[9]
        rail = _RailAtWheel(
            w_star=rw_z, c_ww=g_ww + gres, c_wf=-head * (g_wf + gres_pw),
            p_star=rv_z - psi_res / dt, c_pw=g_pw + gres_pw / dt,
            c_pf=-head * (g_pf + gres_pp / dt))
        n_c, f_c, zw, vw, omega, gam, w_r, psid, ok = _wheel_step(
            dt, speed, zw, vw, omega, n_c, f_c, rail.w_star, rail.c_ww,
            rail.c_wf, rail.p_star, rail.c_pw, rail.c_pf, r, ch, alpha,
            beta, c11, wheel.shear_modulus, wheel.mu, wheel.p0, wheel.torque,
            wheel.mass, wheel.inertia, radius, head, hertz.lin_load,
            hertz.tension)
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
    n_pos = abs(n_c)  # n_c < 0 only where the contact may carry tension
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
                mu, p0, torque, mass, inertia, radius, head, lin_load,
                tension):
    """Advance the wheel and solve the contact at the end of one step.

    Rail at the end of the step: ``w = w_star + c_ww N + c_wf F`` and
    ``psi_dot = p_star + c_pw N + c_pf F``; ``lin_load`` and ``tension``
    select the normal law (:func:`_normal_law`).  Wheel: exact first-order-hold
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
                                  kc_unit, mu, n_prev, f_prev, lin_load,
                                  tension)
    zw_new = z_star - cz * n_c
    vw_new = vw + dt / (2.0 * mass) * (2.0 * p0 - n_prev - n_c)
    om_new = om_star - c_om * f_c
    w_r = w_star + c_ww * n_c + c_wf * f_c
    psid = p_star + c_pw * n_c + c_pf * f_c
    gam = (radius * om_new - speed + head * psid) / speed
    return n_c, f_c, zw_new, vw_new, om_new, gam, w_r, psid, ok
