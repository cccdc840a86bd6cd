"""The face-gear drive of the seed paper (6DOF, eqs 1-28), the first shipped model, and its wing:
the paper's own code, apart from the generic framework it uses.

The model: its equations are the model file `model.toml`; its parameters `reference.toml`
(read by `parameter_file`); its inputs per case `inputs`; its parameter-set plugin `parameter_set`;
the speeds the paper claims `paper`.

The wing (one way down, .importlinter's facegear-wing contract; no generic module imports it):
  commands   the `tca`, `reproduce` and `calibrate` commands (entry points of modelgen.commands)
  reproduce  `modelgen reproduce`: the runs and figures of Sect. 3, the claims graded, report.md
  calibration  `modelgen calibrate`: what the paper does not give, against Sect. 3.3's speeds
  figures    Fig 3: the contact path on the tooth, the arm of meshing force
  geometry   generation, TCA, radial limits, the arm series, the modification fit (Sect. 2.2-2.3)
  gearing    the face gear's formulas: contact ratio, stiffness series, shafts (eqs 37-45)
"""

from pathlib import Path

NAME = "facegear"
MODEL_FILE = Path(__file__).with_name("model.toml")
