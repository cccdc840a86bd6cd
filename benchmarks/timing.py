"""Shared by the benchmark scripts: the best of a few wall-clock timings (least disturbed by a
shared machine)."""

from __future__ import annotations

import time


def best(fn, repeat: int = 3) -> float:
    """Seconds of the fastest of `repeat` calls of fn()."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def paired(a, b, repeat: int = 5) -> tuple[float, float, float]:
    """(best seconds of a(), best of b(), median of the ratios a/b of calls made in turn): the
    ratio of neighbouring calls holds when the machine's speed drifts between them."""
    ta, tb, ratios = [], [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        a()
        t1 = time.perf_counter()
        b()
        t2 = time.perf_counter()
        ta.append(t1 - t0)
        tb.append(t2 - t1)
        ratios.append((t1 - t0) / (t2 - t1))
    return min(ta), min(tb), sorted(ratios)[len(ratios) // 2]
