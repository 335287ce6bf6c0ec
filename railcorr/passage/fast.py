"""The fast solver: complex modes of the track, the compiled time loop.

Starts the complex-mode state from the quasi-static track state and runs
:func:`railcorr.passage.kernel._fast_loop`.
"""

from __future__ import annotations

import math

import numpy as np

from railcorr import track as trk
from railcorr.params import Track
from railcorr.passage.kernel import _fast_loop, _Path, _Start, _TrackModes
from railcorr.passage.modes import _element_tables, complex_modes
from railcorr.passage.settings import Numerics
from railcorr.passage.setup import _quasi_static_start, _Setup


def _run_fast(S: _Setup, track: Track, numerics: Numerics):
    f_max = numerics.f_max_hz if numerics.f_max_hz is not None else math.inf
    cm = complex_modes(track, f_max, numerics.eigen_method)
    model = trk.build(track)
    out = np.zeros((12, S.x.size))
    u0, v0, vw0 = _quasi_static_start(S, model)
    z0 = cm.start(model, u0, v0)
    elem, Gw, Gv = _element_tables(S.dofs, cm, S.dt)
    path = _Path(x=S.x_load, dt=S.dt, speed=S.speed, dofs=S.dofs, nw=S.nw,
                 npsi=S.npsi, g_el=S.g_el)
    modes = _TrackModes(
        lam=cm.lam, Lin=cm.Lin, Rw=cm.Rw_weighted, Rv=cm.Rv_weighted,
        elem=elem, Gw=Gw, Gv=Gv, g_res=cm.g_res,
        g_res_dx=cm.g_res_x[1] - cm.g_res_x[0], spacing=cm.spacing,
        x_ref=model.centre_sleeper_x)
    start = _Start(n0=S.n0, f0=S.f0, gamma0=S.gamma0, vw0=vw0)
    counts = _fast_loop(path, modes, np.ascontiguousarray(z0),
                        S.patch_roughness(), S.hertz_tables(), S.wheel(),
                        start, out)
    return out, counts, {"modes": cm.n_modes}
