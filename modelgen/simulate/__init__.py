"""One speed, one run: transient then record, returning the Poincaré section and the per-speed figures.

Two methods:
  "rk4"     fixed-step Runge-Kutta 4 with an integer number of steps per mesh period, the whole run
            inside one call of the generated C (`NAME_run_rk4`); the inputs are tabulated once at
            the stage phases, which do not depend on the speed. With `locate_impacts=True`
            (`NAME_run_rk4_located`) every step in which delta crosses +-B is split at the crossing,
            as in the flow, so RK4 keeps its order through impacts instead of dropping to first.
  "cvodes"  CasADi's adaptive CVODES (BDF) on the same CasADi Functions, in the mesh phase
            theta = 2 pi f_m t, sampled at the same phases; the reference the default is checked by.

Rooms: `runs` (run, run_point, the step rule at a speed, the size checks), `rk4` and `cvodes` (one
method each), `result` (RunResult). This package's names are theirs, re-exported.
"""

from modelgen.runtime.plan import DIVERGENCE_BOUND
from modelgen.runtime.point import stage_table
from modelgen.simulate.cvodes import phase_dae
from modelgen.simulate.result import RunResult, Statistics, kernel_result
from modelgen.simulate.rk4 import input_coefficients
from modelgen.simulate.runs import check_size, initial, run, run_point, steps_per_period

__all__ = [
    "DIVERGENCE_BOUND",
    "RunResult",
    "Statistics",
    "check_size",
    "initial",
    "input_coefficients",
    "kernel_result",
    "phase_dae",
    "run",
    "run_point",
    "stage_table",
    "steps_per_period",
]
