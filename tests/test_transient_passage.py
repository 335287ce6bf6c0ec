"""The patch with memory in the passage (Model.tangential_contact).

Checks (docs/validation.md): the steady path is unchanged by the option;
the passage diagnostics of the creepage (steps with gamma < 0, variance
below 4a) against signals of known shares;
(e) the transient wear spectrum converges when the patch grid and the time
step are halved; (f) at the long waves (63-100 mm) it keeps the steady
model's shape; on a smooth rail the mean creep force is the steady model's
and the wear is Eq. (8)'s; the wear is >= 0; the passage is deterministic;
the rail-fixed work goes to the wear grid conservatively.
"""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from railcorr import cache, params, passage
from railcorr import roughness as rough
from railcorr import wear as wr
from railcorr.contact import creep_force as she
from railcorr.contact.transient import transient_step
from railcorr.passage import fast, kernel
from railcorr.passage.settings import PASSAGE_STRIPS

TRACK = dataclasses.replace(params.SILENT_TRACK, n_bays=20)
WHEEL = params.ICM3_PASSENGER
SHORT = passage.Numerics(evaluated_bays=4)
TRANSIENT = passage.Model(tangential_contact="transient")


def _rough(seed=3):
    return rough.synthesize(rough.initial_spectrum(), length_m=TRACK.length,
                            seed=seed)


def _smooth():
    x = np.linspace(0.0, TRACK.length, 2001)
    return rough.Profile(x=x, r=np.zeros_like(x))


def _window(res):
    return (res.x >= res.wear_x[0]) & (res.x <= res.wear_x[-1])


@pytest.fixture(scope="module")
def rough_runs():
    prof = _rough()
    fine = dataclasses.replace(SHORT, dt=SHORT.dt / 2,
                               transient_strips=2 * PASSAGE_STRIPS)
    return {name: passage.simulate(TRACK, WHEEL, prof, numerics=num,
                                   model=model)
            for name, num, model in (
                ("steady", SHORT, passage.Model()),
                ("transient", SHORT, TRANSIENT),
                ("fine", fine, TRANSIENT))}


@pytest.fixture(scope="module")
def smooth_runs():
    return {name: passage.simulate(TRACK, WHEEL, _smooth(), numerics=SHORT,
                                   model=model)
            for name, model in (("steady", passage.Model()),
                                ("transient", TRANSIENT))}


def test_options_are_checked_and_recorded_in_full():
    with pytest.raises(ValueError, match="tangential_contact.*'kalker'"):
        passage.Model(tangential_contact="kalker")
    with pytest.raises(ValueError, match="transient_strips"):
        passage.Numerics(transient_strips=1)
    with pytest.raises(ValueError, match="envelope"):
        passage.Model(tangential_contact="transient",
                      contact_geometry="envelope")
    with pytest.raises(TypeError, match="tangential_contact.*Model"):
        passage.Numerics(tangential_contact="transient")
    assert cache.plain(passage.Numerics())["transient_strips"] == \
        PASSAGE_STRIPS
    assert cache.plain(passage.Model())["tangential_contact"] == "steady"
    assert cache.plain(TRANSIENT)["tangential_contact"] == "transient"


def test_reference_solver_refuses_the_transient_contact():
    with pytest.raises(ValueError, match="reference.*transient"):
        passage.simulate(TRACK, WHEEL, _smooth(), solver="reference",
                         numerics=SHORT, model=TRANSIENT)


@pytest.mark.slow
def test_steady_option_named_is_the_default(rough_runs):
    """Naming the steady option runs the steady path: bit for bit."""
    res = passage.simulate(TRACK, WHEEL, _rough(), numerics=SHORT,
                           model=passage.Model(tangential_contact="steady"))
    want = rough_runs["steady"]
    for name in ("normal_force", "creep_force", "creepage", "wear_depth"):
        np.testing.assert_array_equal(getattr(res, name), getattr(want, name))


@pytest.mark.slow
def test_convergence_in_grid_and_time_step(rough_runs):
    """(e) Halving the time step (so the node spacing v dt) and doubling
    the strips moves the wear spectrum by < 0.2 dB per band, 10-100 mm."""
    s0, s1 = (passage.wear_spectrum([rough_runs[k]], lambda_min_m=0.01,
                                    lambda_max_m=0.1)
              for k in ("transient", "fine"))
    assert np.abs(s1 - s0).max() < 0.2


def test_long_waves_keep_the_steady_shape(rough_runs):
    """(f) At 63-100 mm (>= 5 patch lengths) the patch's memory is a small
    lag: the transient wear spectrum is within 1 dB of the steady one on
    the same profile; at 10 mm (below a patch length) it is not."""
    st, tr = (passage.wear_spectrum([rough_runs[k]], lambda_max_m=0.1)
              for k in ("steady", "transient"))
    long = (st.index >= 0.06) & (st.index <= 0.101)
    assert long.sum() == 3
    assert np.abs((tr - st)[long]).max() < 1.0
    assert (tr - st)[np.isclose(st.index, 0.01, rtol=0.01)].iloc[0] < -1.0


def test_smooth_rail_mean_creep_force_and_creepage(smooth_runs):
    """Steady rolling on a smooth rail: the rotor's balance gives the
    steady model's mean creep force (within 1 %), at a creepage within
    2 % of the steady law's (the simplified theory against
    Shen-Hedrick-Elkins at this traction ratio)."""
    st, tr = smooth_runs["steady"], smooth_runs["transient"]
    sel = _window(tr)
    f_st, f_tr = st.creep_force[sel].mean(), tr.creep_force[sel].mean()
    assert f_tr == pytest.approx(f_st, rel=0.01)
    assert f_tr == pytest.approx(WHEEL.traction_per_wheel, rel=0.01)
    g_st, g_tr = st.creepage[sel].mean(), tr.creepage[sel].mean()
    assert g_tr == pytest.approx(g_st, rel=0.02)
    # the steady law at the transient passage's mean state gives its force
    n, a, b = (getattr(tr, k)[sel].mean() for k in ("normal_force", "a", "b"))
    assert float(she(g_tr, n, a, b, params.CONTACT)) == pytest.approx(
        f_tr, rel=0.02)


def test_smooth_rail_wear_is_eq8(smooth_runs):
    """The work received by the rail points, over b, is Eq. (8) of the
    passage's own forces in steady rolling: within 2 %."""
    tr = smooth_runs["transient"]
    sel = _window(tr)
    eq8 = wr.depth_scale(params.WEAR) * np.mean(
        tr.creep_force[sel] * tr.creepage[sel] / tr.b[sel])
    assert tr.wear_depth.mean() == pytest.approx(eq8, rel=0.02)
    assert tr.wear_depth.mean() == pytest.approx(
        smooth_runs["steady"].wear_depth.mean(), rel=0.03)


def test_wear_non_negative_and_deterministic(rough_runs):
    for k in ("transient", "fine"):
        assert rough_runs[k].wear_depth.min() >= 0.0
        assert rough_runs[k].diagnostics["transient_patch_cut_steps"] == 0
    again = passage.simulate(TRACK, WHEEL, _rough(), numerics=SHORT,
                             model=TRANSIENT)
    for name in ("normal_force", "creep_force", "creepage", "wear_depth"):
        np.testing.assert_array_equal(getattr(again, name),
                                      getattr(rough_runs["transient"], name))


@pytest.mark.slow
def test_batch_is_the_single_passage(rough_runs):
    """Several rails in one loop: each its own state, each the single
    passage's result bit for bit."""
    got = passage.simulate_many(TRACK, WHEEL, [_rough(4), _rough()],
                                numerics=SHORT, model=TRANSIENT)[1]
    np.testing.assert_array_equal(got.wear_depth,
                                  rough_runs["transient"].wear_depth)


def test_deposit_cells_conserves_and_keeps_sign():
    rng = np.random.default_rng(1)
    h = 0.36e-3
    x = 0.1 + h * np.arange(4000)
    amount = rng.random(x.size) * (rng.random(x.size) > 0.3)
    dx = 0.5e-3
    # a grid whose cells cover exactly the rail cells from x[10] - h/2
    lo = x[10] - 0.5 * h
    n = int((x[-10] - lo) / dx)
    grid = lo + 0.5 * dx + dx * np.arange(n)
    out = wr.deposit_cells(x, amount, grid)
    assert out.min() >= 0.0
    # the whole rail cells inside [lo, lo + n dx] and the cut one's share
    hi = lo + n * dx
    k = np.searchsorted(x + 0.5 * h, hi)
    want = amount[10:k].sum() + amount[k] * (hi - (x[k] - 0.5 * h)) / h
    assert out.sum() * dx == pytest.approx(want, rel=1e-12)
    with pytest.raises(ValueError, match="not covered"):
        wr.deposit_cells(x, amount, grid - 1.0)


def test_compare_tangential_is_the_two_runs(rough_runs):
    """passage.compare_tangential: its spectra are those of the two
    options' passages on the same profile (deterministic runs: equal to
    1e-9 dB), its wear filter their difference, its peaks their maxima."""
    case = passage.Case("passenger 130", WHEEL, 130.0)
    spectra, peaks, filt, diag = passage.compare_tangential(
        TRACK, [case], [_rough()], SHORT, {"passenger 130": 31.5})
    for model in ("steady", "transient"):
        want = passage.passage_diagnostics({"x": [rough_runs[model]]})
        got = diag.loc[("passenger 130", model)]
        for col in want.columns:
            assert got[col] == want.loc["x", col]
    for model in ("steady", "transient"):
        want = passage.wear_spectrum([rough_runs[model]])
        got = spectra[model]["passenger 130"]
        assert np.allclose(got.to_numpy(), want.to_numpy(), atol=1e-9)
        assert peaks.loc["passenger 130", f"{model} peak, mm"] == \
            float(rough.nominal_mm([float(want.idxmax())])[0])
    diff = (spectra["transient"]["passenger 130"]
            - spectra["steady"]["passenger 130"])
    by_band = dict(zip(rough.nominal_mm(diff.index), diff.to_numpy()))
    assert set(by_band) == set(filt.index)
    for band, value in by_band.items():
        assert filt.loc[band, "passenger 130"] == pytest.approx(value,
                                                                abs=1e-12)
    assert peaks.loc["passenger 130", "paper, mm"] == 31.5


def _with_creepage(res, creepage):
    return dataclasses.replace(res, creepage=creepage)


def test_creepage_diagnostics_of_known_signals(rough_runs):
    """creepage_diagnostics: a cosine of amplitude 2 gamma0 about gamma0
    is below zero for arccos(1/2)/pi = 1/3 of the steps; two cosines, one
    above and one below 4a, put B^2/(A^2 + B^2) of the variance below 4a
    (both within 1 %); the creepage of a passage lies in [0, 1]."""
    res = rough_runs["steady"]
    sel = _window(res)
    a = float(np.mean(res.a[sel]))
    x = res.x
    length = x[sel][-1] - x[sel][0]
    g0 = 1e-4
    lam_long = length / np.floor(length / (8.0 * a))     # whole periods
    lam_short = length / np.ceil(length / (2.0 * a))
    one = passage.creepage_diagnostics(_with_creepage(
        res, g0 + 2.0 * g0 * np.cos(2.0 * np.pi * x / lam_long)))
    assert one["negative_creepage_share"] == pytest.approx(1.0 / 3.0,
                                                           abs=0.01)
    assert one["short_wave_variance_share"] < 0.01
    amp_a, amp_b = 3e-5, 1e-5
    two = passage.creepage_diagnostics(_with_creepage(
        res, g0 + amp_a * np.cos(2.0 * np.pi * x / lam_long)
        + amp_b * np.cos(2.0 * np.pi * x / lam_short)))
    assert two["negative_creepage_share"] == 0.0
    assert two["short_wave_variance_share"] == pytest.approx(
        amp_b ** 2 / (amp_a ** 2 + amp_b ** 2), abs=0.01)
    assert two["short_wavelength_m"] == pytest.approx(4.0 * a, rel=1e-12)
    for model in ("steady", "transient"):
        d = passage.creepage_diagnostics(rough_runs[model])
        assert 0.0 <= d["negative_creepage_share"] <= 1.0
        assert 0.0 < d["short_wave_variance_share"] < 1.0
    with pytest.raises(ValueError, match="patches"):
        passage.creepage_diagnostics(res, patches=0.0)


def test_passage_diagnostics_are_the_validity_shares(rough_runs):
    """passage_diagnostics: each validity share is the passage's count over
    its time steps (exact), ``valid`` agrees with the thresholds, and the
    creepage shares are the mean of the passages' own."""
    from railcorr.validity import DIAGNOSTIC_KEYS, VALIDITY

    runs = [rough_runs["steady"], rough_runs["transient"]]
    tab = passage.passage_diagnostics({"both": runs})
    row = tab.loc["both"]
    for k in DIAGNOSTIC_KEYS:
        want = max(r.diagnostics.get(k, 0) / r.diagnostics["steps"]
                   for r in runs)
        assert row[f"share_{k}"] == want
    thresholds = VALIDITY.thresholds()
    assert row["valid"] == all(row[f"share_{k}"] <= thresholds[k]
                               for k in DIAGNOSTIC_KEYS)
    own = [passage.creepage_diagnostics(r) for r in runs]
    for k in ("negative_creepage_share", "short_wave_variance_share"):
        assert row[k] == pytest.approx(np.mean([o[k] for o in own]),
                                       rel=1e-12)
    assert row["n_passages"] == 2
    with pytest.raises(ValueError, match="no passage"):
        passage.passage_diagnostics({"none": []})


def _saved_step():
    """A time step whose Newton iteration cycled: a freight passage (80
    km/h) over realisation 1 of the site's initial rail, 20 bays, step 0
    of the site's years with the transient option; the solve's inputs and
    the patch's state before it, as the kernel had them."""
    path = Path(__file__).parent / "data" / "transient_unsettled_step.json"
    st = json.loads(path.read_text())
    u_old = np.array(st.pop("u_old"))
    aux_old = np.array(st.pop("aux_old"))
    eta, x = np.array(st.pop("eta")), np.array(st.pop("x"))
    return st, u_old, aux_old, eta, x


def _solve_saved(st, u_old, aux_old, eta, x, geometry_tol=None):
    """The saved step solved with the geometry following N at every call
    (``geometry_tol`` None) or held to that tolerance."""
    ws = (np.zeros_like(u_old), np.zeros(3), np.zeros(x.size),
          np.zeros_like(u_old), np.zeros(x.size))
    args = (st["d0"], st["c_n"], st["c_nf"], st["gam0"], st["c_g"],
            st["c_gn"], st["k_h"], st["k23"], st["kc_unit"], st["mu"],
            st["n_guess"], st["f_guess"], st["lin_load"], st["tension"],
            st["alpha"], st["beta"], u_old, aux_old, *ws, eta, x)
    if geometry_tol is None:
        return kernel._solve_contact_exact(*args)
    return kernel._solve_contact_transient(*args, geometry_tol)


def test_unsettled_step_is_settled_by_bisection():
    """The saved step, its geometry following N at every call: Newton
    cycles across a jump of the force at fixed state (a node passes the
    trailing edge as the patch grows with N); bisection closes on the
    jump.  At the solution the normal equation
    holds (1e-12 of the approach) and the creep force f lies between the
    step's forces just either side (f - F < 0 below, > 0 above, a bracket
    of twice the solve's tolerance); the jump is larger than 100 times what the slope
    gives over that bracket."""
    st, u_old, aux_old, eta, x = _saved_step()
    n, f, ok, n23, calls, bisected = _solve_saved(st, u_old, aux_old, eta, x)
    assert ok and bisected
    assert kernel._TRANSIENT_CALLS < calls < (kernel._TRANSIENT_CALLS
                                              + kernel._BRACKET_CALLS)
    scale_d = st["d0"]
    d = kernel._approach(n, st["k_h"], 0.0, 0.0)
    assert abs(d - st["d0"] + st["c_n"] * n + st["c_nf"] * f) < 1e-12 * scale_d
    n_d0, _, _ = kernel._normal_law(st["d0"], st["k_h"], st["k23"], 0.0, 0.0)
    delta = kernel._TRANSIENT_TOL * max(st["mu"] * st["n_guess"],
                                        abs(st["f_guess"]), st["mu"] * n_d0)
    forces, slopes = [], []
    for fi in (f - delta, f + delta):
        di = kernel._approach_at(fi, d, st["d0"], st["c_n"], st["c_nf"],
                                 st["k_h"], st["k23"], 0.0, 0.0, scale_d)
        ni, _, n23i = kernel._normal_law(di, st["k_h"], st["k23"], 0.0, 0.0)
        n13 = np.sqrt(n23i)
        ws = (np.zeros_like(u_old), np.zeros(3), np.zeros(x.size),
              np.zeros_like(u_old), np.zeros(x.size))
        ft, slope, _, _ = transient_step(
            u_old, aux_old, ws[0], ws[1], ws[2], ws[3], ws[4], eta, x,
            st["gam0"] + st["c_gn"] * ni - st["c_g"] * fi, ni,
            st["alpha"] * n13, st["beta"] * n13, st["kc_unit"] * n23i,
            st["mu"])
        forces.append(ft)
        slopes.append(slope)
    assert f - delta - forces[0] < 0.0 < f + delta - forces[1]
    assert abs(forces[1] - forces[0]) > 100 * max(slopes) * st["c_g"] * 2 * delta


def test_held_geometry_settles_the_saved_step_without_bisection():
    """On a geometry held through the step the force has no jump in N (the
    nodes inside the patch do not change), so the saved step that cycled
    settles by Newton: two calls of the node pass (a trial, then the
    solution, booked), N within the held tolerance of the geometry's.  N
    agrees with the exact-geometry solve's within 1e-6, and F within the
    force jump that solve closed on (the geometry of a patch a third of
    1e-3 apart in size moves the trailing node's weight)."""
    st, u_old, aux_old, eta, x = _saved_step()
    tol = fast.TRANSIENT_GEOMETRY_TOL
    n, f, ok, n23, calls, how = _solve_saved(st, u_old, aux_old, eta, x, tol)
    assert ok and how == 0 and calls == 2
    n_x, f_x, ok_x, _, _, bisected = _solve_saved(st, u_old, aux_old, eta, x)
    assert ok_x and bisected
    assert abs(n / n_x - 1.0) < 1e-6
    n_geo = (n23 ** 1.5)
    assert abs(n / n_geo - 1.0) <= tol
    assert abs(f - f_x) < 1e-3 * st["mu"] * n


@pytest.mark.slow
def test_held_geometry_is_the_exact_geometry_within_a_millibel(
        rough_runs, monkeypatch):
    """The passage on the patch geometry held through each step (the
    default) against the same passage on the geometry of each step's
    solved N (tolerance 0): the wear per band, 12.5-100 mm, within 1e-3
    dB, and within 0.01 dB at 10 mm (where the wear is 20 dB below the
    other bands); N within 1e-4 of it at every step.  On the held geometry
    the Newton step is exact unless a node changes between adhesion and slip:
    fewer than 2.05 calls of the node pass per time step (a trial and the
    solution), and under 1 % of the steps on the exact geometry."""
    held = rough_runs["transient"]
    monkeypatch.setattr(fast, "TRANSIENT_GEOMETRY_TOL", 0.0)
    exact = passage.simulate(TRACK, WHEEL, _rough(), numerics=SHORT,
                             model=TRANSIENT)
    s0, s1 = (passage.wear_spectrum([r], lambda_min_m=0.01,
                                    lambda_max_m=0.1) for r in (held, exact))
    assert np.abs(s1 - s0).max() < 0.01
    assert np.abs(s1 - s0)[s0.index > 0.011].max() < 1e-3
    np.testing.assert_allclose(held.normal_force, exact.normal_force,
                               rtol=1e-4)
    steps = held.normal_force.size - 1
    assert held.diagnostics["transient_calls_per_step"] < 2.05
    assert held.diagnostics["transient_exact_geometry_steps"] < 0.01 * steps
    # tolerance 0: the geometry made again at the solved N until the solve
    # no longer moves N, at every step (so more calls)
    assert exact.diagnostics["transient_calls_per_step"] > 3.0
