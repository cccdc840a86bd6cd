"""The dynamic factor: how far the linear steady state unloads the mesh, against speed, by source,
and the rating dynamic factor (max dynamic / static mesh force) beside it.

While the teeth stay in contact the model is linear and periodic, X' = A(t) X + b(t), so its
steady state is the periodic solution X(0) = (I - Phi)^-1 g of one period's monodromy Phi and
particular solution g. The dynamic factor at a speed is

    DF = (delta_static - min_t delta(t)) / (delta_static - B),

the largest dynamic unloading of the mesh over its static elastic deflection: an unloading
(separation) ratio, not the dynamic factor of gear rating. That one (ISO 6336-1 K_v, AGMA, NASA's
DANST) is the largest dynamic mesh force over the static one, `rating` here (and `rating_factor`
of a sweep, which goes on past separation). The teeth separate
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
import xarray as xr

from modelgen.orbits.floquet import linear_rk4_period
from modelgen.drive_names import drive_aliases
from modelgen.analysis.resonance import contact_state, contact_system, contact_systems
from modelgen.errors import ModelgenError, ParameterError
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, check_steps, count_text
from modelgen.runtime import Model
from modelgen.simulate import steps_per_period

ALL = "all"


@dataclass(frozen=True)
class DynamicFactorMap:
    """The linear steady state's unloading ratio, rating dynamic factor and spectral radius over
    (source, speed), for each mesh.

    `factor` (alias `unloading`) is the unloading (separation) ratio
    (delta_static - min delta) / (delta_static - B): 1 where the teeth separate. `rating` is the
    dynamic factor of gear rating (ISO 6336-1 K_v, AGMA): max dynamic mesh force / static force.
    Both, the static deflection, force and half backlash are the first mesh's; `mesh_factor`,
    `mesh_rating` (meshes, sources, speeds) and the `mesh_static_*` arrays hold every mesh's, and
    `of_mesh(name)` is one mesh's map. `radius` is the whole system's."""

    speeds: np.ndarray
    sources: tuple[str, ...]  # "all", then each time-varying input alone
    factor: np.ndarray  # (sources, speeds)
    radius: np.ndarray  # (sources, speeds): spectral radius of the linear monodromy; >= 1 unstable
    static_deflection: float  # delta at rest under the mean load (m, or the model's unit)
    half_backlash: float
    # the rating dynamic factor (ISO 6336-1 K_v, AGMA): largest dynamic mesh force of the steady
    # state over the static mesh force, (sources, speeds); None for a map built without it
    rating: np.ndarray | None = None
    static_force: float = math.nan  # mesh force at rest under the mean load (N, or the model's unit)
    meshes: tuple[str, ...] = ()  # the meshes' names, in the model's order (the first is the above)
    mesh_factor: np.ndarray | None = None  # (meshes, sources, speeds)
    mesh_rating: np.ndarray | None = None  # (meshes, sources, speeds)
    mesh_static_deflection: np.ndarray | None = None  # (meshes,)
    mesh_static_force: np.ndarray | None = None  # (meshes,)
    mesh_half_backlash: np.ndarray | None = None  # (meshes,)

    @property
    def unloading(self) -> np.ndarray:
        """`factor` by what it is: the unloading (separation) ratio of the mesh, 1 where the teeth separate."""
        return self.factor

    @property
    def separation_level(self) -> float:
        return 1.0

    @property
    def backside_level(self) -> float:
        """DF at which the mesh reaches the back flank: 1 + 2B / (|delta_static| - B)."""
        return 1.0 + 2.0 * self.half_backlash / (abs(self.static_deflection) - self.half_backlash)

    def of_mesh(self, mesh: str | int) -> DynamicFactorMap:
        """The map of one mesh (by name or index): its factor, rating and static values up front."""
        i = (self.meshes.index(mesh) if mesh in self.meshes else -1) if isinstance(mesh, str) else int(mesh)
        if not 0 <= i < len(self.meshes):
            raise ParameterError(f"mesh {mesh!r} is not one of the map's meshes: {', '.join(self.meshes)}")
        take = lambda a: None if a is None else a[i : i + 1]  # noqa: E731 (one mesh kept as a mesh axis)
        return DynamicFactorMap(
            self.speeds,
            self.sources,
            self.mesh_factor[i],
            self.radius,
            float(self.mesh_static_deflection[i]),
            float(self.mesh_half_backlash[i]),
            None if self.mesh_rating is None else self.mesh_rating[i],
            float(self.mesh_static_force[i]),
            (self.meshes[i],),
            take(self.mesh_factor),
            take(self.mesh_rating),
            take(self.mesh_static_deflection),
            take(self.mesh_static_force),
            take(self.mesh_half_backlash),
        )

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
    """(G, d) of every mesh's delta = G X + d at each row of U, shapes (rows, meshes, states) and
    (rows, meshes); computed once if no input moves the deflections' coefficients."""
    mean = U.mean(axis=0)
    G0, d0 = model.mesh_deflection_rows(mean, p)
    moved = False
    for i in range(U.shape[1]):
        v = mean.copy()
        v[i] = v[i] * 1.01 if v[i] else 0.01
        G, d = model.mesh_deflection_rows(v, p)
        moved |= not (np.allclose(G, G0, rtol=1e-13, atol=0) and np.array_equal(d, d0))
    if not moved:
        return np.broadcast_to(G0, (len(U), *G0.shape)), np.broadcast_to(d0, (len(U), len(d0)))
    rows = [model.mesh_deflection_rows(u, p) for u in U]
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])


def _force_rows(
    model: Model, U: np.ndarray, p: np.ndarray, X_contact: np.ndarray, G: np.ndarray, d: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(f, S) with each mesh's force F_m = f_m + S_m X in contact at each row of U, shapes
    (rows, meshes) and (rows, meshes, states): k f(delta) + c delta_dot is affine in the state there,
    so a difference per coordinate (every mesh kept in contact) gives it exactly; only the
    coordinates some force depends on (found at a few rows) are differenced at every row.
    (G, d): the deflections' coefficients at each row (`_deflection_rows`)."""
    n, rows = len(model.state_names), len(U)
    meshes = G.shape[1]
    B = np.ravel(model.backend("half_backlash", p)).astype(float)
    U = np.ascontiguousarray(U, dtype=float)

    def force(X, u):
        return np.ravel(model.backend("mesh_force", X, u, p)).astype(float)

    # how far each coordinate may move at each row, in contact: the tightest mesh decides
    room = 0.25 * np.abs(
        np.array([[G[r, m] @ X_contact for m in range(meshes)] for r in range(rows)]) + d - B
    )
    room = np.where(room != 0, room, 1.0)
    reach = np.min(np.where(G != 0, room[..., None] / np.where(G != 0, np.abs(G), 1.0), np.inf), axis=1)
    H = np.where(np.isfinite(reach), reach, 1.0)  # (rows, states)
    used = np.zeros(n, dtype=bool)
    for r in range(0, rows, max(1, rows // 4)):
        u, h = U[r], H[r]
        F0 = force(X_contact, u)
        used |= np.array([np.any(force(X_contact + h[i] * e, u) != F0) for i, e in enumerate(np.eye(n))])
    offsets, slopes = np.zeros((rows, meshes)), np.zeros((rows, meshes, n))
    F0 = model.backend.rows("mesh_force", X_contact, U, p).reshape(rows, meshes)
    for i in np.nonzero(used)[0]:
        X = np.repeat(X_contact[None, :], rows, axis=0)
        X[:, i] += H[:, i]
        moved = model.backend.rows("mesh_force", X, U, p).reshape(rows, meshes)
        slopes[:, :, i] = (moved - F0) / H[:, i, None]
    for r in range(rows):
        for m in range(meshes):
            offsets[r, m] = F0[r, m] - slopes[r, m] @ X_contact
    return offsets, slopes


def _periodic_steady_state(
    model: Model,
    U: np.ndarray,
    p: np.ndarray,
    omega: np.ndarray,
    steps: int,
    X_contact: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For a batch of speeds (mesh angular frequencies omega) sharing the inputs U at the 2 steps
    half-step phases: the spectral radius of the linear system's monodromy, and every mesh's
    deflection and force of its periodic solution at the step starts, (speeds, meshes, steps) each.
    A free rigid-body rotation (`Model.neutral_directions`) is deflated from the monodromy, as the
    flow does: its multiplier 1 is no instability, and the periodic solution is the one without it."""
    n = len(model.state_names)
    table = np.zeros((len(U), n + 1, n + 1))  # the affine system as a linear one in (X, 1)
    table[:, :n, :n], table[:, :n, n] = contact_systems(model, U, p, X_contact)
    Y = _batch_rk4(table, omega, steps, np.broadcast_to(np.eye(n + 1), (len(omega), n + 1, n + 1)).copy())
    Phi, g = Y[:, :n, :n], Y[:, :n, n]
    neutral = model.neutral_directions()
    if neutral.shape[1]:  # Phi R = R along a free rotation: deflated to Phi - R R^T, multiplier 1 -> 0
        Phi = Phi - neutral @ neutral.T
    radius = np.max(np.abs(np.linalg.eigvals(Phi)), axis=-1)
    X0 = np.linalg.solve(np.eye(n)[None] - Phi, g[..., None])[..., 0]  # the periodic solution's start
    G, d = _deflection_rows(model, U[::2], p)
    f, S = _force_rows(model, U[::2], p, X_contact, G, d)
    meshes = G.shape[1]
    delta = np.zeros((len(omega), meshes, steps))
    force = np.zeros((len(omega), meshes, steps))

    def record(j, Yv):
        X = Yv[:, :n, 0]
        for m in range(meshes):
            delta[:, m, j] = np.einsum("i,si->s", G[j, m], X) + d[j, m]
            force[:, m, j] = np.einsum("i,si->s", S[j, m], X) + f[j, m]

    _batch_rk4(table, omega, steps, np.concatenate([X0, np.ones((len(omega), 1))], axis=1)[..., None], record)
    return radius, delta, force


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
        `factor` (the unloading ratio, alias `unloading`), `rating` (the rating dynamic factor,
        max dynamic / static mesh force) and `radius` over (source, speed); `factor` = 1 is where
        the teeth first separate (`separation_level`), `backside_level` where the back side
        first touches.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.dynamic_factor import dynamic_factor_map
    >>> spur = modelgen.load_model(model="spur")  # F_a / (2 zeta) = 0.2 at resonance, static 0.1
    >>> df = dynamic_factor_map(spur, [0.5, 1.0], 0.1)
    >>> df.sources, [round(float(f), 3) for f in df.factor[0]]  # at resonance the teeth separate
    (('all', 'e'), [0.266, 2.0])
    >>> [round(float(f), 3) for f in df.rating[0]]  # largest mesh force over the static one
    [1.266, 3.01]
    """
    setup = _setup(model, speed, load, sources, limits, "a dynamic-factor map")
    meshes = len(setup.meshes)
    shape = (len(setup.sources), len(setup.speeds))
    radius = np.full(shape, np.nan)
    factor, rating = np.full((meshes, *shape), np.nan), np.full((meshes, *shape), np.nan)
    for k, where, rho, delta, force in _solutions(model, setup):
        radius[k, where] = rho
        for m in range(meshes):
            sign = setup.sign[m]
            factor[m, k, where] = (
                sign * setup.delta_static[m] - np.min(sign * delta[:, m], axis=1)
            ) / setup.elastic[m]
            rating[m, k, where] = np.max(sign * force[:, m], axis=1) / (sign * setup.force_static[m])
    return DynamicFactorMap(
        setup.speeds,
        setup.sources,
        factor[0],
        radius,
        float(setup.delta_static[0]),
        float(setup.half_backlash[0]),
        rating[0],
        float(setup.force_static[0]),
        setup.meshes,
        factor,
        rating,
        setup.delta_static,
        setup.force_static,
        setup.half_backlash,
    )


@dataclass(frozen=True)
class _Setup:
    speeds: np.ndarray
    sources: tuple[str, ...]
    p: np.ndarray
    mean: np.ndarray
    X_contact: np.ndarray
    meshes: tuple[str, ...]
    delta_static: np.ndarray  # (meshes,)
    force_static: np.ndarray  # (meshes,)
    half_backlash: np.ndarray  # (meshes,)
    sign: np.ndarray  # (meshes,): the side each mesh is loaded on
    elastic: np.ndarray  # (meshes,): sign * delta_static - B
    buckets: np.ndarray  # RK4 steps per period of each speed
    frequencies: np.ndarray  # the mesh frequency at each speed (its operating point's)


def _static(model: Model, load: float, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(a state in contact, every mesh's static deflection, every mesh's static force) under the
    mean load, `p` the parameter vector at `load`; refused where a mesh is not loaded."""
    B = np.ravel(model.backend("half_backlash", p)).astype(float)
    mean = model.mean_input_vector()
    X_contact = contact_state(model, mean, p, depth=3.0)
    A0, b0 = contact_system(model, mean, p, X_contact)
    X_static = np.linalg.lstsq(A0, -b0, rcond=None)[0]  # a rigid-body mode (if any) leaves delta alone
    G0, d0 = model.mesh_deflection_rows(mean, p)
    delta = np.array([float(G0[m] @ X_static + d0[m]) for m in range(len(B))])
    names = model.generated.mesh_names
    for m, (value, b) in enumerate(zip(delta, B)):
        if abs(value) - b <= 1e-9 * max(b, abs(value)):
            which = f"mesh {names[m]!r}'s" if len(B) > 1 else "the"
            raise ModelgenError(
                f"at {model.drive.load} = {load:g} {which} static mesh deflection {value:.4g} lies in the "
                f"backlash (|delta| <= B = {b:.4g}): the teeth are not loaded, so there is no dynamic factor"
            )
    return X_contact, delta, np.ravel(model.backend("mesh_force", X_static, mean, p)).astype(float)


@drive_aliases
def static_mesh_force(model: Model, load: float, *, per_mesh: bool = False):
    """The mesh force at rest under the mean load: the denominator of the rating dynamic factor.

    Parameters
    ----------
    model, load :
        As for `run`.
    per_mesh : bool
        Every mesh's, in the model's order, rather than the first mesh's.

    Returns
    -------
    float, or ndarray of shape (meshes,) with per_mesh
        k f(delta_static) at the inputs' means (N, or the model's unit).

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.dynamic_factor import static_mesh_force
    >>> round(static_mesh_force(modelgen.load_model(model="spur"), 0.1), 6)
    0.1
    """
    forces = _static(model, load, model.parameter_vector(load))[2]
    return forces if per_mesh else float(forces[0])


def rating_factor(ds, model: Model):
    """The rating dynamic factor of a sweep (ISO 6336-1 K_v, AGMA): its largest dynamic mesh force
    over the static mesh force at its load; unlike the unloading ratio it goes on past separation
    (impacts raise the force). A sweep of several meshes gives every mesh's (a `mesh` dimension).

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep (`modelgen.sweep`): its `force_max` (`mesh_force_max` with several meshes) and its
        `load` attribute.
    model : Model
        The model it swept.

    Returns
    -------
    xarray.DataArray
        force_max / static mesh force, over the sweep's dimensions (and `mesh`).

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.dynamic_factor import rating_factor
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.sweep(spur, [0.5], 0.1, transient_periods=300, record_periods=4, workers=1)
    >>> round(float(rating_factor(ds, spur)[0]), 2)
    1.27
    """
    load = float(ds.attrs["load"])
    if "mesh_force_max" in ds:
        static = xr.DataArray(static_mesh_force(model, load, per_mesh=True), dims="mesh")
        out = ds["mesh_force_max"] / static
    else:
        out = ds["force_max"] / static_mesh_force(model, load)
    out.attrs = {
        "long_name": "rating dynamic factor: largest dynamic mesh force / static mesh force",
        "units": "1",
    }
    return out.rename("rating_factor")


def _setup(model: Model, speed, load: float, sources, limits: Limits, what: str) -> _Setup:
    """The checked speeds (each an operating point) and sources, the static deflection and force,
    and the step buckets."""
    speeds = np.sort(np.asarray(speed, dtype=float).reshape(-1))
    if speeds.size == 0:
        raise ParameterError("rpm must be a non-empty sequence of speeds")
    check_items(speeds.size, f"{what} of {count_text(speeds.size)} speeds", limits)
    points = [model.at(float(s), load) for s in speeds]
    p = points[0].parameters.copy()
    names = model.generated.inputs
    varying = tuple(n for n, s in zip(names, model.input_series()) if not s.is_constant)
    sources = (ALL, *varying) if sources is None else tuple(sources)
    for s in sources:
        if s != ALL and s not in varying:
            raise ParameterError(
                f"source {s!r} is not a time-varying input of model '{model.name}': "
                f"choose from {', '.join((ALL, *varying))}"
            )
    B = np.ravel(model.backend("half_backlash", p)).astype(float)
    mean = model.mean_input_vector()
    X_contact, delta_static, force_static = _static(model, load, p)
    sign = np.where(delta_static > 0, 1.0, -1.0)
    slowest = steps_per_period(model, float(np.min(speeds)))  # the most steps: refused before any table
    check_steps(slowest, f"one mesh period of {what} at its lowest speed {np.min(speeds):.4g}", limits)
    rule = np.array([steps_per_period(model, float(s)) for s in speeds])
    buckets = 2 ** np.ceil(np.log2(rule)).astype(int)
    n = len(model.state_names)
    check_array(
        2 * int(buckets.max()) * (n + 1) ** 2,
        8,
        f"{what} at {int(buckets.max())} steps per period (from its lowest speed)",
        limits,
    )
    check_steps(int(np.sum(buckets)) * 2 * len(sources) * (n + 1), f"{what} (its batched RK4 steps)", limits)
    return _Setup(
        speeds,
        sources,
        p,
        mean,
        X_contact,
        model.generated.mesh_names,
        delta_static,
        force_static,
        B,
        sign,
        sign * delta_static - B,
        buckets,
        np.array([point.mesh_frequency for point in points]),
    )


def _solutions(model: Model, setup: _Setup):
    """(source index, speed indices, spectral radius, delta, force) of the periodic solution in
    contact, per source and bucket of speeds sharing a step count; delta and force at the steps."""
    names = model.generated.inputs
    omega_all = 2.0 * math.pi * setup.frequencies
    for steps in np.unique(setup.buckets):
        where = np.nonzero(setup.buckets == steps)[0]
        theta = np.pi * np.arange(2 * steps) / steps
        U_all = model.inputs_at_phase(theta)
        for k, source in enumerate(setup.sources):
            U = U_all.copy() if source == ALL else np.repeat(setup.mean[None, :], len(theta), axis=0)
            if source != ALL:
                i = names.index(source)
                U[:, i] = U_all[:, i]
            rho, delta, force = _periodic_steady_state(
                model, U, setup.p, omega_all[where], int(steps), setup.X_contact
            )
            yield k, where, rho, delta, force


@dataclass(frozen=True)
class SteadyState:
    """The linear periodic solution in mesh contact at one speed, over one mesh period."""

    speed: float
    phase: np.ndarray  # mesh phase of each sample, radians, 0 .. 2 pi (excluded)
    deflection: np.ndarray  # mesh deflection delta at each phase (m, or the model's unit)
    force: np.ndarray  # dynamic mesh force k f(delta) + c delta_dot at each phase
    static_deflection: float
    static_force: float
    radius: float  # spectral radius of its monodromy: >= 1, no such steady state is approached
    # every mesh's deflection and force, (meshes, phases); the above are the first mesh's
    mesh_deflection: np.ndarray | None = None
    mesh_force: np.ndarray | None = None

    def harmonics(self, orders: int = 12) -> np.ndarray:
        """Amplitudes of mesh orders 1 .. `orders` of the deflection (its Fourier series)."""
        spectrum = np.fft.rfft(self.deflection) / len(self.deflection)
        out = np.zeros(orders)
        top = min(orders, len(spectrum) - 1)
        out[:top] = 2.0 * np.abs(spectrum[1 : top + 1])
        return out


@drive_aliases
def steady_state(
    model: Model, speed, load: float, *, source: str = ALL, limits: Limits = DEFAULT_LIMITS
) -> tuple[SteadyState, ...]:
    """The linear steady state in contact (the dynamic factor's solution) at each speed, sampled
    at the RK4 step starts: what the response is made of while the teeth stay in contact.

    Parameters
    ----------
    model, load :
        As for `run`.
    speed : float or sequence of float
        The speeds, in the model's unit (sorted ascending in the result).
    source : str
        "all" (default), or one time-varying input alone (the others at their means).
    limits : Limits
        The memory it may take (`modelgen.limits`).

    Returns
    -------
    tuple of SteadyState
        One per speed: deflection and mesh force over one mesh period, their static values, the
        monodromy's spectral radius; `harmonics(orders)` gives the deflection's mesh harmonics.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.dynamic_factor import steady_state
    >>> spur = modelgen.load_model(model="spur")  # e = cos(theta): order 1 only
    >>> (state,) = steady_state(spur, 0.5, 0.1)
    >>> [round(float(a), 4) for a in state.harmonics(3)], round(state.static_force, 6)
    ([0.0266, 0.0, 0.0], 0.1)
    """
    setup = _setup(model, speed, load, (source,), limits, "a steady state")
    out: list = [None] * len(setup.speeds)
    for _, where, rho, delta, force in _solutions(model, setup):
        steps = delta.shape[2]
        for row, j in enumerate(where):
            out[j] = SteadyState(
                float(setup.speeds[j]),
                2.0 * np.pi * np.arange(steps) / steps,
                delta[row, 0].copy(),
                force[row, 0].copy(),
                float(setup.delta_static[0]),
                float(setup.force_static[0]),
                float(rho[row]),
                delta[row].copy(),
                force[row].copy(),
            )
    return tuple(out)
