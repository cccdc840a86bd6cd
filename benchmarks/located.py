"""Located impacts: what `run(..., locate_impacts=True)` (the generated `NAME_run_rk4_located`)
costs against the plain kernel, and what it buys through impacts.

1. ns per RK4 step of both kernels on an impact-free and on an impacting speed, each from a
   state on its attractor, over whole runs in one call; timed interleaved, best of several, so a
   shared machine's load hits both alike (the ratio is within this run).
2. The step-halving study of benchmarks/convergence.py (default -> 1/2 and 1/2 -> 1/4 of the step,
   change of the last Poincaré point, positions and velocities each relative to their largest
   entry) for both kernels at impacting period-1 speeds.

Prints figures; asserts nothing. Run: python benchmarks/located.py [--transient 300] [--repeat 15]
"""

from __future__ import annotations

import argparse

import numpy as np

import modelgen
from timing import best  # benchmarks/timing.py, beside this script
from modelgen.simulate import run, steps_per_period

# (case, torque, rpm): impacting speeds. The first two are the README's step-count table; case 2
# at 3100 rpm and the light load at 10000 rpm are the impacting period-1 speeds found beside them.
IMPACTING = (
    ("unmodified", 600.0, 3000.0),
    ("unmodified", 600.0, 10000.0),
    (2, 600.0, 3100.0),
    ("unmodified", 10.0, 10000.0),
)
COST = (("impact-free", 1, 600.0, 5651.0), ("impacting", "unmodified", 600.0, 3000.0))


def change(P: np.ndarray, Q: np.ndarray) -> float:
    half = len(P) // 2
    return max(
        np.max(np.abs(P[:half] - Q[:half])) / np.max(np.abs(Q[:half])),
        np.max(np.abs(P[half:] - Q[half:])) / np.max(np.abs(Q[half:])),
    )


def cost(models, repeat: int, periods: int) -> None:
    print(
        f"{'speed':>12} {'case':>10} {'torque':>6} {'rpm':>6} {'steps':>6} {'plain ns':>9} {'located ns':>11} "
        f"{'ratio':>6} {'crossings/period':>17}"
    )
    for label, case, torque, rpm in COST:
        model = models[case]
        n = steps_per_period(model, rpm)
        X0 = run(model, rpm, torque, transient_periods=300, record_periods=1, locate_impacts=True).final_state
        kernels = {
            located: (
                lambda located=located: run(
                    model,
                    rpm,
                    torque,
                    transient_periods=periods - 1,
                    record_periods=1,
                    initial_state=X0,
                    locate_impacts=located,
                )
            )
            for located in (False, True)
        }
        pairs = [(best(kernels[False], 1), best(kernels[True], 1)) for _ in range(repeat)]
        plain, located = (min(p[k] for p in pairs) / (periods * n) * 1e9 for k in (0, 1))
        crossings = (
            run(
                model,
                rpm,
                torque,
                transient_periods=0,
                record_periods=20,
                initial_state=X0,
                locate_impacts=True,
            ).split_steps
            / 20
        )
        print(
            f"{label:>12} {case!s:>10} {torque:6.0f} {rpm:6.0f} {n:6d} {plain:9.1f} {located:11.1f} "
            f"{located / plain:6.2f} {crossings:17.1f}"
        )


def halving(models, transient: int) -> None:
    print(
        f"{'case':>10} {'torque':>6} {'rpm':>6} {'steps':>6} {'plain default->1/2':>19} {'1/2->1/4':>9} "
        f"{'located default->1/2':>21} {'1/2->1/4':>9} {'period-1':>9} {'impacts':>8}"
    )
    for case, torque, rpm in IMPACTING:
        model = models[case]
        n = steps_per_period(model, rpm)
        figures = []
        for located in (False, True):
            points = [
                run(
                    model,
                    rpm,
                    torque,
                    transient_periods=transient,
                    record_periods=8,
                    steps=n * k,
                    locate_impacts=located,
                )
                for k in (1, 2, 4)
            ]
            figures += [
                change(points[0].poincare[-1], points[1].poincare[-1]),
                change(points[1].poincare[-1], points[2].poincare[-1]),
            ]
        last = points[-1]
        spread = np.ptp(last.poincare[:, 4]) / np.max(np.abs(last.poincare[:, 4]))
        impacts = "back" if last.backside_periods else "yes" if last.separation_periods else "no"
        print(
            f"{case!s:>10} {torque:6.0f} {rpm:6.0f} {n:6d} {figures[0]:19.1e} {figures[1]:9.1e} {figures[2]:21.1e} "
            f"{figures[3]:9.1e} {'yes' if spread < 1e-6 else f'{spread:.0e}':>9} {impacts:>8}"
        )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--transient", type=int, default=300, help="mesh periods before the Poincaré points")
    ap.add_argument("--repeat", type=int, default=15, help="interleaved timings of each kernel")
    ap.add_argument("--periods", type=int, default=400, help="mesh periods per timed run")
    args = ap.parse_args()
    models = {case: modelgen.load_model(case=case, backend="c") for case in (1, 2, "unmodified")}
    print("cost per RK4 step (a whole run in one call, from a state on the attractor):")
    cost(models, args.repeat, args.periods)
    print("\nstep halving through impacts (impacts: yes = tooth separation, back = also back-side contact):")
    halving(models, args.transient)


if __name__ == "__main__":
    main()
