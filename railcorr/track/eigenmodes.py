"""Undamped eigenmodes of the track model (paper Sect. 4).

:func:`modes` solves ``K phi = omega^2 M phi`` of the FE model
(:func:`railcorr.track.model.build`) below a frequency: the modes are
counted by a Sturm sequence check, found slice by slice with shift-invert
Lanczos and mass-normalised.  :mod:`railcorr.passage` reduces the track to
these modes for the time-domain passage.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse.linalg import eigsh

from railcorr import _banded, _blas
from railcorr import checks
from railcorr.params import Track
from railcorr.track.model import TrackModel, build


@dataclass(frozen=True, eq=False)
class Modes:
    """Undamped eigenmodes of a track model.

    Attributes
    ----------
    frequencies_hz : numpy.ndarray, Hz
        Natural frequencies, ascending, up to ``f_max_hz``.
    shapes : numpy.ndarray, shape (n_dof, n_modes)
        Mode shapes over the free DOFs of :func:`build` (the model's DOF
        ordering), mass-normalised: ``shapes.T @ M @ shapes = I``.
    model : TrackModel
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    model: TrackModel

    @property
    def omega(self) -> np.ndarray:
        """Natural circular frequencies, rad/s."""
        return 2.0 * np.pi * self.frequencies_hz


def _count_below(model: TrackModel, w2: float) -> int:
    """Number of eigenvalues of ``(K, M)`` below ``w2`` (Sturm check)."""
    U = _banded.upper_band(model.K - w2 * model.M)
    n, kb = U.shape
    kl = kb - 1
    neg = 0
    for j in range(n):
        piv = U[j, 0]
        if piv < 0:
            neg += 1
        r = min(kl, n - 1 - j)
        if r == 0:
            continue
        lj = U[j, 1:r + 1] / piv
        for q in range(1, r + 1):
            U[j + q, 0:r - q + 1] -= lj[q - 1] * U[j, q:r + 1]
    return neg


def _sliced_eigsh(model: TrackModel, f_max_hz: float, count: int,
                  max_per_slice: int = 40):
    """Spectrum slicing: shift-invert Lanczos per frequency slice.

    ``[0, f_max]`` is bisected (in frequency) until every slice holds at
    most ``max_per_slice`` modes by the Sturm count; each slice is solved
    with the shift at its centre (in omega^2), requesting its count plus
    two, and only the eigenvalues inside the slice are kept.  The total is
    checked against ``count``.
    """
    lam = lambda f: (2.0 * np.pi * f) ** 2  # noqa: E731
    slices = []
    stack = [(0.0, f_max_hz, 0, count)]
    while stack:
        a, b, na, nb_ = stack.pop()
        k = nb_ - na
        if k == 0:
            continue
        if k <= max_per_slice or (b - a) < 1e-6 * f_max_hz:
            slices.append((a, b, k))
            continue
        m = 0.5 * (a + b)
        nm = _count_below(model, lam(m))
        stack.append((a, m, na, nm))
        stack.append((m, b, nm, nb_))
    vals_all, vecs_all = [], []
    for a, b, k in sorted(slices):
        lo, hi = lam(a), lam(b)
        sigma = 0.5 * (lo + hi) if a > 0 else -(2.0 * np.pi * 0.1) ** 2
        kk = min(k + 2, model.n_dof - 2)
        vals, vecs = eigsh(model.K, k=kk, M=model.M, sigma=sigma, which="LM")
        inside = (vals > lo) & (vals <= hi) if a > 0 else (vals <= hi)
        if inside.sum() != k:
            raise np.linalg.LinAlgError(
                f"eigsh found {int(inside.sum())} modes in {a:g}-{b:g} Hz, "
                f"the Sturm count says {k}")
        vals_all.append(vals[inside])
        vecs_all.append(vecs[:, inside])
    vals = np.concatenate(vals_all)
    if vals.size != count:  # pragma: no cover - guarded per slice above
        raise np.linalg.LinAlgError("modes lost between slices")
    return vals, np.concatenate(vecs_all, axis=1)


def modes(track: Track, f_max_hz: float) -> Modes:
    """Undamped eigenmodes below ``f_max_hz`` (shift-invert Lanczos).

    Solves ``K phi = omega^2 M phi`` with
    :func:`scipy.sparse.linalg.eigsh` in shift-invert mode about a slightly
    shift.  The number of modes below ``f_max_hz`` is counted first by a
    Sturm sequence check (the negative pivots of the banded ``LDL^T`` of
    ``K - omega_max^2 M``, Sylvester's law of inertia); the range is then
    sliced so that each shift-invert solve finds at most 40 modes (Lanczos
    cost grows with the square of the number requested), and the slices'
    Sturm counts check that no mode is lost or doubled.  When the modes are
    more than a third of all DOFs a dense generalised eigensolver is used
    instead (LAPACK ``sygvd`` on one BLAS thread).  Shapes are mass-normalised explicitly.

    Parameters
    ----------
    track : railcorr.params.Track
    f_max_hz : float, Hz
        Highest natural frequency to return (> 0; ``inf``: all modes, by a
        dense solve).

    Returns
    -------
    Modes
    """
    f_max_hz = checks.number("f_max_hz", f_max_hz, 0.0, lo_open=True,
                             allow_inf=True, unit="Hz")
    model = build(track)
    n = model.n_dof
    w2max = (2.0 * np.pi * f_max_hz) ** 2
    count = n if math.isinf(f_max_hz) else _count_below(model, w2max)
    if count == 0:
        return Modes(frequencies_hz=np.zeros(0), shapes=np.zeros((n, 0)),
                     model=model)
    if count + 2 >= n // 3:   # most of the spectrum: dense is cheaper
        import scipy.linalg

        # all eigenpairs by divide and conquer (``gvd``: 0.6 s on the 50-bay
        # model against 1.45 s for the subset driver ``gvx``), on one BLAS
        # thread (railcorr._blas); the ones above f_max are dropped below
        with _blas.one_thread():
            vals, vecs = scipy.linalg.eigh(model.K.toarray(),
                                           model.M.toarray(), driver="gvd")
    else:
        vals, vecs = _sliced_eigsh(model, f_max_hz, count)
    order = np.argsort(vals)
    vals, vecs = vals[order], vecs[:, order]
    keep = vals <= w2max
    vals, vecs = vals[keep], vecs[:, keep]
    mnorm = np.sqrt(np.einsum("ij,ij->j", vecs, model.M @ vecs))
    vecs = vecs / mnorm
    return Modes(frequencies_hz=np.sqrt(np.maximum(vals, 0.0)) / (2 * np.pi),
                 shapes=vecs, model=model)
