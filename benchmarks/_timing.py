"""Timing and memory helpers shared by the benchmark scripts (run them
from anywhere: ``python benchmarks/bench_*.py`` puts this folder on
``sys.path``)."""

import resource
import time


def best_of(fn, repeat: int, before=None) -> float:
    """Shortest wall-clock time of ``repeat`` calls of ``fn``, s.

    ``before``, if given, runs (untimed) ahead of every call, e.g. to clear
    a cache so that each call is timed cold.
    """
    times = []
    for _ in range(repeat):
        if before is not None:
            before()
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def peak_rss_mb():
    """Peak resident memory of this process and of its finished children
    (the largest of them: a pool's workers), MB (``ru_maxrss``, kB)."""
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return own / 1024.0, kids / 1024.0
