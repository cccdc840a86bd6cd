"""What `modelgen continue` reports, beside the continuation it reads (`modelgen.orbits`): the
tables it writes (each branch's orbits with their section deflections and states; the located
bifurcations with their multipliers), what its figure draws, and the text it prints."""

from __future__ import annotations

import numpy as np

from modelgen.orbits.continuation import section_deflections


def branches_table(model, traced, load: float) -> tuple[str, list[tuple]]:
    """branches.csv, and the branches as the figure draws them.

    Parameters
    ----------
    model : modelgen.runtime.Model
        The drive the orbits belong to.
    traced : Traced
        What `modelgen.orbits.continuation.trace` returned.
    load : float
        The load they were continued at.

    Returns
    -------
    text : str
        One row per orbit: branch, period, point, speed, stability, largest |multiplier|, the
        mesh deflection at each Poincare section (NaN past the branch's period) and the state.
    drawn : list of tuple
        Per branch (speeds, section deflections of shape (points, period), stable, period).
    """
    width = max((b.period for b in traced.branches), default=1)
    rows = [
        ",".join(
            ["branch", "period", "point", "speed", "stable", "max_abs_multiplier"]
            + [f"section{j}_{model.generated.mesh_coordinate}" for j in range(width)]
            + list(model.state_names)
        )
    ]
    drawn = []
    for i, b in enumerate(traced.branches):
        deflection = section_deflections(model, b, load)
        drawn.append((b.speed, deflection, b.stable, b.period))
        for k in range(len(b.speed)):
            sections = list(deflection[k]) + [float("nan")] * (width - b.period)
            head = [str(i), str(b.period), str(k), f"{b.speed[k]:.10g}", str(int(b.stable[k]))]
            rows.append(
                ",".join(
                    head
                    + [f"{abs(b.multipliers[k][0]):.8g}"]
                    + [f"{v:.9e}" for v in sections]
                    + [f"{v:.9e}" for v in b.states[k]]
                )
            )
    return "\n".join(rows) + "\n", drawn


def bifurcations_table(model, events, load: float) -> tuple[str, list[tuple[str, float, float]]]:
    """bifurcations.csv (kind, period, speed, largest |multiplier|, the first four multipliers), and
    the marks the figure draws: (kind, speed, mesh deflection of the event's state)."""
    lines = ["kind,period,speed,max_abs_multiplier,multipliers"]
    marks = []
    u0 = model.inputs_at_phase([0.0])[0]
    p = model.parameter_vector(load)
    for e in events:
        d = float(np.ravel(model.backend("mesh_deflection", e.state, u0, p))[0])
        marks.append((e.kind, e.speed, d))
        mus = " ".join(f"{m.real:.6g}{m.imag:+.6g}j" for m in e.multipliers[:4])
        lines.append(f"{e.kind},{e.period},{e.speed:.10g},{abs(e.multipliers[0]):.8g},{mus}")
    return "\n".join(lines) + "\n", marks


def continuation_text(model, traced, marks: list[tuple[str, float, float]]) -> list[str]:
    """The lines `modelgen continue` prints before naming its files: the branches and orbits, each
    bifurcation at its speed, and each branch's period, speeds, stable orbits and why it stopped."""
    drive = model.drive
    lines = [
        f"{len(traced.branches)} branch(es), {sum(len(b.speed) for b in traced.branches)} orbits; "
        f"{len(traced.bifurcations)} bifurcation(s):"
    ]
    for kind, speed, _ in marks:
        lines.append(f"  {kind:16s} at {drive.speed_setting(speed, '.6g')}")
    for i, b in enumerate(traced.branches):
        lines.append(
            f"  branch {i}: period-{b.period}, {drive.speed_span(b.speed.min(), b.speed.max(), '.6g')}, "
            f"{int(b.stable.sum())} of "
            f"{len(b.speed)} orbits stable; {b.stopped}"
        )
    return lines
