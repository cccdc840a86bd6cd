"""A family plan printed as C (`modelgen.emit.family_loops`): the scalar build's body with its
loop over the members, and the lane build's flat body, the same text unrolled member by member.

Both are the template's function bodies (`templates/model.c.j2`: `family_body` and `lane_body`).
The printer is the caller's (`modelgen.emit.c_code.ModelCPrinter`), so this module prints nothing
of its own and both forms come from one text.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import sympy as sp

from modelgen.emit.family_loops import FamilyPlan, balanced_sum, unrolled
from modelgen.texts import c_comment


@dataclass(frozen=True)
class PrintedPlan:
    """The plan's texts: the loop's subexpressions, member rows and parts (in the loop's names),
    the rows outside it, and each central row's coefficient and own terms."""

    loop_cse: tuple[dict, ...]
    member_rows: tuple[dict, ...]
    parts: tuple[dict, ...]
    flat_cse: tuple[dict, ...]
    central: tuple[tuple[int, str, str], ...]  # (row, coefficient or "", own or "")
    flat: tuple[tuple[int, str], ...]


def print_plan(plan: FamilyPlan, printer) -> PrintedPlan:
    """CSE the loop's expressions and the others apart, and print both."""
    loop_exprs = [e for _, e in plan.member_rows] + [c.part for c in plan.central]
    loop_repl, loop_reduced = sp.cse(loop_exprs, symbols=sp.numbered_symbols("mcse"), order="canonical")
    flat_exprs = [e for c in plan.central for e in (c.coefficient, c.own)] + [e for _, e in plan.flat]
    flat_repl, flat_reduced = sp.cse(flat_exprs, symbols=sp.numbered_symbols("cse"), order="canonical")
    inner = printer.for_subexpressions(s for s, _ in loop_repl)
    outer = printer.for_subexpressions(s for s, _ in flat_repl)
    rows = len(plan.member_rows)
    central = []
    for j, c in enumerate(plan.central):
        coefficient, own = flat_reduced[2 * j], flat_reduced[2 * j + 1]
        central.append(
            (
                c.row,
                "" if coefficient == 1 else outer.parenthesize(coefficient, 50),
                "" if own == 0 else outer.doprint(own),
            )
        )
    return PrintedPlan(
        loop_cse=tuple({"name": s.name, "code": inner.doprint(e)} for s, e in loop_repl),
        member_rows=tuple(
            {"start": row, "code": inner.doprint(e)}
            for (row, _), e in zip(plan.member_rows, loop_reduced[:rows])
        ),
        parts=tuple(
            {"name": f"msum{j}", "code": inner.doprint(e)} for j, e in enumerate(loop_reduced[rows:])
        ),
        flat_cse=tuple({"name": s.name, "code": outer.doprint(e)} for s, e in flat_repl),
        central=tuple(central),
        flat=tuple(
            (row, outer.doprint(e)) for (row, _), e in zip(plan.flat, flat_reduced[2 * len(plan.central) :])
        ),
    )


def _entry(index: int, code: str) -> dict:
    return {"index": index, "code": code, "row": index, "col": 0, "comment": ""}


def outer_entries(printed: PrintedPlan, member_parts) -> list[dict]:
    """The rows outside the loop: each central row with its parts' sum (`member_parts(name)`: the
    members' texts of part `name`), and the flat rows; in row order."""
    out = []
    for j, (row, coefficient, own) in enumerate(printed.central):
        total = balanced_sum(member_parts(f"msum{j}"))
        inner = f"{own} + {total}" if own else total
        out.append(_entry(row, f"{coefficient}*({inner})" if coefficient else inner))
    out += [_entry(row, code) for row, code in printed.flat]
    return sorted(out, key=lambda e: e["index"])


def _words(texts) -> set[str]:
    return set(re.findall(r"\b\w+\b", " ".join(texts)))


def _unpack(names: dict[str, tuple[str, int, str]], used: set[str], arguments) -> list[dict]:
    return [
        {"name": n, "array": arr, "index": idx, "comment": comment}
        for n, (arr, idx, comment) in names.items()
        if n in used and arr in arguments
    ]


def scalar_body(plan: FamilyPlan, printed: PrintedPlan, names, common: dict) -> dict:
    """The scalar build's body: the rows outside the loop, and `loop` (the template's family_body)."""
    count = plan.family.count
    entries = outer_entries(printed, lambda part: [f"{part}[{k}]" for k in range(count)])
    inside = [*printed.loop_cse, *printed.parts, *printed.member_rows]
    used = _words([c["code"] for c in printed.flat_cse] + [e["code"] for e in entries + inside])
    unpack = _unpack(names, used, common["arguments"])
    loop_locals = [
        {
            "name": v.symbol.name,
            "array": v.array,
            "start": v.start,
            "comment": c_comment(f"{v.names[0]} .. {v.names[-1]}"),
        }
        for v in plan.locals
        if v.symbol.name in used
    ]
    read = {u["array"] for u in unpack} | {v["array"] for v in loop_locals} | {"c"}
    return dict(
        common,
        unused=[a for a in common["arguments"] if a not in read],
        unpack=unpack,
        cse=list(printed.flat_cse),
        entries=entries,
        loop={
            "family": c_comment(plan.family.name),
            "count": count,
            "locals": loop_locals,
            "cse": list(printed.loop_cse),
            "rows": list(printed.member_rows),
            "parts": list(printed.parts),
        },
    )


def lane_body(plan: FamilyPlan, printed: PrintedPlan, names, common: dict) -> dict:
    """The lane build's flat body: member k's copy of the loop's text with its names member k's own
    (its subexpressions and parts suffixed _k), then the rows outside the loop."""
    count = plan.family.count
    cse, rows = list(printed.flat_cse), []
    named = [*printed.loop_cse, *printed.parts]
    for k in range(count):
        replace = {v.symbol.name: v.names[k] for v in plan.locals}
        replace |= {c["name"]: f"{c['name']}_{k}" for c in named}
        cse += [{"name": f"{c['name']}_{k}", "code": unrolled(c["code"], k, replace)} for c in named]
        rows += [_entry(r["start"] + k, unrolled(r["code"], k, replace)) for r in printed.member_rows]
    entries = outer_entries(printed, lambda part: [f"{part}_{k}" for k in range(count)])
    entries = sorted(rows + entries, key=lambda e: e["index"])
    unpack = _unpack(
        names, _words([c["code"] for c in cse] + [e["code"] for e in entries]), common["arguments"]
    )
    read = (
        {u["array"] for u in unpack}
        | {"c"}
        | ({"w"} if any("w[" in e["code"] for e in cse + entries) else set())
    )
    return dict(
        common,
        unused=[a for a in common["arguments"] if a not in read],
        unpack=unpack,
        cse=cse,
        entries=entries,
    )


def family_bodies(plan: FamilyPlan, names, printer, common: dict, size: int) -> tuple[dict, dict]:
    """The scalar and the lane body of a function of `size` rows planned as a family loop; `common`
    names it (name, doc, arguments, output)."""
    printed = print_plan(plan, printer)
    common = dict(common, size=size, rows=size, cols=1, dense=True)
    return scalar_body(plan, printed, names, common), lane_body(plan, printed, names, common)
