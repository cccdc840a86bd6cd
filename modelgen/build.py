"""Compile generated C into a shared library, cached by hash, and load it. Knows nothing of sympy.

The cache key is a hash of the source, the compiler's identity and the flags: the only things that
change the binary. A library is compiled to a private temporary name and renamed into place, so
two processes building at once both end with the same complete file.

Whatever goes wrong while compiling is a BuildError naming the compiler or the cache path and what
happened, so that `modelgen.runtime` falls back to CasADi (saying so once): no compiler, a compile
that fails, one that exits 0 without writing the library, one that runs longer than COMPILE_TIMEOUT
seconds (its whole process group is then killed), a `CC` that shlex cannot split, a write in the
cache that fails (a full disk: ENOSPC). A cache folder that cannot be one (a file, read-only, a
symbolic link loop) is a PathError, refused before compiling.

Beside each library its size and sha256 are kept (NAME-KEY.so.sha256, written at build time). A
library is loaded only if its bytes match them, and from a private copy of exactly those bytes, so a
cached file cut short, emptied or changed (by a full disk, a killed copy, a user) is never mapped:
it is rebuilt, saying so, and a file damaged while a process runs cannot bring that process down.
"""

from __future__ import annotations

import ctypes
import errno
import hashlib
import os
import shlex
import shutil
import signal
import subprocess
import tempfile
import warnings
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path

from modelgen.errors import BuildError, PathError
from modelgen.fileio import check_output_folder, write_atomic

# Seconds a compiler call may take before it is stopped (a compiler that never returns would hang
# modelgen): the largest generated model compiles in well under a minute; tests lower it.
COMPILE_TIMEOUT = 600.0
# Seconds `CC --version` may take (it names the compiler in the cache key).
VERSION_TIMEOUT = 30.0

# -fno-tree-slp-vectorize: gcc's straight-line vectoriser pairs the right-hand side's scalar
# updates into shuffled vector code that lengthens the integrator's dependency chain (1.2x slower
# per RK4 step, measured by benchmarks/sweep.py); loop vectorisation stays on.
CFLAGS = ("-O2", "-fno-tree-slp-vectorize", "-std=c99", "-fPIC", "-shared", "-Wall", "-Wextra", "-Werror")
# The lane build (NAME_run_rk4_lanes, `vector_flags`): the whole straight-line step vectorised
# across lanes for this CPU; no contraction into FMA, so that every lane's arithmetic is the scalar
# build's operation for operation (the scalar build targets baseline x86-64, which has no FMA).
# The plain lanes evaluate each mesh's dead zone by nested conditionals, which gcc vectorises only
# where it may evaluate both branches: no floating-point traps to keep (-fno-trapping-math; it
# changes no rounding, so the lanes stay equal to the scalar kernel bit for bit). Measured: the
# face gear's plain lanes from 43-46 to 20-30 ns per trajectory-step on AVX2 (its right-hand side
# had stayed a scalar loop over the lanes), planetary4's from about 900 to about 280 ns.
VECTOR_CFLAGS = (
    "-O3",
    "-march=native",
    "-mprefer-vector-width=512",
    "-ffp-contract=off",
    "-fno-trapping-math",
    "-fopenmp-simd",
    "-DMODELGEN_SIMD",
    "-std=c99",
    "-fPIC",
    "-shared",
    "-Wall",
    "-Wextra",
    "-Werror",
)


@lru_cache(maxsize=1)
def host_cpu() -> str:
    """This CPU's model and instruction-set flags (a -march=native build is only for it)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        import platform

        return f"{platform.machine()} {platform.processor()}"
    fields = {}
    for line in text.splitlines():
        if not line.strip():
            break  # the first processor is enough
        key, _, value = line.partition(":")
        fields[key.strip()] = value.strip()
    return f"{fields.get('model name', '')} | {fields.get('flags', fields.get('Features', ''))}"


def lane_width() -> int:
    """Lanes of the vector build for this CPU: 8 with AVX-512, 4 with AVX2, else 1;
    $MODELGEN_LANES (1, 2, 4, 8 or 16) chooses another."""
    chosen = os.environ.get("MODELGEN_LANES")
    if chosen:
        if chosen not in ("1", "2", "4", "8", "16"):
            raise BuildError(f"MODELGEN_LANES={chosen!r} is refused: choose 1, 2, 4, 8 or 16")
        return int(chosen)
    flags = set(host_cpu().split("|")[-1].split())
    return 8 if "avx512f" in flags else 4 if "avx2" in flags else 1


# A model of several meshes: its scalar build is for this CPU too, its dead zones as selects
# (blends, as in the lanes), without contraction into FMA (so the same rounding as a baseline build
# and as the lanes): planetary4's sweeps 1.2-1.5x faster, to the bit the same (measured 2026-12-17;
# the face gear's are not faster, so the one-mesh build stays baseline).
MESHES_SCALAR_CFLAGS = ("-fno-trapping-math", "-march=native", "-ffp-contract=off")


def scalar_flags(meshes: int = 1) -> tuple[str, ...]:
    """The scalar build's flags for a model of `meshes` meshes (where there are several: its dead
    zones as selects, not branches, built for this CPU; the same rounding)."""
    return (*CFLAGS, *(MESHES_SCALAR_CFLAGS if meshes > 1 else ()))


def vector_flags(name: str, width: int, meshes: int = 1) -> tuple[str, ...]:
    """The lane build's flags for model `name` with `width` lanes (width 1: the scalar flags) and
    `meshes` meshes."""
    lanes = f"-D{name.upper()}_LANES={width}"
    if width == 1:
        return (*scalar_flags(meshes), lanes)
    return (*VECTOR_CFLAGS, lanes)


def cache_dir() -> Path:
    """$MODELGEN_CACHE_DIR, else $XDG_CACHE_HOME/modelgen, else ~/.cache/modelgen."""
    if os.environ.get("MODELGEN_CACHE_DIR"):
        return Path(os.environ["MODELGEN_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "modelgen"


def compiler() -> list[str]:
    """The C compiler command: $CC (split as a shell would), else cc."""
    chosen = os.environ.get("CC") or "cc"
    try:
        command = shlex.split(chosen)
    except ValueError as exc:  # an unterminated quote or a trailing backslash
        raise BuildError(f"CC={chosen!r} is refused: {exc} (write it as a shell would)") from None
    if not command:
        raise BuildError(f"CC={chosen!r} is refused: it names no compiler")
    return command


def _run_compiler(command: list[str], timeout: float, limit: str) -> subprocess.CompletedProcess:
    """Run `command` in its own process group; kill the whole group if it outlives `timeout` seconds
    (`limit` names the constant) or this process is interrupted. The group, not the driver alone:
    a driver's children (cc1, as) left running would hold its pipes open and hang the wait."""
    try:
        proc = subprocess.Popen(
            command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True
        )
    except OSError as exc:
        raise BuildError(f"the C compiler '{command[0]}' does not run: {exc}") from None
    with proc:
        try:
            out, err = proc.communicate(timeout=timeout)
        except BaseException as exc:  # the timeout, Ctrl-C, anything: the compiler does not outlive us
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            proc.communicate()
            if isinstance(exc, subprocess.TimeoutExpired):
                raise BuildError(
                    f"the C compiler '{command[0]}' did not finish in {timeout:g} s and was stopped "
                    f"(modelgen.build.{limit}; command: {shlex.join(command)})"
                ) from None
            raise
    return subprocess.CompletedProcess(command, proc.returncode, out, err)


@lru_cache(maxsize=8)
def _compiler_identity(command: tuple[str, ...]) -> str:
    if shutil.which(command[0]) is None:
        raise BuildError(f"no C compiler: '{command[0]}' is not on PATH (set CC to choose one)")
    out = _run_compiler([*command, "--version"], VERSION_TIMEOUT, "VERSION_TIMEOUT")
    if out.returncode != 0:
        raise BuildError(f"the C compiler '{command[0]}' does not run: {out.stderr.strip()[:300]}")
    return out.stdout.strip()


def library_path(
    source: str, name: str, headers: Mapping[str, str] | None = None, flags: tuple[str, ...] = CFLAGS
) -> Path:
    """Where the library built from `source` (and the `headers` it includes) with `flags` lives in
    the cache; a build for the host CPU (-march=native) is keyed by the CPU's model and flags too,
    so that a cache shared between machines never loads code built for another CPU."""
    command = tuple(compiler())
    included = [part for file, text in sorted((headers or {}).items()) for part in (file, text)]
    cpu = [host_cpu()] if "-march=native" in flags else []
    key = hashlib.sha256(
        "\0".join([source, *included, _compiler_identity(command), *command, *flags, *cpu]).encode()
    ).hexdigest()[:24]
    return cache_dir() / f"{name}-{key}.so"


def _checksum_path(library: Path) -> Path:
    return library.with_name(library.name + ".sha256")


def _checksum(data: bytes) -> str:
    return f"{hashlib.sha256(data).hexdigest()} {len(data)}\n"


def _damage(library: Path) -> tuple[bytes | None, str | None]:
    """The library's bytes if they match the size and sha256 kept beside it, else why not."""
    try:
        expected = _checksum_path(library).read_text()
    except OSError:
        return None, "no checksum beside it"
    try:
        data = library.read_bytes()
    except OSError as exc:
        return None, f"unreadable ({exc.strerror or exc})"
    if _checksum(data) == expected:
        return data, None
    size = expected.split()[-1] if len(expected.split()) == 2 else "?"
    if size != str(len(data)):
        return None, f"{len(data)} bytes where {size} were built"
    return None, "its sha256 differs from the one recorded at build time"


def _check_cache_folder(folder: Path) -> None:
    """Refuse a cache folder that cannot be made or written (a file, read-only, a symbolic link loop
    or one leading nowhere) in one line, and make it."""
    what = "MODELGEN_CACHE_DIR" if os.environ.get("MODELGEN_CACHE_DIR") else "the compile cache"
    remedy = "the compiled models are kept there: set MODELGEN_CACHE_DIR to a writable folder"
    try:
        check_output_folder(folder, what)
    except PathError as exc:
        raise PathError(f"{exc} ({remedy})") from None
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise PathError(f"{what} {folder} is refused: {_folder_reason(folder, exc)} ({remedy})") from None


def _folder_reason(folder: Path, exc: OSError) -> str:
    """Why `folder` could not be made, in words (a symbolic link on its way is the usual culprit)."""
    try:
        os.stat(folder)
    except OSError as found:
        if found.errno == errno.ELOOP:
            return "it passes through a symbolic link loop (too many levels of symbolic links)"
    for part in (folder, *folder.parents):
        if part.is_symlink() and not part.exists():
            return f"{part} is a symbolic link that leads nowhere"
    if exc.errno == errno.EEXIST:
        return "it exists and is not a folder"
    return _reason(exc)


def _reason(exc: OSError) -> str:
    """An OSError in words ("no space left on device"), with the file it names if any."""
    words = (
        exc.strerror or (os.strerror(exc.errno) if exc.errno else str(exc) or type(exc).__name__)
    ).lower()
    return f"{words} ({exc.filename})" if exc.filename else words


def build(
    source: str, name: str, headers: Mapping[str, str] | None = None, flags: tuple[str, ...] = CFLAGS
) -> Path:
    """Return the cached library for `source`, compiling it first if it is missing or damaged.
    `headers`: file name -> text of the headers the source includes ("NAME.h"), written beside it."""
    for file in headers or {}:
        if Path(file).name != file or not file.endswith(".h"):
            raise BuildError(f"header {file!r} is refused: a header is a plain file name ending in .h")
    target = library_path(source, name, headers, flags)
    if target.exists():
        data, damage = _damage(target)
        if data is not None:
            return target
        if _checksum_path(target).exists():  # a library built before checksums were kept is rebuilt quietly
            warnings.warn(
                f"modelgen: the cached library {target} is damaged ({damage}): it is compiled again",
                RuntimeWarning,
                stacklevel=2,
            )
    _check_cache_folder(target.parent)
    try:
        with tempfile.TemporaryDirectory(dir=target.parent, prefix=f".{name}-build-") as tmp:
            c_file = Path(tmp) / f"{name}.c"
            c_file.write_text(source)
            for file, text in (headers or {}).items():
                (Path(tmp) / file).write_text(text)
            so_tmp = Path(tmp) / f"{name}.so"
            command = [*compiler(), *flags, str(c_file), "-o", str(so_tmp), "-lm"]
            result = _run_compiler(command, COMPILE_TIMEOUT, "COMPILE_TIMEOUT")
            if result.returncode != 0:
                raise BuildError(f"compiling {name} failed ({shlex.join(command)}):\n{result.stderr.strip()}")
            if not so_tmp.is_file() or so_tmp.stat().st_size == 0:
                raise BuildError(
                    f"the C compiler '{command[0]}' exited 0 but wrote no library "
                    f"({shlex.join(command)} left {'an empty file' if so_tmp.is_file() else 'nothing'})"
                )
            # the checksum first: a reader that finds the new library finds its checksum too
            write_atomic(_checksum_path(target), _checksum(so_tmp.read_bytes()))
            os.replace(so_tmp, target)
    except (OSError, PathError) as exc:  # a full disk (ENOSPC), a folder planted where the library goes
        reason = _reason(exc) if isinstance(exc, OSError) else str(exc)
        raise BuildError(f"building {name} in the compile cache {target.parent} failed: {reason}") from None
    return target


def load(path: Path) -> ctypes.CDLL:
    """Load a built library from a private copy of its verified bytes (see the module docstring)."""
    path = Path(path)
    data, damage = _damage(path)
    if data is None:
        raise BuildError(f"loading {path} refused: {damage} (build it with modelgen.build.build)")
    try:
        try:
            fd, copy = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}-load-", suffix=".so")
        except OSError:  # a cache one may read but not write: the system's temporary folder
            fd, copy = tempfile.mkstemp(prefix=f".{path.stem}-load-", suffix=".so")
    except OSError as exc:
        raise BuildError(f"loading {path} failed: no private copy could be made ({_reason(exc)})") from None
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        return ctypes.CDLL(copy)  # the mapping outlives the name removed below
    except OSError as exc:  # a full disk (ENOSPC), or bytes that are no library
        raise BuildError(f"loading {path} failed: {_reason(exc) if exc.errno else exc}") from None
    finally:
        Path(copy).unlink(missing_ok=True)
