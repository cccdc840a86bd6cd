"""modelgen: energy expressions of a gear drive -> verified nonlinear dynamic model.

The pipeline (each stage a module, passing frozen data one way):
  spec (modelgen.spec, modelgen.models)   -> derive (sympy)  -> derivation_page, emit (C, CasADi)
  -> build (compile, cache) -> runtime (Model) -> simulate (one run) -> sweeps -> plots, cli

The entry points below are imported on first use (PEP 562), so that `import modelgen.derive` (the
symbolic stages) loads neither CasADi nor xarray: `modelgen.load_model`, a model at an operating
point (`Model.at` -> `OperatingPoint`) and a run's settings (`RunPlan`), `run`, `sweep`, the orbit
tools `shoot`, `continue_orbit`, `trace`, and the sweep analyses `up_down_classes`, `period_doublings`,
`chaos_onsets`, `jump_windows`. Every submodule is an attribute too (`modelgen.analysis`); the flow
over mesh periods is `modelgen.orbits.flow.flow`, with the orbit family (`modelgen.orbits`).
"""

from __future__ import annotations

import importlib
import importlib.util

from modelgen.errors import BuildError, DerivationError, GeneratedFilesError, ModelgenError, ParameterError
from modelgen.version import __version__

_LAZY = {  # name -> the module that defines it
    "Model": "modelgen.runtime",
    "load_model": "modelgen.runtime",
    "OperatingPoint": "modelgen.runtime.point",
    "RunPlan": "modelgen.runtime.plan",
    "RunResult": "modelgen.simulate",
    "run": "modelgen.simulate",
    "sweep": "modelgen.sweeps",
    "sweep_loads": "modelgen.sweeps",
    "sweep_states": "modelgen.sweeps",
    "sweep_variants": "modelgen.sweeps",
    "PeriodicOrbit": "modelgen.orbits.shooting",
    "shoot": "modelgen.orbits.shooting",
    "Branch": "modelgen.orbits.continuation",
    "continue_orbit": "modelgen.orbits.continuation",
    "trace": "modelgen.orbits.continuation",
    "PeriodDoubling": "modelgen.analysis.bifurcations",
    "up_down_classes": "modelgen.analysis.bifurcations",
    "period_doublings": "modelgen.analysis.bifurcations",
    "chaos_onsets": "modelgen.analysis.bifurcations",
    "jump_windows": "modelgen.analysis.jumps",
    "run_lanes": "modelgen.lanes",
    "basins": "modelgen.analysis.basins",
    "regime_chart": "modelgen.analysis.regimes",
}

__all__ = [
    "BuildError",
    "DerivationError",
    "GeneratedFilesError",
    "ModelgenError",
    "ParameterError",
    "__version__",
    *_LAZY,
]


def __getattr__(name: str) -> object:
    """An entry point of `_LAZY` or a submodule, imported now and kept."""
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
    elif not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        value = importlib.import_module(f"{__name__}.{name}")
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
