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


# ---- the test tree mirrors the package --------------------------------------------------------

TESTS = Path(__file__).resolve().parent

# Test modules that check a part of the package as a whole rather than one module of it, with why
WHOLE = {
    "models/idler/test_*.py": "the idler model file (a model file, no module of its own)",
    "emit/test_meshes_kernels.py": "the several-mesh kernels (templates/meshes_*.c.j2) against numpy, scipy and each other",
    "models/planetary/test_*.py": (
        "the planetary model files (a model file, no module of its own) against an independent Lin & Parker reference"
    ),
    "test_docstrings.py": "the API page's every entry point: sections and running examples",
    "test_layers.py": "the import contracts over every module",
    "test_lazy_import.py": "the package root's lazy names",
    "test_packaging.py": "the wheel and a plain install",
    "test_rooms.py": "these size and tree rules",
    "test_style.py": "ruff over the tree",
    "test_located.py": "located impacts through runs, lanes and sweeps together",
    "test_cluster.py": "every ensemble analysis and command on a Dask cluster (execute, analyses, commands together)",
    "test_hostile_*.py": "bad input by class (issue 20's classes), across the package",
    "analysis/test_analysis.py": "the analyses together on systems whose answers are known",
    "analysis/test_settling.py": "unsettled runs and minimal periods across motion, basins, regimes",
    "analysis/test_vocabulary.py": "one motion vocabulary in every analysis' output",
    "emit/test_agreement.py": "C, CasADi and numpy of the same expressions against each other",
    "emit/test_numbers.py": "the compiled kernels' arithmetic against recorded digests",
    "modelfile/test_hostile_modelfiles.py": "bad model files by class",
    "modelfile/test_modelfile_property.py": "a property over every model file",
    "models/*/test_model.py": "a shipped model (its folder's model file) end to end",
    "plots/test_package.py": "the figures' package: backend, exports, no model's figures",
    "docs/*": "the documentation site (docs/), not a module",
}


def _whole(rel: Path) -> bool:
    return any(rel.match(pattern) and len(rel.parts) == len(Path(pattern).parts) for pattern in WHOLE)


def test_the_test_tree_mirrors_the_package():
    """tests/A/test_B.py tests modelgen/A/B.py (or the package modelgen/A/B/); what checks a part
    as a whole is listed above with its reason."""
    strays = []
    for path in sorted(TESTS.rglob("test_*.py")):
        rel = path.relative_to(TESTS)
        target = PACKAGE / rel.parent / rel.name[len("test_") : -len(".py")]
        if not (_whole(rel) or target.with_suffix(".py").exists() or target.is_dir()):
            strays.append(str(rel))
    assert not strays, f"test modules that mirror no module of modelgen/ (and are not in WHOLE): {strays}"
    listed = [p for p in WHOLE if not any(TESTS.glob(p))]
    assert not listed, f"WHOLE lists test modules that do not exist: {listed}"
