"""Where a family's members share their equations: the groundwork for emitting them as loops.

A planetary set's planets are written once in its model file ([families.planet]); after the
derivation, planet n's rows of the state equation are planet 1's with every name of planet 1
(zeta_1, eta_1, u_1 and their rates, psi_1, k_s1, k_r1) replaced by planet n's. Where that holds
for every member, the generated code may evaluate the members in a loop over n, with the
member-dependent constants (cos(alpha_r + psi_n), ...) as arrays: measured 1.6-3.6x faster per
right-hand side for planetary4 (`benchmarks/family_rhs`). This module only finds such rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from modelgen.spec import Family


@dataclass(frozen=True)
class AlikeRows:
    """One repeated coordinate (or its rate) of a family: the state rows of its members, in order,
    each the first member's renamed."""

    coordinate: str  # the first member's state name (zeta_1, zeta_1_dot)
    rows: tuple[int, ...]


def renaming(
    family: Family, member: int, symbols: dict[str, sp.Symbol], weights: dict[str, tuple[sp.Symbol, ...]]
) -> dict[sp.Symbol, sp.Symbol]:
    """The first member's symbols -> member `member`'s (0-based), for every name of the family that
    occurs among `symbols` (by name): coordinates and their rates, parameters, inputs, and the side
    weights of its meshes (`weights`: a mesh's name -> its weight symbols, as the forced right-hand
    side reads them)."""
    pairs = []
    for group in (*family.coordinates, *family.parameters, *family.inputs):
        first, other = group[0], group[member]
        pairs.append((first, other))
        if group in family.coordinates:
            pairs.append((f"{first}_dot", f"{other}_dot"))
    out = {symbols[a]: symbols[b] for a, b in pairs if a in symbols and b in symbols}
    for group in family.meshes:
        if group[0] in weights and group[member] in weights:
            out.update(zip(weights[group[0]], weights[group[member]]))
    return out


def alike_rows(
    rhs: sp.Matrix,
    states: tuple[sp.Symbol, ...],
    family: Family,
    weights: dict[str, tuple[sp.Symbol, ...]] | None = None,
) -> tuple[AlikeRows, ...]:
    """The family's repeated coordinates whose rows of `rhs` are, for every member, the first
    member's row renamed (structurally equal: no simplification is tried). `weights`: each mesh's
    side weights, for the forced right-hand side (`mesh_weights`)."""
    symbols = {s.name: s for s in rhs.free_symbols | set(states)}
    names = [s.name for s in states]
    renamings = [renaming(family, m, symbols, weights or {}) for m in range(family.count)]
    found = []
    for group in family.coordinates:
        for suffix in ("", "_dot"):
            members = [f"{n}{suffix}" for n in group]
            if not all(m in names for m in members):
                continue
            rows = tuple(names.index(m) for m in members)
            first = rhs[rows[0]]
            if all(first.xreplace(renamings[m]) == rhs[rows[m]] for m in range(1, family.count)):
                found.append(AlikeRows(members[0], rows))
    return tuple(found)


def mesh_weights(
    mesh_names: tuple[str, ...], weights: tuple[sp.Symbol, ...]
) -> dict[str, tuple[sp.Symbol, ...]]:
    """Each mesh's side weights (w_i, o_i) of the forced right-hand side, whose weights are
    (w_1 .. w_M, o_1 .. o_M) in the meshes' order."""
    count = len(mesh_names)
    return {name: (weights[i], weights[count + i]) for i, name in enumerate(mesh_names)}
