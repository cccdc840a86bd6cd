"""Shared by the benchmark scripts: the best of a few wall-clock timings (least disturbed by a
shared machine), how much two processes do against one, and the lane kernel called bare."""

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


def _spin(n: int) -> int:
    total = 0
    for i in range(n):
        total += i * i
    return total


def two_process_scaling(n: int = 4_000_000) -> float:
    """How much more work two processes do at once than one (2.0 on two whole cores): a VM's
    cores may share one physical core's units, and every "on 2 cores" figure is bounded by this."""
    import multiprocessing  # noqa: PLC0415 (only this measurement needs it)

    one = best(lambda: _spin(n))
    with multiprocessing.get_context("fork").Pool(2) as pool:
        pool.map(_spin, [1000, 1000])  # the workers started before the timing
        two = best(lambda: pool.map(_spin, [n, n]))
    return 2.0 * one / two


def bare_lanes(model, speeds, steps: int, periods: int, load: float = 600.0):
    """A function that runs `speeds` (W at a time, the last batch's spare lanes repeating its last
    speed) through the plain lane kernel called bare, from rest, `periods` periods of `steps` steps
    at `load`: what benchmarks/lanes.py and step_flops.py time per trajectory-step."""
    import numpy as np  # noqa: PLC0415 (only the lane timings need these)

    from modelgen.simulate import stage_table  # noqa: PLC0415

    width, kernel = model.backend.lane_kernel()
    n, table = len(model.state_names), stage_table(model, steps)
    P = np.ascontiguousarray(np.repeat(model.parameter_vector(load)[:, None], width, axis=1))
    batches = []
    for first in range(0, len(speeds), width):
        group = np.asarray(speeds[first : first + width], dtype=float)
        group = np.concatenate([group, np.repeat(group[-1:], width - len(group))])
        batches.append(np.array([1.0 / (model.mesh_frequency(s) * steps) for s in group]))

    def run() -> None:
        X_final, poincare, stats = np.empty((n, width)), np.empty((1, n, width)), np.empty((8, width))
        counts, codes = np.zeros((3, width), dtype=np.int64), np.zeros(width, dtype=np.int64)
        for h in batches:
            kernel(
                X0=np.zeros((n, width)), u_table=table, p=P, h=h, lanes=width, steps=steps,
                n_transient=periods - 1, n_record=1, bound=1e3, X_final=X_final, poincare=poincare,
                stats=stats, counts=counts, codes=codes, series=None, stride=1,
            )  # fmt: skip

    return run
