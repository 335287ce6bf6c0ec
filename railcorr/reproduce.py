"""Headless reproduction: ``python -m railcorr reproduce [--quick] [--out DIR]``.

Computes the figures and tables of the notebooks at full fidelity (or in
quick mode), writes PNG figures and CSV tables to ``DIR`` (default
``reproduction/``), and prints every reproduced quantity next to the
paper's value.  Expensive results (wear spectra after one passage, growth
over a year) go through :func:`railcorr.growth.cached_table`: full runs
regenerate the committed caches under ``data/results/``; quick runs cache
under ``DIR/cache``.  Each step writes its files atomically as soon as it
is done, so an interrupted run loses nothing already written, and a rerun
reuses every valid cache.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from railcorr import growth, params, passage, paper_targets
from railcorr import roughness as rough
from railcorr import track as trk


def _save(fig, path: Path):
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    tmp.replace(path)
    import matplotlib.pyplot as plt

    plt.close(fig)


def _csv(table: pd.DataFrame, path: Path):
    growth._atomic_write(path, table.to_csv(float_format="%.6g"))


def _settings(quick: bool):
    return dict(n_real=2 if quick else 7, bays=6 if quick else 20,
                executor="serial" if quick else "process")


def step_track(out: Path, quick: bool, rows: list):
    """Notebook 01: characteristic frequencies and the mobility figure."""
    from railcorr.plotting import track as ptrack

    res = trk.resonances(params.SILENT_TRACK)
    table = trk.paper_comparison(res)
    _csv(table, out / "01_characteristic_frequencies.csv")
    fig = ptrack.save_readme_figure(out / "01_mobility.png")
    import matplotlib.pyplot as plt

    plt.close(fig)
    if not quick:
        ptrack.save_readme_figure(Path(growth.RESULTS_DIR).parent / "figures"
                                  / "readme_mobility.png")
    s = res.as_series()
    t = paper_targets()["value"]
    for key in ("first_resonance_hz", "pad_resonance_hz", "pinned_pinned_hz",
                "sleeper_min_pp_hz"):
        if key in s.index:
            rows.append((key, float(s[key]), float(t[key]), "Hz"))


def step_roughness(out: Path, quick: bool, rows: list):
    """Notebook 02: the round trip of the initial spectrum over 20 bays."""
    from railcorr.plotting import roughness as prough

    target = rough.initial_spectrum()
    length = 20 * params.SILENT_TRACK.sleeper.spacing
    spectra = [rough.band_levels(rough.synthesize(target, length, seed=s))
               for s in range(7)]
    table = rough.round_trip_table(target, spectra)
    _csv(table, out / "02_round_trip.csv")
    mean = rough.average_spectra(spectra)
    ax = prough.plot_realisations(spectra, target, mean)
    _save(ax.figure, out / "02_realisations.png")
    rows.append(("round trip, worst band of the 7-seed mean (dB)",
                 float(np.abs(mean - target).max()), 0.0, "dB"))


def _wear_spectra(quick: bool, out: Path):
    st = _settings(quick)
    cases = [("passenger 130", params.ICM3_PASSENGER, 130.0),
             ("passenger 80", params.ICM3_PASSENGER, 80.0),
             ("freight 80", params.LOCO1700_FREIGHT, 80.0),
             ("freight 130", params.LOCO1700_FREIGHT, 130.0)]
    num = passage.Numerics(evaluated_bays=st["bays"])
    record = {"cases": [(c[0], growth._plain(c[1]), c[2]) for c in cases],
              "track": growth._plain(params.SILENT_TRACK),
              "numerics": growth._plain(num), "seeds": list(range(st["n_real"]))}

    def compute():
        from tqdm.auto import tqdm

        profs = [rough.synthesize(rough.initial_spectrum(),
                                  params.SILENT_TRACK.length, seed=s)
                 for s in range(st["n_real"])]
        cols = {}
        with tqdm(total=len(cases) * len(profs), desc="passages") as bar:
            for label, ws, v in cases:
                res = []
                for p in profs:
                    res.append(passage.simulate(params.SILENT_TRACK, ws, p,
                                                speed_kmh=v, numerics=num))
                    bar.update(1)
                cols[label] = passage.wear_spectrum(res)
        table = pd.DataFrame(cols)
        table.index.name = "wavelength_m"
        return table

    name = "fig4a_wear_spectra" + ("_quick" if quick else "")
    directory = (out / "cache") if quick else None
    return growth.cached_table(name, record, compute, directory)[0]


def step_passage(out: Path, quick: bool, rows: list):
    """Notebook 03: wear spectra after one passage (Fig. 4(a))."""
    from railcorr.plotting import passage as ppass

    table = _wear_spectra(quick, out)
    _csv(table, out / "03_wear_spectra.csv")
    spectra = {c: table[c] for c in table.columns}
    ax = ppass.plot_wear_spectra(spectra, title="wear after one passage")
    _save(ax.figure, out / "03_wear_spectra.png")
    t = paper_targets()["value"]
    keys = {"passenger 130": "wear_peak_passenger_130_mm",
            "passenger 80": "wear_peak_passenger_80_mm",
            "freight 80": "wear_peak_freight_80_mm",
            "freight 130": "wear_peak_freight_130_mm"}
    for label, key in keys.items():
        peak = float(rough.nominal_mm([table[label].idxmax()])[0])
        rows.append((f"wear peak band, {label} (mm)", peak, float(t[key]),
                     "mm"))


def step_growth(out: Path, quick: bool, rows: list):
    """Notebook 04: one year of passenger and of freight traffic."""
    st = _settings(quick)
    num = passage.Numerics(evaluated_bays=st["bays"])
    kw = dict(n_realisations=st["n_real"], numerics=num,
              executor=st["executor"])
    directory = (out / "cache") if quick else None
    suffix = "_quick" if quick else ""
    results = {}
    for label, traffic in (("passenger", params.PASSENGER_TRAFFIC),
                           ("freight", params.FREIGHT_TRAFFIC)):
        mean, spread, _, _ = growth.cached_grow(
            f"year_{label}{suffix}", params.SILENT_TRACK, traffic,
            directory=directory, **kw)
        results[label] = mean
    table = pd.DataFrame({"initial": results["passenger"][0],
                          "passenger, 1 year": results["passenger"][1],
                          "freight, 1 year": results["freight"][1]})
    table.index.name = "wavelength_m"
    _csv(table, out / "04_one_year.csv")
    from railcorr.plotting import passage as ppass

    ax = ppass.plot_wear_spectra({c: table[c] for c in table.columns},
                                 title="roughness after one year")
    ax.set_ylabel("roughness level, dB re 1 um")
    _save(ax.figure, out / "04_one_year.png")
    t = paper_targets()["value"]
    growth_pass = table["passenger, 1 year"] - table["initial"]
    band40 = table.index[np.argmin(np.abs(table.index - 0.0398))]
    rows.append(("growth in one year at 40 mm, passenger (dB)",
                 float(growth_pass[band40]), float(t["field_annual_growth_db"]),
                 "dB"))
    peak = float(rough.nominal_mm([growth_pass.idxmax()])[0])
    rows.append(("band of largest growth, passenger (mm)", peak,
                 float(t["growth_peak_passenger_mm"]), "mm"))
    growth_frt = table["freight, 1 year"] - table["initial"]
    rows.append(("largest change in one year, freight (dB)",
                 float(growth_frt.abs().max()), float("nan"), "dB"))


def step_years(out: Path, quick: bool, rows: list):
    """Notebook 04: the site's years (validity, converged steps, field)."""
    from railcorr import years

    directory = (out / "cache") if quick else None
    ex = _settings(quick)["executor"]
    mean, _, steps, _ = years.run("04_site_22yr", quick=quick,
                                  directory=directory, executor=ex)
    half, _, steps_h, _ = years.run("04_site_22yr_half_step", quick=quick,
                                    directory=directory, executor=ex)
    req = years.run_kwargs(quick)["years"]
    table = years.site_table(mean, steps, req)
    _csv(table, out / "04_site_years.csv")
    _csv(steps, out / "04_site_steps.csv")
    end = years.valid_years(steps, req)
    conv = years.convergence(mean, steps, half, steps_h)
    t = paper_targets()["value"]
    rows.append(("site run: last year inside validity (years)",
                 end["last_year"], float(req), "year"))
    rows.append(("site run: largest change on halving the step bound (dB)",
                 float(conv.abs().to_numpy().max()), float("nan"), "dB"))
    for quantity, target in ((table.index[0], "field_dominant_wavelength_mm"),
                             (table.index[1], "field_dominant_wavelength_mm"),
                             (table.index[2], "sample_ptp_um"),
                             (table.index[3], "field_annual_growth_db")):
        rows.append((f"site: {quantity} ({table.loc[quantity, 'model read at']})",
                     float(table.loc[quantity, "model"]), float(t[target]),
                     quantity.rsplit(", ", 1)[-1]))


STEPS = [step_track, step_roughness, step_passage, step_growth, step_years]


def reproduce(out: Path, quick: bool) -> pd.DataFrame:
    """Run every step; return the summary table (also written as CSV)."""
    import matplotlib

    matplotlib.use("Agg")
    out.mkdir(parents=True, exist_ok=True)
    rows: list = []
    for step in STEPS:
        print(f"-- {step.__doc__.splitlines()[0]}", flush=True)
        step(out, quick, rows)
    summary = pd.DataFrame(rows, columns=["quantity", "railcorr", "paper",
                                          "unit"])
    summary["difference"] = summary["railcorr"] - summary["paper"]
    _csv(summary.set_index("quantity"), out / "summary.csv")
    return summary


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m railcorr")
    sub = ap.add_subparsers(dest="command", required=True)
    rp = sub.add_parser("reproduce", help="reproduce the figures and tables")
    rp.add_argument("--quick", action="store_true",
                    help="small cases, same code (the CI mode)")
    rp.add_argument("--out", default="reproduction", type=Path,
                    help="output folder (default: reproduction/)")
    args = ap.parse_args(argv)
    summary = reproduce(args.out, args.quick)
    with pd.option_context("display.width", 120):
        print(summary.round(2).to_string(index=False))
    print(f"figures and tables in {args.out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
