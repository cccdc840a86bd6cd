"""What continuation buys over sweeping: the spur pair's two folds located to 1e-6 in Omega by
continuation, against up and down sweeps fine enough (dOmega = 1e-3) to place the jumps to 1e-3;
and the face gear's period-1 branch over 5500-7500 rpm against a 101-speed up/down sweep. Both
measured in the same run; prints the times and their ratio."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import best  # noqa: E402

import modelgen  # noqa: E402
from modelgen.analysis import jump_windows  # noqa: E402
from modelgen.orbits.shooting import shoot  # noqa: E402
from modelgen.orbits.continuation import continue_orbit  # noqa: E402


def spur() -> None:
    m = modelgen.load_model(model="spur")
    folds = []

    def continuation():
        branch = continue_orbit(m, shoot(m, 0.6, 0.1, [1.1, 0.0]), (0.6, 1.2), speed_tol=1e-6)
        folds[:] = sorted(e.rpm for e in branch.bifurcations if e.kind == "fold")

    windows = []

    def sweeps():
        omega = np.round(np.arange(0.6, 1.2000001, 1e-3), 6)
        ds = modelgen.sweep(
            m,
            omega,
            0.1,
            direction="both",
            transient_periods=400,
            record_periods=40,
            initial_state=[1.1, 0.0],
            workers=1,
        )
        ds["amplitude"] = (ds["delta_max"] - ds["delta_min"]) / 2
        windows[:] = jump_windows(ds, "amplitude", rtol=0.1)

    t_c, t_s = best(continuation, 3), best(sweeps, 1)
    w = windows[0]
    print(f"spur: continuation {t_c:.2f} s, folds at Omega = {folds[0]:.6f}, {folds[1]:.6f} (to 1e-6)")
    print(
        f"spur: up/down sweeps of 601 speeds {t_s:.2f} s, jumps at {w.jump_down_rpm:.3f}, {w.jump_up_rpm:.3f} (to 1e-3)"
    )
    print(f"spur: sweeps / continuation = {t_s / t_c:.1f}")


def face_gear() -> None:
    m = modelgen.load_model(case=2)
    start = modelgen.run(m, 5500.0, 600.0, transient_periods=400, record_periods=1).final_state
    count = []

    def continuation():
        branch = continue_orbit(m, shoot(m, 5500.0, 600.0, start), (5500.0, 7500.0))
        count[:] = [len(branch.rpm)]

    def sweeps():
        modelgen.sweep(
            m,
            np.linspace(5500.0, 7500.0, 101),
            600.0,
            direction="both",
            transient_periods=300,
            record_periods=32,
            workers=1,
        )

    t_c, t_s = best(continuation, 1), best(sweeps, 1)
    print(
        f"face gear 600 N m case 2: continuation of {count[0]} orbits over 5500-7500 rpm {t_c:.2f} s; "
        f"up/down sweep of 101 speeds {t_s:.2f} s (1 core each); ratio {t_s / t_c:.2f}"
    )


if __name__ == "__main__":
    spur()
    face_gear()
