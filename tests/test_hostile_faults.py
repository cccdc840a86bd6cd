"""Faults, issue 20: two sweeps on one store, a full disk or a symbolic link loop under the compile
cache, compilers that lie or hang, a finished store with a byte changed, a folder planted in a store.

Each case asserts what a user sees: one line that names the culprit and what happened (exit code 2
on the CLI, a ModelgenError in the API), or for the compiler the CasADi fallback, said once.
"""

import errno
import os
import signal
import stat
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import modelgen
from modelgen import build, runtime
from modelgen.cli import main
from modelgen.errors import BuildError, PathError, StoreError, StoreWarning
from modelgen.resources import generated_dir
from modelgen.sweeps import sweep
from tests.refusals import captured

ROOT = Path(__file__).resolve().parent.parent
SOURCE = (generated_dir() / "facegear" / "facegear.c").read_text()
HEADERS = {"facegear.h": (generated_dir() / "facegear" / "facegear.h").read_text()}  # the source includes it
SMALL = (generated_dir() / "spur" / "spur.c").read_text()  # the quickest to compile
SMALL_HEADERS = {"spur.h": (generated_dir() / "spur" / "spur.h").read_text()}
SPEEDS = np.linspace(6000.0, 7500.0, 6)
RUN = dict(transient_periods=10, record_periods=3, workers=1, lanes=False)  # speed by speed: a file each


_one_line_error = captured  # (capsys, code, *words)


def _flip_a_byte(path: Path) -> None:
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    path.write_bytes(bytes(data))


def _no_space(*args, **kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def _alive(pid: int) -> bool:
    """Whether process `pid` still runs (a zombie waiting for its reaper does not)."""
    try:
        return (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.fixture(scope="module")
def model():
    return modelgen.load_model(case=1, backend="c")


@pytest.fixture(scope="module")
def whole(model):
    return sweep(model, SPEEDS, 600.0, **RUN)


def _interrupted(model, store: Path, after: int = 3) -> Path:
    """A store left by Ctrl-C after `after` speeds: its .partial folder."""
    seen = []

    def progress(count):
        seen.append(count)
        if sum(seen) >= after:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep(model, SPEEDS, 600.0, store=store, progress=progress, **RUN)
    return store.with_name(store.name + ".partial")


# ---- 1. two sweeps writing one store ----------------------------------------------------------

CLI_SWEEP = [
    "sweep",
    "--torque",
    "600",
    "--rpm",
    ",".join(f"{s:g}" for s in SPEEDS),
    "--transient",
    "10",
    "--record",
    "3",
    "--workers",
    "1",
    "--case",
    "1",
    "--no-lanes",
]
# a sweep that saves its first speed and then waits (as a long sweep would), holding its store
HOLDER = """
import sys, time
import numpy as np
import modelgen
from modelgen.sweeps import sweep
model = modelgen.load_model(case=1, backend="c")
sweep(model, np.linspace(6000.0, 7500.0, 6), 600.0, store=sys.argv[1], progress=lambda n: time.sleep(300),
      transient_periods=10, record_periods=3, workers=1, lanes=False)
"""


def test_a_second_sweep_on_a_store_being_written_is_refused_and_resumes_once_the_first_died(
    model, whole, tmp_path, capsys
):
    store = tmp_path / "s.nc"
    partial = tmp_path / "s.nc.partial"
    first = subprocess.Popen(
        [sys.executable, "-c", HOLDER, str(store)],
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.time() + 60
        while time.time() < deadline and not list(partial.glob("*.npz")):
            assert first.poll() is None, first.stderr.read()
            time.sleep(0.02)
        # the CLI: one line naming the store and the writer; the API: a StoreError
        _one_line_error(
            capsys,
            main([*CLI_SWEEP, "--out", str(store)]),
            f"store {store} is refused: another sweep (process {first.pid}) is writing it",
        )
        with pytest.raises(StoreError, match=f"store {store} is refused: another sweep .* is writing it"):
            sweep(model, SPEEDS, 600.0, store=store, **RUN)
        assert first.poll() is None and sorted(p.name for p in partial.iterdir()) == [
            "fingerprint",
            "independent-000000.npz",
            "lock",
        ]  # the first sweep's files untouched
        first.send_signal(signal.SIGKILL)  # the system drops a dead process's lock
        first.wait(10)
    finally:
        first.kill()
        first.wait(10)
    count = []
    resumed = sweep(model, SPEEDS, 600.0, store=store, progress=count.append, **RUN)
    assert count[0] == 1 and not partial.exists()
    for name in ("poincare", "final_state", "delta_rms", "separation_periods"):
        assert np.array_equal(resumed[name].values, whole[name].values), name
    # and once finished, the same sweep reads the store (no lock, no work)
    count.clear()
    again = sweep(model, SPEEDS, 600.0, store=store, progress=count.append, **RUN)
    assert count == [] and np.array_equal(again["poincare"].values, whole["poincare"].values)


def test_a_second_sweep_of_the_same_process_is_refused_too_and_the_lock_goes_with_the_sweep(
    model, whole, tmp_path, monkeypatch
):
    store = tmp_path / "s.nc"
    refused = []

    def progress(count):  # while the first sweep runs, a second one (another thread) on its store
        if not refused:
            outcome = []

            def second():
                try:
                    sweep(model, SPEEDS, 600.0, store=store, **RUN)
                except StoreError as exc:
                    outcome.append(str(exc))

            thread = threading.Thread(target=second)
            thread.start()
            thread.join(60)
            refused.extend(outcome or ["not refused"])

    done = sweep(model, SPEEDS, 600.0, store=store, progress=progress, **RUN)
    assert refused == [
        f"store {store} is refused: another sweep (this process) is writing it; wait for it to finish "
        "(then this sweep reads its result) or choose another store path"
    ]
    assert np.array_equal(done["poincare"].values, whole["poincare"].values)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.nc"]  # the lock file went with the folder
    # a sweep that fails (a full disk) lets go of its lock as well: the next one runs
    other = tmp_path / "t.nc"
    with monkeypatch.context() as patched:
        patched.setattr(os, "fsync", _no_space)
        with pytest.raises(PathError, match=r"t\.nc\.partial.* cannot be written: no space left on device"):
            sweep(model, SPEEDS, 600.0, store=other, **RUN)
    assert np.array_equal(sweep(model, SPEEDS, 600.0, store=other, **RUN)["poincare"], whole["poincare"])


# ---- 2. the compile cache: a full disk, a symbolic link loop ----------------------------------


@pytest.mark.parametrize("where", ["source", "checksum", "load-copy"])
def test_a_full_disk_under_the_cache_is_one_build_error_and_models_run_through_casadi(
    where, tmp_path, monkeypatch
):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path))
    name, source, headers = (
        ("spur", SMALL, SMALL_HEADERS) if where == "checksum" else ("facegear", SOURCE, HEADERS)
    )
    if where == "source":  # the C source cannot be written
        monkeypatch.setattr(Path, "write_text", _no_space)
        words = f"building facegear in the compile cache {tmp_path} failed: no space left on device"
    elif where == "checksum":  # the compiler could write, the checksum beside the library cannot
        monkeypatch.setattr(os, "fsync", _no_space)
        words = f"building spur in the compile cache {tmp_path} failed: {tmp_path}"
    else:  # built, but no private copy to load can be made (mkstemp is the process's own: build first,
        # so the cache folder's writability probe, which uses it too, is not what fails)
        built = build.build(source, name, headers)
        monkeypatch.setattr(build.tempfile, "mkstemp", _no_space)
        words = "no private copy could be made (no space left on device)"
    with pytest.raises(BuildError, match="no space left on device") as caught:
        build.load(built if where == "load-copy" else build.build(source, name, headers))
    assert words in str(caught.value) and "\n" not in str(caught.value)
    if where == "checksum":
        return  # a BuildError as the others: the fallback is shown by them (without a second compile)
    monkeypatch.setattr(runtime, "_warned_no_compiler", False)
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        first, second = modelgen.load_model(), modelgen.load_model(case=3)
    assert first.backend.name == second.backend.name == "casadi"
    messages = [str(w.message) for w in said if "CasADi" in str(w.message)]
    assert len(messages) == 1 and "no space left on device" in messages[0]


@pytest.mark.parametrize("case", ["loop", "under-loop", "dangling"])
def test_a_cache_folder_behind_a_bad_symbolic_link_is_refused_in_one_line(
    case, tmp_path, capsys, monkeypatch
):
    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    (tmp_path / "d").symlink_to(tmp_path / "nowhere")
    cache, reason = {
        "loop": (tmp_path / "a", "it passes through a symbolic link loop"),
        "under-loop": (tmp_path / "a" / "cache", "it passes through a symbolic link loop"),
        "dangling": (tmp_path / "d" / "cache", f"{tmp_path / 'd'} is a symbolic link that leads nowhere"),
    }[case]
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(cache))
    _one_line_error(
        capsys, main(["modes"]), f"MODELGEN_CACHE_DIR {cache} is refused: {reason}", "writable folder"
    )
    with pytest.raises(PathError, match="symbolic link"):
        build.build(SOURCE, "facegear", HEADERS)


@pytest.mark.parametrize("name", ["library", "checksum"])
def test_a_symbolic_link_loop_planted_in_the_cache_is_replaced_by_a_good_build(name, tmp_path, monkeypatch):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path))
    library = build.library_path(SMALL, "spur", SMALL_HEADERS)
    planted = library if name == "library" else library.with_name(library.name + ".sha256")
    if name == "checksum":
        build.build(SMALL, "spur", SMALL_HEADERS)
        planted.unlink()
    planted.symlink_to(planted)  # a link to itself
    assert build.build(SMALL, "spur", SMALL_HEADERS) == library
    assert build.load(library).spur_rhs and not planted.is_symlink()


# ---- 3. compilers that lie, hang, or cannot be split ------------------------------------------


def _fake_compiler(folder: Path, body: str) -> Path:
    """An executable `CC` that answers --version and does `body` when asked to compile."""
    script = folder / "fake-cc"
    script.write_text(f'#!/bin/sh\nif [ "$1" = --version ]; then echo fake-cc 1.0; exit 0; fi\n{body}\n')
    script.chmod(script.stat().st_mode | stat.S_IXUSR)
    return script


@pytest.mark.parametrize(
    ("case", "words"),
    [
        ("no-output", "exited 0 but wrote no library"),
        ("empty-output", "exited 0 but wrote no library"),
        ("no-library", "loading"),
        ("unterminated-quote", "is refused: No closing quotation"),
        ("blank", "it names no compiler"),
        ("never-returns", "did not finish in 0.5 s and was stopped (modelgen.build.COMPILE_TIMEOUT"),
        ("version-never-returns", "did not finish in 0.5 s and was stopped (modelgen.build.VERSION_TIMEOUT"),
    ],
    ids=[
        "no-output",
        "empty-output",
        "no-library",
        "unterminated-quote",
        "blank",
        "never-returns",
        "version-never-returns",
    ],
)
def test_a_compiler_that_lies_hangs_or_cannot_be_split_is_a_build_error_and_casadi_takes_over(
    case, words, tmp_path, monkeypatch
):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(build, "COMPILE_TIMEOUT", 0.5)
    monkeypatch.setattr(build, "VERSION_TIMEOUT", 0.5)
    pids = tmp_path / "pids"
    output = 'while [ "$1" != -o ]; do shift; done; '
    bodies = {  # what each fake compiler does when asked to compile
        "no-output": "exit 0",
        "empty-output": output + ': > "$2"',
        "no-library": output + 'echo "not a library" > "$2"',
        # a child of the compiler holds its pipes: the whole group must go, or the wait hangs
        "never-returns": f"sleep 300 & echo $! > {pids}; wait",
    }
    cc = {"unterminated-quote": "gcc -DNAME='x", "blank": "   "}.get(case)
    if case in bodies:
        cc = str(_fake_compiler(tmp_path, bodies[case]))
    if case == "version-never-returns":
        cc = str(tmp_path / "slow-cc")
        Path(cc).write_text(f"#!/bin/sh\nsleep 300 & echo $! > {pids}; wait\n")
        Path(cc).chmod(0o755)
    monkeypatch.setenv("CC", cc)
    started = time.time()
    with pytest.raises(BuildError) as caught:
        build.load(build.build(SOURCE, "facegear", HEADERS))
    message = str(caught.value)
    assert words in message and time.time() - started < 10, message
    if case not in ("unterminated-quote", "blank"):
        assert "fake-cc" in message or "slow-cc" in message or "loading" in message
    if pids.exists():  # the compiler's own child was stopped with it
        pid = int(pids.read_text())
        deadline = time.time() + 5
        while _alive(pid) and time.time() < deadline:
            time.sleep(0.05)
        assert not _alive(pid)
    monkeypatch.setattr(runtime, "_warned_no_compiler", False)
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        assert modelgen.load_model().backend.name == "casadi"
    messages = [str(w.message) for w in said if "CasADi" in str(w.message)]
    assert len(messages) == 1 and words in messages[0], messages


def test_a_compiler_that_cannot_be_split_still_lets_the_cli_run_and_says_why_once(
    capsys, monkeypatch, tmp_path
):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("CC", 'gcc "-O2')
    monkeypatch.setattr(runtime, "_warned_no_compiler", False)
    assert main(["modes"]) == 0
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err and err.count("\n") == 0, err
    assert "runs through CasADi" in err or "run through CasADi" in err
    assert """CC='gcc "-O2' is refused: No closing quotation""" in err


# ---- 4. a finished store with a byte changed --------------------------------------------------


def test_a_finished_store_carries_its_checksum_and_a_changed_byte_is_computed_again(model, whole, tmp_path):
    store = tmp_path / "s.nc"
    sweep(model, SPEEDS, 600.0, store=store, **RUN)
    assert len(xr.load_dataset(store, engine="scipy").attrs["file_sha256"]) == 64
    copy = tmp_path / "elsewhere" / "copy.nc"  # the checksum is inside: a copied store verifies itself
    copy.parent.mkdir()
    copy.write_bytes(store.read_bytes())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read = sweep(model, SPEEDS, 600.0, store=copy, **RUN)
    assert read.attrs["file_sha256"] == xr.load_dataset(store, engine="scipy").attrs["file_sha256"]
    assert set(read.attrs) == {*whole.attrs, "file_sha256"}
    for damage, words in [
        (_flip_a_byte, "its sha256 differs from the one it was written with"),
        (  # written without it
            lambda p: whole.to_netcdf(p, engine="scipy"),
            "it carries no checksum: cut short, damaged, or written before modelgen kept one",
        ),
    ]:
        damage(store)
        count = []
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            again = sweep(model, SPEEDS, 600.0, store=store, progress=count.append, **RUN)
        said = [str(w.message) for w in caught if issubclass(w.category, StoreWarning)]
        assert said == [f"modelgen: store {store} is damaged ({words}): the sweep is computed again"], said
        assert sum(count) == len(SPEEDS)  # every speed run again
        for name in ("poincare", "final_state", "delta_rms", "separation_periods"):
            assert np.array_equal(again[name].values, whole[name].values), name
        count.clear()
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            sweep(model, SPEEDS, 600.0, store=store, progress=count.append, **RUN)
        assert count == []  # rewritten whole: read, not run


def test_a_finished_store_with_a_byte_changed_is_never_returned_as_valid(model, tmp_path):
    store = tmp_path / "s.nc"
    sweep(model, SPEEDS, 600.0, store=store, **RUN)
    intact = store.read_bytes()
    fingerprint = xr.load_dataset(store, engine="scipy").attrs["fingerprint"]
    from modelgen.sweeps.store import load_finished

    for k in range(0, len(intact), max(1, len(intact) // 97)):  # a byte flipped anywhere: refused or redone
        data = bytearray(intact)
        data[k] ^= 0x01
        store.write_bytes(bytes(data))
        with warnings.catch_warnings(record=True):
            warnings.simplefilter("always")
            try:
                assert load_finished(store, fingerprint) is None, k
            except StoreError:
                pass


# ---- 5. a folder planted in a partial store ---------------------------------------------------


@pytest.mark.parametrize("finished", [3, 0])
def test_a_folder_planted_where_a_speed_file_goes_is_refused_before_any_work(
    finished, model, tmp_path, capsys
):
    store = tmp_path / "s.nc"
    partial = _interrupted(model, store, after=finished) if finished else store.with_name("s.nc.partial")
    planted = partial / "independent-000004.npz"
    planted.mkdir(parents=True)
    before = sorted(p.name for p in partial.iterdir())
    count = []
    with pytest.raises(
        StoreError, match=rf"{planted} is a folder, where the sweep keeps the file of its speed 7200"
    ):
        sweep(model, SPEEDS, 600.0, store=store, progress=count.append, **RUN)
    assert count == [] and sorted(
        p.name for p in partial.iterdir() if p.name not in ("lock", "fingerprint")
    ) == [name for name in before if name not in ("lock", "fingerprint")]
    code = main([*CLI_SWEEP, "--out", str(store)])
    _one_line_error(capsys, code, f"{planted} is a folder", "move it away")


def test_a_folder_planted_where_the_fingerprint_goes_is_refused_by_name(model, tmp_path):
    store = tmp_path / "s.nc"
    (tmp_path / "s.nc.partial" / "fingerprint").mkdir(parents=True)
    with pytest.raises(StoreError, match="fingerprint is not a file, where the store keeps its fingerprint"):
        sweep(model, SPEEDS, 600.0, store=store, **RUN)


def test_a_store_finished_by_another_sweep_while_this_one_started_is_said_not_overwritten(model, tmp_path):
    from modelgen.sweeps.store import PartialStore

    store = tmp_path / "s.nc"
    late = PartialStore(store, "f" * 64)  # it found no store; then another sweep finished it
    sweep(model, SPEEDS, 600.0, store=store, **RUN)
    finished = store.read_bytes()
    with pytest.raises(
        StoreError, match=f"store {store} was finished by another sweep .*run this sweep again"
    ):
        late.load({"independent": list(range(len(SPEEDS)))}, SPEEDS)
    late.unlock()
    assert store.read_bytes() == finished and not (tmp_path / "s.nc.partial").exists()
