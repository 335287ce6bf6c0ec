"""Timing helper shared by the benchmark scripts (run them from anywhere:
``python benchmarks/bench_*.py`` puts this folder on ``sys.path``)."""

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
