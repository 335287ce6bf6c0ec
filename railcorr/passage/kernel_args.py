"""The compiled time loop's arguments, in named groups (private).

numba compiles namedtuples: the loop of :mod:`railcorr.passage.kernel`
takes the path of the load, the track's modes, the patch-filtered
roughness, the Hertz tables, the wheel, the start, and the state of the
patch with memory each as one of these; the wheel step takes the rail
under the wheel, the wheel's state and the patch in the step so.  The
solvers (:mod:`railcorr.passage.fast`, :mod:`railcorr.passage.reference`)
and the set-up (:mod:`railcorr.passage.setup`) build them.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class _Path(NamedTuple):
    """Where the load acts on the rail at the end of each step."""

    x: np.ndarray        # (n,) load position, m
    dt: float            # time step, s
    speed: float         # train speed v, m/s
    dofs: np.ndarray     # (n, 4) rail DOFs of the element under the load
    nw: np.ndarray       # (n, 4) displacement shape functions N_w
    npsi: np.ndarray     # (n, 4) rotation shape functions N_psi
    dnpsi: np.ndarray    # (n, 4) d N_psi / dx, 1/m
    g_el: np.ndarray     # (n,) in-element flexibility, m/N


class _TrackModes(NamedTuple):
    """The track reduced to complex modes (:mod:`railcorr.track.eigenmodes`).

    Structure of arrays: real and imaginary parts apart, each contiguous
    over the modes, so that the mode loops vectorise.  The kernel's state
    is each mode's coordinate times its weight (2 for a conjugate pair, 1
    for a real mode), so that the outputs are plain sums over the modes;
    the velocity output is ``lam`` times the displacement output (the
    eigenvector's velocity part is ``lam`` times its displacement part), so
    only the displacement rows are read.  Where the input rows are the
    output rows (refined modes, scaled so), ``L_re is R_re``: every row is
    read once per step.

    The profiles' states are kept in the precision of ``e_re`` (single:
    the mode loop runs twice as many modes per vector instruction; the
    shared rows, the outputs' sums over the blocks and everything else in
    double; docs/model.md §9.3).
    """

    e_re: np.ndarray     # (k,) exp(lam dt), the step's state transition,
    e_im: np.ndarray     # float32 or float64: the precision of the state
    g_re: np.ndarray     # (k,) input weight: weight (exp(lam dt) G1 + G0 - G1)
    g_im: np.ndarray
    lam_re: np.ndarray   # (k,) eigenvalues, 1/s
    lam_im: np.ndarray
    R_re: np.ndarray     # (n_dof, k) displacement output per DOF
    R_im: np.ndarray
    L_re: np.ndarray     # (n_dof, k) modal input per DOF
    L_im: np.ndarray
    elem: np.ndarray     # (n,) row of the element tables at each step
    Gw: np.ndarray       # (n_el, 4, 4) instantaneous flexibility: w
    Gv: np.ndarray       # (n_el, 4, 4) and psi_dot, per force (the
                         # residual's included)
    Gr: np.ndarray       # (n_el, 4, 4) static flexibility of the modes
                         # not kept (modes._element_tables)


class _PatchRoughness(NamedTuple):
    """Patch-filtered roughness, per patch semi-axis, and how each step
    reads it.

    Node tables (:func:`railcorr.passage.setup._filter_nodes_many`): the
    value, slope and curvature at step ``i`` in column ``j`` are
    ``sum_l w[c, i, l] t_c[j, base[i] + l]`` with ``t_0, t_1, t_2 = r, r1,
    r2``.  Linearised geometry: ``r``, ``r1`` and ``r2`` are one table, the
    filtered roughness on the profile's grid, and ``w`` holds the 4-point
    Lagrange weights of the value, the slope and the curvature at the wheel
    (the kernel interpolates only the two columns it reads).  Envelope
    geometry: the three tables are given at the steps, ``w`` = 1.
    One set of tables per profile: ``r[j]`` is profile ``j``'s, read with
    the weights of its grid, ``base[group[j]]`` and ``w[group[j]]`` (the
    fast kernel runs all of them; the reference solver one).
    """

    a_grid: np.ndarray   # (n_a,) semi-axes a, m
    group: np.ndarray    # (n_prof,) each profile's grid: its base and w
    base: np.ndarray     # (n_g, n) first node of each step, per grid
    w: np.ndarray        # (n_g, 3, n, n_l) node weights: value, slope,
                         # curvature
    r: np.ndarray        # (n_prof, n_a, m) filtered roughness, m
    r1: np.ndarray       # (n_prof, n_a, m) (slope: m; or the same table)
    r2: np.ndarray       # (n_prof, n_a, m) (curvature: m; or the same)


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
    """The steady state the passage starts from (the same for every profile)."""

    n0: float            # normal force, N
    f0: float            # creep force, N
    gamma0: float        # creepage
    vw0: float           # vertical velocity of the wheel (and rail), m/s
    w0: float            # modal rail displacement under the wheel, m
    wz_re: np.ndarray    # (k,) complex-mode state predicted for step 1
    wz_im: np.ndarray


class _Transient(NamedTuple):
    """The patch with memory (:mod:`railcorr.contact.transient`), one state
    per profile, and the rail-fixed work it leaves.

    With ``on`` = 0 the kernel uses the steady creep law and reads nothing
    else (the arrays are then placeholders).  Rail point ``q`` of ``wb``
    is at ``x[0] + eta_x[0] + (q - pad) v dt`` (``x`` the wheel path);
    node ``c`` of step ``i`` is rail point ``i + c + pad``, moved by the
    contact-point shift ``shift r'`` (``shift`` the wheel radius, or 0).
    """

    on: int              # 1: the patch with memory, 0: the steady law
    eta: np.ndarray      # (n,) strip centres y/b
    x: np.ndarray        # (M,) nodes in the patch frame, v dt apart, m
    u: np.ndarray        # (n_prof, 2, n, M) the states, two buffers, m
    aux: np.ndarray      # (n_prof, 2, 3) [creepage, L, strip width]
    cur: np.ndarray      # (n_prof,) int: the buffer holding the state
    sh: np.ndarray       # (n, M) work space
    es: np.ndarray       # (M,) work space
    work: np.ndarray     # (M,) work space: the work of a step per node, J
    wb: np.ndarray       # (n_prof, n_steps + M + 2 pad) work over b, J/m
    pad: int             # rail points ahead of the first node's
    shift: float         # R with the contact shift on, else 0, m
    a_max: float         # the largest a the window covers, m
    geometry_tol: float  # the held geometry's tolerance on N, a share
    cut: np.ndarray      # (n_prof,) int: steps with a > a_max
    calls: np.ndarray    # (n_prof,) int: calls of the transient step
    bisected: np.ndarray  # (n_prof,) int: steps solved by bisection
    exact: np.ndarray    # (n_prof,) int: steps whose held geometry did
    #                      not settle (solved on the geometry of N)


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


class _WheelState(NamedTuple):
    """The wheel at the start of a step, and the forces of the last."""

    zw: float            # vertical displacement (downward), m
    vw: float            # vertical velocity, m/s
    omega: float         # angular velocity, rad/s
    n_prev: float        # normal force N of the last step, N
    f_prev: float        # creep force F of the last step, N


class _ContactAt(NamedTuple):
    """The patch under the wheel in the step
    (:func:`railcorr.passage.kernel._contact_inputs`)."""

    r: float             # filtered roughness, m
    ch: float            # Hertz constant C_H, N = C_H d^(3/2)
    alpha: float         # a = alpha N^(1/3)
    beta: float          # b = beta N^(1/3)
    c11: float           # Kalker's C11
    k23: float           # C_H^(2/3) of the normal law (C_H's, or held fixed)

