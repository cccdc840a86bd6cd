"""Safe expressions: text -> sympy, through a whitelist, without evaluating any text as Python.

The text is parsed by `ast.parse(mode="eval")`, which builds a syntax tree and runs nothing; the
tree is then walked, and only numbers, the names the model declares, + - * / **, unary minus and
calls of the functions in FUNCTIONS are turned into sympy objects. Anything else (attribute access,
subscripts, imports, lambdas, keywords, strings, unknown names or functions) is refused with the
reason; so are texts that are too long, too deep, or raise to huge powers. sympy's `sympify`,
which evaluates text as Python, never sees a file's strings.

The work an expression can cause is bounded, since sympy computes exactly: every constant
subexpression is evaluated in floating point as it is built and refused beyond the range of a double
(so `((2**16)**16)**16` stops at 2**4096 before sympy computes it), nested powers may not combine
into an exponent above MAX_EXPONENT, and the number of terms the expression can expand into (the
derivation expands the energies) is at most MAX_TERMS. The result is real and finite (no I, oo, nan).
"""

from __future__ import annotations

import ast
import math
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import NoReturn

import sympy as sp

from modelgen.errors import ModelFileError

MAX_LENGTH = 4000  # characters
MAX_DEPTH = 40  # nesting of the syntax tree
MAX_NODES = 2000
MAX_EXPONENT = 16  # |n| of a constant power, as written and after nested powers combine
MAX_TERMS = 200  # terms the expression can expand into (an upper bound, counted without expanding); the
# derivation multiplies expressions (delta**2 in the mesh potential), so its work grows as the square
# (measured: a mesh coordinate of 126 terms regenerates in 8 s, one of 495 in 55 s; the shipped ones have < 10)
DOUBLE_MAX, DOUBLE_MIN = sys.float_info.max, sys.float_info.min  # the magnitudes a constant may have (0 too)

FUNCTIONS: dict[str, Callable] = {
    "sin": sp.sin,
    "cos": sp.cos,
    "tan": sp.tan,
    "exp": sp.exp,
    "log": sp.log,
    "sqrt": sp.sqrt,
    "sinh": sp.sinh,
    "cosh": sp.cosh,
    "tanh": sp.tanh,
    "atan": sp.atan,
    "Abs": sp.Abs,
}


# the functions' values at constant arguments, in floating point (see _constant)
_FLOAT_FUNCTIONS: dict[str, Callable[[float], float]] = {
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "exp": math.exp,
    "log": math.log,
    "sqrt": math.sqrt,
    "sinh": math.sinh,
    "cosh": math.cosh,
    "tanh": math.tanh,
    "atan": math.atan,
    "Abs": abs,
}
_NOT_REAL = (sp.I, sp.zoo, sp.oo, -sp.oo, sp.nan)


class ExpressionError(ModelFileError):
    """A model-file expression is refused; the message names where and why."""


def parse_expression(
    text: str, names: Mapping[str, sp.Basic], *, where: str, calls: Mapping[str, Callable] | None = None
) -> sp.Expr:
    """The sympy expression of `text`, whose free names must be keys of `names`.

    `calls` adds functions of the model's own (like dot(q) for a velocity) to FUNCTIONS."""
    text, tree = _syntax_tree(text, where)
    expression, _ = _Builder(text, names, dict(FUNCTIONS, **(calls or {})), where).build(tree, 0)
    _check_result(expression, where)
    return expression


def _syntax_tree(text: str, where: str) -> tuple[str, ast.Expression]:
    """The stripped text and its syntax tree (nothing run), refused if too long, not printable
    ASCII, not an expression, too deep for Python's parser or of too many parts."""
    if not isinstance(text, str):
        raise ExpressionError(f"{where}: an expression must be a string, not {type(text).__name__}")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"{where}: the expression has {len(text)} characters, more than {MAX_LENGTH}")
    text = text.strip()
    foreign = next(
        (i for i, ch in enumerate(text) if not (ch.isascii() and (ch.isprintable() or ch == " "))), None
    )
    if foreign is not None:  # Python would fold fullwidth or other compatibility letters into ASCII names
        raise ExpressionError(
            f"{where}: the character U+{ord(text[foreign]):04X} at column {foreign + 1} is refused "
            "(expressions are printable ASCII: names, numbers, + - * / ** and parentheses)"
        )
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"{where}: not an expression ({exc.msg}, column {exc.offset})") from None
    except (RecursionError, MemoryError):  # Python's own parser gives up on deep nesting (a long chain of -)
        raise ExpressionError(f"{where}: the expression is nested deeper than {MAX_DEPTH}") from None
    nodes = sum(1 for _ in ast.walk(tree))
    if nodes > MAX_NODES:
        raise ExpressionError(f"{where}: the expression has {nodes} parts, more than {MAX_NODES}")
    return text, tree


_REFUSED_NODES = {
    ast.Attribute: "attribute access",
    ast.Subscript: "subscripts",
    ast.Lambda: "lambdas",
    ast.Compare: "comparisons",
    ast.BoolOp: "boolean operators",
    ast.IfExp: "conditional expressions",
}


@dataclass(frozen=True)
class _Builder:
    """A syntax tree -> sympy, node by node through the whitelist; each built node is
    (sympy expression, its value in floating point if it is a constant, else None)."""

    text: str
    names: Mapping[str, sp.Basic]
    functions: Mapping[str, Callable]
    where: str

    def refuse(self, node: ast.AST, why: str) -> NoReturn:
        column = getattr(node, "col_offset", None)
        at = f" at column {column + 1}" if column is not None else ""
        raise ExpressionError(f"{self.where}: {why}{at}")

    def constant(self, node: ast.AST, value: Callable[[], float], exact: sp.Expr | None = None) -> float:
        """A constant subexpression's value in floating point, refused beyond a double's range."""
        try:
            v = float(value())
        except OverflowError:
            self.refuse(
                node, f"a constant is beyond the range of a double (magnitude up to {DOUBLE_MAX:.3g})"
            )
        except ZeroDivisionError:
            self.refuse(node, "a constant divides by zero")
        except ValueError:
            self.refuse(node, "a constant is not a real number (log or sqrt of a negative number, or of 0)")
        if isinstance(v, complex) or not math.isfinite(v) or abs(v) > DOUBLE_MAX:
            self.refuse(
                node, f"a constant is beyond the range of a double (magnitude up to {DOUBLE_MAX:.3g})"
            )
        if abs(v) < DOUBLE_MIN and (v != 0 or (exact is not None and exact != 0)):
            self.refuse(
                node,
                f"a constant is nonzero but below the range of a double (magnitude down to {DOUBLE_MIN:.3g})",
            )
        return v

    def magnitude(self, node: ast.AST, log10: float) -> None:
        """Refuse a product, quotient or power of constants by its size, before computing it."""
        if log10 > math.log10(DOUBLE_MAX):
            self.refuse(
                node,
                f"a constant would be about 1e{log10:.0f}, beyond the range of a double (magnitude "
                f"up to {DOUBLE_MAX:.3g})",
            )
        if log10 < math.log10(DOUBLE_MIN):
            self.refuse(
                node,
                f"a constant would be about 1e{log10:.0f}, below the range of a double (nonzero "
                f"magnitude down to {DOUBLE_MIN:.3g})",
            )

    def power(self, node: ast.AST, base: float, exponent: float) -> float:
        if base != 0:
            self.magnitude(node, exponent * math.log10(abs(base)))
        result = base**exponent
        if isinstance(result, complex):
            raise ValueError
        return result

    def product(self, node: ast.AST, a: float, b: float, divide: bool) -> float:
        if a != 0 and b != 0:
            self.magnitude(node, math.log10(abs(a)) + (-1 if divide else 1) * math.log10(abs(b)))
        return a / b if divide else a * b

    def build(self, node: ast.AST, depth: int) -> tuple[sp.Expr, float | None]:
        """(sympy expression, its value if it is a constant, else None)"""
        if depth > MAX_DEPTH:
            self.refuse(node, f"the expression is nested deeper than {MAX_DEPTH}")
        if isinstance(node, ast.Expression):
            return self.build(node.body, depth + 1)
        if isinstance(node, ast.Constant):
            return self.number(node)
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            value, v = self.build(node.operand, depth + 1)
            if isinstance(node.op, ast.UAdd):
                return value, v
            return -value, (None if v is None else -v)
        if isinstance(node, ast.BinOp):
            chain = _chain(node)  # a + b - c ... (or a * b / c ...) is one level, built left to right
            built = self.build(chain[0], depth + 1)
            for link in chain[1:]:
                built = self.combine(link, built, self.build(link.right, depth + 1))
            return built
        if isinstance(node, ast.Call):
            return self.call(node, depth)
        self.refuse(
            node, f"{_REFUSED_NODES.get(type(node), type(node).__name__)} is not allowed in an expression"
        )

    def number(self, node: ast.Constant) -> tuple[sp.Expr, float]:
        """An int or float literal, refused if it is not one or would round to 0."""
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            self.refuse(node, f"only numbers are allowed as constants, not {node.value!r}")
        value = self.constant(node, lambda: node.value)
        written = ast.get_source_segment(self.text, node) or ""
        if value == 0 and any(ch in "123456789" for ch in written.lower().split("e")[0]):
            self.refuse(node, f"the number {written} is below the smallest double and would become 0")
        return (sp.Integer(node.value) if isinstance(node.value, int) else sp.Float(node.value)), value

    def name(self, node: ast.Name) -> tuple[sp.Expr, float | None]:
        """A declared name (no leading underscore)."""
        if node.id.startswith("_"):
            self.refuse(node, f"the name '{node.id}' is refused (names may not start with an underscore)")
        if node.id not in self.names:
            self.refuse(
                node, f"the name '{node.id}' is not declared (coordinates, parameters and inputs are)"
            )
        named = self.names[node.id]
        return named, (float(named) if named.is_number else None)

    def call(self, node: ast.Call, depth: int) -> tuple[sp.Expr, float | None]:
        """A call of a known function by its plain name, positional arguments only."""
        if not isinstance(node.func, ast.Name):
            self.refuse(node, "only plain function names may be called")
        if node.func.id not in self.functions:
            self.refuse(
                node,
                f"the function '{node.func.id}' is unknown (allowed: {', '.join(sorted(self.functions))})",
            )
        if node.keywords:
            self.refuse(node, "keyword arguments are not allowed")
        built = [self.build(a, depth + 1) for a in node.args]
        arguments = [e for e, _ in built]
        try:
            result = self.functions[node.func.id](*arguments)
        except (TypeError, ValueError) as exc:
            self.refuse(node, f"{node.func.id}() cannot take these arguments ({exc})")
        v = None
        if node.func.id in _FLOAT_FUNCTIONS and len(built) == 1 and built[0][1] is not None:
            v = self.constant(node, lambda: _FLOAT_FUNCTIONS[node.func.id](built[0][1]), result)
        return result, v

    def combine(self, node: ast.BinOp, left_built, right_built) -> tuple[sp.Expr, float | None]:
        """node.op of its operands, each built as (expression, value if constant, else None)."""
        (left, a), (right, b) = left_built, right_built
        both = a is not None and b is not None
        if isinstance(node.op, ast.Pow) and b is not None and abs(b) > MAX_EXPONENT:
            self.refuse(node, f"the exponent {right} is larger than {MAX_EXPONENT}")
        operations = {
            ast.Add: (lambda: a + b, lambda: left + right),
            ast.Sub: (lambda: a - b, lambda: left - right),
            ast.Mult: (lambda: self.product(node, a, b, False), lambda: left * right),
            ast.Div: (lambda: self.product(node, a, b, True), lambda: left / right),
            ast.Pow: (lambda: self.power(node, a, b), lambda: left**right),
        }
        if type(node.op) not in operations:
            self.refuse(node, f"the operator {type(node.op).__name__} is not allowed (only + - * / **)")
        floating, exact = operations[type(node.op)]
        v = self.constant(node, floating) if both else None  # refused before sympy computes it exactly
        result = exact()
        return result, (None if v is None else self.constant(node, lambda: v, result))


_FAMILIES = ((ast.Add, ast.Sub), (ast.Mult, ast.Div))


def _chain(node: ast.BinOp) -> list[ast.AST]:
    """[first operand, link, link, ...]: the left-nested run of + and - (or of * and /) that ends
    at `node`, each link a BinOp whose .right is the next operand; a lone BinOp is [left, node]."""
    family = next((f for f in _FAMILIES if isinstance(node.op, f)), (type(node.op),))
    links = [node]
    while (
        isinstance(links[-1].left, ast.BinOp)
        and isinstance(links[-1].left.op, family)
        and family in _FAMILIES
    ):
        links.append(links[-1].left)
    links.reverse()
    return [links[0].left, *links]


def _check_result(expression: sp.Expr, where: str) -> None:
    """What sympy made of the text: real and finite, exponents and expanded size within the limits."""
    if expression.has(*_NOT_REAL):
        raise ExpressionError(f"{where}: the expression is not real and finite (sympy makes it {expression})")
    for pw in expression.atoms(sp.Pow):
        exponent = pw.exp
        if exponent.is_Number and abs(exponent) > MAX_EXPONENT:
            raise ExpressionError(
                f"{where}: nested powers make the exponent {exponent} of {pw.base}, larger than "
                f"{MAX_EXPONENT}"
            )
    terms = expanded_terms(expression)
    if terms > MAX_TERMS:
        raise ExpressionError(
            f"{where}: the expression expands into up to {terms} terms, more than {MAX_TERMS}"
        )


def expanded_terms(expression: sp.Basic, cap: int = 10**9) -> int:
    """An upper bound of the number of terms sp.expand can make of `expression` or of any part of it
    (sums add, products multiply, a power n of t terms has at most C(t + n - 1, n)), capped at `cap`."""
    memo: dict[sp.Basic, int] = {}
    largest = 1

    def terms(e: sp.Basic) -> int:
        nonlocal largest
        if e in memo:
            return memo[e]
        if isinstance(e, sp.Add):
            n = sum(terms(a) for a in e.args)
        elif isinstance(e, sp.Mul):
            n = 1
            for a in e.args:
                n = min(n * terms(a), cap)
        elif isinstance(e, sp.Pow) and e.exp.is_Integer and e.exp > 0:
            base = terms(e.base)
            n = math.comb(min(base, cap) + int(e.exp) - 1, int(e.exp)) if int(e.exp) <= MAX_EXPONENT else cap
        else:  # atoms, functions (their arguments expand apart), other powers
            for a in e.args:
                terms(a)
            n = 1
        n = min(n, cap)
        memo[e] = n
        largest = max(largest, n)
        return n

    terms(expression)
    return largest
