"""Non-steady longitudinal rolling contact: the patch with memory.

Kalker's simplified theory (the model behind FASTSIM) marched in time, so
that a creepage that changes on the scale of the contact patch is felt with
the patch's memory instead of through the steady creep law of
:mod:`railcorr.contact.creep` applied instant by instant (docs/model.md
section 10, with the derivations of the closed forms of
:mod:`railcorr.contact.transient_theory`).

Model
-----
The surface of wheel and rail is a bed of independent springs: the
longitudinal traction ``q`` that the rail exerts on the wheel (Pa, positive
in the direction of travel) and the displacement difference ``u`` (wheel
minus rail, m) obey ``u = L q`` with one flexibility ``L`` (m^3/N).  A
material point enters the patch at the leading edge with ``u = 0`` and
flows to the trailing edge at the rolling speed ``v``.  Where it adheres
its displacement grows with the rigid slip, ``Du/Dt = v gamma``
(``gamma = (Omega R - v + u_s')/v``, positive in traction, as in
:mod:`railcorr.contact.creep`: the wheel surface runs ahead of the rail's
and drags the springs forward).  The traction is bounded by Coulomb's law,
``|q| <= mu p``, with the Hertz (ellipsoidal) pressure
``p = 3N/(2 pi a b) sqrt(1 - x^2/a^2 - y^2/b^2)``; where the bound is
reached the point slips and ``q = mu p sign(u)``.  ``F = integral q dA``
is the force of the rail on the wheel, with the sign of ``gamma``.

One flexibility, ``L = 8a/(3 G C11)`` for the full ellipse (Kalker), makes
the linear steady slope ``dF/dgamma`` equal Kalker's ``G a b C11``.  On the
grid's strips it is ``L = S a/(G C11)`` with ``S = (4/n) sum(1 - eta_j^2)``
(-> 8/3), so that the slope is exact for any number of strips.

Grid and state
--------------
``n`` strips across the patch at fixed relative positions
``eta_j = y_j/b`` (centres of equal widths ``2b/n``; the strips scale with
``b(t)``), each of half-length ``a_j = a sqrt(1 - eta_j^2)``.  Along the
rail, nodes ``x_c`` fixed in the patch frame, ``h = v dt`` apart, over a
window that covers the largest patch: in one step the material moves from
node ``c + 1`` to node ``c`` exactly (no interpolation, no numerical
diffusion), and a strip is active where ``|x_c| < a_j(t)``.  When a, b or N
change, nothing is remapped: nodes that leave the patch (at the trailing
edge, or ahead of a shrinking leading edge) release their stored energy and
start again from zero, nodes that enter start from zero, and every node is
clipped to the bound of the new pressure.  The state is ``u`` on the nodes,
shape ``(n, M)``, plus ``aux = [creepage, L, strip width]`` of the step it
describes.

Time step
---------
The rigid slip of a step is the creepage interpolated linearly between the
steps (the trapezoidal rule over the step), taken over the part of the
material's path that lies inside the patch (a node that enters or leaves
during the step gets its fraction).  Over the step the node moves from
``x_c + h`` to ``x_c``: its bound goes from ``B0`` to ``B1`` (``L mu p`` at
the two places; 0 outside the patch) while the rigid slip accumulates; the
new displacement is the old plus the rigid slip, clipped to ``B1``.  The
force is the trapezoidal integral of ``q`` over each strip, with ``q = 0``
at the leading edge and ``q`` held constant from the last node to the
trailing edge: exact for the linear steady state.  The pressure is
normalised with the same weights, so that full sliding gives exactly
``mu N``.

Energy
------
Each node carries material of area ``h dy``.  When it slips in a step its
frictional work is the slip times the traction it slips at: with the bound
and the free displacement linear in time over the step, the node adheres
until the free displacement meets the bound (at the time ``t*``, found in
closed form) and slides on the bound from there, so the traction is the
mean of the bound at ``t*`` and at the end.  A node that leaves the patch
slides to the zero bound beyond the edge: its stored energy ``L q^2/2 h dy``
is released (the simplified theory's release at the trailing edge; in real
bodies the traction falls to zero there by slip).  A node above the bound
where it stands (the pressure fell, or the patch shrank) slides down to it
first.  All of it is >= 0.  Summed over the patch it is the dissipation,
whose mean over a period equals the mean of ``v F gamma``; summed across the
strips per node it is the work a rail point receives at that node, which a
kernel adds to a rail-fixed grid of spacing ``h``: node ``c`` at step ``k``
is rail point ``k + c``.

Functions
---------
:func:`transient_grid` and :func:`initial_state` make the grid and a
zero state; :func:`transient_step` (compiled, in
:mod:`railcorr.contact.transient_march`) is one step of one contact;
:func:`transient_contact` runs a creepage history (arrays in, arrays out);
:func:`steady_state` the steady limit; :func:`marched_step` a step in
creepage, and :func:`distance_to_share` reads it; :func:`step_response`,
:func:`harmonic_response` and :func:`relaxation_length` are the simplified
theory's closed forms on the ellipse, which the marched model reproduces
(in :mod:`railcorr.contact.transient_theory`).  Every one of these is
importable from here.

References
----------
.. [1] J. J. Kalker, "A fast algorithm for the simplified theory of rolling
   contact", *Vehicle System Dynamics* 11 (1982) 1-13.
.. [2] J. J. Kalker, *Three-dimensional Elastic Bodies in Rolling Contact*,
   Kluwer, 1990, chapter 3 (simplified theory) and Appendix E.
.. [3] E. A. H. Vollebregt, CONTACT (Apache-2.0), ``src/m_hertz.f90``:
   the flexibilities ``L1 = 8a/(3 C11 G)``; user guide, section "Flexibilities
   of the simplified theory" (elliptical and parabolic traction bounds).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from railcorr import checks
from railcorr.contact._checks import _contact
from railcorr.contact.kalker import kalker_c11
# the compiled step, and the closed forms: importable from here too
from railcorr.contact.transient_march import (_inside_range, _march, _node,
                                              _release_all, patch_shape,
                                              patch_step, transient_step)
from railcorr.contact.transient_theory import (harmonic_response,
                                               relaxation_length,
                                               step_response)
from railcorr.params import Contact

__all__ = ["TransientGrid", "TransientResult", "DEFAULT_STRIPS", "MIN_CELLS",
           "transient_grid", "initial_state", "flexibility",
           "transient_step", "transient_contact", "steady_state",
           "step_response", "harmonic_response", "relaxation_length",
           "marched_step", "distance_to_share"]

#: Strips across the patch of the default grid.
DEFAULT_STRIPS = 12
#: Fewest nodes ``2a / (v dt)`` along the shortest patch a grid accepts.
MIN_CELLS = 8


class TransientGrid(NamedTuple):
    """Grid of the non-steady contact (:func:`transient_grid`).

    Attributes
    ----------
    eta : ndarray, shape (n,), -
        Strip centres ``y_j / b``, equal widths ``2/n`` in ``y/b``.
    x : ndarray, shape (M,), m
        Nodes along the rail in the patch frame, ascending, ``cell`` apart;
        ``x[0] < -a_max - cell`` and ``x[-1] > a_max``.
    cell : float, m
        Node spacing ``h = v dt``: the material moves one node per step.
    speed : float, m/s
        Rolling speed ``v``.
    dt : float, s
        Time step.
    a_max : float, m
        Largest semi-axis along the rail the window covers.
    """

    eta: np.ndarray
    x: np.ndarray
    cell: float
    speed: float
    dt: float
    a_max: float


class TransientResult(NamedTuple):
    """Outputs of :func:`transient_contact`, one value per step.

    Attributes
    ----------
    distance : ndarray, m
        Distance rolled at the end of each step, ``k v dt``.
    force : ndarray, N
        Creep force of the rail on the wheel, positive in the direction of
        travel (sign of the creepage).
    slope : ndarray, N
        ``dF/dgamma`` of the step at fixed state (the adhering nodes).
    slip_force : ndarray, N
        Part of ``force`` carried by nodes at the friction bound.
    dissipation : ndarray, W
        Frictional dissipation rate of the step (slip work and the stored
        energy released where material leaves the patch), >= 0.
    rail_x : ndarray, m
        Rail-fixed points, ``h`` apart, in the frame where the patch centre
        is at ``distance``.
    work : ndarray, J/m
        Frictional work per unit length received by the rail at
        ``rail_x`` over the whole history, >= 0.
    grid : TransientGrid
        The grid used.
    """

    distance: np.ndarray
    force: np.ndarray
    slope: np.ndarray
    slip_force: np.ndarray
    dissipation: np.ndarray
    rail_x: np.ndarray
    work: np.ndarray
    grid: TransientGrid


# --------------------------------------------------------------------------
# Grid and state
# --------------------------------------------------------------------------

def _check_cell(a, speed, dt, where):
    """ValueError unless :data:`MIN_CELLS` cells ``v dt`` fit along ``2a``."""
    h = speed * dt
    if h > 2.0 * a / MIN_CELLS:
        raise ValueError(
            f"dt = {dt:g} s is too long for the patch: a cell v*dt = "
            f"{h:.4g} m is longer than 2a/{MIN_CELLS} = "
            f"{2.0 * a / MIN_CELLS:.4g} m{where}; allowed dt <= "
            f"{2.0 * a / (MIN_CELLS * speed):.4g} s")


def transient_grid(a_max, speed, dt, strips=DEFAULT_STRIPS) -> TransientGrid:
    """Grid of nodes ``v dt`` apart over a window covering the largest patch.

    Parameters
    ----------
    a_max : float, m
        Largest semi-axis along the rail the patch will reach, > 0.
    speed : float, m/s
        Rolling speed ``v``, > 0.
    dt : float, s
        Time step, > 0, with at least :data:`MIN_CELLS` nodes along
        ``2 a_max``: ``v dt <= 2 a_max / MIN_CELLS``.
    strips : int
        Number of strips across the patch, 2 ... 400.

    Returns
    -------
    TransientGrid
        Nodes at ``x_c = (c - c0) h`` (a node at the patch centre), from
        below ``-a_max - h`` to above ``a_max``.
    """
    a_max = checks.number("a_max", a_max, 0.0, lo_open=True, unit="m")
    speed = checks.number("speed", speed, 0.0, lo_open=True, unit="m/s")
    dt = checks.number("dt", dt, 0.0, lo_open=True, unit="s")
    strips = checks.whole("strips", strips, 2, 400)
    h = speed * dt
    _check_cell(a_max, speed, dt, "")
    c0 = int(math.floor(a_max / h)) + 2      # nodes behind the centre
    c1 = int(math.floor(a_max / h)) + 1      # nodes ahead of it
    x = (np.arange(-c0, c1 + 1, dtype=float)) * h
    eta = -1.0 + (2.0 * np.arange(strips) + 1.0) / strips
    return TransientGrid(eta, x, float(h), float(speed), float(dt),
                         float(a_max))


def initial_state(grid: TransientGrid, creepage=0.0):
    """A state without traction: ``u`` zero, ``aux = [creepage, 0, 0]``.

    Parameters
    ----------
    grid : TransientGrid
    creepage : float, -
        Creepage of the step before the first (the start of the first
        step's interpolation).

    Returns
    -------
    u : ndarray, shape (n, M), m
    aux : ndarray, shape (3,)
    """
    creepage = checks.number("creepage", creepage)
    u = np.zeros((grid.eta.size, grid.x.size))
    aux = np.array([float(creepage), 0.0, 0.0])
    return u, aux


def flexibility(a, shear_c11, eta) -> float:
    """Flexibility ``L`` of the grid's strips, m^3/N.

    ``L = S a / (G C11)`` with ``S = (4/n) sum_j (1 - eta_j^2)``: the linear
    steady force of the strips, ``sum_j (2 a_j)^2/(2L) dy gamma``, is then
    exactly ``G a b C11 gamma``.  ``S -> 8/3`` with many strips, Kalker's
    ``L = 8a/(3 G C11)`` of the full ellipse.

    Parameters
    ----------
    a : float, m
        Semi-axis along the rail.
    shear_c11 : float, Pa
        ``G C11``.
    eta : ndarray, -
        Strip centres ``y_j/b``.
    """
    eta = np.asarray(eta, dtype=float)
    s = 4.0 / eta.size * float(np.sum(1.0 - eta * eta))
    return s * float(a) / float(shear_c11)


# --------------------------------------------------------------------------
# Python front end
# --------------------------------------------------------------------------

def _history(name, value, size, unit):
    """A positive number or array per step, of the creepage's length."""
    scalar = np.ndim(value) == 0
    arr = checks.array(name, value, 0.0, lo_open=True, unit=unit)
    if scalar:
        return np.full(size, arr[0])
    if arr.shape != (size,):
        raise ValueError(f"{name} must be a number or an array of the "
                         f"creepage's length {size}, got shape {arr.shape}")
    return arr


def transient_contact(creepage, normal_force, a, b, speed, dt,
                      contact: Contact = Contact(), c11=None,
                      strips=DEFAULT_STRIPS, initial_creepage=None
                      ) -> TransientResult:
    """March a creepage history through the non-steady contact.

    Parameters
    ----------
    creepage : array_like, -
        Creepage ``gamma`` at the end of each step (positive in traction);
        the patch starts without traction.
    normal_force : float or array_like, N
        ``N`` per step, > 0.
    a, b : float or array_like, m
        Semi-axes along and across the rail per step, > 0 (Hertz's, for the
        ``N`` given).
    speed : float, m/s
        Rolling speed ``v``, > 0.
    dt : float, s
        Time step, > 0; ``v dt`` at most ``2 min(a) / MIN_CELLS``.
    contact : Contact
        ``G = E/(2(1+nu))``, ``nu`` (for C11) and ``mu``.
    c11 : float or array_like, -, optional
        Kalker's C11 per step; default :func:`kalker_c11` at ``a/b``.
    strips : int
        Strips across the patch (default :data:`DEFAULT_STRIPS`).
    initial_creepage : float, optional
        Creepage before the first step (default ``creepage[0]``).

    Returns
    -------
    TransientResult
        Force, slope, slip force and dissipation per step; the work per
        unit length received by the rail-fixed points.
    """
    c = _contact(contact)
    gam = checks.array("creepage", creepage)
    size = gam.size
    n = _history("normal_force", normal_force, size, "N")
    aa = _history("a", a, size, "m")
    bb = _history("b", b, size, "m")
    speed = checks.number("speed", speed, 0.0, lo_open=True, unit="m/s")
    dt = checks.number("dt", dt, 0.0, lo_open=True, unit="s")
    h = speed * dt
    _check_cell(float(aa.min()), speed, dt, " at the smallest a")
    grid = transient_grid(float(aa.max()), speed, dt, strips)
    if c11 is None:
        c11v = np.asarray(kalker_c11(aa / bb, c.poisson), dtype=float)
    else:
        c11v = _history("c11", c11, size, "")
    shear = c.youngs_modulus / (2.0 * (1.0 + c.poisson))
    kc = shear * aa * bb * c11v
    g_init = gam[0] if initial_creepage is None else checks.number(
        "initial_creepage", initial_creepage)
    u, aux = initial_state(grid, g_init)
    u2, aux2 = np.zeros_like(u), np.zeros_like(aux)
    m = grid.x.size
    force, slope, slip, energy = (np.zeros(size) for _ in range(4))
    rail_work = np.zeros(size + m - 1)
    _march(u, aux, u2, aux2, np.zeros(m), np.zeros_like(u), np.zeros(m),
           grid.eta, grid.x, gam, n, aa, bb, kc, float(c.friction), force,
           slope, slip, energy, rail_work)
    distance = np.arange(size) * h
    rail_x = grid.x[0] + np.arange(size + m - 1) * h
    return TransientResult(distance, force, slope, slip, energy / dt, rail_x,
                           rail_work / h, grid)


def steady_state(creepage, normal_force, a, b, contact: Contact = Contact(),
                 c11=None, strips=DEFAULT_STRIPS, cells=200):
    """Steady rolling of the non-steady model at a constant creepage.

    Marches the constant creepage over the patch length and a few cells
    more (the simplified theory forgets everything after ``2a``) on a grid
    of ``cells`` nodes along ``2a``; the result does not depend on the
    speed.

    Parameters
    ----------
    creepage : float or array_like, -
        Constant creepage(s).
    normal_force, a, b : float, N, m, m
        Normal force and semi-axes, > 0.
    contact, c11, strips
        As :func:`transient_contact`.
    cells : int
        Nodes along ``2a``, >= :data:`MIN_CELLS`.

    Returns
    -------
    force : float or ndarray, N
        Steady creep force.
    dissipation : float or ndarray, N
        Steady dissipation over the speed (W per m/s): equals
        ``F gamma`` when the energy balances.
    """
    cells = checks.whole("cells", cells, MIN_CELLS, 100_000)
    a = checks.number("a", a, 0.0, lo_open=True, unit="m")
    gam = np.atleast_1d(np.asarray(creepage, dtype=float))
    dt = 2.0 * a / cells           # speed 1 m/s: a cell is dt long
    steps = cells + 4
    forces = np.empty(gam.size)
    diss = np.empty(gam.size)
    for i, g in enumerate(gam):
        r = transient_contact(np.full(steps, g), normal_force, a, b, 1.0,
                              dt, contact, c11, strips)
        forces[i] = r.force[-1]
        diss[i] = r.dissipation[-1]
    if np.ndim(creepage) == 0:
        return float(forces[0]), float(diss[0])
    return forces, diss


def marched_step(creepage, normal_force, a, b, speed,
                 contact: Contact = Contact(), cells: int = 100,
                 strips=DEFAULT_STRIPS):
    """A step in creepage marched through the non-steady contact.

    The creepage rises from 0 to ``creepage`` over one time step (the
    sixth) and then stays; ``cells`` nodes span the patch length ``2a``
    (``v dt = 2a / cells``) and the run rolls ``6a``.  In the linear regime
    the force follows :func:`step_response`; near saturation it settles
    sooner, as the slip zone spreads over the patch.

    Parameters
    ----------
    creepage : float, -
        Creepage after the step, > 0.
    normal_force : float, N
        ``N``, > 0.
    a, b : float, m
        Semi-axes of the patch along and across the rail, > 0.
    speed : float, m/s
        Rolling speed, > 0.
    contact : Contact
        As :func:`transient_contact`.
    cells : int
        Nodes along ``2a``, at least :data:`MIN_CELLS`.
    strips : int
        Strips across the patch.

    Returns
    -------
    distance : ndarray, m
        Distance rolled since the middle of the ramp (0 before it).
    force : ndarray, N
        The creep force at the end of each step.
    """
    creepage = checks.number("creepage", creepage, 0.0, lo_open=True)
    a = checks.number("a", a, 0.0, lo_open=True, unit="m")
    speed = checks.number("speed", speed, 0.0, lo_open=True, unit="m/s")
    cells = checks.number("cells", cells, MIN_CELLS)
    if int(cells) != cells:
        raise ValueError(f"cells = {cells!r} must be a whole number "
                         f"(allowed: >= {MIN_CELLS})")
    cells = int(cells)
    dt = 2.0 * a / cells / speed
    lead = 5
    gam = np.zeros(3 * cells)
    gam[lead:] = creepage
    run = transient_contact(gam, normal_force, a, b, speed, dt, contact,
                            strips=strips)
    h = speed * dt
    distance = np.maximum((np.arange(gam.size) - lead) * h + 0.5 * h, 0.0)
    return distance, np.asarray(run.force, dtype=float)


def distance_to_share(distance, force, share):
    """First distance at which ``force`` reaches ``share`` of its last value.

    Linear interpolation between the samples, as a reading of a step
    response (:func:`marched_step`).

    Parameters
    ----------
    distance, force : array_like
        Samples in order of ``distance``; ``force`` rises to its last value.
    share : float, -
        In (0, 1].

    Returns
    -------
    float
        In the unit of ``distance``; NaN if the force never reaches it.
    """
    share = checks.number("share", share, 0.0, 1.0, lo_open=True)
    d = np.asarray(distance, dtype=float)
    f = np.asarray(force, dtype=float)
    if d.shape != f.shape or d.ndim != 1 or d.size < 2:
        raise ValueError("distance and force must be 1-d arrays of the same "
                         f"length >= 2 (got shapes {d.shape} and {f.shape})")
    f = f / f[-1]
    hit = np.flatnonzero(f >= share)
    if hit.size == 0:
        return math.nan
    i = int(hit[0])
    if i == 0:
        return float(d[0])
    return float(d[i - 1] + (share - f[i - 1]) / (f[i] - f[i - 1])
                 * (d[i] - d[i - 1]))
