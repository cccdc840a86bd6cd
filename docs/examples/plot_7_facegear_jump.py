"""
The face gear's jump window
===========================

The unmodified face-gear drive (constant arm, rectangular mesh stiffness) at 600 N m: up and down
sweeps across 5270-5340 rpm, with the impacts located inside the step (`locate_impacts=True`, the
crossings of delta = +-B found exactly). Between the folds at 5286.3 and 5318.9 rpm (continuation
finds them) two period-1 motions coexist: the up sweep stays on the lower branch until it jumps near
5315 rpm, the down sweep on the upper one down to about 5290 rpm (on this 2.5 rpm grid: printed
below). The upper branch is the one whose teeth separate: its least delta falls below B.
"""

import matplotlib.pyplot as plt
import numpy as np

import modelgen

model = modelgen.load_model(case="unmodified")
ds = modelgen.sweep(
    model,
    np.linspace(5270, 5340, 29),
    600,
    direction="both",
    transient_periods=600,
    record_periods=16,
    locate_impacts=True,
)
for window in modelgen.jump_windows(ds):
    print(window)

fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True, layout="constrained")
for direction, style in (("up", "o-b"), ("down", "s--r")):
    sweep = ds.sel(direction=direction)
    axes[0].plot(ds["speed"], 1e6 * sweep["delta_rms"], style, ms=3, label=f"{direction} sweep")
    axes[1].plot(ds["speed"], 1e6 * sweep["delta_min"], style, ms=3, label=f"{direction} sweep")
axes[1].axhline(1e6 * model.params["half_backlash"], color="k", lw=0.8, label="B: the teeth separate below")
axes[0].set_ylabel("rms of delta (um)")
axes[1].set_ylabel("min of delta (um)")
axes[1].set_xlabel("pinion speed (rpm)")
axes[0].set_title("face gear, unmodified, 600 N m")
axes[0].legend()
axes[1].legend(fontsize="small")
plt.show()
