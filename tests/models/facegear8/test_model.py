"""The 8DOF drive (motor and load on torsional shafts, the paper's Fig 1) from its model file: as
the shafts stiffen, its natural frequencies tend to the 6DOF model's (with the motor's inertia on
the pinion and the load's on the face gear), plus two shaft modes that grow without bound."""

from pathlib import Path

import numpy as np
import pytest

from modelgen.derive import derive
from modelgen.modelfile.loader import load_model_file
from modelgen.models.facegear.parameter_file import load_parameters, symbol_values

ROOT = Path(__file__).resolve().parents[3] / "modelgen" / "models"


def _frequencies(model, values, u):
    red = model.reduced
    subs = {q.symbol: values[q.name] for q in model.parameters}
    subs.update({q.symbol: u[q.name] for q in model.inputs})
    M = np.array(red.mass.subs(subs), dtype=float)
    K = np.array(red.linear_stiffness.subs(subs), dtype=float)
    w = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    return np.sqrt(np.clip(w, 0, None)) / (2 * np.pi)


@pytest.fixture(scope="module")
def models():
    return derive(load_model_file(ROOT / "facegear8" / "model.toml")), derive(
        load_model_file(ROOT / "facegear" / "model.toml")
    )


def test_full_coordinates_are_kept_with_their_reason(models):
    eight, _ = models
    assert not eight.reduced.reduced and "every coordinate carries support stiffness" in eight.reduced.reason
    assert len(eight.state.state) == 16


def test_stiff_shafts_give_the_6dof_frequencies_plus_two_shaft_modes(models):
    eight, six = models
    p = load_parameters()
    base = symbol_values(p, 0.0)
    u = {"k_m": p["k_0"], "r_m": p["r_m"], "eta": 1.0}
    J1, J2 = 2e-4, 3e-3
    six_values = dict(base, J_p=base["J_p"] + J1, J_g=base["J_g"] + J2)
    reference = _frequencies(six, six_values, u)
    errors, shaft = [], []
    for k in (1e7, 1e9, 1e11):
        f = _frequencies(eight, dict(base, J_1=J1, J_2=J2, k_t1=k, k_t2=k, k_c=0.0), u)  # free rotation
        assert abs(f[0]) < 1e-3 * f[-1]  # the drivetrain's rigid rotation
        errors.append(np.max(np.abs(f[1:6] / reference - 1)))
        shaft.append(f[6:])
    assert errors[-1] < 1e-4 and errors[0] > errors[1] > errors[2]
    # the two extra modes are the shafts': they grow like sqrt(k), tenfold per hundredfold k
    assert shaft[2] / shaft[1] == pytest.approx([10.0, 10.0], rel=0.02)


def test_the_8dof_drive_runs_like_any_model():
    import modelgen
    from modelgen.orbits.shooting import shoot

    model = modelgen.load_model(
        model="facegear8", case="unmodified", overrides={"J_1": 4e-4, "half_backlash": 60e-6}
    )
    assert model.params["half_backlash"] == 60e-6  # the face gear's parameter file took this one
    values = dict(zip(model.generated.parameters, model.parameter_vector(10.0)))
    assert (
        values["J_1"] == 4e-4 and values["k_t2"] == 1.047e5 and values["T_1"] == 10.0 and values["B"] == 60e-6
    )
    f = model.natural_frequencies()
    assert len(f) == 8 and 5 < f[0] < 30  # the speed controller's mode, far below the gear modes
    ds = modelgen.sweep(
        model, [1000.0, 2000.0, 3000.0], 10.0, transient_periods=20, record_periods=4, workers=2
    )
    serial = modelgen.sweep(
        model, [1000.0, 2000.0, 3000.0], 10.0, transient_periods=20, record_periods=4, workers=1
    )
    assert not ds["diverged"].any()
    np.testing.assert_array_equal(
        ds["poincare"].values, serial["poincare"].values
    )  # rebuilt in workers alike
    # shooting finds its periodic orbit (the controller leaves no free rotation to drift)
    heavy = modelgen.load_model(model="facegear8")
    r = modelgen.run(heavy, 6000.0, 600.0, transient_periods=3000, record_periods=1)
    orbit = shoot(heavy, 6000.0, 600.0, r.final_state)
    assert orbit.stable and np.max(np.abs(orbit.state - r.final_state)) < 1e-6 * np.max(np.abs(orbit.state))
    with pytest.raises(modelgen.ParameterError, match=r"parameter 'J_1' = -1.0 is refused"):
        modelgen.load_model(model="facegear8", overrides={"J_1": -1.0})
    with pytest.raises(
        modelgen.ParameterError, match="case 2 is refused for model 'facegear8': it allows 1, 'unmodified'"
    ):
        modelgen.load_model(model="facegear8", case=2)
