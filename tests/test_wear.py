"""The wear law (paper Eq. 8), Carter's power centroid and the averaging."""

import numpy as np
import pytest

from railcorr import params
from railcorr import wear as wr


def test_depth_is_eq_8():
    # Delta r = Cw/rho * v F gamma / (pi a b) * 2a / v_c
    v, F, g, a, b, vc = 36.0, 1500.0, 1e-4, 7.3e-3, 5.4e-3, 36.5
    w = params.WEAR
    expected = (w.coefficient / w.rail_density * v * F * g / (np.pi * a * b)
                * 2 * a / vc)
    assert wr.depth_rate(v, F, g, b, vc, w) == pytest.approx(expected,
                                                            rel=1e-12)


def test_no_patch_no_wear():
    d = wr.depth_rate(36.0, np.array([0.0, 10.0]), np.array([0.0, 1e-4]),
                      np.array([0.0, 0.0]), np.array([36.0, 36.0]),
                      params.WEAR)
    assert np.all(d == 0)


def test_zero_wear_coefficient_gives_no_wear():
    w0 = params.Wear(coefficient=0.0)
    assert wr.depth_rate(36.0, 1500.0, 1e-4, 5e-3, 36.0, w0) == 0.0


def test_carter_centroid_limits():
    # vanishing traction: a thin slip strip at the trailing edge (-a);
    # full sliding: power ~ sqrt(1-x^2)(1-x), centroid at -a/4
    c = wr.carter_power_centroid([0.0, 1e-6, 1.0])
    assert c[0] == pytest.approx(-1.0)
    assert c[1] == pytest.approx(-1.0, abs=1e-2)
    assert c[2] == pytest.approx(-0.25, abs=1e-3)
    q = np.linspace(0, 1, 51)
    assert np.all(np.diff(wr.carter_power_centroid(q)) > 0)  # monotone


def test_carter_centroid_refuses_ratio_above_one():
    with pytest.raises(ValueError, match="traction_ratio"):
        wr.carter_power_centroid(1.5)


def test_wear_offset_models():
    a, F, N = np.array([7e-3]), np.array([1500.0]), np.array([1e5])
    assert wr.wear_offset("none", a, F, N, 0.4)[0] == 0.0
    assert wr.wear_offset(-0.5, a, F, N, 0.4)[0] == pytest.approx(-3.5e-3)
    off = wr.wear_offset("carter", a, F, N, 0.4)[0]
    assert -7e-3 < off < -6.5e-3    # F/(mu N) = 0.0375: close to -a
    with pytest.raises(ValueError, match="wear_offset"):
        wr.wear_offset("kalker", a, F, N, 0.4)


@pytest.mark.parametrize("n", [2, 3, 20, 21, 60])
def test_moving_mean_is_the_mean_of_each_window(n):
    """Every output is the mean of its centred window, cut at the ends
    (also where no window is whole, n > samples), along the last axis."""
    rng = np.random.default_rng(n)
    for m in (50, 7):
        v = rng.normal(size=(2, m))
        got = wr.moving_mean(v, n)
        lo_half = (n - 1) // 2
        for i in range(m):
            lo, hi = max(0, i - lo_half), min(m, i + n - lo_half)
            np.testing.assert_allclose(got[:, i], v[:, lo:hi].mean(axis=1),
                                       rtol=0, atol=1e-14)


def test_moving_mean_keeps_the_mean_of_a_periodic_signal():
    t = np.arange(2000)
    x = 1.0 + np.sin(2 * np.pi * t / 20)
    m = wr.moving_mean(x, 20)   # one whole period: the sine averages out
    assert np.allclose(m[50:-50], 1.0, atol=1e-12)
    with pytest.raises(ValueError, match="window"):
        wr.moving_mean(x, 0)


def test_deposit_interpolates_and_counts_reversals():
    xw = np.array([0.0, 1.0, 2.0, 3.0])
    d = np.array([0.0, 1.0, 2.0, 3.0])
    out, rev = wr.deposit(xw, d, np.array([0.5, 2.5]))
    assert np.allclose(out, [0.5, 2.5]) and rev == 0
    out, rev = wr.deposit(np.array([0.0, 2.0, 1.0, 3.0]), d,
                          np.array([0.5]))
    assert rev == 1
    with pytest.raises(ValueError, match="not covered"):
        wr.deposit(xw, d, np.array([-1.0, 0.5]))
