"""Where a drive can resonate: its modes with their share of strain energy in the mesh and their
damping, and the Campbell diagram's crossings of mesh orders with those modes.

A mode that stores no strain energy in the mesh spring is not excited by anything the mesh does
(load fluctuation, arm, stiffness variation), whatever its frequency; one that stores little is
barely damped by the mesh damping. The share is the eigenvalue sensitivity
k dlambda/dk / lambda (lambda = omega^2, k the mesh stiffness), which for a conservative system is
exactly (mesh strain energy) / (total strain energy) of the mode; it needs only the generated
Jacobian, in contact and in the backlash gap (where the mesh spring is absent).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from modelgen.errors import ModelgenError
from modelgen.limits import DEFAULT_LIMITS, Limits, check_items, count_text
from modelgen.runtime import Model
from modelgen.value_rules import check_integer


@dataclass(frozen=True)
class Mode:
    """One undamped mode of the system linearised in mesh contact at the inputs' means."""

    number: int  # 1-based, ascending frequency
    frequency: float  # Hz (per unit time for a nondimensional model)
    mesh_participation: float  # share of the mode's strain energy in the mesh spring, 0..1 (nan: rigid mode)
    damping_ratio: float  # modal damping ratio w^T (M^-1 C) v / (2 omega w^T v) (nan: rigid mode)
    shape: np.ndarray  # right eigenvector over the position coordinates, largest entry 1
    mesh_shares: tuple[float, ...] = ()  # several meshes: each mesh's share of the strain energy (nan: rigid)


@dataclass(frozen=True)
class Crossing:
    """A mesh order meeting a resonance on the Campbell diagram: order * f_m(speed) = frequency."""

    speed: float
    order: int  # n of n f_m
    kind: str  # "direct" (n f_m = f_i), "parametric" (n f_m = 2 f_i), "combination" (n f_m = f_i + f_j)
    modes: tuple[int, ...]  # mode numbers
    frequency: float  # the resonance frequency met: f_i, 2 f_i or f_i + f_j
    weight: float  # mesh participation of the mode(s) times the relative amplitude of harmonic n


def contact_state(model: Model, u: np.ndarray, p: np.ndarray, depth: float = 2.0) -> np.ndarray:
    """A state with the mesh in contact (mesh deflection `depth` B, or 1 unit if B = 0), others as
    small as can be: the least-norm X with mesh_deflection(X) = target (the deflection is linear in X);
    with several meshes, every mesh so."""
    if model.generated.n_meshes > 1:
        G, at_rest = model.mesh_deflection_rows(u, p)
        B = np.ravel(model.backend("half_backlash", p))
        target = np.where(B > 0, depth * B, 1.0)
        return np.linalg.lstsq(G, target - at_rest, rcond=None)[0]
    B = half_backlash(model, p)
    grad, at_rest = model.mesh_deflection_coefficients(u, p)
    if not np.any(grad):
        raise ModelgenError(f"model '{model.name}': the mesh deflection does not depend on the state")
    target = depth * B if B > 0 else 1.0
    return grad * ((target - at_rest) / float(grad @ grad))


def half_backlash(model: Model, p: np.ndarray) -> float:
    return float(np.ravel(model.backend("half_backlash", p))[0])


def contact_system(
    model: Model, u: np.ndarray, p: np.ndarray, X: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(A, b) of X' = A X + b in mesh contact (delta > B) at inputs u: the rhs there is affine.
    X: a state to take them at (default: contact_state); used only if the mesh is in contact there."""
    A, b = contact_systems(model, np.asarray(u, dtype=float)[None, :], p, X)
    return A[0], b[0]


def contact_systems(
    model: Model, U: np.ndarray, p: np.ndarray, X: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """`contact_system` at each row of U: A (rows, n, n) and b (rows, n), the backend evaluated a
    row at a time without its per-call conversions (`rows`): the dynamic factor takes thousands."""
    U = np.ascontiguousarray(U, dtype=float)
    rows, n = len(U), len(model.state_names)
    B = np.ravel(model.backend("half_backlash", p))
    at = np.empty((rows, n))
    inside = np.zeros(rows, dtype=bool)
    if X is not None:
        deflections = model.backend.rows("mesh_deflection", X, U, p).reshape(rows, -1)
        inside = np.all(deflections > 1.5 * B, axis=1)
        at[inside] = X
    for r in np.nonzero(~inside)[0]:
        at[r] = contact_state(model, U[r], p)
    A = model.backend.rows("jacobian", at, U, p).reshape(rows, n, n)
    f = model.backend.rows("rhs", at, U, p).reshape(rows, n)
    return A, np.array([f[r] - A[r] @ at[r] for r in range(rows)]).reshape(rows, n)


def modes(model: Model) -> tuple[Mode, ...]:
    """The modes at the inputs' means, with mesh participation and modal damping ratio.

    Parameters
    ----------
    model : Model
        From `load_model`.

    Returns
    -------
    tuple of Mode
        Ascending in frequency: each mode's frequency (Hz, or per unit time), its share of strain
        energy in the mesh spring (k dlambda/dk / lambda, from the Jacobian in contact minus in the
        gap), its modal damping ratio and its shape.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.resonance import modes
    >>> (mode,) = modes(modelgen.load_model(model="spur"))
    >>> round(mode.frequency, 6), mode.mesh_participation, round(mode.damping_ratio, 6)
    (0.159155, 1.0, 0.05)
    """
    u = model.mean_input_vector()
    p = model.parameter_vector(0.0)
    if model.generated.n_meshes > 1:
        return _modes_of_meshes(model, u, p)
    n = len(model.state_names) // 2
    A_contact, _ = contact_system(model, u, p)
    B = half_backlash(model, p)
    stiffness = -A_contact[n:, :n]  # M^-1 K
    damping = -A_contact[n:, n:]  # M^-1 C
    if B > 0:
        A_gap = np.atleast_2d(model.backend("jacobian", np.zeros(2 * n), u, p))
        mesh = -(A_contact - A_gap)[n:, :n]  # M^-1 K_mesh: the mesh spring's part
    elif model.generated.mesh_stiffness in model.generated.inputs:  # no gap: take the mesh stiffness away
        u_free = np.array(u, dtype=float)
        u_free[model.generated.inputs.index(model.generated.mesh_stiffness)] = 0.0
        A_free, _ = contact_system(model, u_free, p)
        mesh = -(A_contact - A_free)[n:, :n]  # M^-1 K_mesh: linear in the mesh stiffness
    else:  # a model generated before the manifest named its mesh stiffness
        mesh = np.full_like(stiffness, np.nan)
    lam, left, right = scipy.linalg.eig(stiffness, left=True, right=True)
    order = np.argsort(lam.real)
    scale = np.max(np.abs(lam))
    out = []
    for number, i in enumerate(order, start=1):
        w, v, value = left[:, i], right[:, i], lam[i].real
        norm = w.conj() @ v
        rigid = abs(value) <= 1e-12 * scale
        share = math.nan if rigid else float(((w.conj() @ mesh @ v) / norm).real / value)
        omega = math.sqrt(max(value, 0.0))
        zeta = math.nan if rigid else float(((w.conj() @ damping @ v) / norm).real / (2.0 * omega))
        shape = v.real / v.real[np.argmax(np.abs(v.real))]
        out.append(Mode(number, omega / (2.0 * math.pi), share, zeta, shape))
    return tuple(out)


def _modes_of_meshes(model: Model, u: np.ndarray, p: np.ndarray) -> tuple[Mode, ...]:
    """modes() of a model of several meshes: the linearised M, K, C (every mesh in contact) and
    each mesh's stiffness K_i = K(u) - K(u with k_i = 0) (K is linear in each mesh stiffness, in
    full or reduced coordinates). Where M and K are symmetric (full coordinates) the modes are the
    M-orthonormal ones of the pencil (K, M) (scipy's eigh: exact for the repeated frequencies of
    equally spaced planets) and mesh i's share of mode j's strain energy is phi^T K_i phi / phi^T K
    phi; otherwise (a reduced model) w^H M^-1 K_i v / (lambda w^H v) with the left and right
    eigenvectors, as for one mesh. Within a repeated frequency the split between meshes depends on
    the basis chosen; their sum over it does not. A mesh sharing its stiffness input with another
    has no share of its own (nan)."""
    M, K, C = model.linear_matrices(u)
    inputs = model.generated.inputs
    meshes = model.generated.meshes
    parts = []
    for mesh in meshes:
        if sum(m.stiffness == mesh.stiffness for m in meshes) > 1 or mesh.stiffness not in inputs:
            parts.append(np.full_like(K, np.nan))
            continue
        without = np.array(u, dtype=float)
        without[inputs.index(mesh.stiffness)] = 0.0
        parts.append(K - model.linear_matrices(without)[1])
    scale_K = np.abs(K).max()
    if np.allclose(M, M.T, rtol=1e-12, atol=0) and np.allclose(K, K.T, rtol=1e-12, atol=1e-12 * scale_K):
        lam, phi = scipy.linalg.eigh(K, M)
        pairs = [(value, v, lambda A, v=v: float(v @ A @ v)) for value, v in zip(lam, phi.T)]
    else:
        lam, left, right = scipy.linalg.eig(np.linalg.solve(M, K), left=True, right=True)
        order = np.argsort(lam.real)
        lam = lam.real[order]
        pairs = []
        for value, i in zip(lam, order):
            w, v = left[:, i], right[:, i]
            norm = w.conj() @ v
            pairs.append(
                (
                    value,
                    v.real,
                    lambda A, w=w, v=v, norm=norm: float(
                        ((w.conj() @ np.linalg.solve(M, A) @ v) / norm).real
                    ),
                )
            )
    scale = np.max(np.abs(lam))
    out = []
    for number, (value, v, quadratic) in enumerate(pairs, start=1):
        rigid = abs(value) <= 1e-12 * scale
        omega = 0.0 if rigid else math.sqrt(max(value, 0.0))
        strain = quadratic(K)  # lambda, for either normalisation
        shares = tuple(math.nan if rigid else quadratic(part) / strain for part in parts)
        share = math.nan if rigid else float(sum(shares))
        zeta = math.nan if rigid else quadratic(C) / (2.0 * omega)
        shape = v / v[np.argmax(np.abs(v))]
        out.append(Mode(number, omega / (2.0 * math.pi), share, zeta, shape, shares))
    return tuple(out)


def _harmonic_amplitudes(model: Model) -> np.ndarray:
    """(inputs, H) amplitude of harmonic n of each input relative to its mean (absolute if the
    mean is 0): what an input's n-th harmonic brings to the mesh."""
    series = model.input_series()
    H = max((s.harmonics for s in series if not s.is_constant), default=0)
    out = np.zeros((len(series), H))
    for i, s in enumerate(series):
        for r in range(1, s.harmonics + 1):
            c = s.cos[r - 1] if r <= len(s.cos) else 0.0
            d = s.sin[r - 1] if r <= len(s.sin) else 0.0
            out[i, r - 1] = math.hypot(c, d) / (abs(s.mean) if s.mean else 1.0)
    return out


CONTENT_FLOOR = 1e-3  # mesh orders whose quasi-static content falls below this carry no response


def _reference_load(model: Model) -> float:
    """The heaviest load the parameter file names, else the model file's default load, else 1."""
    loads = model.operating_range.loads
    if loads:
        return float(max(loads))
    declared = next((d for d in model.generated.declared if d.name == model.drive.load), None)
    return 1.0 if declared is None or declared.default is None else float(declared.default)


def quasi_static_content(model: Model, orders: int = 64, load: float | None = None) -> np.ndarray:
    """Amplitudes of mesh orders 1 .. `orders` of the quasi-static mesh deflection (the static
    equilibrium in contact at each mesh phase), relative to its elastic mean (delta - B): what all
    the inputs together bring to the mesh, products included (a stiffness with 5 harmonics gives
    1/k with all of them), as the speed goes to 0.

    Parameters
    ----------
    model : Model
        From `load_model`.
    orders : int
        How many mesh orders.
    load : float, optional
        The load it is taken at (default: the heaviest the parameter file names, else the model
        file's default); under a load that scales the whole forcing it does not matter.

    Returns
    -------
    ndarray
        Relative amplitude of each order 1 .. `orders`.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.resonance import quasi_static_content
    >>> [round(float(a), 3) for a in quasi_static_content(modelgen.load_model(case=1), 3)]  # eta 1 + 0.2 sin
    [0.2, 0.0, 0.0]
    """
    u0 = model.mean_input_vector()
    p = model.parameter_vector(_reference_load(model) if load is None else load)
    count = 4 * max(orders, 16)
    theta = 2.0 * np.pi * np.arange(count) / count
    B = half_backlash(model, p)
    X_contact = contact_state(model, u0, p, depth=3.0)
    delta = np.zeros(count)
    for k, u in enumerate(model.inputs_at_phase(theta)):
        A, b = contact_system(model, u, p, X_contact)
        X = np.linalg.lstsq(A, -b, rcond=None)[0]  # a rigid-body mode (if any) leaves delta alone
        c, d = model.mesh_deflection_coefficients(u, p)
        delta[k] = c @ X + d
    spectrum = np.fft.rfft(delta) / count
    elastic = abs(spectrum[0].real) - B
    if elastic <= 0:
        raise ModelgenError(f"model '{model.name}': the static mesh deflection lies in the backlash")
    return 2.0 * np.abs(spectrum[1 : orders + 1]) / elastic


def campbell_orders(model: Model, floor: float = CONTENT_FLOOR) -> int:
    """The highest mesh order that carries response: the inputs' highest harmonic, or the highest
    order whose quasi-static content (`quasi_static_content`) reaches `floor`, whichever is higher.

    Parameters
    ----------
    model : Model
        From `load_model`.
    floor : float
        The relative amplitude below which an order is taken to carry nothing.

    Returns
    -------
    int
        The count of mesh orders a Campbell diagram needs (0: no time-varying input).

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.resonance import campbell_orders
    >>> campbell_orders(modelgen.load_model(case="unmodified")), campbell_orders(modelgen.load_model(case=1))
    (12, 1)
    """
    H = max((s.harmonics for s in model.input_series() if not s.is_constant), default=0)
    if H == 0:
        return 0
    content = quasi_static_content(model)
    carrying = np.nonzero(content >= floor)[0]
    return max(H, int(carrying[-1]) + 1 if carrying.size else 0)


def _mesh_phasing(model: Model, live: list[Mode], orders: int) -> dict | np.ndarray:
    """[order - 1, mode number]: how much of mesh order n reaches mode j once the meshes' phases
    are summed, |sum_i g_ij c_in| / sum_i |g_ij c_in| (1 for one mesh, or where nothing reaches
    it), with g_ij = (Gamma_i phi_j) delta_i the mode's share of mesh i at its static deflection and
    c_in harmonic n of mesh i's stiffness (complex, its phase included): the suppression of planet
    phasing (Parker, J. Sound Vib. 236, 2000) is a 0 here."""
    out = np.ones((max(orders, 1), max((m.number for m in live), default=0) + 1))
    if model.generated.n_meshes == 1 or not orders or not live:
        return out
    u = model.mean_input_vector()
    p = model.parameter_vector(_reference_load(model))
    M, K, _ = model.linear_matrices(u)
    n = M.shape[0]
    rest = np.ravel(model.backend("rhs", np.zeros(2 * n), u, p))[n:]
    static = np.linalg.lstsq(K, M @ rest, rcond=None)[0]  # a rigid-body mode (if any) leaves delta alone
    G, _ = model.mesh_deflection_rows(u, p)
    gamma = G[:, :n]
    series = dict(zip(model.generated.inputs, model.input_series()))
    harmonics = np.zeros((len(gamma), orders), dtype=complex)
    for i, mesh in enumerate(model.generated.meshes):
        s = series.get(mesh.stiffness)
        for r in range(1, min(orders, s.harmonics if s else 0) + 1):
            a = s.cos[r - 1] if r <= len(s.cos) else 0.0
            b = s.sin[r - 1] if r <= len(s.sin) else 0.0
            harmonics[i, r - 1] = (a - 1j * b) / 2
    deflection = gamma @ static
    for m in live:
        g = (gamma @ m.shape) * deflection  # (meshes,)
        terms = g[:, None] * harmonics  # (meshes, orders)
        total = np.abs(terms).sum(axis=0)
        reached = np.abs(terms.sum(axis=0))
        out[:, m.number] = np.where(total > 0, reached / np.where(total > 0, total, 1.0), 1.0)
    return out


def parametric_inputs(model: Model) -> np.ndarray:
    """Which inputs change the linear system's matrix (and so can excite it parametrically), as
    opposed to inputs that only force it (a load fluctuation)."""
    u = model.mean_input_vector()
    p = model.parameter_vector(0.0)
    X = contact_state(model, u, p)
    J0 = np.atleast_2d(model.backend("jacobian", X, u, p))
    flags = []
    for i in range(len(u)):
        v = u.copy()
        v[i] = u[i] * 1.01 if u[i] else 0.01
        J = np.atleast_2d(model.backend("jacobian", X, v, p))
        flags.append(bool(np.max(np.abs(J - J0)) > 1e-12 * np.max(np.abs(J0))))
    return np.array(flags, dtype=bool)


def campbell_crossings(
    model: Model,
    speed_range: tuple[float, float],
    *,
    found: tuple[Mode, ...] | None = None,
    orders: int | None = None,
    limits: Limits = DEFAULT_LIMITS,
) -> tuple[Crossing, ...]:
    """Every crossing of a mesh order n = 1 .. `orders` (default `campbell_orders`: every order
    that carries response, beyond the inputs' own harmonics where their products reach it) with a
    natural frequency (direct), twice one (principal parametric) or a sum of two (combination), at
    speeds in `speed_range`, sorted by speed. The weight of a direct crossing is the mode's mesh
    participation times the larger of the largest relative amplitude of harmonic n of any input
    and the quasi-static mesh deflection's (`quasi_static_content`); of a parametric or combination
    one, the participation(s) times that of the inputs that change the system's matrix
    (parametric_inputs). With several meshes a direct crossing's weight is also multiplied by the
    share of order n that reaches the mode once the meshes' phases are summed (`_mesh_phasing`:
    0 where planet phasing suppresses it). Zero-weight crossings are kept (the table says so).

    Parameters
    ----------
    model : Model
        From `load_model`.
    speed_range : (low, high)
        In the model's speed unit.
    found : tuple of Mode, optional
        `modes(model)`, if computed already.
    orders : int, optional
        The highest mesh order (default: `campbell_orders(model)`).
    limits : Limits
        The orders x modes (and pairs of modes) it loops over (`modelgen.limits`: max_items).

    Returns
    -------
    tuple of Crossing
        Each with its speed, mesh order, kind ('direct', 'parametric', 'combination'), modes,
        frequency and weight.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.resonance import campbell_crossings
    >>> spur = modelgen.load_model(model="spur")  # natural frequency 1/(2 pi): resonance at Omega = 1
    >>> [(round(c.speed, 6), c.order, c.kind) for c in campbell_crossings(spur, (0.5, 2.5))]
    [(1.0, 1, 'direct'), (2.0, 1, 'parametric')]
    """
    lo, hi = sorted(float(s) for s in speed_range)
    model.mesh_frequency(lo), model.mesh_frequency(hi)  # refuses bad speeds
    found = modes(model) if found is None else found
    live = [m for m in found if m.frequency > 0]
    # orders x (direct and parametric per mode, combination per pair), and the inputs' amplitudes
    series = model.input_series()
    H = campbell_orders(model) if orders is None else check_integer("orders", orders, 0)
    check_items(
        H * (2 * len(live) + len(live) * (len(live) - 1) // 2 + len(series)),
        f"a Campbell diagram of {count_text(H)} mesh orders and {count_text(len(live))} modes",
        limits,
    )
    amp = _harmonic_amplitudes(model)
    amp = np.pad(amp, ((0, 0), (0, max(H - amp.shape[1], 0))))[:, :H]
    forcing = amp.max(axis=0) if H and len(amp) else np.zeros(H)
    if H:
        forcing = np.maximum(forcing, quasi_static_content(model, H))
    param = parametric_inputs(model)
    parametric = amp[param].max(axis=0) if H and param.any() else np.zeros(H)
    per_speed = model.frequency_per_speed
    out = []

    phasing = _mesh_phasing(model, live, H)

    def add(order, kind, mode_numbers, freq, weight):
        speed = freq / (order * per_speed)
        if lo <= speed <= hi:
            out.append(Crossing(float(speed), order, kind, mode_numbers, float(freq), float(weight)))

    share = {
        m.number: (0.0 if math.isnan(m.mesh_participation) else max(m.mesh_participation, 0.0)) for m in live
    }
    for n in range(1, H + 1):
        for m in live:
            add(
                n,
                "direct",
                (m.number,),
                m.frequency,
                share[m.number] * forcing[n - 1] * phasing[n - 1, m.number],
            )
            add(n, "parametric", (m.number,), 2.0 * m.frequency, share[m.number] * parametric[n - 1])
        for a in range(len(live)):
            for b in range(a + 1, len(live)):
                i, j = live[a], live[b]
                add(
                    n,
                    "combination",
                    (i.number, j.number),
                    i.frequency + j.frequency,
                    math.sqrt(share[i.number] * share[j.number]) * parametric[n - 1],
                )
    return tuple(sorted(out, key=lambda c: (c.speed, c.order)))
