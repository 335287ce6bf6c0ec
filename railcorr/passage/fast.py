"""The fast solver: complex modes of the track, the compiled time loop.

Starts the complex-mode state from the quasi-static track state and runs
:func:`railcorr.passage.kernel._fast_loop` over every profile of the set-up
at once.
"""

from __future__ import annotations

import math

import numpy as np

from railcorr import _blas
from railcorr import track as trk
from railcorr.params import Track
from railcorr.contact import transient as tc
from railcorr.passage.kernel import (_fast_loop, _Path, _Start, _TrackModes,
                                     _Transient)
from railcorr.passage.modes import _element_tables
from railcorr.passage.settings import Model, Numerics
from railcorr.passage.setup import _quasi_static_start, _Setup
from railcorr.track.eigenmodes import complex_modes


_ROWS: dict = {}  # (track, f_max_hz, method) -> (modes, their rows)


def _mode_rows(key, cm):
    """The output and input rows of the complex modes ``cm`` of ``key =
    (track, f_max_hz, method)``: the displacement output ``Rw`` and the
    input ``Lin``, real and imaginary parts apart (contiguous, for the
    kernel), kept while ``key`` has these modes (modes shipped by
    :func:`railcorr.track.eigenmodes.install` replace them).  Where the input
    is the output (refined modes are scaled so, and ``cm.Lin is cm.Rw``)
    the kernel gets the same arrays twice, and reads each row once.
    """
    hit = _ROWS.get(key)
    if hit is not None and hit[0] is cm:
        return hit[1]
    R_re = np.ascontiguousarray(cm.Rw.real)
    R_im = np.ascontiguousarray(cm.Rw.imag)
    if cm.Lin is cm.Rw:
        rows = (R_re, R_im, R_re, R_im)
    else:
        rows = (R_re, R_im, np.ascontiguousarray(cm.Lin.real),
                np.ascontiguousarray(cm.Lin.imag))
    if len(_ROWS) >= 8:
        _ROWS.pop(next(iter(_ROWS)))
    _ROWS[key] = (cm, rows)
    return rows


def _step_weights(lam, dt):
    """The first-order-hold update of a complex mode over one step.

    ``e = exp(lam dt)``; ``G1 = (e - 1 - lam dt) / (lam^2 dt)`` weights the
    end-of-step force in the state at the end of the step, ``G0 - G1`` (with
    ``G0 = (e - 1) / lam``) the same force in the prediction for the next
    step, and ``h = e G1 + G0 - G1`` in that prediction made from the
    predicted state (:func:`railcorr.passage.kernel._advance`).
    """
    e = np.exp(lam * dt)
    g0 = (e - 1.0) / lam
    g1 = (e - 1.0 - lam * dt) / (lam * lam * dt)
    return e, g0 - g1, e * g1 + (g0 - g1)


#: Element tables of recent wheel paths: (id(modes), dt, distinct rows) ->
#: (modes, Gw, Gv); the modes are kept in the entry, so their id is not reused
_TABLES: dict = {}


def _element_runs(S: _Setup, cm, model):
    """:func:`_element_tables` over the runs of steps in one element.

    The wheel stays hundreds of steps in an element: the tables are made
    from the first row of each run (the same distinct rows, hence the same
    tables), and the run's table row is repeated over its steps.  The
    tables depend only on the modes, the time step and the elements
    crossed, so the passages of a growth run (every step the same path)
    and repeated passages reuse them.
    """
    n = S.dofs.shape[0]
    change = np.ones(n, bool)
    change[1:] = np.any(S.dofs[1:] != S.dofs[:-1], axis=1)
    first = np.flatnonzero(change)
    rows = np.ascontiguousarray(S.dofs[first])
    key = (id(cm), float(S.dt), rows.shape, rows.tobytes())
    hit = _TABLES.get(key)
    if hit is None or hit[0] is not cm:
        if len(_TABLES) >= 8:
            _TABLES.pop(next(iter(_TABLES)))
        hit = _TABLES[key] = (cm, *_element_tables(rows, cm, S.dt, model))
    _, elem, Gw, Gv, Gr = hit
    elem = np.repeat(elem, np.diff(np.append(first, n)))
    return np.ascontiguousarray(elem), Gw, Gv, Gr


def _kernel_inputs(S: _Setup, track: Track, numerics: Numerics):
    """The modes, path and start of the kernel for the set-up ``S``.

    The dense products here (the start state, the element tables) run on
    one BLAS thread, so that they round the same in any process: a dask
    worker's BLAS runs on one thread, the caller's perhaps on more
    (threaded products split their sums differently).
    """
    f_max = numerics.f_max_hz if numerics.f_max_hz is not None else math.inf
    cm = complex_modes(track, f_max, numerics.eigen_method)
    with _blas.one_thread():
        model = trk.build(track)
        u0, v0, vw0 = _quasi_static_start(S, model)
        z0 = cm.start(model, u0, v0)
        e, g0m1, h = _step_weights(cm.lam, S.dt)
        # the state predicted for step 1 from z0 under the static load and
        # creep at x[0], and the modal rail displacement under the wheel there
        d0 = S.dofs[0]
        free = d0 >= 0
        dd = np.where(free, d0, 0)
        cin = np.where(free, S.nw[0] * S.n0 - S.head * S.npsi[0] * S.f0, 0.0)
        # (the kernel's state is the weighted one, weight times z)
        wz1 = cm.weight * (e * z0 + g0m1 * (cin @ cm.Lin[dd]))
        g = cm.weight * h
        w0 = float(np.where(free, S.nw[0], 0.0)
                   @ ((cm.Rw[dd] * cm.weight) @ z0).real)
        elem, Gw, Gv, Gr = _element_runs(S, cm, model)
        path = _Path(x=S.x_load, dt=S.dt, speed=S.speed, dofs=S.dofs,
                     nw=S.nw, npsi=S.npsi, dnpsi=S.dnpsi, g_el=S.g_el)
        R_re, R_im, L_re, L_im = _mode_rows(
            (track, f_max, numerics.eigen_method), cm)
        # the state's precision (docs/model.md §9.3)
        real = np.float32 if numerics.precision == "single" else np.float64
        modes = _TrackModes(
            e_re=np.ascontiguousarray(e.real, dtype=real),
            e_im=np.ascontiguousarray(e.imag, dtype=real),
            g_re=np.ascontiguousarray(g.real),
            g_im=np.ascontiguousarray(g.imag),
            lam_re=np.ascontiguousarray(cm.lam.real),
            lam_im=np.ascontiguousarray(cm.lam.imag),
            R_re=R_re, R_im=R_im, L_re=L_re, L_im=L_im,
            elem=elem, Gw=Gw, Gv=Gv, Gr=Gr)
        start = _Start(n0=S.n0, f0=S.f0, gamma0=S.gamma0, vw0=vw0, w0=w0,
                       wz_re=np.ascontiguousarray(wz1.real),
                       wz_im=np.ascontiguousarray(wz1.imag))
        return cm, path, modes, start


#: The transient contact's window covers the Hertz patch at this many
#: times the static load, on the wheel's own curvature, with the margin
#: :data:`TRANSIENT_WINDOW_MARGIN` for the roughness curvature; a larger
#: patch is cut at the window (counted: ``transient_patch_cut_steps``).
TRANSIENT_WINDOW_LOAD = 2.0
TRANSIENT_WINDOW_MARGIN = 1.15
#: The transient contact solve holds the patch's geometry (semi-axes and
#: stiffness) of a time step while the solved N is within this share of
#: the N it was made at: the semi-axes are then within a third of it of
#: the solved N's (docs/model.md §10, "In the passage"; 0: the geometry
#: made again until it is that of the solved N, the reference the held one
#: is tested against).
TRANSIENT_GEOMETRY_TOL = 1e-3


def _transient_inputs(S: _Setup, numerics: Numerics, model: Model,
                      n_prof: int):
    """The :class:`_Transient` group of the kernel: the patch with memory
    (``model.tangential_contact = "transient"``) or placeholders."""
    if model.tangential_contact != "transient":
        z1, z2 = np.zeros(2), np.zeros((1, 1))
        return _Transient(
            on=0, eta=z1, x=z1, u=np.zeros((1, 2, 1, 1)),
            aux=np.zeros((1, 2, 3)), cur=np.zeros(1, np.int64), sh=z2,
            es=z1, work=z1, wb=z2, pad=0, shift=0.0, a_max=0.0,
            geometry_tol=0.0,
            cut=np.zeros(1, np.int64), calls=np.zeros(1, np.int64),
            bisected=np.zeros(1, np.int64), exact=np.zeros(1, np.int64))
    log_k = math.log(1.0 / S.radius)
    grid_k = S.k0 + S.dk * np.arange(S.tab_alpha.size)
    alpha0 = float(np.interp(log_k, grid_k, S.tab_alpha))
    a_max = (TRANSIENT_WINDOW_MARGIN * alpha0
             * (TRANSIENT_WINDOW_LOAD * S.p0) ** (1.0 / 3.0))
    grid = tc.transient_grid(a_max, S.speed, S.dt,
                             numerics.transient_strips)
    n, m = grid.eta.size, grid.x.size
    pad = m + 2
    aux = np.zeros((n_prof, 2, 3))
    aux[:, 0, 0] = S.gamma0
    return _Transient(
        on=1, eta=grid.eta, x=grid.x, u=np.zeros((n_prof, 2, n, m)),
        aux=aux, cur=np.zeros(n_prof, np.int64), sh=np.zeros((n, m)),
        es=np.zeros(m), work=np.zeros(m),
        wb=np.zeros((n_prof, S.x.size + m + 2 * pad)), pad=pad,
        shift=float(S.radius) if model.contact_shift else 0.0,
        a_max=float(a_max), geometry_tol=TRANSIENT_GEOMETRY_TOL,
        cut=np.zeros(n_prof, np.int64),
        calls=np.zeros(n_prof, np.int64),
        bisected=np.zeros(n_prof, np.int64),
        exact=np.zeros(n_prof, np.int64))


def transient_rail_points(S: _Setup, tr: _Transient):
    """Positions (m) of the rail points of ``tr.wb`` (``v dt`` apart)."""
    h = float(tr.x[1] - tr.x[0])
    q = np.arange(tr.wb.shape[1])
    return S.x[0] + tr.x[0] + (q - tr.pad) * h


def _run_fast(S: _Setup, track: Track, numerics: Numerics, model: Model):
    """Every profile of ``S`` through the compiled loop.

    Returns
    -------
    out : numpy.ndarray, (n_profiles, 12, n_steps + 1)
        A view: the kernel writes each step's 12 outputs side by side.
    counts : numpy.ndarray of int, (n_profiles, 4)
        Lost contact, floored curvature, patch outside the filter table,
        unconverged contact solve (steps).
    info : dict
        ``modes``; with the transient contact also ``transient``: the
        rail points and the work over ``b`` (J/m) each profile left there,
        the steps whose patch the window cut, the calls of the
        transient step, the steps its contact solve settled by
        bisection and those it solved on the geometry of the solved N
        (the held one did not settle).
    """
    cm, path, modes, start = _kernel_inputs(S, track, numerics)
    roughness = S.patch_roughness()
    n_prof = roughness.r.shape[0]
    out = np.zeros((n_prof, S.x.size, 12))
    counts = np.zeros((n_prof, 4), dtype=np.int64)
    tr = _transient_inputs(S, numerics, model, n_prof)
    _fast_loop(path, modes, roughness, S.hertz_tables(), S.wheel(), start,
               out, counts, tr)
    info = {"modes": cm.n_modes}
    if tr.on:
        info["transient"] = (transient_rail_points(S, tr), tr.wb, tr.cut,
                             tr.calls, tr.bisected, tr.exact)
    return out.transpose(0, 2, 1), counts, info
