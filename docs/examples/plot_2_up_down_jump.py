"""
Up and down sweeps: the jump window
===================================

An up sweep starts each speed from the previous speed's final state (as a drive run up slowly), a
down sweep the same from above. Where the two disagree, two attractors coexist: the jump window.
"""

import matplotlib.pyplot as plt
import numpy as np

import modelgen

spur = modelgen.load_model(model="spur")
ds = modelgen.sweep(
    spur, np.linspace(0.6, 1.1, 101), 0.1, direction="both", transient_periods=300, record_periods=16
)
for window in modelgen.jump_windows(ds):
    print(window)

fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
for direction, style in (("up", "-b"), ("down", "--r")):
    ax.plot(ds["speed"], ds["delta_rms"].sel(direction=direction), style, label=direction)
ax.set_xlabel("excitation frequency Omega (1)")
ax.set_ylabel("rms of delta (1)")
ax.legend()
plt.show()
