"""
Tooth contact analysis and the arm of meshing force
===================================================

The face gear is generated from its shaper; the tooth contact analysis (TCA) solves, at each
pinion angle, for the point where the pinion and face-gear flanks touch. Its distance from the
gear's axis over a mesh cycle is the arm of meshing force r_m(t) of eq 36, which cases 2 and 3 of
the dynamic model take as their time-varying input (as a Fourier series).
"""

import matplotlib.pyplot as plt
import numpy as np

from modelgen.models.facegear.geometry.arm import fit_arm
from modelgen.models.facegear.geometry.radial_limits import checked_design
from modelgen.models.facegear.geometry.tca import tooth_contact_analysis
from modelgen.parameter_sets import find

params = find("facegear").resolve(None, None)
design = checked_design(dict(params.values), modified=True)
result = tooth_contact_analysis(design)
active = result.in_active()
print(
    f"{result.contact} contact; active cycle {np.degrees(result.active[0]):.2f} .. {np.degrees(result.active[1]):.2f} deg"
)

fit = fit_arm(result, params["contact_ratio"], params["arm_harmonics"])
phi = np.array([p.phi_1 for p in result.points])
fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
ax.plot(np.degrees(phi[active]), result.arm[active], ".", label="TCA")
ax.set_xlabel("pinion rotation (deg)")
ax.set_ylabel("arm of meshing force r_m (mm)")
ax.set_title("modified face-gear drive")
ax.legend()
plt.show()
print("fitted series:", fit)
