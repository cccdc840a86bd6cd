"""Sweep-engine benchmark: ns per RK4 step (generated kernel vs a hand-written C loop, same flags),
ms per mesh period of scipy's solve_ivp (RK45, rtol 1e-8) and of CasADi's CVODES, and the wall
time of a full bifurcation map (1000 speeds x (300 + 100) mesh periods at 600 N m, all cores).

Prints figures (ratios within this run); asserts nothing.
Run: python benchmarks/sweep.py [--speeds 1000] [--skip-map]
"""

from __future__ import annotations

import argparse
import ctypes
import os
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import modelgen
from timing import best  # benchmarks/timing.py, beside this script
from modelgen import build
from modelgen.simulate import run, stage_table, steps_per_period
from modelgen.sweeps import sweep

HERE = Path(__file__).resolve().parent


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rpm", type=float, default=5651.0)
    ap.add_argument("--torque", type=float, default=600.0)
    ap.add_argument("--speeds", type=int, default=1000)
    ap.add_argument("--skip-map", action="store_true")
    args = ap.parse_args()
    rpm, torque = args.rpm, args.torque
    model = modelgen.load_model(case=1, backend="c")
    steps = steps_per_period(model, rpm)
    periods = 400
    print(
        f"facegear case 1, {rpm:g} rpm, {torque:g} N m: {steps} RK4 steps per mesh period; "
        f"compiler flags {' '.join(build.CFLAGS)}"
    )

    # generated kernel, called as the hand-written one is: a whole run in one C call (one recorded
    # period, so its figures cost what they cost in a sweep)
    table = stage_table(model, steps)
    p = model.parameter_vector(torque)
    h = 1.0 / (model.mesh_frequency(rpm) * steps)
    X0, Xg, Xh = np.zeros(10), np.empty(10), np.empty(10)
    poincare, stats, counts = np.empty(10), np.empty(8), np.zeros(3, dtype=np.int64)
    kernel = model.backend.kernels[
        "run_rk4"
    ].cfunction  # bound from model.json; called bare, as the hand-written one
    generated = lambda: kernel(  # noqa: E731
        X0.ctypes.data,
        table.ctypes.data,
        p.ctypes.data,
        steps,
        h,
        periods - 1,
        1,
        1e3,  # noqa: E731
        Xg.ctypes.data,
        poincare.ctypes.data,
        stats.ctypes.data,
        counts.ctypes.data,
        None,
        1,
    )

    # the hand-written loop, compiled with the same flags through the same cache
    lib = build.load(build.build((HERE / "handwritten_facegear.c").read_text(), "handwritten_facegear"))
    hand = lib.hand_run_rk4
    hand.restype = ctypes.c_int
    v, L, d = ctypes.c_void_p, ctypes.c_long, ctypes.c_double
    hand.argtypes = [v, v, v, L, d, L, v]
    handwritten = lambda: hand(  # noqa: E731
        X0.ctypes.data, table.ctypes.data, p.ctypes.data, steps, h, periods, Xh.ctypes.data
    )  # noqa: E731
    # interleaved, best of 9 each: a shared machine's load then hits both alike
    pairs = [(best(generated, 1), best(handwritten, 1)) for _ in range(9)]
    t_gen, t_hand = min(g for g, _ in pairs), min(k for _, k in pairs)
    ns_gen, ns_hand = (t / (periods * steps) * 1e9 for t in (t_gen, t_hand))
    agree = np.max(np.abs(Xg - Xh) / np.maximum(np.abs(Xh), 1e-300))
    print(
        f"\nns per RK4 step: generated {ns_gen:.1f}, hand-written {ns_hand:.1f} "
        f"(generated / hand-written = {ns_gen / ns_hand:.2f}; final states agree to {agree:.1e})"
    )

    # scipy solve_ivp, RK45, rtol 1e-8, through the model's rhs (the Python-level way)
    n_ivp = 10
    T = n_ivp / model.mesh_frequency(rpm)
    t0 = time.perf_counter()
    sol = solve_ivp(
        lambda t, X: model.rhs(t, X, rpm, torque), (0, T), np.zeros(10), method="RK45", rtol=1e-8, atol=1e-12
    )
    t_ivp = (time.perf_counter() - t0) / n_ivp
    # CasADi CVODES (adaptive BDF) through modelgen's cvodes method, integrator built beforehand
    n_cv = 40
    run(model, rpm, torque, transient_periods=0, record_periods=n_cv, method="cvodes")
    t_cv = (
        best(lambda: run(model, rpm, torque, transient_periods=0, record_periods=n_cv, method="cvodes"), 2)
        / n_cv
    )
    t_rk = best(lambda: run(model, rpm, torque, transient_periods=periods - 1, record_periods=1)) / periods
    print(
        f"ms per mesh period: generated RK4 {t_rk * 1e3:.4f}, scipy solve_ivp RK45 {t_ivp * 1e3:.2f} "
        f"({sol.t.size} steps for {n_ivp} periods), CasADi cvodes {t_cv * 1e3:.3f}"
    )
    print(
        f"speed-up of the generated RK4: {t_ivp / t_rk:.0f}x over solve_ivp (goal >= 2000x), "
        f"{t_cv / t_rk:.0f}x over cvodes (goal >= 30x)"
    )

    if args.skip_map:
        return
    speeds = np.linspace(100.0, 10000.0, args.speeds)
    total_steps = sum(steps_per_period(model, s) for s in speeds) * 400
    cores = os.cpu_count()
    t0 = time.perf_counter()
    ds = sweep(model, speeds, 600.0, transient_periods=300, record_periods=100)
    wall = time.perf_counter() - t0
    print(
        f"\nfull map: {args.speeds} speeds x (300 + 100) mesh periods at 600 N m, {cores} cores: {wall:.1f} s "
        f"(goal <= 30 s on 2 cores); {total_steps:.2e} RK4 steps, {wall * cores / total_steps * 1e9:.0f} core-ns per step; "
        f"{int(ds['diverged'].sum())} diverged"
    )


if __name__ == "__main__":
    main()
