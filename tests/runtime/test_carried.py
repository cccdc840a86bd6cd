"""A user's generated folder carried to a worker: read whole, written whole under the worker's
cache (keyed by content), reused, and refused where a carried path would leave the folder."""

from __future__ import annotations

import pickle
import shutil

import pytest

import modelgen
from modelgen.errors import GeneratedFilesError
from modelgen.resources import generated_dir
from modelgen.runtime.carried import folder_files, holds, materialize


def test_a_carried_folder_is_written_once_and_loads_as_the_original(tmp_path, monkeypatch):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path / "cache"))
    files = folder_files(modelgen.load_model(model="spur").generated)
    assert {"model.json", "spur.c", "spur.h"} <= set(dict(files)) and "derivation.md" not in dict(files)
    first = materialize("spur", files)
    assert holds(first, files) and first.name == "spur"
    assert materialize("spur", files) == first  # reused, not written again
    original = modelgen.load_model(model="spur")
    again = modelgen.load_model(model=str(first))
    assert again.generated.input_hash == original.generated.input_hash


@pytest.mark.parametrize("path", ["../escape.c", "/etc/passwd", "a/../../b", ""])
def test_a_carried_path_that_would_leave_the_folder_is_refused(path, tmp_path, monkeypatch):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path / "cache"))
    with pytest.raises(GeneratedFilesError, match="is refused: a path inside the model folder"):
        materialize("spur", (("model.json", b"{}"), (path, b"int x;")))
    assert not (tmp_path / "escape.c").exists()


def test_a_users_model_pickles_with_its_folder_and_rebuilds_without_it(tmp_path, monkeypatch):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path / "cache"))
    folder = tmp_path / "mine" / "spur"
    shutil.copytree(generated_dir() / "spur", folder)
    model = modelgen.load_model(model=str(folder), overrides={"zeta": 0.07})
    data = pickle.dumps(model)
    shutil.rmtree(folder)  # as on a worker that cannot see the client's files
    rebuilt = pickle.loads(data)
    assert rebuilt.params == model.params
    assert str(tmp_path / "cache" / "models") in str(rebuilt.generated.root)
    assert (
        len(pickle.dumps(modelgen.load_model(model="spur"))) < len(data) / 10
    )  # a shipped model carries none
