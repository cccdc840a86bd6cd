"""A user's generated model folder carried to a worker that cannot see it (a Dask worker on another
machine, in another working directory): read file by file on the client, written on the worker
under its own compile cache, keyed by the files' sha256, whole or not at all. The worker then loads
it as any generated folder, and builds its C through its own hash-keyed cache."""

from __future__ import annotations

import errno
import hashlib
import os
import shutil
import tempfile
from pathlib import Path, PurePosixPath

from modelgen import build
from modelgen.errors import GeneratedFilesError
from modelgen.manifest import GeneratedModel

MAX_CARRIED_BYTES = 256 * 2**20  # a generated folder is a few MB (planetary5's CasADi files the most)

Files = tuple[tuple[str, bytes], ...]


def folder_files(generated: GeneratedModel) -> Files:
    """The files of a generated folder that the runtime reads (model.json, the C source and
    header, each function's CasADi file), as (path relative to the folder, bytes): whatever else
    a user keeps beside them stays at home."""
    root = generated.root
    names = ["model.json", generated.c_source, generated.c_header]
    names += sorted({fn.casadi_file for fn in generated.functions.values()})
    files = tuple((name, (root / name).read_bytes()) for name in dict.fromkeys(names))
    size = sum(len(data) for _, data in files)
    if size > MAX_CARRIED_BYTES:
        raise GeneratedFilesError(
            f"model folder {root} is refused: its {size} bytes of generated files exceed the "
            f"{MAX_CARRIED_BYTES} a worker is sent"
        )
    return files


def holds(root: Path, files: Files) -> bool:
    """Whether `root` is already the folder `files` were read from (its model.json the same bytes)."""
    manifest = dict(files).get("model.json")
    try:
        return manifest is not None and (root / "model.json").read_bytes() == manifest
    except OSError:
        return False


def materialize(name: str, files: Files) -> Path:
    """The folder on this machine holding `files` (cache/models/NAME-HASH/NAME), written first if
    missing: in a temporary folder renamed into place, so that a worker never loads half of it."""
    for relative, _ in files:
        parts = PurePosixPath(relative).parts
        if not parts or PurePosixPath(relative).is_absolute() or any(p in ("", ".", "..") for p in parts):
            raise GeneratedFilesError(f"carried file {relative!r} is refused: a path inside the model folder")
    if not name.isidentifier() or "model.json" not in dict(files):
        raise GeneratedFilesError(
            f"carried model {name!r} is refused: a model's name and its model.json are needed"
        )
    digest = hashlib.sha256()
    for relative, data in files:
        digest.update(relative.encode() + b"\0" + hashlib.sha256(data).digest())
    home = build.cache_dir() / "models"
    place = home / f"{name}-{digest.hexdigest()[:24]}"
    if (place / name / "model.json").is_file():
        return place / name
    try:
        home.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=home))
        for relative, data in files:
            path = staging / name / relative
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
        try:
            os.rename(staging, place)
        except OSError as exc:  # another process of this worker wrote it first: theirs is the same
            shutil.rmtree(staging, ignore_errors=True)
            if (
                exc.errno not in (errno.EEXIST, errno.ENOTEMPTY)
                or not (place / name / "model.json").is_file()
            ):
                raise
    except OSError as exc:
        raise GeneratedFilesError(
            f"the carried model {name!r} could not be written under {home} ({exc.strerror or exc})"
        ) from None
    return place / name
