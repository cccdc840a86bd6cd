"""Figures of the tooth contact analysis (the paper's Fig 3): the contact points on the face-gear
tooth and the arm of the meshing force. Thin layer: a TCA result in, PNG out (drawn with pyplot;
the backend is the caller's: the command line sets Agg)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from modelgen.plots.figure_tools import save_figure


def on_tooth(radius: np.ndarray, height: np.ndarray, design) -> np.ndarray:
    """Where points lie on the face-gear tooth's surface: within the face width and below the top land.

    Parameters
    ----------
    radius : array_like, shape (n,)
        The points' radii in the face gear's frame, mm.
    height : array_like, shape (n,)
        Their heights z_2, mm.
    design : FaceGearDesign
        The drive's geometry (its face width and top land).

    Returns
    -------
    ndarray of bool, shape (n,)
        True where the point is on the tooth.
    """
    return (
        (radius >= design.inner_radius) & (radius <= design.outer_radius) & (height <= design.face_top + 1e-9)
    )


def _masked(values: np.ndarray, keep: np.ndarray) -> np.ndarray:
    return np.where(keep, values, np.nan)  # a gap in the drawn line where the point leaves the tooth


def contact_path(result, path: Path) -> Path:
    """The paper's Fig 3a: contact points on the face-gear tooth (radius against height).

    They are drawn only where they lie on the tooth (`on_tooth`), with the face width's ends and
    the top land marked: contact lines for line contact (the standard drive), the path and its
    active part for point contact (the modified drive).

    Parameters
    ----------
    result : TCAResult
        From `modelgen.models.facegear.geometry.tca.tooth_contact_analysis` of a design
        (`modelgen.models.facegear.geometry.radial_limits.checked_design`).
    path : path
        Where the PNG is written (its folder is created).

    Returns
    -------
    Path
        The written figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile
    >>> from pathlib import Path
    >>> from modelgen.models.facegear.geometry.radial_limits import checked_design
    >>> from modelgen.models.facegear.geometry.tca import tooth_contact_analysis
    >>> from modelgen.parameter_sets import find
    >>> from modelgen.models.facegear.figures import contact_path
    >>> values = dict(find("facegear").resolve(None, None).values)  # the face gear's parameter file
    >>> result = tooth_contact_analysis(checked_design(values, modified=True))
    >>> result.contact
    'point'
    >>> png = contact_path(result, Path(tempfile.mkdtemp()) / "fig3a-contact.png")
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    fig, ax = plt.subplots(figsize=(7, 4.5))
    d = result.design
    ax.axvspan(d.inner_radius, d.outer_radius, color="0.93", label="face width")
    for r in (d.inner_radius, d.outer_radius):
        ax.axvline(r, color="k", lw=0.8, ls=":")
    active = result.in_active()
    points = np.array([p.face_point for p in result.points])
    radius = np.hypot(points[:, 0], points[:, 1])
    if result.contact == "line":
        for line in result.lines[:: max(1, len(result.lines) // 12)]:
            r_line = np.hypot(line[:, 0], line[:, 1])
            keep = on_tooth(r_line, line[:, 2], d)
            ax.plot(_masked(r_line, keep), _masked(line[:, 2], keep), "r-", lw=1)
        ax.plot([], [], "r-", label="contact lines (standard drive)")
    else:
        keep = on_tooth(radius, points[:, 2], d)
        ax.plot(
            _masked(radius, keep),
            _masked(points[:, 2], keep),
            "-",
            color="0.6",
            lw=1,
            label="path (all pairs' range)",
        )
        ax.plot(
            _masked(radius, keep & active),
            _masked(points[:, 2], keep & active),
            "b.-",
            label="active contact (modified drive)",
        )
    ax.axhline(d.face_top, color="k", lw=0.8, ls="--", label="top land")
    ax.plot([], [], ":", color="k", lw=0.8, label="ends of the face width")
    ax.set_xlabel("face-gear radius (mm)")
    ax.set_ylabel("height z_2 (mm)")
    ax.set_title(f"Contact on the face-gear tooth ({result.contact} contact)")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path)


def arm_of_meshing_force(result, fit, path: Path) -> Path:
    """The paper's Fig 3b: the arm against pinion rotation, and its fitted series over a cycle.

    Parameters
    ----------
    result : TCAResult
        From `modelgen.models.facegear.geometry.tca.tooth_contact_analysis`: the arm over the whole range and the
        active pair's part (left panel).
    fit : ArmFit or None
        From `modelgen.models.facegear.geometry.arm.fit_arm` of the result (point contact): the arm over one mesh
        cycle and its series (right panel, left empty for None).
    path : path
        Where the PNG is written (its folder is created).

    Returns
    -------
    Path
        The written figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile
    >>> from pathlib import Path
    >>> from modelgen.models.facegear.geometry.arm import fit_arm
    >>> from modelgen.models.facegear.geometry.radial_limits import checked_design
    >>> from modelgen.models.facegear.geometry.tca import tooth_contact_analysis
    >>> from modelgen.parameter_sets import find
    >>> from modelgen.models.facegear.figures import arm_of_meshing_force
    >>> params = find("facegear").resolve(None, None)  # the face gear's parameter file
    >>> result = tooth_contact_analysis(checked_design(dict(params.values), modified=True))
    >>> fit = fit_arm(result, params["contact_ratio"], params["arm_harmonics"])
    >>> png = arm_of_meshing_force(result, fit, Path(tempfile.mkdtemp()) / "fig3b-arm.png")
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    active = result.in_active()
    axes[0].plot(np.degrees(result.phi_1), result.arm, "-", color="0.6", lw=1, label="TCA, whole range")
    axes[0].plot(np.degrees(result.phi_1[active]), result.arm[active], "b-", lw=2, label="active pair")
    axes[0].set_xlabel("pinion rotation (deg)")
    axes[0].set_ylabel("arm r_m (mm)")
    axes[0].legend(loc="best")
    if fit is not None:
        axes[1].plot(fit.theta / (2 * np.pi), fit.arm, "b-", lw=2, label="TCA, one mesh cycle")
        axes[1].plot(
            fit.theta / (2 * np.pi),
            fit.series(fit.theta),
            "k--",
            label=f"{fit.series.harmonics}-term series (max err {100 * fit.max_error:.1f} %)",
        )
        axes[1].set_xlabel("mesh phase (periods)")
        axes[1].set_ylabel("arm r_m (mm)")
        axes[1].legend(loc="best")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path)
