"""Nonlinear analysis of runs and sweeps: arrays (or Datasets) in, answers with their evidence out.

motion      period-1, period-n, transient, quasi-periodic, chaotic or diverged, from a Poincaré sequence
lyapunov    largest Lyapunov exponent: of any rhs with its Jacobian, or of a gear model at a speed
impacts     no impact / single-sided / double-sided impact per speed
jumps       hysteresis windows and jump speeds from an up and a down sweep
bifurcations  period doublings, chaotic speeds and onsets, first impacts, windows at given speeds, of a sweep
attractors  coexisting attractors at one speed, from many initial states
spectra     spectra in mesh orders and the amplitudes of mesh harmonics
resonance   modes with their mesh strain and damping, the Campbell diagram's crossings
dynamic_factor  the in-contact linear steady state: the unloading ratio and the rating dynamic factor
sources     which resonance a phenomenon comes from, read off the response's harmonics
basins, regimes  basins of attraction, speed x load regime charts
"""

from modelgen.analysis.attractors import Attractor, coexisting_attractors
from modelgen.analysis.bifurcations import (
    PeriodDoubling,
    chaos_onsets,
    chaotic_speeds,
    first_impact,
    motion_classes,
    period_doublings,
    up_down_classes,
)
from modelgen.analysis.impacts import impact_class
from modelgen.analysis.jumps import JumpWindow, jump_windows
from modelgen.analysis.lyapunov import lyapunov, lyapunov_exponent
from modelgen.analysis.motion import Motion, classify_motion
from modelgen.analysis.spectra import mesh_harmonics, spectrum

__all__ = [
    "Attractor",
    "JumpWindow",
    "Motion",
    "PeriodDoubling",
    "chaos_onsets",
    "chaotic_speeds",
    "classify_motion",
    "coexisting_attractors",
    "first_impact",
    "impact_class",
    "jump_windows",
    "lyapunov",
    "lyapunov_exponent",
    "mesh_harmonics",
    "motion_classes",
    "period_doublings",
    "spectrum",
    "up_down_classes",
]
