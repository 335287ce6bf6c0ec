"""Damped modes of the whole track by refinement (docs/model.md Sect. 9).

The track's damping sits in the pads and the ballast only, so the damped
(complex) modes of ``lam^2 M + lam C + K`` are the undamped modes moved
and mixed by a low-rank damping: ``C`` has the rank of the damped DOFs
(100 on the 50-bay model, against 1,048 DOFs).  Instead of the dense
first-order eigenproblem of all modes (``scipy.linalg.eig`` of a
2,096 x 2,096 matrix and its inverse, O(n^3)), :func:`refined_modes`

1. projects the problem onto windows of neighbouring undamped modes
   (64 modes, of which the middle 32 are kept: a Rayleigh-Ritz step that
   keeps the damping's coupling between modes of nearby frequency, where it
   mixes them most) and solves those small dense problems for starting
   values;
2. refines every starting pair by two-sided Rayleigh quotient iteration on
   the banded FE matrices (Lancaster 1966; Tisseur and Meerbergen 2001,
   Sect. 6): ``x <- T(lam)^-1 T'(lam) x`` with a pivoted banded LU compiled
   with numba, then ``lam`` the root nearest the last one of
   ``x^T T(lam) x = 0`` (the problem is complex symmetric, so ``x`` is
   its own left eigenvector and the convergence is cubic);
3. checks the result: every residual small, no eigenvalue found twice,
   exactly one per undamped mode (a conjugate pair each), and the modal
   expansion complete (``sum_q v_q w_q^T b = b`` for a random ``b``).

Any failed check returns ``None``, and the caller solves the dense problem
instead.  Cost O(n b^2) per iteration and mode (``b`` the half-bandwidth):
O(n^2 b^2) in all.

The left eigenvectors need no inverse: for the symmetric quadratic problem
the first-order system ``[[0, I], [-Omega^2, -C_m]]`` of the modal
coordinates has right eigenvectors ``[x; lam x]`` and left eigenvectors
``[(lam + C_m) x; x] / (x^T (2 lam + C_m) x)``.

References
----------
.. [1] P. Lancaster, Lambda-matrices and vibrating systems, Pergamon, 1966
   (Rayleigh quotient iteration for the quadratic problem).
.. [2] F. Tisseur and K. Meerbergen, "The quadratic eigenvalue problem",
   SIAM Review 43 (2001) 235-286, Sects. 3.4 (symmetric problems) and 6.
"""

from __future__ import annotations

import numpy as np

from railcorr import _blas

try:
    import numba
    _njit = numba.njit(cache=True)
except ImportError:  # pragma: no cover - runs interpreted without numba
    def _njit(f):
        return f

#: Modes per window of the starting Rayleigh-Ritz problems, and the middle
#: ones of each window whose Ritz pairs are kept.
WINDOW, CORE = 64, 32
#: Largest accepted relative residual of a refined eigenpair,
#: ``|T(lam) x| / (|K x| + |lam| |C x| + |lam|^2 |M x|)``.
RESIDUAL_TOL = 1e-11
#: Most Rayleigh quotient iterations per mode.
MAX_ITER = 8


def _full_band(A, kl):
    """``D[i, j - i + kl] = A[i, j]`` for ``|i - j| <= kl`` (real)."""
    A = A.tocoo()
    D = np.zeros((A.shape[0], 2 * kl + 1))
    D[A.row, A.col - A.row + kl] = A.data
    return D


@_njit
def _solve_shifted(Kb, Cb, Mb, kl, lam, B):
    """``X[:, q] = (lam_q^2 M + lam_q C + K)^-1 B[:, q]`` for every ``q``.

    Banded Gaussian elimination with partial pivoting (as LAPACK ``gbtrf``
    without blocking); ``Kb, Cb, Mb`` in the storage of :func:`_full_band`.
    """
    n = Kb.shape[0]
    w = 3 * kl + 1
    X = np.empty_like(B)
    W = np.empty((n, w), dtype=np.complex128)
    for q in range(lam.size):
        lq = lam[q]
        l2 = lq * lq
        for i in range(n):
            for d in range(w):
                W[i, d] = 0.0
            for d in range(2 * kl + 1):
                W[i, d] = l2 * Mb[i, d] + lq * Cb[i, d] + Kb[i, d]
        x = B[:, q].copy()
        for k in range(n):
            last = min(n - 1, k + kl)
            p = k
            best = abs(W[k, kl])
            for r in range(k + 1, last + 1):
                v = abs(W[r, k - r + kl])
                if v > best:
                    best = v
                    p = r
            cmax = min(n - 1, k + 2 * kl)
            if p != k:
                for c in range(k, cmax + 1):
                    t = W[k, c - k + kl]
                    W[k, c - k + kl] = W[p, c - p + kl]
                    W[p, c - p + kl] = t
                t = x[k]
                x[k] = x[p]
                x[p] = t
            piv = W[k, kl]
            if piv == 0.0:
                piv = 1e-300
                W[k, kl] = piv
            for r in range(k + 1, last + 1):
                f = W[r, k - r + kl] / piv
                if f != 0.0:
                    for c in range(k + 1, cmax + 1):
                        W[r, c - r + kl] -= f * W[k, c - k + kl]
                    x[r] -= f * x[k]
        for k in range(n - 1, -1, -1):
            s = x[k]
            for c in range(k + 1, min(n - 1, k + 2 * kl) + 1):
                s -= W[k, c - k + kl] * x[c]
            x[k] = s / W[k, kl]
        X[:, q] = x
    return X


def _starts(omega, Cm, shapes):
    """Starting eigenpairs from windowed Rayleigh-Ritz problems.

    Returns
    -------
    lam : numpy.ndarray, complex, (k,)
        Eigenvalues with ``Im >= 0`` of the windows' projected first-order
        problems, those whose modal weight centres on the window's core.
    X : numpy.ndarray, complex, (n_dof, k)
        Their eigenvectors in the FE DOFs.
    """
    m = omega.size
    lams, xs = [], []
    half = (WINDOW - CORE) // 2
    for c0 in range(0, m, CORE):
        c1 = min(m, c0 + CORE)
        w0, w1 = max(0, c0 - half), min(m, c1 + half)
        k = w1 - w0
        A = np.zeros((2 * k, 2 * k))
        A[:k, k:] = np.eye(k)
        A[k:, :k] = -np.diag(omega[w0:w1] ** 2)
        A[k:, k:] = -Cm[w0:w1, w0:w1]
        lam, V = np.linalg.eig(A)
        p = np.abs(V[:k]) ** 2
        centre = (p * np.arange(w0, w1)[:, None]).sum(0) / p.sum(0)
        keep = ((centre >= c0 - 0.5) & (centre < c1 - 0.5)
                & (lam.imag >= -1e-9 * np.abs(lam)))
        lams.append(lam[keep])
        xs.append(shapes[:, w0:w1] @ V[:k, keep])
    return np.concatenate(lams), np.concatenate(xs, axis=1)


def _iterate(Kb, Cb, Mb, kl, K, C, M, lam, X, deflate=None):
    """Rayleigh quotient iteration of every column until it converges.

    ``deflate``: modes ``(lam_f, X_f)`` already found; each iterate is
    cleared of those within 5 % of its eigenvalue by the oblique projection
    ``y -= x_f (x_f^T B y) / (x_f^T B x_f)``, ``B = (lam_f + lam) M + C``,
    which leaves every other eigenvector of the symmetric problem
    unchanged (``x_a^T ((lam_a + lam_b) M + C) x_b = 0``), so the iteration
    finds a mode not yet found.

    Returns
    -------
    lam, X, resid : the eigenpairs (unit vectors) and their relative
        residuals.
    """
    todo = np.arange(lam.size)
    resid = np.full(lam.size, np.inf)
    MX, CX = M @ X, C @ X
    for _ in range(MAX_ITER):
        if todo.size == 0:
            break
        lt = lam[todo]
        Y = _solve_shifted(Kb, Cb, Mb, kl, lt, np.ascontiguousarray(
            2.0 * lt * MX[:, todo] + CX[:, todo]))
        if deflate is not None:
            lf, Xf = deflate
            for j, lj in enumerate(lt):
                for f in np.flatnonzero(np.abs(lf - lj) <= 0.05 * abs(lj)):
                    xf = Xf[:, f]
                    Bx = (lf[f] + lj) * (M @ xf) + C @ xf
                    Y[:, j] -= xf * ((Bx @ Y[:, j]) / (Bx @ xf))
        Y /= np.linalg.norm(Y, axis=0)
        KY, CY, MY = K @ Y, C @ Y, M @ Y
        lt = _rayleigh(Y, KY, CY, MY, lt)
        R = lt * lt * MY + lt * CY + KY
        scale = (np.linalg.norm(KY, axis=0)
                 + np.abs(lt) * np.linalg.norm(CY, axis=0)
                 + np.abs(lt) ** 2 * np.linalg.norm(MY, axis=0))
        rt = np.linalg.norm(R, axis=0) / scale
        lam[todo], X[:, todo], resid[todo] = lt, Y, rt
        MX[:, todo], CX[:, todo] = MY, CY
        todo = todo[rt > 1e-14]
    return lam, X, resid


def _duplicates(lam, X):
    """Which pairs repeat an earlier one (same value, parallel vectors)."""
    order = np.argsort(lam.imag, kind="stable")
    dup = np.zeros(lam.size, bool)
    for i, a_ in enumerate(order):
        for b_ in order[i + 1:]:
            if lam[b_].imag - lam[a_].imag > 1e-8 * abs(lam[a_]):
                break
            if (not dup[b_] and abs(lam[a_] - lam[b_]) <= 1e-8 * abs(lam[a_])
                    and abs(np.vdot(X[:, a_], X[:, b_])) > 1.0 - 1e-6):
                dup[b_] = True
    return dup


def _rayleigh(X, KX, CX, MX, lam):
    """Root nearest ``lam`` of ``x^T (mu^2 M + mu C + K) x = 0`` per column."""
    a = np.einsum("iq,iq->q", X, MX)
    b = np.einsum("iq,iq->q", X, CX)
    c = np.einsum("iq,iq->q", X, KX)
    r = np.sqrt(b * b - 4.0 * a * c)
    r1, r2 = (-b + r) / (2.0 * a), (-b - r) / (2.0 * a)
    return np.where(np.abs(r1 - lam) <= np.abs(r2 - lam), r1, r2)


def refined_modes(model, undamped, Cm):
    """Damped eigenpairs of the whole FE model from its undamped modes.

    Parameters
    ----------
    model : railcorr.track.TrackModel
    undamped : railcorr.track.Modes
        All undamped modes of ``model`` (mass-normalised).
    Cm : numpy.ndarray, (m, m)
        The damping in modal coordinates, ``shapes.T @ C @ shapes``.

    Returns
    -------
    (lam, X, real) or None
        ``lam`` (k,): the eigenvalues with ``Im > 0`` and the real ones;
        ``X`` (n_dof, k): their eigenvectors, scaled so that
        ``X[:, q]^T (2 lam_q M + C) X[:, q] = 1``; ``real`` (k,) bool.  None
        when a check fails (the caller then solves the dense problem).
    """
    K, C, M = model.K, model.C, model.M
    n = model.n_dof
    m = undamped.omega.size
    if m != n:
        return None             # the refinement needs the whole basis
    kl = model.bandwidth
    Kb, Cb, Mb = (_full_band(A, kl) for A in (K, C, M))
    with _blas.one_thread():    # dozens of small eig: one thread
        lam0, X0 = _starts(undamped.omega, Cm, undamped.shapes)
    X0 = X0 / np.linalg.norm(X0, axis=0)
    lam, X, resid = _iterate(Kb, Cb, Mb, kl, K, C, M, lam0.copy(), X0.copy())
    if not np.all(resid <= RESIDUAL_TOL):
        return None
    dup = _duplicates(lam, X)
    for _ in range(3):          # restart the starts that found a mode twice
        if not dup.any() or (~dup).sum() >= n:
            break
        found = ~dup
        lam_d, X_d, res_d = _iterate(Kb, Cb, Mb, kl, K, C, M,
                                     lam0[dup].copy(), X0[:, dup].copy(),
                                     (lam[found], X[:, found]))
        lam[dup], X[:, dup], resid[dup] = lam_d, X_d, res_d
        dup = _duplicates(lam, X) | (resid > RESIDUAL_TOL)
    # a start too many (a window's count above its share) finds nothing new
    lam, X = lam[~dup], X[:, ~dup]
    real = np.abs(lam.imag) <= 1e-9 * np.abs(lam)
    lam = np.where(real, lam.real, lam)
    if 2 * int((~real).sum()) + int(real.sum()) != 2 * n:
        return None
    X = _biorthogonal(lam, X, C, M)
    nq = np.einsum("iq,iq->q", X, 2.0 * lam * (M @ X) + C @ X)
    X = X / np.sqrt(nq)
    if not _complete(lam, X, real, K, C, M):
        return None
    return lam, X, real


def _biorthogonal(lam, X, C, M, close=1e-6):
    """The eigenvectors of (nearly) equal eigenvalues made biorthogonal.

    Eigenvectors of distinct eigenvalues of the symmetric problem are
    orthogonal in ``x_a^T ((lam_a + lam_b) M + C) x_b = 0``; inside a
    cluster of (nearly) equal eigenvalues (the 50 nearly identical sleepers
    on their ballast give such), the iteration returns some basis of the
    cluster's space, not necessarily an orthogonal one.  Each cluster's
    vectors are recombined by ``T`` with ``T^T G T = I``, ``G`` their
    Gram matrix in that form (``G = V D V^T``, ``T = V D^-1/2``).
    """
    order = np.argsort(lam.imag)
    groups, cur = [], [order[0]]
    for q in order[1:]:
        if abs(lam[q] - lam[cur[-1]]) <= close * abs(lam[q]):
            cur.append(q)
        else:
            groups.append(cur)
            cur = [q]
    groups.append(cur)
    X = X.copy()
    for g in groups:
        if len(g) < 2:
            continue
        Xc = X[:, g]
        lc = lam[g].mean()
        G = Xc.T @ (2.0 * lc * (M @ Xc) + C @ Xc)
        d, V = np.linalg.eig(0.5 * (G + G.T))
        V = V / np.sqrt(np.einsum("iq,iq->q", V, V))
        X[:, g] = Xc @ (V / np.sqrt(d))
    return X


def _complete(lam, X, real, K, C, M, seed=0):
    """Whether the modal expansion of the states is complete.

    For a random state ``(u, v)`` the sum over modes of
    ``x_q (x_q^T ((lam_q M + C) u + M v))`` (conjugate pairs twice,
    real parts) must return ``u``: a mode lost or found twice breaks it.
    (The velocity part, weighted by ``lam_q`` up to 10^5 1/s, is too
    ill-conditioned for a sharp test: 5e-4 even for the dense solution.)
    """
    rng = np.random.default_rng(seed)
    u, v = rng.standard_normal((2, K.shape[0]))
    z = X.T @ (C @ u + M @ v) + lam * (X.T @ (M @ u))
    w = np.where(real, 1.0, 2.0)
    u1 = (X @ (w * z)).real
    return np.linalg.norm(u1 - u) / np.linalg.norm(u) < 1e-9
