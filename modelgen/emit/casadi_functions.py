"""CasADi emission: the same sympy expressions as CasADi SX Functions, in CasADi's serialisation.

The translation walks the expression tree; only the operations listed in `_FUNCTIONS` and the
arithmetic, relational and logical nodes are known, and anything else is refused.
"""

from __future__ import annotations

import casadi
import sympy as sp

from modelgen.derive import DerivedModel
from modelgen.emit.c_code import MatrixFunction
from modelgen.errors import DerivationError

_FUNCTIONS = {
    sp.sin: casadi.sin,
    sp.cos: casadi.cos,
    sp.tan: casadi.tan,
    sp.exp: casadi.exp,
    sp.log: casadi.log,
    sp.Abs: casadi.fabs,
    sp.sign: casadi.sign,
    sp.tanh: casadi.tanh,
    sp.atan: casadi.atan,
    sp.asin: casadi.asin,
    sp.acos: casadi.acos,
    sp.sinh: casadi.sinh,
    sp.cosh: casadi.cosh,
}
_RELATIONS = {
    sp.StrictGreaterThan: lambda a, b: a > b,
    sp.StrictLessThan: lambda a, b: a < b,
    sp.GreaterThan: lambda a, b: a >= b,
    sp.LessThan: lambda a, b: a <= b,
}


def to_casadi(expr: sp.Basic, env: dict[sp.Symbol, casadi.SX], memo: dict | None = None):
    """Translate one sympy expression into CasADi SX over the symbols of `env`."""
    memo = {} if memo is None else memo
    if expr in memo:
        return memo[expr]
    if expr.is_Symbol:
        result = env[expr]
    elif expr.is_Number or isinstance(expr, sp.NumberSymbol):
        result = casadi.SX(float(expr))
    elif expr is sp.true:
        result = casadi.SX(1.0)
    elif expr is sp.false:
        result = casadi.SX(0.0)
    elif isinstance(expr, sp.Piecewise):
        pieces = list(expr.args)
        if pieces[-1].cond != True:  # noqa: E712 (sympy's true)
            raise ValueError("a Piecewise needs a final catch-all branch")
        result = to_casadi(pieces[-1].expr, env, memo)
        for branch in reversed(pieces[:-1]):
            result = casadi.if_else(
                to_casadi(branch.cond, env, memo), to_casadi(branch.expr, env, memo), result
            )
    else:
        args = [to_casadi(a, env, memo) for a in expr.args]
        if isinstance(expr, sp.Add):
            result = args[0]
            for a in args[1:]:
                result = result + a
        elif isinstance(expr, sp.Mul):
            result = args[0]
            for a in args[1:]:
                result = result * a
        elif isinstance(expr, sp.Pow):
            exponent = expr.args[1]
            if exponent == sp.Rational(1, 2):
                result = casadi.sqrt(args[0])
            elif exponent.is_Integer:
                result = casadi.constpow(args[0], int(exponent))
            else:
                result = casadi.power(args[0], args[1])
        elif type(expr) in _RELATIONS:
            result = _RELATIONS[type(expr)](*args)
        elif isinstance(expr, sp.And):
            result = args[0]
            for a in args[1:]:
                result = casadi.logic_and(result, a)
        elif isinstance(expr, sp.Or):
            result = args[0]
            for a in args[1:]:
                result = casadi.logic_or(result, a)
        elif isinstance(expr, sp.Not):
            result = casadi.logic_not(args[0])
        elif expr.func in _FUNCTIONS:
            result = _FUNCTIONS[expr.func](*args)
        else:
            raise DerivationError(f"no CasADi translation for {expr.func.__name__} (in {expr})")
    memo[expr] = result
    return result


def casadi_function(model: DerivedModel, fn: MatrixFunction) -> casadi.Function:
    """One MatrixFunction as a casadi.Function(arguments -> output), output row-major."""
    groups = {
        "X": [sp.Symbol(n, real=True) for n, _, _ in model.state_descriptions],
        "u": [q.symbol for q in model.inputs],
        "p": [q.symbol for q in model.parameters],
    }
    inputs, env = [], {}
    for arg in fn.arguments:
        sx = casadi.SX.sym(arg, len(groups[arg]))
        inputs.append(sx)
        for i, symbol in enumerate(groups[arg]):
            env[symbol] = sx[i]
    memo: dict = {}
    rows, cols = fn.matrix.shape
    flat = [to_casadi(fn.matrix[i, j], env, memo) for i in range(rows) for j in range(cols)]
    return casadi.Function(fn.name, inputs, [casadi.vertcat(*flat)], list(fn.arguments), [fn.output])


def emit_casadi(model: DerivedModel, functions: tuple[MatrixFunction, ...]) -> list[tuple[str, bytes]]:
    """Every function serialised with CasADi's own format: (name, bytes)."""
    return [(fn.name, casadi_function(model, fn).serialize().encode()) for fn in functions]
