"""A sweep's results as an xarray Dataset: its variables, their attributes, and NetCDF."""

from __future__ import annotations

import json
from collections.abc import Sequence

import numpy as np
import xarray as xr

from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.simulate import RunResult
from modelgen.sweeps.checks import SweepSettings
from modelgen.runtime.plan import step_rule
from modelgen.version import __version__

FIGURES = ("rms", "mean", "max", "min")


def build_dataset(
    points: Sequence[OperatingPoint],
    X0: np.ndarray,
    chains: dict[str, list[int]],
    results: dict,
    plan: RunPlan,
    settings: SweepSettings,
    fingerprint: str,
) -> xr.Dataset:
    """The sweep's Dataset: per chain and speed its Poincaré points, figures and counts, with the
    attributes that say what it ran (`points` ascending, of one model at one load)."""
    model = points[0].model
    speeds = np.array([p.speed for p in points])
    names = list(model.state_names)
    record = plan.record_periods
    blocks = []
    for chain in chains:
        rows = [results[(chain, i)] for i in range(len(speeds))]
        figures = {}
        for quantity in ("delta", "force"):
            values = np.array([getattr(r, quantity) for r in rows])
            for k, figure in enumerate(FIGURES):
                figures[f"{quantity}_{figure}"] = ("speed", values[:, k])
        extra = _series_variables(model, rows, settings.series) if settings.series else {}
        extra.update(_mesh_variables(model, rows))
        poincare = np.array([r.poincare for r in rows])
        block = xr.Dataset(
            {
                "poincare": (("speed", "period", "state"), poincare),
                "poincare_deflection": (
                    ("speed", "period"),
                    _section_deflection(points[0], poincare),
                ),
                "final_state": (("speed", "state"), np.array([r.final_state for r in rows])),
                **figures,
                "separation_periods": (
                    "speed",
                    np.array([r.separation_periods for r in rows], dtype=np.int32),
                ),
                "backside_periods": ("speed", np.array([r.backside_periods for r in rows], dtype=np.int32)),
                "diverged": ("speed", np.array([r.diverged for r in rows])),
                "diverged_reason": ("speed", np.array([r.reason for r in rows], dtype=str)),
                "steps_per_period": ("speed", np.array([r.steps_per_period for r in rows], dtype=np.int32)),
                **extra,
            },
            coords={
                "speed": speeds,
                "period": np.arange(record),
                "state": names,
                "state_unit": ("state", list(model.generated.state_units)),
                **({"output": list(settings.series)} if settings.series else {}),
                **({"mesh": list(model.generated.mesh_names)} if model.generated.n_meshes > 1 else {}),
            },
        )
        blocks.append(block)
    if settings.direction == "both":
        dataset = xr.concat(blocks, dim=xr.DataArray(list(chains), dims="direction", name="direction"))
    else:
        dataset = blocks[0]
    _describe(dataset, model)
    dataset.attrs.update(_attributes(model, X0, plan, settings, fingerprint))
    return dataset


def _section_deflection(point: OperatingPoint, poincare: np.ndarray) -> np.ndarray:
    """The mesh deflection at each Poincaré point (speed, period): a state of a reduced model, an
    output (affine in the state, delta = Gamma q) of one in full coordinates; the points lie at the
    mesh phase 0, where the inputs are the same for all."""
    model = point.model
    c, at_rest = model.mesh_deflection_coefficients(model.inputs_at_phase([0.0])[0], point.parameters)
    return poincare @ c + at_rest


def _mesh_variables(model: Model, rows: list[RunResult]) -> dict:
    """A model of several meshes: each mesh's figures and counts, (speed, mesh); NaN and 0 where a
    run diverged. (The variables without `mesh` are the first mesh's.)"""
    meshes = model.generated.n_meshes
    if meshes == 1:
        return {}
    out = {}
    for quantity in ("delta", "force"):
        values = np.full((len(rows), meshes, 4), np.nan)
        for k, r in enumerate(rows):
            for i, mesh in enumerate(r.meshes):
                values[k, i] = getattr(mesh, quantity)
        for j, figure in enumerate(FIGURES):
            out[f"mesh_{quantity}_{figure}"] = (("speed", "mesh"), values[:, :, j])
    for count in ("separation_periods", "backside_periods", "crossings"):
        values = np.zeros((len(rows), meshes), dtype=np.int32)
        for k, r in enumerate(rows):
            for i, mesh in enumerate(r.meshes):
                values[k, i] = getattr(mesh, count)
        out[f"mesh_{count}"] = (("speed", "mesh"), values)
    return out


def _series_variables(model: Model, rows: list[RunResult], outputs: Sequence[str]) -> dict:
    """The chosen outputs' time series, (speed, sample, output), NaN-padded where a speed has fewer."""
    columns = [(*model.state_names, "mesh_deflection", "mesh_force").index(o) for o in outputs]
    length = max((len(r.samples) for r in rows if r.samples is not None), default=0)
    data = np.full((len(rows), length, len(outputs)), np.nan)
    for k, r in enumerate(rows):
        if r.samples is not None and not r.diverged:
            data[k, : len(r.samples)] = r.samples[:, columns]
    return {
        "series": (("speed", "sample", "output"), data),
        "series_dt": ("speed", np.array([r.sample_interval for r in rows])),
    }


def mesh_force_unit(mesh_unit: str) -> str:
    """The mesh force's unit: N where the deflection is in m, 1 for a nondimensional model."""
    return {"m": "N", "1": "1"}.get(mesh_unit, f"mesh stiffness x {mesh_unit}")


def _describe(ds: xr.Dataset, model: Model) -> None:
    mesh = model.generated.mesh_unit
    units = {"delta": mesh, "force": mesh_force_unit(mesh)}
    by_state = "per state: the state_unit coordinate"  # states differ in unit (m, rad, m/s, ...)
    ds["poincare"].attrs.update(
        long_name="state at the end of each recorded mesh period (Poincare section)", units_by_state=by_state
    )
    ds["final_state"].attrs.update(long_name="state at the end of the run", units_by_state=by_state)
    ds["state_unit"].attrs["long_name"] = "unit of each state"
    ds["poincare_deflection"].attrs.update(
        long_name=f"mesh deflection {model.generated.mesh_coordinate} at each Poincare point",
        units=model.generated.mesh_unit,
    )
    coordinate = model.generated.mesh_coordinate
    for q, what in (
        ("delta", f"mesh deflection {coordinate}"),
        ("force", f"dynamic mesh force k f({coordinate}) + c {coordinate}_dot"),
    ):
        for figure in FIGURES:
            ds[f"{q}_{figure}"].attrs.update(
                long_name=f"{figure} of the {what} over the recorded periods", units=units[q]
            )
    ds["separation_periods"].attrs["long_name"] = (
        f"recorded periods with tooth separation (|{coordinate}| <= B)"
    )
    ds["backside_periods"].attrs["long_name"] = f"recorded periods with back-side contact ({coordinate} < -B)"
    ds["diverged"].attrs["long_name"] = "the run became non-finite or left the bound"
    if "mesh" in ds.coords:
        ds["mesh"].attrs["long_name"] = "the model's meshes, in the order of its kernels' per-mesh outputs"
        for q, what in (("delta", "deflection"), ("force", "dynamic force k_i f(delta_i) + c_i delta_i_dot")):
            for figure in FIGURES:
                ds[f"mesh_{q}_{figure}"].attrs.update(
                    long_name=f"{figure} of each mesh's {what} over the recorded periods", units=units[q]
                )
        ds["mesh_separation_periods"].attrs["long_name"] = "recorded periods with tooth separation, per mesh"
        ds["mesh_backside_periods"].attrs["long_name"] = "recorded periods with back-side contact, per mesh"
        ds["mesh_crossings"].attrs["long_name"] = "crossings of +-B located in the recorded periods, per mesh"
    drive = model.drive  # the speed coordinate: its name and unit are the model's
    name = drive.speed_description + ("" if drive.speed == drive.speed_unit else f" ({drive.speed})")
    ds["speed"].attrs.update(long_name=name, units=drive.speed_unit)
    if "series" in ds:
        ds["series"].attrs["long_name"] = (
            "sampled outputs over the recorded periods (sample k at k * series_dt)"
        )
        ds["series_dt"].attrs.update(
            long_name="time between series samples", units="s" if mesh == "m" else "1"
        )


def _attributes(model: Model, X0, plan: RunPlan, settings: SweepSettings, fingerprint) -> dict:
    attrs = {
        "title": f"modelgen speed sweep of {model.generated.title}",
        "model": model.name,
        "model_input_hash": model.generated.input_hash,
        "case": str(model.case),
        "load": settings.load,
        "load_parameter": model.drive.load,
        "load_unit": model.drive.load_unit,
        "speed_parameter": model.drive.speed,
        "speed_unit": model.drive.speed_unit,
        "parameter_set": model.parameter_set.name,
        "direction": settings.direction,
        "method": plan.method,
        # 1: steps split at the crossings of +-B (NetCDF has no bool)
        "locate_impacts": int(plan.locate_impacts),
        # trajectories per generated-kernel call (1: the scalar kernel, speed by speed)
        "lanes": settings.lanes,
        "transient_periods": plan.transient_periods,
        "record_periods": plan.record_periods,
        "divergence_bound": plan.bound,
        "samples_per_period": settings.samples_per_period,
        "initial_state": X0,
        "step_rule": json.dumps(step_rule()),
        "modelgen_version": __version__,
        "parameter_file": model.params.path,
        "fingerprint": fingerprint,
        "mesh_unit": model.generated.mesh_unit,
    }
    for key, value in model.params.values.items():
        attrs[f"param_{key}"] = (
            value if isinstance(value, (int, float)) and not isinstance(value, bool) else json.dumps(value)
        )
        attrs[f"source_{key}"] = model.params.sources.get(key, "")
    return attrs
