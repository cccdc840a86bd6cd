"""Reading model and parameter files (issue 20: unbounded reads, and files that are not what they
seem): only regular files, refused by size before reading, UTF-8 or refused naming the byte, TOML
whose numbers a double holds, nested within reason. Each through the API and the CLI (exit 2, one
line, no traceback)."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from modelgen.errors import ModelFileError, ParameterError, PathError
from modelgen.fileio import MAX_INPUT_BYTES, MAX_TOML_DEPTH, parse_toml, read_text, read_toml
from modelgen.modelfile.loader import load_model_file
from tests.refusals import one_line

SPUR = Path(__file__).resolve().parent.parent / "modelgen" / "models" / "spur" / "model.toml"
MEMORY = 1 << 30  # bytes of address space for a CLI probe: reading /dev/zero whole would exceed it


def _cli(*args: str) -> str:
    """`modelgen ARGS` in a child under MEMORY and a 60 s timeout: exit 2, one line; returns it."""
    code = (
        f"import resource; resource.setrlimit(resource.RLIMIT_AS, ({MEMORY}, {MEMORY})); "
        f"import sys; from modelgen.cli import main; sys.exit(main({list(args)!r}))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    return one_line(result.returncode, result.stderr)


@pytest.fixture
def specials(tmp_path) -> dict[str, Path]:
    """A symlink to /dev/zero, a FIFO, a socket and a folder, each named like a TOML file."""
    zero = tmp_path / "zero.toml"
    zero.symlink_to("/dev/zero")
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    sock = tmp_path / "socket.toml"
    server = socket.socket(socket.AF_UNIX)
    server.bind(str(sock))
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    loop = tmp_path / "loop.toml"
    loop.symlink_to(loop)
    yield {"zero": zero, "fifo": fifo, "socket": sock, "folder": folder, "loop": loop}
    server.close()


@pytest.mark.parametrize(
    "kind, words",
    [
        ("zero", ["not a regular file"]),
        ("fifo", ["not a regular file"]),
        ("socket", ["cannot be read"]),  # a socket cannot even be opened
        ("folder", ["is a folder"]),
        ("loop", ["cannot be read"]),
    ],
)
def test_only_regular_files_are_read_and_nothing_blocks(specials, kind, words):
    path = specials[kind]
    for read in (lambda: read_toml(path, "parameter file"), lambda: load_model_file(path)):
        with pytest.raises((PathError, ModelFileError)) as info:
            read()
        assert str(path) in str(info.value)
        for word in words:
            assert word in str(info.value), str(info.value)


def test_dev_zero_through_the_cli_is_refused_at_once(specials, tmp_path):
    for kind in ("zero", "fifo"):
        path = str(specials[kind])
        assert "not a regular file" in _cli("modes", "--params", path)
        assert "not a regular file" in _cli("regenerate", "--model", path, "--out", str(tmp_path / "out"))


def test_a_file_over_the_size_limit_is_refused_before_it_is_read(tmp_path):
    big = tmp_path / "big.toml"
    with open(big, "wb") as handle:
        handle.truncate(MAX_INPUT_BYTES + 1)  # sparse: no time or disk spent
    with pytest.raises(
        PathError, match=f"{MAX_INPUT_BYTES + 1} bytes, more than the limit of {MAX_INPUT_BYTES}"
    ):
        read_text(big, "parameter file")
    assert "more than the limit" in _cli("modes", "--params", str(big))
    small = tmp_path / "small.toml"
    small.write_text("a = 1\n")
    assert read_toml(small, "parameter file") == {"a": 1}


def test_a_file_that_is_not_utf8_is_refused_naming_the_byte_and_line(tmp_path):
    latin1 = tmp_path / "latin1.toml"
    latin1.write_bytes("# spacing in \u00b5m\nB = 1.0\n".encode("latin-1"))  # a Windows editor's \u00b5
    with pytest.raises(PathError, match=r"is not UTF-8 text: byte 0xb5 on line 1"):
        read_toml(latin1, "parameter file")
    model = tmp_path / "model.toml"
    model.write_bytes(SPUR.read_text().replace("mesh damping ratio", "mesh damping \u00b5").encode("latin-1"))
    with pytest.raises(PathError, match="is not UTF-8"):
        load_model_file(model)
    assert "not UTF-8" in _cli("modes", "--params", str(latin1))


@pytest.mark.parametrize(
    "text, words",
    [
        ("a = " + "[" * 100000 + "]" * 100000, [f"more than {MAX_TOML_DEPTH} deep"]),
        ("a = " + "[" * 30 + "]" * 30, [f"more than {MAX_TOML_DEPTH} deep"]),
        ("a = " + "{ b = " * 30 + "1" + " }" * 30, [f"more than {MAX_TOML_DEPTH} deep"]),
        ("a = " + "9" * 5000, ["cannot be read", "4300 digits"]),
        ("a = " + "9" * 400, ["integer beyond the range of a double"]),
        ("a = 1e-400", ["1e-400", "below the smallest double"]),
        ("a = -2.5e-999", ["below the smallest double"]),
        ("a = 1e400", ["beyond the range of a double"]),
        ("a = = 1", ["is not valid TOML"]),
    ],
)
def test_toml_that_python_would_choke_on_or_read_as_another_number_is_refused(text, words):
    with pytest.raises(ParameterError) as info:
        parse_toml(text, "parameter file x.toml")
    message = str(info.value)
    assert message.startswith("parameter file x.toml") and "\n" not in message
    for word in words:
        assert word in message, (word, message)


def test_numbers_a_double_holds_are_kept(tmp_path):
    assert parse_toml("a = 0.0\nb = 0e5\nc = 5e-324\nd = inf\ne = -1e308\nf = 12", "f") == {
        "a": 0.0,
        "b": 0.0,
        "c": 5e-324,
        "d": float("inf"),
        "e": -1e308,
        "f": 12,
    }


def test_a_model_file_with_a_tiny_literal_is_refused_not_read_as_zero(tmp_path):
    path = tmp_path / "model.toml"
    path.write_text(SPUR.read_text().replace("default = 0.05", "default = 1e-400", 1))
    with pytest.raises(ModelFileError, match="1e-400 is below the smallest double"):
        load_model_file(path)
    assert "below the smallest double" in _cli(
        "regenerate", "--model", str(path), "--out", str(tmp_path / "o")
    )
