"""What `modelgen campbell` reports, beside the analyses it reads (resonance, dynamic_factor,
sources): the tables it writes (crossings, dynamic factor) and the text it prints (the crossings
with weight, the speeds its parameter set marks with the resonance the response meets there, where
the unloading ratio reaches separation and back-side contact)."""

from __future__ import annotations

from collections.abc import Sequence

from modelgen.analysis.dynamic_factor import ALL, DynamicFactorMap
from modelgen.analysis.resonance import Crossing, Mode
from modelgen.analysis.sources import response_sources
from modelgen.units import length_scale, quantity

WEIGHTLESS = 1e-12  # a crossing of no larger weight is listed in the table only


def _unit_tag(unit: str) -> str:
    return unit.replace(" ", "")


def crossings_table(crossings: Sequence[Crossing], speed_unit: str) -> str:
    """crossings.csv: speed, mesh order, kind, modes, frequency and weight of each crossing."""
    lines = [f"speed_{_unit_tag(speed_unit)},order,kind,modes,frequency,weight"]
    lines += [
        f"{c.speed:.8g},{c.order},{c.kind},{' '.join(map(str, c.modes))},{c.frequency:.8g},{c.weight:.6g}"
        for c in crossings
    ]
    return "\n".join(lines) + "\n"


def dynamic_factor_table(df: DynamicFactorMap, speed_unit: str) -> str:
    """dynamic-factor.csv: per speed and source the unloading ratio DF, the spectral radius and the
    rating factor (max dynamic / static mesh force, ISO 6336-1 K_v); with several meshes a row per
    speed and source, a DF and a rating column per mesh."""
    if len(df.meshes) > 1:
        head = ",".join([*(f"DF_{m}" for m in df.meshes), *(f"rating_{m}" for m in df.meshes)])
        rows = [
            f"{s:.8g},{source},{df.radius[k, j]:.8g},"
            + ",".join(f"{v:.6g}" for v in (*df.mesh_factor[:, k, j], *df.mesh_rating[:, k, j]))
            for j, s in enumerate(df.speeds)
            for k, source in enumerate(df.sources)
        ]
        return f"speed_{_unit_tag(speed_unit)},source,radius,{head}\n" + "\n".join(rows) + "\n"
    head = ",".join(f"DF_{s},radius_{s},rating_{s}" for s in df.sources)
    rows = [
        f"{s:.8g},"
        + ",".join(
            f"{df.factor[k, j]:.6g},{df.radius[k, j]:.8g},{df.rating[k, j]:.6g}"
            for k in range(len(df.sources))
        )
        for j, s in enumerate(df.speeds)
    ]
    return f"speed_{_unit_tag(speed_unit)},{head}\n" + "\n".join(rows) + "\n"


def _crossing_lines(crossings: Sequence[Crossing]) -> list[str]:
    lines = [f"{'speed':>10}  {'order':>5}  {'kind':<11}  {'modes':<6}  {'frequency':>10}  {'weight':>9}"]
    for c in crossings:
        if c.weight <= WEIGHTLESS:
            continue
        lines.append(
            f"{c.speed:10.5g}  {c.order:5d}  {c.kind:<11}  {' '.join(map(str, c.modes)):<6}  {c.frequency:10.5g}  {c.weight:9.3g}"
        )
    weightless = [c for c in crossings if c.weight <= WEIGHTLESS]
    if weightless:
        lines.append(
            f"(and {len(weightless)} crossings of weight 0, in crossings.csv: modes without mesh strain, or no parametric input)"
        )
    return lines


def _source_hint(source, mesh_unit: str, speed_unit: str) -> str:
    """The resonance the in-contact response meets at a marked speed: its largest harmonics and the
    order that meets a mode (from the response, not from the nearest crossing)."""
    ranked = source.ranked()[:3]
    scale = length_scale(mesh_unit, [a for _, a in ranked])
    top = ", ".join(f"order {n} {quantity(a, mesh_unit, '.3g', scale=scale)}" for n, a in ranked)
    return f"; largest harmonics of the response in contact: {top}; " + (
        "none within 10 % of a mode"
        if source.order is None
        else f"order {source.order} "
        f"({quantity(source.amplitudes[source.order - 1], mesh_unit, '.3g', scale=scale)}) "
        f"meets mode {source.mode} "
        f"({source.order} f_m = f{source.mode} at {source.crossing_speed:.0f} {speed_unit})"
    )


def _marked_lines(model, found: Sequence[Mode], load: float | None, with_sources: bool) -> list[str]:
    if not model.marked_speeds:
        return []
    unit = model.drive.speed_unit
    lines = [
        "the speeds its source names (marked), with the resonance the in-contact response there meets"
        if with_sources
        else "the speeds its source names (marked):"
    ]
    sources = (
        response_sources(model, [m.speed for m in model.marked_speeds], float(load), found=found)
        if with_sources
        else [None] * len(model.marked_speeds)
    )
    for mark, source in zip(model.marked_speeds, sources):
        hint = "" if source is None else _source_hint(source, model.generated.mesh_unit, unit)
        lines.append(f"  {mark.speed:6.0f} {unit} {mark.where}: {mark.what}{hint}")
    return lines


def _reaching_lines(df: DynamicFactorMap, speed_unit: str) -> list[str]:
    """Where DF reaches separation and back-side contact: by source; with several meshes by mesh
    (all inputs), then by source on any mesh."""
    if len(df.meshes) > 1:
        return _mesh_reaching_lines(df, speed_unit)
    lines = []
    for level, what in ((df.separation_level, "teeth separate"), (df.backside_level, "back-side contact")):
        for source in df.sources:
            lines.append(
                _reaching_line(
                    f"of {_source_text(source)}", level, what, df.reaching(level, source), speed_unit
                )
            )
    return lines


def _mesh_reaching_lines(df: DynamicFactorMap, speed_unit: str) -> list[str]:
    lines = []
    for what in ("teeth separate", "back-side contact"):
        for mesh in df.meshes:
            one = df.of_mesh(mesh)
            level = one.separation_level if what == "teeth separate" else one.backside_level
            lines.append(
                _reaching_line(f"of all inputs on {mesh}", level, what, one.reaching(level, ALL), speed_unit)
            )
    for source in df.sources:
        if source == ALL:
            continue
        reached = sorted({float(s) for mesh in df.meshes for s in df.of_mesh(mesh).reaching(1.0, source)})
        lines.append(
            _reaching_line(f"of {source} alone on any mesh", 1.0, "teeth separate", reached, speed_unit)
        )
    return lines


def _source_text(source: str) -> str:
    return "all inputs" if source == ALL else source


def _reaching_line(whose: str, level: float, what: str, speeds, speed_unit: str) -> str:
    return f"unloading ratio DF {whose} reaches {level:.3g} ({what}) at: " + (
        ", ".join(f"{s:.5g}" for s in speeds) + f" {speed_unit}" if len(speeds) else "no speed in the range"
    )


def campbell_text(
    model,
    found: Sequence[Mode],
    crossings: Sequence[Crossing],
    speed_range: tuple[float, float],
    df: DynamicFactorMap | None,
    load: float | None,
) -> list[str]:
    """The lines `modelgen campbell` prints before naming its files.

    Parameters
    ----------
    model : modelgen.runtime.Model
        The drive (its name, case, speed unit and marked speeds).
    found : sequence of Mode
        Its modes (`modelgen.analysis.resonance.modes`).
    crossings : sequence of Crossing
        The Campbell crossings in the range.
    speed_range : tuple of float, shape (2,)
        The diagram's speeds, low and high.
    df : DynamicFactorMap or None
        The dynamic-factor map at `load`, if one was computed.
    load : float or None
        Its load (the marked speeds' responses are computed at it).
    """
    drive = model.drive
    unit = drive.speed_unit
    orders = max((c.order for c in crossings), default=1)
    case = "" if model.case is None else f", case {model.case}"
    lines = [
        f"Campbell diagram of {model.name}{case}, {drive.speed_span(*speed_range)}: {len(crossings)} crossings "
        f"(mesh orders 1..{orders})"
    ]
    lines += _crossing_lines(crossings)
    lines += _marked_lines(model, found, load, df is not None)
    if df is not None:
        lines += _reaching_lines(df, unit)
    return lines
