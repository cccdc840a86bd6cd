"""`modelgen reproduce`: the paper's Sect. 3 figures from this model, and a report that puts each of
the paper's claims beside what the model shows, with the speeds. Nothing here is tuned to agree:
a claim the model does not show is reported as not reproduced.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from modelgen.analysis import (  # noqa: E402
    classify_motion, coexisting_attractors, impact_class, jump_windows, mesh_harmonics, spectrum,
)
from modelgen.analysis.shooting import shoot  # noqa: E402
from modelgen.calibration import CALIBRATION_FILE  # noqa: E402
from modelgen.continuation import Branch, continue_orbit  # noqa: E402
from modelgen.errors import ModelgenError  # noqa: E402
from modelgen.fileio import write_atomic  # noqa: E402
from modelgen.plots import bifurcation_map, save_figure  # noqa: E402
from modelgen.runtime import load_model  # noqa: E402
from modelgen.simulate import run  # noqa: E402
from modelgen.sweeps import sweep  # noqa: E402


@dataclass(frozen=True)
class Grids:
    """Speed grids and period counts of one reproduction."""

    full_rpm: np.ndarray  # the maps 100 .. 10000 rpm (Figs 6-12)
    zoom_rpm: np.ndarray  # 5500 .. 7500 rpm (Figs 13, 15)
    transient: int  # long: above 6000 rpm the support modes need ~1000 mesh periods to die out
    record: int
    samples_per_period: int
    starts: int  # initial states of the coexisting-solution search

    @staticmethod
    def quick() -> "Grids":
        return Grids(np.linspace(100, 10000, 100), np.linspace(5500, 7500, 41), 800, 32, 16, 8)

    @staticmethod
    def paper() -> "Grids":
        return Grids(np.linspace(100, 10000, 991), np.linspace(5500, 7500, 401), 2000, 100, 32, 32)


def _classes(ds: xr.Dataset) -> list:
    return [classify_motion(ds["poincare"].isel(rpm=k).values) for k in range(ds.sizes["rpm"])]


def _harmonics(ds: xr.Dataset, per_speed: float) -> np.ndarray:
    """(rpm, 8) amplitudes of mesh orders 1..8 of delta, from the sweep's series."""
    out = []
    for k, rpm in enumerate(ds["rpm"].values):
        x = ds["series"].isel(rpm=k, output=0).values
        x = x[np.isfinite(x)]
        out.append(mesh_harmonics(x, float(ds["series_dt"].values[k]), per_speed * rpm) if len(x) > 16 else np.full(8, np.nan))
    return np.array(out)


def _sub_mesh_share(ds: xr.Dataset, per_speed: float, k: int) -> float:
    x = ds["series"].isel(rpm=k, output=0).values
    x = x[np.isfinite(x)]
    orders, amp = spectrum(x, float(ds["series_dt"].values[k]), per_speed * float(ds["rpm"].values[k]))
    energy = amp**2
    return float(energy[(orders > 0) & (orders < 0.95)].sum() / max(energy[orders > 0].sum(), 1e-300))


def reproduce(out: Path, *, quick: bool = False, workers: int | None = None,
              log: Callable[[str], None] = print) -> Path:
    """Run the sweeps, write Figs 6-15 analogs and report.md into `out`; return the report's path."""
    grids = Grids.quick() if quick else Grids.paper()
    out = Path(out)
    t0 = time.perf_counter()
    unmodified = load_model(case="unmodified")
    per_speed = unmodified.frequency_per_speed  # f_m per rpm: N_p / 60
    common = dict(transient_periods=grids.transient, record_periods=grids.record, workers=workers,
                  series=("delta",), samples_per_period=grids.samples_per_period)
    log(f"sweeps 100..10000 rpm ({len(grids.full_rpm)} speeds), unmodified, 10 and 600 N m")
    light = sweep(unmodified, grids.full_rpm, 10.0, **common)
    heavy = sweep(unmodified, grids.full_rpm, 600.0, **common)
    cases = {}
    for case in (1, 2, 3):
        log(f"sweep 100..10000 rpm, case {case}, 600 N m")
        cases[case] = sweep(load_model(case=case), grids.full_rpm, 600.0, **common)
    log(f"up and down sweeps 5500..7500 rpm ({len(grids.zoom_rpm)} speeds), case 2, 600 N m")
    case2 = load_model(case=2)
    zoom = sweep(case2, grids.zoom_rpm, 600.0, direction="both", transient_periods=grids.transient,
                 record_periods=grids.record, workers=workers)

    figures = {}
    figures["fig06"] = bifurcation_map(light, out / "fig06-bifurcation-10Nm.png")
    figures["fig07"] = bifurcation_map(heavy, out / "fig07-bifurcation-600Nm.png")
    h_light, h_heavy = _harmonics(light, per_speed), _harmonics(heavy, per_speed)
    figures["fig08"] = _harmonic_map(light["rpm"].values, h_light, "10 N m", out / "fig08-harmonics-10Nm.png")
    figures["fig09"] = _harmonic_map(heavy["rpm"].values, h_heavy, "600 N m", out / "fig09-harmonics-600Nm.png")
    figures["fig10"] = _force_extremes(heavy, cases[3], out / "fig10-force-extremes.png")
    figures["fig11"] = _rms_mean(cases, out / "fig11-rms-mean-cases.png")
    h_cases = {c: _harmonics(ds, per_speed) for c, ds in cases.items()}
    figures["fig12"] = _case_harmonics(grids.full_rpm, h_cases, out / "fig12-harmonics-cases.png")
    figures["fig13"] = _hysteresis(zoom, out / "fig13-rms-mean-up-down.png")
    figures["fig15"] = bifurcation_map(zoom, out / "fig15-bifurcation-zoom.png")

    log("coexisting-solution searches at 5651, 5781, 6585 rpm")
    rng = np.random.default_rng(0)
    B = case2.params["half_backlash"]
    starts = [np.r_[np.zeros(4), rng.uniform(-2 * B, 4 * B), np.zeros(4), rng.uniform(-3, 3)] for _ in range(grids.starts)]
    searches = {rpm: coexisting_attractors(case2, rpm, 600.0, starts, transient_periods=2 * grids.transient,
                                           record_periods=grids.record, workers=workers)
                for rpm in (5651.0, 5781.0, 6585.0)}
    figures["fig14"] = _coexisting(case2, searches, per_speed, out / "fig14-coexisting.png")

    log("continuation of the period-1 orbit 5500..7500 rpm, case 2, 600 N m")
    branch = _continuation(case2, zoom)

    report = _report(grids, light, heavy, cases, zoom, searches, h_light, h_heavy, h_cases, figures, per_speed,
                     time.perf_counter() - t0, branch)
    path = out / "report.md"
    write_atomic(path, report)
    return path


def _continuation(model, zoom: xr.Dataset) -> Branch | str:
    """The period-1 branch from the up sweep's first attractor across the zoom range, or why not."""
    speeds = zoom["rpm"].values
    try:
        orbit = shoot(model, float(speeds[0]), 600.0, zoom.sel(direction="up")["final_state"].values[0])
        return continue_orbit(model, orbit, (float(speeds[0]), float(speeds[-1])))
    except ModelgenError as exc:
        return f"no period-1 orbit to continue from {speeds[0]:.0f} rpm ({exc})"


def _branch_text(branch: Branch | str) -> str:
    if isinstance(branch, str):
        return branch
    events = ", ".join(f"{e.kind} at {e.rpm:.1f} rpm" for e in branch.bifurcations) or "no bifurcation"
    return (f"continuation: {len(branch.rpm)} period-1 orbits {branch.rpm.min():.0f}-{branch.rpm.max():.0f} rpm, "
            f"{int(branch.stable.sum())} stable (largest multiplier modulus {np.max(np.abs(branch.multipliers[:, 0])):.3f}); {events}")


# ---- figures ----------------------------------------------------------------------------------

def _harmonic_map(rpm, harmonics, load, path):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for k in range(8):
        ax.semilogy(rpm, harmonics[:, k] * 1e6, lw=1, label=f"{k + 1}x mesh")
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
            ax.plot(ds["rpm"], ds[f"force_{what}"] / 1e3, style, lw=1, label=label)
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
        axes[0].plot(ds["rpm"], ds["delta_rms"] * 1e6, lw=1, label=f"case {c}")
        axes[1].plot(ds["rpm"], ds["delta_mean"] * 1e6, lw=1, label=f"case {c}")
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
    for k, ax in zip(range(2, 8), axes.ravel()):
        for c, h in h_cases.items():
            ax.semilogy(rpm, h[:, k] * 1e6, lw=1, label=f"case {c}")
        ax.set_title(f"{k + 1}x mesh")
        ax.grid(alpha=0.3)
    axes[0, 0].legend()
    for ax in axes[1]:
        ax.set_xlabel("pinion speed (rpm)")
    fig.suptitle("Harmonics 3-8 of δ, cases 1-3, 600 N m (µm; Fig 12)")
    fig.tight_layout()
    return save_figure(fig, path)


def _hysteresis(zoom, path):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    marks = {"no impact": "o", "single-sided impact": "^", "double-sided impact": "s"}
    impacts = impact_class(zoom)
    for direction, color in (("up", "tab:red"), ("down", "tab:blue")):
        block = zoom.sel(direction=direction)
        for ax, what in zip(axes, ("rms", "mean")):
            ax.plot(block["rpm"], block[f"delta_{what}"] * 1e6, "-", color=color, lw=1, label=f"{direction} sweep")
            labels = impacts.sel(direction=direction).values
            for name, marker in marks.items():
                sel = labels == name
                if sel.any():
                    ax.plot(block["rpm"].values[sel], block[f"delta_{what}"].values[sel] * 1e6, marker, color=color,
                            mfc="none", ms=4, label=f"{name} ({direction})")
    for ax, what in zip(axes, ("rms", "mean")):
        ax.set_xlabel("pinion speed (rpm)")
        ax.set_ylabel(f"{what} of δ (µm)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Steady-state rms and mean, case 2, 600 N m, up and down (Fig 13)")
    fig.tight_layout()
    return save_figure(fig, path)


def _coexisting(model, searches, per_speed, path):
    fig, axes = plt.subplots(2, 3, figsize=(14, 7))
    for col, (rpm, found) in enumerate(searches.items()):
        for attractor in found[:2]:
            start = attractor.poincare[-1]
            r = run(model, rpm, 600.0, transient_periods=0, record_periods=16, initial_state=start, series_stride=1)
            label = f"{attractor.motion.kind}{'' if attractor.motion.period is None else ' ' + str(attractor.motion.period)} ({100 * attractor.share:.0f} %)"
            axes[0, col].plot(r.series[:, 4] * 1e6, r.series[:, 9], lw=0.6, label=label)
            axes[0, col].plot(r.poincare[:, 4] * 1e6, r.poincare[:, 9], "o", mfc="none", ms=5)
            orders, amp = spectrum(r.series[:, 4], r.series_dt, per_speed * rpm)
            axes[1, col].plot(orders, amp * 1e6, lw=0.8, label=label)
        axes[0, col].set_title(f"{rpm:g} rpm: {len(found)} attractor(s) found")
        axes[0, col].set_xlabel("δ (µm)")
        axes[0, col].set_ylabel("dδ/dt (m/s)")
        axes[0, col].legend(fontsize=7)
        axes[1, col].set_xlim(0, 8)
        axes[1, col].set_xlabel("mesh order")
        axes[1, col].set_ylabel("amplitude of δ (µm)")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    fig.suptitle("Coexisting solutions, case 2, 600 N m (Fig 14)")
    fig.tight_layout()
    return save_figure(fig, path)


# ---- the report -------------------------------------------------------------------------------

def _calibration_section() -> list[str]:
    """The calibration search (written by `modelgen calibrate`) and its outcome."""
    if not CALIBRATION_FILE.is_file():
        return ["\n## Calibration\n", "No calibration search has been run (`modelgen calibrate`).\n"]
    data = json.loads(CALIBRATION_FILE.read_text())
    candidates, phenomena = data["candidates"], data["phenomena"]
    best = candidates[0]
    counts = [sum(c["shown"][k] for c in candidates) for k in range(len(phenomena))]
    space = "; ".join(f"{k} in {v}" for k, v in data["space"].items())
    lines = [
        "\n## Calibration\n",
        f"Mesh damping, Rayleigh damping, load ratio and backlash are not given by the paper. `modelgen calibrate` "
        f"scored {len(candidates)} combinations ({space}) by diagnostic sweeps (case 2, 600 N m, 5500-7500 rpm up and "
        f"down; 10 N m below 2500 rpm) for the phenomena below.\n",
        "| phenomenon | candidates showing it |", "|---|---|",
    ]
    lines += [f"| {p} | {n} of {len(candidates)} |" for p, n in zip(phenomena, counts)]
    lines.append(f"\nBest: {best['score']} of {len(phenomena)} phenomena, with {best['values']}. "
                 + ("The heavy-load phenomena of Sect. 3.3 are not reproduced by any combination in these ranges, "
                    "so the reference values are kept." if best["score"] <= 1 or not any(best["shown"][1:3]) else
                    "The reference parameter set should take these values."))
    return lines


def _describe_classes(classes) -> str:
    kinds = {}
    for m in classes:
        key = f"period-{m.period}" if m.kind == "period-n" else m.kind
        kinds[key] = kinds.get(key, 0) + 1
    return ", ".join(f"{k}: {v}" for k, v in sorted(kinds.items(), key=lambda kv: -kv[1]))


def _verdict(ok: bool) -> str:
    return "**reproduced**" if ok else "**not reproduced**"


def _report(grids, light, heavy, cases, zoom, searches, h_light, h_heavy, h_cases, figures, per_speed, seconds,
            branch: Branch | str) -> str:
    rpm = light["rpm"].values
    c_light, c_heavy = _classes(light), _classes(heavy)
    rows = []

    below = rpm < 2500
    periodic_below = [m for m, b in zip(c_light, below) if b and m.kind == "period-n"]
    share = len(periodic_below) / max(below.sum(), 1)
    rows.append(("Light load (10 N m): periodic motion below 2500 rpm",
                 f"{len(periodic_below)} of {below.sum()} speeds periodic ({_describe_classes([m for m, b in zip(c_light, below) if b])})",
                 share > 0.9))

    window = (rpm > 2500) & (rpm < 3500)
    peak = float(rpm[window][np.argmax(light["delta_rms"].values[window] - light["delta_mean"].values[window])])
    near = (rpm > 2700) & (rpm < 3300)
    classes_near = [m for m, b in zip(c_light, near) if b]
    has_both = any(m.kind == "period-n" for m in classes_near) and any(m.kind == "chaotic" for m in classes_near)
    five = h_light[near][:, :5].sum(axis=1) / np.nansum(h_light[near], axis=1)
    rows.append(("Resonance near 3000 rpm (10 N m) with periodic and chaotic motion; harmonics 1-5 dominant",
                 f"largest fluctuation at {peak:.0f} rpm (first mode 967 Hz meets the mesh frequency at {967 / per_speed:.0f} rpm); "
                 f"2700-3300 rpm: {_describe_classes(classes_near)}; orders 1-5 carry {100 * np.nanmedian(five):.0f} % of the order 1-8 amplitude",
                 abs(peak - 3000) < 300 and has_both and np.nanmedian(five) > 0.8))

    above = rpm > 6000
    classes_above = [m for m, b in zip(c_light, above) if b]
    non_periodic = sum(m.kind != "period-n" for m in classes_above)
    sub = [_sub_mesh_share(light, per_speed, k) for k in np.nonzero(above)[0]]
    rows.append(("Light load: chaos above 6000 rpm with frequencies below the mesh frequency",
                 f"{non_periodic} of {len(classes_above)} speeds non-periodic ({_describe_classes(classes_above)}); "
                 f"median share of sub-mesh spectral energy {100 * np.median(sub):.1f} %",
                 non_periodic > 0.5 * len(classes_above)))

    heavy_above = [m for m, b in zip(c_heavy, above) if b]
    periodic_heavy = sum(m.kind == "period-n" for m in heavy_above)
    rows.append(("Heavy load (600 N m): periodic motion above 6000 rpm",
                 f"{periodic_heavy} of {len(heavy_above)} speeds periodic ({_describe_classes(heavy_above)})",
                 periodic_heavy > 0.9 * len(heavy_above)))

    windows = jump_windows(zoom)
    impacts = impact_class(zoom)
    text = "; ".join(f"{w.start_rpm:.0f}-{w.end_rpm:.0f} rpm (up jumps after {w.jump_up_rpm:.0f}, down drops below {w.jump_down_rpm:.0f})" for w in windows) or "none"
    in_paper = [w for w in windows if w.start_rpm < 5750 and w.end_rpm > 5600]
    single = [str(v) for v in impacts.sel(direction="up").values[(zoom["rpm"].values > 5600) & (zoom["rpm"].values < 5750)]]
    rows.append(("Jump window near 5631-5701 rpm (case 2, 600 N m) with single-sided impact",
                 f"hysteresis windows: {text}; impacts 5600-5750 rpm (up): {', '.join(sorted(set(single))) or 'n/a'}; "
                 f"{_branch_text(branch)}",
                 bool(in_paper) and "single-sided impact" in single))

    coexist = []
    for speed, found in searches.items():
        kinds = ", ".join(f"{a.motion.kind}{'' if a.motion.period is None else ' ' + str(a.motion.period)} ({100 * a.share:.0f} %)" for a in found)
        coexist.append(f"{speed:.0f} rpm: {len(found)} attractor(s) [{kinds}]")
    rows.append(("Coexisting solutions near 5651, 5781, 6585 rpm (P1/P1, P2/P1, P1/P3)", "; ".join(coexist),
                 all(len(found) >= 2 for found in searches.values())))

    doublings = []
    for direction in ("up", "down"):
        block = zoom.sel(direction=direction)
        periods = [m.period if m.kind == "period-n" else None for m in _classes(block)]
        for k in range(1, len(periods)):
            if periods[k - 1] and periods[k] and periods[k] == 2 * periods[k - 1]:
                doublings.append(f"{block['rpm'].values[k]:.0f} rpm ({direction}, P{periods[k - 1]} -> P{periods[k]})")
    found_pd = [] if isinstance(branch, str) else [e for e in branch.bifurcations if e.kind == "period-doubling"]
    rows.append(("Period doubling near 5762, 6545, 6947, 7068 rpm",
                 (", ".join(doublings) or "none found in the sweeps") + "; continuation of the period-1 branch: "
                 + (", ".join(f"{e.rpm:.1f} rpm" for e in found_pd) or "no multiplier through -1"),
                 bool(doublings) or bool(found_pd)))

    onsets = []
    block = zoom.sel(direction="up")
    kinds = [m.kind for m in _classes(block)]
    for k in range(1, len(kinds)):
        if kinds[k] == "chaotic" and kinds[k - 1] != "chaotic":
            onsets.append(f"{block['rpm'].values[k]:.0f} rpm")
    rows.append(("Chaos onset near 6033 and 6143 rpm", ", ".join(onsets) or "no chaotic speed in 5500-7500 rpm", bool(onsets)))

    def change(ds, ref):
        return float(np.median(np.abs(ds["delta_rms"].values - ref["delta_rms"].values) / ref["delta_rms"].values))

    arm_only, arm_with_stiffness, stiffness = change(cases[2], cases[1]), change(cases[3], heavy), change(cases[3], cases[2])
    rows.append(("The modification (time-varying arm) changes the response slightly",
                 f"median relative change of rms(δ) from the time-varying arm: {100 * arm_only:.2f} % (case 2 against 1), "
                 f"{100 * arm_with_stiffness:.2f} % (case 3 against unmodified); from the time-varying stiffness: "
                 f"{100 * stiffness:.2f} % (case 3 against 2)",
                 max(arm_only, arm_with_stiffness) < 0.05))

    lines = [
        "# The paper's Sect. 3 beside this model\n",
        f"Generated by `modelgen reproduce{' --quick' if grids.full_rpm.size < 991 else ''}` in {seconds:.0f} s: "
        f"{grids.full_rpm.size} speeds 100-10000 rpm, {grids.zoom_rpm.size} speeds 5500-7500 rpm up and down, "
        f"{grids.transient} transient + {grids.record} recorded mesh periods, reference parameter set "
        "(a reconstruction of the paper's Tables 1-2; for damping, load ratio and backlash see the calibration below).\n",
        "| claim of the paper | what this model shows | verdict |", "|---|---|---|",
    ]
    for claim, shown, ok in rows:
        lines.append(f"| {claim} | {shown} | {_verdict(ok)} |")
    lines += _calibration_section()
    lines.append("\n## Figures\n")
    for name, path in sorted(figures.items()):
        lines.append(f"- {name}: [{Path(path).name}]({Path(path).name})")
    lines.append("")
    return "\n".join(lines)
