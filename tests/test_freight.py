"""The freight-peak study: readings, map, bounds (railcorr.studies.freight).

docs/validation.md lists the tolerances.
"""

import math

import numpy as np
import pandas as pd
import pytest

from railcorr.studies import freight as fr
from railcorr import linear
from railcorr import roughness as rough
from railcorr.params import LOCO1700_FREIGHT, SILENT_TRACK

def test_readings_change_one_value_each():
    reads = fr.readings()
    assert reads[0].label == "default"
    for rd in reads[1:]:
        changed = [rd.track != SILENT_TRACK,
                   rd.wheelset != LOCO1700_FREIGHT,
                   rd.contact != reads[0].contact]
        assert sum(changed) == 1, rd.label
    masses = [rd.track.sleeper.mass for rd in reads
              if rd.parameter == "sleeper mass"]
    assert masses == [122.0]


@pytest.mark.parametrize("kw,match", [
    (dict(tractions_n=(40000.0,)), "tractions_n"),
    (dict(tractions_n=(0.0,)), "tractions_n"),
    (dict(pad_models=("spread",)), "pad_models"),
    (dict(sleeper_masses_kg=(-1.0,)), "sleeper_masses_kg"),
    (dict(transverse_radii_m=(0.01,)), "transverse_radii_m"),
    (dict(axle_loads_kn=(10.0,)), "axle_loads_kn"),
])
def test_readings_refuse_bad_input(kw, match):
    with pytest.raises(ValueError, match=match):
        fr.readings(**kw)


def test_map_peak_at_the_paper_inputs_is_the_linear_peak():
    rd = fr.readings(sleeper_masses_kg=(), pad_models=(), tractions_n=(),
                     transverse_radii_m=(), axle_loads_kn=())[0]
    m = fr.peak_map({244.0: rd}, [80.0, 130.0], n_positions=8, n_points=4)
    for v in (80.0, 130.0):
        ws = linear.wear_spectrum(SILENT_TRACK, LOCO1700_FREIGHT, v,
                                  n_positions=8, n_points=4)
        want = ws["nominal_mm"].loc[ws["wear_db"].idxmax()]
        assert m.loc[m.speed_kmh == v, "peak_mm"].item() == want
        assert m.loc[m.speed_kmh == v, "margin_db"].item() > 0


def test_paper_bands_do_not_share_a_frequency():
    # 63 mm at 80 km/h and 80 mm at 130 km/h: disjoint frequency ranges,
    # so no single track frequency fixes both
    f = fr.band_frequencies()
    assert f.loc[80.0, "f_hi_hz"] < f.loc[130.0, "f_lo_hz"]
    # a fixed frequency at 63 mm / 80 km/h lands in the 100 mm band at 130
    g = fr.band_frequencies({80.0: 63.0, 130.0: 100.0})
    assert g.loc[80.0, "f_lo_hz"] < g.loc[130.0, "f_hi_hz"]
    assert g.loc[130.0, "f_lo_hz"] < g.loc[80.0, "f_hi_hz"]


def test_cause_summary_and_both_paper_peaks():
    causes = {"f130": linear.band_causes(SILENT_TRACK, LOCO1700_FREIGHT,
                                         130.0, n_positions=8, n_points=4)}
    cs = fr.cause_summary(causes, {"f130": 80.0})
    assert cs.loc[("f130", "peak"), "wear_db"] == 0.0
    assert cs.loc[("f130", "paper"), "band_mm"] == 80.0
    assert cs.loc[("f130", "paper"), "wear_db"] < 0
    table = pd.DataFrame({"value": [1, 1, 2, 2],
                          "speed_kmh": [80.0, 130.0, 80.0, 130.0],
                          "peak_mm": [63.0, 80.0, 63.0, 31.5]})
    assert fr.both_paper_peaks(table) == [1]
    with pytest.raises(ValueError, match="130"):
        fr.both_paper_peaks(table[table.speed_kmh == 80.0])
    assert fr.paper_peaks() == {80.0: 63.0, 130.0: 80.0}


def test_bogie_bound_shrinks_with_the_wheelbase():
    near = fr.bogie_bound(SILENT_TRACK, LOCO1700_FREIGHT, 80.0, 1.2)
    far = fr.bogie_bound(SILENT_TRACK, LOCO1700_FREIGHT, 80.0, 6.0)
    assert np.all(near["min_db"] <= 1e-12) and np.all(near["max_db"] >= 0)
    assert (far["max_db"] - far["min_db"]).max() < (
        near["max_db"] - near["min_db"]).max()
    # the envelope over several wheelbases holds each one's range
    both = fr.bogie_bound(SILENT_TRACK, LOCO1700_FREIGHT, 80.0, [1.2, 6.0])
    assert np.all(both["max_db"] >= near["max_db"] - 1e-12)
    assert np.all(both["rail_velocity_max_db"]
                  >= far["rail_velocity_max_db"] - 1e-12)
    with pytest.raises(ValueError, match="wheelbases_m"):
        fr.bogie_bound(SILENT_TRACK, LOCO1700_FREIGHT, 80.0, 100.0)


def test_centred_wheelset_has_no_lateral_creepage():
    c = fr.centred_wheelset_creepages(LOCO1700_FREIGHT, conicity=0.025)
    assert c["lateral"] == 0.0
    assert c["spin_per_m"] == pytest.approx(
        math.sin(math.atan(0.025)) / 0.6, rel=1e-12)
    assert fr.centred_wheelset_creepages(
        LOCO1700_FREIGHT, conicity=0.0)["spin_per_m"] == 0.0


def test_peak_summary_of_known_levels():
    idx = pd.Index(rough.bands()["centre_m"].to_numpy(), name="wavelength_m")
    base = pd.Series(-100.0 - np.arange(idx.size), index=idx)
    runs = pd.DataFrame({"a|0": base, "a|1": base + 0.0})
    runs.loc[idx[1], "a|1"] = -98.0                    # seed 1 peaks at 80
    s = fr.peak_summary(runs, {"a": 63.0})
    row = s.loc["a"]
    assert row.n_realisations == 2
    assert row.realisation_peaks_mm == "100 80"
    assert row.peak_mm == 80.0 and row.n_at_peak == 1
    assert row.paper_gap_db < 0


def test_band_runs_refuse_bad_labels():
    rd = fr.readings(sleeper_masses_kg=(), pad_models=(), tractions_n=(),
                     transverse_radii_m=(), axle_loads_kn=())[0]
    with pytest.raises(ValueError, match="must not contain"):
        fr.band_runs([("a|b", rd, 80.0)], [0])
    with pytest.raises(ValueError, match="seeds"):
        fr.band_runs([("a", rd, 80.0)], [])


def _verdict_table(freight_peaks, passenger_peaks):
    rows = {}
    for label, (paper, steady, trans) in freight_peaks.items():
        rows[label] = {"paper_mm": paper, "freight": True,
                       "steady_peak_mm": steady, "transient_peak_mm": trans}
    for label, (paper, steady, trans) in passenger_peaks.items():
        rows[label] = {"paper_mm": paper, "freight": False,
                       "steady_peak_mm": steady, "transient_peak_mm": trans}
    return pd.DataFrame.from_dict(rows, orient="index")


def test_transient_verdict_reads_the_peak_bands():
    """transient_verdict: freight reproduced only when every freight case
    is at the paper's band; the passenger cases the memory moves off the
    paper's band are named."""
    no = fr.transient_verdict(_verdict_table(
        {"freight 80": (63.0, 80.0, 63.0), "freight 130": (80.0, 31.5, 31.5)},
        {"passenger 80": (20.0, 20.0, 80.0)}))
    assert no["freight_at_paper"] == {"steady": [],
                                      "transient": ["freight 80"]}
    assert no["freight_reproduced"] == {"steady": False, "transient": False}
    assert "are not the paper's" in no["text"]
    assert "passenger 80" in no["text"]
    yes = fr.transient_verdict(_verdict_table(
        {"freight 80": (63.0, 80.0, 63.0), "freight 130": (80.0, 31.5, 80.0)},
        {"passenger 130": (31.5, 31.5, 31.5)}))
    assert yes["freight_reproduced"]["transient"]
    assert yes["passenger_at_paper"]["transient"] == ["passenger 130"]
    with pytest.raises(ValueError, match="transient_creep_check"):
        fr.transient_verdict(pd.DataFrame({"paper_mm": [63.0]}))


@pytest.mark.slow
def test_transient_creep_check_is_the_two_runs(tmp_path):
    """transient_creep_check: the peak bands and the wear filter are those
    of band_runs with each tangential contact on the same realisation (the
    peaks exact; the filter and its tilt within the rounding of the cached
    band levels, 12 significant digits, that they are differences of two
    and four of), and a cached check reads back the same."""
    from railcorr import passage as psg

    num = psg.Numerics(evaluated_bays=2)
    case = psg.PAPER_CASES[2]                       # freight 80
    chk = fr.transient_creep_check(SILENT_TRACK, [case], [0], numerics=num,
                                   name="fc", directory=tmp_path)
    rd = fr.Reading("default", "", SILENT_TRACK, case.wheelset,
                    fr.readings()[0].contact)
    runs = {m: fr.band_runs([("c", rd, case.speed_kmh,
                              psg.Model(tangential_contact=m))],
                            [0], numerics=num)["c|0"]
            for m in ("steady", "transient")}
    row = chk.loc["freight 80"]
    for m, lv in runs.items():
        assert row[f"{m}_peak_mm"] == float(rough.nominal_mm([lv.idxmax()])[0])
    filt = runs["transient"] - runs["steady"]
    at80 = rough.band_centre(0.080)
    # half the last digit of a level written at 12 significant digits
    biggest = max(float(lv.abs().max()) for lv in runs.values())
    half_ulp = 0.5 * 10.0 ** (np.floor(np.log10(biggest)) + 1 - 12)
    assert row["filter_80_db"] == pytest.approx(filt.loc[at80],
                                                abs=2 * half_ulp)
    assert row["tilt_db"] == pytest.approx(
        filt.loc[runs["steady"].idxmax()] - filt.loc[at80], abs=4 * half_ulp)
    assert row["paper_mm"] == 63.0 and bool(row["freight"])
    again = fr.transient_creep_check(SILENT_TRACK, [case], [0], numerics=num,
                                     name="fc", directory=tmp_path)
    pd.testing.assert_frame_equal(again, chk)


def test_committed_transient_checks_are_todays_record():
    """Notebook 03 (8c) reuses the committed full-fidelity checks on both
    tracks; neither gives both freight peaks of the paper."""
    from railcorr import cache, fidelity
    from railcorr import passage as psg

    F = fidelity.FULL
    track_122 = next(r.track for r in fr.readings()
                     if r.parameter == "sleeper mass")
    for name, track in (("03_freight_transient", SILENT_TRACK),
                        ("03_freight_transient_122kg", track_122)):
        with cache.reuse_only():
            chk = fr.transient_creep_check(
                track, list(psg.PAPER_CASES),
                list(range(F.n_realisations))[:F.freight_realisations],
                numerics=F.numerics(), name=name)
        assert (chk["n_realisations"] == F.freight_realisations).all()
        assert not fr.transient_verdict(chk)["freight_reproduced"][
            "transient"]
