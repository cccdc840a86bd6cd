"""Nonlinear analysis of runs and sweeps: arrays (or Datasets) in, answers with their evidence out.

motion      period-n, transient, quasi-periodic, chaotic or diverged, from a Poincaré sequence
lyapunov    largest Lyapunov exponent: of any rhs with its Jacobian, or of a gear model at a speed
impacts     no impact / single-sided / double-sided impact per speed
jumps       hysteresis windows and jump speeds from an up and a down sweep
attractors  coexisting attractors at one speed, from many initial states
spectra     spectra in mesh orders and the amplitudes of mesh harmonics
"""

from modelgen.analysis.attractors import Attractor, coexisting_attractors
from modelgen.analysis.impacts import impact_class
from modelgen.analysis.jumps import JumpWindow, jump_windows
from modelgen.analysis.lyapunov import lyapunov, lyapunov_exponent
from modelgen.analysis.motion import Motion, classify_motion
from modelgen.analysis.spectra import mesh_harmonics, spectrum

__all__ = [
    "Attractor", "JumpWindow", "Motion", "classify_motion", "coexisting_attractors", "impact_class",
    "jump_windows", "lyapunov", "lyapunov_exponent", "mesh_harmonics", "spectrum",
]
