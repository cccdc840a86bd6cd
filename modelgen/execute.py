"""Where many runs run: this process, local worker processes, or a Dask cluster, and their lifetime.

An `Executor` holds the model where the work runs and calls `function(model, *args)` there
(`submit`, `gather`): in this process (one worker), in local worker processes (which die with the
caller, even under SIGKILL, and leave Ctrl-C to it) or on a Dask cluster. Sweeps, basins and regime
charts borrow it; what a task is stays with them (`modelgen.sweeps.chains`).
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import socket
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

from modelgen.errors import ClusterError, ModelgenError
from modelgen.runtime import Model
from modelgen.value_rules import check_workers

# ---- the worker processes --------------------------------------------------------------------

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


def _call(function, args: tuple, model: Model | None = None):
    return function(model if model is not None else _worker_model, *args)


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
            try:
                # a key of its own (hash=False): a client that closed a moment ago, on the same
                # model, may still be releasing the content-hashed key when this one replicates it
                self._model_future = self._client.scatter(self.model, broadcast=True, hash=False)
                self._identity = identity(self.model)
                _check_workers(self._client, self._model_future, self._identity)
            except BaseException:
                self._client.close()
                raise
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

    def submit(self, function: Callable, args: tuple):
        """A future of function(model, *args), run where the runs are (a worker, the cluster, this process)."""
        if self._client is not None:
            return self._client.submit(
                _call_checked, function, args, self._identity, model=self._model_future, pure=False
            )
        if self._pool is not None:
            return self._pool.submit(_call, function, args)
        return _Done(_call(function, args, model=self.model))

    def gather(self, function: Callable, arguments: list[tuple]) -> list:
        """[function(model, *args) for args in arguments], run where the runs are, in that order."""
        futures = {self.submit(function, args): k for k, args in enumerate(arguments)}
        out: list = [None] * len(arguments)
        while futures:
            for future in self.wait(list(futures)):
                k = futures.pop(future)
                out[k] = self._result(future, k, len(arguments))
        return out

    def _result(self, future, k: int, n: int):
        """A task's result; on a cluster, a task whose workers kept dying is named (Dask runs a lost
        worker's tasks again elsewhere, up to distributed.scheduler.allowed-failures times)."""
        try:
            return future.result()
        except Exception as exc:
            if self._client is None or type(exc).__name__ != "KilledWorker":
                raise
            raise ClusterError(
                f"task {k + 1} of {n} failed on {self.scheduler}: every worker it ran on died "
                f"({str(exc).splitlines()[0]}); what a resumable store holds is kept"
            ) from None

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


def check_scheduler(scheduler: str | None) -> str | None:
    """`scheduler` as given (None: local processes), refused in one line if it is not an address
    (`scheduler_address`): what every fanning-out entry point checks before any work."""
    if scheduler is not None:
        scheduler_address(scheduler)
    return scheduler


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


def identity(model: Model) -> dict[str, object]:
    """What decides a run's numbers besides its inputs: the versions of modelgen, sympy (which
    derived the generated files) and numpy (the input tables), the generated model's input hash
    and the backend that runs it (the C, or CasADi where no compiler works). The lane width is
    not among them: every lane equals the scalar run bit for bit, on any CPU."""
    from importlib.metadata import PackageNotFoundError, version  # noqa: PLC0415

    def of(package: str) -> str:
        try:
            return version(package)
        except PackageNotFoundError:
            return "not installed"

    return {
        "modelgen": of("modelgen"),
        "sympy": of("sympy"),
        "numpy": of("numpy"),
        "model": f"{model.name} {model.generated.input_hash}",
        "backend": "CasADi (no C compiler)"
        if getattr(model.backend, "fallback", False)
        else model.backend.name,
    }


_checked: set[tuple] = set()  # on a worker: the identities it was found to share


def _call_checked(function, args: tuple, expected: dict, model: Model):
    """`_call` on a Dask worker, once it is known to compute the client's numbers: a worker that
    joined after the run began is checked at its first task."""
    key = tuple(sorted(expected.items()))
    if key not in _checked:
        _refuse_other_numbers(_worker_address(), identity(model), expected)
        _checked.add(key)
    return _call(function, args, model)


def _worker_address() -> str:
    from distributed import get_worker  # noqa: PLC0415 (runs on a Dask worker)

    return get_worker().address


def _identity_there(model: Model) -> tuple[str, dict[str, object]]:
    return _worker_address(), identity(model)  # by name: the worker's own modelgen answers


def _refuse_other_numbers(worker: str, there: dict, here: dict) -> None:
    differ = [f"{k} {there.get(k)} where this process has {v}" for k, v in here.items() if there.get(k) != v]
    if differ:
        raise ClusterError(
            f"worker {worker} is refused: it would compute other numbers ({'; '.join(differ)})"
        )


def _check_workers(client, model_future, here: dict) -> None:
    """Refuse, naming it, a worker of the cluster that would compute other numbers than here (a
    worker that joins later is checked at its first task)."""
    workers = sorted(client.scheduler_info().get("workers", {}))
    # loosely bound (allow_other_workers): a worker that leaves meanwhile leaves its check to
    # another rather than waiting for it forever; a worker's first task checks it in any case
    futures = [
        client.submit(
            _call, _identity_there, (), model=model_future, workers=[w], allow_other_workers=True, pure=False
        )
        for w in workers
    ]
    for future in futures:
        _refuse_other_numbers(*future.result(), here)


class _Done:
    """A finished future, for running in this process."""

    def __init__(self, value):
        self._value = value

    def result(self):
        return self._value
