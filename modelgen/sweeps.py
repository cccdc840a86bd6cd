"""Speed sweeps: many runs, in parallel or continued from speed to speed, resumable, as xarray.

`sweep(model, rpm, torque, ...)` runs `modelgen.simulate.run` at every speed and returns an
`xarray.Dataset`. Directions: "independent" (every speed from the same initial state, in parallel),
"up" / "down" (each speed starts from the previous speed's final state, Sect. 3.3), "both" (an up
and a down chain, run side by side and kept apart along a `direction` dimension).

With `store=PATH`, each finished speed is saved at once under PATH.partial/ (one small file each,
written whole or not at all); a sweep started again with the same arguments skips what is there,
and continued chains go on from the stored final state, so the numbers equal an uninterrupted run.
The finished sweep is written to PATH (NetCDF) and the partial folder removed.

Each speed file starts with a line holding its sha256 and carries the store's fingerprint, so a
resumed sweep verifies every file it uses: a damaged one (cut short, a byte changed) is computed
again with a warning naming it; one from another sweep is refused by name; a stray file is left
alone with a warning. Local worker processes die with the sweep (even under SIGKILL), and Ctrl-C
stops it with one message saying what is saved and how to resume.
"""

from __future__ import annotations

import ctypes
import dataclasses
import hashlib
import io
import json
import math
import multiprocessing
import os
import re
import signal
import socket
import sys
import threading
import time
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from modelgen.errors import ClusterError, Interrupted, ModelgenError, ParameterError, PathError, StoreError, StoreWarning
from modelgen.fileio import check_output_file, write_atomic
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array
from modelgen.runtime import Model
from modelgen.simulate import (
    DIVERGENCE_BOUND, METHODS, MIN_STEPS_PER_MESH_PERIOD, STEPS_PER_INPUT_HARMONIC, STEPS_PER_NATURAL_PERIOD,
    RunResult, check_run, check_size, resolve_method, run, steps_per_period,
)
from modelgen.version import __version__

DIRECTIONS = ("independent", "up", "down", "both")
FIGURES = ("rms", "mean", "max", "min")
FORMAT = 1  # of the partial files and the fingerprint


@dataclass(frozen=True)
class _Task:
    """One speed of one chain: what a worker needs besides the model."""

    chain: str  # "independent", "up" or "down"
    index: int  # position in the ascending rpm array
    rpm: float
    initial_state: tuple[float, ...]


# ---- the work a worker does -------------------------------------------------------------------

_worker_model: Model | None = None
_PR_SET_PDEATHSIG = 1  # linux/prctl.h


def _init_worker(model: Model, parent: int) -> None:
    """Hold the model; die with the parent; leave Ctrl-C to the parent, which stops the pool."""
    global _worker_model
    _worker_model = model
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        try:  # the kernel kills this worker when the parent dies, however it dies
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:  # the parent died before the line above
        os._exit(1)
    # elsewhere, and as a second guard: a thread that ends the worker once its parent is gone
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True, name="modelgen-watch-parent").start()


def _watch_parent(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(0.5)
    os._exit(1)


def _run_task(task: _Task, torque: float, transient: int, record: int, method: str, bound: float,
              samples_per_period: int, locate_impacts: bool = False, model: Model | None = None) -> RunResult:
    model = model if model is not None else _worker_model
    stride = max(1, steps_per_period(model, task.rpm) // samples_per_period) if samples_per_period else None
    return run(model, task.rpm, torque, transient_periods=transient, record_periods=record,
               initial_state=np.array(task.initial_state), method=method, bound=bound, series_stride=stride,
               locate_impacts=locate_impacts)


# ---- checking the arguments -------------------------------------------------------------------

def _check(model, rpm, torque, transient_periods, record_periods, direction, initial_state, workers, method, bound,
           locate_impacts=False, scheduler=None, store=None, limits: Limits = DEFAULT_LIMITS):
    speeds = np.asarray(rpm, dtype=float).reshape(-1) if not isinstance(rpm, str) else None
    if speeds is None or speeds.size == 0:
        raise ParameterError("rpm must be a non-empty sequence of speeds (pinion rpm)")
    if not np.all(np.isfinite(speeds)) or np.any(speeds <= 0):
        raise ParameterError(f"rpm = {float(speeds[~(np.isfinite(speeds) & (speeds > 0))][0])!r} is refused: every speed must be a finite number > 0")
    if len(np.unique(speeds)) != len(speeds):
        raise ParameterError("rpm is refused: the speeds must be distinct")
    if direction not in DIRECTIONS:
        raise ParameterError(f"direction {direction!r} is unknown: choose one of {', '.join(DIRECTIONS)}")
    if not (isinstance(bound, (int, float)) and not isinstance(bound, bool) and bound > 0 and math.isfinite(bound)):
        raise ParameterError(f"bound = {bound!r} is refused: it must be a finite number > 0 (m, m/s)")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ParameterError(f"workers = {workers!r} is refused: it must be an integer >= 1 (or None for all cores)")
    if scheduler is not None:
        scheduler_address(scheduler)
    if store is not None:
        check_output_file(store, "store")
    # the checks of one run refuse a bad torque, period count, method or initial state before any work
    X0 = check_run(model, float(speeds[0]), torque, transient_periods, record_periods, initial_state, method,
                   locate_impacts=locate_impacts)
    # what the Dataset will hold, and the longest run (the lowest speed takes the most steps)
    chains = 2 if direction == "both" else 1
    check_array(chains * speeds.size * int(record_periods) * (len(model.state_names) + 1), 8,
                f"a sweep of {chains} x {speeds.size} speeds x {record_periods} recorded periods (its Poincaré points)", limits)
    check_size(model, steps_per_period(model, float(np.min(speeds))), transient_periods, record_periods, 0, limits)
    return np.sort(speeds), X0


# ---- the sweep --------------------------------------------------------------------------------

def sweep(
    model: Model,
    rpm: Sequence[float],
    torque: float,
    *,
    transient_periods: int = 300,
    record_periods: int = 100,
    direction: str = "independent",
    initial_state=None,
    workers: int | None = None,
    store: str | os.PathLike | None = None,
    scheduler: str | None = None,
    method: str | None = None,
    locate_impacts: bool = False,
    bound: float = DIVERGENCE_BOUND,
    series: Sequence[str] = (),
    samples_per_period: int = 32,
    progress: Callable[[int], object] | None = None,
    limits: Limits = DEFAULT_LIMITS,
) -> xr.Dataset:
    """Run every speed and return the Poincaré sections and per-speed figures as a Dataset.

    workers: local processes (None: all cores); scheduler: "tcp://host:port" of a Dask cluster,
    which then runs the speeds instead; store: a NetCDF path to save to and resume from;
    locate_impacts: with method "rk4", split every step where delta crosses +-B at the crossing
    (see `modelgen.simulate.run`); part of the store's fingerprint, so a store never mixes the two;
    bound: a speed whose |state| grows past it (m, m/s) is marked diverged and the sweep goes on;
    series: outputs to keep as time series over the recorded periods (state names, "mesh_deflection",
    "mesh_force"), about `samples_per_period` samples per mesh period, in a variable `series`;
    progress: called with the number of speeds newly finished (tqdm's `update` fits);
    method: "rk4" (default; without a compiler it runs as "cvodes", and the Dataset says so) or
    "cvodes"; limits: the memory and steps the sweep may take (`modelgen.limits`).
    """
    if method is not None and method not in METHODS:
        raise ParameterError(f"method {method!r} is unknown: choose one of {', '.join(METHODS)}")
    method, locate_impacts = resolve_method(model, method, locate_impacts)
    speeds, X0 = _check(model, rpm, torque, transient_periods, record_periods, direction, initial_state, workers, method,
                        bound, locate_impacts, scheduler, store, limits)
    outputs = _series_outputs(model, series, samples_per_period)
    torque = float(torque)
    settings = dict(torque=torque, transient_periods=int(transient_periods), record_periods=int(record_periods),
                    direction=direction, method=method, locate_impacts=bool(locate_impacts), bound=float(bound),
                    series=list(outputs),
                    samples_per_period=int(samples_per_period) if outputs else 0)
    fingerprint = _fingerprint(model, speeds, X0, settings)
    store_path = Path(store) if store is not None else None
    if store_path is not None and store_path.exists():
        return _load_finished(store_path, fingerprint)
    chains = _chains(direction, len(speeds))
    done: dict[tuple[str, int], RunResult] = {}
    partial = _Partial(store_path, fingerprint) if store_path is not None else None
    try:
        with _Executor(model, workers, scheduler) as executor:  # first: a scheduler that does not answer leaves no store
            if partial is not None:
                done = partial.load(chains, speeds)
                if progress and done:
                    progress(len(done))
            results = _execute(speeds, X0, chains, done, settings, executor, partial, progress)
    except KeyboardInterrupt:
        total = len(speeds) * len(chains)
        if partial is None:
            raise Interrupted("sweep interrupted: nothing is saved (give a store to keep the finished speeds)") from None
        raise Interrupted(f"sweep interrupted: {partial.saved} of {total} speeds are saved in {partial.root}; "
                          f"run the same sweep again with the same store {store_path} to resume from them") from None
    dataset = _dataset(model, speeds, X0, chains, results, settings, fingerprint)
    if store_path is not None:
        _write_netcdf(dataset, store_path)
        partial.remove()
    return dataset


def _series_outputs(model: Model, series: Sequence[str], samples_per_period: int) -> tuple[str, ...]:
    known = (*model.state_names, "mesh_deflection", "mesh_force")
    outputs = (series,) if isinstance(series, str) else tuple(series)
    for name in outputs:
        if name not in known:
            raise ParameterError(f"series output {name!r} is unknown: choose from {', '.join(known)}")
    if outputs and (isinstance(samples_per_period, bool) or not isinstance(samples_per_period, int) or samples_per_period < 1):
        raise ParameterError(f"samples_per_period = {samples_per_period!r} is refused: it must be an integer >= 1")
    return outputs


def _chains(direction: str, n: int) -> dict[str, list[int]]:
    """The order speeds run in, per chain (indices into the ascending speeds)."""
    up, down = list(range(n)), list(range(n - 1, -1, -1))
    return {"independent": {"independent": up}, "up": {"up": up}, "down": {"down": down},
            "both": {"up": up, "down": down}}[direction]


def _execute(speeds, X0, chains, done, settings, executor, partial, progress):
    """Run what is not done: every chain's speeds in order, each from its predecessor's final state."""
    results = dict(done)
    continued = {name: name != "independent" for name in chains}
    # per chain: the next position to run and the state it starts from
    cursor: dict[str, int] = {}
    carried: dict[str, np.ndarray] = {}
    for name, order in chains.items():
        position = 0
        state = X0
        while position < len(order) and (name, order[position]) in done:
            r = done[(name, order[position])]
            if continued[name] and not r.diverged:
                state = r.final_state
            position += 1
        cursor[name], carried[name] = position, state

    def pending_tasks(name: str):
        order = chains[name]
        if not continued[name]:
            return [_Task(name, i, float(speeds[i]), tuple(X0)) for i in order if (name, i) not in results]
        if cursor[name] >= len(order):
            return []
        i = order[cursor[name]]
        return [_Task(name, i, float(speeds[i]), tuple(carried[name]))]

    args = (settings["torque"], settings["transient_periods"], settings["record_periods"], settings["method"],
            settings["bound"], settings["samples_per_period"], settings["locate_impacts"])
    in_flight = {}
    # independent speeds: slowest (lowest rpm, most steps per period) first, for balance
    for name in chains:
        for task in pending_tasks(name):
            in_flight[executor.submit(task, args)] = task
    while in_flight:
        finished = executor.wait(list(in_flight))
        for future in finished:
            task = in_flight.pop(future)
            result = future.result()
            results[(task.chain, task.index)] = result
            if partial is not None:
                partial.save(task, result)
            if progress:
                progress(1)
            if continued[task.chain]:
                if not result.diverged:
                    carried[task.chain] = result.final_state
                cursor[task.chain] += 1
                for nxt in pending_tasks(task.chain):
                    in_flight[executor.submit(nxt, args)] = nxt
    return results


class _Executor:
    """Local processes, a Dask cluster, or (one worker) this process: submit and wait."""

    def __init__(self, model: Model, workers: int | None, scheduler: str | None):
        self.model, self.workers, self.scheduler = model, workers, scheduler
        self._pool = self._client = None

    def __enter__(self):
        if self.scheduler is not None:
            try:
                from distributed import Client  # noqa: PLC0415 (optional: the "cluster" extra)
            except ImportError:
                raise ModelgenError("scheduler= needs dask.distributed: pip install 'modelgen[cluster]'") from None
            self._client = _connect(Client, self.scheduler)
            self._model_future = self._client.scatter(self.model, broadcast=True)
        else:
            n = self.workers or os.cpu_count() or 1
            if n > 1:
                context = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn")
                self._pool = ProcessPoolExecutor(n, mp_context=context, initializer=_init_worker,
                                                 initargs=(self.model, os.getpid()))
        return self

    def submit(self, task: _Task, args):
        if self._client is not None:
            return self._client.submit(_run_task, task, *args, model=self._model_future, pure=False)
        if self._pool is not None:
            return self._pool.submit(_run_task, task, *args)
        return _Done(_run_task(task, *args, model=self.model))

    def wait(self, futures):
        if self._client is not None:
            from distributed import wait as dask_wait  # noqa: PLC0415

            return dask_wait(futures, return_when="FIRST_COMPLETED").done
        if self._pool is not None:
            return wait(futures, return_when=FIRST_COMPLETED).done
        return futures

    def __exit__(self, kind, value, traceback):
        if self._pool is not None:
            if kind is not None:  # Ctrl-C or an error: the running speeds are not waited for
                for process in list(getattr(self._pool, "_processes", {}).values()):
                    process.kill()
            self._pool.shutdown(cancel_futures=True)
        if self._client is not None:
            self._client.close()
        return False


def scheduler_address(address) -> tuple[str, str, int]:
    """(protocol, host, port) of 'tcp://host:port' (or 'host:port'), else refused."""
    rule = "give the address of a Dask scheduler as tcp://host:port"
    if not isinstance(address, str):
        raise ClusterError(f"scheduler {address!r} is refused: {rule}")
    protocol, _, rest = address.rpartition("://")
    host, _, port = rest.rpartition(":")
    if not host or not port.isdigit() or not 0 < int(port) < 65536 or "/" in rest:
        raise ClusterError(f"scheduler {address!r} is refused: {rule}")
    return protocol or "tcp", host.strip("[]"), int(port)


CONNECT_TIMEOUT = 10.0  # s: how long a scheduler has to answer


def _connect(client_type, address: str):
    """A Dask client of the scheduler at `address`, or ClusterError saying it does not answer."""
    protocol, host, port = scheduler_address(address)
    if protocol == "tcp":  # a refused or unreachable port is known at once, not after distributed's retries
        try:
            socket.create_connection((host, port), timeout=CONNECT_TIMEOUT).close()
        except OSError as exc:
            raise ClusterError(f"scheduler {address} does not answer ({exc.strerror or exc}): start it, "
                               "or check the address") from None
    try:
        return client_type(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ClusterError(f"scheduler {address} does not answer as a Dask scheduler within {CONNECT_TIMEOUT:g} s "
                           f"({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})") from None


class _Done:
    """A finished future, for running in this process."""

    def __init__(self, value):
        self._value = value

    def result(self):
        return self._value


# ---- storing and resuming ---------------------------------------------------------------------

def _fingerprint(model: Model, speeds: np.ndarray, X0: np.ndarray, settings: dict) -> str:
    """Everything the numbers depend on; a store is resumed only under the same fingerprint."""
    values = {k: (list(v) if isinstance(v, tuple) else v) for k, v in model.params.values.items()}
    text = json.dumps({
        "format": FORMAT, "model": model.generated.input_hash, "case": str(model.case), "parameters": values,
        # what the generated code receives, whatever supplied it (the 8DOF drive's own values too)
        "p": model.parameter_vector(settings["torque"]).tolist(),
        "inputs": [dataclasses.asdict(s) for s in model.input_series()],
        "rpm": speeds.tolist(), "initial_state": X0.tolist(), "steps": _step_rule(), **settings,
    }, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def _step_rule() -> dict:
    return {"per_natural_period": STEPS_PER_NATURAL_PERIOD, "per_input_harmonic": STEPS_PER_INPUT_HARMONIC,
            "minimum": MIN_STEPS_PER_MESH_PERIOD}


_SPEED_FILE = re.compile(r"(independent|up|down)-(\d{6})\.npz")
_MAGIC = b"modelgen-speed sha256 "


class _Damaged(Exception):
    """A speed file that cannot be used (internal: its speed is computed again)."""


class _Partial:
    """PATH.partial/: a fingerprint and one file per finished speed, each checksummed and stamped."""

    def __init__(self, store: Path, fingerprint: str):
        self.root = store.with_name(store.name + ".partial")
        self.fingerprint = fingerprint
        self.saved = 0  # speeds held, loaded or saved
        self.strays: set[str] = set()  # names of files that are not the sweep's: never removed

    def load(self, chains: dict[str, list[int]], speeds: np.ndarray) -> dict[tuple[str, int], RunResult]:
        stamp = self.root / "fingerprint"
        if self.root.exists() and not self.root.is_dir():
            raise PathError(f"{self.root} is a file, where the sweep keeps its finished speeds: move it away")
        if not self.root.exists() or not stamp.exists():
            self.root.mkdir(parents=True, exist_ok=True)
            write_atomic(stamp, self.fingerprint)
        elif not stamp.is_file() or stamp.read_bytes() != self.fingerprint.encode():
            raise StoreError(f"{self.root} holds part of a different sweep (its arguments differ): "
                             "use another store path, or delete that folder to start afresh")
        done = {}
        for path in sorted(self.root.iterdir()):
            if path.name == "fingerprint":
                continue
            if path.name.startswith(".") and path.name.endswith(".tmp"):  # a write cut short by a kill
                path.unlink(missing_ok=True)
                continue
            match = _SPEED_FILE.fullmatch(path.name)
            if not (match and path.is_file() and match[1] in chains and int(match[2]) < len(speeds)):
                warnings.warn(f"modelgen: {path} is not a speed file of this sweep: it is ignored and left in place",
                              StoreWarning, stacklevel=3)
                self.strays.add(path.name)
                continue
            key = (match[1], int(match[2]))
            try:
                result, fingerprint = self._read(path, key, speeds)
            except _Damaged as exc:
                warnings.warn(f"modelgen: {path} is damaged ({exc}): that speed is computed again",
                              StoreWarning, stacklevel=3)
                continue
            if fingerprint != self.fingerprint:
                raise StoreError(f"{path} belongs to another sweep (its fingerprint differs from this store's): "
                                 f"remove that file to compute its speed again, or delete {self.root} to start afresh")
            if result.rpm != float(speeds[key[1]]):
                warnings.warn(f"modelgen: {path} is damaged (its speed {result.rpm:g} is not the store's "
                              f"{float(speeds[key[1]]):g}): that speed is computed again", StoreWarning, stacklevel=3)
                continue
            done[key] = result
        self.saved = len(done)
        return done

    @staticmethod
    def _read(path: Path, key: tuple[str, int], speeds: np.ndarray) -> tuple[RunResult, str]:
        raw = path.read_bytes()
        head, newline, payload = raw.partition(b"\n")
        if not newline or not head.startswith(_MAGIC):
            raise _Damaged("no checksum line: cut short, or not written by this version")
        if head[len(_MAGIC):] != hashlib.sha256(payload).hexdigest().encode():
            raise _Damaged("its sha256 differs from the one it was written with")
        try:
            with np.load(io.BytesIO(payload), allow_pickle=False) as data:
                fingerprint = str(data["fingerprint"])
                if (str(data["chain"]), int(data["index"])) != key:
                    raise _Damaged("its chain and index differ from its name")
                result = RunResult(
                    rpm=float(data["rpm"]), torque=float(data["torque"]), method=str(data["method"]),
                    steps_per_period=int(data["steps_per_period"]), poincare=data["poincare"],
                    final_state=data["final_state"], delta=tuple(map(float, data["delta"])),
                    force=tuple(map(float, data["force"])), separation_periods=int(data["separation_periods"]),
                    backside_periods=int(data["backside_periods"]), diverged=bool(data["diverged"]),
                    reason=str(data["reason"]), series=data["series"] if data["series"].size else None,
                    series_dt=float(data["series_dt"]), locate_impacts=bool(data["locate_impacts"]),
                    split_steps=int(data["split_steps"]),
                )
        except _Damaged:
            raise
        except Exception as exc:  # noqa: BLE001 (whatever np.load makes of it, the file is unusable)
            raise _Damaged(f"unreadable: {type(exc).__name__}") from None
        return result, fingerprint

    def save(self, task: _Task, r: RunResult) -> None:
        buffer = io.BytesIO()
        np.savez(buffer, fingerprint=self.fingerprint, chain=task.chain, index=task.index, rpm=r.rpm, torque=r.torque,
                 method=r.method, steps_per_period=r.steps_per_period, poincare=r.poincare, final_state=r.final_state,
                 delta=np.array(r.delta), force=np.array(r.force), separation_periods=r.separation_periods,
                 backside_periods=r.backside_periods, diverged=r.diverged, reason=r.reason,
                 series=r.series if r.series is not None else np.empty(0), series_dt=r.series_dt,
                 locate_impacts=r.locate_impacts, split_steps=r.split_steps)
        payload = buffer.getvalue()
        head = _MAGIC + hashlib.sha256(payload).hexdigest().encode() + b"\n"
        write_atomic(self.root / f"{task.chain}-{task.index:06d}.npz", head + payload)
        self.saved += 1

    def remove(self) -> None:
        """Remove what the sweep wrote; a stray file (and so the folder) stays."""
        for path in self.root.iterdir():
            if path.name in self.strays:
                continue
            if path.name == "fingerprint" or _SPEED_FILE.fullmatch(path.name) or path.name.endswith(".tmp"):
                path.unlink(missing_ok=True)
        try:
            self.root.rmdir()
        except OSError:
            pass


def _write_netcdf(dataset: xr.Dataset, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, dataset.to_netcdf(None, engine="scipy"))


def _load_finished(path: Path, fingerprint: str) -> xr.Dataset:
    try:
        dataset = xr.load_dataset(path, engine="scipy")
    except Exception as exc:  # noqa: BLE001 (any unreadable file is the same problem for the user)
        raise StoreError(f"store {path} exists but is not a modelgen sweep ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__}): "
                         "use another path, or delete it to compute the sweep again") from None
    if dataset.attrs.get("fingerprint") != fingerprint:
        raise StoreError(f"store {path} holds a different sweep (its arguments differ): use another path or delete it")
    return dataset


# ---- the Dataset ------------------------------------------------------------------------------

def _dataset(model, speeds, X0, chains, results, settings, fingerprint) -> xr.Dataset:
    names = list(model.state_names)
    record = settings["record_periods"]
    blocks = []
    for chain in chains:
        rows = [results[(chain, i)] for i in range(len(speeds))]
        figures = {}
        for quantity in ("delta", "force"):
            values = np.array([getattr(r, quantity) for r in rows])
            for k, figure in enumerate(FIGURES):
                figures[f"{quantity}_{figure}"] = ("rpm", values[:, k])
        extra = _series_variables(model, rows, settings["series"]) if settings["series"] else {}
        block = xr.Dataset(
            {
                "poincare": (("rpm", "period", "state"), np.array([r.poincare for r in rows])),
                "final_state": (("rpm", "state"), np.array([r.final_state for r in rows])),
                **figures,
                "separation_periods": ("rpm", np.array([r.separation_periods for r in rows], dtype=np.int32)),
                "backside_periods": ("rpm", np.array([r.backside_periods for r in rows], dtype=np.int32)),
                "diverged": ("rpm", np.array([r.diverged for r in rows])),
                "diverged_reason": ("rpm", np.array([r.reason for r in rows], dtype=str)),
                "steps_per_period": ("rpm", np.array([r.steps_per_period for r in rows], dtype=np.int32)),
                **extra,
            },
            coords={"rpm": speeds, "period": np.arange(record), "state": names,
                    **({"output": list(settings["series"])} if settings["series"] else {})},
        )
        blocks.append(block)
    if settings["direction"] == "both":
        dataset = xr.concat(blocks, dim=xr.DataArray(list(chains), dims="direction", name="direction"))
    else:
        dataset = blocks[0]
    _describe(dataset, model)
    dataset.attrs.update(_attributes(model, X0, settings, fingerprint))
    return dataset


def _series_variables(model: Model, rows: list[RunResult], outputs: list[str]) -> dict:
    """The chosen outputs' time series, (rpm, sample, output), NaN-padded where a speed has fewer."""
    columns = [(*model.state_names, "mesh_deflection", "mesh_force").index(o) for o in outputs]
    length = max((len(r.series) for r in rows if r.series is not None), default=0)
    data = np.full((len(rows), length, len(outputs)), np.nan)
    for k, r in enumerate(rows):
        if r.series is not None and not r.diverged:
            data[k, : len(r.series)] = r.series[:, columns]
    return {
        "series": (("rpm", "sample", "output"), data),
        "series_dt": ("rpm", np.array([r.series_dt for r in rows])),
    }


def _describe(ds: xr.Dataset, model: Model) -> None:
    units = {"poincare": "SI (m, m/s)", "final_state": "SI (m, m/s)", "delta": "m", "force": "N"}
    ds["poincare"].attrs.update(long_name="state at the end of each recorded mesh period (Poincare section)", units=units["poincare"])
    ds["final_state"].attrs.update(long_name="state at the end of the run", units=units["final_state"])
    for q, what in (("delta", "mesh deflection delta"), ("force", "dynamic mesh force k_m f(delta) + c_m delta_dot")):
        for figure in FIGURES:
            ds[f"{q}_{figure}"].attrs.update(long_name=f"{figure} of the {what} over the recorded periods", units=units[q])
    ds["separation_periods"].attrs["long_name"] = "recorded periods with tooth separation (|delta| <= B)"
    ds["backside_periods"].attrs["long_name"] = "recorded periods with back-side contact (delta < -B)"
    ds["diverged"].attrs["long_name"] = "the run became non-finite or left the bound"
    drive = model.drive  # the speed coordinate keeps the name rpm; its meaning is the model's
    name = drive["speed_description"] + ("" if drive["speed"] == drive["speed_unit"] else f" ({drive['speed']})")
    ds["rpm"].attrs.update(long_name=name, units=drive["speed_unit"])
    if "series" in ds:
        ds["series"].attrs["long_name"] = "sampled outputs over the recorded periods (sample k at k * series_dt)"
        ds["series_dt"].attrs.update(long_name="time between series samples", units="s")


def _attributes(model: Model, X0, settings, fingerprint) -> dict:
    attrs = {
        "title": f"modelgen speed sweep of {model.generated.title}",
        "model": model.name, "model_input_hash": model.generated.input_hash, "case": str(model.case),
        "torque_Nm": settings["torque"], "load_parameter": model.drive["load"], "load_unit": model.drive["load_unit"],
        "direction": settings["direction"], "method": settings["method"],
        "locate_impacts": int(settings["locate_impacts"]),  # 1: steps split at the crossings of +-B (NetCDF has no bool)
        "transient_periods": settings["transient_periods"], "record_periods": settings["record_periods"],
        "divergence_bound": settings["bound"], "samples_per_period": settings["samples_per_period"],
        "initial_state": X0, "step_rule": json.dumps(_step_rule()), "modelgen_version": __version__,
        "parameter_file": model.params.path, "fingerprint": fingerprint, "mesh_unit": model.generated.mesh_unit,
    }
    for key, value in model.params.values.items():
        attrs[f"param_{key}"] = value if isinstance(value, (int, float)) and not isinstance(value, bool) else json.dumps(value)
        attrs[f"source_{key}"] = model.params.sources.get(key, "")
    return attrs


def speeds_from_text(text: str, option: str = "--rpm") -> np.ndarray:
    """'start:stop:count' (inclusive, like numpy.linspace) or a comma-separated list of numbers."""
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            if not float(count).is_integer() or int(float(count)) < 1:
                raise ValueError
            check_array(float(count), 8, f"{option} {text!r} ({float(count):.3g} speeds)")
            return np.linspace(float(start), float(stop), int(float(count)))
        return np.array([float(x) for x in text.split(",")])
    except ValueError:
        raise ParameterError(f"{option} {text!r} is refused: give start:stop:count (e.g. 100:10000:991) or a list a,b,c") from None



def sweep_states(model: Model, rpm: float, torque: float, initial_states: Sequence, *,
                 transient_periods: int = 300, record_periods: int = 100, workers: int | None = None,
                 scheduler: str | None = None, method: str | None = None, bound: float = DIVERGENCE_BOUND,
                 locate_impacts: bool = False) -> list[RunResult]:
    """One speed from many initial states, run like the speeds of an independent sweep."""
    if method is not None and method not in METHODS:
        raise ParameterError(f"method {method!r} is unknown: choose one of {', '.join(METHODS)}")
    method, locate_impacts = resolve_method(model, method, locate_impacts)
    states = [check_run(model, rpm, torque, transient_periods, record_periods, x, method, locate_impacts=locate_impacts)
              for x in initial_states]
    if not states:
        raise ParameterError("initial_states must hold at least one state")
    args = (float(torque), int(transient_periods), int(record_periods), method, float(bound), 0, bool(locate_impacts))
    results: dict[int, RunResult] = {}
    with _Executor(model, workers, scheduler) as executor:
        in_flight = {executor.submit(_Task("independent", i, float(rpm), tuple(x)), args): i for i, x in enumerate(states)}
        while in_flight:
            for future in executor.wait(list(in_flight)):
                results[in_flight.pop(future)] = future.result()
    return [results[i] for i in range(len(states))]
