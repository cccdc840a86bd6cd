"""The prose of a model file (titles, sources, descriptions, units) on its way into generated files.

A model file's texts reach the comments of the generated C, the derivation's Markdown and the
documentation site. Two guards keep them inert, each sufficient alone:

1. `text_problem` is the loader's rule: a text is one line of printable characters without a
   backslash, a C comment delimiter (``/*``, ``*/``) or ``??`` (C's trigraphs: ``??/`` is a
   backslash). Such a text cannot end a comment, start a preprocessor directive (no newline), join
   lines (no backslash) or hide characters (no control or format characters).
2. A parameter set's derivation notes are Markdown with math by design, so they are checked, not
   escaped: `note_problem` refuses raw HTML, code fences, MyST directives and roles, and anything
   that is not one line of printable characters; `equation_number_problem` keeps an equation
   number (printed in prose and in `\\tag{...}`) to letters, digits, spaces and , . - ( ).
3. `c_comment` and `markdown_text` print any text, even one that never met the loader (a plugin's,
   a spec built in Python), so that it reads as the literal text in a C block comment or Markdown.
   For a text the loader accepts, `c_comment` is the identity.
"""

from __future__ import annotations

import re

MAX_TEXT = 500  # characters of a title, source or description
MAX_UNIT = 60  # characters of a unit
MAX_NOTE = 2000  # characters of a paragraph of derivation notes
REPLACEMENT = "\ufffd"  # what stands for a character that may not appear


def text_problem(text: object, limit: int = MAX_TEXT) -> str | None:
    """Why `text` may not be a model file's text (None if it may)."""
    if not isinstance(text, str):
        return f"it must be a string, not {type(text).__name__}"
    if len(text) > limit:
        return f"it has {len(text)} characters, more than {limit}"
    bad = next((ch for ch in text if not ch.isprintable()), None)
    if bad is not None:
        return (
            f"it holds the character U+{ord(bad):04X} (texts are one line of printable characters: "
            "no newline, tab or control character)"
        )
    for piece, why in (
        ("/*", "it would open a comment in the generated C"),
        ("*/", "it would close a comment in the generated C"),
        ("??", "'??' starts a trigraph in C ('??/' is a backslash)"),
        ("\\", "a backslash joins lines in C and escapes in Markdown"),
    ):
        if piece in text:
            return f"it holds {piece!r}: {why}"
    return None


# raw HTML (<tag, </tag, <!-- ), code fences, MyST directives (```{x}, :::{x}) and roles ({x}`...`)
_MARKUP = re.compile(r"<[A-Za-z/!?]|```|~~~|:::|\{[A-Za-z][\w:.-]*\}`")
_EQUATION_NUMBER = re.compile(r"[A-Za-z0-9 ,.()-]{1,40}")


def note_problem(text: object) -> str | None:
    """Why `text` may not be a paragraph of a parameter set's derivation notes (None if it may):
    Markdown prose with $math$ and `code` on one line (notes reach the derivation page, never the
    C), without raw HTML, fences, directives or roles."""
    if not isinstance(text, str):
        return f"it must be a string, not {type(text).__name__}"
    if len(text) > MAX_NOTE:
        return f"it has {len(text)} characters, more than {MAX_NOTE}"
    bad = next((ch for ch in text if not ch.isprintable()), None)
    if bad is not None:
        return f"it holds the character U+{ord(bad):04X} (a note is one line of printable characters)"
    found = _MARKUP.search(text)
    if found:
        return f"it holds {found.group(0)!r}: raw HTML, code fences, MyST directives and roles are refused"
    return None


def equation_number_problem(text: object) -> str | None:
    """Why `text` may not be an equation number of derivation notes (None if it may)."""
    if isinstance(text, str) and _EQUATION_NUMBER.fullmatch(text):
        return None
    return "an equation number is 1 to 40 letters, digits, spaces and , . - ( )"


def c_comment(text: str) -> str:
    """`text` as it may stand inside a C block comment: one line, no delimiter, no trigraph, no
    backslash, nothing unprintable (each replaced)."""
    out = "".join(ch if ch.isprintable() and ch != "\\" else REPLACEMENT for ch in str(text))
    while any(pair in out for pair in ("*/", "/*", "??")):
        out = out.replace("*/", "* /").replace("/*", "/ *").replace("??", "? ?")
    return out


# characters that can start Markdown, MyST or HTML markup inside a line of prose
_MARKDOWN = {ch: "\\" + ch for ch in "\\`*_[]<>|$&~{}"}


def markdown_text(text: str) -> str:
    """`text` as literal prose in Markdown (MyST): one line, every markup character escaped."""
    line = "".join(ch if ch.isprintable() else REPLACEMENT for ch in str(text))
    return "".join(_MARKDOWN.get(ch, ch) for ch in line)
