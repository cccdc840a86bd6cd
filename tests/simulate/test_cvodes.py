"""Method 'cvodes' on a model of several meshes: every mesh's figures, as the RK4 kernel gives them."""

import numpy as np

import modelgen
from modelgen.simulate import run


def test_cvodes_reports_every_mesh_of_the_idler_train_as_rk4_does():
    idler = modelgen.load_model(model="idler")
    kwargs = dict(transient_periods=300, record_periods=5, series_stride=7)
    rk4 = run(idler, 7300.0, 20.0, **kwargs)
    cv = run(idler, 7300.0, 20.0, method="cvodes", **kwargs)
    assert cv.method == "cvodes" and [m.name for m in cv.meshes] == ["mesh_12", "mesh_23"]
    assert cv.delta == cv.meshes[0].delta  # the first mesh's up front
    for a, b in zip(rk4.meshes, cv.meshes):
        np.testing.assert_allclose(tuple(b.delta), tuple(a.delta), rtol=2e-4)
        np.testing.assert_allclose(tuple(b.force), tuple(a.force), rtol=2e-3)
        assert (b.separation_periods, b.backside_periods) == (a.separation_periods, a.backside_periods)
    assert cv.samples.shape[1] == len(idler.state_names) + 2 * 2  # states, deflections, forces
    d_second = cv.samples[:, len(idler.state_names) + 1]
    assert d_second.min() >= cv.meshes[1].delta.min and d_second.max() <= cv.meshes[1].delta.max


def test_cvodes_runs_a_planetary_set_through_casadi():
    """The CasADi backend alone (no compiled C): planetary3 runs, each of its six meshes reported."""
    model = modelgen.load_model(model="planetary3", backend="casadi")
    r = run(model, 8000.0, 50.0, transient_periods=2, record_periods=1)
    assert r.method == "cvodes" and len(r.meshes) == 6
    assert all(m.delta.min > 0 for m in r.meshes)  # loaded by the sun's torque, in contact
