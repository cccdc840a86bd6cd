"""Work and memory asked for by arguments (issue 20): every entry point estimates its steps, arrays,
Python-loop items and input-table work from its arguments and refuses in one line before any
allocation or loop; `limits=` reaches the workers' own runs; Limits checks its own fields; every
count in such a message is written in bounded width. Probes that could allocate or hang run in a
child process under an address-space limit and a timeout."""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import modelgen
from modelgen.analysis.basins import basins
from modelgen.analysis.regimes import regime_chart
from modelgen.analysis.resonance import campbell_crossings
from modelgen.errors import ParameterError, ResourceLimitError
from modelgen.fourier import FourierSeries
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, check_steps, count_text
from modelgen.sweeps import sweep_states
from tests.refusals import one_line

MEMORY_LIMIT = 4 * 1024**3  # bytes of address space for a probe: a regression fails, the machine does not
LONG_NUMBER = re.compile(r"\d{12,}")


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur")


def _child(code: str, *args: str, timeout: float = 60) -> subprocess.CompletedProcess:
    """Run `code` (Python) in a child limited to MEMORY_LIMIT bytes of address space and `timeout` s."""
    limit = f"import resource; resource.setrlimit(resource.RLIMIT_AS, ({MEMORY_LIMIT}, {MEMORY_LIMIT}))\n"
    return subprocess.run(
        [sys.executable, "-c", limit + textwrap.dedent(code), *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=os.environ.copy(),
    )


def _cli(*args: str) -> subprocess.CompletedProcess:
    return _child("import sys; from modelgen.cli import main; sys.exit(main(sys.argv[1:]))", *args)


def _one_line(result: subprocess.CompletedProcess, *words: str) -> str:
    err = one_line(result.returncode, result.stderr, *words)
    assert not LONG_NUMBER.search(err), err
    return err


# ---- Limits' own fields -----------------------------------------------------------------------


@pytest.mark.parametrize("field", ["max_steps", "max_array_bytes", "max_items"])
@pytest.mark.parametrize(
    "value",
    [math.nan, -1, 0, 2.5, True, False, "5", None, -math.inf, -(10**5000)],
    ids=["nan", "-1", "0", "2.5", "True", "False", "'5'", "None", "-inf", "-1e5000"],
)
def test_limits_refuse_their_own_bad_fields_by_name(field, value):
    with pytest.raises(ParameterError, match=f"Limits\\({field}=") as error:
        Limits(**{field: value})
    assert len(str(error.value)) < 200


def test_limits_accept_whole_numbers_and_inf_and_a_nan_cannot_disable_a_check():
    assert Limits(max_steps=1e10).max_steps == 10**10 and isinstance(Limits(max_steps=1e10).max_steps, int)
    assert Limits(max_array_bytes=np.int64(5)).max_array_bytes == 5
    unlimited = Limits(max_steps=math.inf, max_array_bytes=math.inf, max_items=math.inf)
    check_steps(10**400, "a run", unlimited)
    check_array(10**400, 8, "a table", unlimited)
    check_items(10**400, "a loop", unlimited)
    for check in (
        lambda: check_steps(math.nan, "a run"),
        lambda: check_array(math.nan, 8, "a table"),
        lambda: check_items(math.nan, "a loop"),
    ):
        with pytest.raises(ResourceLimitError):
            check()


# ---- counts in messages -----------------------------------------------------------------------


def test_counts_are_written_in_bounded_width():
    assert count_text(160) == "160" and count_text(4_000_000_000) == "4e+09"
    assert count_text(10**300) == "1e+300" and count_text(10**400) == "1e+400"
    assert count_text(10**5000 - 1) == "9.99e+4999" and count_text(-(10**5000)) == "-1e+5000"
    assert count_text(math.nan) == "nan" and count_text(2.5) == "2.5"
    with pytest.raises(ResourceLimitError) as error:  # a caller's text with a 300-digit count
        check_steps(10**5000, f"a flow over {10**300} mesh periods")
    assert "1e+300 mesh periods" in str(error.value) and "1e+5000 RK4 steps" in str(error.value)
    assert not LONG_NUMBER.search(str(error.value))


@pytest.mark.parametrize(
    "kwargs",
    [dict(transient_periods=10**300), dict(record_periods=10**300), dict(steps=10**300)],
    ids=["transient", "record", "steps"],
)
def test_a_run_refusing_a_300_digit_count_writes_it_in_a_few_characters(spur, kwargs):
    with pytest.raises(ResourceLimitError) as error:
        modelgen.run(spur, 1.0, 0.1, **kwargs)
    assert "1e+300" in str(error.value) and not LONG_NUMBER.search(str(error.value))
    assert len(str(error.value)) < 300


# ---- every entry point estimates its work before any allocation or loop -------------------------


def test_huge_grids_charts_branches_and_estimates_are_refused_before_any_work():
    # each probe would allocate GiBs or loop for hours; in a child with 4 GiB of address space
    code = """
        import time, numpy as np, modelgen
        from modelgen.analysis.lyapunov import lyapunov, lyapunov_speeds, lyapunov_exponent
        from modelgen.errors import ResourceLimitError
        spur = modelgen.load_model(model="spur")
        probes = {
            "basins": lambda: modelgen.basins(
                spur, 0.85, 0.1, grid={"delta": (-1, 1, 10000), "delta_dot": (-1, 1, 10000)}, workers=1),
            "basins axis": lambda: modelgen.basins(spur, 0.85, 0.1, grid={"delta": (-1, 1, 10**12)}, workers=1),
            "regimes": lambda: modelgen.regime_chart(
                spur, np.linspace(0.5, 1.5, 30000), np.linspace(0.05, 0.5, 30000), workers=1),
            "trace": lambda: modelgen.trace(spur, 0.1, (0.7, 1.0), sweep_points=10**9, workers=1),
            "branch": lambda: modelgen.continue_orbit(
                spur, modelgen.shoot(spur, 1.3, 0.1, [1.1, 0.0]), (1.2, 1.4), max_points=10**9),
            "lyapunov": lambda: lyapunov(spur, 0.5, 0.1, periods=10**9),
            "lyapunov_speeds": lambda: lyapunov_speeds(spur, [0.5, 1.3], 0.1, periods=10**9),
            "lyapunov_exponent": lambda: lyapunov_exponent(
                lambda t, x: -x, lambda t, x: -np.eye(1), [1.0], dt=0.1, steps=10**9),
            "sweep_states": lambda: modelgen.sweep_states(spur, 0.85, 0.1, np.zeros((2 * 10**7, 2)), workers=1),
        }
        for name, probe in probes.items():
            start = time.perf_counter()
            try:
                probe()
                print(f"{name}|ran")
            except ResourceLimitError as error:
                print(f"{name}|{time.perf_counter() - start:.2f}|{error}")
    """
    result = _child(code, timeout=90)
    assert result.returncode == 0, result.stderr[-3000:]
    lines = dict(line.split("|", 1) for line in result.stdout.strip().splitlines())
    expected = {
        "basins": "1e+08 runs",
        "basins axis": "1e+12",
        "regimes": "30000 loads x 30000 speeds",
        "trace": "1e+09 speeds",
        "branch": "1e+09 orbits",
        "lyapunov": "1e+09 periods",
        "lyapunov_speeds": "1e+09 periods",
        "lyapunov_exponent": "1e+09 RK4 steps",
        "sweep_states": "2e+07 initial states",
    }
    for name, words in expected.items():
        seconds, message = lines[name].split("|", 1)
        assert words in message and "limit" in message, (name, message)
        assert float(seconds) < 5, (name, seconds)  # refused before the work, not after
        assert not LONG_NUMBER.search(message), message


def test_the_cli_refuses_huge_basins_regimes_and_continuation_in_one_line(tmp_path):
    _one_line(
        _cli(
            "basins",
            "--model",
            "spur",
            "--rpm",
            "0.85",
            "--torque",
            "0.1",
            "--grid",
            "delta:-1:1:10000,delta_dot:-1:1:10000",
            "--out",
            str(tmp_path / "b"),
        ),
        "basin map",
        "max_items",
    )
    _one_line(
        _cli(
            "regimes",
            "--model",
            "spur",
            "--rpm",
            "0.5:1.5:30000",
            "--torque",
            "0.05:0.5:30000",
            "--out",
            str(tmp_path / "r"),
        ),
        "regime chart",
        "max_items",
    )
    _one_line(
        _cli(
            "continue",
            "--model",
            "spur",
            "--rpm",
            "0.7:1.0",
            "--torque",
            "0.1",
            "--points",
            "1000000000",
            "--out",
            str(tmp_path / "c"),
        ),
        "1e+09 speeds",
        "max_items",
    )
    _one_line(
        _cli("campbell", "--points", "100000000", "--out", str(tmp_path / "camp")),
        "--points 1e+08",
        "max_items",
    )


def test_an_input_table_of_many_harmonics_is_estimated_by_its_terms(spur, monkeypatch):
    # 20000 harmonics pass the step limit (6.4e6 steps for two periods), but tabulating them at
    # 2 x 3.2e6 phases is 1.3e11 evaluations: refused before the table is built
    many = (FourierSeries(1.0), FourierSeries(0.0, tuple(1e-6 for _ in range(20000))))
    monkeypatch.setattr(spur, "input_series", lambda: many)
    start = time.perf_counter()
    for call in (
        lambda: modelgen.run(spur, 1.0, 0.1, transient_periods=1, record_periods=1),
        lambda: modelgen.sweep(spur, [1.0, 1.1], 0.1, transient_periods=1, record_periods=1, workers=1),
    ):
        with pytest.raises(ResourceLimitError, match="input evaluations") as error:
            call()
        assert "20000 harmonic terms" in str(error.value)
    with pytest.raises(ResourceLimitError, match="Campbell diagram of 20000 mesh orders"):
        campbell_crossings(spur, (0.5, 2.5), limits=Limits(max_items=10_000))
    assert time.perf_counter() - start < 5


# ---- limits= reaches the workers ---------------------------------------------------------------


@pytest.fixture
def tight_default():
    """The default limits lowered below what the runs below need (the workers fork with it), so a
    run that does not receive the caller's limits is refused in the worker."""
    saved = DEFAULT_LIMITS.max_steps
    object.__setattr__(DEFAULT_LIMITS, "max_steps", 1000)
    yield Limits(max_steps=10**9)
    object.__setattr__(DEFAULT_LIMITS, "max_steps", saved)


def _analyses(limits):
    spur = modelgen.load_model(model="spur")
    run = dict(transient_periods=20, record_periods=4)
    grid = {"delta": (-2.0, 3.0, 5)}
    return {
        "sweep in lanes": lambda w: modelgen.sweep(
            spur, [0.8, 0.9, 1.3], 0.1, workers=w, limits=limits, **run
        ),
        "sweep speed by speed": lambda w: modelgen.sweep(
            spur, [0.8, 0.9, 1.3], 0.1, workers=w, lanes=False, limits=limits, **run
        ),
        "sweep both": lambda w: modelgen.sweep(
            spur, [0.8, 0.9], 0.1, direction="both", workers=w, limits=limits, **run
        ),
        "sweep_states": lambda w: [
            r.final_state.tolist()
            for r in sweep_states(spur, 0.85, 0.1, [[0, 0], [1, 0], [2, 0]], workers=w, limits=limits, **run)
        ],
        "sweep_variants": lambda w: modelgen.sweep_variants(
            [spur, modelgen.load_model(model="spur", overrides={"zeta": 0.1})],
            [0.8, 0.9],
            0.1,
            workers=w,
            limits=limits,
            **run,
        )[1],
        "basins": lambda w: basins(spur, 0.85, 0.1, grid=grid, workers=w, limits=limits, **run),
        "regimes": lambda w: regime_chart(spur, [0.5, 0.9], [0.05, 0.1], workers=w, limits=limits, **run),
    }


@pytest.mark.parametrize(
    "name",
    [
        "sweep in lanes",
        "sweep speed by speed",
        "sweep both",
        "sweep_states",
        "sweep_variants",
        "basins",
        "regimes",
    ],
)
def test_raised_limits_reach_the_workers_and_lowered_ones_refuse_alike(tight_default, name):
    raised = _analyses(tight_default)[name]
    one, two = raised(1), raised(2)  # the workers' own runs would refuse 20 x 160 steps by default
    if isinstance(one, list):
        assert one == two
    else:
        assert one.equals(two)
    for workers in (1, 2):  # the default (lowered here) and a lowered limit: refused alike, before any run
        with pytest.raises(ResourceLimitError, match="limit of 1000"):
            _analyses(DEFAULT_LIMITS)[name](workers)
        with pytest.raises(ResourceLimitError, match="limit of 500"):
            _analyses(Limits(max_steps=500))[name](workers)
