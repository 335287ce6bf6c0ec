"""The rolling wheel over a rough rail: the exact contact geometry.

A rigid wheel of radius ``R`` rolled over a profile ``r(xi)`` (positive
up) with its centre above ``x`` rests at the height

.. math::

    z_c(x) = \\max_{\\xi} \\Big[r(\\xi) + \\sqrt{R^2 - (x - \\xi)^2}\\Big] - R,

the envelope of the circle (docs/model.md §9, "Contact geometry").  The
maximiser ``xi*(x)`` is the contact point.  Where the profile is curved
less sharply than the wheel (``r'' < 1/R``) the contact point moves
smoothly, ``dxi*/dx = 1 / (1 - R r''(xi*))``, and to first order in the
slope ``xi* = x + R r'(x) / (1 - R r''(x))``; the slope of the envelope is
the profile's slope at the contact point, ``z_c'(x) = r'(xi*)``.  Where a
trough is curved more sharply than the wheel (``r'' > 1/R``) the wheel
bridges it: it rests on both flanks at one instant, and the contact point
jumps from the rear flank to the front one, so the rail between is never
touched.  ``xi*`` never decreases: the candidates' slopes in ``x``
increase with ``xi``, so the maximiser can only move forward.

:func:`rolling_envelope` evaluates it for samples on a uniform grid
(vectorised: the maximum over the grid samples within the largest
possible contact shift, then Newton on the profile's 4-point Lagrange
interpolant, the one the passage uses for the slope and curvature).
:func:`sine_bridge_half_width` gives the bridged interval of a sine
analytically.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import optimize

from railcorr import checks

__all__ = ["rolling_envelope", "lagrange4", "sine_bridge_half_width",
           "bridged_gaps", "contact_maps"]


def lagrange4(values, s, dx=1.0):
    """Value, slope and curvature by 4-point (cubic) Lagrange interpolation.

    Parameters
    ----------
    values : numpy.ndarray, shape (m,) or (m, c)
        Samples on a uniform grid of spacing ``dx``.
    s : numpy.ndarray, shape (n,)
        Fractional sample indices, ``1 <= s < m - 2``.
    dx : float
        Grid spacing.

    Returns
    -------
    v, d1, d2 : numpy.ndarray, shape (n,) or (n, c)
        On nodes ``i-1 .. i+2`` around ``i = floor(s)``.  Errors O(dx^4),
        O(dx^3), O(dx^2) for a smooth profile.
    """
    flat = values.ndim == 1
    if flat:
        values = values[:, None]
    s = np.asarray(s, dtype=float)
    i = np.floor(s).astype(np.intp)
    t = (s - i)[:, None]
    nodes = np.stack([values[i - 1], values[i], values[i + 1], values[i + 2]])
    w0 = np.stack([-t * (t - 1) * (t - 2) / 6, (t + 1) * (t - 1) * (t - 2) / 2,
                   -(t + 1) * t * (t - 2) / 2, (t + 1) * t * (t - 1) / 6])
    w1 = np.stack([-(3 * t**2 - 6 * t + 2) / 6, (3 * t**2 - 4 * t - 1) / 2,
                   -(3 * t**2 - 2 * t - 2) / 2, (3 * t**2 - 1) / 6]) / dx
    w2 = np.stack([-(t - 1), 3 * t - 2, -(3 * t - 1), t]) / dx**2
    out = [np.einsum("kna,kn->na", nodes, wk[..., 0]) for wk in (w0, w1, w2)]
    return [o[:, 0] for o in out] if flat else out


def _sag(u, radius):
    """``R - sqrt(R^2 - u^2)``, the circle's rise at offset ``u`` (stable)."""
    return u * u / (radius + np.sqrt(radius * radius - u * u))


def rolling_envelope(r, dx, x, radius, x0=0.0, newton_steps=3):
    """Height of a rolling wheel and its contact point over a profile.

    Parameters
    ----------
    r : array_like, m
        Profile heights (positive up) at ``x0 + dx * arange(r.size)``.
    dx : float, m
        Grid spacing, > 0.
    x : array_like, m
        Positions of the wheel centre; each must lie at least 2 samples
        inside the grid.
    radius : float, m
        Wheel radius ``R``, > 0.
    x0 : float, m
        Position of the first sample.
    newton_steps : int
        Newton iterations on the interpolant from the best grid sample.

    Returns
    -------
    height : numpy.ndarray, m
        ``z_c(x)``: the lift of the wheel centre over its height on a
        smooth rail (the roughness the wheel rides on).
    contact_x : numpy.ndarray, m
        The contact point ``xi*(x)`` (non-decreasing in ``x``).
    slope, curvature : numpy.ndarray, -, 1/m
        ``r'`` and ``r''`` of the interpolated profile at ``xi*``.  By
        construction ``curvature <= 1/R`` up to the interpolation error.
    """
    r = np.asarray(r, dtype=float)
    x = np.asarray(x, dtype=float)
    dx = float(checks.number("dx", dx, 0.0, lo_open=True, unit="m"))
    R = float(checks.number("radius", radius, 0.0, lo_open=True, unit="m"))
    s_x = (x - x0) / dx
    if r.ndim != 1 or r.size < 5:
        raise ValueError(f"r must be 1-D with at least 5 samples, got shape "
                         f"{r.shape}")
    if x.size and (s_x.min() < 2 or s_x.max() > r.size - 3):
        raise ValueError(
            f"wheel positions [{x.min():.4f}, {x.max():.4f}] m must lie 2 "
            f"samples inside the profile grid [{x0:.4f}, "
            f"{x0 + dx * (r.size - 1):.4f}] m")
    # |xi* - x| = R |r'(xi*)| / sqrt(1 + r'^2) <= R max|r'|: the window
    slope_max = float(np.max(np.abs(np.diff(r)))) / dx
    k_max = int(math.ceil(1.05 * R * slope_max / dx)) + 2
    offsets = np.arange(-k_max, k_max + 1)
    ic = np.rint(s_x).astype(np.intp)
    height = np.empty(x.size)
    xi = np.empty(x.size)
    chunk = max(1, 4_000_000 // offsets.size)
    for c0 in range(0, x.size, chunk):
        sl = slice(c0, c0 + chunk)
        idx = np.clip(ic[sl, None] + offsets, 1, r.size - 3)
        u = x[sl, None] - (x0 + dx * idx)
        g = r[idx] - _sag(np.minimum(np.abs(u), 0.999 * R), R)
        best = np.argmax(g, axis=1)
        xi[sl] = x0 + dx * idx[np.arange(idx.shape[0]), best]
    # Newton on g'(xi) = r'(xi) + u / sqrt(R^2 - u^2) = 0, u = x - xi,
    # within one sample of the best grid point (that keeps the branch)
    lo, hi = xi - dx, xi + dx
    for _ in range(int(newton_steps)):
        s = np.clip((xi - x0) / dx, 1.0, r.size - 3.000001)
        _, d1, d2 = lagrange4(r, s, dx)
        u = x - xi
        root = np.sqrt(R * R - u * u)
        h = d1 + u / root
        hp = d2 - R * R / root**3
        step = np.where(hp < 0, -h / np.where(hp < 0, hp, -1.0), 0.0)
        xi = np.clip(xi + step, lo, hi)
    s = np.clip((xi - x0) / dx, 1.0, r.size - 3.000001)
    v, d1, d2 = lagrange4(r, s, dx)
    height[:] = v - _sag(x - xi, R)
    return height, xi, d1, d2


def bridged_gaps(contact_x, max_step):
    """The intervals of rail a contact-point track jumps over.

    Parameters
    ----------
    contact_x : array_like, m
        Contact (or wear) positions at successive instants.
    max_step : float, m
        A move longer than this between two instants is a jump.

    Returns
    -------
    starts, ends : numpy.ndarray, m
        The open intervals ``(contact_x[i], contact_x[i+1])`` jumped over.
    """
    c = np.asarray(contact_x, dtype=float)
    jump = np.flatnonzero(np.diff(c) > max_step)
    return c[jump], c[jump + 1]


def sine_bridge_half_width(amplitude, wavelength, radius):
    """Half-width of the interval a wheel bridges in a sine's trough.

    For ``r = A cos(2 pi x / L)`` with ``A k^2 R > 1`` (troughs sharper than
    the wheel) the wheel centred over a trough touches both flanks at
    ``+-s`` from its bottom, where the flank's slope equals the circle's:
    ``A k sin(k s) = s / sqrt(R^2 - s^2)``.

    Returns
    -------
    float, m
        ``s`` (0 when ``A k^2 R <= 1``: the wheel reaches every bottom).
    """
    A = float(checks.number("amplitude", amplitude, 0.0, unit="m"))
    L = float(checks.number("wavelength", wavelength, 0.0, lo_open=True,
                            unit="m"))
    R = float(checks.number("radius", radius, 0.0, lo_open=True, unit="m"))
    k = 2 * math.pi / L
    if A * k * k * R <= 1.0:
        return 0.0

    def f(s):
        return A * k * math.sin(k * s) - s / math.sqrt(R * R - s * s)

    return float(optimize.brentq(f, 1e-12 / k, math.pi / k))


def contact_maps(r, dx, x, radius, x0=0.0) -> pd.DataFrame:
    """Where each geometry puts the contact (and the wear) of a wheel at ``x``.

    The linearised rule (``Numerics.contact_geometry = "linearised"``,
    the default) puts it at ``x + R r'(x)``, the slope taken at the wheel
    centre; its derivative ``1 + R r''(x)`` is negative on crests curved
    more sharply than the wheel, where the map folds back.  The envelope
    (:func:`rolling_envelope`) puts it at the true contact point
    ``xi*(x)``.  Both on the profile given (no patch filter).

    Parameters
    ----------
    r, dx, x, radius, x0
        As :func:`rolling_envelope`.

    Returns
    -------
    pandas.DataFrame
        Index: the wheel positions ``x`` (m); columns ``profile`` (r at
        ``x``), ``envelope`` (``z_c``), ``linearised contact``,
        ``envelope contact`` (m), ``linearised fold`` (the map moves back
        from the previous position) and ``envelope jump`` (the contact
        point moves over more than 4 samples in one position step).
    """
    r = np.asarray(r, dtype=float)
    x = np.asarray(x, dtype=float)
    height, xi, _, _ = rolling_envelope(r, dx, x, radius, x0)
    v, d1, _ = lagrange4(r, (x - x0) / dx, dx)
    lin = x + float(radius) * d1
    step = np.diff(x, prepend=x[0] - (x[1] - x[0] if x.size > 1 else dx))
    return pd.DataFrame({
        "profile": v, "envelope": height, "linearised contact": lin,
        "envelope contact": xi,
        "linearised fold": np.diff(lin, prepend=-np.inf) < 0,
        "envelope jump": np.diff(xi, prepend=-np.inf) > np.maximum(
            4 * dx, 4 * step)},
        index=pd.Index(x, name="wheel position, m"))
