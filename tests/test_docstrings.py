"""The public API, as the site's API page lists it (docs/api.md): every function and method on it
carries numpydoc sections, and its examples (on the spur pair where the face gear would be slow)
run; every entry point the package exports is on the page."""

import doctest
import importlib
import inspect
import re
from pathlib import Path

import pytest


API_PAGE = Path(__file__).resolve().parents[1] / "docs" / "api.md"
LISTED = re.findall(r"^\.\. auto(function|method):: (\S+)$", API_PAGE.read_text(), flags=re.M)


def _resolve(dotted: str):
    """modelgen.a.b.name (or Class.method) -> the object, importing the longest module prefix."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for name in parts[cut:]:
            obj = getattr(obj, name)
        return obj
    raise ImportError(dotted)


ENTRY_POINTS = [_resolve(name) for _, name in LISTED]


def test_every_exported_function_is_on_the_api_page():
    import modelgen.analysis

    exported = [getattr(modelgen, n) for n in modelgen._LAZY] + [
        getattr(modelgen.analysis, n) for n in modelgen.analysis.__all__
    ]
    missing = {f.__name__ for f in exported if inspect.isfunction(f) and f not in ENTRY_POINTS}
    assert not missing, f"exported but not on docs/api.md: {sorted(missing)}"
    assert len(ENTRY_POINTS) > 40


@pytest.mark.parametrize("function", ENTRY_POINTS, ids=lambda f: f.__name__)
def test_entry_point_is_documented_and_its_example_runs(function):
    doc = function.__doc__ or ""
    takes = [p for p in inspect.signature(function).parameters if p != "self"]
    sections = (("Parameters", "----------"),) if takes else ()
    for section, rule in (*sections, ("Returns", "-------"), ("Examples", "--------")):
        assert re.search(rf"\n\s*{section}\n\s*{rule}\n", doc), f"{function.__name__} lacks {section}"
    finder = doctest.DocTestFinder(recurse=False)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    tests = finder.find(function, function.__name__, globs={})
    assert tests and tests[0].examples
    for test in tests:
        runner.run(test)
    assert runner.failures == 0, f"{runner.failures} example(s) of {function.__name__} failed"


def test_every_array_in_a_numpydoc_section_says_its_shape():
    """`y0 : array_like, shape (n,)`, as SciPy writes them: an array parameter or return without its
    shape leaves the reader guessing the axes."""
    package = Path(__file__).resolve().parents[1] / "modelgen"
    typed = re.compile(r"^\s+[A-Za-z_][\w, ]* : (array|ndarray|array_like)\b(.*)$")
    missing = [
        f"{path.relative_to(package.parent)}:{number}"
        for path in sorted(package.rglob("*.py"))
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if (found := typed.match(line)) and "shape" not in found.group(2)
    ]
    assert not missing, f"array types without a shape: {missing}"
