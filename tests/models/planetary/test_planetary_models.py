"""The shipped planetary models (planetary3/4/5, from their model files) against Lin & Parker's
published natural frequencies, the independent numpy reference (lin_parker.py) and Parker's
planet-phasing rule, through the generated code (its linear matrices, mesh rows and input series)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import modelgen
from modelgen.analysis.resonance import modes

from tests.models.planetary import lin_parker as lp
from tests.models.planetary.phasing import excited_kinds

PLANETS = (3, 4, 5)


@pytest.fixture(scope="module", params=PLANETS)
def planetary(request):
    # the linear checks read the CasADi functions (the same expressions as the C: tests/emit checks
    # them equal), so that no planetary library is compiled for them
    return request.param, modelgen.load_model(model=f"planetary{request.param}", backend="casadi")


def _matrices(model):
    """The model's linear M, K in the reference's coordinate order, and its coordinate names."""
    M, K, _ = model.linear_matrices()
    names = list(model.state_names[: M.shape[0]])
    order = lp.coordinate_names((len(names) - 9) // 3)
    return lp.in_order(M, names, order), lp.in_order(K, names, order), names


def _published(frequencies: dict, n_planets: int) -> list[float]:
    """Lin & Parker's frequencies with their multiplicities, ascending (0 Hz included)."""
    out = list(frequencies["rotational"]) + 2 * list(frequencies["translational"])
    out += (n_planets - 3) * list(frequencies["planet"]) if n_planets >= 4 else []
    return sorted(out)


def test_the_natural_frequencies_are_lin_and_parkers(planetary):
    n_planets, model = planetary
    published = _published(lp.reference()[1][f"N{n_planets}"], n_planets)
    found = model.natural_frequencies()
    assert len(found) == len(published) == 3 * (n_planets + 3)
    assert found[0] == 0.0 and published[0] == 0.0  # the free rotation: kt_s = kt_c = 0
    error = np.abs(found[1:] - published[1:]) / np.array(published[1:])
    assert error.max() < 1e-3, f"largest relative error {error.max():.2e}"


def test_the_matrices_equal_the_independent_reference(planetary):
    n_planets, model = planetary
    M, K, _ = _matrices(model)
    M_ref, K_ref, _ = lp.matrices(lp.reference()[0], lp.equally_spaced(n_planets))
    np.testing.assert_allclose(M, M_ref, rtol=1e-12, atol=0)
    np.testing.assert_allclose(K, K_ref, rtol=1e-10, atol=1e-10 * np.abs(K_ref).max())


def test_equally_spaced_planets_give_lin_and_parkers_multiplicities(planetary):
    n_planets, model = planetary
    M, K, _ = _matrices(model)
    groups = lp.classify(M, K, lp.equally_spaced(n_planets))
    assert not groups["mixed"]
    assert all(count == 1 for _, count in groups["rotational"])
    assert all(count == 2 for _, count in groups["translational"])
    expected_planet = n_planets - 3 if n_planets >= 4 else 0
    assert all(count == expected_planet for _, count in groups["planet"])
    assert len(groups["rotational"]) == 6 and len(groups["translational"]) == 6
    assert len(groups["planet"]) == (3 if n_planets >= 4 else 0)


def test_unequal_spacing_splits_the_pairs_and_keeps_the_planet_modes():
    """Planets at 0, 80, 200, 290 degrees: no symmetry left, every mode single (rotation and
    translation mix), but the planet modes survive at their frequencies (N = 4 >= 4)."""
    psi = np.radians([0.0, 80.0, 200.0, 290.0])
    model = modelgen.load_model(
        model="planetary4", overrides={f"psi_{n + 1}": float(a) for n, a in enumerate(psi)}
    )
    M, K, _ = _matrices(model)
    np.testing.assert_allclose(
        K, lp.matrices(lp.reference()[0], psi)[1], rtol=1e-10, atol=1e-10 * np.abs(K).max()
    )
    groups = lp.classify(M, K, psi)
    assert all(count == 1 for kind in groups for _, count in groups[kind])
    equal = lp.classify(
        *_matrices(modelgen.load_model(model="planetary4", backend="casadi"))[:2], lp.equally_spaced(4)
    )
    assert [f for f, _ in groups["planet"]] == pytest.approx([f for f, _ in equal["planet"]], rel=1e-9)
    assert groups["mixed"], "unequal spacing couples rotation and translation"


def test_each_mesh_shares_the_strain_energy(planetary):
    """Per-mesh strain shares: non-negative, summing to the mesh total, the same for every sun mesh
    of a rotational mode (all planets alike); the free rotation strains nothing (nan)."""
    n_planets, model = planetary
    found = modes(model)
    names = [m.name for m in model.generated.meshes]
    assert names == [f"sun_{n}" for n in range(1, n_planets + 1)] + [
        f"ring_{n}" for n in range(1, n_planets + 1)
    ]
    assert math.isnan(found[0].mesh_participation) and found[0].frequency == 0.0
    for mode in found[1:]:
        shares = np.array(mode.mesh_shares)
        assert np.all(shares >= -1e-12) and shares.sum() == pytest.approx(mode.mesh_participation, rel=1e-12)
        assert 0.0 < mode.mesh_participation < 1.0
    M, K, _ = _matrices(model)
    rotational = [m for m in found[1:] if lp.mode_kind(_reordered(model, m.shape), n_planets) == "rotational"]
    assert len(rotational) == 5
    for mode in rotational:
        sun = np.array(mode.mesh_shares[:n_planets])
        assert np.ptp(sun) <= 1e-9 * max(sun.max(), 1e-300)


def _reordered(model, shape: np.ndarray) -> np.ndarray:
    names = list(model.state_names[: len(shape)])
    order = lp.coordinate_names((len(names) - 9) // 3)
    return shape[[names.index(n) for n in order]]


def _harmonic_response(model, harmonic: int, frequency: float) -> tuple[np.ndarray, list[str]]:
    """The linear steady-state response to harmonic l of the meshes' stiffness variation, each mesh
    its own phased series (the model's input series), about the static deflections under the load:
    (K - w^2 M + i w C) X = -sum_i Gamma_i^T k_i,l delta_i (complex amplitudes)."""
    u = model.mean_input_vector()
    p = model.parameter_vector(50.0)
    M, K, C = model.linear_matrices(u)
    n = M.shape[0]
    rest = np.ravel(model.backend("rhs", np.zeros(2 * n), u, p))[n:]
    static = np.linalg.lstsq(K, M @ rest, rcond=None)[0]  # K is singular along the free rotation
    G, _ = model.mesh_deflection_rows(u, p)
    gamma = G[:, :n]
    series = dict(zip(model.generated.inputs, model.input_series()))
    force = np.zeros(n, dtype=complex)
    for mesh, row in zip(model.generated.meshes, gamma):
        s = series[mesh.stiffness]
        coefficient = (s.cos[harmonic - 1] - 1j * s.sin[harmonic - 1]) / 2  # of exp(i l theta)
        force -= row * coefficient * (row @ static)
    omega = 2 * math.pi * frequency
    return np.linalg.solve(K - omega**2 * M + 1j * omega * C, force), list(model.state_names[:n])


@pytest.mark.parametrize("harmonic", range(1, 11))
def test_planet_phasing_suppresses_what_parkers_rule_says(planetary, harmonic):
    """Parker (J. Sound Vib. 236, 2000): with equally spaced planets the l-th mesh harmonic moves the
    central members' rotations only if l Z_s / N is an integer, their translations only if
    (l Z_s +- 1) / N is, and neither otherwise (planet modes only)."""
    n_planets, model = planetary
    z_sun = int(model.params.values["Z_s"])
    response, names = _harmonic_response(model, harmonic, 1234.5)
    scale = np.abs(response).max()
    rotation = max(abs(response[names.index(f"u_{b}")]) for b in "crs")
    translation = max(abs(response[names.index(f"{a}_{b}")]) for a in "xy" for b in "crs")
    kinds = excited_kinds(harmonic, z_sun, n_planets)
    assert (rotation > 1e-3 * scale) == ("rotational" in kinds), (rotation / scale, kinds)
    assert (translation > 1e-3 * scale) == ("translational" in kinds), (translation / scale, kinds)
    if "rotational" not in kinds:
        assert rotation <= 1e-10 * scale
    if "translational" not in kinds:
        assert translation <= 1e-10 * scale


def test_campbell_weights_follow_the_phasing_rule():
    """A direct crossing of mesh order n with a mode the rule says n cannot excite weighs 0 (the
    meshes' phased forces cancel on it); with one it can, more than 0."""
    from modelgen.analysis.resonance import campbell_crossings

    model = modelgen.load_model(model="planetary4", backend="casadi")
    found = modes(model)
    kinds = {m.number: lp.mode_kind(_reordered(model, m.shape), 4) for m in found[1:]}
    crossings = [
        c for c in campbell_crossings(model, (2000.0, 26000.0), found=found, orders=4) if c.kind == "direct"
    ]
    assert crossings
    for c in crossings:
        allowed = excited_kinds(c.order, 26, 4)
        if kinds[c.modes[0]] in allowed:
            assert c.weight > 1e-6, c
        else:
            assert c.weight <= 1e-9, c


def test_the_three_model_files_differ_only_in_their_count_and_name():
    """planetary3/4/5 are one model file with three planet counts: any other difference is drift."""
    from modelgen.regenerate import MODELS_DIR

    own = (
        "# A planetary gear set with ",
        "name = ",
        "title = ",
        "count = ",
        "note = ",
        "natural_frequencies_hz = ",
    )
    texts = {n: (MODELS_DIR / f"planetary{n}" / "model.toml").read_text().splitlines() for n in PLANETS}
    for n in PLANETS:
        assert [line for line in texts[n] if not line.startswith(own)] == [
            line for line in texts[PLANETS[0]] if not line.startswith(own)
        ], n
        assert f'name = "planetary{n}"' in texts[n] and f"count = {n}" in texts[n]
