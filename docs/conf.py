"""Sphinx configuration of the modelgen documentation site.

Build: `python -m sphinx -W --keep-going -b html docs docs/_build/html` (the `docs` extra). Pages
that must not go stale are written at build time into docs/_generated/: one page per shipped model
(its derivation is `generated/NAME/derivation.md` itself, included, and its model file), the
model-file key table (from the loader's own tables), and the paper-reproduction report
(`modelgen reproduce --quick`, run here; MODELGEN_DOCS_REUSE=1 keeps an earlier one).
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(DOCS))

import modelgen  # noqa: E402

project = "modelgen"
author = "the modelgen developers"
copyright = f"{author}, MIT licence"  # the footer's line (empty without it)
release = modelgen.__version__
extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinxarg.ext",
    "sphinx_gallery.gen_gallery",
    "sphinx-mathjax-offline",  # MathJax 3 shipped with the site: equations render without a network
]
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
exclude_patterns = ["_build", "examples/README.txt", "_generated/reproduce/report.md"]
html_theme = "furo"
html_title = f"modelgen {release}"
numpydoc_show_class_members = False
numpydoc_validation_checks = {"PR01"}  # every parameter documented
autodoc_typehints = "none"
nitpicky = False
# no typographic quotes or dashes: "--out" must stay two hyphens (docutils' smartquotes would make the
# CLI reference's "--model FILE --out DIR" en-dashes, which a shell does not accept when pasted)
smartquotes = False
suppress_warnings = ["myst.header"]  # the included derivations start at their own heading levels

sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "within_subsection_order": "FileNameSortKey",
    # the examples run two at a time (joblib): the gallery is most of the site's build time
    "parallel": 2,
}


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:  # unchanged pages keep their time stamps
        path.write_text(text)


def _model_pages(out: Path) -> list[str]:
    names = []
    for folder in sorted((ROOT / "generated").iterdir()):
        if not (folder / "derivation.md").exists():
            continue
        name = folder.name
        names.append(name)
        model_file = ROOT / "modelgen" / "models" / name / "model.toml"
        page = f"(model-{name})=\n```{{include}} ../../../generated/{name}/derivation.md\n```\n"
        if model_file.exists():
            page += (
                f"\n## The model file\n\n`modelgen/models/{name}/model.toml`, from which the derivation "
                f"above was generated:\n\n```{{literalinclude}} ../../../modelgen/models/{name}/model.toml\n"
                ":language: toml\n```\n"
            )
        _write(out / "models" / f"{name}.md", page)
    index = "# Models\n\nOne page per shipped model: its derivation, printed from the expressions the C and "
    index += "CasADi code are generated from, and its model file.\n\n```{toctree}\n:maxdepth: 1\n\n"
    index += "".join(f"{n}\n" for n in names) + "```\n"
    _write(out / "models" / "index.md", index)
    return names


def _model_file_table(out: Path) -> None:
    from model_file_keys import KEY_DOCS, SECTION_DOCS

    from modelgen.modelfile.loader import ENTRY_KEYS, SECTIONS
    from modelgen.value_rules import SIGNS

    keys = {(s, k) for s, ks in SECTIONS.items() if ks for k in ks}
    keys |= {(s, k) for s, ks in ENTRY_KEYS.items() for k in ks}
    if keys != set(KEY_DOCS) or set(SECTIONS) != set(SECTION_DOCS):
        raise RuntimeError(
            "docs/model_file_keys.py is stale: it must describe every section and key of "
            f"modelgen.modelfile.loader (differs: {sorted(map(str, keys ^ set(KEY_DOCS)))})"
        )
    lines = ["| section | key | meaning and rule |", "|---|---|---|"]
    for section in SECTIONS:
        lines.append(f"| `[{section}]` | | {SECTION_DOCS[section]} |")
        per_entry = section in ENTRY_KEYS
        for s, k in sorted(k for k in KEY_DOCS if k[0] == section):
            key = f"`NAME.{k}`" if per_entry else f"`{k}`"
            lines.append(f"| | {key} | {KEY_DOCS[(s, k)]} |")
    lines += ["", "Signs (`sign = ...`):", ""]
    lines += [f"- `{name}`: {sign.rule.text}" for name, sign in SIGNS.items()]
    _write(out / "model-file-keys.md", "\n".join(lines) + "\n")


def _reproduction(out: Path) -> None:
    """The quick report, its figure links made images (the site shows them; the report links them)."""
    report = out / "reproduce" / "report.md"
    if not (report.exists() and os.environ.get("MODELGEN_DOCS_REUSE") == "1"):
        from modelgen.models.facegear.reproduce import reproduce

        reproduce(out / "reproduce", quick=True, log=lambda _: None)
    text = re.sub(r"\[([^\]]+\.png)\]\(([^)]+\.png)\)", r"\n\n![\1](\2)\n", report.read_text())
    _write(out / "reproduce" / "report-site.md", text)


def _generate(app) -> None:
    out = DOCS / "_generated"
    _model_pages(out)
    _model_file_table(out)
    _reproduction(out)


def _unsplit_math(app, doctree) -> None:
    """Display math with a matrix's row breaks and a \\tag (the derivations' equations) must not be
    wrapped in `split` (Sphinx does so whenever it sees a row break, and `split` refuses \\tag):
    such blocks are written with their own display delimiters instead."""
    from docutils import nodes

    for node in doctree.findall(nodes.math_block):
        latex = node.astext()
        if not node.get("nowrap") and "\\\\" in latex and "\\tag" in latex:
            node.children = [nodes.Text(f"\\[{latex}\\]")]
            node["nowrap"] = True


def setup(app):
    app.connect("builder-inited", _generate)
    app.connect("doctree-read", _unsplit_math)
