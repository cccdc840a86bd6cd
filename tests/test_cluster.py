"""Every ensemble analysis on a Dask cluster: a LocalCluster of two worker processes gives the
numbers of the local run bit for bit (basins, regime charts, variants, Lyapunov exponents,
calibrate's scoring), and every command with --workers takes --scheduler, refused when it is not
an address."""

from __future__ import annotations

import os

import numpy as np
import pytest
import xarray as xr

import modelgen
from modelgen.analysis.lyapunov import lyapunov_speeds
from modelgen.cli import main
from tests.refusals import captured, exit_code

distributed = pytest.importorskip("distributed")  # a test extra

pytestmark = pytest.mark.xdist_group("local-cluster")


@pytest.fixture(scope="module")
def scheduler():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        yield cluster.scheduler_address


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur")


def test_basins_on_a_cluster_equal_the_local_map(spur, scheduler):
    options = dict(grid={"delta": (-2.0, 3.0, 5), "delta_dot": (-1.5, 1.5, 4)}, record_periods=16)
    local = modelgen.basins(spur, 0.85, 0.1, workers=1, **options)
    remote = modelgen.basins(spur, 0.85, 0.1, scheduler=scheduler, **options)
    xr.testing.assert_identical(local, remote)


def test_a_regime_chart_on_a_cluster_equals_the_local_chart(spur, scheduler):
    options = dict(record_periods=16, transient_periods=100)
    local = modelgen.regime_chart(spur, [0.5, 0.9, 1.3], [0.05, 0.1], workers=1, **options)
    remote = modelgen.regime_chart(spur, [0.5, 0.9, 1.3], [0.05, 0.1], scheduler=scheduler, **options)
    xr.testing.assert_identical(local, remote)


def test_variants_on_a_cluster_equal_the_local_sweeps(scheduler):
    variants = [modelgen.load_model(model="spur", overrides={"zeta": z}) for z in (0.02, 0.1)]
    options = dict(transient_periods=100, record_periods=4)
    local = modelgen.sweep_variants(variants, [0.8, 0.9, 1.0], 0.1, workers=1, **options)
    remote = modelgen.sweep_variants(variants, [0.8, 0.9, 1.0], 0.1, scheduler=scheduler, **options)
    for a, b in zip(local, remote):
        xr.testing.assert_identical(a, b)


def test_lyapunov_exponents_on_a_cluster_equal_the_local_ones(spur, scheduler):
    options = dict(transient_periods=50, periods=20)
    local = lyapunov_speeds(spur, [0.5, 0.9, 1.3], 0.1, **options)
    remote = lyapunov_speeds(spur, [0.5, 0.9, 1.3], 0.1, scheduler=scheduler, **options)
    assert remote == local


def test_calibrates_scoring_on_a_cluster_equals_the_local_scores(scheduler):
    from modelgen.models.facegear.calibration import REFERENCE, score_many

    choices = [dict(REFERENCE, half_backlash=20e-6)]
    options = dict(speeds=2, transient=10, record=2)
    local = score_many(choices, workers=1, **options)
    remote = score_many(choices, scheduler=scheduler, **options)
    assert [c.shown for c in remote] == [c.shown for c in local]
    assert [c.score for c in remote] == [c.score for c in local]


@pytest.mark.parametrize("command", ["sweep", "basins", "regimes", "continue", "calibrate", "reproduce"])
def test_every_command_with_workers_takes_a_scheduler_and_refuses_a_bad_one(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    assert "--scheduler ADDRESS" in capsys.readouterr().out
    code = exit_code(main, [command, "--scheduler", "bogus"])
    captured(capsys, code, "--scheduler", "scheduler 'bogus' is refused", "tcp://host:port")


def test_a_bad_scheduler_is_refused_before_any_work(spur):
    from modelgen.errors import ClusterError

    for call in (
        lambda: modelgen.basins(spur, 0.85, 0.1, grid={"delta": (0.0, 1.0, 2)}, scheduler="bogus"),
        lambda: modelgen.regime_chart(spur, [0.9], [0.1], scheduler="host-without-port"),
        lambda: lyapunov_speeds(spur, [0.9], 0.1, scheduler="tcp://h:0"),
    ):
        with pytest.raises(ClusterError, match="is refused"):
            call()
    assert np.isfinite(spur.params["zeta"])


def test_a_worker_elsewhere_runs_a_users_model_folder_it_cannot_see(tmp_path):
    """A worker in another working directory, with another compile cache, and no access to the
    client's model folder (moved away once the client loaded it) runs that model from the folder
    the recipe carries, built through its own cache: the sweep equals the local one bit for bit."""
    import shutil
    import subprocess
    import sys

    from modelgen.resources import generated_dir

    folder = tmp_path / "mine" / "spur"
    shutil.copytree(generated_dir() / "spur", folder)
    model = modelgen.load_model(model=str(folder))
    options = dict(transient_periods=100, record_periods=4)
    local = modelgen.sweep(model, [0.8, 0.9, 1.0], 0.1, workers=1, **options)
    folder.rename(tmp_path / "mine" / "hidden")  # the worker cannot see it now
    elsewhere, cache = tmp_path / "elsewhere", tmp_path / "worker-cache"
    elsewhere.mkdir()
    with distributed.LocalCluster(n_workers=0, dashboard_address=None) as cluster:
        env = {**os.environ, "MODELGEN_CACHE_DIR": str(cache)}
        worker = subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", cluster.scheduler_address,
             "--nthreads", "1", "--no-dashboard"],
            cwd=elsewhere, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )  # fmt: skip
        try:
            with distributed.Client(cluster.scheduler_address) as client:
                client.wait_for_workers(1, timeout=60)
            remote = modelgen.sweep(
                model, [0.8, 0.9, 1.0], 0.1, scheduler=cluster.scheduler_address, **options
            )
        finally:
            worker.terminate()
            worker.wait(timeout=30)
    xr.testing.assert_identical(local, remote)
    built = list((cache / "models").glob("spur-*/spur/model.json"))
    assert len(built) == 1 and list(cache.glob("spur-*.so")), (
        "the worker built the carried model in its own cache"
    )


def test_a_worker_that_would_compute_other_numbers_is_refused_by_name(spur, scheduler, monkeypatch):
    from modelgen import execute
    from modelgen.errors import ClusterError

    real = execute.identity
    monkeypatch.setattr(execute, "identity", lambda model: {**real(model), "sympy": "0.0-this-process"})
    with pytest.raises(
        ClusterError, match=r"worker tcp://[^ ]+ is refused: it would compute other numbers \(sympy "
    ):
        modelgen.basins(spur, 0.85, 0.1, grid={"delta": (0.0, 1.0, 2)}, record_periods=4, scheduler=scheduler)


def _dies_once(model, k: int, marker: str) -> tuple[int, str]:
    """The first call ends its worker's process (as a machine lost mid-run); every other returns."""
    if k == 2 and not os.path.exists(marker):
        open(marker, "w").close()
        os._exit(1)
    return k, model.name


def test_a_worker_lost_mid_run_costs_its_task_not_the_run(spur, scheduler, tmp_path):
    from modelgen.execute import Executor

    with Executor(spur, None, scheduler) as executor:
        done = executor.gather(_dies_once, [(k, str(tmp_path / "died")) for k in range(6)])
    assert (tmp_path / "died").exists()  # a worker did die
    assert done == [(k, "spur") for k in range(6)]  # its task ran again elsewhere


def _always_dies(model, k: int) -> int:
    os._exit(1)


def test_a_task_whose_workers_keep_dying_is_named(spur):
    import dask

    from modelgen.errors import ClusterError
    from modelgen.execute import Executor

    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        with distributed.LocalCluster(n_workers=1, threads_per_worker=1, dashboard_address=None) as cluster:
            with pytest.raises(
                ClusterError, match=r"task 1 of 1 failed on tcp://.*every worker it ran on died"
            ):
                with Executor(spur, None, cluster.scheduler_address) as executor:
                    executor.gather(_always_dies, [(0,)])


class _Stop(Exception):
    pass


def test_a_sweep_stopped_on_a_cluster_resumes_from_its_store(spur, scheduler, tmp_path):
    store = tmp_path / "sweep.nc"
    speeds = np.linspace(0.5, 1.5, 24)
    options = dict(transient_periods=50, record_periods=4, lanes=False)
    seen = []

    def stop(count: int) -> None:
        seen.append(count)
        if sum(seen) >= 6:
            raise _Stop  # as a client that dies mid-run: the finished speeds are in the store

    with pytest.raises(_Stop):
        modelgen.sweep(spur, speeds, 0.1, scheduler=scheduler, store=store, progress=stop, **options)
    finished = len(list((tmp_path / "sweep.nc.partial").glob("*.npz")))
    assert 6 <= finished < 24 and not store.exists()
    count = []
    resumed = modelgen.sweep(
        spur, speeds, 0.1, scheduler=scheduler, store=store, progress=count.append, **options
    )
    assert count[0] == finished  # the stored speeds were not run again
    whole = modelgen.sweep(spur, speeds, 0.1, workers=1, **options)
    for name in ("poincare", "final_state", "delta_rms", "force_max", "separation_periods"):
        assert np.array_equal(resumed[name].values, whole[name].values), name
