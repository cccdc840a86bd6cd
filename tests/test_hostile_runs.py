"""Hostile and careless run requests (issue 12, classes 1, 8 and 9): each is refused in one line
with exit code 2 and the words that name the culprit, before any work; nothing eats the machine;
without a compiler every command still runs, slower, saying so once."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import modelgen
from modelgen.analysis.dynamic_factor import dynamic_factor_map
from modelgen.orbits.floquet import parametric_chart
from modelgen.orbits.continuation import continue_orbit, trace
from modelgen.orbits.shooting import shoot
from modelgen.errors import GeneratedFilesError, ParameterError, PathError, ResourceLimitError
from modelgen.limits import Limits
from modelgen.simulate import run
from tests.refusals import one_line

MEMORY_LIMIT = 4 * 1024**3  # bytes of address space for a probe: a regression fails, the machine does not


def _cli(*args: str, env: dict | None = None, memory: int | None = MEMORY_LIMIT, timeout: float = 120):
    """Run `modelgen ARGS` in a child limited to `memory` bytes of address space and `timeout` s."""
    limit = (
        ""
        if memory is None
        else (f"import resource; resource.setrlimit(resource.RLIMIT_AS, ({memory}, {memory})); ")
    )
    code = f"{limit}import sys; from modelgen.cli import main; sys.exit(main({list(args)!r}))"
    return subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=timeout,
        env={**os.environ, **(env or {})},
    )


def _refused(result, *words: str) -> str:
    return one_line(result.returncode, result.stderr, *words)


# ---- class 1: resource exhaustion ------------------------------------------------------------


def test_a_crawling_speed_is_refused_by_its_step_count_before_any_allocation(tmp_path):
    # 1e-3 rpm: ~1e9 steps per mesh period, 25 periods; it used to take the whole machine
    _refused(
        _cli(
            "simulate",
            "--rpm",
            "1e-3",
            "--torque",
            "600",
            "--transient",
            "20",
            "--record",
            "5",
            "--out",
            str(tmp_path),
        ),
        "RK4 steps",
        "limit",
        "max_steps",
    )


def test_run_chart_and_dynamic_factor_refuse_what_exceeds_the_limits():
    model = modelgen.load_model(case="unmodified", backend="c")
    with pytest.raises(ResourceLimitError, match="RK4 steps"):
        run(model, 1e-3, 600.0, transient_periods=20, record_periods=5)
    with pytest.raises(ResourceLimitError, match="GiB"):  # the series of every sample
        run(
            model,
            100.0,
            600.0,
            transient_periods=0,
            record_periods=100,
            series_stride=1,
            limits=Limits(max_array_bytes=10 * 1024**2),
        )
    with pytest.raises(ResourceLimitError, match="parametric chart"):
        parametric_chart(model, [1.0, 2.0], np.linspace(0, 3, 31))
    with pytest.raises(ResourceLimitError, match="dynamic-factor map"):
        dynamic_factor_map(model, [1e-2, 3000.0], 600.0)
    # raised limits let the same request through
    r = run(model, 3000.0, 600.0, transient_periods=1, record_periods=1, limits=Limits(max_steps=10**12))
    assert not r.diverged


def test_a_huge_speed_grid_is_refused_before_it_is_allocated(tmp_path):
    _refused(
        _cli("sweep", "--rpm", "100:200:1e9", "--torque", "600", "--out", str(tmp_path / "s.nc")),
        "'100:200:1e9'",
        "1e+09 speeds",
        "GiB",
    )
    model = modelgen.load_model(backend="c")
    with pytest.raises(ResourceLimitError, match="Poincaré points"):
        modelgen.sweep(
            model,
            np.linspace(100, 200, 1000),
            600.0,
            record_periods=10,
            direction="both",
            limits=Limits(max_array_bytes=1024**2),
        )
    with pytest.raises(
        ResourceLimitError, match="RK4 steps"
    ):  # its slowest speed's run, before any is started
        modelgen.sweep(model, [1e-3, 100.0], 600.0, transient_periods=20, record_periods=5)


def test_bad_step_and_stride_arguments_are_refused():
    model = modelgen.load_model(backend="c")
    for kwargs, word in (
        (dict(steps=1), "steps"),
        (dict(steps=2.5), "steps"),
        (dict(series_stride=-1), "series_stride"),
        (dict(method="euler"), "method"),
    ):
        with pytest.raises(ParameterError, match=word):
            run(model, 3000.0, 600.0, transient_periods=1, record_periods=1, **kwargs)


# ---- class 8: no compiler ---------------------------------------------------------------------


def test_without_a_compiler_runs_shooting_and_continuation_go_through_casadi():
    spur = modelgen.load_model(model="spur", backend="casadi")
    r = run(spur, 1.3, 0.1, transient_periods=20, record_periods=2)  # default method: cvodes here
    assert r.method == "cvodes" and not r.diverged
    with pytest.warns(RuntimeWarning, match="runs as 'cvodes'"):  # an explicit rk4 falls back, saying so
        import modelgen.runtime.plan as plan

        plan._warned_fallback = False
        r2 = run(spur, 1.3, 0.1, transient_periods=20, record_periods=2, method="rk4", locate_impacts=True)
    assert r2.method == "cvodes" and np.allclose(r2.poincare, r.poincare)
    orbit = shoot(spur, 1.3, 0.1, r.final_state)
    branch = continue_orbit(spur, orbit, (1.25, 1.35), max_points=30)
    assert len(branch.rpm) >= 2 and np.all(branch.stable)


def test_without_a_compiler_the_commands_run_and_say_so_once(tmp_path):
    env = {"CC": "/nonexistent/cc", "MODELGEN_CACHE_DIR": str(tmp_path / "cache")}
    result = _cli(
        "simulate",
        "--model",
        "spur",
        "--rpm",
        "1.3",
        "--torque",
        "0.1",
        "--transient",
        "10",
        "--record",
        "2",
        "--out",
        str(tmp_path),
        env=env,
        memory=None,
    )
    assert result.returncode == 0, result.stderr
    assert result.stderr.count("CasADi") == 1 and "Traceback" not in result.stderr
    result = _cli(
        "sweep",
        "--model",
        "spur",
        "--rpm",
        "1.2:1.3:3",
        "--torque",
        "0.1",
        "--transient",
        "10",
        "--record",
        "2",
        "--workers",
        "1",
        "--out",
        str(tmp_path / "s.nc"),
        env=env,
        memory=None,
    )
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    import xarray as xr

    with xr.open_dataset(tmp_path / "s.nc") as ds:  # the Dataset says how it was computed
        assert ds.attrs["method"] == "cvodes"
    result = _cli(
        "continue",
        "--model",
        "spur",
        "--torque",
        "0.1",
        "--rpm",
        "1.25:1.35",
        "--points",
        "3",
        "--transient",
        "10",
        "--record",
        "4",
        "--workers",
        "1",
        "--out",
        str(tmp_path / "c"),
        env=env,
        memory=None,
    )
    assert result.returncode == 0, result.stderr
    assert result.stderr.count("CasADi") == 1 and "Traceback" not in result.stderr
    assert (tmp_path / "c" / "branches.csv").is_file()


def test_a_model_name_that_is_a_path_is_refused():
    for name in ("", "spur..", "spur; rm"):  # not a shipped model's name
        with pytest.raises(
            GeneratedFilesError, match="is refused: a generated model's name is an identifier"
        ):
            modelgen.load_model(model=name)
    for name in ("../../etc", "a/b", "/"):  # a folder, but not a generated model's
        with pytest.raises(GeneratedFilesError, match="is refused: no model.json in that folder"):
            modelgen.load_model(model=name)


# ---- class 9: internal errors leak ------------------------------------------------------------


def test_chart_names_a_bogus_or_constant_input(tmp_path):
    _refused(
        _cli("chart", "--input", "bogus", "--rpm", "5000:6000:3", "--out", str(tmp_path)),
        "'bogus'",
        "k_m, r_m, eta",
    )
    _refused(
        _cli("chart", "--model", "spur", "--input", "k_m", "--rpm", "0.5:1:3", "--out", str(tmp_path)),
        "'k_m'",
        "spur",
        "k, e",
    )
    # without --input the chart scales the model's mesh stiffness: the spur's is constant
    _refused(
        _cli("chart", "--model", "spur", "--rpm", "0.5:1:3", "--out", str(tmp_path)), "input 'k'", "constant"
    )
    _refused(
        _cli("chart", "--case", "1", "--rpm", "5000:6000:3", "--out", str(tmp_path)), "'k_m'", "constant"
    )
    spur = modelgen.load_model(model="spur", backend="c")
    with pytest.raises(ParameterError, match="constant"):
        parametric_chart(spur, [0.5, 1.0], [0.0, 1.0], stiffness_input="k")


@pytest.mark.parametrize(
    "override, word",
    [
        ({"m_p": 1e-300}, "'m_p'"),
        ({"m_p": 1e300}, "'m_p'"),
        ({"J_g": 1e-20}, "'J_g'"),
        ({"k_0": 1e30}, "'k_0'"),
        ({"half_backlash": 1.0}, "'half_backlash'"),
    ],
)
def test_meaningless_physical_values_are_refused_by_name(override, word):
    with pytest.raises(ParameterError, match=word) as info:
        modelgen.load_model(overrides=override)
    assert "plausible range" in str(info.value)


@pytest.mark.parametrize(
    "line, word",
    [
        ("m_p = 1e-300", "'m_p' = 1e-300"),
        ("J_g = 1e300", "'J_g' = 1e+300"),
        ("half_backlash = 1.0", "'half_backlash' = 1.0"),
    ],
)
def test_meaningless_values_in_a_parameter_file_are_one_line_at_the_command(tmp_path, line, word):
    path = tmp_path / "bad.toml"
    path.write_text(f"[system]\n{line}\n")
    _refused(_cli("modes", "--params", str(path)), word, "plausible range")


def test_a_float_case_and_a_negative_speed_tolerance_are_refused(tmp_path):
    with pytest.raises(ParameterError, match="case 1.0"):
        modelgen.load_model(case=1.0)
    model = modelgen.load_model(backend="c")
    with pytest.raises(ParameterError, match="speed_tol"):
        trace(model, 600.0, (5500.0, 5600.0), speed_tol=-1.0)
    _refused(
        _cli(
            "continue",
            "--torque",
            "600",
            "--rpm",
            "5500:5600",
            "--speed-tol",
            "-1",
            "--points",
            "3",
            "--out",
            str(tmp_path),
        ),
        "speed_tol = -1.0",
    )


def test_a_parameter_file_that_is_a_directory_is_refused_by_the_library_too(tmp_path):
    with pytest.raises(PathError, match="is a folder"):
        modelgen.load_model(params=tmp_path)
    with pytest.raises(PathError, match="is a folder"):
        modelgen.load_model(model="spur", params=tmp_path)
