"""Hostile and careless input, issue 12 classes 4-7: paths, the compile cache, the sweep store, processes.

Each case asserts what a user sees: the exit code, no traceback, one line on stderr that names the
culprit (the path, the file, the address) and the rule or the remedy.
"""

import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import modelgen
from modelgen import build
from modelgen.cli import main
from modelgen.errors import BuildError, Interrupted, StoreError, StoreWarning
from modelgen.resources import generated_dir
from modelgen.sweeps import sweep
from tests.refusals import captured, exit_code

ROOT = Path(__file__).resolve().parent.parent


_one_line_error = captured  # (capsys, code, *words)


@pytest.fixture
def read_only(tmp_path):
    """A folder nobody may write in: chmod where that binds, else a read-only system folder (root)."""
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        (folder / "probe").touch()
    except OSError:
        yield folder
        folder.chmod(0o700)
        return
    (folder / "probe").unlink()
    folder.chmod(0o700)
    for candidate in (Path("/sys"), Path("/proc/sys")):
        try:
            (candidate / ".modelgen-probe").touch()
        except OSError:
            yield candidate
            return
    pytest.skip("no folder here refuses writes (root with every filesystem writable)")


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# ---- class 4: paths and files -----------------------------------------------------------------

SWEEP = [
    "sweep",
    "--torque",
    "600",
    "--rpm",
    "7000,7500",
    "--transient",
    "5",
    "--record",
    "2",
    "--workers",
    "1",
]


@pytest.mark.parametrize(
    "case",
    [
        "params-folder",
        "params-missing",
        "model-folder",
        "regenerate-out-file",
        "simulate-out-under-file",
        "sweep-out-folder",
        "sweep-out-read-only",
        "plot-read-only",
        "campbell-out-read-only",
        "scheduler-no-address",
        "scheduler-no-answer",
        "cache-dir-file",
        "cache-dir-read-only",
    ],
)
def test_unusable_paths_are_refused_before_any_work(case, tmp_path, read_only, capsys, monkeypatch):
    folder, file = tmp_path / "folder", tmp_path / "file.txt"
    folder.mkdir()
    file.write_text("not a folder")
    store = tmp_path / "s.nc"
    port = _closed_port()
    argv, words = {
        "params-folder": (["modes", "--params", str(folder)], [f"--params {folder} is a folder"]),
        "params-missing": (["modes", "--params", str(tmp_path / "nope.toml")], ["nope.toml does not exist"]),
        "model-folder": (
            ["regenerate", "--model", str(folder), "--out", str(tmp_path / "gen")],
            [f"--model {folder} is a folder"],
        ),
        "regenerate-out-file": (
            ["regenerate", "--out", str(file)],
            [f"--out {file}", "is a file, not a folder"],
        ),
        "simulate-out-under-file": (
            ["simulate", "--rpm", "5000", "--torque", "600", "--out", str(file / "sub")],
            [f"{file} is a file, not a folder"],
        ),
        "sweep-out-folder": ([*SWEEP, "--out", str(folder)], [f"--out {folder}", "is a folder"]),
        "sweep-out-read-only": ([*SWEEP, "--out", str(read_only / "s.nc")], [str(read_only), "not writable"]),
        "plot-read-only": (
            [*SWEEP, "--out", str(store), "--plot", str(read_only / "map.png")],
            ["--plot", str(read_only), "not writable"],
        ),
        "campbell-out-read-only": (["campbell", "--out", str(read_only / "c")], ["--out", "not writable"]),
        "scheduler-no-address": (
            [*SWEEP, "--out", str(store), "--scheduler", "bogus"],
            ["scheduler 'bogus' is refused", "tcp://host:port"],
        ),
        "scheduler-no-answer": (
            [*SWEEP, "--out", str(store), "--scheduler", f"tcp://127.0.0.1:{port}"],
            [f"scheduler tcp://127.0.0.1:{port} does not answer"],
        ),
        "cache-dir-file": (["modes"], [f"MODELGEN_CACHE_DIR {file}", "is a file, not a folder"]),
        "cache-dir-read-only": (["modes"], ["MODELGEN_CACHE_DIR", "not writable"]),
    }[case]
    if case == "cache-dir-file":
        monkeypatch.setenv("MODELGEN_CACHE_DIR", str(file))
    if case == "cache-dir-read-only":
        monkeypatch.setenv("MODELGEN_CACHE_DIR", str(read_only / "cache"))
    _one_line_error(capsys, exit_code(main, argv), *words)
    assert not store.exists() and not Path(str(store) + ".partial").exists()  # nothing was run


def test_a_plot_that_fails_after_the_netcdf_says_so_and_keeps_it(tmp_path, capsys, monkeypatch):
    from modelgen import plots

    store, png = tmp_path / "s.nc", tmp_path / "map.png"
    drawn = plots.bifurcation_map

    def path_taken_meanwhile(ds, path, *args, **kwargs):  # the PNG's name became a folder during the sweep
        Path(path).mkdir()
        (Path(path) / "x").touch()
        return drawn(ds, path, *args, **kwargs)

    monkeypatch.setattr(plots, "bifurcation_map", path_taken_meanwhile)
    err = _one_line_error(
        capsys,
        main([*SWEEP, "--out", str(store), "--plot", str(png)]),
        f"--plot {png} could not be written",
        f"the NetCDF {store} is kept",
    )
    assert "cannot be written" in err
    assert xr.load_dataset(store, engine="scipy").sizes["speed"] == 2


# ---- class 5: the compile cache ---------------------------------------------------------------

SOURCE = (generated_dir() / "facegear" / "facegear.c").read_text()
HEADERS = {"facegear.h": (generated_dir() / "facegear" / "facegear.h").read_text()}  # the source includes it


def _cut_short(path: Path) -> None:
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 3])


def _flip_a_byte(path: Path) -> None:
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    path.write_bytes(bytes(data))


@pytest.mark.parametrize(
    ("damage", "words"),
    [
        (_cut_short, "bytes where"),
        (lambda p: p.write_bytes(b""), "0 bytes where"),
        (_flip_a_byte, "its sha256 differs"),
        (lambda p: Path(str(p) + ".sha256").write_text("garbage"), "bytes where"),
        (lambda p: Path(str(p) + ".sha256").unlink(), None),  # a cache from before checksums: rebuilt quietly
    ],
)
def test_a_damaged_cached_library_is_rebuilt_not_loaded(damage, words, tmp_path, monkeypatch):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path))
    library = build.build(SOURCE, "facegear", HEADERS)
    intact = library.read_bytes()
    damage(library)
    if words is not None:
        with pytest.raises(BuildError, match=f"loading {library} refused"):
            build.load(library)  # never mapped: no SIGBUS
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rebuilt = build.build(SOURCE, "facegear", HEADERS)
    said = [str(w.message) for w in caught]
    if words is None:
        assert said == []
    else:
        assert len(said) == 1 and str(library) in said[0] and "compiled again" in said[0] and words in said[0]
    assert rebuilt == library and library.read_bytes() == intact
    assert build.load(library).facegear_rhs
    assert sorted(p.name for p in tmp_path.iterdir()) == [library.name, library.name + ".sha256"]


def test_a_run_over_a_damaged_cache_goes_on_and_says_so_in_one_line(tmp_path):
    env = dict(os.environ, MODELGEN_CACHE_DIR=str(tmp_path), PYTHONPATH=str(ROOT))
    subprocess.run([sys.executable, "-m", "modelgen.cli", "modes"], env=env, capture_output=True, check=True)
    (library,) = tmp_path.glob("facegear-*.so")
    _cut_short(library)
    run = subprocess.run(
        [sys.executable, "-m", "modelgen.cli", "modes"], env=env, capture_output=True, text=True
    )
    assert run.returncode == 0 and "Traceback" not in run.stderr and run.stderr.strip().count("\n") == 0
    assert f"the cached library {library} is damaged" in run.stderr and "backend c" in run.stdout


# ---- class 6: the sweep store -----------------------------------------------------------------

SPEEDS = np.linspace(6000.0, 7500.0, 6)
RUN = dict(
    transient_periods=10, record_periods=3, workers=1, lanes=False
)  # speed by speed: the store per speed


@pytest.fixture(scope="module")
def model():
    return modelgen.load_model(case=1, backend="c")


@pytest.fixture(scope="module")
def whole(model):
    return sweep(model, SPEEDS, 600.0, **RUN)


def _interrupted(model, store: Path, torque: float = 600.0, after: int = 3) -> Path:
    """A store left by Ctrl-C after `after` speeds: its .partial folder."""
    seen = []

    def progress(count):
        seen.append(count)
        if sum(seen) >= after:
            raise KeyboardInterrupt

    with pytest.raises(
        Interrupted, match=rf"sweep interrupted: {after} of 6 speeds are saved in .*run the same sweep"
    ):
        sweep(model, SPEEDS, torque, store=store, progress=progress, **RUN)
    partial = store.with_name(store.name + ".partial")
    assert len(list(partial.glob("*.npz"))) == after
    return partial


def _junk(partial: Path) -> Path:
    path = partial / "independent-000002.npz"  # a stored speed overwritten with noise
    path.write_bytes(os.urandom(3000))
    return path


@pytest.mark.parametrize(
    ("harm", "outcome"),
    [
        (lambda p: _cut_short(p / "independent-000001.npz"), "damaged"),
        (lambda p: _flip_a_byte(p / "independent-000001.npz"), "damaged"),
        (_junk, "damaged"),
        (lambda p: (p / "notes.txt").write_text("mine"), "stray"),
        (lambda p: (p / "independent-000099.npz").write_bytes(b"x"), "stray"),
    ],
)
def test_a_damaged_or_stray_store_file_is_named_and_its_speed_computed_again(
    harm, outcome, model, whole, tmp_path
):
    store = tmp_path / "s.nc"
    partial = _interrupted(model, store)
    harm(partial)
    count = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        resumed = sweep(model, SPEEDS, 600.0, store=store, progress=count.append, **RUN)
    said = [str(w.message) for w in caught if issubclass(w.category, StoreWarning)]
    assert len(said) == 1 and str(partial) in said[0]
    if outcome == "damaged":
        assert "is damaged" in said[0] and "computed again" in said[0]
        assert count[0] == 2  # two good files kept; the damaged one's speed was run again
        assert not partial.exists()
    else:
        assert "is not a speed file of this sweep: it is ignored and left in place" in said[0]
        assert count[0] == 3 and len(list(partial.iterdir())) == 1  # the stray file stays, and so its folder
    for name in ("poincare", "final_state", "delta_rms", "separation_periods"):
        assert np.array_equal(resumed[name].values, whole[name].values), name


def test_a_store_file_of_another_sweep_is_refused_by_name(model, tmp_path, capsys):
    # 10 N m of the same grid copied into a 600 N m store
    foreign = _interrupted(model, tmp_path / "light.nc", torque=10.0, after=5)
    partial = _interrupted(model, tmp_path / "s.nc")
    shutil.copy(foreign / "independent-000004.npz", partial / "independent-000004.npz")
    with pytest.raises(
        StoreError, match=rf"{partial / 'independent-000004.npz'} belongs to another sweep .*remove that file"
    ):
        sweep(model, SPEEDS, 600.0, store=tmp_path / "s.nc", **RUN)
    code = main(
        [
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
            "--out",
            str(tmp_path / "s.nc"),
        ]
    )
    _one_line_error(capsys, code, "independent-000004.npz belongs to another sweep")
    # and a finished store that is no sweep names itself and the remedy
    (tmp_path / "broken.nc").write_bytes(b"CDF\x01 cut short")
    with pytest.raises(StoreError, match="broken.nc exists but is not a modelgen sweep .*delete it"):
        sweep(model, SPEEDS, 600.0, store=tmp_path / "broken.nc", **RUN)


# ---- class 7: processes -----------------------------------------------------------------------

KILL_SPEEDS = "400:700:8"
# long enough a speed (about 0.25 s) that the sweep is still running when the signal comes
KILL_TRANSIENT = 1500
KILL_RUN = [
    "--torque",
    "600",
    "--transient",
    str(KILL_TRANSIENT),
    "--record",
    "5",
    "--direction",
    "both",
    "--case",
    "1",
]


@pytest.fixture(scope="module")
def uninterrupted(model):
    return sweep(
        model,
        np.linspace(400, 700, 8),
        600.0,
        transient_periods=KILL_TRANSIENT,
        record_periods=5,
        direction="both",
        workers=1,
    )


def _group_alive(pgid: int) -> list[int]:
    """Processes of the group that still run (zombies waiting for a reaper do not)."""
    alive = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            fields = stat.rsplit(")", 1)[1].split()
            if int(fields[2]) == pgid and fields[0] != "Z":
                alive.append(int(entry.name))
    return alive


def _start_and_stop(store: Path, sig: int) -> subprocess.CompletedProcess:
    """Start a two-worker sweep in its own process group, wait for 4 speeds, send `sig` as a terminal would."""
    partial = store.with_name(store.name + ".partial")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "modelgen.cli",
            "sweep",
            "--rpm",
            KILL_SPEEDS,
            *KILL_RUN,
            "--workers",
            "2",
            "--out",
            str(store),
        ],
        env=env,
        cwd=ROOT,
        start_new_session=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # as from a terminal: a test run started in the background (bash without job
        # control) ignores SIGINT, and a child would inherit that
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        deadline = time.time() + 60
        while time.time() < deadline and len(list(partial.glob("*.npz"))) < 4:
            time.sleep(0.02)
            assert proc.poll() is None, "the sweep ended before it could be stopped"
        assert len(_group_alive(proc.pid)) == 3  # the sweep and its two workers
        if sig == signal.SIGKILL:
            os.kill(proc.pid, sig)  # the parent only: its workers must notice by themselves
        else:
            os.killpg(proc.pid, sig)  # Ctrl-C reaches the whole foreground group
        out, err = proc.communicate(timeout=30)
        deadline = time.time() + 5
        while _group_alive(proc.pid) and time.time() < deadline:
            time.sleep(0.05)
        left = _group_alive(proc.pid)
    finally:
        try:  # whatever the outcome, leave nothing behind
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait(10)
    assert left == [], f"processes of the stopped sweep still run: {left}"
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT], ids=["SIGKILL", "SIGINT"])
def test_a_stopped_sweep_leaves_no_process_and_resumes_to_the_same_numbers(
    sig, model, uninterrupted, tmp_path
):
    store = tmp_path / "stopped.nc"
    done = _start_and_stop(store, sig)
    saved = len(list(store.with_name("stopped.nc.partial").glob("*.npz")))
    assert 4 <= saved < 16 and not store.exists(), (
        saved,
        store.exists(),
        done.returncode,
        done.stderr[-2000:],
    )
    if sig == signal.SIGKILL:
        assert done.returncode == -signal.SIGKILL
    else:
        err = done.stderr.strip()
        assert done.returncode == 130 and "Traceback" not in err and err.count("\n") == 0, err
        assert err == (
            f"modelgen: sweep interrupted: {saved} of 16 speeds are saved in {store}.partial; "
            f"run the same command again (same --out {store}) to resume from them"
        )
    count = []
    resumed = sweep(
        model,
        np.linspace(400, 700, 8),
        600.0,
        transient_periods=KILL_TRANSIENT,
        record_periods=5,
        direction="both",
        workers=1,
        store=store,
        progress=count.append,
    )
    assert count[0] == saved
    for name in ("poincare", "final_state", "delta_rms", "force_max", "separation_periods"):
        assert np.array_equal(resumed[name].values, uninterrupted[name].values), name


def test_ctrl_c_in_any_other_command_is_one_line_and_exit_code_130(capsys, monkeypatch):
    from modelgen.analysis import resonance

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(resonance, "modes", interrupted)
    assert main(["modes"]) == 130
    err = capsys.readouterr().err.strip()
    assert err == "modelgen: modes interrupted: its outputs may be incomplete; run it again"
