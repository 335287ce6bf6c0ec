"""Set-up of a new track for the fast solver: the refined complex modes
against the dense ones (docs/model.md Sect. 9.2), regular and irregular."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from railcorr import params, passage, remedies
from railcorr import roughness as rough
from railcorr import track as trk
from railcorr.passage import modes as pm

TRACK = dataclasses.replace(params.SILENT_TRACK, n_bays=20)
IRREGULAR = remedies.random_spacing(TRACK, 0.035, seed=0)


def _receptance(cm, model, x, f):
    """Direct receptance at ``x`` from the complex modes, m/N."""
    dofs, nw, _ = model.rail_shape(x)
    ab = (nw @ cm.Rw[dofs]) * (nw @ cm.Lin[dofs])
    iw = 2j * np.pi * f[:, None]
    return (ab / (iw - cm.lam) + np.conj(ab) / (iw - np.conj(cm.lam))).sum(1)


@pytest.mark.parametrize("track", [TRACK, IRREGULAR],
                         ids=["regular", "irregular"])
def test_refined_modes_are_the_dense_ones(track):
    dense = pm.complex_modes(track, math.inf, "dense")
    fast = pm.complex_modes(track, math.inf, "refined")
    assert fast.method == "refined" and dense.method == "dense"
    assert fast.lam.size == dense.lam.size == trk.build(track).n_dof
    # every dense eigenvalue found once, to round-off
    d = np.abs(dense.lam[:, None] - fast.lam[None, :])
    assert np.unique(d.argmin(1)).size == dense.lam.size
    assert (d.min(1) / np.abs(dense.lam)).max() < 1e-9
    # the receptance at a contact point (between sleepers): the gate is
    # 0.05 dB; both are the FE receptance to round-off
    model = trk.build(track)
    x = model.centre_sleeper_x + 0.23
    f = np.geomspace(20.0, 5000.0, 300)
    h_fast = _receptance(fast, model, x, f)
    h_dense = _receptance(dense, model, x, f)
    h_fe = model.frf(f, [x], [x])[:, 0, 0]
    assert np.abs(20 * np.log10(np.abs(h_fast / h_dense))).max() < 1e-6
    assert np.abs(20 * np.log10(np.abs(h_fast / h_fe))).max() < 1e-6
    # and the start state of a static deflection
    u = spla.spsolve(model.K.tocsc(), model.load_vector(x, 1e5))
    v = np.zeros_like(u)
    z_f, z_d = fast.start(model, u, v), dense.start(model, u, v)
    w_f = ((fast.Rw * fast.weight) @ z_f).real
    w_d = ((dense.Rw * dense.weight) @ z_d).real
    assert np.abs(w_f - u).max() < 1e-9 * np.abs(u).max()
    assert np.abs(w_d - u).max() < 1e-6 * np.abs(u).max()


@pytest.mark.parametrize("track", [TRACK, IRREGULAR],
                         ids=["regular", "irregular"])
def test_refined_passage_wear_is_the_dense_one(track):
    """Wear spectra per band: the gate 0.1 dB; measured 1e-8 dB."""
    prof = rough.synthesize(rough.initial_spectrum(), length_m=track.length,
                            seed=3)
    runs = [passage.simulate(track, params.ICM3_PASSENGER, prof,
                             numerics=passage.Numerics(evaluated_bays=4,
                                                       eigen_method=m))
            for m in ("dense", "refined")]
    a, b = runs
    levels = [np.asarray(rough.band_levels(r.wear_x - r.wear_x[0],
                                           r.wear_depth, lambda_min_m=0.010,
                                           lambda_max_m=0.100))
              for r in runs]
    assert np.abs(levels[0] - levels[1]).max() < 1e-6
    assert (np.abs(a.wear_depth - b.wear_depth).max()
            < 1e-7 * np.abs(a.wear_depth).max())


def test_truncated_modes_take_the_dense_path():
    cm = pm.complex_modes(TRACK, 4000.0, "refined")
    assert cm.method == "dense"
    assert cm.lam.size == trk.modes(TRACK, 4000.0).frequencies_hz.size


def test_eigen_method_is_checked():
    with pytest.raises(ValueError, match="eigen_method"):
        passage.Numerics(eigen_method="fast")
    with pytest.raises(ValueError, match="method"):
        pm.complex_modes(TRACK, math.inf, "qr")


def test_eigen_method_default_leaves_records_unchanged():
    from railcorr.cache import plain

    assert "eigen_method" not in plain(passage.Numerics())
    assert plain(passage.Numerics(eigen_method="refined"))[
        "eigen_method"] == "refined"
