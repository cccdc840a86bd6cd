"""Whole-or-nothing file writes, and the checks that a path given is of the kind expected.

A reader never sees half a file and two writers never mix. The checks run before any work, so a
path that cannot be used is refused at once, naming the path and the rule, not after an hour's sweep.
"""

from __future__ import annotations

import math
import os
import stat
import tempfile
import tomllib
from pathlib import Path

from modelgen.errors import ModelgenError, ParameterError, PathError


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


MAX_INPUT_BYTES = 4 * 1024**2  # a model or parameter file is a few kB; anything over 4 MiB is refused unread
MAX_TOML_DEPTH = 16  # tables and arrays within each other (a model file needs three)


def _open_regular(path: Path, what: str) -> int:
    """An open descriptor of `path`, which must be a regular file (not a folder, FIFO, device or
    socket); opened without blocking, so a FIFO cannot hang the check."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise PathError(f"{what} {path} does not exist") from None
    except OSError as exc:
        raise PathError(f"{what} {path} cannot be read: {_reason(exc)}") from None
    mode = os.fstat(fd).st_mode
    if not stat.S_ISREG(mode):
        os.close(fd)
        kind = (
            "a folder: give a file" if stat.S_ISDIR(mode) else "not a regular file (a device, FIFO or socket)"
        )
        raise PathError(f"{what} {path} is {kind}")
    return fd


def check_input_file(path: str | os.PathLike, what: str) -> Path:
    """`path` must be an existing, readable regular file (`what` names the option, e.g. '--params')."""
    path = Path(path)
    os.close(_open_regular(path, what))
    return path


def read_text(path: str | os.PathLike, what: str, max_bytes: int = MAX_INPUT_BYTES) -> str:
    """The UTF-8 text of the regular file `path`, refused by size before reading if it holds more
    than `max_bytes`, and refused if it is not UTF-8 (naming the first bad byte)."""
    path = Path(path)
    fd = _open_regular(path, what)
    try:
        size = os.fstat(fd).st_size
        if size > max_bytes:
            raise PathError(f"{what} {path} is refused: {size} bytes, more than the limit of {max_bytes}")
        chunks, total = [], 0
        while total <= max_bytes:  # the file may grow while it is read: never more than the limit
            chunk = os.read(fd, max_bytes + 1 - total)
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    except OSError as exc:
        raise PathError(f"{what} {path} cannot be read: {_reason(exc)}") from None
    finally:
        os.close(fd)
    if total > max_bytes:
        raise PathError(f"{what} {path} is refused: more than the limit of {max_bytes} bytes")
    data = b"".join(chunks)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise PathError(
            f"{what} {path} is not UTF-8 text: byte 0x{data[exc.start]:02x} on line {line} "
            "(save the file as UTF-8)"
        ) from None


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


class _RefusedNumber(ValueError):
    pass


def _float(text: str) -> float:
    """A TOML float that stays what it says: refused when it under- or overflows a double."""
    value = float(text)
    digits = text.replace("_", "").lower().lstrip("+-")
    if math.isinf(value) and digits not in ("inf",):
        raise _RefusedNumber(f"the number {text} is beyond the range of a double (about 1.8e308)")
    if value == 0 and any(ch in "123456789" for ch in digits.split("e")[0]):
        raise _RefusedNumber(f"the number {text} is below the smallest double and would become 0")
    return value


def _check_shape(data: dict, where: str, error: type[ModelgenError]) -> None:
    """Refuse nesting deeper than MAX_TOML_DEPTH and integers no double can hold."""
    stack: list[tuple[object, int]] = [(data, 0)]
    while stack:
        value, depth = stack.pop()
        if depth > MAX_TOML_DEPTH:
            raise error(f"{where} nests tables or arrays more than {MAX_TOML_DEPTH} deep")
        if isinstance(value, dict):
            stack.extend((v, depth + 1) for v in value.values())
        elif isinstance(value, list):
            stack.extend((v, depth + 1) for v in value)
        elif isinstance(value, int) and not isinstance(value, bool) and abs(value) > 2**1023:
            raise error(f"{where} holds an integer beyond the range of a double (about 1.8e308)")


def parse_toml(text: str, where: str, error: type[ModelgenError] = ParameterError) -> dict:
    """`text` as TOML, refused by `error` naming `where` when it is not valid TOML, nests too deep,
    or holds a number a double cannot hold (1e-400 would silently become 0)."""
    try:
        data = tomllib.loads(text, parse_float=_float)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{where} is not valid TOML: {exc}") from None
    except _RefusedNumber as exc:
        raise error(f"{where}: {exc}") from None
    except RecursionError:
        raise error(f"{where} nests tables or arrays more than {MAX_TOML_DEPTH} deep") from None
    except ValueError as exc:  # an integer of more digits than Python converts
        raise error(f"{where} holds a number that cannot be read: {str(exc).split(':')[0]}") from None
    _check_shape(data, where, error)
    return data


def read_toml(path: str | os.PathLike, what: str, error: type[ModelgenError] = ParameterError) -> dict:
    """The TOML file `path` as a dict; a missing, unreadable, oversized, non-UTF-8 or malformed
    file is refused by name (`what` says what it is, e.g. 'parameter file')."""
    return parse_toml(read_text(path, what), f"{what} {path}", error)
