"""Set-up of a new track before its first passage, its memory, and growth on
a dask LocalCluster.

    python benchmarks/bench_track_setup.py              # all of it
    python benchmarks/bench_track_setup.py --no-dask    # without the cluster

A *new* track is the Silent Track with another pad stiffness (nothing
cached).  Its set-up split: FE build, undamped modes (all of them), complex
modes (``Numerics.eigen_method`` "dense": ``scipy.linalg.eig`` of the
reduced first-order system; "refined": railcorr.passage.eigen), and the
passage tables (wheel path, filtered roughness, Hertz tables, start state,
element tables).  Targets (issue 16): a new 50-bay track <= 2 s to its first
passage; peak memory < 1 GB per worker.  Wall-clock, one run each (a new
track is set up once); the ratios are measured in the same run.  Peak
memory: numpy's allocations during each set-up (tracemalloc) and the
process's peak resident set (``resource.getrusage``, whole run).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import resource
import time
import tracemalloc

import numpy as np

from railcorr import params, passage, remedies
from railcorr import roughness as rough
from railcorr import track as trk
from railcorr.passage import modes as pm
from railcorr.passage.setup import _prepare, _quasi_static_start

TARGET_S = 2.0
TARGET_GB = 1.0
_NEW = iter(range(1, 10_000))    # every case its own (uncached) track


def _new_track(n_bays, irregular):
    k = 1.0 + 0.01 * next(_NEW)
    base = params.SILENT_TRACK
    tr = dataclasses.replace(base, n_bays=n_bays, pad=dataclasses.replace(
        base.pad, stiffness=k * base.pad.stiffness))
    return remedies.random_spacing(tr, 0.035, seed=0) if irregular else tr


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def setup_split(n_bays, irregular, method):
    """Seconds of each set-up part and the peak of numpy memory, GB."""
    tr = _new_track(n_bays, irregular)
    # the paper's 20 evaluated bays where they fit
    numerics = passage.Numerics(evaluated_bays=min(20, n_bays - 14),
                                eigen_method=method)
    prof = rough.synthesize(rough.initial_spectrum(), length_m=tr.length,
                            seed=0)
    tracemalloc.start()
    model, t_fe = _timed(lambda: trk.build(tr))
    _, t_und = _timed(lambda: pm._modes(tr, math.inf))
    cm, t_cm = _timed(lambda: pm.complex_modes(tr, math.inf, method))

    def tables():
        S = _prepare(tr, params.ICM3_PASSENGER, prof,
                     params.PASSENGER_TRAFFIC.speed, params.CONTACT, numerics)
        u0, v0, _ = _quasi_static_start(S, model)
        cm.start(model, u0, v0)
        pm._element_tables(S.dofs, cm, S.dt)

    _, t_tab = _timed(tables)
    peak = tracemalloc.get_traced_memory()[1] / 1e9
    tracemalloc.stop()
    return dict(fe=t_fe, undamped=t_und, complex=t_cm, tables=t_tab,
                total=t_fe + t_und + t_cm + t_tab, peak_gb=peak,
                method=cm.method, n_dof=model.n_dof)


def dask_line(n_workers=2):
    """grow (20 bays, 4 evaluated, 2 realisations) serial and on a cluster."""
    import distributed

    from railcorr import growth

    tr = dataclasses.replace(params.SILENT_TRACK, n_bays=20)
    kw = dict(n_realisations=2, numerics=passage.Numerics(evaluated_bays=4),
              progress=False)
    growth.grow(tr, params.PASSENGER_TRAFFIC, executor="serial", **kw)  # warm
    serial, t_serial = _timed(lambda: growth.grow(
        tr, params.PASSENGER_TRAFFIC, executor="serial", **kw))
    with distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1,
                                  processes=True, dashboard_address=None
                                  ) as cluster, \
            distributed.Client(cluster) as client:
        ex = client.get_executor()
        growth.grow(tr, params.PASSENGER_TRAFFIC, executor=ex, **kw)  # warm
        on_dask, t_dask = _timed(lambda: growth.grow(
            tr, params.PASSENGER_TRAFFIC, executor=ex, **kw))
        worker_gb = max(client.run(_peak_gb).values())
    same = np.array_equal(serial.spectra.to_numpy(),
                          on_dask.spectra.to_numpy())
    return t_serial, t_dask, same, worker_gb


def _peak_gb():
    """Peak resident set of this process, GB.

    Linux: ``VmHWM`` of /proc/self/status (reset when a process starts; a
    forked worker's ``ru_maxrss`` would still show its parent's peak), else
    ``resource.getrusage`` (kB on Linux).
    """
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return float(line.split()[1]) / 1e6
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-dask", action="store_true",
                    help="skip the LocalCluster line")
    ap.add_argument("--bays", type=int, nargs="+", default=[20, 50])
    args = ap.parse_args(argv)
    # compile the refinement's kernel (cached on disk) outside the timing
    setup_split(20, False, "refined")
    print(f"a new track to its first passage (target <= {TARGET_S:g} s, "
          f"numpy peak < {TARGET_GB:g} GB)")
    print(f"{'model':>16} {'n_dof':>5} {'modes':>7} {'FE s':>6} "
          f"{'undamped s':>10} {'complex s':>9} {'tables s':>8} "
          f"{'total s':>7} {'/target':>7} {'peak GB':>7}")
    for n_bays in args.bays:
        for irregular in (False, True):
            rows = {m: setup_split(n_bays, irregular, m)
                    for m in ("dense", "refined")}
            name = f"{n_bays} bays {'irr.' if irregular else 'reg.'}"
            for m, r in rows.items():
                print(f"{name:>16} {r['n_dof']:>5} {r['method']:>7} "
                      f"{r['fe']:6.3f} {r['undamped']:10.3f} "
                      f"{r['complex']:9.3f} {r['tables']:8.3f} "
                      f"{r['total']:7.3f} {r['total'] / TARGET_S:7.2f} "
                      f"{r['peak_gb']:7.3f}")
            print(f"{'':>16} refined / dense, complex modes "
                  f"{rows['refined']['complex'] / rows['dense']['complex']:.3f}"
                  f", total {rows['refined']['total'] / rows['dense']['total']:.3f}")
    print(f"process peak resident set {_peak_gb():.3f} GB "
          f"(target < {TARGET_GB:g} GB per worker)")
    if not args.no_dask:
        try:
            t_s, t_d, same, w_gb = dask_line()
        except ImportError:
            print("dask.distributed not installed: pip install -e "
                  ".[distributed]")
        else:
            print(f"grow, 20 bays, 4 evaluated, 2 realisations: serial "
                  f"{t_s:.2f} s, 2-worker LocalCluster {t_d:.2f} s "
                  f"(x{t_s / t_d:.2f}), bit-identical: {same}, worker peak "
                  f"{w_gb:.3f} GB (target < {TARGET_GB:g} GB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
