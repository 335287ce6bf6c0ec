"""The non-steady contact's time step, compiled (numba), and its march.

:func:`transient_step` is one step of one contact of the model of
:mod:`railcorr.contact.transient` (its sections "Time step" and "Energy":
the rigid slip over the step, each node clipped to the traction bound, the
frictional work it leaves); :func:`_march` runs it over a creepage history
for :func:`railcorr.contact.transient.transient_contact`.  The passage
kernel calls :func:`transient_step` in its contact solve
(:mod:`railcorr.passage.transient_solve`).

numba caches a kernel per file; ``import railcorr`` clears the caches
whenever a compiled source changed (:mod:`railcorr._compiled_cache`).
"""

from __future__ import annotations

import math

# compiled with IEEE arithmetic, stated (railcorr._jit): the passage
# kernel's copy and this one round the same; without numba, plain Python
from railcorr._jit import njit as _njit
from railcorr._jit import njit_inline as _njit_inline


@_njit
def _release_all(u_old, u_new, work, flex, dy, h):
    """No contact: every node lets its stored energy go; returns it, J."""
    ny, m = u_old.shape
    energy = 0.0
    for j in range(ny):
        for c in range(m):
            u = u_old[j, c]
            u_new[j, c] = 0.0
            if u != 0.0 and flex > 0.0:
                e = 0.5 * u * u / flex * h * dy
                energy += e
                # the material of node c has moved to node c - 1
                work[max(c - 1, 0)] += e
    return energy


@_njit
def _inside_range(x, m, h, aj):
    """First and last node inside ``(-aj, aj)``; ``hi < lo``: none."""
    x0 = x[0]
    lo = min(max(int(math.floor((-aj - x0) / h)) + 1, 0), m)
    while lo > 0 and x[lo - 1] > -aj:
        lo -= 1
    while lo < m and x[lo] <= -aj:
        lo += 1
    hi = min(max(int(math.ceil((aj - x0) / h)) - 1, -1), m - 1)
    while hi + 1 < m and x[hi + 1] < aj:
        hi += 1
    while hi >= 0 and x[hi] >= aj:
        hi -= 1
    return lo, hi


@_njit
def _add_work(work, es, c0, c1, energy):
    """Add a strip's work per node ``es[c0:c1]`` to ``work`` and its sum
    to ``energy``, in node order."""
    for c in range(c0, c1):
        e = es[c]
        work[c] += e
        energy += e
    return energy


@_njit
def _release(u_old, j, c0, c1, ka, work, energy):
    """Nodes ``c0 <= c < c1`` of strip ``j``, outside the patch: the
    energy stored in the material arriving there (``L q^2 / 2`` times the
    cell's area, ``ka = area / L``) is released to the rail point, added
    to ``work`` and ``energy`` in node order (nodes without any skipped:
    most of them)."""
    for c in range(c0, c1):
        u = u_old[j, c + 1]
        if u != 0.0:
            e = 0.5 * u * u * ka
            work[c] += e
            energy += e
    return energy


@_njit
def _node(u_adv, rigid, b0, b1, inv_flex):
    """One node over one step: new displacement, slip work per area, slipped.

    The node comes from where its bound was ``b0`` to where it is ``b1``
    while the rigid slip ``rigid`` accumulates.  Above ``b0`` it first
    slides down to it.  If the free displacement ends beyond ``b1`` it is
    clipped there; with bound and free displacement linear in time it
    adhered until they met (at ``t``) and slid on the bound from there, at
    the mean of the bound at ``t`` and at the end.
    """
    e = 0.0
    if abs(u_adv) > b0:
        e = 0.5 * (u_adv * u_adv - b0 * b0) * inv_flex
        u_adv = math.copysign(b0, u_adv)
    ut = u_adv + rigid
    if abs(ut) <= b1:
        return ut, e, False
    sg = 1.0 if ut > 0.0 else -1.0
    un = sg * b1
    su = sg * u_adv
    q_hit = su
    if su < b0:
        # su - b0 + t (sg rigid - (b1 - b0)) = 0; the bracket is > 0 here
        t = (b0 - su) / (sg * rigid - (b1 - b0))
        q_hit = b0 + min(t, 1.0) * (b1 - b0)
    e += abs(ut - un) * 0.5 * (q_hit + b1) * inv_flex
    return un, e, True


@_njit
def transient_step(u_old, aux_old, u_new, aux_new, work, sh, es, eta, x,
                   creepage, normal_force, a, b, kc, mu, bookkeeping=True):
    """One time step of the non-steady contact, for one contact (numba).

    Reads the last step's state (``u_old``, ``aux_old``), writes the new
    one (``u_new``, ``aux_new``) and the work per node; O(strips x nodes),
    nothing allocated, the old state untouched, so that a kernel may call
    it within a Newton iteration and swap the buffers once the step is
    accepted (docs/model.md §10, "In the passage").  At fixed state the
    force is piecewise linear in the creepage, with the returned slope.

    Parameters
    ----------
    u_old, u_new : ndarray, shape (n, M), m
        Displacement difference (wheel minus rail) on the nodes at the end
        of the last step / of this step.
    aux_old, aux_new : ndarray, shape (3,)
        ``[creepage, L (m^3/N), strip width (m)]`` of the last / this step.
    work : ndarray, shape (M,), J
        Out: the frictional work received in this step by the rail point at
        each node (slip work and released energy, summed across the
        strips), >= 0.  Node ``c`` at step ``k`` is rail point ``k + c`` of
        a rail-fixed grid ``h`` apart.
    sh : ndarray, shape (n, M)
        Work space, overwritten (the pressure's shape on the nodes).
    es : ndarray, shape (M,)
        Work space, overwritten (a strip's work per node; apart from
        ``sh`` so that the loops vectorise).
    eta : ndarray, shape (n,), -
        Strip centres ``y_j/b`` (:class:`TransientGrid`).
    x : ndarray, shape (M,), m
        Nodes, ascending, ``h = v dt`` apart, covering the patch with a
        node to spare behind it (:class:`TransientGrid`); a patch beyond
        the window is cut at its ends.
    creepage : float, -
        Creepage at the end of the step (interpolated linearly from
        ``aux_old[0]`` over the step).
    normal_force : float, N
        ``N``; <= 0 (or a, b, kc or mu <= 0) is no contact: everything is
        released and the force is zero.
    a, b : float, m
        Semi-axes along and across the rail.
    kc : float, N
        Kalker's linear stiffness ``G a b C11``.
    mu : float, -
        Friction coefficient.
    bookkeeping : bool
        Book the frictional work and write the new state (default).
        False: a trial call, which returns the same force, slope and slip
        force but, in contact, writes no state and no work (``work`` zero,
        ``energy`` 0), at less cost.

    Returns
    -------
    force : float, N
        Force of the rail on the wheel, positive in the direction of travel.
    slope : float, N
        ``dF/dcreepage`` at fixed state and normal force (adhering nodes).
    slip_force : float, N
        Part of the force carried at the friction bound (``dF/dN`` at fixed
        a, b is ``slip_force / N``).
    energy : float, J
        Frictional work of the step over the patch, >= 0 (the dissipation
        rate times dt).
    """
    if not (normal_force > 0.0 and a > 0.0 and b > 0.0 and kc > 0.0
            and mu > 0.0):
        return patch_step(u_old, aux_old, u_new, aux_new, work, sh, es, eta,
                          x, creepage, 0.0, a, b, mu, 0.0, 0.0,
                          bookkeeping)
    shape_sum, flex = patch_shape(sh, eta, x, a, b, kc)
    return patch_step(u_old, aux_old, u_new, aux_new, work, sh, es, eta, x,
                      creepage, normal_force, a, b, mu, shape_sum, flex,
                      bookkeeping)


@_njit_inline
def patch_shape(sh, eta, x, a, b, kc):
    """The patch's geometry on the nodes, for :func:`patch_step`.

    Writes the pressure's shape ``sqrt(a_j^2 - x^2)`` on the nodes into
    ``sh`` (0 outside) and returns its normalisation, with the force's own
    weights (full slip gives mu N), and the strips' flexibility ``L``
    (the exact linear slope): ``(shape_sum, flex)``, both 0 where no node
    is inside the patch.  It depends on ``a``, ``b`` and ``kc`` only, so
    that steps at other creepages and normal forces on the same geometry
    may share it (:func:`patch_step`).
    """
    ny = sh.shape[0]
    m = sh.shape[1]
    h = x[1] - x[0]
    dy = 2.0 * b / ny
    # pass 1: the pressure's shape sqrt(a_j^2 - x^2) on the nodes (0
    # outside), its normalisation with the force's own weights (full slip
    # gives mu N) and the strips' flexibility (the exact linear slope)
    s_sum = 0.0
    shape_sum = 0.0
    for j in range(ny):
        t2 = 1.0 - eta[j] * eta[j]
        s_sum += t2
        aj = a * math.sqrt(t2)
        lo, hi = _inside_range(x, m, h, aj)
        for c in range(m):
            sh[j, c] = 0.0
        if hi < lo:
            continue
        part = 0.0
        for c in range(lo, hi + 1):
            xc = x[c]
            v = math.sqrt(aj * aj - xc * xc)
            sh[j, c] = v
            part += v
        # trapezoidal weights: h inside; the two end nodes' own pieces
        part *= h
        part += sh[j, hi] * (0.5 * (aj - x[hi]) - 0.5 * h)
        part += sh[j, lo] * ((x[lo] + aj) - 0.5 * h)
        shape_sum += part
    shape_sum *= dy / a
    if shape_sum <= 0.0:
        return 0.0, 0.0
    return shape_sum, (4.0 / ny) * s_sum * a * a * b / kc


@_njit_inline
def patch_step(u_old, aux_old, u_new, aux_new, work, sh, es, eta, x,
               creepage, normal_force, a, b, mu, shape_sum, flex,
               bookkeeping=True):
    """:func:`transient_step` on a geometry made by :func:`patch_shape`.

    ``sh``, ``shape_sum`` and ``flex`` are :func:`patch_shape`'s for the
    semi-axes ``a``, ``b`` (and the stiffness it was given); the traction
    bound is ``mu`` times the pressure of ``normal_force`` on that shape
    (``normal_force``, ``shape_sum`` or ``mu`` <= 0: no contact,
    everything released).  At a fixed geometry and state the force is
    piecewise linear in the creepage and in the normal force, with the
    returned slope and slip force (``dF/dN = slip_force / N``).
    Arguments and returns as :func:`transient_step`'s.  Compiled into its
    callers (no call).
    """
    ny = u_old.shape[0]
    m = u_old.shape[1]
    h = x[1] - x[0]
    for c in range(m):
        work[c] = 0.0
    aux_new[0] = creepage
    g0 = aux_old[0]
    dg = creepage - g0
    if not (normal_force > 0.0 and shape_sum > 0.0 and mu > 0.0):
        energy = _release_all(u_old, u_new, work, aux_old[1], aux_old[2], h)
        aux_new[1] = aux_old[1]
        aux_new[2] = aux_old[2]
        return 0.0, 0.0, 0.0, energy
    dy = 2.0 * b / ny
    inv_flex = 1.0 / flex
    aux_new[1] = flex
    aux_new[2] = dy
    # bound of u: L mu p = bscale * sqrt(a_j^2 - x^2)
    bscale = flex * mu * normal_force / shape_sum / a
    area = h * dy
    rigid_full = h * (g0 + 0.5 * dg)     # a whole cell inside the patch
    force = 0.0
    slope = 0.0
    slip = 0.0
    energy = 0.0
    ka = inv_flex * area
    for j in range(ny):
        aj = a * math.sqrt(1.0 - eta[j] * eta[j])
        lo, hi = _inside_range(x, m, h, aj)
        # the work of each node goes to es first, then to work in node
        # order; a trial writes no state
        if hi < lo:         # no node inside: all stored energy released
            if bookkeeping:
                for c in range(m):
                    u_new[j, c] = 0.0
                energy = _release(u_old, j, 0, m - 1, ka, work, energy)
            continue
        if bookkeeping:     # no traction outside the patch
            for c in range(lo):
                u_new[j, c] = 0.0
            for c in range(hi + 1, m):
                u_new[j, c] = 0.0
        # outside the patch and not leaving it in this step: nothing, or
        # stored energy released (the patch moved away from it); the work
        # is added in node order
        if bookkeeping:
            energy = _release(u_old, j, 0, lo - 1, ka, work, energy)
        # the node leaving at the trailing edge: slides to the zero bound
        # beyond the edge
        if lo >= 1 and bookkeeping:
            ell = x[lo] + aj
            tm = 1.0 - 0.5 * ell / h
            un, e, s_ = _node(u_old[j, lo], ell * (g0 + tm * dg),
                              bscale * sh[j, lo], 0.0, inv_flex)
            es[lo - 1] = e * area
        # the first and the last node inside, one by one (their weights
        # and the leading node's part of a step are their own)
        f_sum = 0.0
        s_sum_j = 0.0
        slope_n = 0.0
        for k in range(2 if hi > lo else 1):
            c = lo if k == 0 else hi
            xc = x[c]
            if c < hi:
                ell = h
                tm = 0.5
            else:           # the leading node: inside for part of the step
                ell = min(aj - xc, h)
                tm = 1.0 - 0.5 * ell / h
            b0 = bscale * sh[j, c + 1] if c + 1 < m else 0.0
            u_adv = u_old[j, c + 1] if c + 1 < m else 0.0
            un, e, slipped = _node(u_adv, ell * (g0 + tm * dg), b0,
                                   bscale * sh[j, c], inv_flex)
            # trapezoidal weight over h, as in pass 1
            w = 1.0
            if c == hi:
                w += 0.5 * (aj - xc) / h - 0.5
            if c == lo:
                w += (xc + aj) / h - 0.5
            if bookkeeping:
                u_new[j, c] = un
            f_sum += w * un
            if slipped:
                s_sum_j += w * un
            else:
                slope_n += w * ell * tm
            es[c] = e * area
        # the nodes between: whole cells, weight h (the formulas of _node,
        # inline)
        stuck_sum = 0.0
        if not bookkeeping:     # the force only
            for c in range(lo + 1, hi):
                b1 = bscale * sh[j, c]
                b0 = bscale * sh[j, c + 1]
                ua = min(max(u_old[j, c + 1], -b0), b0)
                ut = ua + rigid_full
                un = min(max(ut, -b1), b1)
                f_sum += un
                if un != ut:
                    s_sum_j += un
                else:
                    stuck_sum += 1.0
            force += f_sum
            slip += s_sum_j
            slope += slope_n + 0.5 * h * stuck_sum
            continue
        for c in range(lo + 1, hi):
            b0 = bscale * sh[j, c + 1]
            b1 = bscale * sh[j, c]
            u_in = u_old[j, c + 1]
            ua = min(max(u_in, -b0), b0)
            ut = ua + rigid_full
            un = min(max(ut, -b1), b1)
            u_new[j, c] = un
            f_sum += un
            # the node came in above its bound: it slid down to it first
            e = 0.0
            if ua != u_in:
                e = 0.5 * (abs(u_in) - abs(ua)) * (abs(u_in) + abs(ua))
            if un != ut:    # slipped: from where the bound was met, at t
                ds = abs(ut - un)
                sg = math.copysign(1.0, ut)
                rise = max(sg * rigid_full - (b1 - b0), 1e-300)
                t = min(max((b0 - sg * ua) / rise, 0.0), 1.0)
                e += ds * 0.5 * (b0 + t * (b1 - b0) + b1)
                s_sum_j += un
            else:
                stuck_sum += 1.0
            es[c] = e * ka
        force += f_sum
        slip += s_sum_j
        slope += slope_n + 0.5 * h * stuck_sum
        energy = _add_work(work, es, max(lo - 1, 0), hi + 1, energy)
        energy = _release(u_old, j, hi + 1, m - 1, ka, work, energy)
    scale = h * dy * inv_flex
    return force * scale, slope * scale, slip * scale, energy


@_njit
def _march(u, aux, u2, aux2, work_row, sh, es, eta, x, creep, n, a, b, kc,
           mu, force, slope, slip, energy, rail_work):
    """Steps of :func:`transient_step` over a history; the rail's work."""
    m = x.size
    for k in range(creep.size):
        f, s, fs, e = transient_step(u, aux, u2, aux2, work_row, sh, es,
                                     eta, x, creep[k], n[k], a[k], b[k],
                                     kc[k], mu)
        force[k] = f
        slope[k] = s
        slip[k] = fs
        energy[k] = e
        for c in range(m):
            rail_work[k + c] += work_row[c]
        u, u2 = u2, u
        aux, aux2 = aux2, aux

