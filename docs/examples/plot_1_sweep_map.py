"""
A speed sweep and its bifurcation map
=====================================

Every speed of a sweep runs independently (in lanes of the vectorised kernel, on all cores); the
Dataset holds the Poincaré section of each speed. Plotted against the speed, the sections are the
bifurcation map: one point per speed where the motion is period-1, several where it is period-n,
a cloud where it is not periodic.
"""

import matplotlib.pyplot as plt
import numpy as np

import modelgen

spur = modelgen.load_model(model="spur", overrides={"F_a": 0.05})
ds = modelgen.sweep(spur, np.linspace(0.4, 1.6, 240), 0.1, transient_periods=300, record_periods=32)
print(dict(ds.sizes), "lanes per kernel call:", ds.attrs["lanes"])

section = ds["poincare"].sel(state="delta")
fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
for k in range(ds.sizes["period"]):
    ax.plot(ds["speed"], section.isel(period=k), ",k")
ax.set_xlabel("excitation frequency Omega (1)")
ax.set_ylabel("delta at the end of each period (1)")
ax.set_title("spur pair with backlash, F_m = 0.1, F_a = 0.05")
plt.show()

# %%
# Which speeds lose contact (the teeth separate) and which hit the back flank:
impacting = ds["speed"].values[ds["separation_periods"].values > 0]
print(f"teeth separate from Omega = {impacting.min():.3f} to {impacting.max():.3f}")
