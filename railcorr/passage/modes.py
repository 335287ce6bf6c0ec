"""Complex modes of the track for the fast solver (paper Sect. 4).

The undamped FE modes below ``f_max_hz`` reduce the track; the
non-proportional damping is kept by diagonalising the reduced first-order
system; the static flexibility of the truncated modes at the contact point
is tabulated over one bay (residual-flexibility correction), and the
instantaneous flexibility of each element the wheel crosses
(:func:`_element_tables`).  Igeland 1996; Nielsen and Igeland 1995.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from railcorr import checks
from railcorr import track as trk
from railcorr.params import Track
from railcorr.passage.eigen import refined_modes
from railcorr.passage.setup import _static_lu


@dataclass(frozen=True, eq=False)
class _ComplexModes:
    lam: np.ndarray      # (k,) eigenvalues kept (upper half-plane + real)
    weight: np.ndarray   # (k,) 2 for a conjugate pair, 1 for a real one
    Lin: np.ndarray      # (n_dof, k) input: z' = lam z + Lin[dof] . force
    Rw: np.ndarray       # (n_dof, k) displacement output (the velocity
                         # output is lam Rw: the eigenvector's velocity
                         # part is lam times its displacement part)
    Vinv: np.ndarray     # (k, 2 m) modal state -> complex-mode state
                         # (None when refined: see start)
    g_res_x: np.ndarray  # positions in one bay for the residual flexibility
    g_res: np.ndarray    # (3, n) residual static flexibility there:
                         # w/force (m/N), psi/force = w/moment (1/N),
                         # psi/moment (1/(N m))
    spacing: float
    n_modes: int
    method: str = "dense"  # how the damped problem was solved
    shapes: np.ndarray = None  # (n_dof, m) the undamped modes (dense)

    def start(self, model, u0, v0):
        """The complex-mode state of the track state ``(u0, v0)``.

        Dense: ``Vinv`` of the modal state ``(shapes^T M u0, shapes^T M v0)``.
        Refined (all modes, ``Lin`` scaled so that
        ``Lin_q^T (2 lam_q M + C) Lin_q = 1``): the left eigenvectors of the
        symmetric problem give it in the FE DOFs,
        ``z_q = Lin_q^T ((lam_q M + C) u0 + M v0)``.
        """
        if self.Vinv is None:
            return (self.Lin.T @ (model.C @ u0 + model.M @ v0)
                    + self.lam * (self.Lin.T @ (model.M @ u0)))
        mu0 = self.shapes.T @ (model.M @ u0)
        mv0 = self.shapes.T @ (model.M @ v0)
        return self.Vinv @ np.concatenate([mu0, mv0])


@functools.lru_cache(maxsize=8)
def _modes(track: Track, f_max_hz: float):
    """:func:`railcorr.track.modes`, cached (``inf``: all of them)."""
    return trk.modes(track, f_max_hz)


def _dense(om2, Cm, phi):
    """The reduced first-order problem solved densely (``scipy.linalg.eig``).

    Returns the kept eigenvalues (upper half-plane and real), their weights
    (2 for a conjugate pair, 1 for a real one), the input and output
    matrices ``Lin``, ``Rw`` in the FE DOFs and ``Vinv`` (rows of
    the inverse eigenvector matrix, over the modal state).
    """
    m = om2.size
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
    Lin = (Vinv[keep][:, m:] @ phi.T).T          # (n_dof, k)
    return lam[keep], weight, Lin, phi @ V[:m, keep], Vinv[keep]


#: How :func:`complex_modes` solves the damped problem of all modes.
EIGEN_METHODS = ("dense", "refined")


#: Complex modes shipped to this process by :func:`install` (a worker of
#: an executor that does not inherit the parent's caches), by
#: (track, f_max_hz, method).
_SHIPPED: dict = {}


def install(key, cm: _ComplexModes) -> None:
    """Use ``cm`` as the complex modes of ``key = (track, f_max_hz, method)``
    in this process (growth ships the parent's modes to its workers)."""
    _SHIPPED[key] = cm


def complex_modes(track: Track, f_max_hz: float,
                  method: str = "refined") -> _ComplexModes:
    """Complex modes of the track reduced to its undamped modes < f_max_hz.

    Cached per (track, f_max_hz, method): every passage on the same track
    reuses them; modes shipped by :func:`install` are used as they are.

    Parameters
    ----------
    track : railcorr.params.Track
    f_max_hz : float, Hz
        Highest undamped mode kept (``inf``: all of them).
    method : {"refined", "dense"}
        ``"dense"``: the reduced first-order problem by
        ``scipy.linalg.eig`` and an inverse, O(m^3).  ``"refined"``
        (default; all modes only, ``f_max_hz = inf``): the damped modes refined from
        the undamped ones by Rayleigh quotient iteration on the banded FE
        matrices (:func:`railcorr.passage.eigen.refined_modes`; on the
        50-bay model 1.2-1.8 s against 31-47 s for "dense" at load average
        4-5, benchmarks/bench_track_setup.py; the same modes to
        round-off), with the
        dense problem as the fall-back when its checks fail or modes are
        truncated.

    Returns
    -------
    _ComplexModes
    """
    checks.choice("method", method, EIGEN_METHODS)
    shipped = _SHIPPED.get((track, f_max_hz, method))
    return shipped if shipped is not None else _complex_modes(
        track, f_max_hz, method)


@functools.lru_cache(maxsize=8)
def _complex_modes(track, f_max_hz, method):
    """:func:`complex_modes`, computed here and cached."""
    model = trk.build(track)
    md = _modes(track, f_max_hz)
    lam, weight, Lin, Rw, Vinv, how = _damped(model, md, method)
    xr, g_res = _residual_flexibility(model, md)
    same = Rw is Lin      # refined: the input is the output, one array
    Lin = np.ascontiguousarray(Lin)
    Rw = Lin if same else np.ascontiguousarray(Rw)
    return _ComplexModes(lam=lam, weight=weight, Lin=Lin, Rw=Rw,
                         Vinv=(None if Vinv is None
                               else np.ascontiguousarray(Vinv)),
                         g_res_x=xr - model.centre_sleeper_x,
                         g_res=np.ascontiguousarray(g_res),
                         spacing=track.sleeper.spacing,
                         n_modes=md.shapes.shape[1], method=how,
                         shapes=md.shapes)


def _damped(model, md, method):
    """The damped modes of ``model`` reduced to the undamped modes ``md``.

    Returns ``lam, weight, Lin, Rw, Vinv`` (as :func:`_dense`; ``Vinv``
    None when refined) and the method that solved them (``"refined"`` falls
    back to ``"dense"`` when :func:`railcorr.passage.eigen.refined_modes`
    returns None).
    """
    phi = md.shapes
    if method == "refined":
        damped = np.unique(model.C.tocoo().row)    # C's non-zero rows
        Cd = model.C[damped][:, damped].toarray()
        found = refined_modes(model, md,
                              phi[damped].T @ (Cd @ phi[damped]))
        if found is not None:
            lam, X, real = found
            # Lin scaled: X^T (2 lam M + C) X = 1; start() works in the FE
            # DOFs, so no Vinv
            return lam, np.where(real, 1.0, 2.0), X, X, None, "refined"
    return (*_dense(md.omega ** 2, phi.T @ (model.C @ phi), phi), "dense")


def _residual_flexibility(model, md):
    """Static flexibility of the modes not kept, at the contact point.

    Over one bay from the centre sleeper (``32 x elements_per_bay + 1``
    positions): the static FE solution under a unit force and a unit moment
    there (one sparse LU, all positions at once) less the kept modes' own
    static part ``sum_q phi_q phi_q^T / omega_q^2``.

    Returns
    -------
    xr : numpy.ndarray, m
        The positions.
    g_res : numpy.ndarray, (3, n)
        w/force (m/N), psi/force = w/moment (1/N), psi/moment (1/(N m)).
    """
    track, phi, om2 = model.track, md.shapes, md.omega ** 2
    xc = model.centre_sleeper_x
    xr = xc + np.linspace(0.0, track.sleeper.spacing,
                          32 * track.elements_per_bay + 1)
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
    return xr, g_res


def _element_tables(dofs, cm, dt):
    """Instantaneous-flexibility tables of the elements the wheel crosses.

    For the element with DOFs ``d`` (4 of them) and the end-of-step weight
    ``G1 = (e^{lam dt} - 1 - lam dt) / (lam^2 dt)`` of each complex mode,
    ``Gw[j, l] = sum_q weight_q Re(G1_q Rw[d_j, q] Lin[d_l, q])`` (and
    ``Gv`` with the velocity output ``lam Rw``): contracted with the shape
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
    Lt = L.transpose(0, 2, 1)                    # (n_el, k, 4)
    # batched products (BLAS), Rv = lam Rw: the velocity output
    Rw = np.where(ok, cm.Rw[uniq], 0.0) * wg     # (n_el, 4, k)
    Gw = np.matmul(Rw, Lt).real
    Gv = np.matmul(Rw * lam, Lt).real
    return (np.ascontiguousarray(elem.ravel()), np.ascontiguousarray(Gw),
            np.ascontiguousarray(Gv))
