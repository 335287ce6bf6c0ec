"""Benchmark of one passage: ``python -m railcorr.bench``.

Prints, for one 20-bay passage of the passenger wheelset at 130 km/h on the
Silent Track model: the wall time of each solver (after a warm-up run that
builds the cached track modes and compiles the kernel; the fast solver on
its default basis and on every mode), their ratio, time steps per second
and the peak memory of the process.  Speed is measured
here, never in the tests.

Options: ``--repeat N`` (fast solver runs, median reported),
``--no-reference`` (skip the slow reference solver and the accuracy line:
the largest difference between the two solvers' wear spectra per 1/3-octave
band, 10-100 mm, against the 0.12 dB gate).

It also runs the passage with the patch with memory
(``Model(tangential_contact="transient")``, docs/model.md §10) and
prints its time beside the steady one's, as a multiple (target: at most
2), with the calls of its node pass per time step (a trial and the
solution, as a rule: docs/model.md §10, "In the passage").
"""

from __future__ import annotations

import argparse
import resource
import statistics
import sys
import time


def _peak_mb() -> float:
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return kb / 1024.0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m railcorr.bench",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--no-reference", action="store_true")
    args = ap.parse_args(argv)

    from railcorr import params, passage
    from railcorr import roughness as rough

    track = params.SILENT_TRACK
    wheel = params.ICM3_PASSENGER
    prof = rough.synthesize(rough.initial_spectrum(), length_m=track.length,
                            seed=1)
    t0 = time.perf_counter()
    warm = passage.simulate(track, wheel, prof, solver="fast")
    t_warm = time.perf_counter() - t0
    steps = warm.diagnostics["steps"]
    times, loops = [], []
    for _ in range(max(1, args.repeat)):
        res = passage.simulate(track, wheel, prof, solver="fast")
        times.append(res.diagnostics["total_s"])
        loops.append(res.diagnostics["loop_s"])
    fast = statistics.median(times)
    every = passage.Numerics(f_max_hz=passage.EVERY_MODE)
    passage.simulate(track, wheel, prof, solver="fast", numerics=every)
    t_every = statistics.median(
        passage.simulate(track, wheel, prof, solver="fast",
                         numerics=every).diagnostics["total_s"]
        for _ in range(max(1, args.repeat)))
    trans = passage.Model(tangential_contact="transient")
    passage.simulate(track, wheel, prof, solver="fast", model=trans)
    t_runs = [passage.simulate(track, wheel, prof, solver="fast",
                               model=trans).diagnostics
              for _ in range(max(1, args.repeat))]
    t_tr = statistics.median(d["total_s"] for d in t_runs)
    t_tr_loop = statistics.median(d["loop_s"] for d in t_runs)
    rows = [
        ("track model", f"{track.n_bays} bays, {track.elements_per_bay} "
                        f"elements/bay, {res.diagnostics['modes']} modes"),
        ("passage", f"20 evaluated bays + run-in, {steps} steps of "
                    f"{res.numerics.dt * 1e3:g} ms"),
        ("first run (modes + compile)", f"{t_warm:.2f} s"),
        ("fast solver per passage", f"{fast:.3f} s (median of {len(times)}; "
                                    f"time loop {statistics.median(loops):.3f} s;"
                                    " target <= 0.2 s)"),
        ("fast: steps per second", f"{steps / fast:,.0f} "
                                   f"({1e6 * fast / steps:.1f} us per step)"),
        ("fast on every mode (f_max_hz=None)",
         f"{t_every:.3f} s ({warm.diagnostics['modes']} of "
         f"{passage.complex_modes(track, float('inf')).n_modes} modes kept "
         "by default)"),
        ("fast, transient contact", f"{t_tr:.3f} s (time loop "
                                    f"{t_tr_loop:.3f} s; "
                                    f"{t_tr / fast:.2f} x the steady passage,"
                                    f" loop {t_tr_loop / statistics.median(loops):.2f} x; "
                                    "target <= 2 x; "
                                    f"{t_runs[0]['transient_calls_per_step']:.2f}"
                                    " calls of the node pass per time step)"),
    ]
    if not args.no_reference:
        ref = passage.simulate(track, wheel, prof, solver="reference")
        t_ref = ref.diagnostics["total_s"]
        # the accuracy kept: wear spectra per 1/3-octave band, 10-100 mm
        bands = [passage.wear_spectrum([r], lambda_min_m=0.010,
                                       lambda_max_m=0.100) for r in (res, ref)]
        diff = float((bands[0] - bands[1]).abs().max())
        rows += [("reference solver per passage", f"{t_ref:.2f} s"),
                 ("speed-up fast / reference", f"{t_ref / fast:.1f} x "
                                               "(target >= 35 x)"),
                 ("wear per band, fast - reference",
                  f"<= {diff:.3f} dB, 10-100 mm (gate 0.12 dB)")]
    rows.append(("peak memory (process)", f"{_peak_mb():.0f} MB "
                                          "(target < 1 GB)"))
    width = max(len(k) for k, _ in rows)
    for k, v in rows:
        print(f"{k:<{width}}  {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
