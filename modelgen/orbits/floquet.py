"""Floquet multipliers: their classification, and stability charts of linear periodic systems.

A periodic orbit is stable when every multiplier (eigenvalue of its monodromy matrix) lies inside
the unit circle; it loses stability through +1 (a fold), -1 (a period doubling) or a complex pair
(a Neimark-Sacker bifurcation). For a linear system x' = A(t) x of period T the multipliers are
those of its monodromy matrix alone, which `linear_monodromy` integrates for many systems at once:
the stability chart of the Mathieu equation, or of the gear's linear time-varying model
(mesh-stiffness variation against speed, the approach of the seed paper's ref [13]).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from modelgen.errors import ParameterError
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array
from modelgen.runtime import Model
from modelgen.simulate import steps_per_period
from modelgen.fourier import FourierSeries

UNIT_CIRCLE_TOL = 1e-9


def multipliers(monodromy: np.ndarray) -> np.ndarray:
    """Eigenvalues of the monodromy matrix, largest modulus first."""
    mu = np.linalg.eigvals(np.asarray(monodromy, dtype=float))
    return mu[np.argsort(-np.abs(mu), kind="stable")]


def is_stable(mu: np.ndarray, tol: float = UNIT_CIRCLE_TOL) -> bool:
    return bool(np.max(np.abs(mu)) < 1.0 - tol)


def crossing(before: np.ndarray, after: np.ndarray, tol: float = UNIT_CIRCLE_TOL) -> str | None:
    """How multipliers crossed the unit circle between two orbits of a branch: 'fold' (through +1),
    'period-doubling' (through -1), 'neimark-sacker' (a complex pair), or None."""

    def outside(mu):
        out = mu[np.abs(mu) > 1.0 + tol]
        real = out[np.abs(out.imag) <= 1e-9 * np.maximum(1.0, np.abs(out))]
        return (int(np.sum(real.real > 0)), int(np.sum(real.real < 0)), len(out) - len(real))

    b, a = outside(before), outside(after)
    if b == a:
        return None
    if b[1] != a[1]:
        return "period-doubling"
    if b[2] != a[2]:
        return "neimark-sacker"
    return "fold"


def linear_rk4_period(table: np.ndarray, Y: np.ndarray, h, visit=None) -> np.ndarray:
    """Y' = A(t) Y over one period by RK4, for a batch at once: the one linear integrator of the
    analyses (this chart, the dynamic factor). `table` holds A at the half steps t_k = k h / 2,
    k = 0 .. 2 steps - 1 (axis -3; the period wraps to k = 0); each step's stages are at t, t + h/2,
    t + h/2 and t + h. `h` is a number or an array that broadcasts against Y (a step per system);
    visit(j, Y), if given, sees Y at the start of step j."""
    steps = table.shape[-3] // 2
    for j in range(steps):
        if visit is not None:
            visit(j, Y)
        A0, A1 = table[..., 2 * j, :, :], table[..., 2 * j + 1, :, :]
        A2 = table[..., (2 * j + 2) % (2 * steps), :, :]
        K1 = A0 @ Y
        K2 = A1 @ (Y + 0.5 * h * K1)
        K3 = A1 @ (Y + 0.5 * h * K2)
        K4 = A2 @ (Y + h * K3)
        Y = Y + (h / 6.0) * (K1 + 2.0 * K2 + 2.0 * K3 + K4)
    return Y


def linear_monodromy(table: np.ndarray, dt: float) -> np.ndarray:
    """Monodromy matrices of x' = A(t) x over one period for a batch of systems: `table` holds A at
    t_k = k dt, k = 0 .. 2 steps - 1, shape (batch, 2 steps, n, n); each RK4 step spans 2 dt."""
    batch, _, n, _ = table.shape
    return linear_rk4_period(table, np.broadcast_to(np.eye(n), (batch, n, n)).copy(), 2.0 * dt)


def spectral_radius(monodromies: np.ndarray) -> np.ndarray:
    return np.max(np.abs(np.linalg.eigvals(monodromies)), axis=-1)


def mathieu_chart(
    a: np.ndarray, q: np.ndarray, steps: int = 400, *, limits: Limits = DEFAULT_LIMITS
) -> np.ndarray:
    """Spectral radius of x'' + (a + 2 q cos 2t) x = 0 over its period pi, on the grid (q, a); its
    table of A(t) (4 numbers per grid point and half step) checked against `limits` first."""
    a, q = np.asarray(a, dtype=float), np.asarray(q, dtype=float)
    check_array(
        a.size * q.size * 2 * int(steps) * 4,
        8,
        f"a Mathieu chart of {a.size} x {q.size} points at {steps} steps per period",
        limits,
    )
    t = math.pi * np.arange(2 * steps) / (2 * steps)
    Q, A, T = np.meshgrid(q, a, t, indexing="ij")
    table = np.zeros((*Q.shape, 2, 2))
    table[..., 0, 1] = 1.0
    table[..., 1, 0] = -(A + 2.0 * Q * np.cos(2.0 * T))
    flat = table.reshape(-1, 2 * steps, 2, 2)
    return spectral_radius(linear_monodromy(flat, math.pi / (2 * steps))).reshape(len(q), len(a))


@dataclass(frozen=True)
class StabilityChart:
    """Spectral radius of the linear time-varying model over (variation, speed)."""

    speeds: np.ndarray
    variation: np.ndarray  # factor on the mesh stiffness's variation about its mean (1: the model's)
    radius: np.ndarray  # (len(variation), len(speeds)); > 1: parametrically unstable

    @property
    def unstable(self) -> np.ndarray:
        return self.radius > 1.0 + 1e-9


def parametric_chart(
    model: Model,
    speeds,
    variation,
    *,
    stiffness_input: str = "k_m",
    steps: int | None = None,
    limits: Limits = DEFAULT_LIMITS,
) -> StabilityChart:
    """The gear's parametric-instability chart: the model linearised about delta (no backlash), its
    mesh stiffness k(theta) = k_0 + e (k_m(theta) - k_0) for each factor e of `variation`, the
    other inputs as in the model; Floquet multipliers over one mesh period at each speed. RK4 steps
    per mesh period: the sweep's rule at the lowest speed (enough for every higher one)."""
    speeds = np.asarray(speeds, dtype=float).reshape(-1)
    variation = np.asarray(variation, dtype=float).reshape(-1)
    if speeds.size == 0 or variation.size == 0:
        raise ParameterError("a parametric chart needs at least one speed and one variation factor")
    if not np.all(np.isfinite(variation)) or np.any(variation < 0):
        raise ParameterError(
            f"variation is refused: the factors must be finite and >= 0 (got {variation.tolist()[:5]}...)"
        )
    frequencies = [model.mesh_frequency(float(s)) for s in speeds]  # each speed checked here
    names = model.generated.inputs
    if stiffness_input not in names:
        raise ParameterError(
            f"input '{stiffness_input}' is not one of model '{model.name}''s inputs: "
            f"{', '.join(names) or 'it has none'}"
        )
    k_index = names.index(stiffness_input)
    if model.input_series()[k_index].is_constant:
        raise ParameterError(
            f"input '{stiffness_input}' of model '{model.name}' is constant in this case: there is no "
            "variation for a parametric chart to scale"
        )
    steps = steps_per_period(model, float(np.min(speeds))) if steps is None else int(steps)
    n2 = len(model.state_names)
    check_array(
        len(variation) * 2 * steps * n2 * n2,
        8,
        f"a parametric chart of {len(variation)} variations at {steps} steps per period (from its lowest speed)",
        limits,
    )
    theta = np.pi * np.arange(2 * steps) / steps
    u = model.inputs_at_phase(theta)
    k_series: FourierSeries = model.input_series()[k_index]
    matrices = []  # per variation: (2 steps, 2n, 2n) of the first-order system in the mesh phase
    for e in variation:
        rows = []
        for row in u:
            v = row.copy()
            v[k_index] = k_series.mean + e * (row[k_index] - k_series.mean)
            M, K, C = model.linear_matrices(v)
            Minv = np.linalg.inv(M)
            n = len(M)
            A = np.zeros((2 * n, 2 * n))
            A[:n, n:] = np.eye(n)
            A[n:, :n] = -Minv @ K
            A[n:, n:] = -Minv @ C
            rows.append(A)
        matrices.append(np.stack(rows))
    base = np.stack(matrices)  # physical time: x' = A x; one period lasts 1 / f_m
    radius = np.empty((len(variation), len(speeds)))
    for k, f in enumerate(frequencies):
        period = 1.0 / f
        radius[:, k] = spectral_radius(linear_monodromy(base, period / (2 * steps)))
    return StabilityChart(speeds, variation, radius)
