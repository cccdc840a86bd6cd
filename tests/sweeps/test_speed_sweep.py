"""Sweeps: directions, parallel equals serial, resume after a kill, divergence, Dask, store checks."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import modelgen
from modelgen.errors import ModelgenError, ParameterError
from modelgen.sweeps import sweep

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def model():
    return modelgen.load_model(case=1, backend="c")


def test_dataset_layout_and_attributes(model):
    ds = sweep(model, [9000.0, 8000.0, 8500.0], 600.0, transient_periods=20, record_periods=5, workers=1)
    assert ds["poincare"].dims == ("speed", "period", "state")
    assert list(ds["speed"].values) == [8000.0, 8500.0, 9000.0]
    assert list(ds["state"].values) == [
        "x_p",
        "y_p",
        "z_g",
        "y_g",
        "delta",
        "x_p_dot",
        "y_p_dot",
        "z_g_dot",
        "y_g_dot",
        "delta_dot",
    ]
    for name in (
        "delta_rms",
        "delta_mean",
        "delta_max",
        "delta_min",
        "force_rms",
        "force_mean",
        "force_max",
        "force_min",
        "separation_periods",
        "backside_periods",
        "diverged",
        "diverged_reason",
        "steps_per_period",
    ):
        assert ds[name].dims == ("speed",)
    attrs = ds.attrs
    assert (
        attrs["case"] == "1"
        and attrs["method"] == "rk4"
        and attrs["load"] == 600.0
        and attrs["load_unit"] == "N m"
    )
    assert attrs["model_input_hash"] == model.generated.input_hash
    assert attrs["param_m_p"] == model.params["m_p"] and "param_k_px" in attrs and attrs["modelgen_version"]
    assert (ds["steps_per_period"].values >= 96).all()


def test_parallel_independent_equals_serial(model):
    speeds = np.linspace(3000, 6000, 7)
    serial = sweep(model, speeds, 600.0, transient_periods=30, record_periods=5, workers=1)
    parallel = sweep(model, speeds, 600.0, transient_periods=30, record_periods=5, workers=2)
    xr.testing.assert_identical(serial, parallel)


def test_up_and_down_agree_where_the_response_is_unique(model):
    ds = sweep(
        model,
        np.linspace(8000, 9000, 6),
        600.0,
        transient_periods=600,
        record_periods=5,
        direction="both",
        workers=2,
    )
    assert list(ds["direction"].values) == ["up", "down"]
    up, down = ds["poincare"].sel(direction="up"), ds["poincare"].sel(direction="down")
    scale = np.abs(up).max(("speed", "period"))
    assert float((np.abs(up - down) / scale).max()) < 1e-6
    # and the chains really were continued: the up chain's first speed started from rest, its
    # second from the first's final state (a run from rest there differs in the transient)
    fresh = sweep(model, [8200.0], 600.0, transient_periods=1, record_periods=1, workers=1)
    chained = sweep(
        model, [8000.0, 8200.0], 600.0, transient_periods=1, record_periods=1, direction="up", workers=1
    )
    assert not np.allclose(fresh["final_state"].values[0], chained["final_state"].values[1])


def test_a_diverging_speed_is_marked_and_the_sweep_goes_on():
    model = modelgen.load_model(case="unmodified", backend="c")
    ds = sweep(
        model,
        np.linspace(2000, 4000, 11),
        600.0,
        transient_periods=40,
        record_periods=5,
        bound=10.0,
        direction="up",
        workers=1,
    )
    bad = ds["diverged"].values
    assert bad.any() and not bad.all()
    assert all("exceeded 10" in r and "mesh period" in r for r in ds["diverged_reason"].values[bad])
    assert np.isfinite(ds["delta_rms"].values[~bad]).all() and np.isnan(ds["delta_rms"].values[bad]).all()


def test_store_is_written_whole_and_reloaded(model, tmp_path):
    path = tmp_path / "out" / "s.nc"
    ds = sweep(model, [7000.0, 7500.0], 600.0, transient_periods=10, record_periods=3, store=path, workers=1)
    assert path.is_file() and not (tmp_path / "out" / "s.nc.partial").exists()
    xr.testing.assert_identical(xr.load_dataset(path, engine="scipy"), ds)
    again = sweep(
        model, [7000.0, 7500.0], 600.0, transient_periods=10, record_periods=3, store=path, workers=1
    )
    xr.testing.assert_identical(again, ds)
    with pytest.raises(ModelgenError, match="holds a different sweep"):
        sweep(model, [7000.0, 7500.0], 10.0, transient_periods=10, record_periods=3, store=path, workers=1)


_KILLABLE = textwrap.dedent("""
    import sys, numpy as np, modelgen
    from modelgen.sweeps import sweep
    model = modelgen.load_model(case=1, backend="c")
    sweep(model, np.linspace(400, 700, 24), 600.0, transient_periods=300, record_periods=10,
          direction="up", workers=1, store=sys.argv[1])
""")


def test_a_killed_sweep_resumes_and_ends_with_the_same_numbers(model, tmp_path):
    store = tmp_path / "killed.nc"
    partial = tmp_path / "killed.nc.partial"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-c", _KILLABLE, str(store)], env=env, cwd=ROOT)
    try:
        deadline = time.time() + 120
        while time.time() < deadline and len(list(partial.glob("*.npz"))) < 4:
            time.sleep(0.05)
            assert proc.poll() is None, "the sweep ended before it could be killed"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(30)
    finally:
        if proc.poll() is None:
            proc.kill()
    finished = len(list(partial.glob("*.npz")))
    assert 4 <= finished < 24 and not store.exists()
    count = []
    resumed = sweep(
        model,
        np.linspace(400, 700, 24),
        600.0,
        transient_periods=300,
        record_periods=10,
        direction="up",
        workers=1,
        store=store,
        progress=count.append,
    )
    assert count[0] == finished  # the stored speeds were not run again
    whole = sweep(
        model,
        np.linspace(400, 700, 24),
        600.0,
        transient_periods=300,
        record_periods=10,
        direction="up",
        workers=1,
    )
    for name in ("poincare", "final_state", "delta_rms", "force_max", "separation_periods"):
        assert np.array_equal(resumed[name].values, whole[name].values), name


def test_runs_on_a_dask_local_cluster(model):
    import distributed  # a test extra

    speeds = np.linspace(6000, 7000, 4)
    local = sweep(model, speeds, 600.0, transient_periods=20, record_periods=4, workers=1)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        remote = sweep(
            model, speeds, 600.0, transient_periods=20, record_periods=4, scheduler=cluster.scheduler_address
        )
    xr.testing.assert_identical(local, remote)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"rpm": [100.0, -5.0]}, r"speed rpm = -5\.0 is refused: every speed must be a finite number > 0"),
        ({"rpm": [100.0, 100.0]}, "the speeds must be distinct"),
        ({"rpm": []}, "non-empty"),
        ({"direction": "sideways"}, "direction 'sideways' is unknown"),
        ({"workers": 0}, "workers = 0 is refused"),
        ({"torque": float("nan")}, r"\(torque\) = nan is refused"),
        ({"record_periods": 0}, "record_periods = 0 is refused"),
        ({"bound": -1.0}, "bound = -1.0 is refused"),
    ],
)
def test_bad_sweep_arguments_are_refused_before_any_work(model, kwargs, message):
    args = {"rpm": [1000.0], "torque": 10.0, **kwargs}
    with pytest.raises(ParameterError, match=message):
        sweep(model, args.pop("rpm"), args.pop("torque"), **args)


def test_time_series_of_chosen_outputs_on_request(model, tmp_path):
    speeds = [3000.0, 9000.0]
    ds = sweep(
        model,
        speeds,
        600.0,
        transient_periods=10,
        record_periods=3,
        series=("delta", "mesh_force"),
        samples_per_period=16,
        workers=1,
        store=tmp_path / "series.nc",
    )
    assert ds["series"].dims == ("speed", "sample", "output") and list(ds["output"].values) == [
        "delta",
        "mesh_force",
    ]
    from modelgen.simulate import run, steps_per_period

    for k, rpm in enumerate(speeds):
        stride = steps_per_period(model, rpm) // 16
        r = run(model, rpm, 600.0, transient_periods=10, record_periods=3, series_stride=stride)
        got = ds["series"].isel(speed=k).values
        assert np.array_equal(got[: len(r.samples)], r.samples[:, [4, 11]])
        assert np.isnan(got[len(r.samples) :]).all()
        assert ds["series_dt"].values[k] == pytest.approx(r.sample_interval)
    with pytest.raises(ParameterError, match="series output 'torque' is unknown"):
        sweep(model, speeds, 600.0, series=("torque",))


def test_the_store_fingerprint_sees_every_value_the_code_receives():
    # the 8DOF drive's own parameters are not in the face gear's parameter set: the fingerprint
    # still tells them apart, so a store is never resumed under another J_1
    from modelgen.sweeps import sweep_fingerprint as _fingerprint

    a = modelgen.load_model(model="facegear8")
    b = modelgen.load_model(model="facegear8", overrides={"J_1": 4e-4})
    settings = {"torque": 10.0, "transient_periods": 10, "record_periods": 2}
    speeds, X0 = np.array([1000.0]), np.zeros(16)
    assert _fingerprint(a, speeds, X0, settings) != _fingerprint(b, speeds, X0, settings)
    assert _fingerprint(a, speeds, X0, settings) == _fingerprint(
        modelgen.load_model(model="facegear8"), speeds, X0, settings
    )


def test_the_mesh_deflection_at_the_poincare_points_is_the_reduced_models_delta_state():
    model = modelgen.load_model(case=1, backend="c")
    ds = sweep(model, [3000.0, 6000.0], 600.0, transient_periods=20, record_periods=4, workers=1)
    assert np.array_equal(ds["poincare_deflection"].values, ds["poincare"].sel(state="delta").values)
    assert ds["poincare_deflection"].attrs["units"] == "m"


def test_variants_sweep_side_by_side_and_each_equals_its_own_sweep():
    spur = [
        modelgen.load_model(model="spur", overrides={"zeta": z, "b": b}) for z, b in ((0.02, 1.0), (0.1, 0.5))
    ]
    speeds = [0.7, 0.85, 0.9, 1.2]
    options = dict(transient_periods=150, record_periods=6, workers=2, locate_impacts=True)
    together = modelgen.sweep_variants(spur, speeds, 0.1, **options)
    for variant, ds in zip(spur, together):
        alone = modelgen.sweep(variant, speeds, 0.1, direction="both", **options)
        for name in alone.data_vars:
            assert np.array_equal(alone[name].values, ds[name].values), name
    assert not np.array_equal(together[0]["delta_rms"].values, together[1]["delta_rms"].values)
    with pytest.raises(modelgen.errors.ParameterError, match="direction 'independent' is refused"):
        modelgen.sweep_variants(spur, speeds, 0.1, direction="independent")


def test_a_complete_store_is_said_so_and_a_refusal_names_what_differs(tmp_path, caplog):
    import logging

    from modelgen.errors import Interrupted, StoreError

    spur = modelgen.load_model(model="spur")
    run = dict(transient_periods=50, record_periods=4, workers=1)
    path, speeds = tmp_path / "s.nc", [0.8, 0.9, 1.3]
    first = sweep(spur, speeds, 0.1, store=path, **run)
    with caplog.at_level(logging.INFO, logger="modelgen.sweeps"):
        again = sweep(spur, speeds, 0.1, store=path, **run)
    xr.testing.assert_identical(again, first)
    assert f"store {path} is already complete" in caplog.text
    with pytest.raises(
        StoreError, match=r"its record_periods \(4 in the store, 8 now\) differs; use another"
    ):
        sweep(spur, speeds, 0.1, store=path, **{**run, "record_periods": 8})
    with pytest.raises(
        StoreError, match=r"its speed \(.* in the store, .* now\); load \(0.1 in the store, 0.2"
    ):
        sweep(spur, [0.8, 0.9, 1.2], 0.2, store=path, **run)
    damped = modelgen.load_model(model="spur", overrides={"zeta": 0.07})
    with pytest.raises(StoreError, match=r"its parameter zeta \(0.05 in the store, 0.07 now\) differs"):
        sweep(damped, speeds, 0.1, store=path, **run)
    # a partial store (an interrupted sweep) names them too: its fingerprint file holds what it hashes
    partial, many = tmp_path / "p.nc", np.linspace(0.5, 1.5, 12)

    def stop(count):
        raise KeyboardInterrupt

    with pytest.raises(Interrupted):
        sweep(spur, many, 0.1, store=partial, progress=stop, **run)
    with pytest.raises(
        StoreError, match=r"holds part of a different sweep: its transient_periods \(50 in the store, 9"
    ):
        sweep(spur, many, 0.1, store=partial, **{**run, "transient_periods": 99})
    with pytest.raises(
        StoreError, match=r"its speed \(12 values 0.5..1.5 in the store, 13 values 0.5..1.5 now\)"
    ):
        sweep(spur, np.linspace(0.5, 1.5, 13), 0.1, store=partial, **run)
    resumed = sweep(spur, many, 0.1, store=partial, **run)  # the same arguments resume
    assert resumed.sizes["speed"] == 12 and sorted(p.name for p in tmp_path.iterdir()) == ["p.nc", "s.nc"]


def test_the_point_forms_equal_the_keyword_forms_bit_for_bit(tmp_path):
    # a sweep over operating points and one run plan is the keyword sweep, fingerprint and all, and
    # a store written by one form is resumed (read) by the other
    from modelgen.sweeps import sweep_points, sweep_states_at, sweep_variants_at

    spur = modelgen.load_model(model="spur")
    speeds, run = [0.8, 0.9, 1.3], dict(transient_periods=50, record_periods=4)
    plan = modelgen.RunPlan(**run)
    points = [spur.at(s, 0.1) for s in speeds]
    for direction in ("independent", "both"):
        by_keyword = sweep(
            spur, speeds, 0.1, direction=direction, workers=1, store=tmp_path / f"{direction}.nc", **run
        )
        by_points = sweep_points(
            points[::-1], plan, direction=direction, workers=1, store=tmp_path / f"{direction}.nc"
        )
        xr.testing.assert_identical(by_points, by_keyword)
    states = [[0.0, 0.0], [1.0, 0.0]]
    for a, b in zip(
        modelgen.sweep_states(spur, 0.85, 0.1, states, workers=1, **run),
        sweep_states_at(spur.at(0.85, 0.1), states, plan, workers=1),
    ):
        assert np.array_equal(a.poincare, b.poincare) and np.array_equal(a.final_state, b.final_state)
    variants = [modelgen.load_model(model="spur", overrides={"zeta": z}) for z in (0.02, 0.1)]
    for a, b in zip(
        modelgen.sweep_variants(variants, speeds, 0.1, workers=1, **run),
        sweep_variants_at(variants, [variants[0].at(s, 0.1) for s in speeds], plan, workers=1),
    ):
        xr.testing.assert_identical(a, b)


def test_sweep_points_refuses_points_of_two_loads_or_models_and_repeated_speeds():
    from modelgen.sweeps import sweep_points

    spur = modelgen.load_model(model="spur")
    other = modelgen.load_model(model="spur", overrides={"zeta": 0.1})
    plan = modelgen.RunPlan(transient_periods=10, record_periods=2)
    for points, words in (
        ([spur.at(0.8, 0.1), spur.at(0.9, 0.2)], "one model at one load"),
        ([spur.at(0.8, 0.1), other.at(0.9, 0.1)], "one model at one load"),
        ([spur.at(0.8, 0.1), spur.at(0.8, 0.1)], "must be distinct"),
        ([], "at least one operating point"),
    ):
        with pytest.raises(ParameterError, match=words):
            sweep_points(points, plan, workers=1)


def test_an_up_and_a_down_chain_of_one_step_count_run_as_two_lanes_each_its_own_numbers(tmp_path):
    # 5000-7500 rpm the unmodified drive takes 800 steps a period at every speed (the series' rule):
    # its two chains run side by side, two lanes of one call per speed, located crossings and all
    from modelgen.errors import Interrupted
    from modelgen.lanes import lane_width

    unmodified = modelgen.load_model(case="unmodified", backend="c")
    speeds = np.linspace(5600.0, 6800.0, 5)
    run = dict(transient_periods=60, record_periods=4, direction="both", locate_impacts=True, workers=1)
    paired = sweep(unmodified, speeds, 600.0, **run)
    alone = sweep(unmodified, speeds, 600.0, lanes=False, **run)
    assert paired.attrs["lanes"] == min(2, lane_width(unmodified)) and alone.attrs["lanes"] == 1
    assert int(paired["separation_periods"].sum()) > 0  # the runs impact: split steps were taken
    xr.testing.assert_equal(paired, alone)
    # stopped after its first pair, it resumes from its store with the same numbers
    path, seen = tmp_path / "z.nc", []

    def stop(count):
        seen.append(count)
        raise KeyboardInterrupt

    with pytest.raises(Interrupted, match="2 of 10 speeds are saved"):
        sweep(unmodified, speeds, 600.0, store=path, progress=stop, **run)
    assert seen == [2]
    xr.testing.assert_equal(sweep(unmodified, speeds, 600.0, store=path, **run), alone)


def test_chains_whose_speeds_take_several_step_counts_run_speed_by_speed(model):
    # case 1's step count follows the speed (160-211 steps a period over 5000-7500 rpm)
    speeds = np.linspace(5000.0, 7500.0, 3)
    ds = sweep(model, speeds, 600.0, transient_periods=5, record_periods=2, direction="both", workers=1)
    assert ds.attrs["lanes"] == 1 and len(np.unique(ds["steps_per_period"].values)) > 1
    with pytest.raises(
        ParameterError, match=r"lanes=True is refused here: .* whose speeds all take one step"
    ):
        sweep(model, speeds, 600.0, transient_periods=5, record_periods=2, direction="both", lanes=True)


def test_sweeps_at_several_loads_run_as_one_and_each_equals_its_own_sweep():
    # a speed's step count is the same at every load, so its runs at both loads share a lane call
    from modelgen.lanes import lane_width
    from modelgen.sweeps import sweep_loads

    unmodified = modelgen.load_model(case="unmodified", backend="c")
    speeds = np.array([1000.0, 1001.0, 1010.0, 2000.0, 5600.0, 9000.0])  # 1054, 1053, 1043, 800 steps
    run = dict(transient_periods=30, record_periods=4, workers=1)
    for series in ((), ("delta",)):
        light, heavy = sweep_loads(unmodified, speeds, [10.0, 600.0], series=series, **run)
        for ds, load in ((light, 10.0), (heavy, 600.0)):
            alone = sweep(unmodified, speeds, load, lanes=False, series=series, **run)
            assert ds.attrs["load"] == load and ds.attrs["lanes"] == lane_width(unmodified)
            xr.testing.assert_identical(ds.drop_attrs(), alone.drop_attrs())
    xr.testing.assert_identical(heavy, sweep(unmodified, speeds, 600.0, series=("delta",), **run))
    for loads, words in (
        (600.0, "give a sequence of distinct loads"),
        ([600.0, 600.0], "give a sequence of distinct loads"),
        (["a"], "loads"),
    ):
        with pytest.raises(ParameterError, match=words):
            sweep_loads(unmodified, speeds, loads, **run)


def test_lane_batches_group_points_of_one_step_count_wherever_they_are():
    from modelgen.sweeps.chains import lane_batches

    unmodified = modelgen.load_model(case="unmodified", backend="c")
    plan = modelgen.RunPlan(transient_periods=10, record_periods=2).resolved(unmodified)
    speeds = [1100.0, 1100.5, 5600.0, 6000.0]  # two step counts (958 and 800), 2 + 2 speeds
    points = [unmodified.at(s, load) for load in (10.0, 600.0) for s in speeds]
    steps = [plan.steps_at(p) for p in points]
    batches = lane_batches(points, 4, plan, equal_steps=True)
    assert sorted(i for b, _ in batches for i in b) == list(range(8))
    assert all(steps[i] == count for b, count in batches for i in b) and len(batches) == len(set(steps)) == 2
    assert batches[0][0] == [0, 1, 4, 5]  # the first count's points at both loads, one call
