"""What the dynamic-factor map buys: where the teeth separate, from the linear steady state, against
the sweep that finds the same speeds by integrating to the attractor. Face gear, unmodified, 600 N m,
5000-7500 rpm; both on one core in the same run; prints the times, their ratio and the speeds each
finds."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import best  # noqa: E402

import modelgen  # noqa: E402
from modelgen.analysis.dynamic_factor import dynamic_factor_map  # noqa: E402
from modelgen.sweeps import sweep  # noqa: E402


def onsets(rpm: np.ndarray, mask: np.ndarray) -> list[float]:
    return [float(rpm[k]) for k in range(len(rpm)) if mask[k] and (k == 0 or not mask[k - 1])]


def main() -> None:
    model = modelgen.load_model(case="unmodified")
    speeds = np.linspace(5000, 7500, 101)
    dynamic_factor_map(model, speeds[:2], 600.0, sources=("all",))  # builds and warms
    out = {}
    t_all = best(lambda: out.update(df=dynamic_factor_map(model, speeds, 600.0, sources=("all",))), repeat=2)
    t_sources = best(lambda: dynamic_factor_map(model, speeds, 600.0), repeat=2)
    t_sweep = best(
        lambda: out.update(
            ds=sweep(
                model, speeds, 600.0, direction="up", transient_periods=300, record_periods=20, workers=1
            )
        ),
        repeat=2,
    )
    df, ds = out["df"], out["ds"]
    print(f"face gear unmodified, 600 N m, {len(speeds)} speeds 5000-7500 rpm, 1 core:")
    print(f"dynamic-factor map (all inputs): {t_all:.2f} s; by source (all, k_m, eta): {t_sources:.2f} s")
    print(f"up sweep, 300 + 20 mesh periods per speed: {t_sweep:.2f} s; sweep / map = {t_sweep / t_all:.1f}")
    print(f"teeth separate (DF rises through 1) at: {', '.join(f'{s:.0f}' for s in df.reaching(1.0))} rpm")
    print(
        "up sweep first separates at: "
        f"{', '.join(f'{s:.0f}' for s in onsets(ds['rpm'].values, ds['separation_periods'].values > 0))} rpm"
    )


if __name__ == "__main__":
    main()
