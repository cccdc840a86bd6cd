"""Running a sweep's speeds: the tasks, the worker processes, a Dask cluster, and their lifetime.

`run_chains` runs every chain's speeds in order (a continued chain's speed starts from its predecessor's
final state); an `Executor` runs the tasks in this process, in local worker processes (which die with
the sweep, even under SIGKILL, and leave Ctrl-C to it) or on a Dask cluster.
"""

from __future__ import annotations

import ctypes
import functools
import multiprocessing
import os
import signal
import socket
import sys
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass

import numpy as np

from modelgen.errors import ClusterError, ModelgenError
from modelgen.limits import DEFAULT_LIMITS, Limits
from modelgen.runtime import Model
from modelgen.lanes import run_lanes
from modelgen.simulate import RunResult, run, steps_per_period
from modelgen.value_rules import check_workers


@dataclass(frozen=True)
class Task:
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


def _run_task(
    task: Task,
    torque: float,
    transient: int,
    record: int,
    method: str,
    bound: float,
    samples_per_period: int,
    locate_impacts: bool = False,
    limits: Limits = DEFAULT_LIMITS,
    model: Model | None = None,
) -> RunResult:
    model = model if model is not None else _worker_model
    stride = max(1, steps_per_period(model, task.rpm) // samples_per_period) if samples_per_period else None
    return run(
        model,
        task.rpm,
        torque,
        transient_periods=transient,
        record_periods=record,
        initial_state=np.array(task.initial_state),
        method=method,
        bound=bound,
        series_stride=stride,
        locate_impacts=locate_impacts,
        limits=limits,
    )


def _run_batch(
    tasks: tuple[Task, ...],
    steps: int,
    torque: float,
    transient: int,
    record: int,
    bound: float,
    locate_impacts: bool = False,
    limits: Limits = DEFAULT_LIMITS,
    model: Model | None = None,
) -> list[RunResult]:
    """Independent speeds W at a time through the lane kernel, with one step count (the largest of
    their fixed batch's, so that each still meets the step rule)."""
    model = model if model is not None else _worker_model
    return run_lanes(
        model,
        [t.rpm for t in tasks],
        torque,
        transient_periods=transient,
        record_periods=record,
        initial_states=np.array([t.initial_state for t in tasks]),
        steps=steps,
        bound=bound,
        locate_impacts=locate_impacts,
        limits=limits,
    )


def _call(function, args: tuple, model: Model | None = None):
    return function(model if model is not None else _worker_model, *args)


def lane_batches(speeds, width: int, steps_of) -> list[tuple[list[int], int]]:
    """The independent speeds (ascending) cut into fixed batches of `width` neighbours, each with its
    step count: fixed by index, so that a resumed sweep runs every speed with the same steps."""
    out = []
    for first in range(0, len(speeds), width):
        indices = list(range(first, min(first + width, len(speeds))))
        out.append((indices, max(steps_of(float(speeds[i])) for i in indices)))
    return out


def chain_orders(direction: str, n: int) -> dict[str, list[int]]:
    """The order speeds run in, per chain (indices into the ascending speeds)."""
    up, down = list(range(n)), list(range(n - 1, -1, -1))
    return {
        "independent": {"independent": up},
        "up": {"up": up},
        "down": {"down": down},
        "both": {"up": up, "down": down},
    }[direction]


def run_chains(speeds, X0, chains, done, settings, executor, partial, progress, limits=DEFAULT_LIMITS):
    """Run what is not done: every chain's speeds in order, each from its predecessor's final state.
    `limits` reach every run, in whichever worker it runs (they are not in `settings`: they do not
    change a result, so a sweep resumed with other limits uses the speeds already stored)."""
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
            return [Task(name, i, float(speeds[i]), tuple(X0)) for i in order if (name, i) not in results]
        if cursor[name] >= len(order):
            return []
        i = order[cursor[name]]
        return [Task(name, i, float(speeds[i]), tuple(carried[name]))]

    args = (
        settings["torque"],
        settings["transient_periods"],
        settings["record_periods"],
        settings["method"],
        settings["bound"],
        settings["samples_per_period"],
        settings["locate_impacts"],
        limits,
    )
    in_flight = {}
    width = settings.get("lanes", 1)
    # independent speeds: slowest (lowest rpm, most steps per period) first, for balance; with
    # lanes, W neighbouring speeds per task
    for name in chains:
        pending = pending_tasks(name)
        if width > 1 and not continued[name]:
            by_index = {t.index: t for t in pending}
            for indices, steps in lane_batches(
                speeds, width, functools.partial(steps_per_period, executor.model)
            ):
                batch = tuple(by_index[i] for i in indices if i in by_index)
                if batch:
                    lane_args = (steps, args[0], args[1], args[2], args[4], args[6], limits)
                    in_flight[executor.submit_batch(batch, lane_args)] = batch
            continue
        for task in pending:
            in_flight[executor.submit(task, args)] = task
    while in_flight:
        finished = executor.wait(list(in_flight))
        for future in finished:
            task = in_flight.pop(future)
            if isinstance(task, tuple):  # a batch of lanes
                for one, result in zip(task, future.result()):
                    results[(one.chain, one.index)] = result
                    if partial is not None:
                        partial.save(one, result)
                if progress:
                    progress(len(task))
                continue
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


class Executor:
    """Local processes, a Dask cluster, or (one worker) this process: submit and wait."""

    def __init__(self, model: Model, workers: int | None, scheduler: str | None):
        # the entry points check it first; here too, so that no pool starts with a bad count
        self.model, self.workers, self.scheduler = model, check_workers(workers), scheduler
        self._pool = self._client = None

    def __enter__(self):
        if self.scheduler is not None:
            try:
                from distributed import Client  # noqa: PLC0415 (optional: the "cluster" extra)
            except ImportError:
                raise ModelgenError(
                    "scheduler= needs dask.distributed: pip install 'modelgen[cluster]'"
                ) from None
            self._client = _connect(Client, self.scheduler)
            self._model_future = self._client.scatter(self.model, broadcast=True)
        else:
            n = self.workers or os.cpu_count() or 1
            if n > 1:
                context = multiprocessing.get_context(
                    "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
                )
                self._pool = ProcessPoolExecutor(
                    n, mp_context=context, initializer=_init_worker, initargs=(self.model, os.getpid())
                )
        return self

    def submit(self, task: Task, args):
        if self._client is not None:
            return self._client.submit(_run_task, task, *args, model=self._model_future, pure=False)
        if self._pool is not None:
            return self._pool.submit(_run_task, task, *args)
        return _Done(_run_task(task, *args, model=self.model))

    def submit_batch(self, tasks: tuple[Task, ...], args):
        if self._client is not None:
            return self._client.submit(_run_batch, tasks, *args, model=self._model_future, pure=False)
        if self._pool is not None:
            return self._pool.submit(_run_batch, tasks, *args)
        return _Done(_run_batch(tasks, *args, model=self.model))

    def submit_call(self, function, args):
        """function(model, *args) where the runs are (a worker, the cluster, this process)."""
        if self._client is not None:
            return self._client.submit(_call, function, args, model=self._model_future, pure=False)
        if self._pool is not None:
            return self._pool.submit(_call, function, args)
        return _Done(_call(function, args, model=self.model))

    def gather(self, function, arguments: list[tuple]) -> list:
        """[function(model, *args) for args in arguments], run where the runs are, in that order."""
        futures = {self.submit_call(function, args): k for k, args in enumerate(arguments)}
        out: list = [None] * len(arguments)
        while futures:
            for future in self.wait(list(futures)):
                out[futures.pop(future)] = future.result()
        return out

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
            raise ClusterError(
                f"scheduler {address} does not answer ({exc.strerror or exc}): start it, or check the address"
            ) from None
    try:
        return client_type(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ClusterError(
            f"scheduler {address} does not answer as a Dask scheduler within {CONNECT_TIMEOUT:g} s "
            f"({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})"
        ) from None


class _Done:
    """A finished future, for running in this process."""

    def __init__(self, value):
        self._value = value

    def result(self):
        return self._value
