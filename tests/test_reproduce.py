"""The headless reproduction runs end to end (quick mode) and reuses caches."""

import json

import pandas as pd

from railcorr import reproduce


def test_quick_reproduction_writes_every_table_and_figure(tmp_path):
    summary = reproduce.reproduce(tmp_path, quick=True)
    for name in ("01_characteristic_frequencies.csv", "01_mobility.png",
                 "02_round_trip.csv", "02_realisations.png",
                 "03_wear_spectra.csv", "03_wear_spectra.png",
                 "04_one_year.csv", "04_one_year.png", "04_site_years.csv",
                 "04_site_steps.csv", "summary.csv"):
        assert (tmp_path / name).stat().st_size > 0, name
    assert {"quantity", "railcorr", "paper", "difference"} <= set(summary)
    # the paper's passenger band at 130 km/h is reproduced
    row = summary.set_index("quantity").loc[
        "wear peak band, passenger 130 (mm)"]
    assert row["railcorr"] == row["paper"] == 31.5
    # the site's years: the run's last valid year is reported
    assert "site run: last year inside validity (years)" in set(
        summary["quantity"])
    # caches carry their provenance and are reused on a rerun
    meta = json.loads((tmp_path / "cache" / "year_passenger_quick.json")
                      .read_text())
    assert len(meta["hash"]) == 64 and "railcorr_version" in meta
    before = (tmp_path / "cache" / "fig4a_wear_spectra_quick.csv").stat()
    again = reproduce.reproduce(tmp_path, quick=True)
    after = (tmp_path / "cache" / "fig4a_wear_spectra_quick.csv").stat()
    assert after.st_mtime_ns == before.st_mtime_ns
    pd.testing.assert_frame_equal(summary, again)
