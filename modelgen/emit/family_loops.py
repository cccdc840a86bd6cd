"""A family's members as one loop: the right-hand side of a planetary set with its planets evaluated
in a loop over n, their constants (cos(alpha_r + psi_n), ...) as arrays, so that the compiler
vectorises across the members (planetary4: 4 planets, 4 doubles of AVX2).

`plan_family` finds the structure at the sympy level, before the constants are hoisted: the rows
of each repeated coordinate (member n's row is the first member's renamed, `alike_rows`), the rows
of the other coordinates as coefficient * (own terms + the sum over n of member n's terms, each the
first member's renamed), and the rest. Where any of that does not hold, there is no plan and the
function is emitted flat, as before.

The loop (the scalar build) and its unrolled text (the lane build, which vectorises across lanes
instead) are printed from the same text, so that they make the same operations in the same order:
every lane stays equal to the scalar kernel bit for bit. A row's sum over the members is a balanced
tree over n in both.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import sympy as sp

from modelgen.derive import DerivedModel
from modelgen.emit.families import alike_rows, mesh_weights, renaming
from modelgen.spec import Family

# the functions emitted as a loop over a family's members where their equations allow
FAMILY_FUNCTIONS = ("rhs", "rhs_forced")


@dataclass(frozen=True)
class MemberLocal:
    """A member's value read in the loop: `symbol` (zeta_n) is array[start + n]; `names` are the
    members' own names (zeta_1 .. zeta_N)."""

    symbol: sp.Symbol
    array: str  # "X" or "u"
    start: int
    names: tuple[str, ...]


@dataclass(frozen=True)
class Central:
    """A row of another coordinate: coefficient * (own + sum over n of part(n))."""

    row: int
    coefficient: sp.Expr
    own: sp.Expr
    part: sp.Expr  # the members' terms, in the loop's symbols


@dataclass(frozen=True)
class FamilyPlan:
    """A right-hand side's rows as a loop over a family's members (sympy expressions, unhoisted)."""

    family: Family
    locals: tuple[MemberLocal, ...]
    member_rows: tuple[tuple[int, sp.Expr], ...]  # (first member's row, the row in the loop's symbols)
    central: tuple[Central, ...]
    flat: tuple[tuple[int, sp.Expr], ...]
    # each member-dependent parameter expression of the loop: its placeholder and its N values
    blocks: tuple[tuple[sp.Symbol, tuple[sp.Expr, ...]], ...]


def _stem(names: tuple[str, ...]) -> str:
    """zeta_1, zeta_2 .. -> zeta_n; k_s1, k_s2 .. -> k_sn; otherwise the first name + _n."""
    suffixes = [str(i + 1) for i in range(len(names))]
    if all(n.endswith(s) for n, s in zip(names, suffixes)):
        stems = {n[: -len(s)] for n, s in zip(names, suffixes)}
        if len(stems) == 1:
            return f"{stems.pop()}n"
    return f"{names[0]}_n"


def _locals(family: Family, slots: dict[str, list[str]], weights: dict, taken: set[str]):
    """The loop's reads: each repeated coordinate, its rate, each repeated input and each repeated
    mesh's side weights (w_i, o_i), at evenly spaced slots of X, u, w (None if some are not, or a
    loop name is taken)."""
    groups = []
    for group in family.coordinates:
        stem = _stem(tuple(group))
        groups += [(tuple(group), stem), (tuple(f"{g}_dot" for g in group), f"{stem}_dot")]
    groups += [(tuple(g), _stem(tuple(g))) for g in family.inputs]
    for group in family.meshes:
        if all(m in weights for m in group):
            stem = _stem(tuple(group))
            for i, letter in enumerate(("w", "o")):
                groups.append((tuple(weights[m][i].name for m in group), f"{letter}_{stem}"))
    out = []
    for names, stem in groups:
        array = next((a for a, listed in slots.items() if names[0] in listed), None)
        if array is None or not all(n in slots[array] for n in names) or stem in taken:
            return None
        start = slots[array].index(names[0])
        if [slots[array].index(n) for n in names] != list(range(start, start + len(names))):
            return None
        out.append((stem, array, start, names))
    return out


def _member(expr: sp.Expr, members: list[set]) -> int | None:
    """The one member whose symbols `expr` reads; None for none, -1 for several."""
    found = [n for n, symbols in enumerate(members) if expr.free_symbols & symbols]
    return None if not found else found[0] if len(found) == 1 else -1


def _split(expr: sp.Expr, members: list[set], renamings: list[dict]):
    """(coefficient, own, member 0's part) of a row, if it is coefficient * (own + sum of parts)
    with every member's part the first's renamed; None for a row without members; False if not."""
    if _member(expr, members) is None:
        return None
    coefficient = sp.Integer(1)
    if isinstance(expr, sp.Mul):
        inner = [a for a in expr.args if _member(a, members) is not None]
        if len(inner) != 1 or not isinstance(inner[0], sp.Add):
            return False
        coefficient = sp.Mul(*(a for a in expr.args if a is not inner[0]))
        expr = inner[0]
    if not isinstance(expr, sp.Add):
        return False
    own, parts = [], [[] for _ in members]
    for term in expr.args:
        m = _member(term, members)
        if m is None:
            own.append(term)
        elif m < 0:
            return False
        else:
            parts[m].append(term)
    first = sp.Add(*parts[0])
    if any(sp.Add(*parts[n]) != first.xreplace(renamings[n]) for n in range(1, len(members))):
        return False
    return coefficient, sp.Add(*own), first


def _blockify(expr, parameters: set, member_parameters: set, renamings: list[dict], memo: dict, blocks: list):
    """expr with each parameter-only subexpression that reads a member's parameter (psi_1) replaced
    by a placeholder whose N values are the members' (renamed)."""

    def block(e):
        if e not in memo:
            memo[e] = sp.Symbol(f"_block{len(blocks)}", real=True)
            blocks.append((memo[e], tuple(e.xreplace(r) for r in renamings)))
        return memo[e]

    def of_parameters(e) -> bool:
        return isinstance(e, sp.Expr) and bool(e.free_symbols) and e.free_symbols <= parameters

    def walk(e):
        if not isinstance(e, sp.Basic) or e.is_Atom:
            return block(e) if e in member_parameters else e
        if of_parameters(e):
            return block(e) if e.free_symbols & member_parameters else e
        if isinstance(e, (sp.Add, sp.Mul)):
            fixed = [a for a in e.args if of_parameters(a)]
            if any(a.free_symbols & member_parameters for a in fixed):
                rest = [walk(a) for a in e.args if not of_parameters(a)]
                return e.func(block(e.func(*fixed)), *rest)
        return e.func(*(walk(a) for a in e.args))

    return walk(expr)


def plan_family(
    matrix: sp.ImmutableMatrix,
    states: tuple[sp.Symbol, ...],
    inputs: tuple[sp.Symbol, ...],
    parameters: tuple[sp.Symbol, ...],
    family: Family,
    mesh_names: tuple[str, ...] = (),
    weight_symbols: tuple[sp.Symbol, ...] = (),
) -> FamilyPlan | None:
    """The loop over `family`'s members of a right-hand side `matrix` (a column over `states`), or
    None where its rows are not alike under renaming or its members' slots are not evenly spaced.
    `weight_symbols`: the forced right-hand side's side weights (w_1 .. w_M, o_1 .. o_M) of the
    meshes `mesh_names`."""
    weights = mesh_weights(mesh_names, weight_symbols) if weight_symbols else {}
    slots = {
        "X": [s.name for s in states],
        "u": [s.name for s in inputs],
        "w": [s.name for s in weight_symbols],
    }
    everything = matrix.free_symbols | set(states) | set(inputs) | set(parameters) | set(weight_symbols)
    symbols = {s.name: s for s in everything}
    local_names = _locals(family, slots, weights, set(symbols))
    if local_names is None or family.count < 2:
        return None
    renamings = [renaming(family, n, symbols, weights) for n in range(family.count)]
    # a term is a member's by its coordinates, rates, inputs and side weights; a parameter-only
    # coefficient that sums over the members (the carrier's k_p sum_n sin(psi_n)) is the row's own
    dynamic = set(states) | set(inputs) | set(weight_symbols)
    members = [set(r.values()) & dynamic for r in renamings]
    to_loop, member_locals = {}, []
    for stem, array, start, names in local_names:
        symbol = sp.Symbol(stem, real=True)
        if names[0] in symbols:
            to_loop[symbols[names[0]]] = symbol
        member_locals.append(MemberLocal(symbol, array, start, names))
    member_parameters = {symbols[g[0]] for g in family.parameters if g[0] in symbols}
    alike = alike_rows(matrix, states, family, weights)
    in_family = {row for a in alike for row in a.rows}
    memo, blocks = {}, []

    def loop_form(e: sp.Expr) -> sp.Expr:
        e = _blockify(e, set(parameters), member_parameters, renamings, memo, blocks)
        return e.xreplace(to_loop)

    member_rows = []
    for a in alike:
        if list(a.rows) != list(range(a.rows[0], a.rows[0] + family.count)):
            return None
        member_rows.append((a.rows[0], loop_form(matrix[a.rows[0]])))
    central, flat = [], []
    for row in range(matrix.shape[0]):
        if row in in_family:
            continue
        split = _split(matrix[row], members, renamings)
        if split is False:
            return None
        if split is None:
            flat.append((row, matrix[row]))
        else:
            coefficient, own, part = split
            central.append(Central(row, coefficient, own, loop_form(part)))
    if not central and not member_rows:
        return None
    return FamilyPlan(
        family, tuple(member_locals), tuple(member_rows), tuple(central), tuple(flat), tuple(blocks)
    )


def balanced_sum(terms: list[str]) -> str:
    """((t0 + t1) + (t2 + t3)): the members' parts added in a tree over n, the same in both forms."""
    if len(terms) == 1:
        return terms[0]
    half = len(terms) // 2
    return f"({balanced_sum(terms[:half])} + {balanced_sum(terms[half:])})"


def unrolled(code: str, member: int, replacements: dict[str, str]) -> str:
    """The loop's text for member `member`: each loop name (word) replaced by member's own (a
    name ending in [n] by its index), c[K + n] by c[K + member]."""
    code = re.sub(r"\bc\[(\d+) \+ n\]", lambda m: f"c[{int(m.group(1)) + member}]", code)
    if not replacements:
        return code
    pattern = re.compile(
        r"\b(" + "|".join(re.escape(k) for k in sorted(replacements, key=len, reverse=True)) + r")\b"
    )
    return pattern.sub(lambda m: replacements[m.group(1)], code)


def plan_expressions(plan: FamilyPlan) -> list[sp.Expr]:
    """The plan's expressions in one list (for the constants' hoisting): the member rows, each
    central row's coefficient, own terms and part, the flat rows."""
    out = [e for _, e in plan.member_rows]
    for c in plan.central:
        out += [c.coefficient, c.own, c.part]
    return out + [e for _, e in plan.flat]


def with_expressions(plan: FamilyPlan, expressions: list[sp.Expr]) -> FamilyPlan:
    """The plan with its expressions replaced, in `plan_expressions`' order."""
    it = iter(expressions)
    member_rows = tuple((row, next(it)) for row, _ in plan.member_rows)
    central = tuple(Central(c.row, next(it), next(it), next(it)) for c in plan.central)
    flat = tuple((row, next(it)) for row, _ in plan.flat)
    return FamilyPlan(plan.family, plan.locals, member_rows, central, flat, plan.blocks)


def family_plans(
    model: DerivedModel, functions: list[tuple[str, tuple[str, ...], sp.ImmutableMatrix]]
) -> dict[str, FamilyPlan]:
    """Each function (name, arguments, matrix with its dead zones as `c_code.dead_zones` writes
    them) as a loop over the first of the model's families that is one; a function without a plan
    is emitted flat. The forced right-hand side (argument w) renames its meshes' side weights too."""
    states = tuple(model.state.state)
    inputs = tuple(q.symbol for q in model.inputs)
    parameters = tuple(q.symbol for q in model.parameters)
    mesh_names = tuple(m.name for m in model.spec.meshes)
    plans = {}
    for name, arguments, matrix in functions:
        weights = tuple(model.state.weights) if "w" in arguments else ()
        for family in model.spec.families:
            plan = plan_family(matrix, states, inputs, parameters, family, mesh_names, weights)
            if plan:
                plans[name] = plan
                break
    return plans


def lay_out_constants(
    plan: FamilyPlan,
    hoisted: list[sp.Expr],
    constants: list[tuple[sp.Symbol, sp.Expr]],
    laid: dict[tuple, int],
) -> FamilyPlan:
    """The plan with its expressions `hoisted` (in `plan_expressions`' order, the parameter-only
    parts as constants c[k]) and its member-dependent constants appended to `constants`, each
    block's members side by side (c[K + n] is member n's; a block another plan laid out already,
    `laid`, is shared), its placeholders replaced by c[K + n]."""
    plan = with_expressions(plan, hoisted)
    placeholders = {}
    for symbol, values in plan.blocks:
        if values not in laid:
            laid[values] = len(constants)
            constants += [(sp.Symbol(f"c[{laid[values] + n}]", real=True), v) for n, v in enumerate(values)]
        placeholders[symbol] = sp.Symbol(f"c[{laid[values]} + n]", real=True)
    return with_expressions(plan, [e.xreplace(placeholders) for e in plan_expressions(plan)])
