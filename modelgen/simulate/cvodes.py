"""Method 'cvodes': CasADi's adaptive CVODES (BDF) on the generated CasADi Functions, in the mesh
phase theta = 2 pi f_m t, sampled at the RK4 phases; the reference the default method is checked by."""

from __future__ import annotations

import math
from functools import lru_cache

import casadi
import numpy as np

from modelgen.runtime import CasadiBackend, Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.simulate.result import RunResult, diverged, mesh_results


def phase_dae(model: Model) -> dict:
    """The state equation in the mesh phase theta for CasADi's integrators: dX/dtheta =
    g(X, u(theta), p) / omega, the parameters P = [p, omega], omega = 2 pi f_m."""
    rhs = CasadiBackend(model.generated).function("rhs")
    X = casadi.SX.sym("X", len(model.state_names))
    theta = casadi.SX.sym("theta")
    P = casadi.SX.sym("P", len(model.generated.parameters) + 1)
    u = casadi.vertcat(*(series.symbolic(theta, casadi.cos, casadi.sin) for series in model.input_series()))
    return {"x": X, "p": P, "t": theta, "ode": rhs(X, u, P[:-1]) / P[-1]}


@lru_cache(maxsize=32)
def _cvodes_integrators(
    model: Model, n_transient: int, n_record: int, samples_per_period: int, rtol: float, atol: float
):
    """CVODES in the mesh phase (`phase_dae`)."""
    cas = CasadiBackend(model.generated)
    dae = phase_dae(model)
    opts = {"reltol": rtol, "abstol": atol, "max_num_steps": 10**8}
    two_pi = 2.0 * math.pi
    transient = (
        casadi.integrator("transient", "cvodes", dae, 0.0, [two_pi * n_transient], opts)
        if n_transient
        else None
    )
    grid = two_pi * (n_transient + np.arange(1, n_record * samples_per_period + 1) / samples_per_period)
    record = casadi.integrator("record", "cvodes", dae, two_pi * n_transient, list(grid), opts)
    return (
        transient,
        record,
        cas.function("mesh_deflection").map(n_record * samples_per_period),
        cas.function("mesh_force").map(n_record * samples_per_period),
        cas.function("half_backlash"),
    )


def run_cvodes(
    point: OperatingPoint,
    plan: RunPlan,
    X0: np.ndarray,
    samples: int,
    stride: int,
    rtol: float = 1e-10,
    atol: float = 1e-14,
) -> RunResult:
    """CVODES in the mesh phase, sampled `samples` times a period (its statistics from every sample)."""
    model, speed, load = point.model, point.speed, point.load
    n_record, bound = plan.record_periods, plan.bound
    transient, record, deflection, force, half_backlash = _cvodes_integrators(
        model, plan.transient_periods, n_record, samples, rtol, atol
    )
    p = point.parameters
    omega = 2.0 * math.pi * point.mesh_frequency
    P = np.r_[p, omega]
    n = len(model.state_names)
    try:
        X = np.asarray(transient(x0=X0, p=P)["xf"]).reshape(-1) if transient is not None else X0
        grid = np.asarray(record(x0=X, p=P)["xf"])  # (n, n_record * samples), at the end of each sample
    except RuntimeError as exc:
        return diverged(
            speed,
            load,
            "cvodes",
            samples,
            np.full((n_record, n), np.nan),
            X0,
            f"CVODES failed: {str(exc).splitlines()[-1][:200]}",
        )
    # samples at the start of each step: the record's initial state, then all but the last grid point
    starts = np.concatenate([X[:, None], grid[:, :-1]], axis=1)
    theta = 2.0 * math.pi * np.arange(n_record * samples) / samples
    U = model.inputs_at_phase(theta).T
    Pm = np.repeat(p[:, None], n_record * samples, axis=1)
    meshes = model.generated.mesh_names
    d = np.asarray(deflection(starts, U, Pm)).reshape(len(meshes), -1)  # (meshes, samples)
    F = np.asarray(force(starts, U, Pm)).reshape(len(meshes), -1)
    B = np.asarray(half_backlash(p)).reshape(-1)
    poincare = grid[:, samples - 1 :: samples].T.copy()
    final = grid[:, -1].copy()
    if not np.all(np.isfinite(grid)) or np.max(np.abs(grid)) > bound:
        return diverged(
            speed,
            load,
            "cvodes",
            samples,
            poincare,
            final,
            f"|state| exceeded {bound:g} or became non-finite",
        )
    per_period = lambda mask: np.sum(np.any(mask.reshape(len(meshes), n_record, samples), axis=2), axis=1)  # noqa: E731
    sums = lambda v: np.stack([v.sum(axis=1), (v * v).sum(axis=1), v.max(axis=1), v.min(axis=1)], axis=1)  # noqa: E731
    # the RK4 kernels' layout: eight sums per mesh; separation per mesh, back side per mesh, periods
    stats = np.concatenate([sums(d), sums(F)], axis=1).reshape(-1)
    counts = np.concatenate([per_period(np.abs(d) <= B[:, None]), per_period(d < -B[:, None]), [n_record]])
    each = mesh_results(meshes, stats, counts, n_record * samples, located=False)
    extra = {"meshes": each} if len(meshes) > 1 else {}
    return RunResult(
        speed,
        load,
        "cvodes",
        samples,
        poincare,
        final,
        each[0].delta,
        each[0].force,
        each[0].separation_periods,
        each[0].backside_periods,
        samples=np.c_[starts.T, d.T, F.T][::stride] if stride else None,
        sample_interval=stride / (samples * point.mesh_frequency) if stride else 0.0,
        **extra,
    )
