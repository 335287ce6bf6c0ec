"""The non-steady longitudinal contact (railcorr.contact.transient).

Kalker's simplified theory marched in time against its own closed forms
(steady slope, step response, harmonic response, relaxation length), the
steady Shen-Hedrick-Elkins law, the energy balance, the rail's work, grid
convergence and the input checks.  docs/model.md section 10 derives the
closed forms; docs/validation.md lists these tests with their tolerances.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from railcorr import params
from railcorr.contact import creep_force, hertz, kalker_c11, shear_modulus
from railcorr.contact import transient as tr
from railcorr.params import Contact

CONTACT = Contact()
N0 = 100e3                  # N
A0, B0 = 7.3e-3, 5.4e-3     # m, the default wheel/rail patch at 100 kN
V = 30.0                    # m/s
MU_N = CONTACT.friction * N0
KC = shear_modulus(CONTACT) * A0 * B0 * float(kalker_c11(A0 / B0, 0.3))
LINEAR = Contact(friction=2.0)      # slip only in a sliver: linear regime


def creepage_for(beta):
    """Creepage whose Kalker linear force is ``beta`` mu N."""
    return beta * MU_N / KC


def dt_for(cells, a=A0):
    """Time step that puts ``cells`` nodes along 2a at speed V."""
    return 2.0 * a / cells / V


def harmonic_run(two_a_over_lambda, g0, g1, cells=60, strips=None,
                 contact=LINEAR, periods=3):
    """gamma0 + gamma1 cos(k x) after the patch has forgotten its start.

    Returns the wavenumber, the distances and creepages of whole periods
    at the end, and the run.
    """
    lam = 2.0 * A0 / two_a_over_lambda
    k = 2.0 * math.pi / lam
    per = max(int(math.ceil(lam / (2.0 * A0 / cells))), 40)
    h = lam / per                      # a whole number of steps a period
    n = int(math.ceil(2.0 * A0 / h)) + 2 + (periods + 1) * per
    x = np.arange(n) * h
    gam = g0 + g1 * np.cos(k * x)
    r = tr.transient_contact(gam, N0, A0, B0, V, h / V, contact,
                             strips=strips or tr.DEFAULT_STRIPS)
    tail = slice(n - periods * per, n)
    return k, x[tail], gam[tail], r, tail


# --------------------------------------------------------------------------
# (a) Steady limit
# --------------------------------------------------------------------------

@pytest.mark.parametrize("cells", [20, 50, 200])
@pytest.mark.parametrize("strips", [12, 16, 20])
def test_small_creepage_slope_is_kalker(cells, strips):
    """dF/dgamma -> G a b C11: the flexibility is chosen for it (1 %)."""
    g = creepage_for(1e-4)
    f, _ = tr.steady_state(g, N0, A0, B0, CONTACT, strips=strips,
                           cells=cells)
    assert f / (KC * g) == pytest.approx(1.0, rel=0.01)


def test_flexibility_tends_to_kalkers():
    """L = S a/(G C11) on the strips, S -> 8/3: Kalker's 8a/(3 G C11)."""
    gc = shear_modulus(CONTACT) * 4.3
    for n, tol in ((16, 2e-3), (200, 2e-5)):
        eta = tr.transient_grid(A0, V, 1e-5, n).eta
        assert tr.flexibility(A0, gc, eta) == pytest.approx(
            8.0 * A0 / (3.0 * gc), rel=tol)


def test_saturates_at_mu_n():
    """Full sliding carries exactly mu N (pressure normalised on the grid)."""
    for beta, tol in ((30.0, 2e-3), (1e3, 1e-12)):
        f, _ = tr.steady_state(creepage_for(beta), N0, A0, B0, CONTACT)
        assert f == pytest.approx(MU_N, rel=tol)
    f, _ = tr.steady_state(-creepage_for(1e3), N0, A0, B0, CONTACT)
    assert f == pytest.approx(-MU_N, rel=1e-12)


def test_steady_curve_against_shen_hedrick_elkins():
    """The steady creep curve next to railcorr's SHE law, 0 < F_lin <= 3 mu N.

    Measured: largest difference 0.0397 mu N at F_lin = 0.70 mu N (the
    simplified theory with the Hertz bound above SHE there, below it from
    F_lin = 1.41 mu N); the test allows 0.045 mu N.  The curve rises
    monotonically and stays below mu N.
    """
    beta = np.linspace(0.02, 3.0, 76)
    g = creepage_for(beta)
    f, _ = tr.steady_state(g, N0, A0, B0, CONTACT, cells=100)
    she = creep_force(g, N0, A0, B0, CONTACT)
    diff = (f - she) / MU_N
    assert np.abs(diff).max() < 0.045
    assert 0.035 < diff.max()           # the difference is real, not noise
    assert np.all(np.diff(f) > 0.0) and f.max() < MU_N


@pytest.mark.parametrize("beta", [1e-4, 0.5, 1.0, 3.0, 1e3])
@pytest.mark.parametrize("cells", [25, 50, 200])
def test_steady_dissipation_is_power(beta, cells):
    """Steady rolling: the dissipation equals v F gamma (2 %; measured
    0.57 % at most, 25 cells)."""
    g = creepage_for(beta)
    f, d = tr.steady_state(g, N0, A0, B0, CONTACT, cells=cells)
    assert d == pytest.approx(f * g, rel=0.02)


# --------------------------------------------------------------------------
# (b) Step response
# --------------------------------------------------------------------------

def test_step_response_closed_form_distances():
    """The closed form: 63 %, 90 %, 99 % after 0.681a, 1.229a, 1.696a."""
    a = 1.0
    for frac, dist in ((1 - math.exp(-1), 0.684), (0.63, 0.681),
                       (0.90, 1.229), (0.99, 1.696)):
        s = brentq(lambda s: tr.step_response(s, a) - frac, 1e-9, 2.0)
        assert s == pytest.approx(dist, abs=1e-3)
    assert tr.step_response(0.0, a) == 0.0
    assert tr.step_response([2.0, 5.0], a) == pytest.approx([1.0, 1.0])
    # the first metres: F/F_inf = 3 pi s/(8a), the strips' sum of 2 a_j s
    assert tr.step_response(1e-6, a) == pytest.approx(
        3 * math.pi * 1e-6 / 8, rel=1e-5)


@pytest.mark.parametrize("cells", [25, 50, 100])
def test_step_response_marched_against_closed_form(cells):
    """A small step in creepage: the marched force follows the closed form
    within 0.005 of its change (measured 0.0022), and reaches 63/90 %
    within 0.01a of 0.681a/1.229a, 99 % within 0.02a of 1.696a (where the
    curve is flat, 0.002 of force error moves it by 0.02a; measured 1.707a
    at 25 nodes)."""
    dt = dt_for(cells)
    h = V * dt
    n = 3 * cells
    gam = np.zeros(n)
    gam[5:] = 1e-5
    r = tr.transient_contact(gam, N0, A0, B0, V, dt, LINEAR)
    f = r.force / (KC * 1e-5)
    # the creepage ramps over step 5: the step sits at its middle
    s = np.maximum((np.arange(n) - 5) * h + 0.5 * h, 0.0)
    assert np.abs(f - tr.step_response(s, A0)).max() < 0.005
    for frac, dist, tol in ((0.63, 0.681, 0.01), (0.90, 1.229, 0.01),
                            (0.99, 1.696, 0.02)):
        i = int(np.argmax(f >= frac))
        at = s[i - 1] + (frac - f[i - 1]) / (f[i] - f[i - 1]) * h
        assert at / A0 == pytest.approx(dist, abs=tol)


# --------------------------------------------------------------------------
# (c) Harmonic response and relaxation length
# --------------------------------------------------------------------------

@pytest.mark.parametrize("ratio", [0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5])
def test_harmonic_response_marched_against_closed_form(ratio):
    """gamma1 cos(kx), 2a/lambda = 0.1 ... 1.5: |F1/gamma1| within 0.2 dB
    and its phase within 2 degrees of the closed form (measured at most
    0.076 dB and 0.46 degrees, default 12 strips, >= 60 nodes along 2a)."""
    g1 = 1e-5
    k, x, _, r, tail = harmonic_run(ratio, 0.0, g1)
    f1 = 2.0 * np.mean(r.force[tail] * np.exp(-1j * k * x)) / (KC * g1)
    ref = tr.harmonic_response(k, A0)
    assert 20 * math.log10(abs(f1) / abs(ref)) == pytest.approx(0, abs=0.2)
    lag = math.degrees(np.angle(f1 / ref))
    assert lag == pytest.approx(0.0, abs=2.0)


def test_harmonic_closed_form_limits():
    """1 at k -> 0; the lag's slope is 3 pi a/16 = 0.589 a, below a; the
    series and the Bessel-Struve form agree where they meet; the magnitude
    falls (0.40 at 2a/lambda = 1, i.e. -7.9 dB; phase lag 83 degrees)."""
    a = A0
    sigma = tr.relaxation_length(a)
    assert sigma == pytest.approx(3 * math.pi * a / 16, rel=1e-15)
    assert sigma / a == pytest.approx(0.589, abs=1e-3) and sigma < a
    for ka in (1e-3, 1e-2):
        h = tr.harmonic_response(ka / a, a)
        assert -h.imag / (ka / a) == pytest.approx(sigma, rel=2 * ka)
    # the two branches at z = 2ka = 1e-4
    k = 0.5e-4 / a
    assert tr.harmonic_response(k * (1 - 1e-9), a) == pytest.approx(
        tr.harmonic_response(k * (1 + 1e-9), a), rel=1e-9)
    h1 = tr.harmonic_response(2 * math.pi / (2 * a), a)   # 2a/lambda = 1
    assert abs(h1) == pytest.approx(0.403, abs=1e-3)
    assert -math.degrees(np.angle(h1)) == pytest.approx(83.0, abs=0.1)


def test_marched_relaxation_length():
    """At 2a/lambda = 0.05 the marched model lags by k 3 pi a/16 (2 %)."""
    g1 = 1e-5
    k, x, _, r, tail = harmonic_run(0.05, 0.0, g1, cells=60)
    f1 = 2.0 * np.mean(r.force[tail] * np.exp(-1j * k * x)) / (KC * g1)
    lag = -np.angle(f1) / k
    assert lag == pytest.approx(tr.relaxation_length(A0), rel=0.02)


# --------------------------------------------------------------------------
# (d) Energy, and the rail's work
# --------------------------------------------------------------------------

@pytest.mark.parametrize("g0,g1", [(0.0, 0.05), (0.3, 0.2), (0.6, 0.5),
                                   (1.0, 0.8), (0.2, 0.6), (0.0, 1.0)])
@pytest.mark.parametrize("ratio", [0.36, 0.73])
@pytest.mark.parametrize("cells", [25, 60])
def test_energy_over_a_period(g0, g1, ratio, cells):
    """Over whole periods mean(v F gamma) = mean(dissipation) within 2 %
    (measured 1.06 % at most, 25 nodes along 2a): linear, partial slip, and
    creepage reversing its sign (g1 > g0).  Creepages in units of
    mu N/(G a b C11); 2a/lambda = 0.36, 0.73 (40 and 20 mm at 2a = 14.6 mm).
    """
    gs = creepage_for(1.0)
    _, _, gam, r, tail = harmonic_run(ratio, g0 * gs, g1 * gs, cells=cells,
                                      contact=CONTACT)
    power = np.mean(V * r.force[tail] * gam)
    assert np.mean(r.dissipation[tail]) == pytest.approx(power, rel=0.02)
    assert (r.dissipation >= 0).all() and (r.work >= 0).all()


def test_rail_work_sums_to_the_dissipation_and_is_never_negative():
    """The rail's work per length adds up to the dissipation over the run
    (rel. 1e-12); >= 0 everywhere, the creepage reversing its sign; where
    the patch passed in steady rolling it is F gamma per metre (2 %)."""
    gs = creepage_for(1.0)
    x_end = 0.3
    dt = dt_for(50)
    n = int(x_end / (V * dt))
    x = np.arange(n) * V * dt
    gam = gs * (0.1 + 0.8 * np.cos(2 * math.pi * x / 0.02))
    r = tr.transient_contact(gam, N0, A0, B0, V, dt, CONTACT)
    h = r.grid.cell
    assert np.sum(r.work) * h == pytest.approx(
        np.sum(r.dissipation) * dt, rel=1e-12)
    assert (r.work >= 0).all() and (gam < 0).any()
    assert r.rail_x.size == r.work.size and np.allclose(np.diff(r.rail_x), h)
    # steady: constant creepage, patch fully passed over the middle points
    g = gs * 0.5
    r = tr.transient_contact(np.full(n, g), N0, A0, B0, V, dt, CONTACT)
    mid = (r.rail_x > 2 * A0 + 0.01) & (r.rail_x < x_end - 2 * A0 - 0.01)
    assert np.mean(r.work[mid]) == pytest.approx(r.force[-1] * g, rel=0.02)


def test_loss_of_contact_releases_the_stored_energy():
    """A step without contact: no force, the stored energy (L q^2/2 over
    the patch) released into the rail's work; the patch starts again."""
    gs = creepage_for(0.2)
    dt = dt_for(40)
    n = 200
    gam = np.full(n, gs)
    grid = tr.transient_grid(A0, V, dt)
    u, aux = tr.initial_state(grid, gs)
    u2, aux2 = np.zeros_like(u), np.zeros_like(aux)
    work = np.zeros(grid.x.size)
    sh, es = np.zeros_like(u), np.zeros(grid.x.size)
    args = (grid.eta, grid.x)
    for k in range(n):
        tr.transient_step(u, aux, u2, aux2, work, sh, es, *args, gam[k], N0,
                          A0, B0, KC, CONTACT.friction)
        u, u2, aux, aux2 = u2, u, aux2, aux
    stored = 0.5 * np.sum(u * u) / aux[1] * grid.cell * aux[2]
    out = tr.transient_step(u, aux, u2, aux2, work, sh, es, *args, gs, 0.0,
                            0.0, 0.0, 0.0, CONTACT.friction)
    assert out[0] == 0.0 and out[1] == 0.0
    assert out[3] == pytest.approx(stored, rel=1e-12)
    assert np.sum(work) == pytest.approx(stored, rel=1e-12)
    assert not u2.any()


# --------------------------------------------------------------------------
# The step as a kernel calls it
# --------------------------------------------------------------------------

def _state_after(steps, gam):
    dt = dt_for(40)
    grid = tr.transient_grid(A0, V, dt)
    u, aux = tr.initial_state(grid, gam)
    u2, aux2 = np.zeros_like(u), np.zeros_like(aux)
    bufs = (np.zeros(grid.x.size), np.zeros_like(u), np.zeros(grid.x.size))
    for _ in range(steps):
        tr.transient_step(u, aux, u2, aux2, *bufs, grid.eta, grid.x, gam,
                          N0, A0, B0, KC, CONTACT.friction)
        u, u2, aux, aux2 = u2, u, aux2, aux
    return grid, u, aux, bufs


def test_trial_steps_leave_the_old_state_and_slope_is_the_derivative():
    """Trial calls (a Newton iteration) leave the old state untouched and
    repeat exactly; the returned slope is dF/dgamma at fixed state
    (central difference, rel. 1e-6, in adhesion and with slip)."""
    for beta in (0.05, 1.0):
        g = creepage_for(beta)
        grid, u, aux, bufs = _state_after(60, g)
        u0, aux0 = u.copy(), aux.copy()
        un, auxn = np.zeros_like(u), np.zeros_like(aux)

        def trial(gam):
            return tr.transient_step(u, aux, un, auxn, *bufs, grid.eta,
                                     grid.x, gam, N0, A0, B0, KC,
                                     CONTACT.friction)
        first = trial(g)
        assert trial(g) == first
        assert np.array_equal(u, u0) and np.array_equal(aux, aux0)
        dg = 1e-6 * g
        fd = (trial(g + dg)[0] - trial(g - dg)[0]) / (2 * dg)
        assert first[1] == pytest.approx(fd, rel=1e-6)
        assert first[1] > 0.0
        # slip force: dF/dN at fixed a, b and state is slip_force / N
        assert 0.0 <= first[2] <= first[0]


def test_patch_step_on_its_shape_is_the_step_and_a_trial_its_force():
    """transient_step is patch_shape then patch_step, bit for bit (state,
    work, returns); on that geometry a trial call returns the booked
    call's force, slope and slip force bit for bit and writes neither
    state nor work, and the force is piecewise linear in N at fixed
    geometry: F(N + dN) - F(N) = dN slip_force / N while no node changes
    between adhesion and slip (within 1e-9 of F)."""
    for beta in (0.05, 1.0):
        g = creepage_for(beta)
        grid, u, aux, (work, sh, es) = _state_after(60, g)
        un, auxn = np.zeros_like(u), np.zeros_like(aux)
        ref = tr.transient_step(u, aux, un, auxn, work, sh, es, grid.eta,
                                grid.x, g, N0, A0, B0, KC, CONTACT.friction)
        ref_state, ref_work = un.copy(), work.copy()
        shape = tr.patch_shape(sh, grid.eta, grid.x, A0, B0, KC)

        def call(n, book):
            un.fill(7.0)
            return tr.patch_step(u, aux, un, auxn, work, sh, es, grid.eta,
                                 grid.x, g, n, A0, B0, CONTACT.friction,
                                 *shape, book)
        assert call(N0, True) == ref
        assert np.array_equal(un, ref_state)
        assert np.array_equal(work, ref_work)
        trial = call(N0, False)
        assert trial[:3] == ref[:3] and trial[3] == 0.0
        assert (un == 7.0).all() and not work.any()
        dn = 1e-7 * N0
        up = call(N0 + dn, False)
        assert up[0] - ref[0] == pytest.approx(dn * ref[2] / N0, rel=1e-6,
                                               abs=1e-9 * ref[0])


def test_odd_in_the_creepage():
    """F(-gamma) = -F(gamma); the dissipation and the rail's work are even."""
    gs = creepage_for(1.0)
    dt = dt_for(40)
    x = np.arange(400) * V * dt
    gam = gs * (0.3 + 0.5 * np.cos(2 * math.pi * x / 0.03))
    r1 = tr.transient_contact(gam, N0, A0, B0, V, dt, CONTACT)
    r2 = tr.transient_contact(-gam, N0, A0, B0, V, dt, CONTACT)
    assert np.allclose(r2.force, -r1.force, rtol=1e-12, atol=0)
    assert np.allclose(r2.dissipation, r1.dissipation, rtol=1e-12, atol=0)
    assert np.allclose(r2.work, r1.work, rtol=1e-12, atol=0)


def test_a_slowly_varying_load_is_followed_quasi_statically():
    """N, a, b varying over 100 patch lengths (a, b ~ N^(1/3), +-20 % in N):
    the force follows the steady force at the instantaneous load (1 %),
    the dissipation stays >= 0."""
    gs = creepage_for(0.6)
    dt = dt_for(40, a=A0 * 0.8 ** (1 / 3))
    h = V * dt
    n = int(1.5 / h)
    x = np.arange(n) * h
    load = N0 * (1 + 0.2 * np.sin(2 * math.pi * x / (100 * 2 * A0)))
    s = (load / N0) ** (1 / 3)
    r = tr.transient_contact(np.full(n, gs), load, A0 * s, B0 * s, V, dt,
                             CONTACT)
    pick = np.arange(n // 4, n, n // 16)
    steady = [tr.steady_state(gs, load[i], A0 * s[i], B0 * s[i], CONTACT,
                              cells=40)[0] for i in pick]
    assert r.force[pick] == pytest.approx(np.array(steady), rel=0.01)
    assert (r.dissipation >= 0).all()


# --------------------------------------------------------------------------
# Grid convergence
# --------------------------------------------------------------------------

def test_grid_convergence():
    """Refining the cells (25 ... 400 along 2a, 12 strips) and the strips
    (8 ... 64): the steady force with slip (F_lin = mu N) converges to
    1e-4 mu N (errors against 400 cells: 9.9e-4, 2.8e-4, 1.0e-4 mu N at 50,
    100, 200), the energy error 1 - D/(F gamma) falls with every doubling
    (0.40, 0.30, 0.097, 0.042, 0.012 %), and the strips change F by
    < 2e-4 mu N (measured 1.2e-4)."""
    g = creepage_for(1.0)
    cells = [50, 100, 200, 400]
    res = [tr.steady_state(g, N0, A0, B0, CONTACT, cells=c) for c in
           [25] + cells]
    f = np.array([r[0] for r in res]) / MU_N
    err = np.abs(f[1:-1] - f[-1])
    assert err[0] > err[1] > err[2] and err[2] < 2e-4
    energy = np.array([abs(1 - r[1] / (r[0] * g)) for r in res])
    assert np.all(np.diff(energy) < 0) and energy[-1] < 3e-4
    fs = [tr.steady_state(g, N0, A0, B0, CONTACT, cells=200, strips=n)[0]
          for n in (8, 16, 32, 64)]
    assert np.ptp(fs) / MU_N < 2e-4


# --------------------------------------------------------------------------
# Input checks
# --------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs,match", [
    (dict(normal_force=0.0), r"normal_force\[0\] = 0.0 N is outside the "
                             r"allowed range \(0, inf\) N"),
    (dict(a=[A0, -1e-3]), r"a\[1\] = -0.001 m is outside the allowed range"),
    (dict(b=0.0), r"b\[0\] = 0.0 m is outside"),
    (dict(speed=0.0), r"speed = 0.0 m/s is outside the allowed range \(0, "),
    (dict(dt=-1e-5), r"dt = -1e-05 s is outside the allowed range \(0, "),
    (dict(dt=1e-3), r"dt = 0.001 s is too long for the patch.*allowed dt "
                    r"<= 6.083e-05 s"),
    (dict(strips=1), r"strips = 1 is outside the allowed range \[2, 400\]"),
    (dict(creepage=[0.0, math.nan]), r"creepage\[1\] = nan is outside"),
    (dict(normal_force=[N0] * 3), "normal_force must be a number or an "
                                  "array of the creepage's length 2"),
    (dict(c11=-4.0), r"c11\[0\] = -4.0 is outside the allowed range"),
])
def test_input_checks_name_the_parameter(kwargs, match):
    args = dict(creepage=[0.0, 1e-3], normal_force=N0, a=A0, b=B0,
                speed=V, dt=1e-5, contact=CONTACT)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        tr.transient_contact(**args)


def test_contact_parameters_are_checked_by_contact():
    """mu and E outside their ranges are refused by Contact, naming them."""
    with pytest.raises(ValueError, match="friction"):
        Contact(friction=0.0)
    with pytest.raises(ValueError, match="youngs_modulus"):
        Contact(youngs_modulus=-1.0)


def test_grid_checks():
    with pytest.raises(ValueError, match=r"a_max = 0.0 m is outside"):
        tr.transient_grid(0.0, V, 1e-5)
    with pytest.raises(ValueError, match="too long for the patch"):
        tr.transient_grid(1e-3, V, 1e-5)
    grid = tr.transient_grid(A0, V, 1e-5)
    assert grid.x[0] < -A0 - grid.cell and grid.x[-1] > A0
    assert np.allclose(np.diff(grid.x), grid.cell, rtol=0, atol=1e-15)
    assert grid.eta.size == tr.DEFAULT_STRIPS
    with pytest.raises(ValueError, match=r"distance\[1\] = -1.0 m is outside"):
        tr.step_response([0.0, -1.0], A0)
    with pytest.raises(ValueError, match=r"wavenumber\[0\] = 0.0 rad/m is "):
        tr.harmonic_response(0.0, A0)


# --- the marched step and its reading (notebook 09, its solutions) ---------

def _patch(load=100e3):
    h = hertz(load, 0.475, params.CONTACT)
    return float(h.a), float(h.b)


def test_marched_step_follows_the_closed_form_in_the_linear_regime():
    """At small creepage the marched force over its steady value lies on
    step_response (the discretisation of 100 nodes along 2a: 1 %)."""
    a, b = _patch()
    s, f = tr.marched_step(1e-5, 100e3, a, b, 36.1, params.CONTACT)
    inside = s > 0
    np.testing.assert_allclose(f[inside] / f[-1], tr.step_response(s[inside], a),
                               atol=0.01)
    for share, want in ((0.63, 0.681), (0.90, 1.229), (0.99, 1.696)):
        assert tr.distance_to_share(s, f, share) / a == pytest.approx(want, abs=0.01)


def test_a_saturated_step_settles_sooner():
    a, b = _patch()
    lin = tr.marched_step(1e-5, 100e3, a, b, 36.1, params.CONTACT)
    sat = tr.marched_step(2e-3, 100e3, a, b, 36.1, params.CONTACT)
    assert sat[1][-1] > 0.5 * params.CONTACT.friction * 100e3
    assert tr.distance_to_share(*sat, 0.63) < 0.9 * tr.distance_to_share(*lin, 0.63)


def test_distance_to_share_interpolates_and_checks_its_input():
    d = np.array([0.0, 1.0, 2.0, 3.0])
    assert tr.distance_to_share(d, [0.0, 1.0, 2.0, 4.0], 0.75) == pytest.approx(2.5)
    assert tr.distance_to_share(d, [1.0, 1.0, 1.0, 1.0], 0.5) == 0.0
    with pytest.raises(ValueError, match="share"):
        tr.distance_to_share(d, d, 1.5)
    with pytest.raises(ValueError, match="same length"):
        tr.distance_to_share(d, d[:2], 0.5)
    with pytest.raises(ValueError, match="cells"):
        tr.marched_step(1e-5, 100e3, *_patch(), 36.1, cells=4)
