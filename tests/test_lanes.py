"""The lane kernel (NAME_run_rk4_lanes): every lane equals the scalar kernel's run bit for bit, at
speeds with and without impacts, with lanes of different speeds, loads and initial states, and with
a lane that diverges while the others go on; the width is the CPU's, and a build without vector
units gives the same numbers."""

import numpy as np
import pytest

import modelgen
from modelgen import build
from modelgen.lanes import lane_width, run_lanes


@pytest.fixture(scope="module")
def unmodified():
    return modelgen.load_model(case="unmodified")


def _same(a, b):
    assert a.split_steps == b.split_steps and a.locate_impacts == b.locate_impacts
    assert np.array_equal(a.poincare, b.poincare, equal_nan=True)
    assert np.array_equal(a.final_state, b.final_state)
    assert a.delta == b.delta and a.force == b.force
    assert (a.separation_periods, a.backside_periods, a.diverged, a.reason) == (
        b.separation_periods,
        b.backside_periods,
        b.diverged,
        b.reason,
    )


# 3000 rpm: double-sided impact at 600 N m; 5300, 8000: tooth separation; the others in contact
SPEEDS = [3000.0, 5300.0, 6600.0, 2000.0, 4000.0, 7000.0, 8000.0, 9000.0, 1000.0]


def test_every_lane_equals_the_scalar_run_bit_for_bit(unmodified):
    together = run_lanes(unmodified, SPEEDS, 600.0, transient_periods=60, record_periods=12, steps=128)
    impacts = set()
    for speed, lane in zip(SPEEDS, together):
        alone = modelgen.run(unmodified, speed, 600.0, transient_periods=60, record_periods=12, steps=128)
        _same(lane, alone)
        impacts.add((alone.separation_periods > 0, alone.backside_periods > 0))
    assert impacts == {(False, False), (True, False), (True, True)}  # all three kinds were in the batch


def test_lanes_with_their_own_loads_and_initial_states(unmodified):
    loads = np.array([10.0, 600.0, 300.0, 50.0, 600.0, 10.0])
    speeds = [3000.0, 3000.0, 5500.0, 6000.0, 6500.0, 2500.0]
    rng = np.random.default_rng(1)
    starts = rng.normal(scale=[1e-6] * 5 + [1e-3] * 5, size=(6, 10))
    together = run_lanes(
        unmodified, speeds, loads, initial_states=starts, transient_periods=40, record_periods=8
    )
    steps = together[0].steps_per_period
    assert steps == max(modelgen.simulate.steps_per_period(unmodified, s) for s in speeds)
    for s, q, x, lane in zip(speeds, loads, starts, together):
        _same(
            lane,
            modelgen.run(
                unmodified, s, q, transient_periods=40, record_periods=8, initial_state=x, steps=steps
            ),
        )


@pytest.mark.parametrize("located", [False, True])
def test_a_diverging_lane_is_marked_and_the_others_go_on(located):
    spur = modelgen.load_model(model="spur")
    starts = np.array([[0.0, 0.0], [5e3, 0.0], [0.5, 0.1]])  # the second leaves the bound in its first period
    together = run_lanes(
        spur,
        [1.1, 1.1, 0.9],
        0.1,
        initial_states=starts,
        transient_periods=30,
        record_periods=4,
        steps=64,
        locate_impacts=located,
    )
    assert together[1].diverged and "exceeded 1000 in mesh period 0" in together[1].reason
    assert not together[0].diverged and not together[2].diverged
    for x, s, lane in zip(starts, [1.1, 1.1, 0.9], together):
        _same(
            lane,
            modelgen.run(
                spur,
                s,
                0.1,
                transient_periods=30,
                record_periods=4,
                initial_state=x,
                steps=64,
                locate_impacts=located,
            ),
        )
    if located:
        assert together[2].split_steps > 0  # 0.9 impacts: its located steps were split


def test_located_lanes_equal_the_scalar_located_run_bit_for_bit(unmodified):
    """The located lane kernel: whole steps in vector form, a lane whose step crosses +-B takes the
    scalar split step; lanes of other speeds, loads, initial states and impact kinds in one call."""
    loads = np.array([600.0, 600.0, 600.0, 50.0, 600.0, 10.0, 300.0, 600.0, 600.0])
    starts = np.random.default_rng(2).normal(scale=[1e-6] * 5 + [1e-3] * 5, size=(len(SPEEDS), 10))
    together = run_lanes(
        unmodified,
        SPEEDS,
        loads,
        initial_states=starts,
        transient_periods=60,
        record_periods=12,
        steps=128,
        locate_impacts=True,
    )
    kinds = set()
    for speed, q, x, lane in zip(SPEEDS, loads, starts, together):
        alone = modelgen.run(
            unmodified,
            speed,
            q,
            transient_periods=60,
            record_periods=12,
            initial_state=x,
            steps=128,
            locate_impacts=True,
        )
        _same(lane, alone)
        kinds.add((alone.split_steps > 0, alone.backside_periods > 0))
    assert kinds == {(False, False), (True, False), (True, True)}  # crossings of +B and of -B were in it


def test_variants_of_a_model_run_as_lanes_of_their_chains(unmodified):
    """A lane per parameter set: variants (other backlash and damping) as chains side by side, each
    equal to its own up sweep with located impacts; a variant with other inputs is refused."""
    from modelgen.lanes import chain_lanes, variant_vectors

    base = unmodified.params
    variants = [
        modelgen.load_model(case="unmodified", overrides=dict(half_backlash=b, mesh_damping_ratio=z))
        for b, z in ((base["half_backlash"], base["mesh_damping_ratio"]), (20e-6, 0.02), (100e-6, 0.01))
    ]
    speeds = [2600.0, 2900.0, 3200.0]
    chains = chain_lanes(
        unmodified,
        speeds,
        600.0,
        np.zeros((3, 10)),
        parameter_vectors=variant_vectors(unmodified, variants, 600.0),
        transient_periods=40,
        record_periods=6,
        locate_impacts=True,
    )
    crossed = 0
    for variant, chain in zip(variants, chains):
        ds = modelgen.sweep(
            variant,
            speeds,
            600.0,
            direction="up",
            transient_periods=40,
            record_periods=6,
            locate_impacts=True,
            workers=1,
        )
        assert np.array_equal(np.array([r.poincare for r in chain]), ds["poincare"].values)
        assert [r.delta[0] for r in chain] == ds["delta_rms"].values.tolist()
        assert [r.backside_periods for r in chain] == ds["backside_periods"].values.tolist()
        crossed += sum(r.split_steps for r in chain)
    assert crossed > 0
    with pytest.raises(modelgen.errors.ParameterError, match="variant 0 is refused .* inputs"):
        variant_vectors(unmodified, [modelgen.load_model(case=2)], 600.0)


def test_the_width_is_the_cpus_and_a_build_without_vector_units_agrees(unmodified, monkeypatch):
    width = lane_width(unmodified)
    assert width == build.lane_width() and width in (1, 4, 8)
    flags = set(build.host_cpu().split("|")[-1].split())
    assert width == (8 if "avx512f" in flags else 4 if "avx2" in flags else 1)
    monkeypatch.setenv("MODELGEN_LANES", "1")
    scalar_build = modelgen.load_model(case="unmodified")
    assert lane_width(scalar_build) == 1
    for located in (False, True):
        vector, plain = (
            run_lanes(
                m, SPEEDS[:4], 600.0, transient_periods=30, record_periods=6, steps=96, locate_impacts=located
            )
            for m in (unmodified, scalar_build)
        )
        for a, b in zip(vector, plain):
            _same(a, b)
    monkeypatch.setenv("MODELGEN_LANES", "3")
    with pytest.raises(modelgen.errors.BuildError, match="MODELGEN_LANES='3' is refused"):
        build.lane_width()


def test_a_build_for_the_host_cpu_is_keyed_by_the_cpu(monkeypatch):
    flags = build.vector_flags("spur", 8)
    here = build.library_path("int x;", "spur", None, flags)
    monkeypatch.setattr(build, "host_cpu", lambda: "another CPU | sse2")
    assert build.library_path("int x;", "spur", None, flags) != here
    assert build.library_path("int x;", "spur") == build.library_path(
        "int x;", "spur"
    )  # the scalar build: no CPU in its key


def test_a_sweep_runs_its_independent_speeds_in_lanes_and_resumes_by_batch(unmodified, tmp_path):
    speeds = np.linspace(2500.0, 7000.0, 19)  # 3 batches of 8 (the last one short) on AVX-512
    ds = modelgen.sweep(unmodified, speeds, 600.0, transient_periods=30, record_periods=6, workers=2)
    width = lane_width(unmodified)
    assert ds.attrs["lanes"] == width
    for k in (0, 7, 8, 18):  # each speed is the scalar run with its batch's steps
        alone = modelgen.run(
            unmodified,
            speeds[k],
            600.0,
            transient_periods=30,
            record_periods=6,
            steps=int(ds["steps_per_period"].values[k]),
        )
        assert np.array_equal(ds["poincare"].values[k], alone.poincare)
    plain = modelgen.sweep(
        unmodified, speeds, 600.0, transient_periods=30, record_periods=6, workers=1, lanes=False
    )
    assert plain.attrs["lanes"] == 1
    assert list(plain["steps_per_period"].values) == [
        modelgen.simulate.steps_per_period(unmodified, s) for s in speeds
    ]
    seen = []

    def stop_after_a_batch(count):
        seen.append(count)
        if sum(seen) >= width:
            raise KeyboardInterrupt

    store = tmp_path / "lanes.nc"
    with pytest.raises(modelgen.errors.Interrupted):
        modelgen.sweep(
            unmodified,
            speeds,
            600.0,
            transient_periods=30,
            record_periods=6,
            workers=1,
            store=store,
            progress=stop_after_a_batch,
        )
    resumed = modelgen.sweep(
        unmodified, speeds, 600.0, transient_periods=30, record_periods=6, workers=1, store=store
    )
    for name in ("poincare", "final_state", "steps_per_period", "delta_rms"):
        assert np.array_equal(resumed[name].values, ds[name].values), name
    with pytest.raises(modelgen.errors.ParameterError, match="lanes=True is refused here"):
        modelgen.sweep(unmodified, speeds, 600.0, direction="up", lanes=True)


def test_many_initial_states_at_one_speed_run_in_lanes_and_equal_their_scalar_runs(unmodified):
    rng = np.random.default_rng(3)
    starts = rng.normal(scale=[2e-5] * 5 + [2e-2] * 5, size=(11, 10))
    results = modelgen.sweep_states(
        unmodified, 3000.0, 600.0, list(starts), transient_periods=30, record_periods=6, workers=2
    )
    for x, lane in zip(starts, results):
        _same(
            lane,
            modelgen.run(unmodified, 3000.0, 600.0, transient_periods=30, record_periods=6, initial_state=x),
        )


def test_lyapunov_at_several_speeds_in_lane_pairs_equals_lyapunov_at_each(unmodified):
    from modelgen.analysis.lyapunov import lyapunov, lyapunov_speeds

    speeds = [6600.0, 6620.0, 3000.0, 9000.0, 9100.0]  # 6600/6620 chaotic in the up sweeps; mixed steps
    starts = np.random.default_rng(5).normal(scale=[1e-5] * 5 + [1e-2] * 5, size=(5, 10))
    many = lyapunov_speeds(unmodified, speeds, 600.0, transient_periods=40, periods=12, initial_states=starts)
    for speed, x, estimate in zip(speeds, starts, many):
        assert estimate == lyapunov(
            unmodified, speed, 600.0, transient_periods=40, periods=12, initial_state=x
        )


def test_a_compiler_that_cannot_build_the_vector_kernel_falls_back_to_one_lane(monkeypatch):
    vector = build.VECTOR_CFLAGS
    monkeypatch.setattr(build, "VECTOR_CFLAGS", (*vector, "-fno-such-flag-for-this-test"))
    spur = modelgen.load_model(model="spur")
    with pytest.warns(RuntimeWarning, match="the vector build of spur failed, so lanes run one at a time"):
        width = lane_width(spur)
    assert width == 1
    together = run_lanes(spur, [0.9, 1.3], 0.1, transient_periods=20, record_periods=4, steps=64)
    _same(together[1], modelgen.run(spur, 1.3, 0.1, transient_periods=20, record_periods=4, steps=64))


def test_a_located_sweep_runs_its_independent_speeds_in_the_located_lanes(unmodified):
    speeds = [2800.0, 3000.0, 3200.0, 5300.0]
    ds = modelgen.sweep(
        unmodified, speeds, 600.0, transient_periods=30, record_periods=6, workers=1, locate_impacts=True
    )
    assert ds.attrs["lanes"] == lane_width(unmodified)
    for i, speed in enumerate(speeds):
        alone = modelgen.run(
            unmodified,
            speed,
            600.0,
            transient_periods=30,
            record_periods=6,
            steps=int(ds["steps_per_period"].values[i]),
            locate_impacts=True,
        )
        assert np.array_equal(ds["poincare"].values[i], alone.poincare)
        assert ds["backside_periods"].values[i] == alone.backside_periods


def test_the_point_forms_equal_the_keyword_forms_bit_for_bit(unmodified):
    """run_points and chain_points take points (of other loads too) and one plan."""
    from modelgen.lanes import chain_lanes, chain_points, run_points
    from modelgen.simulate import run_point

    plan = modelgen.RunPlan(transient_periods=30, record_periods=6, locate_impacts=True)
    points = [unmodified.at(3000.0, 600.0), unmodified.at(5300.0, 300.0), unmodified.at(6600.0, 50.0)]
    together = run_points(points, plan)
    keyword = run_lanes(
        unmodified,
        [3000.0, 5300.0, 6600.0],
        [600.0, 300.0, 50.0],
        transient_periods=30,
        record_periods=6,
        locate_impacts=True,
    )
    steps = max(plan.steps_at(p) for p in points)
    for point, lane, again in zip(points, together, keyword):
        _same(lane, again)
        _same(lane, run_point(point, modelgen.RunPlan(30, 6, locate_impacts=True, steps=steps)))
    rows = [[unmodified.at(s, 600.0), unmodified.at(s, 100.0)] for s in (2600.0, 2900.0)]
    chains = chain_points(rows, plan, np.zeros((2, 10)))
    again = chain_lanes(
        unmodified,
        [2600.0, 2900.0],
        [600.0, 100.0],
        np.zeros((2, 10)),
        transient_periods=30,
        record_periods=6,
        locate_impacts=True,
    )
    for chain, other in zip(chains, again):
        for a, b in zip(chain, other):
            _same(a, b)


def test_the_point_forms_refuse_points_of_other_models_or_none(unmodified):
    from modelgen.lanes import chain_points, run_points

    spur = modelgen.load_model(model="spur")
    plan = modelgen.RunPlan(transient_periods=2, record_periods=1)
    with pytest.raises(modelgen.errors.ParameterError, match=r"points\[1\] .* one model"):
        run_points([unmodified.at(3000.0, 600.0), spur.at(1.0, 0.1)], plan)
    with pytest.raises(modelgen.errors.ParameterError, match="at least one"):
        run_points([], plan)
    with pytest.raises(modelgen.errors.ParameterError, match=r"rows\[0\] holds 1 points for 2 chains"):
        chain_points([[spur.at(1.0, 0.1)]], plan, np.zeros((2, 2)))


def test_run_lanes_keeps_each_runs_series_as_run_does(unmodified):
    for located in (False, True):
        together = run_lanes(
            unmodified, SPEEDS[:5], 600.0, transient_periods=20, record_periods=3, steps=128,
            series_stride=5, locate_impacts=located,
        )  # fmt: skip
        for speed, lane in zip(SPEEDS[:5], together):
            alone = modelgen.run(
                unmodified, speed, 600.0, transient_periods=20, record_periods=3, steps=128,
                series_stride=5, locate_impacts=located,
            )  # fmt: skip
            assert lane.samples.shape == alone.samples.shape == (-(-3 * 128 // 5), 12)
            assert (
                np.array_equal(lane.samples, alone.samples) and lane.sample_interval == alone.sample_interval
            )


def test_a_sweep_with_series_runs_neighbours_of_one_step_count_as_lanes_and_equals_speed_by_speed(unmodified):
    """A sweep that keeps series (the reproduction's maps, for their harmonics) runs in lanes only
    neighbours that share the step rule's count, so every speed keeps its own count: the Dataset
    equals the speed-by-speed sweep's bit for bit. 600 and 700 rpm have counts of their own; from
    8000 rpm up the step rule's floor (800) is every speed's."""
    from modelgen.runtime.plan import RunPlan
    from modelgen.sweeps.chains import lane_batches

    speeds = np.concatenate([[600.0, 700.0], np.linspace(8000.0, 10000.0, 9)])
    steps = [modelgen.simulate.steps_per_period(unmodified, s) for s in speeds]
    assert steps[0] != steps[1] != steps[2] and len(set(steps[2:])) == 1
    width = lane_width(unmodified)
    batches = lane_batches([unmodified.at(s, 600.0) for s in speeds], width, RunPlan(), equal_steps=True)
    assert [indices for indices, _ in batches][:2] == [[0], [1]]
    for indices, count in batches:  # each batch: neighbours of one count, at most a call's lanes
        assert {steps[i] for i in indices} == {count} and len(indices) <= width
    common = dict(transient_periods=20, record_periods=4, series=("delta",), samples_per_period=16, workers=1)
    laned = modelgen.sweep(unmodified, speeds, 600.0, **common)
    plain = modelgen.sweep(unmodified, speeds, 600.0, lanes=False, **common)
    assert laned.attrs["lanes"] == width and plain.attrs["lanes"] == 1
    for name in ("poincare", "final_state", "steps_per_period", "delta_rms", "series", "series_dt"):
        assert np.array_equal(laned[name].values, plain[name].values, equal_nan=True), name
