"""Compile cache: keyed by source, compiler and flags; safe under concurrent builds; clear failures."""

import multiprocessing
import os
import warnings

import pytest

from modelgen import build, runtime
from modelgen.errors import BuildError
from modelgen.resources import generated_dir

SOURCE = (generated_dir() / "facegear" / "facegear.c").read_text()
HEADERS = {"facegear.h": (generated_dir() / "facegear" / "facegear.h").read_text()}  # the source includes it


def test_flags_make_warnings_errors():
    assert "-Wall" in build.CFLAGS and "-Werror" in build.CFLAGS


def test_cached_library_is_reused_without_recompiling(tmp_path, monkeypatch):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path))
    first = build.build(SOURCE, "facegear", HEADERS)
    stamp = first.stat().st_mtime_ns
    second = build.build(SOURCE, "facegear", HEADERS)
    assert first == second and second.stat().st_mtime_ns == stamp
    assert build.build(SOURCE + "\n/* changed */\n", "facegear", HEADERS) != first
    build.load(second)
    # each library with its checksum; no temporary files or load copies left
    assert sorted(p.suffix for p in tmp_path.iterdir()) == [".sha256", ".sha256", ".so", ".so"]


def _build_in_child(cache: str, queue) -> None:
    os.environ["MODELGEN_CACHE_DIR"] = cache
    path = build.build(SOURCE, "facegear", HEADERS)
    lib = build.load(path)
    queue.put((str(path), bool(lib.facegear_rhs)))


def test_two_processes_building_at_once_both_get_a_working_library(tmp_path):
    ctx = multiprocessing.get_context("spawn")
    queue = ctx.Queue()
    procs = [ctx.Process(target=_build_in_child, args=(str(tmp_path), queue)) for _ in range(3)]
    for p in procs:
        p.start()
    for p in procs:
        p.join(120)
        assert p.exitcode == 0
    results = [queue.get(timeout=5) for _ in procs]
    assert len({path for path, _ in results}) == 1 and all(ok for _, ok in results)
    name = os.path.basename(results[0][0])
    assert sorted(p.name for p in tmp_path.iterdir()) == [name, name + ".sha256"]


def test_compile_error_is_reported_with_the_compiler_message(tmp_path, monkeypatch):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path))
    with pytest.raises(BuildError, match=r"(?s)compiling broken failed .*unused variable"):
        build.build(
            "static int unused_thing(void) { return 0; }\nvoid f(void) { int unused = 1; }\n", "broken"
        )
    assert not any(p.suffix == ".so" for p in tmp_path.iterdir())


def test_missing_compiler_is_a_build_error(monkeypatch, tmp_path):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("CC", "no-such-compiler-xyz")
    with pytest.raises(BuildError, match="no C compiler"):
        build.build(SOURCE, "facegear", HEADERS)


def test_without_a_compiler_models_run_through_casadi_and_say_so_once(monkeypatch, tmp_path):
    import modelgen

    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("CC", "no-such-compiler-xyz")
    monkeypatch.setattr(runtime, "_warned_no_compiler", False)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        first = modelgen.load_model()
        second = modelgen.load_model(case=3)
    assert first.backend.name == "casadi" and second.backend.name == "casadi"
    messages = [str(w.message) for w in caught if "CasADi" in str(w.message)]
    assert len(messages) == 1 and "no C compiler" in messages[0]
    monkeypatch.delenv("CC")
    reference = modelgen.load_model(backend="c")
    assert first.natural_frequencies() == pytest.approx(reference.natural_frequencies(), rel=1e-12)


def test_the_included_header_is_part_of_the_cache_key_and_must_be_a_plain_name(tmp_path, monkeypatch):
    monkeypatch.setenv("MODELGEN_CACHE_DIR", str(tmp_path))
    changed = {"facegear.h": HEADERS["facegear.h"] + "\n/* changed */\n"}
    assert build.library_path(SOURCE, "facegear", HEADERS) != build.library_path(SOURCE, "facegear", changed)
    with pytest.raises(BuildError, match="plain file name"):
        build.build(SOURCE, "facegear", {"../facegear.h": HEADERS["facegear.h"]})
