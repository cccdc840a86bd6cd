"""Lane-kernel benchmark: ns per trajectory-step of NAME_run_rk4_lanes (W lanes in lockstep, vector
instructions) against the scalar NAME_run_rk4, both called bare on the same speeds, steps and
periods; and the same batch of runs through the Python API (`run_lanes` against `run` one by one).
With --map, the 1000-speed x (300 + 100)-period bifurcation map with lanes against the scalar path,
on all cores.

Prints figures (ratios within this run); asserts nothing.
With --basins, 200 x 200 basin maps at 5651 rpm (cases 1 and 2); with --regimes, a 60-load x
1000-speed regime chart.

With --calibrate, `modelgen calibrate`'s scoring of three backlash candidates as lanes against one by one.

Run: python benchmarks/lanes.py [--runs 64] [--map] [--basins] [--regimes] [--calibrate]
"""

from __future__ import annotations

import argparse
import os

import numpy as np

import modelgen
from timing import bare_lanes, best, two_process_scaling  # benchmarks/timing.py, beside this script
from modelgen import build
from modelgen.lanes import lane_width, run_lanes
from modelgen.simulate import stage_table, steps_per_period


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument(
        "--runs", type=int, default=64, help="trajectories (a multiple of the lane width is fairest)"
    )
    ap.add_argument("--steps", type=int, default=128)
    ap.add_argument(
        "--regimes", action="store_true", help="also a 60-load x 1000-speed regime chart (case 1)"
    )
    ap.add_argument(
        "--basins", action="store_true", help="also 200 x 200 basin maps at 5651 rpm (cases 1 and 2)"
    )
    ap.add_argument("--periods", type=int, default=100)
    ap.add_argument(
        "--calibrate",
        action="store_true",
        help="also calibrate's scoring of 3 candidates, lanes against one by one",
    )
    ap.add_argument(
        "--map", action="store_true", help="also the 1000-speed map, lanes against the scalar path"
    )
    args = ap.parse_args()
    model = modelgen.load_model(case="unmodified", backend="c")
    width = model.backend.lane_kernel()[0]
    scalar_kernel = model.backend.kernels["run_rk4"]
    speeds = np.linspace(2000.0, 9000.0, args.runs)
    steps, periods, n = args.steps, args.periods, len(model.state_names)
    table = stage_table(model, steps)
    p = model.parameter_vector(600.0)
    print(
        f"facegear (unmodified), 600 N m, {args.runs} speeds 2000-9000 rpm, {steps} steps x {periods} periods"
    )
    print(
        f"this machine: two processes do {two_process_scaling():.2f}x the work of one (2.00 on two whole cores)"
    )
    print(
        f"lane width {width} (host: {build.host_cpu().split('|')[0].strip()}); "
        f"lane build flags {' '.join(build.vector_flags(model.name, width))}"
    )

    def scalar():
        X_final, poincare, stats = np.empty(n), np.empty((1, n)), np.empty(8)
        counts = np.zeros(3, dtype=np.int64)
        for s in speeds:
            scalar_kernel(
                X0=np.zeros(n),
                u_table=table,
                p=p,
                steps=steps,
                h=1.0 / (model.mesh_frequency(s) * steps),
                n_transient=periods - 1,
                n_record=1,
                bound=1e3,
                X_final=X_final,
                poincare=poincare,
                stats=stats,
                counts=counts,
                series=None,
                stride=1,
            )

    lanes = bare_lanes(model, speeds, steps, periods)

    trajectory_steps = len(speeds) * steps * periods
    t_scalar, t_lanes = best(scalar), best(lanes)
    print(
        f"kernels called bare:  scalar {1e9 * t_scalar / trajectory_steps:6.2f} ns per trajectory-step, "
        f"lanes {1e9 * t_lanes / trajectory_steps:6.2f} ns: {t_scalar / t_lanes:.2f}x"
    )

    def api_scalar():
        for s in speeds:
            modelgen.run(model, s, 600.0, transient_periods=periods - 1, record_periods=1, steps=steps)

    def api_lanes():
        run_lanes(model, speeds, 600.0, transient_periods=periods - 1, record_periods=1, steps=steps)

    a_scalar, a_lanes = best(api_scalar), best(api_lanes)
    print(
        f"through the API:      run one by one {a_scalar * 1e3:7.1f} ms, run_lanes {a_lanes * 1e3:7.1f} ms: "
        f"{a_scalar / a_lanes:.2f}x"
    )

    def api_located(lanes):
        if lanes:
            return lambda: run_lanes(
                model,
                speeds,
                600.0,
                transient_periods=periods - 1,
                record_periods=1,
                steps=steps,
                locate_impacts=True,
            )
        return lambda: [
            modelgen.run(
                model,
                s,
                600.0,
                transient_periods=periods - 1,
                record_periods=1,
                steps=steps,
                locate_impacts=True,
            )
            for s in speeds
        ]

    l_scalar, l_lanes = best(api_located(False)), best(api_located(True))
    print(
        f"located (steps split at +-B): run one by one {l_scalar * 1e3:7.1f} ms, run_lanes {l_lanes * 1e3:7.1f} ms: "
        f"{l_scalar / l_lanes:.2f}x"
    )
    # what locating costs the lanes: the most that locating crossings inside the lanes could save
    split = sum(r.split_steps for r in api_located(True)())
    print(
        f"located lanes take {l_lanes / a_lanes:.2f}x the time of plain lanes on the same speeds; "
        f"{split} crossings located in {len(speeds) * steps} recorded trajectory-steps "
        f"({100 * split / (len(speeds) * steps):.2f} %), each a scalar split step"
    )

    from modelgen.analysis.lyapunov import lyapunov, lyapunov_speeds

    chaotic = [6600.0 + 10 * k for k in range(8)]
    one = best(lambda: [lyapunov(model, s, 600.0, transient_periods=100, periods=100) for s in chaotic])
    paired = best(lambda: lyapunov_speeds(model, chaotic, 600.0, transient_periods=100, periods=100))
    print(
        f"Lyapunov exponents at 8 speeds (100 + 100 periods): one by one {one:.3f} s, in lane pairs {paired:.3f} s: "
        f"{one / paired:.2f}x"
    )

    if args.calibrate:
        from modelgen.models.facegear.calibration import REFERENCE, score_many

        choices = [dict(REFERENCE, half_backlash=b) for b in (20e-6, 50e-6, 100e-6)]
        options = dict(speeds=51, transient=1000, record=100)
        one = best(lambda: score_many(choices, lanes=False, **options), 1)
        together = best(lambda: score_many(choices, **options), 1)
        print(
            f"calibrate's scoring of 3 backlash candidates (case 2, up + down sweeps of 51 speeds, 1000 + 100 "
            f"periods, located) on {os.cpu_count()} cores: one by one {one:.1f} s, as lanes {together:.1f} s: "
            f"{one / together:.2f}x"
        )

    if args.map:
        rpms = np.linspace(100.0, 10000.0, 1000)
        cores = os.cpu_count()

        def scalar_map():
            modelgen.sweep(model, rpms, 600.0, transient_periods=300, record_periods=100, lanes=False)

        def lane_map():
            modelgen.sweep(model, rpms, 600.0, transient_periods=300, record_periods=100, lanes=True)

        m_scalar, m_lanes = best(scalar_map, 1), best(lane_map, 1)
        print(
            f"1000-speed x 400-period map on {cores} cores: scalar path {m_scalar:.2f} s, lanes {m_lanes:.2f} s: "
            f"{m_scalar / m_lanes:.2f}x (lane width {lane_width(model)})"
        )

    if args.basins:
        grid = {"delta": (-2e-4, 4e-4, 200), "delta_dot": (-0.2, 0.2, 200)}
        for case in (1, 2):
            m = modelgen.load_model(case=case, backend="c")
            steps = steps_per_period(m, 5651.0)
            t = best(lambda m=m: modelgen.basins(m, 5651.0, 600.0, grid=grid), 1)
            work = 200 * 200 * 400 * steps
            print(
                f"200 x 200 basin map, case {case}, 5651 rpm, 300 + 100 periods of {steps} steps on {os.cpu_count()} "
                f"cores: {t:.1f} s ({work:.3g} trajectory-steps, {1e9 * t * os.cpu_count() / work:.1f} core-ns each)"
            )

    if args.regimes:
        m = modelgen.load_model(case=1, backend="c")
        rpms, loads = np.linspace(100.0, 10000.0, 1000), np.linspace(10.0, 600.0, 60)
        t = best(lambda: modelgen.regime_chart(m, rpms, loads, transient_periods=300, record_periods=100), 1)
        print(
            f"60-load x 1000-speed regime chart, case 1, up chains, 300 + 100 periods, {os.cpu_count()} cores: "
            f"{t:.1f} s (goal <= 240 s)"
        )


if __name__ == "__main__":
    main()
