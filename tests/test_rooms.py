"""Rooms that fit in a head: no module of modelgen/ over 800 lines, no function over 100 lines.

A function's length is its lines from `def` to its last line, less its docstring's; a nested
function counts inside its parent (it is read with it). Parsed with `ast`, so a long string or a
comment counts as the lines it takes, as a reader meets them."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "modelgen"
MAX_MODULE_LINES = 800
MAX_FUNCTION_LINES = 100


def _modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)


def _docstring_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """The lines a function's docstring takes (0 if it has none)."""
    first = node.body[0] if node.body else None
    if (
        isinstance(first, ast.Expr)
        and isinstance(first.value, ast.Constant)
        and isinstance(first.value.value, str)
    ):
        return first.end_lineno - first.lineno + 1
    return 0


def function_lengths(source: str) -> list[tuple[str, int, int]]:
    """(qualified name, first line, length) of every outermost function of `source`, methods
    included; a function nested in a function is part of its parent's length, not listed itself."""
    found: list[tuple[str, int, int]] = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = child.end_lineno - child.lineno + 1 - _docstring_lines(child)
                found.append((prefix + child.name, child.lineno, length))
            elif isinstance(child, ast.ClassDef):
                visit(child, f"{prefix}{child.name}.")
            else:
                visit(child, prefix)

    visit(ast.parse(source), "")
    return found


def test_function_lengths_count_nested_functions_in_their_parent_and_leave_out_the_docstring():
    source = (
        "def outer(x):\n"
        '    """Two\n    lines."""\n'
        "    def inner():\n"
        "        return x\n"
        "    return inner()\n"
        "class C:\n"
        "    async def method(self):\n"
        "        return 1\n"
    )
    assert function_lengths(source) == [("outer", 1, 4), ("C.method", 8, 2)]


def test_no_module_of_the_package_is_over_800_lines():
    long = {}
    for path in _modules():
        lines = len(path.read_text(encoding="utf-8").splitlines())
        if lines > MAX_MODULE_LINES:
            long[str(path.relative_to(PACKAGE.parent))] = lines
    assert not long, f"modules over {MAX_MODULE_LINES} lines: " + ", ".join(
        f"{name} ({lines})" for name, lines in sorted(long.items())
    )


def test_no_function_of_the_package_is_over_100_lines_besides_its_docstring():
    long = []
    for path in _modules():
        for name, line, length in function_lengths(path.read_text(encoding="utf-8")):
            if length > MAX_FUNCTION_LINES:
                long.append(f"{path.relative_to(PACKAGE.parent)}:{line} {name} ({length})")
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines besides the docstring: " + ", ".join(long)
