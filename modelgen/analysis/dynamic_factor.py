"""The dynamic factor: how far the linear steady state unloads the mesh, against speed, by source.

While the teeth stay in contact the model is linear and periodic, X' = A(t) X + b(t), so its
steady state is the periodic solution X(0) = (I - Phi)^-1 g of one period's monodromy Phi and
particular solution g. The dynamic factor at a speed is

    DF = (delta_static - min_t delta(t)) / (delta_static - B),

the largest dynamic unloading of the mesh over its static elastic deflection. The teeth separate
when DF reaches 1, whatever the backlash B, and touch the back flank when DF reaches
1 + 2 B / (delta_static - B): B only decides what follows the separation. Each time-varying input
is taken alone (the others at their means) and all together, so each band of impacts of a sweep
can be traced to its source: a load fluctuation, a time-varying arm, a time-varying stiffness.
Where the linear system itself is unstable (a parametric resonance) no such steady state is
approached and the teeth separate whatever DF says; `radius` flags it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from modelgen.analysis.floquet import linear_rk4_period
from modelgen.drive_names import drive_aliases
from modelgen.analysis.resonance import contact_state, contact_system, half_backlash
from modelgen.errors import ModelgenError, ParameterError
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, check_steps, count_text
from modelgen.runtime import Model
from modelgen.simulate import steps_per_period

ALL = "all"


@dataclass(frozen=True)
class DynamicFactorMap:
    """DF and the linear system's spectral radius over (source, speed)."""

    speeds: np.ndarray
    sources: tuple[str, ...]  # "all", then each time-varying input alone
    factor: np.ndarray  # (sources, speeds)
    radius: np.ndarray  # (sources, speeds): spectral radius of the linear monodromy; >= 1 unstable
    static_deflection: float  # delta at rest under the mean load (m, or the model's unit)
    half_backlash: float

    @property
    def separation_level(self) -> float:
        return 1.0

    @property
    def backside_level(self) -> float:
        """DF at which the mesh reaches the back flank: 1 + 2B / (|delta_static| - B)."""
        return 1.0 + 2.0 * self.half_backlash / (abs(self.static_deflection) - self.half_backlash)

    def reaching(self, level: float, source: str = ALL) -> np.ndarray:
        """Speeds where DF of `source` rises through `level` with speed (linear between grid
        points); a speed where the linear system is unstable counts as beyond any level."""
        k = self.sources.index(source)
        f = np.where(self.radius[k] >= 1.0, np.inf, self.factor[k])
        out = []
        for j in range(1, len(self.speeds)):
            a, b = f[j - 1], f[j]
            if a < level <= b:
                s0, s1 = self.speeds[j - 1], self.speeds[j]
                out.append(s1 if not math.isfinite(b) else s0 + (level - a) / (b - a) * (s1 - s0))
        if len(f) and f[0] >= level:
            out.insert(0, float(self.speeds[0]))
        return np.array(out)

    def above(self, level: float, source: str = ALL) -> np.ndarray:
        """Mask of speeds where DF of `source` is at or beyond `level` (or the system unstable)."""
        k = self.sources.index(source)
        return (self.factor[k] >= level) | (self.radius[k] >= 1.0)


def _batch_rk4(table: np.ndarray, omega: np.ndarray, steps: int, Y: np.ndarray, visit=None) -> np.ndarray:
    """One period of Y' = (table(theta) / omega) Y in the mesh phase for a batch of speeds (the
    analyses' linear RK4, `floquet.linear_rk4_period`, with a step of 2 pi / steps / omega each).
    table: (2 steps, m, m) at the half-step phases; Y: (speeds, m, k)."""
    return linear_rk4_period(table, Y, (2.0 * math.pi / steps / omega)[:, None, None], visit)


def _deflection_rows(model: Model, U: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(c, d) at each row of U; computed once if no input moves the deflection's coefficients."""
    mean = U.mean(axis=0)
    c0, d0 = model.mesh_deflection_coefficients(mean, p)
    moved = False
    for i in range(U.shape[1]):
        v = mean.copy()
        v[i] = v[i] * 1.01 if v[i] else 0.01
        c, d = model.mesh_deflection_coefficients(v, p)
        moved |= not (np.allclose(c, c0, rtol=1e-13, atol=0) and d == d0)
    if not moved:
        return np.broadcast_to(c0, (len(U), len(c0))), np.full(len(U), d0)
    rows = [model.mesh_deflection_coefficients(u, p) for u in U]
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])


def _periodic_unloading(
    model: Model,
    U: np.ndarray,
    p: np.ndarray,
    omega: np.ndarray,
    steps: int,
    X_contact: np.ndarray,
    sign: float,
) -> tuple[np.ndarray, np.ndarray]:
    """For a batch of speeds (mesh angular frequencies omega) sharing the inputs U at the 2 steps
    half-step phases: the spectral radius of the linear system's monodromy, and sign * the least
    mesh deflection of its periodic solution over the period (at the step starts)."""
    n = len(model.state_names)
    table = np.zeros((len(U), n + 1, n + 1))  # the affine system as a linear one in (X, 1)
    for r, u in enumerate(U):
        A, b = contact_system(model, u, p, X_contact)
        table[r, :n, :n], table[r, :n, n] = A, b
    Y = _batch_rk4(table, omega, steps, np.broadcast_to(np.eye(n + 1), (len(omega), n + 1, n + 1)).copy())
    Phi, g = Y[:, :n, :n], Y[:, :n, n]
    radius = np.max(np.abs(np.linalg.eigvals(Phi)), axis=-1)
    X0 = np.linalg.solve(np.eye(n)[None] - Phi, g[..., None])[..., 0]  # the periodic solution's start
    c, d = _deflection_rows(model, U[::2], p)
    lowest = np.full(len(omega), np.inf)

    def unloading(j, Yv):
        np.minimum(lowest, sign * (np.einsum("i,si->s", c[j], Yv[:, :n, 0]) + d[j]), out=lowest)

    _batch_rk4(
        table, omega, steps, np.concatenate([X0, np.ones((len(omega), 1))], axis=1)[..., None], unloading
    )
    return radius, lowest


@drive_aliases
def dynamic_factor_map(
    model: Model,
    speed,
    load: float,
    *,
    sources: tuple[str, ...] | None = None,
    limits: Limits = DEFAULT_LIMITS,
) -> DynamicFactorMap:
    """DF against speed for all time-varying inputs together and each alone (or `sources`: input
    names and/or "all"). RK4 steps per mesh period: the sweep's rule, rounded up to a power of two
    so that neighbouring speeds share one integration.

    Parameters
    ----------
    model, load :
        As for `run` (DF does not depend on the load; it sets the static deflection).
    speed : sequence of float
        The speeds, in the model's unit.
    sources : tuple of str, optional
        Input names and/or "all" (default: "all", then each time-varying input alone).
    limits : Limits
        The memory the map may take (`modelgen.limits`).

    Returns
    -------
    DynamicFactorMap
        `factor` and `radius` over (source, speed); DF = 1 is where the teeth first separate
        (`separation_level`), `backside_level` where the back side first touches.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.dynamic_factor import dynamic_factor_map
    >>> spur = modelgen.load_model(model="spur")  # F_a / (2 zeta) = 0.2 at resonance, static 0.1
    >>> df = dynamic_factor_map(spur, [0.5, 1.0], 0.1)
    >>> df.sources, [round(float(f), 3) for f in df.factor[0]]  # at resonance the teeth separate
    (('all', 'e'), [0.266, 2.0])
    """
    rpm, torque = speed, load  # the body's names for them (modelgen.drive_names)
    speeds = np.sort(np.asarray(rpm, dtype=float).reshape(-1))
    if speeds.size == 0:
        raise ParameterError("rpm must be a non-empty sequence of speeds")
    check_items(speeds.size, f"a dynamic-factor map of {count_text(speeds.size)} speeds", limits)
    for s in speeds:
        model.mesh_frequency(float(s))  # refuses a bad speed
    p = model.parameter_vector(torque)
    names = model.generated.inputs
    varying = tuple(n for n, s in zip(names, model.input_series()) if not s.is_constant)
    sources = (ALL, *varying) if sources is None else tuple(sources)
    for s in sources:
        if s != ALL and s not in varying:
            raise ParameterError(
                f"source {s!r} is not a time-varying input of model '{model.name}': "
                f"choose from {', '.join((ALL, *varying))}"
            )
    B = half_backlash(model, p)
    mean = model.mean_input_vector()
    X_contact = contact_state(model, mean, p, depth=3.0)
    A0, b0 = contact_system(model, mean, p, X_contact)
    X_static = np.linalg.lstsq(A0, -b0, rcond=None)[0]  # a rigid-body mode (if any) leaves delta alone
    c0, d0 = model.mesh_deflection_coefficients(mean, p)
    delta_static = float(c0 @ X_static + d0)
    if abs(delta_static) - B <= 1e-9 * max(B, abs(delta_static)):
        raise ModelgenError(
            f"at {model.drive['load']} = {torque:g} the static mesh deflection {delta_static:.4g} lies in the "
            f"backlash (|delta| <= B = {B:.4g}): the teeth are not loaded, so there is no dynamic factor"
        )
    sign = 1.0 if delta_static > 0 else -1.0
    elastic = sign * delta_static - B
    factor = np.full((len(sources), len(speeds)), np.nan)
    radius = np.full((len(sources), len(speeds)), np.nan)
    slowest = steps_per_period(model, float(np.min(speeds)))  # the most steps: refused before any table
    check_steps(
        slowest, f"one mesh period of a dynamic-factor map at its lowest speed {np.min(speeds):.4g}", limits
    )
    rule = np.array([steps_per_period(model, float(s)) for s in speeds])
    buckets = 2 ** np.ceil(np.log2(rule)).astype(int)
    n = len(model.state_names)
    check_array(
        2 * int(buckets.max()) * (n + 1) ** 2,
        8,
        f"a dynamic-factor map at {int(buckets.max())} steps per period (from its lowest speed)",
        limits,
    )
    check_steps(
        int(np.sum(buckets)) * 2 * len(sources) * (n + 1),
        "a dynamic-factor map (its batched RK4 steps)",
        limits,
    )
    omega_all = 2.0 * math.pi * np.array([model.mesh_frequency(float(s)) for s in speeds])
    for steps in np.unique(buckets):
        where = np.nonzero(buckets == steps)[0]
        theta = np.pi * np.arange(2 * steps) / steps
        U_all = model.inputs_at_phase(theta)
        omega = omega_all[where]
        for k, source in enumerate(sources):
            U = U_all.copy() if source == ALL else np.repeat(mean[None, :], len(theta), axis=0)
            if source != ALL:
                i = names.index(source)
                U[:, i] = U_all[:, i]
            radius[k, where], lowest = _periodic_unloading(model, U, p, omega, int(steps), X_contact, sign)
            factor[k, where] = (sign * delta_static - lowest) / elastic
    return DynamicFactorMap(speeds, sources, factor, radius, delta_static, B)
