"""Banded solves of the track's dynamic stiffness (private to railcorr).

The FE model of :mod:`railcorr.track` gives, at angular frequency ``w``,
the complex symmetric banded system ``(K + i w C - w^2 M) u = B``.  Its
receptances (:meth:`railcorr.track.TrackModel.frf`,
:func:`railcorr.linear.receptances`) are solved here, in one place:

* :func:`solve` -- the fast path: the DOFs before and after a window that
  holds the loads and the responses are condensed onto it exactly (unpivoted
  symmetric Gaussian elimination along the band from both rail ends), then
  the window's banded system is solved, all frequencies at once, compiled
  with numba.  It needs no repeated bay, so regular and irregular sleeper
  spacing cost the same.  Frequencies where a pivot is small
  (:data:`PIVOT_TOL`) are redone by
* :func:`solve_pivoted` -- a pivoted banded LU of the whole model
  (LAPACK ``zgbsv``) per frequency; also the independent reference
  (``TrackModel.frf(..., method="lapack")``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack

from railcorr import checks

#: Smallest accepted ``|pivot| / (|K_ii| + w |C_ii| + w^2 |M_ii|)`` of the
#: unpivoted elimination.  The elimination's growth is bounded by about the
#: inverse of this ratio, so at 1e-8 it can have lost at most ~8 of the 16
#: digits -- still a result to ~1e-8, below every accuracy railcorr asks of a
#: receptance; smaller pivots send the frequency to the pivoted LU.  On the
#: tracks railcorr models the smallest ratio met (test suite and benchmarks,
#: 5-6000 Hz) is 3e-5 (the pad and ballast damping keep every condensed
#: diagonal away from zero), so the fall-back is a guard, not a path taken
#: in practice.
PIVOT_TOL = 1e-8

#: Most frequencies the compiled kernel treats together, and the size of its
#: window work arrays (elements) that sets fewer for a wide window: memory
#: stays bounded; the arithmetic is the same for any block.
_BLOCK = 512
_WORK = 2 ** 20


@dataclass(frozen=True, eq=False)
class Bands:
    """Band storages of K, C, M (real, symmetric) for the solvers.

    Attributes
    ----------
    kl : int
        Half-bandwidth.
    upper : tuple of numpy.ndarray, (n, kl + 1) each
        ``U[i, p] = A[i, i + p]`` of K, C, M.
    reverse : tuple of numpy.ndarray, (n, kl + 1) each
        The same with the DOF order reversed (elimination from the far end).
    general : numpy.ndarray, (3, 3 kl + 1, n)
        LAPACK ``gbsv`` storage of K, C, M (with ``kl`` rows for the LU
        fill-in), one after the other.
    reach, reach_reverse : numpy.ndarray of int, (n,)
        How far right of the diagonal row ``i`` can hold a non-zero during
        the elimination (the envelope of K + C + M: the largest
        ``j + p - i`` over ``j <= i`` with ``A[j, j + p] != 0``), in the
        DOF order and in the reversed one.  Between sleepers the rail rows
        couple only to the next node, so most rows reach 3 of the ``kl``;
        the elimination skips the structural zeros beyond (exactly: they
        stay zero).
    """

    kl: int
    upper: tuple
    reverse: tuple
    general: np.ndarray
    reach: np.ndarray
    reach_reverse: np.ndarray

    @property
    def n(self) -> int:
        """Number of DOFs."""
        return self.upper[0].shape[0]


def bands(K: sp.spmatrix, C: sp.spmatrix, M: sp.spmatrix, kl: int) -> Bands:
    """The :class:`Bands` of symmetric K, C, M of half-bandwidth ``kl``.

    Only the upper triangles are read (the lower ones are their mirror).
    """
    kl = int(kl)
    upper = [upper_band(A, kl) for A in (K, C, M)]
    n = upper[0].shape[0]
    reverse = []
    general = np.zeros((3, 3 * kl + 1, n))
    for c, U in enumerate(upper):
        R = np.zeros_like(U)
        for p in range(kl + 1):
            i = np.arange(n - p)
            R[i, p] = U[n - 1 - i - p, p]        # B[i, i+p] = A[n-1-i-p, n-1-i]
            general[c, 2 * kl - p, i + p] = U[i, p]      # upper: A[i, i+p]
            general[c, 2 * kl + p, i] = U[i, p]          # lower: A[i+p, i]
        reverse.append(R)
    reach, reach_reverse = (_envelope(sum(np.abs(U) for U in which))
                            for which in (upper, reverse))
    for arr in upper + reverse + [general, reach, reach_reverse]:
        arr.flags.writeable = False
    return Bands(kl=kl, upper=tuple(upper), reverse=tuple(reverse),
                 general=general, reach=reach, reach_reverse=reach_reverse)


def upper_band(A: sp.spmatrix, kl: int | None = None) -> np.ndarray:
    """Upper band storage ``U[i, p] = A[i, i + p]`` of a symmetric matrix.

    ``kl``: the half-bandwidth (default: the matrix's own).
    """
    A = sp.coo_matrix(A)
    off = A.col - A.row
    width = int(np.abs(off).max(initial=0))
    kl = width if kl is None else int(kl)
    if width > kl:
        raise ValueError(f"matrix wider than the half-bandwidth kl = {kl}")
    U = np.zeros((A.shape[0], kl + 1))
    up = off >= 0
    np.add.at(U, (A.row[up], off[up]), A.data[up])
    return U


def _envelope(U: np.ndarray) -> np.ndarray:
    """Reach of each row of the upper band ``U`` under elimination."""
    n, kb = U.shape
    nz = U != 0.0
    last = np.where(nz.any(axis=1), kb - 1 - np.argmax(nz[:, ::-1], axis=1),
                    0)
    i = np.arange(n)
    end = np.maximum.accumulate(i + last)
    return np.ascontiguousarray(np.minimum(end, n - 1) - i, dtype=np.int64)


def check_freqs(freqs_hz) -> np.ndarray:
    """Frequencies as a non-empty 1-D float array, each finite and > 0, Hz.

    Raises
    ------
    ValueError
        Naming ``freqs_hz``, the offending value and the allowed range.
    """
    return checks.array("freqs_hz", freqs_hz, 0.0, lo_open=True, unit="Hz",
                        what="frequencies")


# --------------------------------------------------------------------------
# The compiled kernel (real and imaginary parts apart, frequency innermost,
# so that the loops vectorise); compiled at first use by _compile
# --------------------------------------------------------------------------

def _invert_pivot(pr, pi, k0, c0, m0, omega, w2, rmin, ivr, ivi):
    """``iv = 1 / pivot`` per frequency (real and imaginary parts apart);
    lowers ``rmin`` to the squared ``|pivot| / |diagonal|`` where smaller."""
    for f in range(pr.shape[0]):
        mag2 = pr[f] * pr[f] + pi[f] * pi[f]
        sc = k0 + omega[f] * c0 + w2[f] * m0
        r = mag2 / (sc * sc) if sc > 0 else np.inf
        if r < rmin[f]:
            rmin[f] = r
        d = 1.0 / mag2
        ivr[f] = pr[f] * d
        ivi[f] = -pi[f] * d


def _times(xr, xi, ivr, ivi, lar, lai):
    """The elimination multiplier ``l = x * iv`` per frequency."""
    for f in range(xr.shape[0]):
        lar[f] = xr[f] * ivr[f] - xi[f] * ivi[f]
        lai[f] = xr[f] * ivi[f] + xi[f] * ivr[f]


def _load_row(Ku, Cu, Mu, j, omega, w2, outr, outi):
    """Row ``j`` of ``K + i w C - w^2 M`` (upper band), zero beyond the end."""
    n, kb = Ku.shape
    for p in range(kb):
        k_ = Ku[j, p] if j < n else 0.0
        c_ = Cu[j, p] if j < n else 0.0
        m_ = Mu[j, p] if j < n else 0.0
        for f in range(omega.shape[0]):
            outr[p, f] = k_ - w2[f] * m_
            outi[p, f] = omega[f] * c_


def _subtract(lar, lai, yr, yi, outr, outi):
    """``out -= l * y`` per frequency (complex, parts apart)."""
    for f in range(lar.shape[0]):
        outr[f] -= lar[f] * yr[f] - lai[f] * yi[f]
        outi[f] -= lar[f] * yi[f] + lai[f] * yr[f]


def _eliminate(Ku, Cu, Mu, reach, omega, n_elim, rr, ri, rmin):
    """Eliminate DOFs 0 .. n_elim-1 of ``K + i w C - w^2 M`` along the band.

    Unpivoted symmetric Gaussian elimination (the matrix is complex
    symmetric), for all frequencies at once, keeping only a ring of
    ``kl + 1`` modified band rows.  On return
    ``rr/ri[(n_elim + a) % (kl + 1), p, f]`` holds the condensed
    ``A[n_elim + a, n_elim + a + p]`` at frequency ``f``; ``rmin`` is
    lowered to the smallest squared ``|pivot| / |diagonal|`` met.  Row
    ``i`` updates only the ``reach[i]`` rows and columns after it (beyond,
    the band is zero and stays zero).
    """
    n, kb = Ku.shape
    nf = omega.shape[0]
    w2 = omega * omega
    for a in range(kb):
        _load_row(Ku, Cu, Mu, a, omega, w2, rr[a], ri[a])
    ivr = np.empty(nf)
    ivi = np.empty(nf)
    lar = np.empty(nf)
    lai = np.empty(nf)
    s = 0                          # ring slot of row i (i % kb, kept apart)
    for i in range(n_elim):
        _invert_pivot(rr[s, 0], ri[s, 0], abs(Ku[i, 0]), abs(Cu[i, 0]),
                      abs(Mu[i, 0]), omega, w2, rmin, ivr, ivi)
        ri_ = reach[i] + 1
        for a in range(1, ri_):
            t = s + a
            if t >= kb:
                t -= kb
            _times(rr[s, a], ri[s, a], ivr, ivi, lar, lai)
            for b in range(a, ri_):
                _subtract(lar, lai, rr[s, b], ri[s, b], rr[t, b - a],
                          ri[t, b - a])
        _load_row(Ku, Cu, Mu, i + kb, omega, w2, rr[s], ri[s])
        s += 1
        if s == kb:
            s = 0


def _window_block(Ku, Cu, Mu, Kr, Cr, Mr, reach, reach_r, omega, lo, hi, Bw,
                  rows, Xr_out, Xi_out, rmin):
    """:func:`_window_kernel` for one block of frequencies.

    Writes the responses of the window rows ``rows`` into ``Xr_out``,
    ``Xi_out`` (len(rows), n_loads, n_f) and the smallest squared pivot
    ratio per frequency into ``rmin``.
    """
    n, kb = Ku.shape
    kl = kb - 1
    m = hi - lo + 1
    nr = Bw.shape[1]
    nf = omega.shape[0]
    w2 = omega * omega
    for f in range(nf):
        rmin[f] = np.inf
    Wr = np.zeros((m, kb, nf))
    Wi = np.zeros((m, kb, nf))
    for r in range(m):
        for p in range(kb):
            if r + p < m:
                for f in range(nf):
                    Wr[r, p, f] = Ku[lo + r, p] - w2[f] * Mu[lo + r, p]
                    Wi[r, p, f] = omega[f] * Cu[lo + r, p]
    rr = np.empty((kb, kb, nf))
    ri = np.empty((kb, kb, nf))
    if lo > 0:
        _eliminate(Ku, Cu, Mu, reach, omega, lo, rr, ri, rmin)
        for a in range(kl):
            slot = (lo + a) % kb
            for p in range(kb):
                if a + p < m:
                    for f in range(nf):
                        Wr[a, p, f] = rr[slot, p, f]
                        Wi[a, p, f] = ri[slot, p, f]
    n_right = n - 1 - hi
    if n_right > 0:
        _eliminate(Kr, Cr, Mr, reach_r, omega, n_right, rr, ri, rmin)
        for a in range(kl):
            slot = (n_right + a) % kb
            row = hi - a            # reversed row n_right + a is DOF hi - a
            for p in range(kb):
                if row - p >= lo and row - p >= hi - kl + 1:
                    for f in range(nf):
                        Wr[row - p - lo, p, f] = rr[slot, p, f]
                        Wi[row - p - lo, p, f] = ri[slot, p, f]
    Xr = np.zeros((m, nr, nf))
    Xi = np.zeros((m, nr, nf))
    for r in range(m):
        for c in range(nr):
            for f in range(nf):
                Xr[r, c, f] = Bw[r, c]
    ivr = np.empty(nf)
    ivi = np.empty(nf)
    lar = np.empty(nf)
    lai = np.empty(nf)
    # reach in the window: the envelope, and up to hi in the last kl rows
    # (the condensed far side fills that corner)
    rw = np.empty(m, dtype=np.int64)
    for i in range(m):
        r = reach[lo + i]
        if n_right > 0 and lo + i > hi - kl and hi - lo - i > r:
            r = hi - lo - i
        rw[i] = min(r, m - 1 - i)
    for i in range(m):
        _invert_pivot(Wr[i, 0], Wi[i, 0], abs(Ku[lo + i, 0]),
                      abs(Cu[lo + i, 0]), abs(Mu[lo + i, 0]), omega, w2,
                      rmin, ivr, ivi)
        ri_ = rw[i] + 1
        for a in range(1, ri_):
            _times(Wr[i, a], Wi[i, a], ivr, ivi, lar, lai)
            for b in range(a, ri_):
                _subtract(lar, lai, Wr[i, b], Wi[i, b], Wr[i + a, b - a],
                          Wi[i + a, b - a])
            for c in range(nr):
                _subtract(lar, lai, Xr[i, c], Xi[i, c], Xr[i + a, c],
                          Xi[i + a, c])
    for i in range(m - 1, -1, -1):
        for f in range(nf):
            pr = Wr[i, 0, f]
            pi = Wi[i, 0, f]
            d = 1.0 / (pr * pr + pi * pi)
            ivr[f] = pr * d
            ivi[f] = -pi * d
        for c in range(nr):
            for f in range(nf):
                ar = Xr[i, c, f]
                ai = Xi[i, c, f]
                for a in range(1, rw[i] + 1):
                    ur = Wr[i, a, f]
                    ui = Wi[i, a, f]
                    yr = Xr[i + a, c, f]
                    yi = Xi[i + a, c, f]
                    ar -= ur * yr - ui * yi
                    ai -= ur * yi + ui * yr
                Xr[i, c, f] = ar * ivr[f] - ai * ivi[f]
                Xi[i, c, f] = ar * ivi[f] + ai * ivr[f]
    for j in range(rows.shape[0]):
        for c in range(nr):
            for f in range(nf):
                Xr_out[j, c, f] = Xr[rows[j], c, f]
                Xi_out[j, c, f] = Xi[rows[j], c, f]


def _window_kernel(Ku, Cu, Mu, Kr, Cr, Mr, reach, reach_r, omega, lo, hi, Bw,
                   rows, block):
    """Responses of the window rows ``rows`` to loads inside DOFs lo..hi.

    The DOFs before ``lo`` and after ``hi`` are condensed onto the window
    exactly (:func:`_eliminate` from each rail end; ``Kr, Cr, Mr`` are the
    bands of the reversed DOF order), then the window's banded system is
    solved for the loads ``Bw`` (window rows x loads), ``block``
    frequencies at a time.  Returns the real and imaginary parts of the
    responses, (len(rows), n_loads, n_f) each, and the smallest pivot
    ratio per frequency.
    """
    nf = omega.shape[0]
    nr = Bw.shape[1]
    Xr = np.empty((rows.shape[0], nr, nf))
    Xi = np.empty((rows.shape[0], nr, nf))
    rmin = np.empty(nf)
    for f0 in range(0, nf, block):
        f1 = min(f0 + block, nf)
        _window_block(Ku, Cu, Mu, Kr, Cr, Mr, reach, reach_r, omega[f0:f1],
                      lo, hi, Bw, rows, Xr[:, :, f0:f1], Xi[:, :, f0:f1],
                      rmin[f0:f1])
    return Xr, Xi, np.sqrt(rmin)


_KERNEL = ("_invert_pivot", "_times", "_load_row", "_subtract", "_eliminate",
           "_window_block", "_window_kernel")
_compiled = False


def _compile() -> None:
    """Compile the kernel with numba (cached on disk) at its first use.

    numba is imported only then, so that importing :mod:`railcorr.track`
    stays light; without numba the kernel runs as plain Python.
    """
    global _compiled
    if _compiled:
        return
    try:
        import numba
    except ImportError:  # pragma: no cover
        pass
    else:
        jit = numba.njit(cache=True, fastmath=True)
        names = globals()
        for name in _KERNEL:
            names[name] = jit(names[name])
    _compiled = True


# --------------------------------------------------------------------------
# The solvers
# --------------------------------------------------------------------------

def solve_pivoted(b: Bands, omega, B, rows=None) -> np.ndarray:
    """Pivoted banded LU (LAPACK ``zgbsv``) of the whole model per frequency.

    Parameters
    ----------
    b : Bands
    omega : array_like, rad/s, (n_f,)
    B : numpy.ndarray, (n, n_rhs)
        Loads.
    rows : array_like of int, optional
        DOFs whose responses are returned (default: all).

    Returns
    -------
    numpy.ndarray, complex, (n_f, len(rows), n_rhs)

    Raises
    ------
    numpy.linalg.LinAlgError
        If the dynamic stiffness is singular at a frequency.
    """
    omega = np.asarray(omega, dtype=float)
    rows = np.arange(b.n) if rows is None else np.asarray(rows, dtype=int)
    G = b.general
    out = np.empty((omega.size, rows.size, B.shape[1]), dtype=complex)
    for j, w in enumerate(omega):
        ab = G[0] + (1j * w) * G[1] - (w * w) * G[2]
        _, _, u, info = lapack.zgbsv(b.kl, b.kl, ab, B.astype(complex),
                                     overwrite_ab=1, overwrite_b=1)
        if info != 0:
            raise np.linalg.LinAlgError(
                f"track dynamic stiffness singular at {w / 2 / np.pi:g} Hz "
                f"(zgbsv info = {info})")
        out[j] = u[rows]
    return out


def solve(b: Bands, omega, B, lo: int, hi: int, rows=None) -> np.ndarray:
    """Responses to loads inside the window of DOFs ``lo .. hi``.

    The fast path (condensation onto the window, compiled), with the
    frequencies whose smallest pivot ratio is below :data:`PIVOT_TOL`
    redone by :func:`solve_pivoted`.

    Parameters
    ----------
    b : Bands
    omega : array_like, rad/s, (n_f,)
    B : numpy.ndarray, (n, n_rhs)
        Loads, zero outside ``lo .. hi``.
    lo, hi : int
        First and last DOF of the window.
    rows : array_like of int, optional
        Window rows (DOF - lo) whose responses are returned (default: all
        ``hi - lo + 1``).

    Returns
    -------
    numpy.ndarray, complex, (n_f, len(rows), n_rhs)
    """
    lo, hi = int(lo), int(hi)
    if not 0 <= lo <= hi < b.n:
        raise ValueError(f"window lo = {lo}, hi = {hi} is outside the DOFs "
                         f"0 .. {b.n - 1}")
    rows = (np.arange(hi - lo + 1) if rows is None
            else np.ascontiguousarray(rows, dtype=np.int64))
    omega = np.ascontiguousarray(omega, dtype=float)
    Bw = np.ascontiguousarray(B[lo:hi + 1], dtype=float)
    block = int(np.clip(_WORK // ((hi - lo + 1) * (b.kl + 1)), 16, _BLOCK))
    _compile()
    ur, ui, ratio = _window_kernel(*b.upper, *b.reverse, b.reach,
                                   b.reach_reverse, omega, lo, hi, Bw,
                                   rows.astype(np.int64), block)
    u = np.moveaxis(ur + 1j * ui, 2, 0)                  # (n_f, rows, n_rhs)
    bad = np.flatnonzero(ratio < PIVOT_TOL)
    if bad.size:
        u[bad] = solve_pivoted(b, omega[bad], B, rows + lo)
    return u
