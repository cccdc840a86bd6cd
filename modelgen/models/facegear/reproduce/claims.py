"""The paper's Sect. 3 claims, each measured on this model's sweeps and graded: the claims read off
the reproduction's findings (`findings`: its grids, the zoom findings of a case, the full sweeps)
with their thresholds, and the claims table of the report. Nothing here is tuned to agree: a
claim the model does not show is graded not reproduced.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from modelgen.analysis import spectrum
from modelgen.analysis.bifurcations import (
    chaos_onsets,
    chaotic_indices,
    matched,
    near,
    windows_at,
)
from modelgen.analysis.lyapunov import lyapunov_speeds
from modelgen.analysis.motion import motion_name
from modelgen.analysis.resonance import modes
from modelgen.analysis.sources import NEAR_MODE, response_source
from modelgen.models.facegear.calibration import PAPER_CHAOS, PAPER_DOUBLINGS, PAPER_JUMP, SPEED_TOL
from modelgen.models.facegear.reproduce.findings import (
    LOAD,
    ZOOM_CASES,
    ZOOM_RPM,
    FullSweeps,
    ZoomFindings,
)
from modelgen.orbits.continuation import Branch


def _sub_mesh_share(ds: xr.Dataset, per_speed: float, k: int) -> float:
    x = ds["series"].isel(speed=k, output=0).values
    x = x[np.isfinite(x)]
    orders, amp = spectrum(x, float(ds["series_dt"].values[k]), per_speed * float(ds["speed"].values[k]))
    energy = amp**2
    return float(energy[(orders > 0) & (orders < 0.95)].sum() / max(energy[orders > 0].sum(), 1e-300))


def _label(case) -> str:
    return "unmodified" if case == "unmodified" else f"case {case}"


def _confirm_chaos(model, ds: xr.Dataset, motions, torque: float, most: int) -> list[tuple[float, float]]:
    """(speed, largest Lyapunov exponent per mesh period) at up to `most` of the speeds classified
    chaotic, spread over them, each from the sweep's final state there."""
    candidates = chaotic_indices(motions)
    chosen = candidates[:: max(1, len(candidates) // max(most, 1))][:most]
    if not chosen:
        return []
    speeds = [float(ds["speed"].values[k]) for k in chosen]
    found = lyapunov_speeds(  # the speeds in pairs of lanes: lyapunov at each, bit for bit
        model,
        speeds,
        torque,
        transient_periods=100,
        periods=200,
        initial_states=ds["final_state"].values[chosen],
    )
    return [(rpm, ly.per_mesh_period) for rpm, ly in zip(speeds, found)]


def _lyapunov_text(checks) -> str:
    return "; ".join(f"{r:.0f} rpm: {ly:+.3f}" for r, ly in checks) or "no chaotic speed to test"


def _branch_text(branch: Branch | str | None) -> str:
    if branch is None:
        return "continuation: not run for this case in this mode"
    if isinstance(branch, str):
        return branch
    events = ", ".join(f"{e.kind} at {e.speed:.1f} rpm" for e in branch.bifurcations) or "no bifurcation"
    return (
        f"continuation: {len(branch.speed)} period-1 orbits {branch.speed.min():.0f}-{branch.speed.max():.0f} rpm, "
        f"{int(branch.stable.sum())} stable (largest multiplier modulus {np.max(np.abs(branch.multipliers[:, 0])):.3f}); {events}"
    )


# ---- figures ----------------------------------------------------------------------------------


def _describe_classes(classes) -> str:
    kinds = {}
    for m in classes:
        key = motion_name(m)
        kinds[key] = kinds.get(key, 0) + 1
    return ", ".join(f"{k}: {v}" for k, v in sorted(kinds.items(), key=lambda kv: -kv[1]))


def _bands(rpm: np.ndarray, mask: np.ndarray) -> list[tuple[float, float]]:
    """Contiguous runs of True in mask as (first, last) speeds."""
    out, start = [], None
    for k, on in enumerate(mask):
        if on and start is None:
            start = k
        if start is not None and (not on or k == len(mask) - 1):
            end = k if on else k - 1
            out.append((float(rpm[start]), float(rpm[end])))
            start = None
    return out


def _source_of(f: ZoomFindings, speed: float) -> str:
    """The resonance a phenomenon at `speed` comes from, read off the response: the mesh harmonics
    of the in-contact steady state there (`response_source`), the largest within NEAR_MODE of a
    mode naming it, all harmonics printed beside the verdict; and the unloading ratio there with
    the inputs that alone reach 1. (A crossing near in speed is no evidence.)"""
    source = response_source(f.model, speed, LOAD, found=f.modes)
    amplitudes = ", ".join(f"{a * 1e6:.1f}" for a in source.amplitudes)
    if source.order is None:
        text = f"no harmonic of the in-contact response at {speed:.0f} rpm lies within {100 * NEAR_MODE:.0f} % of a mode"
    else:
        n, m = source.order, source.mode
        text = (
            f"source, from the in-contact response at {speed:.0f} rpm: order {n} "
            f"({source.amplitudes[n - 1] * 1e6:.1f} µm, the largest harmonic within {100 * NEAR_MODE:.0f} % of a mode) "
            f"meets mode {m} ({source.mode_frequency:.0f} Hz; {n} f_m = f{m} at {source.crossing_speed:.1f} rpm, "
            f"n f_m {100 * source.detuning:+.1f} % off f{m})"
        )
    text += f"; harmonics 1-{len(source.amplitudes)} of δ there (µm): {amplitudes}"
    df = f.dynamic_factor
    j = int(np.argmin(np.abs(df.speeds - speed)))
    alone = [src for k, src in enumerate(df.sources) if src != "all" and df.factor[k, j] >= 1.0]
    return (
        text
        + f"; unloading ratio {df.factor[0, j]:.2f} at {df.speeds[j]:.0f} rpm"
        + (f" ({', '.join(alone)} alone reach 1)" if alone else "")
    )


def _mechanism(f: ZoomFindings) -> str:
    """Why a case shows no separation-driven phenomenon in the zoom range, from its DF map."""
    df = f.dynamic_factor
    inside = (df.speeds >= ZOOM_RPM[0]) & (df.speeds <= ZOOM_RPM[1])
    k = int(np.argmax(df.factor[0][inside]))
    peak, at = float(df.factor[0][inside][k]), float(df.speeds[inside][k])
    if peak < 1.0 and not np.any(df.radius[0][inside] >= 1.0):
        by = ", ".join(
            f"{src} {df.factor[i][inside].max():.3f}" for i, src in enumerate(df.sources) if src != "all"
        )
        return (
            f"the unloading ratio (the linear DF) stays below 1 over {ZOOM_RPM[0]:.0f}-{ZOOM_RPM[1]:.0f} rpm "
            f"(largest {peak:.3f} at {at:.0f} rpm; "
            f"alone: {by}): the teeth never separate, so the response is that of a linear system, unique and period-1"
        )
    return f"the teeth do separate (unloading ratio up to {peak:.2f} at {at:.0f} rpm), yet the phenomenon was not found"


REPRODUCED, SHIFTED, NOT = "**reproduced**", "**reproduced in kind**", "**not reproduced**"

# thresholds of the Sect. 3.1 claims (the Sect. 3.3 ones are at the paper's speeds, within SPEED_TOL)
LIGHT_PERIODIC_BELOW = 2500.0  # rpm: "periodic motion below 2500 rpm" (10 N m)
PERIODIC_SHARE = 0.9  # "periodic": more than this share of the speeds is period-n
RESONANCE_RPM = 3000.0  # the light-load resonance with mode 1
RESONANCE_SEARCH = (2500.0, 3500.0)  # rpm: where its largest fluctuation is sought
RESONANCE_TOL = 300.0  # rpm: a peak this close is the resonance (reproduced at the speed within SPEED_TOL)
RESONANCE_BAND = (2700.0, 3300.0)  # rpm: where periodic and chaotic motion must both be shown
LOW_ORDERS = 5  # "harmonics 1-5 dominant" ...
LOW_ORDERS_SHARE = 0.8  # ... carry more than this share of the order 1-8 amplitude (median over the band)
CHAOS_ABOVE = 6000.0  # rpm: light load chaotic, heavy load periodic above it
NON_PERIODIC_SHARE = 0.5  # "chaos above": more than this share of the speeds is not period-n
SLIGHT_CHANGE = 0.05  # "changes the response slightly": the median relative change of rms(delta) below this
PAPER_COEXISTING = {5651.0: [1, 1], 5781.0: [1, 2], 6585.0: [1, 3]}  # the periods of Fig 14's pairs


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims beside what this model shows: a row of the report's table."""

    claim: str  # what the paper says
    case: str  # the case it is tested on, and why that case
    tool: str  # how this model is asked
    found: str  # the speed(s) found, rpm
    shown: str  # what the model shows, with its numbers
    verdict: str  # REPRODUCED, SHIFTED or NOT


FULL = "sweep 100-10000 rpm from rest"


def _verdict(ok: bool) -> str:
    return REPRODUCED if ok else NOT


def _near(speed: float, paper: float) -> bool:
    return near(speed, paper, SPEED_TOL)


def _light_periodic_claim(s: FullSweeps) -> Claim:
    classes = s.light_classes
    below = s.rpm < LIGHT_PERIODIC_BELOW
    periodic_below = [m for m, b in zip(classes, below) if b and m.kind == "period-n"]
    share = len(periodic_below) / max(below.sum(), 1)
    return Claim(
        "Light load (10 N m): periodic motion below 2500 rpm",
        "unmodified (Fig 6)",
        FULL,
        "below 2500",
        f"{len(periodic_below)} of {below.sum()} speeds periodic ({_describe_classes([m for m, b in zip(classes, below) if b])})",
        _verdict(share > PERIODIC_SHARE),
    )


def _resonance_claim(s: FullSweeps) -> Claim:
    rpm, light = s.rpm, s.light
    window = (rpm > RESONANCE_SEARCH[0]) & (rpm < RESONANCE_SEARCH[1])
    peak = float(
        rpm[window][np.argmax(light["delta_rms"].values[window] - light["delta_mean"].values[window])]
    )
    band = (rpm > RESONANCE_BAND[0]) & (rpm < RESONANCE_BAND[1])
    classes_band = [m for m, b in zip(s.light_classes, band) if b]
    unmodified = s.model
    checks = _confirm_chaos(
        unmodified, light.isel(speed=np.nonzero(band)[0]), classes_band, 10.0, s.grids.lyapunov_checks
    )
    has_both = any(m.kind == "period-n" for m in classes_band) and any(ly > 0 for _, ly in checks)
    h = s.light_harmonics[band]
    low = h[:, :LOW_ORDERS].sum(axis=1) / np.nansum(h, axis=1)
    first = modes(unmodified)[0].frequency
    ok = abs(peak - RESONANCE_RPM) < RESONANCE_TOL and has_both and np.nanmedian(low) > LOW_ORDERS_SHARE
    return Claim(
        "Resonance near 3000 rpm (10 N m) with periodic and chaotic motion; harmonics 1-5 dominant",
        "unmodified (Figs 6, 8)",
        FULL + ", Campbell diagram",
        f"{peak:.0f}",
        f"largest fluctuation at {peak:.0f} rpm (mode 1, {first:.0f} Hz, meets the mesh frequency at "
        f"{first / s.per_speed:.0f} rpm); "
        f"{RESONANCE_BAND[0]:.0f}-{RESONANCE_BAND[1]:.0f} rpm: {_describe_classes(classes_band)}; Lyapunov "
        "exponents per mesh period of chaotic speeds: "
        f"{_lyapunov_text(checks)}; orders 1-{LOW_ORDERS} carry {100 * np.nanmedian(low):.0f} % of the order 1-8 amplitude",
        REPRODUCED if ok and _near(peak, RESONANCE_RPM) else (SHIFTED if ok else NOT),
    )


def _light_chaos_claim(s: FullSweeps) -> Claim:
    above = s.rpm > CHAOS_ABOVE
    classes_above = [m for m, b in zip(s.light_classes, above) if b]
    non_periodic = sum(m.kind != "period-n" for m in classes_above)
    sub = [_sub_mesh_share(s.light, s.per_speed, k) for k in np.nonzero(above)[0]]
    checks = _confirm_chaos(
        s.model, s.light.isel(speed=np.nonzero(above)[0]), classes_above, 10.0, s.grids.lyapunov_checks
    )
    return Claim(
        "Light load: chaos above 6000 rpm with frequencies below the mesh frequency",
        "unmodified (Fig 6)",
        FULL,
        "above 6000",
        f"{non_periodic} of {len(classes_above)} speeds non-periodic ({_describe_classes(classes_above)}); "
        f"median share of sub-mesh spectral energy {100 * np.median(sub):.1f} %; Lyapunov exponents per mesh period "
        f"of chaotic speeds: {_lyapunov_text(checks)}",
        _verdict(non_periodic > NON_PERIODIC_SHARE * len(classes_above) and any(ly > 0 for _, ly in checks)),
    )


def _heavy_periodic_claim(s: FullSweeps) -> Claim:
    above = s.rpm > CHAOS_ABOVE
    heavy_above = [m for m, b in zip(s.heavy_classes, above) if b]
    periodic = sum(m.kind == "period-n" for m in heavy_above)
    return Claim(
        "Heavy load (600 N m): periodic motion above 6000 rpm (Sect. 3.1; Fig 15 shows doubling and chaos there)",
        "unmodified (Fig 7)",
        FULL,
        "above 6000",
        f"{periodic} of {len(heavy_above)} speeds periodic ({_describe_classes(heavy_above)})",
        _verdict(periodic > PERIODIC_SHARE * len(heavy_above)),
    )


def _modification_claim(s: FullSweeps) -> Claim:
    def change(ds, ref):
        return float(
            np.median(np.abs(ds["delta_rms"].values - ref["delta_rms"].values) / ref["delta_rms"].values)
        )

    cases = s.cases
    arm_only, arm_with_stiffness, stiffness = (
        change(cases[2], cases[1]),
        change(cases[3], s.heavy),
        change(cases[3], cases[2]),
    )
    return Claim(
        "The modification (time-varying arm) changes the response slightly",
        "cases 1-3, unmodified (Figs 10-12)",
        FULL,
        "100-10000",
        f"median relative change of rms(δ) from the time-varying arm: {100 * arm_only:.2f} % (case 2 against 1), "
        f"{100 * arm_with_stiffness:.2f} % (case 3 against unmodified); from the time-varying stiffness: "
        f"{100 * stiffness:.2f} % (case 3 against 2)",
        _verdict(max(arm_only, arm_with_stiffness) < SLIGHT_CHANGE),
    )


def _zoom_case(f: ZoomFindings) -> str:
    why = "Sect. 3.3's text" if f.case == 2 else "Fig 15's caption: an enlargement of Fig 7, unmodified"
    return f"{_label(f.case)} ({why})"


def _branch_impacts(f: ZoomFindings, lo: float, hi: float) -> str:
    """Each branch's impact classes in lo..hi rpm, with its least mesh deflection against -B."""
    rpm = f.zoom["speed"].values
    inside = (rpm >= lo) & (rpm <= hi)
    B = f.dynamic_factor.half_backlash
    parts = []
    for d in ("up", "down"):
        kinds = sorted({str(v) for v in f.impacts.sel(direction=d).values[inside]})
        lowest = float(np.min(f.zoom.sel(direction=d)["delta_min"].values[inside]))
        parts.append(f"{d}: {', '.join(kinds)} (min δ {lowest * 1e6:.1f} µm against -B = {-B * 1e6:.0f} µm)")
    return "; ".join(parts)


def _jump_claim(f: ZoomFindings) -> Claim:
    text = (
        "; ".join(
            f"{w.start_rpm:.0f}-{w.end_rpm:.0f} rpm (up jumps after {w.jump_up_rpm:.0f}, down drops below "
            f"{w.jump_down_rpm:.0f}; impacts by branch: {_branch_impacts(f, w.start_rpm, w.end_rpm)}; "
            f"{_source_of(f, 0.5 * (w.start_rpm + w.end_rpm))})"
            for w in f.windows
        )
        or "no hysteresis window"
    )
    at_paper = windows_at(f.windows, *PAPER_JUMP, SPEED_TOL)
    if at_paper:
        verdict, found = REPRODUCED, f"{at_paper[0].start_rpm:.0f}-{at_paper[0].end_rpm:.0f}"
    elif f.windows:
        w = min(f.windows, key=lambda w: abs(w.start_rpm - PAPER_JUMP[0]))
        verdict, found = (
            SHIFTED,
            f"{w.start_rpm:.0f}-{w.end_rpm:.0f} ({100 * (w.start_rpm / PAPER_JUMP[0] - 1):+.1f} %)",
        )
    else:
        verdict, found = NOT, "none"
        text += f"; {_mechanism(f)}"
    return Claim(
        "Jump window 5631-5701 rpm with single-sided impact (600 N m)",
        _zoom_case(f),
        "up/down sweeps with located impacts, 5 rpm (quick: 62.5 rpm); response harmonics in contact",
        found,
        f"hysteresis windows: {text}; {_branch_text(f.branch)}",
        verdict,
    )


def _coexisting_claim(f: ZoomFindings) -> Claim:
    def kinds(found):
        starts = sum(len(a.members) for a in found)
        return ", ".join(f"{motion_name(a.motion)} ({len(a.members)} of {starts} starts)" for a in found)

    def periods(found):
        return sorted(a.motion.period or 0 for a in found[:2])

    expected = PAPER_COEXISTING
    exact = [
        s
        for s, pair in expected.items()
        if len(f.searches.get(s, [])) >= 2 and periods(f.searches[s]) == pair
    ]
    coexist = [s for s, found in f.searches.items() if len(found) >= 2]
    shown = "; ".join(
        f"{s:.0f} rpm: {len(found)} attractor(s) [{kinds(found)}]" for s, found in f.searches.items()
    )
    if exact:
        verdict, found = REPRODUCED, ", ".join(f"{s:.0f}" for s in exact)
    elif coexist:
        verdict = SHIFTED
        found = ", ".join(
            f"{s:.0f}"
            + (
                " (the paper's speed; other periods)"
                if s in expected
                else f" ({100 * (s / min(expected, key=lambda e: abs(e - s)) - 1):+.1f} %)"
            )
            for s in coexist
        )
        shown += f"; near {coexist[0]:.0f} rpm: {_source_of(f, coexist[0])}"
    else:
        verdict, found = NOT, "none"
        shown += f"; {_mechanism(f)}"
    return Claim(
        "Coexisting solutions at 5651, 5781, 6585 rpm (P1/P1, P2/P1, P1/P3)",
        _zoom_case(f),
        "attractor search from the up and down states and random starts",
        found,
        shown,
        verdict,
    )


@dataclass(frozen=True)
class PaperEvent:
    """One of the paper's period-doubling events (Sect. 3.3.2): speed, periods before and after
    (None: a doubling of any period), and the sweep direction it is described in."""

    rpm: float
    before: int | None
    after: int | None
    direction: str | None  # "up", "down" or None (not said)
    words: str

    def same_kind(self, before: int, after: int) -> bool:
        if self.before is None:
            return after == 2 * before
        return (before, after) == (self.before, self.after)


PAPER_DOUBLING_EVENTS = (
    PaperEvent(5762.0, 1, 2, "up", "period-1 -> period-2 with increasing speed, then chaos"),
    PaperEvent(6545.0, 1, 3, "down", "period-1 -> period-3 with decreasing speed, then chaos"),
    PaperEvent(6947.0, None, None, None, "a period doubling, no chaos"),
    PaperEvent(7068.0, None, None, None, "a period doubling, no chaos"),
)
assert tuple(e.rpm for e in PAPER_DOUBLING_EVENTS) == PAPER_DOUBLINGS


@dataclass(frozen=True)
class PeriodChange:
    """Where a sweep (in its own direction) or the continuation goes from one period to another."""

    rpm: float
    before: int
    after: int
    where: str  # "up", "down" or "continuation"

    @property
    def text(self) -> str:
        before, after = motion_name("period-n", self.before), motion_name("period-n", self.after)
        return f"{self.rpm:.0f} rpm ({self.where}, {before} -> {after})"


def period_changes(f: ZoomFindings) -> list[PeriodChange]:
    """Every change of period between neighbouring speeds of each sweep, in the sweep's own
    direction (the down sweep from high to low speed), and the continuation's doublings."""
    rpm = f.zoom["speed"].values
    out = []
    for d, motions in f.classes.items():
        order = range(len(rpm)) if d == "up" else range(len(rpm) - 1, -1, -1)
        periods = [
            (float(rpm[k]), motions[k].period if motions[k].kind == "period-n" else None) for k in order
        ]
        out += [
            PeriodChange(s, p0, p, d) for (_, p0), (s, p) in zip(periods, periods[1:]) if p0 and p and p0 != p
        ]
    if isinstance(f.branch, Branch):
        out += [
            PeriodChange(e.speed, 1, 2, "continuation")
            for e in f.branch.bifurcations
            if e.kind == "period-doubling"
        ]
    return sorted(out, key=lambda c: c.rpm)


def grade_events(changes: list[PeriodChange]) -> list[tuple[PaperEvent, str, PeriodChange | None]]:
    """Each paper event graded on its own, speed and kind: 'reproduced' (the same kind within
    SPEED_TOL), 'in kind' (the same kind elsewhere; each model event is matched to one paper event,
    nearest first, and one bubble seen by both sweeps counts once), 'other kind' (only a
    different change of period at its speed) or 'absent'."""
    distinct: list[PeriodChange] = []
    for c in changes:  # one event per kind and speed band: both sweeps and the continuation see one doubling
        if not any(
            (d.before, d.after) == (c.before, c.after) and near(c.rpm, d.rpm, SPEED_TOL) for d in distinct
        ):
            distinct.append(c)
    pairs = sorted(
        (
            (abs(c.rpm / e.rpm - 1.0), i, j)
            for i, e in enumerate(PAPER_DOUBLING_EVENTS)
            for j, c in enumerate(distinct)
            if e.same_kind(c.before, c.after)
        ),
    )
    matched: dict[int, PeriodChange] = {}
    used: set[int] = set()
    for _, i, j in pairs:
        if i not in matched and j not in used:
            matched[i], used = distinct[j], used | {j}
    out = []
    for i, e in enumerate(PAPER_DOUBLING_EVENTS):
        c = matched.get(i)
        if c is not None:
            out.append((e, "reproduced" if near(c.rpm, e.rpm, SPEED_TOL) else "in kind", c))
            continue
        other = [c for c in changes if near(c.rpm, e.rpm, SPEED_TOL)]
        out.append((e, "other kind", other[0]) if other else (e, "absent", None))
    return out


def _doubling_claim(f: ZoomFindings) -> Claim:
    changes = period_changes(f)
    graded = grade_events(changes)

    def event_text(e: PaperEvent, grade: str, c: PeriodChange | None) -> str:
        head = f"{e.rpm:.0f} rpm ({e.words}): "
        if grade == "reproduced":
            return head + f"reproduced, {c.text}"
        if grade == "in kind":
            return head + f"in kind only, nearest of that kind {c.text}, {100 * (c.rpm / e.rpm - 1):+.1f} %"
        if grade == "other kind":
            return head + f"not reproduced: at its speed only {c.text}, another kind"
        return head + "not reproduced: no such change of period in the zoom range"

    shown = "paper's events graded one by one: " + "; ".join(event_text(*g) for g in graded)
    shown += "; changes of period in the sweeps and the continuation: " + (
        ", ".join(c.text for c in changes) or "none"
    )
    if f.branch is None:
        shown += " (continuation not run)"
    grades = [g for _, g, _ in graded]
    if all(g == "reproduced" for g in grades):
        verdict = REPRODUCED
    elif any(g in ("reproduced", "in kind") for g in grades):
        verdict = SHIFTED
        first = min(c.rpm for _, g, c in graded if g in ("reproduced", "in kind"))
        shown += f"; at {first:.0f} rpm: {_source_of(f, first)}"
    else:
        verdict = NOT
        shown += f"; {_mechanism(f)}" if not changes else "; no change of period of the paper's kinds"
    found = ", ".join(
        f"{e.rpm:.0f}: {g}" + (f" ({c.rpm:.0f})" if c is not None and g != "absent" else "")
        for e, g, c in graded
    )
    return Claim(
        "Period doubling at 5762, 6545 (period-1 -> period-3), 6947, 7068 rpm",
        _zoom_case(f),
        "up/down sweeps (changes of period in each sweep's direction), continuation (multiplier -1); "
        "each event by speed and kind",
        found,
        shown,
        verdict,
    )


def _chaos_claim(f: ZoomFindings) -> Claim:
    rpm = f.zoom["speed"].values
    onsets = [(r, d) for d, motions in f.classes.items() for r in chaos_onsets(rpm, motions)]
    confirmed = [(r, d, ly) for r, d, ly in f.chaos if ly > 0]
    lyap = "; ".join(f"{r:.0f} rpm ({d}): {ly:+.3f}" for r, d, ly in f.chaos) or "no chaotic speed to test"
    at_paper = matched([r for r, _ in onsets], PAPER_CHAOS, SPEED_TOL)
    shown = (
        ", ".join(f"{r:.0f} rpm ({d})" for r, d in onsets) or "no chaotic speed"
    ) + f"; largest Lyapunov exponent per mesh period: {lyap}"
    if at_paper and confirmed:
        verdict = REPRODUCED
    elif onsets and confirmed:
        verdict = SHIFTED
        first = min(r for r, _ in onsets)
        shown += (
            f"; the first is {100 * (first / PAPER_CHAOS[0] - 1):+.1f} % from {PAPER_CHAOS[0]:.0f} rpm: "
            f"{_source_of(f, first)}"
        )
    else:
        verdict = NOT
        shown += "; no positive exponent confirms the irregular speeds" if onsets else f"; {_mechanism(f)}"
    return Claim(
        "Chaos onset near 6033 and 6143 rpm",
        _zoom_case(f),
        "motion class of the Poincaré sequence, confirmed by the Lyapunov exponent",
        ", ".join(f"{r:.0f}" for r, _ in onsets) or "none",
        shown,
        verdict,
    )


ZOOM_CLAIMS = (
    _jump_claim,
    _coexisting_claim,
    _doubling_claim,
    _chaos_claim,
)  # Sect. 3.3, on each of ZOOM_CASES


def claims(s: FullSweeps, findings: dict) -> list[Claim]:
    """Every claim of the paper's Sect. 3, in the report's order, each measured and judged."""
    out = [_light_periodic_claim(s), _resonance_claim(s), _light_chaos_claim(s), _heavy_periodic_claim(s)]
    out += [claim(findings[case]) for case in ZOOM_CASES for claim in ZOOM_CLAIMS]
    return out + [_modification_claim(s)]


def _claims_table(rows: list[Claim]) -> list[str]:
    """The claims as one Markdown table (a '|' inside a cell becomes '/')."""
    lines = [
        "| claim of the paper | case (why) | tool | speed found (rpm) | what this model shows | verdict |",
        "|---|---|---|---|---|---|",
    ]
    for c in rows:
        cells = (c.claim, c.case, c.tool, c.found, c.shown, c.verdict)
        lines.append("| " + " | ".join(str(v).replace("|", "/") for v in cells) + " |")
    return lines
