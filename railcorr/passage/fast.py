"""The fast solver: complex modes of the track, the compiled time loop.

Starts the complex-mode state from the quasi-static track state and runs
:func:`railcorr.passage.kernel._fast_loop`.
"""

from __future__ import annotations

import math

import numpy as np

from railcorr import track as trk
from railcorr.params import Track
from railcorr.passage.kernel import _fast_loop
from railcorr.passage.modes import _element_tables, _modes, complex_modes
from railcorr.passage.settings import Numerics
from railcorr.passage.setup import _quasi_static_start, _Setup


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
