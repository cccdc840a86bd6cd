"""What every refusal looks like to a user, checked in one place: exit code 2, one line on stderr
(`modelgen: error: ...`), no traceback, and the words that name the culprit and the rule."""

from __future__ import annotations


def one_line(code: int, stderr: str, *words: str) -> str:
    """Assert a refusal: `code` 2 and `stderr` one line holding every word; returns that line."""
    err = stderr.strip()
    assert code == 2, err[-2000:]
    assert "Traceback" not in err and err.count("\n") == 0, err
    for word in words:
        assert word in err, (word, err)
    return err


def captured(capsys, code: int, *words: str) -> str:
    """`one_line` of what a `main([...])` call in this process wrote to stderr."""
    return one_line(code, capsys.readouterr().err, *words)


def exit_code(main, argv: list[str]) -> int:
    """What `main(argv)` returns, or the code it exits with (a refusal by the argument parser)."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code
