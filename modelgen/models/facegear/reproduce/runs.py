"""`modelgen reproduce`: the paper's Sect. 3 figures from this model, and a report that puts each of
the paper's claims beside what the model shows, with the speeds. Nothing here is tuned to agree:
a claim the model does not show is reported as not reproduced.

This module runs the sweeps and draws the figures; what they show is gathered in `findings`, the
claims are graded in `claims`, the report's text is written by `report` (all of this package).
It draws with pyplot and leaves the backend to its caller (the command line sets Agg).
"""

from __future__ import annotations

import functools
import os
import threading
import time
from collections.abc import Callable
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from modelgen.analysis import coexisting_attractors, impact_class, jump_windows, mesh_harmonics, spectrum
from modelgen.analysis.bifurcations import (
    motion_classes,
    period_doublings,
    up_down_classes,
)
from modelgen.analysis.dynamic_factor import dynamic_factor_map
from modelgen.analysis.motion import motion_name
from modelgen.analysis.resonance import campbell_crossings, modes
from modelgen.errors import ModelgenError
from modelgen.execute import check_scheduler
from modelgen.fileio import write_atomic
from modelgen.models.facegear.paper import CLAIMED_SPEEDS
from modelgen.models.facegear.reproduce.claims import _confirm_chaos, _label, claims
from modelgen.models.facegear.reproduce.findings import (
    LOAD,
    ZOOM_CASES,
    ZOOM_RPM,
    FullSweeps,
    Grids,
    ZoomFindings,
)
from modelgen.models.facegear.reproduce.report import _report
from modelgen.orbits.continuation import Branch, continue_orbit
from modelgen.orbits.shooting import shoot
from modelgen.plots import bifurcation_map, campbell_diagram, map_with_dynamic_factor, save_figure
from modelgen.runtime import load_model
from modelgen.simulate import run
from modelgen.sweeps import sweep, sweep_loads
from modelgen.value_rules import check_workers


def _harmonics(ds: xr.Dataset, per_speed: float) -> np.ndarray:
    """(rpm, 8) amplitudes of mesh orders 1..8 of delta, from the sweep's series."""
    out = []
    for k, rpm in enumerate(ds["speed"].values):
        x = ds["series"].isel(speed=k, output=0).values
        x = x[np.isfinite(x)]
        out.append(
            mesh_harmonics(x, float(ds["series_dt"].values[k]), per_speed * rpm)
            if len(x) > 16
            else np.full(8, np.nan)
        )
    return np.array(out)


def _tag(case) -> str:
    return "unmodified" if case == "unmodified" else f"case{case}"


def reproduce(
    out: Path,
    *,
    quick: bool = False,
    workers: int | None = None,
    log: Callable[[str], None] = print,
    scheduler: str | None = None,
) -> Path:
    """Run the sweeps, write Figs 6-15 analogs and report.md into `out`; return the report's path.
    The sweeps and searches run in `workers` local processes, or on the Dask scheduler at
    `scheduler` ("tcp://host:port"), with the same numbers."""
    check_workers(workers)
    check_scheduler(scheduler)
    where = dict(workers=workers, scheduler=scheduler)
    grids = Grids.quick() if quick else Grids.paper()
    out = Path(out)
    t0 = time.perf_counter()
    load_at_start = os.getloadavg()[0]  # the report says on what machine and load its time was taken
    unmodified = load_model(case="unmodified")
    per_speed = unmodified.frequency_per_speed  # f_m per rpm: N_p / 60
    common = dict(
        transient_periods=grids.transient,
        record_periods=grids.record,
        series=("delta",),
        samples_per_period=grids.samples_per_period,
        **where,
    )
    log(f"sweeps 100..10000 rpm ({len(grids.full_rpm)} speeds), unmodified, 10 and 600 N m")
    light, heavy = sweep_loads(unmodified, grids.full_rpm, (10.0, 600.0), **common)  # lanes of one call
    cases = {}
    for case in (1, 2, 3):
        log(f"sweep 100..10000 rpm, case {case}, 600 N m")
        cases[case] = sweep(load_model(case=case), grids.full_rpm, 600.0, **common)
    zooms = _zoom_sweeps(grids, where, log)
    findings = {case: _zoom_findings(case, zooms[case], grids, where, log) for case in ZOOM_CASES}

    log("figures 6-15 and the Campbell diagrams")
    figures = {}
    figures["fig06"] = bifurcation_map(light, out / "fig06-bifurcation-10Nm.png")
    figures["fig07"] = map_with_dynamic_factor(
        heavy, findings["unmodified"].dynamic_factor, out / "fig07-bifurcation-600Nm.png", marks=_marks()
    )
    h_light, h_heavy = _harmonics(light, per_speed), _harmonics(heavy, per_speed)
    figures["fig08"] = _harmonic_map(
        light["speed"].values, h_light, "10 N m", out / "fig08-harmonics-10Nm.png"
    )
    figures["fig09"] = _harmonic_map(
        heavy["speed"].values, h_heavy, "600 N m", out / "fig09-harmonics-600Nm.png"
    )
    figures["fig10"] = _force_extremes(heavy, cases[3], out / "fig10-force-extremes.png")
    figures["fig11"] = _rms_mean(cases, out / "fig11-rms-mean-cases.png")
    h_cases = {c: _harmonics(ds, per_speed) for c, ds in cases.items()}
    figures["fig12"] = _case_harmonics(grids.full_rpm, h_cases, out / "fig12-harmonics-cases.png")
    for case, f in findings.items():
        figures[f"fig13-{_tag(case)}"] = _hysteresis(
            f.zoom, f.impacts, _label(case), out / f"fig13-rms-mean-up-down-{_tag(case)}.png"
        )
        figures[f"fig14-{_tag(case)}"] = _coexisting(
            f.model, f.searches, per_speed, _label(case), out / f"fig14-coexisting-{_tag(case)}.png"
        )
        figures[f"fig15-{_tag(case)}"] = map_with_dynamic_factor(
            f.zoom, f.dynamic_factor, out / f"fig15-bifurcation-zoom-{_tag(case)}.png", marks=_marks()
        )
        figures[f"campbell-{_tag(case)}"] = campbell_diagram(
            f.modes,
            f.crossings,
            unmodified.drive,
            per_speed,
            (float(grids.df_rpm[0]), float(grids.df_rpm[-1])),
            out / f"campbell-{_tag(case)}.png",
            orders=max((c.order for c in f.crossings), default=1),
            dynamic_factor=f.dynamic_factor,
            marks=_marks(),
        )

    log("the claims and the report")
    seconds = time.perf_counter() - t0
    machine = _machine(workers, scheduler, load_at_start)
    report = _report(
        grids,
        claims(
            FullSweeps(
                grids,
                light,
                heavy,
                cases,
                h_light,
                per_speed,
                unmodified,
                motion_classes(light),
                motion_classes(heavy),
            ),
            findings,
        ),
        findings,
        figures,
        seconds,
        machine,
    )
    path = out / "report.md"
    write_atomic(path, report)
    return path


def _machine(workers: int | None, scheduler: str | None, load_at_start: float) -> str:
    """Where the report's time was taken: the cores, the workers (or the cluster) and the load."""
    where = f"Dask scheduler {scheduler}" if scheduler else f"{workers or os.cpu_count()} workers"
    return (
        f"{os.cpu_count()} cores, {where}, load average {load_at_start:.1f} at the start and "
        f"{os.getloadavg()[0]:.1f} at the end"
    )


def _marks() -> tuple[tuple[float, str], ...]:
    return tuple((c.rpm, f"{c.rpm:g}") for c in CLAIMED_SPEEDS)


def _zoom_sweeps(grids: Grids, where: dict, log) -> dict:
    """Up and down sweeps 5000-7500 rpm at 600 N m of every zoom case, the cases side by side.

    Each case's up and down chain run as two lanes of one kernel call per speed (their speeds
    share one step count: `sweep`'s lanes), so one case keeps one core busy; with two or more local
    workers (or a cluster) the cases run at once, in threads (the kernels release the GIL), the
    workers split between them. The numbers are each chain's own either way."""
    log(
        f"up and down sweeps {ZOOM_RPM[0]:.0f}..{ZOOM_RPM[1]:.0f} rpm ({len(grids.zoom_rpm)} speeds), "
        f"{' and '.join(_label(case) for case in ZOOM_CASES)}, 600 N m"
    )

    def zoom(case, workers: dict) -> xr.Dataset:
        return sweep(
            load_model(case=case),
            grids.zoom_rpm,
            600.0,
            direction="both",
            transient_periods=grids.transient,
            record_periods=grids.record,
            locate_impacts=True,
            **workers,
        )

    cores = where["workers"] or os.cpu_count() or 1
    if where["scheduler"] is None and cores < len(ZOOM_CASES):  # one worker: one case after the other
        return {case: zoom(case, where) for case in ZOOM_CASES}
    share = where if where["scheduler"] else dict(where, workers=cores // len(ZOOM_CASES))
    return _at_once({case: functools.partial(zoom, case, share) for case in ZOOM_CASES})


def _at_once(calls: dict) -> dict:
    """Each call in a thread of its own, their results by key; the first exception is raised here.
    The threads are daemons, so Ctrl-C ends the reproduction at once instead of waiting for them
    (it leaves nothing half-written: every file is written whole or not at all)."""
    results, errors = {}, []

    def one(key, call) -> None:
        try:
            results[key] = call()
        except BaseException as exc:  # noqa: BLE001 (raised in the caller's thread below)
            errors.append(exc)

    threads = [
        threading.Thread(target=one, args=item, daemon=True, name="modelgen-zoom") for item in calls.items()
    ]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    if errors:
        raise errors[0]
    return results


def _zoom_findings(case, zoom: xr.Dataset, grids: Grids, where: dict, log) -> ZoomFindings:
    """From a case's up and down sweeps 5000-7500 rpm at 600 N m (`_zoom_sweeps`): the dynamic
    factor and Campbell crossings, period doublings, chaos confirmed by the Lyapunov exponent,
    coexisting-attractor searches at the paper's speeds and where the sweeps disagree, and the
    period-1 branch's continuation."""
    model = load_model(case=case)
    log(f"dynamic factor and Campbell crossings, {_label(case)}")
    df = dynamic_factor_map(model, grids.df_rpm, 600.0)
    found = modes(model)
    crossings = campbell_crossings(model, (float(grids.df_rpm[0]), float(grids.df_rpm[-1])), found=found)
    windows = jump_windows(zoom)
    impacts = impact_class(zoom)
    classes = up_down_classes(zoom)
    rpm = zoom["speed"].values
    doublings = [
        (p.speed, d, p.text) for d, motions in classes.items() for p in period_doublings(rpm, motions)
    ]
    chaos = []
    for d, motions in classes.items():
        chaos += [
            (r, d, ly)
            for r, ly in _confirm_chaos(model, zoom.sel(direction=d), motions, 600.0, grids.lyapunov_checks)
        ]
    # searches: the paper's three speeds, and the speed of largest up/down difference in each window
    speeds = [5651.0, 5781.0, 6585.0]
    for w in windows:
        block = zoom["delta_rms"]
        inside = (rpm >= w.start_rpm) & (rpm <= w.end_rpm)
        diff = np.abs(block.sel(direction="up").values - block.sel(direction="down").values)
        speeds.append(float(rpm[inside][np.argmax(diff[inside])]))
    log(f"coexisting-solution searches at {', '.join(f'{s:.0f}' for s in speeds)} rpm, {_label(case)}")
    rng = np.random.default_rng(0)
    B = model.params["half_backlash"]
    searches = {}
    for speed in dict.fromkeys(speeds):
        k = int(np.argmin(np.abs(rpm - speed)))
        starts = [zoom.sel(direction=d)["final_state"].values[k] for d in ("up", "down")]
        starts += [
            np.r_[np.zeros(4), rng.uniform(-2 * B, 4 * B), np.zeros(4), rng.uniform(-3, 3)]
            for _ in range(grids.starts)
        ]
        searches[speed] = coexisting_attractors(
            model,
            speed,
            600.0,
            starts,
            transient_periods=grids.search_transient,
            record_periods=grids.record,
            locate_impacts=True,
            **where,
        )
    branch = None
    if case in grids.continuation:
        log(f"continuation of the period-1 orbit {rpm[0]:.0f}..{rpm[-1]:.0f} rpm, {_label(case)}, 600 N m")
        branch = _continuation(model, zoom)
    return ZoomFindings(
        case, model, found, zoom, df, crossings, windows, impacts, classes, doublings, chaos, searches, branch
    )


def _continuation(model, zoom: xr.Dataset) -> Branch | str:
    """The period-1 branch from the up sweep's first attractor across the zoom range, or why not."""
    speeds = zoom["speed"].values
    try:
        orbit = shoot(model, float(speeds[0]), 600.0, zoom.sel(direction="up")["final_state"].values[0])
        return continue_orbit(model, orbit, (float(speeds[0]), float(speeds[-1])))
    except ModelgenError as exc:
        return f"no period-1 orbit to continue from {speeds[0]:.0f} rpm ({exc})"


# harmonics below this fraction of the largest one drawn are round-off, not response: the axes stop there
HARMONIC_FLOOR = 1e-6


def _floored(values: np.ndarray, top: float) -> tuple[np.ndarray, float]:
    floor = HARMONIC_FLOOR * top
    return np.where(values >= floor, values, np.nan), floor


def _harmonic_map(rpm, harmonics, load, path):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    shown, floor = _floored(harmonics[:, :8] * 1e6, float(np.nanmax(harmonics[:, :8])) * 1e6)
    for k in range(8):
        ax.semilogy(rpm, shown[:, k], lw=1, label=f"{k + 1}x mesh")
    ax.set_ylim(bottom=floor)
    ax.set_xlabel("pinion speed (rpm)")
    ax.set_ylabel("amplitude of δ (µm)")
    ax.set_title(f"Mesh harmonics of δ against speed, unmodified, {load} (Figs 8-9)")
    ax.legend(ncol=4, fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path)


def _force_extremes(unmodified, modified, path):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, what in zip(axes, ("max", "min")):
        for ds, label, style in ((unmodified, "unmodified", "r-"), (modified, "modified (case 3)", "b--")):
            ax.plot(ds["speed"], ds[f"force_{what}"] / 1e3, style, lw=1, label=label)
        ax.set_xlabel("pinion speed (rpm)")
        ax.set_ylabel(f"{what} dynamic mesh force (kN)")
        ax.legend()
        ax.grid(alpha=0.3)
    fig.suptitle("Dynamic mesh force, 600 N m (Fig 10)")
    fig.tight_layout()
    return save_figure(fig, path)


def _rms_mean(cases, path):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for c, ds in cases.items():
        axes[0].plot(ds["speed"], ds["delta_rms"] * 1e6, lw=1, label=f"case {c}")
        axes[1].plot(ds["speed"], ds["delta_mean"] * 1e6, lw=1, label=f"case {c}")
    for ax, what in zip(axes, ("rms", "mean")):
        ax.set_xlabel("pinion speed (rpm)")
        ax.set_ylabel(f"{what} of δ (µm)")
        ax.legend()
        ax.grid(alpha=0.3)
    fig.suptitle("Effect of the time-varying mesh characteristics, 600 N m (Fig 11)")
    fig.tight_layout()
    return save_figure(fig, path)


def _case_harmonics(rpm, h_cases, path):
    fig, axes = plt.subplots(2, 3, figsize=(14, 7), sharex=True)
    top = max(float(np.nanmax(h[:, 2:8])) for h in h_cases.values()) * 1e6
    for k, ax in zip(range(2, 8), axes.ravel()):
        for c, h in h_cases.items():
            shown, floor = _floored(h[:, k] * 1e6, top)
            ax.semilogy(rpm, shown, lw=1, label=f"case {c}")
        ax.set_ylim(bottom=floor)
        ax.set_title(f"{k + 1}x mesh")
        ax.grid(alpha=0.3)
    axes[0, 0].legend()
    for ax in axes[:, 0]:
        ax.set_ylabel("amplitude of δ (µm)")
    for ax in axes[1]:
        ax.set_xlabel("pinion speed (rpm)")
    fig.suptitle("Harmonics 3-8 of δ, cases 1-3, 600 N m (µm; Fig 12)")
    fig.tight_layout()
    return save_figure(fig, path)


def _hysteresis(zoom, impacts, label, path):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    marks = {"no impact": "o", "single-sided impact": "^", "double-sided impact": "s"}
    for direction, color in (("up", "tab:red"), ("down", "tab:blue")):
        block = zoom.sel(direction=direction)
        for ax, what in zip(axes, ("rms", "mean")):
            ax.plot(
                block["speed"],
                block[f"delta_{what}"] * 1e6,
                "-",
                color=color,
                lw=1,
                label=f"{direction} sweep",
            )
            labels = impacts.sel(direction=direction).values
            for name, marker in marks.items():
                sel = labels == name
                if sel.any():
                    ax.plot(
                        block["speed"].values[sel],
                        block[f"delta_{what}"].values[sel] * 1e6,
                        marker,
                        color=color,
                        mfc="none",
                        ms=4,
                        label=f"{name} ({direction})",
                    )
    for ax, what in zip(axes, ("rms", "mean")):
        ax.set_xlabel("pinion speed (rpm)")
        ax.set_ylabel(f"{what} of δ (µm)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Steady-state rms and mean, {label}, 600 N m, up and down (Fig 13)")
    fig.tight_layout()
    return save_figure(fig, path)


ATTRACTOR_COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:purple")  # attractor i: one colour in both rows


def _coexisting(model, searches, per_speed, case_label, path):
    """Phase portraits (top) and spectra (bottom) of the first attractors found at each searched
    speed; attractor i has one colour in both rows, its share of the starts in the legend."""
    fig, axes = plt.subplots(2, len(searches), figsize=(4.7 * len(searches), 7), squeeze=False)
    for col, (rpm, found) in enumerate(searches.items()):
        starts = sum(len(a.members) for a in found)
        for i, attractor in enumerate(found[:2]):
            colour = ATTRACTOR_COLOURS[i]
            r = run(
                model,
                rpm,
                LOAD,
                transient_periods=0,
                record_periods=16,
                initial_state=attractor.poincare[-1],
                series_stride=1,
            )
            name = f"{motion_name(attractor.motion)} ({len(attractor.members)} of {starts} starts)"
            axes[0, col].plot(r.samples[:, 4] * 1e6, r.samples[:, 9], lw=0.6, color=colour, label=name)
            axes[0, col].plot(r.poincare[:, 4] * 1e6, r.poincare[:, 9], "o", color=colour, mfc="none", ms=5)
            orders, amp = spectrum(r.samples[:, 4], r.sample_interval, per_speed * rpm)
            axes[1, col].plot(orders, amp * 1e6, lw=0.8, color=colour, label=name)
        axes[0, col].set_title(f"{rpm:g} rpm: {len(found)} attractor(s) found")
        axes[0, col].set_xlabel("δ (µm)")
        axes[0, col].set_ylabel("dδ/dt (m/s)")
        axes[0, col].legend(fontsize=7)
        axes[1, col].set_xlim(0, 12)
        axes[1, col].set_xlabel("mesh order")
        axes[1, col].set_ylabel("amplitude of δ (µm)")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    fig.suptitle(f"Coexisting solutions, {case_label}, {LOAD:g} N m (Fig 14)")
    fig.tight_layout()
    return save_figure(fig, path)
