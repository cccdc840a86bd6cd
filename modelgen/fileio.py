"""Whole-or-nothing file writes, and the checks that a path given is of the kind expected.

A reader never sees half a file and two writers never mix. The checks run before any work, so a
path that cannot be used is refused at once, naming the path and the rule, not after an hour's sweep.
"""

from __future__ import annotations

import os
import tempfile
import tomllib
from pathlib import Path

from modelgen.errors import ParameterError, PathError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(path: Path, data: bytes | str) -> None:
    """Write `data` to `path` via a temporary file in the same folder and an atomic rename."""
    path = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else data
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise PathError(f"{path} cannot be written: {_reason(exc)}") from None
    try:
        os.chmod(tmp, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as handle:
            handle.write(payload)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise PathError(f"{path} cannot be written: {_reason(exc)}") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _reason(exc: OSError) -> str:
    return exc.strerror.lower() if exc.strerror else str(exc)


def check_input_file(path: str | os.PathLike, what: str) -> Path:
    """`path` must be an existing, readable file (`what` names the option, e.g. '--params')."""
    path = Path(path)
    if path.is_dir():
        raise PathError(f"{what} {path} is a folder: give a file")
    if not path.exists():
        raise PathError(f"{what} {path} does not exist")
    try:
        with open(path, "rb"):
            pass
    except OSError as exc:
        raise PathError(f"{what} {path} cannot be read: {_reason(exc)}") from None
    return path


def _folder_problem(folder: Path) -> str | None:
    """Why files cannot be written in `folder` (made if missing), or None."""
    existing = folder
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        return f"{existing} is a file, not a folder"
    try:
        fd, probe = tempfile.mkstemp(dir=existing, prefix=".modelgen-write-check-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        return f"{existing} is not writable ({_reason(exc)})"
    return None


def check_output_folder(folder: str | os.PathLike, what: str) -> Path:
    """`folder` must be a folder that exists and is writable, or can be made in one that is.

    Writability is tried (a temporary file made and removed in the nearest existing folder), not
    inferred from permission bits, which say nothing to root or on a read-only mount.
    """
    folder = Path(folder)
    problem = _folder_problem(folder)
    if problem:
        raise PathError(f"{what} {folder} is refused: {problem}")
    return folder


def check_output_file(path: str | os.PathLike, what: str) -> Path:
    """`path` must be a file that can be written: not a folder, in a folder that is writable."""
    path = Path(path)
    if path.is_dir():
        raise PathError(f"{what} {path} is refused: it is a folder, give a file name")
    problem = _folder_problem(path.parent)
    if problem:
        raise PathError(f"{what} {path} is refused: {problem}")
    return path


def read_toml(path: str | os.PathLike, what: str) -> dict:
    """The TOML file `path` as a dict; a missing, unreadable or malformed file is refused by name
    (`what` says what it is, e.g. 'parameter file')."""
    path = check_input_file(path, what)
    try:
        with open(path, "rb") as handle:
            return tomllib.load(handle)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{what} {path} is not valid TOML: {exc}") from None
