"""
Shooting, continuation and Floquet multipliers
==============================================

`shoot` finds a periodic orbit by Newton's method on the period map (its monodromy matrix from the
variational equation, integrated in the generated C); its eigenvalues are the Floquet multipliers:
inside the unit circle the orbit is stable. `continue_orbit` follows the orbit in speed by
pseudo-arclength continuation, through folds, and marks the bifurcations.
"""

import matplotlib.pyplot as plt
import numpy as np

import modelgen

spur = modelgen.load_model(model="spur")
start = modelgen.run(spur, 0.6, 0.1, transient_periods=300, record_periods=1).final_state  # a guess
orbit = modelgen.shoot(spur, 0.6, 0.1, start)
print("multipliers at Omega = 0.6:", np.round(orbit.multipliers, 4))

branch = modelgen.continue_orbit(spur, orbit, speed_range=(0.6, 1.1))
for b in branch.bifurcations:
    print(b)

speeds = branch.speed
largest = np.max(np.abs(branch.multipliers), axis=1)
fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
ax.plot(speeds, largest, ".-")
ax.axhline(1.0, color="k", lw=0.8)
ax.set_xlabel("excitation frequency Omega (1)")
ax.set_ylabel("largest |Floquet multiplier|")
plt.show()
