"""A family's members as one loop (modelgen.emit.family_loops): the planetary sets' right-hand side
planned as member rows, the central members' rows as own terms plus a sum over the planets, and
the rest; a family whose members differ gets no plan (the flat emission); the loop's text unrolled
for the lanes names each member's own values and constants."""

from pathlib import Path

import pytest
import sympy as sp

from modelgen.emit.c_code import dead_zones
from modelgen.emit.family_loops import balanced_sum, plan_family, unrolled
from modelgen.resources import generated_dir
from modelgen.spec import Family

MODELS = Path(__file__).resolve().parents[2] / "modelgen" / "models"


pytestmark = pytest.mark.xdist_group("planetary3-derivation")


@pytest.fixture(scope="module")
def planetary3(planetary3_derived):
    spec, derived = planetary3_derived
    state = derived.state
    plan = plan_family(
        dead_zones(state.rhs),
        tuple(state.state),
        tuple(q.symbol for q in derived.inputs),
        tuple(q.symbol for q in derived.parameters),
        spec.families[0],
    )
    return derived, plan


def test_planetary3_right_hand_side_is_planned_as_a_loop_over_its_planets(planetary3):
    derived, plan = planetary3
    names = [s.name for s in derived.state.state]
    assert plan is not None and plan.family.count == 3
    # every planet coordinate and rate is a loop row; the sun's, ring's and carrier's rates are
    # central rows (own terms + a sum over the planets); their positions' rows are flat
    assert [names[row] for row, _ in plan.member_rows] == [
        "zeta_1",
        "zeta_1_dot",
        "eta_1",
        "eta_1_dot",
        "u_1",
        "u_1_dot",
    ]
    assert [names[c.row] for c in plan.central] == [
        f"{q}_dot" for q in ("x_c", "y_c", "u_c", "x_r", "y_r", "u_r", "x_s", "y_s", "u_s")
    ]
    assert len(plan.flat) == 9 and all(e.free_symbols <= set(derived.state.state) for _, e in plan.flat)
    loop_names = {local.symbol.name for local in plan.locals}
    assert {"zeta_n", "eta_n_dot", "k_sn", "k_rn"} <= loop_names
    # the loop's rows read no member's own name, only the loop's
    member_names = {n for local in plan.locals for n in local.names}
    for _, expr in plan.member_rows:
        assert not {s.name for s in expr.free_symbols} & member_names
    # each member-dependent constant has the three planets' values, psi_1 .. psi_3 renamed
    psi = [sp.Symbol(f"psi_{n}", real=True) for n in (1, 2, 3)]
    for _, values in plan.blocks:
        assert len(values) == 3
        for n, value in enumerate(values):
            assert value.free_symbols & set(psi) == {psi[n]}


def test_a_family_whose_members_differ_gets_no_plan():
    a1, a2, b, k = sp.symbols("a_1 a_2 b k", real=True)
    rates = sp.symbols("a_1_dot a_2_dot b_dot", real=True)
    states = (a1, a2, b, *rates)
    family = Family("pair", 2, coordinates=(("a_1", "a_2"),))
    alike = sp.Matrix([rates[0], rates[1], rates[2], -k * a1, -k * a2, -k * b + a1 + a2])
    plan = plan_family(alike, states, (), (k,), family)
    assert plan is not None and [c.row for c in plan.central] == [5]
    # the second member's force differs: no loop
    differs = sp.Matrix([rates[0], rates[1], rates[2], -k * a1, -2 * k * a2, -k * b + a1 + a2])
    assert plan_family(differs, states, (), (k,), family) is None
    # a term coupling both members is neither's: no loop
    coupled = sp.Matrix([rates[0], rates[1], rates[2], -k * a1, -k * a2, -k * b + a1 * a2])
    assert plan_family(coupled, states, (), (k,), family) is None


def test_the_loop_text_unrolled_names_each_members_values_and_constants():
    code = "c[12 + n]*zeta_n + c[3]*m0 + zeta_n_dot"
    replace = {"zeta_n": "zeta_2", "zeta_n_dot": "zeta_2_dot", "m0": "m0_1"}
    assert unrolled(code, 1, replace) == "c[13]*zeta_2 + c[3]*m0_1 + zeta_2_dot"
    assert balanced_sum(["a", "b", "c", "d"]) == "((a + b) + (c + d))"
    assert balanced_sum(["a", "b", "c"]) == "(a + (b + c))"


def test_the_planetary_sets_rhs_is_a_loop_and_the_one_mesh_models_are_flat():
    for name, count in (("planetary3", 3), ("planetary4", 4), ("planetary5", 5)):
        source = (generated_dir() / name / f"{name}.c").read_text()
        rhs = source.split(f"static void {name}_rhs_c(")[1].split("\n}\n")[0]
        assert f"for (int n = 0; n < {count}; ++n)" in rhs
        # the located steps' forced right-hand side too, each planet's meshes' side weights read
        # at w[start + n]: the sun meshes' w_i first, their o_i after all 2N meshes' w_i
        forced = source.split(f"static void {name}_rhs_forced_c(")[1].split("\n}\n")[0]
        assert f"for (int n = 0; n < {count}; ++n)" in forced
        assert "const double w_sun_n = w[0 + n];" in forced
        assert f"const double o_sun_n = w[{2 * count} + n];" in forced
        # the jacobian stays flat
        jacobian = source.split(f"static void {name}_jacobian_c(")[1].split("\n}\n")[0]
        assert "for (int n" not in jacobian
    for name in ("facegear", "spur", "idler"):
        source = (generated_dir() / name / f"{name}.c").read_text()
        rhs = source.split(f"static void {name}_rhs_c(")[1].split("\n}\n")[0]
        assert "for (int n" not in rhs
