"""The Model against independent evaluations: the unreduced 6DOF system written from the paper's
equations in numpy, the paper's Table 3, and the inputs of each case."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import modelgen
from modelgen.errors import ParameterError
from tests.conftest import long_checks


def full_system(model, torque):
    """Eqs 4, 9-16 and 47 written out by hand for q = [th_p, x_p, y_p, th_g, z_g, y_g]."""
    v = model.params
    a = math.radians(v["pressure_angle_deg"])
    c, s = math.cos(a), math.sin(a)
    M = np.diag([v["J_p"], v["m_p"], v["m_p"], v["J_g"], v["m_g"], v["m_g"]])
    K = np.diag([0.0, v["k_px"], v["k_py"], 0.0, v["k_gz"], v["k_gy"]])
    C = v["rayleigh_alpha"] * M + v["rayleigh_beta"] * K
    B = v["half_backlash"]

    def gamma(r_m):
        return np.array([v["R_p"] * c, c, s, -r_m * c, -s, -c])

    def f(delta):
        return delta - B if delta > B else delta + B if delta < -B else 0.0

    def rhs(t, Y, rpm):
        q, qd = Y[:6], Y[6:]
        G = gamma(float(model.input("r_m", t, rpm)))
        eta = float(model.input("eta", t, rpm))
        F = eta * np.array([torque, 0, 0, -torque * v["r_m"] / v["R_p"], 0, 0])
        mesh = float(model.input("k_m", t, rpm)) * f(G @ q) + v["c_m"] * (G @ qd)
        return np.concatenate([qd, np.linalg.solve(M, F - K @ q - G * mesh - C @ qd)])

    return M, K, gamma, rhs


def test_natural_frequencies_within_1_percent_of_table_3(reference_model):
    freqs = reference_model.natural_frequencies()
    table3 = np.array(reference_model.params.expected["natural_frequencies_hz"])
    assert np.all(np.abs(freqs / table3 - 1) < 0.01)
    assert np.all(np.abs(freqs / table3 - 1) < 0.002)  # the reconstruction's stated accuracy


def _random_overrides(rng):
    return {
        "m_p": rng.uniform(0.05, 5),
        "m_g": rng.uniform(0.05, 5),
        "J_p": 10 ** rng.uniform(-5, -2),
        "J_g": 10 ** rng.uniform(-4, -1),
        "R_p": rng.uniform(0.01, 0.1),
        "r_m": rng.uniform(0.03, 0.2),
        "k_0": 10 ** rng.uniform(7, 9.5),
        "k_px": 10 ** rng.uniform(6, 10),
        "k_py": 10 ** rng.uniform(6, 10),
        "k_gz": 10 ** rng.uniform(6, 10),
        "k_gy": 10 ** rng.uniform(6, 10),
        "pressure_angle_deg": rng.uniform(10, 35),
        "contact_ratio": 1.5,
    }


def test_reduced_eigenvalues_equal_nonzero_eigenvalues_of_the_full_6dof_system():
    rng = np.random.default_rng(2026)
    for _ in range(25 if not long_checks() else 500):
        model = modelgen.load_model(overrides=_random_overrides(rng), backend="c")
        M, K, gamma, _ = full_system(model, 0.0)
        G = gamma(model.params["r_m"])
        full = np.linalg.eigvals(np.linalg.solve(M, K + model.params["k_0"] * np.outer(G, G))).real
        full = np.sort(full)
        assert abs(full[0]) < 1e-9 * full[-1]  # the rigid-body rotation
        Mr, Kr, _ = model.linear_matrices()
        reduced = np.sort(np.linalg.eigvals(np.linalg.solve(Mr, Kr)).real)
        assert reduced == pytest.approx(full[1:], rel=1e-9)


@pytest.mark.parametrize(
    ("label", "overrides", "torque", "rpm"),
    [
        ("linear", {"half_backlash": 0.0}, 600.0, 3000.0),
        # light load near 3000 rpm is irregular: two integrators part there in the long run, so 1500 rpm
        ("backlash, light load", {}, 10.0, 1500.0),
        ("backlash, heavy load", {"half_backlash": 20e-6}, 600.0, 3000.0),
    ],
)
def test_full_6dof_integration_gives_the_reduced_delta(label, overrides, torque, rpm):
    """Case 'unmodified' (time-varying k_m, constant arm), Rayleigh damping and eq 47 excitation."""
    model = modelgen.load_model(case="unmodified", overrides=overrides, backend="c")
    _, _, gamma, rhs_full = full_system(model, torque)
    periods = 4 if not long_checks() else 60
    t_end = periods / model.mesh_frequency(rpm)
    t_eval = np.linspace(0, t_end, 400)
    opts = dict(method="DOP853", rtol=1e-11, t_eval=t_eval)
    full = solve_ivp(
        rhs_full, (0, t_end), np.zeros(12), args=(rpm,), atol=np.r_[[1e-16] * 6, [1e-12] * 6], **opts
    )
    reduced = solve_ivp(
        lambda t, X: model.rhs(t, X, rpm, torque),
        (0, t_end),
        np.zeros(10),
        atol=np.r_[[1e-16] * 5, [1e-12] * 5],
        **opts,
    )
    assert full.success and reduced.success
    G = gamma(model.params["r_m"])
    delta_full = full.y[:6].T @ G
    delta_reduced = reduced.y[4]
    scale = np.max(np.abs(delta_reduced))
    assert scale > 1e-7  # the mesh really moved
    assert np.max(np.abs(delta_full - delta_reduced)) < 1e-6 * scale, label
    # the support coordinates agree too
    assert np.max(np.abs(full.y[[1, 2, 4, 5]] - reduced.y[:4])) < 1e-6 * np.max(np.abs(reduced.y[:4]))
    if label.startswith("backlash, light"):
        B = model.params["half_backlash"]
        assert np.min(delta_reduced) < B < np.max(delta_reduced)  # it crossed the dead zone


def test_inputs_of_each_case(reference_model):
    t = np.linspace(0, 2 / reference_model.mesh_frequency(3000), 50)
    k0, r0 = reference_model.params["k_0"], reference_model.params["r_m"]
    for case, stiffness_varies, arm_varies in (
        (1, False, False),
        (2, False, True),
        (3, True, True),
        ("unmodified", True, False),
    ):
        model = modelgen.load_model(case=case, backend="c")
        k = model.input("k_m", t, 3000)
        assert (np.ptp(k) > 0.1 * k0) == stiffness_varies
        arm = model.input("r_m", t, 3000)
        assert (np.ptp(arm) > 0.05 * r0) == arm_varies  # the TCA arm of the modified drive (cases 2, 3)
        assert np.mean(arm) == pytest.approx(r0, rel=0.01)
    model = modelgen.load_model(
        case=2,
        overrides={"arm_harmonic_amplitudes": [1e-3, 0, 0, 0, 0], "arm_harmonic_cos_amplitudes": [0.0] * 5},
        backend="c",
    )
    assert np.ptp(model.input("r_m", t, 3000)) == pytest.approx(2e-3, rel=1e-3)
    assert model.mesh_frequency(3000) == pytest.approx(950.0)


def test_rhs_at_static_equilibrium_of_the_linear_mesh_is_zero():
    model = modelgen.load_model(overrides={"half_backlash": 0.0, "load_ratio": 0.0}, backend="c")
    M, K, _ = model.linear_matrices()
    u = model.mean_input_vector()
    p = model.parameter_vector(600.0)
    acc = model.backend("rhs", np.zeros(10), u, p)[5:]  # at rest, with f(0) = 0: {M}^-1 F
    F = M @ acc
    x_static = np.linalg.solve(K, F)
    X = np.concatenate([x_static, np.zeros(5)])
    assert np.max(np.abs(model.rhs(0.0, X, 3000, 600.0))) < 1e-9 * np.max(np.abs(F))
    assert x_static[4] > 0  # the teeth are pressed together


@pytest.mark.parametrize("rpm", [0.0, -100.0, float("nan"), float("inf"), "3000"])
def test_bad_speed_is_refused(reference_model, rpm):
    with pytest.raises(ParameterError, match=r"speed rpm = .* is refused: it must be a finite number > 0"):
        reference_model.rhs(0.0, np.zeros(10), rpm, 10.0)


def test_bad_torque_and_state_are_refused(reference_model):
    with pytest.raises(ParameterError, match=r"load T_1 \(torque\) = nan is refused"):
        reference_model.rhs(0.0, np.zeros(10), 3000, float("nan"))
    with pytest.raises(
        ParameterError, match=r"state X has shape \(9,\): it must be \(10,\), ordered x_p, y_p"
    ):
        reference_model.rhs(0.0, np.zeros(9), 3000, 10.0)


@pytest.mark.parametrize("case", [0, 4, "modified", True])
def test_unknown_case_is_refused_before_any_work(case):
    with pytest.raises(ParameterError, match=r"case .* is unknown: choose one of 1, 2, 3 or 'unmodified'"):
        modelgen.load_model(case=case)


def test_jacobian_matches_finite_differences_away_from_the_backlash_corners(reference_model):
    rng = np.random.default_rng(8)
    X = np.concatenate([rng.normal(size=4) * 1e-5, [1e-4], rng.normal(size=5) * 1e-2])
    J = reference_model.jacobian(1e-4, X, 3000, 600.0)
    for j in range(10):
        h = 1e-7 * max(abs(X[j]), 1e-5)
        e = np.zeros(10)
        e[j] = h
        fd = (
            reference_model.rhs(1e-4, X + e, 3000, 600.0) - reference_model.rhs(1e-4, X - e, 3000, 600.0)
        ) / (2 * h)
        assert np.allclose(J[:, j], fd, rtol=1e-6, atol=1e-6 * np.max(np.abs(J)))


def test_a_model_has_a_short_informative_repr():
    face = modelgen.load_model(case="unmodified")
    text = repr(face)
    assert len(text) < 300, text
    for part in (
        "facegear",
        "case 'unmodified'",
        "10 states",
        "delta_dot",
        "parameter set facegear",
        f"backend {face.backend.name}",
    ):
        assert part in text, text
    spur = modelgen.load_model(model="spur")
    assert repr(spur) == (
        f"<Model spur, 2 states (delta, delta_dot), the model file's defaults, backend {spur.backend.name}>"
    )


def test_the_models_speed_and_load_keep_their_face_gear_aliases():
    spur = modelgen.load_model(model="spur")
    X = np.array([1.5, 0.2])
    assert (
        spur.rhs(0.0, X, speed=1.0, load=0.1).tolist() == spur.rhs(t=0.0, X=X, rpm=1.0, torque=0.1).tolist()
    )
    assert spur.at(rpm=1.3, torque=0.1) == spur.at(1.3, 0.1)
    assert spur.mesh_frequency(rpm=2.0) == spur.mesh_frequency(2.0)
    with pytest.raises(TypeError, match="got speed and its alias rpm"):
        spur.at(speed=1.0, rpm=1.0, load=0.1)


def test_a_model_pickles_by_its_recipe():
    import pickle

    spur = modelgen.load_model(model="spur", overrides={"zeta": 0.07})
    again = pickle.loads(pickle.dumps(spur))
    assert again.parameter_vector(0.1).tolist() == spur.parameter_vector(0.1).tolist()
    assert again.drive == spur.drive
