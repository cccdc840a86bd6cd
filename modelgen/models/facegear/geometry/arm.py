"""The arm of meshing force over one mesh cycle, and its N-term series (eq 36) for the dynamics.

Over one cycle the loaded pair is the TCA's active pair; at the transfer to the next pair the arm
jumps. The cycle's phase matches the mesh stiffness of eq 40: double-tooth contact starts at
theta = 0 and lasts 2 pi (ICR - 1), and the unloaded transfer sits in its middle, theta = pi (ICR - 1).
The fit has cosine as well as sine terms (eq 36 prints only sines): the phase needs them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from modelgen.models.facegear.geometry.tca import TCAResult
from modelgen.fourier import FourierSeries


@dataclass(frozen=True)
class ArmFit:
    theta: np.ndarray  # mesh phase, rad
    arm: np.ndarray  # TCA arm at theta, mm
    series: FourierSeries  # in mm
    max_error: float  # relative to the mean arm
    rms_error: float


def arm_cycle(result: TCAResult, contact_ratio: float, samples: int = 720) -> tuple[np.ndarray, np.ndarray]:
    """(theta, r_m) over one mesh period, theta = 0 at the start of double-tooth contact.

    The TCA's arm over its active interval (a cubic spline in phi_1), shifted so that the
    transfer to the next pair sits at theta = pi (ICR - 1).

    Parameters
    ----------
    result : TCAResult
        From `modelgen.models.facegear.geometry.tca.tooth_contact_analysis`.
    contact_ratio : float
        The Tregold contact ratio ICR, in [1, 2).
    samples : int
        Mesh phases, evenly spaced over [0, 2 pi).

    Returns
    -------
    theta : ndarray, shape (samples,)
        The mesh phases, rad.
    r_m : ndarray, shape (samples,)
        The arm of meshing force at each, mm.

    Examples
    --------
    >>> from modelgen.parameter_sets import find
    >>> from modelgen.models.facegear.geometry.radial_limits import checked_design
    >>> params = find("facegear").resolve(None, None)
    >>> design = checked_design(dict(params.values), modified=True)
    >>> from modelgen.models.facegear.geometry.arm import arm_cycle
    >>> from modelgen.models.facegear.geometry.tca import tooth_contact_analysis
    >>> theta, r_m = arm_cycle(tooth_contact_analysis(design), params["contact_ratio"])
    >>> theta.shape, round(float(r_m.min()), 2), round(float(r_m.max()), 2)
    ((720,), 49.76, 56.55)
    """
    pitch = result.design.pitch
    start = result.active[0]
    transfer = np.pi * (contact_ratio - 1.0)
    theta = 2.0 * np.pi * np.arange(samples) / samples
    phi = start + np.mod(theta - transfer, 2.0 * np.pi) / (2.0 * np.pi) * pitch
    spline = CubicSpline(result.phi_1, result.arm)
    return theta, spline(phi)


def fit_arm(result: TCAResult, contact_ratio: float, harmonics: int, samples: int = 720) -> ArmFit:
    """Least-squares Fourier series of `harmonics` terms to the arm over one cycle.

    Parameters
    ----------
    result : TCAResult
        From `modelgen.models.facegear.geometry.tca.tooth_contact_analysis`.
    contact_ratio : float
        The Tregold contact ratio ICR, in [1, 2): it places the cycle (`arm_cycle`).
    harmonics : int
        Cosine and sine terms of the series.
    samples : int
        Mesh phases of the cycle fitted.

    Returns
    -------
    ArmFit
        The cycle fitted (`theta`, `arm`), the `series` (mm), and its largest and rms errors
        relative to the mean arm.

    Examples
    --------
    >>> from modelgen.parameter_sets import find
    >>> from modelgen.models.facegear.geometry.radial_limits import checked_design
    >>> params = find("facegear").resolve(None, None)
    >>> design = checked_design(dict(params.values), modified=True)
    >>> from modelgen.models.facegear.geometry.arm import fit_arm
    >>> from modelgen.models.facegear.geometry.tca import tooth_contact_analysis
    >>> result = tooth_contact_analysis(design)
    >>> fit = fit_arm(result, params["contact_ratio"], params["arm_harmonics"])
    >>> fit.series.harmonics, round(fit.series.mean, 2)  # mm
    (5, 52.63)
    >>> round(fit.max_error, 3), round(fit.rms_error, 3)
    (0.065, 0.012)
    """
    theta, arm = arm_cycle(result, contact_ratio, samples)
    columns = [np.ones_like(theta)]
    for k in range(1, harmonics + 1):
        columns += [np.cos(k * theta), np.sin(k * theta)]
    coefficients, *_ = np.linalg.lstsq(np.stack(columns, axis=1), arm, rcond=None)
    series = FourierSeries(float(coefficients[0]), tuple(coefficients[1::2]), tuple(coefficients[2::2]))
    error = series(theta) - arm
    return ArmFit(
        theta,
        arm,
        series,
        float(np.max(np.abs(error)) / series.mean),
        float(np.sqrt(np.mean(error**2)) / series.mean),
    )
