"""
Writing a model file: a spur pair with time-varying mesh stiffness
==================================================================

A model is a TOML file of energies: modelgen derives Lagrange's equations with sympy, writes the
derivation as a document, emits C and CasADi, compiles and checks them. Here the shipped spur pair
is given a mesh stiffness that varies with the mesh phase, k(theta) = 1 + 0.2 cos(theta), and
regenerated into a folder of our own.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import modelgen
from modelgen.cli import main

text = (Path(modelgen.__file__).parent / "models" / "spur" / "model.toml").read_text()
text = text.replace('name = "spur"', 'name = "spur_tvms"')
text = text.replace("mean = 1.0 }", "mean = 1.0, cos = [0.2] }", 1)  # the mesh stiffness k(theta)
folder = Path(tempfile.mkdtemp())
(folder / "spur_tvms.toml").write_text(text)
main(["regenerate", "--model", str(folder / "spur_tvms.toml"), "--out", str(folder / "generated")])
print(sorted(p.name for p in (folder / "generated" / "spur_tvms").iterdir()))

model = modelgen.load_model(model=str(folder / "generated" / "spur_tvms"))
ds = modelgen.sweep(model, np.linspace(0.3, 2.4, 211), 0.1, transient_periods=300, record_periods=16)
fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
ax.plot(ds["speed"], ds["delta_rms"], label="k(theta) = 1 + 0.2 cos theta")
ax.set_xlabel("excitation frequency Omega (1)")
ax.set_ylabel("rms of delta (1)")
ax.legend()
plt.show()
# %%
# The parametric resonance near Omega = 2 (twice the natural frequency) is the time-varying
# stiffness's; the constant-stiffness spur pair has none there.
