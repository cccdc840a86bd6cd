"""Shared fixtures. Every test session compiles into its own cache folder (or the one CI's docs build
filled from the same sources), so a stale user cache can neither hide nor cause a failure."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

try:
    import fcntl
except ImportError:  # not on Windows: there each worker that asks reproduces on its own
    fcntl = None


def _session_cache() -> str:
    """One compile cache per test run, shared by its pytest-xdist workers (the build's lock lets
    processes build into one folder at once), so each model compiles once per run, not per worker."""
    run = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    if run is None:
        return tempfile.mkdtemp(prefix="modelgen-test-cache-")
    path = os.path.join(tempfile.gettempdir(), f"modelgen-test-cache-{run}")
    os.makedirs(path, exist_ok=True)
    return path


# $MODELGEN_TEST_CACHE: a compile cache this run may start from (.ci/run passes the one its docs build
# filled minutes before from the same sources: every library is keyed by its source, flags and
# compiler and checksummed, so it cannot be stale; it spares the suite compiling them again)
_SESSION_CACHE = os.environ.get("MODELGEN_TEST_CACHE") or _session_cache()
os.environ["MODELGEN_CACHE_DIR"] = _SESSION_CACHE


@pytest.hookimpl(optionalhook=True)  # known only where pytest-xdist is loaded
def pytest_xdist_auto_num_workers(config) -> int:
    """`-n auto`: one worker more than the cores, at most 4. Much of the suite waits on a compiler
    or a child process, so a third worker fills the gaps: measured on the 2-core VM, 251 s with
    two workers against 237 s with three."""
    return min(4, (os.cpu_count() or 1) + 1)


def quick_reproduction() -> Path:
    """The folder of one `modelgen reproduce --quick` per test run: MODELGEN_REPRODUCE_QUICK's (the
    one `.ci/run`'s docs build wrote), or run once by the first of the run's pytest-xdist workers to
    ask (the docs site's build and the reproduction's own test), the others waiting on its lock, so
    the README's test command reproduces once, not twice at once on two cores."""
    given = os.environ.get("MODELGEN_REPRODUCE_QUICK")
    if given:
        assert (Path(given) / "report.md").exists(), f"MODELGEN_REPRODUCE_QUICK={given} holds no report.md"
        return Path(given)
    run = os.environ.get("PYTEST_XDIST_TESTRUNUID") or f"solo-{os.getpid()}"
    folder = Path(tempfile.gettempdir()) / f"modelgen-test-reproduce-{run}"
    with open(f"{folder}.lock", "w") as lock:
        if fcntl is not None:
            fcntl.flock(lock, fcntl.LOCK_EX)
        if not (folder / "report.md").exists():
            from modelgen.cli import main

            draft = Path(tempfile.mkdtemp(prefix=f"{folder.name}-", dir=folder.parent))
            assert main(["reproduce", "--quick", "--out", str(draft)]) == 0
            draft.rename(folder)  # whole or not at all: a worker that finds it finds every file
    return folder


def long_checks() -> bool:
    """MODELGEN_LONG=1 runs the long version of tests marked slow; CI runs the short one."""
    return os.environ.get("MODELGEN_LONG") == "1"


@pytest.fixture(scope="session")
def reference_model():
    import modelgen

    return modelgen.load_model(backend="c")


@pytest.fixture(scope="session")
def derived():
    from modelgen.derive import derive
    from modelgen.modelfile.loader import load_model_file
    from modelgen.models.facegear import MODEL_FILE

    return derive(load_model_file(MODEL_FILE))
