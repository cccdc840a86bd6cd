"""Step-halving study of the fixed-step RK4 (chooses the defaults of modelgen.simulate).

For each case, torque and speed, runs the default step count and twice and four times as many
steps over the same transient, and prints the change of the last Poincaré point when the step is
halved, relative to the Poincaré point's size (positions and velocities each by their largest
entry). The criterion: halving from the default changes period-1 points by < 1e-6. Also prints
whether the response is period-1 (spread of the Poincaré deflections) and has impacts: with tooth
separation the kink of f(delta) limits RK4 to low order, and the criterion is out of reach.
Run: python benchmarks/convergence.py [--transient 300]
"""

from __future__ import annotations

import argparse

import numpy as np

import modelgen
from modelgen.simulate import run, steps_per_period


def change(P: np.ndarray, Q: np.ndarray) -> float:
    half = len(P) // 2
    return max(
        np.max(np.abs(P[:half] - Q[:half])) / np.max(np.abs(Q[:half])),
        np.max(np.abs(P[half:] - Q[half:])) / np.max(np.abs(Q[half:])),
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--transient", type=int, default=300)
    args = ap.parse_args()
    print(
        f"{'case':>10} {'torque':>6} {'rpm':>6} {'steps':>6} {'default->1/2':>13} {'1/2->1/4':>10} {'period-1':>9} {'impacts':>8}"
    )
    for case in (1, "unmodified", 3):
        model = modelgen.load_model(case=case)
        for torque in (600.0, 10.0):
            for rpm in (100.0, 2900.0, 3000.0, 6000.0, 9900.0, 10000.0):
                n = steps_per_period(model, rpm)
                points = []
                for factor in (1, 2, 4):
                    r = run(
                        model,
                        rpm,
                        torque,
                        transient_periods=args.transient,
                        record_periods=8,
                        steps=n * factor,
                    )
                    points.append(r)
                spread = np.ptp(points[-1].poincare[:, 4]) / np.max(np.abs(points[-1].poincare[:, 4]))
                impacts = points[-1].separation_periods + points[-1].backside_periods
                print(
                    f"{case!s:>10} {torque:6.0f} {rpm:6.0f} {n:6d} "
                    f"{change(points[0].poincare[-1], points[1].poincare[-1]):13.1e} "
                    f"{change(points[1].poincare[-1], points[2].poincare[-1]):10.1e} "
                    f"{'yes' if spread < 1e-6 else 'no':>9} {'yes' if impacts else 'no':>8}"
                )


if __name__ == "__main__":
    main()
