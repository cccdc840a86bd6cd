"""The face gear's time-varying inputs for each case, as Fourier series in the mesh phase.

Cases (Sect. 3.1-3.2 of the paper):
  1             constant arm, constant mesh stiffness
  2             time-varying arm (eq 36), constant mesh stiffness
  3             time-varying arm and time-varying mesh stiffness (eq 40)
  "unmodified"  constant arm, time-varying mesh stiffness (Sect. 3.1, Figs 6-9)
"""

from __future__ import annotations

from dataclasses import dataclass

from modelgen.models.facegear import gearing
from modelgen.errors import ParameterError
from modelgen.models.facegear.parameter_file import FaceGearParameters
from modelgen.fourier import FourierSeries

CASES: dict[object, tuple[bool, bool]] = {  # case -> (arm varies, mesh stiffness varies)
    1: (False, False),
    2: (True, False),
    3: (True, True),
    "unmodified": (False, True),
}


@dataclass(frozen=True)
class MeshInputs:
    """Series of each input (by the generated code's input names) and the teeth that set f_m."""

    series: tuple[tuple[str, FourierSeries], ...]
    teeth: int  # f_m = teeth * rpm / 60

    def as_dict(self) -> dict[str, FourierSeries]:
        return dict(self.series)


def check_case(case: object) -> object:
    """Return the case if it is one of CASES, else refuse it with the list."""
    if isinstance(case, (bool, float)) or case not in CASES:
        raise ParameterError(f"case {case!r} is unknown: choose one of 1, 2, 3 or 'unmodified'")
    return case


def mesh_inputs(params: FaceGearParameters, case: object) -> MeshInputs:
    """k_m(theta), r_m(theta) and eta(theta) of the given case; theta = 2 pi f_m t."""
    arm_varies, stiffness_varies = CASES[check_case(case)]
    v = params.values
    if stiffness_varies:
        k_m = gearing.rectangular_mesh_stiffness(v["k_0"], v["contact_ratio"], v["mesh_stiffness_harmonics"])
    else:
        k_m = FourierSeries.constant(v["k_0"])
    if arm_varies:
        r_m = FourierSeries(
            v["r_m"], tuple(v["arm_harmonic_cos_amplitudes"]), tuple(v["arm_harmonic_amplitudes"])
        )  # eq 36
    else:
        r_m = FourierSeries.constant(v["r_m"])
    eta = FourierSeries(1.0, (), (v["load_ratio"],))  # eq 47: 1 + rho sin(2 pi f_m t)
    return MeshInputs((("k_m", k_m), ("r_m", r_m), ("eta", eta)), int(v["teeth_pinion"]))
