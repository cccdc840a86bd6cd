"""Tooth contact analysis over a meshing cycle (Sect. 2.3): for each pinion rotation phi_1, the
point where the pinion and the face gear share position and normal, solved from the previous one.

Unknowns (theta_1, u_1) on the pinion flank, (theta_s, phi_s) on the face-gear flank (its
generating parameters), and the face-gear rotation phi_2; five equations (position, and the
normals' agreement). The transmission error is phi_2 - phi_1 N_p / N_g; the arm of meshing force
(eq 35) is the contact point's distance from the face-gear axis. Where the five equations are
singular the contact is a line (a shaper identical to the pinion), which is traced with u_1 fixed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from modelgen.errors import ModelgenError
from modelgen.models.facegear.geometry.design import FaceGearDesign
from modelgen.models.facegear.geometry.surfaces import broadcast, numeric

TOLERANCE = 1e-11  # mm, on the residual


@dataclass(frozen=True)
class ContactPoint:
    phi_1: float
    unknowns: np.ndarray  # theta_1, u_1, theta_s, phi_s, phi_2
    face_point: np.ndarray  # x_2, y_2, z_2 in the face gear's frame, mm
    arm: float  # eq 35, mm
    transmission_error: float  # rad
    residual: float  # mm
    edges: tuple[str, ...] = ()


@dataclass(frozen=True)
class TCAResult:
    design: FaceGearDesign
    contact: str  # "point" or "line"
    points: tuple[ContactPoint, ...]  # the contact (points, or line centroids) along phi_1
    active: tuple[float, float]  # the pinion-angle interval in which this tooth pair carries the load
    lines: tuple[np.ndarray, ...] = field(default=(), repr=False)  # line contact: the points of each line

    @property
    def phi_1(self) -> np.ndarray:
        return np.array([p.phi_1 for p in self.points])

    @property
    def arm(self) -> np.ndarray:
        return np.array([p.arm for p in self.points])

    @property
    def transmission_error(self) -> np.ndarray:
        return np.array([p.transmission_error for p in self.points])

    def in_active(self) -> np.ndarray:
        lo, hi = self.active
        return (self.phi_1 >= lo - 1e-12) & (self.phi_1 <= hi + 1e-12)

    def edge_contacts(self) -> list[tuple[float, str]]:
        """(phi_1, edge) of every active contact point that is not on the tooth surface."""
        return [(p.phi_1, e) for p, keep in zip(self.points, self.in_active()) if keep for e in p.edges]


def _arguments(design: FaceGearDesign, phi_1: float) -> tuple:
    p, s = design.pinion, design.shaper
    return (phi_1, p.r_b, p.theta_o, p.a, p.rho_0, s.r_b, s.theta_o, design.ratio, design.offset)


def solve(
    design: FaceGearDesign,
    phi_1: float,
    guess: np.ndarray,
    fixed: int | None = None,
    max_iterations: int = 60,
) -> tuple[np.ndarray, float, np.ndarray]:
    """Gauss-Newton on the TCA residual; `fixed` keeps one unknown at its guess (line contact)."""
    f = numeric()
    x = np.array(guess, dtype=float)
    args = _arguments(design, phi_1)
    free = [i for i in range(5) if i != fixed]
    for _ in range(max_iterations):
        res = np.array(f["residual"](*x, *args), dtype=float)
        jac = np.array(f["jacobian"](*x, *args), dtype=float)
        step, *_ = np.linalg.lstsq(jac[:, free], -res, rcond=None)
        x[free] += step
        if np.max(np.abs(step)) < 1e-14 * max(1.0, np.max(np.abs(x))):
            break
    res = np.array(f["residual"](*x, *args), dtype=float)
    return x, float(np.max(np.abs(res))), np.array(f["jacobian"](*x, *args), dtype=float)


def face_point(design: FaceGearDesign, theta_s: float, phi_s: float) -> np.ndarray:
    s = design.shaper
    return broadcast(numeric()["face_r"](theta_s, phi_s, s.r_b, s.theta_o, design.ratio))


def _edges(design: FaceGearDesign, x: np.ndarray, point: np.ndarray, arm: float) -> tuple[str, ...]:
    """Which boundaries of the teeth a contact point lies beyond."""
    edges = []
    if arm < design.inner_radius:
        edges.append("face-gear inner radius")
    if arm > design.outer_radius:
        edges.append("face-gear outer radius")
    if point[2] > design.face_top + 1e-12:  # z_2 of the face gear = y_m: above the top land
        edges.append("face-gear tooth top")
    if x[2] > design.shaper_tip_theta:
        edges.append("face-gear root (beyond the shaper's tip)")
    p = design.pinion
    pinion_radius = p.r_b * np.sqrt(1.0 + x[0] ** 2)  # the involute radius (modification is second order)
    if pinion_radius > design.pinion_tip_radius:
        edges.append("pinion tip")
    if x[0] < 0:
        edges.append("pinion base circle")
    return tuple(edges)


def _point(design, phi_1, x, residual) -> ContactPoint:
    point = face_point(design, x[2], x[3]).reshape(-1)
    arm = float(np.hypot(point[0], point[1]))
    te = float(x[4] - phi_1 * design.teeth_pinion / design.teeth_face_gear)
    return ContactPoint(phi_1, x.copy(), point, arm, te, residual, _edges(design, x, point, arm))


def initial_guess(design: FaceGearDesign) -> np.ndarray:
    """At phi_1 = 0: both flanks at their pitch points, at the mean face-gear radius."""
    t = np.tan(design.pressure_angle)
    return np.array([t, 0.5 * (design.inner_radius + design.outer_radius), t, 0.0, 0.0])


def tooth_contact_analysis(
    design: FaceGearDesign, *, samples: int = 121, span: float = 1.6, line_points: int = 21
) -> TCAResult:
    """TCA over `span` angular pitches of pinion rotation centred on phi_1 = 0.

    The contact at phi_1 = 0 starts from the pitch points (`initial_guess`), and each next angle
    from the previous solutions; where the equations are singular the contact is a line, traced
    across the face width.

    Parameters
    ----------
    design : FaceGearDesign
        The drive's geometry (`modelgen.models.facegear.geometry.radial_limits.checked_design`).
    samples : int
        Pinion angles phi_1, evenly spaced over the span.
    span : float
        The pinion rotation covered, in angular pitches (2 pi / N_p).
    line_points : int
        Points across the face width of each contact line (line contact only).

    Returns
    -------
    TCAResult
        The contact kind ('point' or 'line'), the contact point at each phi_1 (arm of meshing
        force, transmission error, edges), and the `active` interval of one pitch.

    Raises
    ------
    ModelgenError
        Where no contact is found at phi_1 = 0, or the contact is lost along the span.

    Examples
    --------
    >>> import numpy as np
    >>> from modelgen.parameter_sets import find
    >>> from modelgen.models.facegear.geometry.radial_limits import checked_design
    >>> params = find("facegear").resolve(None, None)
    >>> design = checked_design(dict(params.values), modified=True)
    >>> from modelgen.models.facegear.geometry.tca import tooth_contact_analysis
    >>> result = tooth_contact_analysis(design)
    >>> result.contact, len(result.points)
    ('point', 121)
    >>> [round(float(a), 3) for a in np.degrees(result.active)]  # pinion rotation, deg
    [-14.608, 4.339]
    >>> arm = result.arm[result.in_active()]  # mm
    >>> round(float(arm.min()), 2), round(float(arm.max()), 2)
    (49.8, 56.52)
    """
    pitch = design.pitch
    x0, r0, jac = solve(design, 0.0, initial_guess(design))
    singular = np.linalg.svd(jac, compute_uv=False)
    line = singular[-1] < 1e-8 * singular[0]
    if line:
        return _line_contact(design, samples, span, line_points)
    if r0 > TOLERANCE:
        raise ModelgenError(f"TCA found no contact at phi_1 = 0 (residual {r0:.2e} mm)")
    angles = np.linspace(-span / 2 * pitch, span / 2 * pitch, samples)
    centre = int(np.argmin(np.abs(angles)))
    solutions: dict[int, ContactPoint] = {}
    for direction in (1, -1):
        x_prev, x_prev2 = x0.copy(), None
        k = centre
        while 0 <= k < samples:
            guess = x_prev if x_prev2 is None else 2 * x_prev - x_prev2
            x, r, _ = solve(design, float(angles[k]), guess)
            if r > TOLERANCE:
                raise ModelgenError(
                    f"TCA lost the contact at phi_1 = {angles[k]:.5f} rad (residual {r:.2e} mm)"
                )
            solutions[k] = _point(design, float(angles[k]), x, r)
            x_prev2, x_prev = x_prev, x
            k += direction
    points = tuple(solutions[k] for k in range(samples))
    return TCAResult(design, "point", points, _active_interval(design, points))


def _active_interval(design: FaceGearDesign, points) -> tuple[float, float]:
    """One pitch, between the transfer points where the neighbouring pairs' transmission errors
    cross this pair's. The pinion drives the face gear towards -phi_2 on this flank, so a pair
    whose flanks would touch at a larger phi_2 lags: the pair with the smallest error carries."""
    phi = np.array([p.phi_1 for p in points])
    te = np.array([p.transmission_error for p in points])
    pitch = design.pitch
    if np.ptp(te) < 1e-12:
        return (-pitch / 2, pitch / 2)  # conjugate (zero error): by convention, centred
    centre = phi[int(np.argmin(te))]
    # g(phi) = te(phi) - te(phi + pitch): zero at the transfer from this pair to the next
    inside = phi + pitch <= phi[-1]
    g = te[inside] - np.interp(phi[inside] + pitch, phi, te)
    crossings = np.nonzero(np.diff(np.sign(g)))[0]
    if len(crossings) == 0:
        raise ModelgenError("TCA found no transfer point between neighbouring tooth pairs: widen the span")
    k = crossings[np.argmin(np.abs(phi[crossings] - (centre - pitch / 2)))]
    start = phi[k] - g[k] * (phi[k + 1] - phi[k]) / (g[k + 1] - g[k])
    return (float(start), float(start + pitch))


def _line_contact(design: FaceGearDesign, samples: int, span: float, line_points: int) -> TCAResult:
    """A shaper identical to the pinion: at every phi_1 a line across the face width."""
    pitch = design.pitch
    angles = np.linspace(-span / 2 * pitch, span / 2 * pitch, samples)
    widths = np.linspace(design.inner_radius, design.outer_radius, line_points)
    centroids, lines = [], []
    guess = initial_guess(design)
    for phi in angles:
        row = []
        for w in widths:
            start = guess.copy()
            start[1] = w
            x, r, _ = solve(design, float(phi), start, fixed=1)
            if r > TOLERANCE:
                raise ModelgenError(
                    f"TCA lost the contact line at phi_1 = {phi:.5f} rad (residual {r:.2e} mm)"
                )
            row.append(_point(design, float(phi), x, r))
        guess = row[len(row) // 2].unknowns
        lines.append(np.array([p.face_point for p in row]))
        arm = float(np.mean([p.arm for p in row]))
        mid = row[len(row) // 2]
        edges = tuple(sorted({e for p in row for e in p.edges if "radius" not in e}))
        centroids.append(
            ContactPoint(
                float(phi),
                mid.unknowns,
                np.mean(lines[-1], axis=0),
                arm,
                mid.transmission_error,
                max(p.residual for p in row),
                edges,
            )
        )
    return TCAResult(design, "line", tuple(centroids), (-pitch / 2, pitch / 2), tuple(lines))
