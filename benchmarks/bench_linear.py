"""Timing of the linear growth model (railcorr.linear).

    python benchmarks/bench_linear.py            # best of 3 repeats
    python benchmarks/bench_linear.py --repeat 5

Targets (set when the linear model was specified, for interactive use in
notebook 06 and the dashboard): a whole spectrum for one parameter set in
<= 50 ms once the track's receptances are computed, and a 100-design sweep
in seconds.
Wall-clock times, best of ``--repeat`` runs, after a warm-up that compiles
the numba kernels and builds the FE model.  ``cold`` means the memoised
receptances were cleared first (a new track or speed), ``warm`` that they
were reused (the same track and speed again).
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from railcorr import linear as lin
from railcorr import params

import _timing  # benchmarks/_timing.py


def best_of(fn, repeat: int, clear: bool = False) -> float:
    """Shortest wall-clock time of ``repeat`` calls, s (``clear``: cold,
    the linear model's receptance memo emptied before each call)."""
    return _timing.best_of(
        fn, repeat, before=lin.clear_receptance_memo if clear else None)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    r = args.repeat
    track = params.SILENT_TRACK
    pax = params.ICM3_PASSENGER
    t0 = time.perf_counter()
    lin.wear_transfer(track, pax, 130.0)                 # compile + build
    warm_up = time.perf_counter() - t0
    f = np.geomspace(150.0, 6000.0, 220)
    rows = [
        ("warm-up (numba compile or cache load, FE build)", warm_up),
        ("receptances, 50 bays, 220 frequencies, 8 positions",
         best_of(lambda: lin.receptances(track, f, 8), r)),
        ("receptances, 50 bays, 220 frequencies, 16 positions",
         best_of(lambda: lin.receptances(track, f, 16), r)),
        ("wear_transfer, 11 band centres, cold",
         best_of(lambda: lin.wear_transfer(track, pax, 130.0), r, True)),
        ("wear_transfer, 11 band centres, warm",
         best_of(lambda: lin.wear_transfer(track, pax, 130.0), r)),
        ("wear_spectrum, 11 bands x 20 nodes x 16 positions, cold",
         best_of(lambda: lin.wear_spectrum(track, pax, 130.0), r, True)),
        ("wear_spectrum, warm",
         best_of(lambda: lin.wear_spectrum(track, pax, 130.0), r)),
        ("growth_rate, passenger + freight, cold",
         best_of(lambda: lin.growth_rate(
             track, [params.PASSENGER_TRAFFIC, params.FREIGHT_TRAFFIC]),
             r, True)),
        ("growth_rate, passenger + freight, warm",
         best_of(lambda: lin.growth_rate(
             track, [params.PASSENGER_TRAFFIC, params.FREIGHT_TRAFFIC]), r)),
        ("wear_spectrum, harmonic balance M = 4, cold",
         best_of(lambda: lin.wear_spectrum(track, pax, 130.0, harmonics=4),
                 r, True)),
    ]
    pads = np.geomspace(100e6, 2e9, 10)
    designs = {f"pad {k / 1e6:.0f} MN/m": dataclasses.replace(
        track, pad=dataclasses.replace(track.pad, stiffness=float(k)))
        for k in pads}
    speeds = np.linspace(60.0, 200.0, 10)
    t0 = time.perf_counter()
    lin.clear_receptance_memo()
    table = lin.sweep(designs, params.PASSENGER_TRAFFIC, speeds)
    rows.append((f"sweep: 10 pads x 10 speeds = 100 designs, cold "
                 f"({len(table)} rows)", time.perf_counter() - t0))
    many = {f"pad {k / 1e6:.1f}": dataclasses.replace(
        track, pad=dataclasses.replace(track.pad, stiffness=float(k)))
        for k in np.geomspace(100e6, 2e9, 100)}
    t0 = time.perf_counter()
    lin.sweep(many, params.PASSENGER_TRAFFIC)
    rows.append(("sweep: 100 different tracks at 130 km/h, cold",
                 time.perf_counter() - t0))
    width = max(len(k) for k, _ in rows)
    print(f"railcorr.linear on the 50-bay Silent Track model (best of {r})")
    for k, v in rows:
        print(f"{k:<{width}}  {v * 1e3:9.1f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
