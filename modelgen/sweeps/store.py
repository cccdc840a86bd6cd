"""The store of a sweep: PATH.partial/ with one checksummed file per finished speed, and resuming.

Each speed file starts with a line holding its sha256 and carries the store's fingerprint (everything
the numbers depend on), so a resumed sweep verifies every file it uses: a damaged one is computed again
with a warning naming it; one from another sweep is refused by name; a stray file is left alone.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import re
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from modelgen.errors import PathError, StoreError, StoreWarning
from modelgen.fileio import write_atomic
from modelgen.runtime import Model
from modelgen.simulate import (
    MIN_STEPS_PER_MESH_PERIOD,
    STEPS_PER_INPUT_HARMONIC,
    STEPS_PER_NATURAL_PERIOD,
    RunResult,
)
from modelgen.sweeps.execute import Task

FORMAT = 1  # of the partial files and the fingerprint


def sweep_fingerprint(model: Model, speeds: np.ndarray, X0: np.ndarray, settings: dict) -> str:
    """Everything the numbers depend on; a store is resumed only under the same fingerprint."""
    values = {k: (list(v) if isinstance(v, tuple) else v) for k, v in model.params.values.items()}
    text = json.dumps(
        {
            "format": FORMAT,
            "model": model.generated.input_hash,
            "case": str(model.case),
            "parameters": values,
            # what the generated code receives, whatever supplied it (the 8DOF drive's own values too)
            "p": model.parameter_vector(settings["torque"]).tolist(),
            "inputs": [dataclasses.asdict(s) for s in model.input_series()],
            "rpm": speeds.tolist(),
            "initial_state": X0.tolist(),
            "steps": step_rule(),
            **settings,
        },
        sort_keys=True,
        default=str,
    )
    return hashlib.sha256(text.encode()).hexdigest()


def step_rule() -> dict:
    return {
        "per_natural_period": STEPS_PER_NATURAL_PERIOD,
        "per_input_harmonic": STEPS_PER_INPUT_HARMONIC,
        "minimum": MIN_STEPS_PER_MESH_PERIOD,
    }


_SPEED_FILE = re.compile(r"(independent|up|down)-(\d{6})\.npz")
_MAGIC = b"modelgen-speed sha256 "


class _Damaged(Exception):
    """A speed file that cannot be used (internal: its speed is computed again)."""


class PartialStore:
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
            raise StoreError(
                f"{self.root} holds part of a different sweep (its arguments differ): "
                "use another store path, or delete that folder to start afresh"
            )
        done = {}
        for path in sorted(self.root.iterdir()):
            if path.name == "fingerprint":
                continue
            if path.name.startswith(".") and path.name.endswith(".tmp"):  # a write cut short by a kill
                path.unlink(missing_ok=True)
                continue
            match = _SPEED_FILE.fullmatch(path.name)
            if not (match and path.is_file() and match[1] in chains and int(match[2]) < len(speeds)):
                warnings.warn(
                    f"modelgen: {path} is not a speed file of this sweep: it is ignored and left in place",
                    StoreWarning,
                    stacklevel=3,
                )
                self.strays.add(path.name)
                continue
            key = (match[1], int(match[2]))
            try:
                result, fingerprint = self._read(path, key, speeds)
            except _Damaged as exc:
                warnings.warn(
                    f"modelgen: {path} is damaged ({exc}): that speed is computed again",
                    StoreWarning,
                    stacklevel=3,
                )
                continue
            if fingerprint != self.fingerprint:
                raise StoreError(
                    f"{path} belongs to another sweep (its fingerprint differs from this store's): "
                    f"remove that file to compute its speed again, or delete {self.root} to start afresh"
                )
            if result.rpm != float(speeds[key[1]]):
                warnings.warn(
                    f"modelgen: {path} is damaged (its speed {result.rpm:g} is not the store's "
                    f"{float(speeds[key[1]]):g}): that speed is computed again",
                    StoreWarning,
                    stacklevel=3,
                )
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
        if head[len(_MAGIC) :] != hashlib.sha256(payload).hexdigest().encode():
            raise _Damaged("its sha256 differs from the one it was written with")
        try:
            with np.load(io.BytesIO(payload), allow_pickle=False) as data:
                fingerprint = str(data["fingerprint"])
                if (str(data["chain"]), int(data["index"])) != key:
                    raise _Damaged("its chain and index differ from its name")
                result = RunResult(
                    speed=float(data["rpm"]),
                    load=float(data["torque"]),
                    method=str(data["method"]),
                    steps_per_period=int(data["steps_per_period"]),
                    poincare=data["poincare"],
                    final_state=data["final_state"],
                    delta=tuple(map(float, data["delta"])),
                    force=tuple(map(float, data["force"])),
                    separation_periods=int(data["separation_periods"]),
                    backside_periods=int(data["backside_periods"]),
                    diverged=bool(data["diverged"]),
                    reason=str(data["reason"]),
                    series=data["series"] if data["series"].size else None,
                    series_dt=float(data["series_dt"]),
                    locate_impacts=bool(data["locate_impacts"]),
                    split_steps=int(data["split_steps"]),
                )
        except _Damaged:
            raise
        except Exception as exc:  # noqa: BLE001 (whatever np.load makes of it, the file is unusable)
            raise _Damaged(f"unreadable: {type(exc).__name__}") from None
        return result, fingerprint

    def save(self, task: Task, r: RunResult) -> None:
        buffer = io.BytesIO()
        np.savez(
            buffer,
            fingerprint=self.fingerprint,
            chain=task.chain,
            index=task.index,
            rpm=r.rpm,
            torque=r.torque,
            method=r.method,
            steps_per_period=r.steps_per_period,
            poincare=r.poincare,
            final_state=r.final_state,
            delta=np.array(r.delta),
            force=np.array(r.force),
            separation_periods=r.separation_periods,
            backside_periods=r.backside_periods,
            diverged=r.diverged,
            reason=r.reason,
            series=r.series if r.series is not None else np.empty(0),
            series_dt=r.series_dt,
            locate_impacts=r.locate_impacts,
            split_steps=r.split_steps,
        )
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


def load_finished(path: Path, fingerprint: str) -> xr.Dataset:
    try:
        dataset = xr.load_dataset(path, engine="scipy")
    except Exception as exc:  # noqa: BLE001 (any unreadable file is the same problem for the user)
        raise StoreError(
            f"store {path} exists but is not a modelgen sweep ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__}): "
            "use another path, or delete it to compute the sweep again"
        ) from None
    if dataset.attrs.get("fingerprint") != fingerprint:
        raise StoreError(
            f"store {path} holds a different sweep (its arguments differ): use another path or delete it"
        )
    return dataset
