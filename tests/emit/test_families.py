"""A family's members whose equations are one under renaming (modelgen.emit.families): the
planetary sets' planets, in the plain and the forced right-hand side; a member that differs is not
taken for alike."""

from pathlib import Path

import pytest
import sympy as sp

from modelgen.emit.families import alike_rows, mesh_weights
from modelgen.modelfile.loader import load_model_file
from modelgen.spec import Family

MODELS = Path(__file__).resolve().parents[2] / "modelgen" / "models"


pytestmark = pytest.mark.xdist_group("planetary3-derivation")


@pytest.fixture(scope="module")
def planetary3(planetary3_derived):
    return planetary3_derived


def test_the_model_file_names_each_members_coordinates_inputs_and_meshes(planetary3):
    spec, _ = planetary3
    (planet,) = spec.families
    assert (planet.name, planet.count) == ("planet", 3)
    assert planet.coordinates == (
        ("zeta_1", "zeta_2", "zeta_3"),
        ("eta_1", "eta_2", "eta_3"),
        ("u_1", "u_2", "u_3"),
    )
    assert planet.inputs == (("k_s1", "k_s2", "k_s3"), ("k_r1", "k_r2", "k_r3"))
    assert planet.meshes == (("sun_1", "sun_2", "sun_3"), ("ring_1", "ring_2", "ring_3"))
    assert planet.parameters == (("psi_1", "psi_2", "psi_3"),)
    assert load_model_file(MODELS / "spur" / "model.toml").families == ()


def test_every_planets_rows_are_the_first_planets_renamed(planetary3):
    spec, derived = planetary3
    state = derived.state
    (planet,) = spec.families
    plain = alike_rows(state.rhs, state.state, planet)
    assert [a.coordinate for a in plain] == ["zeta_1", "zeta_1_dot", "eta_1", "eta_1_dot", "u_1", "u_1_dot"]
    names = [s.name for s in state.state]
    assert [names[r] for r in plain[1].rows] == ["zeta_1_dot", "zeta_2_dot", "zeta_3_dot"]
    weights = mesh_weights(tuple(m.name for m in spec.meshes), state.weights)
    assert len(alike_rows(state.forced[0], state.state, planet, weights)) == 6
    # without the meshes' weights renamed, the forced rows' rates (which read them) are not alike
    assert len(alike_rows(state.forced[0], state.state, planet)) == 3


def test_a_member_that_differs_is_not_alike():
    a1, a2, b = sp.symbols("a_1 a_2 b", real=True)
    family = Family("pair", 2, coordinates=(("a_1", "a_2"),))
    rhs = sp.Matrix([2 * a1 + b, 2 * a2 + b])
    assert len(alike_rows(rhs, (a1, a2), family)) == 1
    assert alike_rows(sp.Matrix([2 * a1 + b, 3 * a2 + b]), (a1, a2), family) == ()
