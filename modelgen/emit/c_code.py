"""C emission: a sympy C printer fills the jinja2 template `templates/model.c.j2`.

Each function gets its common subexpressions named (cse0, cse1, ...) and only the states,
inputs and parameters it reads unpacked into named locals, so the C reads like the equations.
"""

from __future__ import annotations

import re
import textwrap

from dataclasses import dataclass

import jinja2
import sympy as sp
from sympy.printing.c import C99CodePrinter

from modelgen.derive import DerivedModel
from modelgen.emit.family_c import family_bodies
from modelgen.emit.family_loops import FAMILY_FUNCTIONS, family_plans, lay_out_constants, plan_expressions
from modelgen.kernel_interface import KernelInterface
from modelgen.resources import templates_dir
from modelgen.texts import c_comment
from modelgen.version import __version__


@dataclass(frozen=True)
class MatrixFunction:
    """One generated function: out = matrix(arguments), row-major."""

    name: str
    doc: str
    arguments: tuple[str, ...]  # a subset of ("X", "u", "p", "w"), in this order
    output: str
    matrix: sp.ImmutableMatrix
    internal: bool = False  # only the static C variant, for the generated integrators

    @property
    def hoisted(self) -> bool:
        """Functions of the state get a variant reading precomputed parameter constants c."""
        return "X" in self.arguments and "p" in self.arguments


def hoist_parameter_constants(
    matrices: list[sp.ImmutableMatrix], parameters: set[sp.Symbol]
) -> tuple[list[tuple[sp.Symbol, sp.Expr]], list[sp.ImmutableMatrix]]:
    """Replace every subexpression of parameters alone (cos(a), 1/m_p, beta*k_px, ...) by a constant
    c[0], c[1], ..., so a loop over states computes them once, not at every call. They are read in
    place (not copied into locals), which keeps them out of the registers until they are used."""
    memo: dict[sp.Expr, sp.Symbol] = {}
    constants: list[tuple[sp.Symbol, sp.Expr]] = []

    def constant(expr: sp.Expr) -> sp.Expr:
        if expr.is_Number:
            return expr
        if expr not in memo:
            memo[expr] = sp.Symbol(f"c[{len(constants)}]", real=True)
            constants.append((memo[expr], expr))
        return memo[expr]

    def of_parameters(expr) -> bool:
        return isinstance(expr, sp.Expr) and expr.free_symbols <= parameters

    def walk(expr):
        if not isinstance(expr, sp.Basic) or expr.is_Atom:
            return constant(expr) if expr in parameters else expr
        if of_parameters(expr):
            return constant(expr)
        if isinstance(expr, (sp.Add, sp.Mul)):
            fixed = [a for a in expr.args if of_parameters(a)]
            rest = [walk(a) for a in expr.args if not of_parameters(a)]
            if len(fixed) >= 2 or (len(fixed) == 1 and not fixed[0].is_Atom):
                return expr.func(constant(expr.func(*fixed)), *rest)
            return expr.func(*(walk(a) for a in fixed), *rest)
        return expr.func(*(walk(a) for a in expr.args))

    transformed = [sp.ImmutableMatrix(m.shape[0], m.shape[1], [walk(e) for e in m]) for m in matrices]
    return constants, transformed


# f(delta) of a backlash (eq 14) as the C helper dead_zone(delta, B): delta is computed once, where
# sympy's Piecewise would print the second comparison against -delta expanded anew (8 meshes: some
# 70 flops of planetary4's 517 per right-hand side)
DeadZone = sp.Function("dead_zone", real=True)


def _dead_zone_of(expr) -> tuple[sp.Expr, sp.Expr] | None:
    """(delta, B) if expr is Backlash's Piecewise((delta - B, B < delta), (delta + B, B < -delta), (0, True))."""
    if not isinstance(expr, sp.Piecewise) or len(expr.args) != 3 or expr.args[2] != (0, True):
        return None
    (above, first), (below, second) = expr.args[0], expr.args[1]
    if not (isinstance(first, sp.StrictLessThan) and isinstance(second, sp.StrictLessThan)):
        return None
    B, delta = first.lhs, first.rhs
    alike = (
        second.lhs == B
        and sp.expand(second.rhs + delta) == 0
        and sp.expand(above - (delta - B)) == 0
        and sp.expand(below - (delta + B)) == 0
    )
    return (delta, B) if alike else None


def dead_zones(matrix: sp.ImmutableMatrix) -> sp.ImmutableMatrix:
    """The matrix with every backlash's Piecewise as dead_zone(delta, B) (the same value, rounding
    included: only the comparison with -B is made on -delta rather than on its expansion)."""
    return matrix.replace(lambda e: _dead_zone_of(e) is not None, lambda e: DeadZone(*_dead_zone_of(e)))


class ModelCPrinter(C99CodePrinter):
    """C99 with small integer powers as products and one-line ternaries for Piecewise; integers
    beyond 64 bits and the constants pi, e, sqrt(2), ... as double literals or calls (C99 has no M_PI)."""

    math_macros: dict = {}  # sympy would print M_PI, M_SQRT2, M_PI_4, ...: not C99

    def __init__(self, settings: dict | None = None, *, late: frozenset = frozenset()):
        super().__init__(settings)
        self.late = late  # the common subexpressions of the function being printed: ready last

    def for_subexpressions(self, symbols) -> "ModelCPrinter":
        """This printer, knowing which symbols are the function's common subexpressions."""
        return type(self)(self._settings, late=frozenset(symbols))

    def _print_Integer(self, expr):
        if abs(int(expr)) >= 2**63:  # a C integer constant this large does not compile
            return repr(float(expr))
        return super()._print_Integer(expr)

    def _print_NumberSymbol(self, expr):
        return repr(float(expr))

    _print_Pi = _print_Exp1 = _print_EulerGamma = _print_Catalan = _print_GoldenRatio = _print_NumberSymbol

    def _print_Pow(self, expr):
        base, exp = expr.as_base_exp()
        if exp.is_Integer and 2 <= int(exp) <= 4:
            b = self.parenthesize(base, 100)
            return "(" + "*".join([b] * int(exp)) + ")"
        if exp.is_Integer and -4 <= int(exp) <= -2:
            b = self.parenthesize(base, 100)
            return "(1.0/(" + "*".join([b] * -int(exp)) + "))"
        return super()._print_Pow(expr)

    def _print_Add(self, expr, order=None):
        """Sums of more than four terms as balanced trees, ((a + b) + (c + d)): C may not
        reassociate floating-point additions, and in the integrator each right-hand side waits on
        the last, so the length of the chain of dependent additions is the cost."""
        ordered = self._as_ordered_terms(expr, order=order)
        if len(ordered) <= 4:
            return super()._print_Add(expr, order=order)
        # terms of common subexpressions come last, at the top of the tree: they are ready last
        late = [t for t in ordered if t.free_symbols & self.late]
        terms = [self._print(t) for t in ordered if t not in late] + [self._print(t) for t in late]

        def join(parts: list[str]) -> str:
            if len(parts) == 1:
                return parts[0]
            left, right = join(parts[: len(parts) // 2]), join(parts[len(parts) // 2 :])
            return f"({left} - {right[1:]})" if right.startswith("-") else f"({left} + {right})"

        if late and len(late) < len(terms):
            head = join(terms[: len(terms) - len(late)])
            for tail in terms[len(terms) - len(late) :]:
                head = f"({head} - {tail[1:]})" if tail.startswith("-") else f"({head} + {tail})"
            return head
        return join(terms)

    def _print_Function(self, expr):
        if expr.func == DeadZone:
            return f"dead_zone({self._print(expr.args[0])}, {self._print(expr.args[1])})"
        return super()._print_Function(expr)

    def _print_Piecewise(self, expr):
        if expr.args[-1].cond != True:  # noqa: E712 (sympy's true)
            raise ValueError("a Piecewise needs a final catch-all branch to print as C")
        text = self._print(expr.args[-1].expr)
        for branch in reversed(expr.args[:-1]):
            text = f"(({self._print(branch.cond)}) ? ({self._print(branch.expr)}) : ({text}))"
        return text


def _body(
    fn: MatrixFunction,
    names: dict[str, tuple[str, int, str]],
    printer: ModelCPrinter,
    matrix: sp.ImmutableMatrix | None = None,
    arguments: tuple[str, ...] | None = None,
    suffix: str = "",
) -> dict:
    """CSE and print one function: the locals it reads, its subexpressions, its nonzero entries."""
    matrix = fn.matrix if matrix is None else matrix
    arguments = fn.arguments if arguments is None else arguments
    rows, cols = matrix.shape
    entries = [(i, j, matrix[i, j]) for i in range(rows) for j in range(cols) if matrix[i, j] != 0]
    replacements, reduced = sp.cse(
        [e for _, _, e in entries], symbols=sp.numbered_symbols("cse"), order="canonical"
    )
    printer = printer.for_subexpressions(s for s, _ in replacements)
    used: set[str] = set()
    for expr in [r for _, r in replacements] + list(reduced):
        used |= {s.name for s in expr.free_symbols}
    unpack = [
        {"name": n, "array": arr, "index": idx, "comment": comment}
        for n, (arr, idx, comment) in names.items()
        if n in used and arr in arguments
    ]
    read = {u["array"] for u in unpack} | {name.split("[")[0] for name in used if "[" in name}
    return {
        "name": fn.name + suffix,
        "doc": fn.doc,
        "arguments": arguments,
        "output": fn.output,
        "size": rows * cols,
        "rows": rows,
        "cols": cols,
        "unused": [a for a in arguments if a not in read],
        "unpack": unpack,
        "cse": [{"name": s.name, "code": printer.doprint(e)} for s, e in replacements],
        "entries": [
            {"index": i * cols + j, "row": i, "col": j, "code": printer.doprint(e), "comment": ""}
            for (i, j, _), e in zip(entries, reduced)
        ],
        "dense": len(entries) == rows * cols,
    }


# the state functions the lane kernel evaluates for all its lanes at once
LANE_FUNCTIONS = ("rhs", "mesh_deflection", "mesh_force")


def _lanes(body: dict) -> dict:
    """A printed function (with the constants c) in lane form: constant c[k] is c[k * cs + l * ls], the
    lane's own (cs = LANES, ls = 1) or shared (cs = 1, ls = 0); the template indexes the state and the
    outputs."""

    def lane(code: str) -> str:
        code = re.sub(r"\bw\[(\d+)\]", r"w[\1 * L + l]", code)  # the meshes' side weights: each lane's own
        return re.sub(r"\bc\[(\d+)\]", r"c[\1 * cs + l * ls]", code)

    return dict(
        body,
        lane_cse=[dict(c, code=lane(c["code"])) for c in body["cse"]],
        lane_entries=[dict(e, code=lane(e["code"])) for e in body["entries"]],
    )


def environment() -> jinja2.Environment:
    """The templates' environment: an unknown variable is an error, not an empty string. The filter
    `prose` writes a recorded interface's prose (`KernelInterface.prose`) as a C comment."""
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates_dir())),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    env.filters["prose"] = interface_comment
    return env


def interface_comment(interface: KernelInterface) -> str:
    """/* c_symbol: what it does. / each argument / each return code */, every line through c_comment."""
    lines = []
    for line in interface.prose():  # an argument's or a code's description wraps under its start
        indent = 16 if line.startswith("  returns") else 20 if line.startswith("  ") else 4
        lines += textwrap.wrap(c_comment(line), 100, subsequent_indent=" " * indent, break_on_hyphens=False)
    return "/* " + "\n * ".join(lines) + "\n */"


# the templates the C source is rendered from (model.c.j2 includes the others) and the header's
C_TEMPLATES = (
    "model.c.j2",
    "series.c.j2",
    "step.c.j2",
    "crossings.c.j2",
    "rk4.c.j2",
    "variational.c.j2",
    "lanes.c.j2",
    "lanes_series.c.j2",
    "split_trials.c.j2",
) + tuple(
    f"meshes_{t}" for t in ("step.c.j2", "crossings.c.j2", "rk4.c.j2", "variational.c.j2", "lanes.c.j2")
)  # a model of several meshes includes the meshes_ variants
HEADER_TEMPLATE = "model.h.j2"


def short_expression(expr: sp.Expr, limit: int = 60) -> str:
    """The expression a hoisted constant stands for, as a comment names it: sympy's text, shortened."""
    text = " ".join(sp.sstr(expr).split())
    return c_comment(text if len(text) <= limit else text[: limit - 3] + "...")


def _named_constants(body: dict, constants: list[tuple[sp.Symbol, sp.Expr]]) -> dict:
    """The constants' body with each c[k] = ... followed by a comment naming what it is."""
    return dict(
        body, entries=[dict(e, comment=short_expression(constants[e["index"]][1])) for e in body["entries"]]
    )


def c_context(
    model: DerivedModel, functions: tuple[MatrixFunction, ...], digest: str, interfaces, model_file: str = ""
) -> dict:
    """Every variable of the C templates: the printed functions, the model's names and sizes, and
    the recorded interfaces (`kernels`, by name) whose prototypes head the kernels' definitions.

    Every text of the model (title, source, descriptions, units: a model file's prose) enters the
    context through `c_comment` here, so no template can print one that ends its comment."""
    names: dict[str, tuple[str, int, str]] = {}
    states = [(n, c_comment(d), c_comment(u)) for n, d, u in model.state_descriptions]
    inputs = [(q.name, c_comment(q.description), c_comment(q.unit)) for q in model.inputs]
    parameters = [(q.name, c_comment(q.description), c_comment(q.unit)) for q in model.parameters]
    for array, rows in (("X", states), ("u", inputs), ("p", parameters)):
        for i, (n, d, u) in enumerate(rows):
            names[n] = (array, i, f"{d} [{u}]")
    printer = ModelCPrinter()
    hoisted = [fn for fn in functions if fn.hoisted]
    spec = model.spec
    several = len(spec.meshes) > 1
    # several meshes: each dead zone as dead_zone(delta, B), once per function for both the family
    # plans and the hoisting (one mesh: the matrices as they are, its C unchanged)
    matrices = [dead_zones(fn.matrix) if several else fn.matrix for fn in hoisted]
    planned_functions = [
        (fn.name, fn.arguments, m) for fn, m in zip(hoisted, matrices) if fn.name in FAMILY_FUNCTIONS
    ]
    plans = family_plans(model, planned_functions) if several else {}
    extra = [sp.ImmutableMatrix(plan_expressions(plan)) for plan in plans.values()]
    constants, matrices = hoist_parameter_constants(matrices + extra, {q.symbol for q in model.parameters})
    planned = matrices[len(hoisted) :]
    laid: dict[tuple, int] = {}
    plans = {
        name: lay_out_constants(plan, list(m), constants, laid)
        for (name, plan), m in zip(plans.items(), planned)
    }
    constants_fn = MatrixFunction(
        "constants",
        "the parameter-only subexpressions of the state functions, computed once per parameter set",
        ("p",),
        "c",
        sp.ImmutableMatrix(len(constants), 1, [e for _, e in constants]),
    )
    fast = {
        fn.name: _body(fn, names, printer, matrix, tuple("c" if a == "p" else a for a in fn.arguments), "_c")
        for fn, matrix in zip(hoisted, matrices)
        if fn.name not in plans
    }
    lane_bodies = dict(fast)
    for fn in hoisted:
        if fn.name in plans:
            arguments = tuple("c" if a == "p" else a for a in fn.arguments)
            common = dict(name=f"{fn.name}_c", doc=fn.doc, arguments=arguments, output=fn.output)
            fast[fn.name], lane_bodies[fn.name] = family_bodies(
                plans[fn.name], names, printer, common, fn.matrix.shape[0]
            )
    sides = list(spec.nonlinearity.SIDES) if spec.nonlinearity and not several else []
    # the split steps evaluate the deflection on a step's dense output, with the inputs only if it reads them
    deflection = fast.get("mesh_deflection")
    deflection_reads_inputs = deflection is not None and "u" not in deflection["unused"]
    # with a backlash, the located lane kernel also takes the right-hand side forced to each lane's sides
    located = ("rhs_forced",) if model.state.forced is not None else ()
    lane_functions = [_lanes(lane_bodies[n]) for n in LANE_FUNCTIONS + located]
    return dict(
        name=spec.name,
        title=c_comment(spec.title),
        source=c_comment(spec.source),
        digest=digest,
        sympy_version=sp.__version__,
        modelgen_version=__version__,
        model_file=model_file_text(model_file),
        reduction=c_comment(model.reduced.reason),
        **{
            key: [{"index": i, "name": n, "description": d, "unit": u} for i, (n, d, u) in enumerate(rows)]
            for key, rows in (("states", states), ("inputs", inputs), ("parameters", parameters))
        },
        constants=_named_constants(_body(constants_fn, names, printer), constants),
        n_constants=len(constants),
        functions=[
            dict(
                fast[fn.name] if fn.internal else _body(fn, names, printer),
                name=fn.name,
                fast=fast.get(fn.name),
                internal=fn.internal,
            )
            for fn in functions
        ],
        sides=sides,
        deflection_reads_inputs=deflection_reads_inputs,
        n_meshes=len(spec.meshes),
        dead_zone=several,
        meshes=[
            {
                "index": i,
                "name": m.name,
                "description": c_comment(m.description),
                "backlash": m.nonlinearity is not None,
            }
            for i, m in enumerate(spec.meshes)
        ],
        lane_functions=lane_functions,
        kernels={f.name: f for f in interfaces},
    )


def model_file_text(model_file: str) -> str:
    """The model file as the C's opening comment names it (through c_comment: a user's file name)."""
    return c_comment(model_file) if model_file else "(none: a spec built in Python)"


def header_context(model: DerivedModel, digest: str, interfaces, model_file: str = "") -> dict:
    """Every variable of the header template: the prototypes of the exported functions."""
    spec = model.spec
    return dict(
        name=spec.name,
        title=c_comment(spec.title),
        digest=digest,
        sympy_version=sp.__version__,
        modelgen_version=__version__,
        model_file=model_file_text(model_file),
        guard=f"MODELGEN_{spec.name.upper()}_H",
        n_states=len(model.state_descriptions),
        n_inputs=len(model.inputs),
        n_parameters=len(model.parameters),
        interfaces=list(interfaces),
    )


def emit_c(
    model: DerivedModel, functions: tuple[MatrixFunction, ...], digest: str, interfaces, model_file: str = ""
) -> str:
    """The whole C source of the model (it includes the header `emit_header` writes)."""
    context = c_context(model, functions, digest, interfaces, model_file)
    return environment().get_template("model.c.j2").render(context)


def emit_header(model: DerivedModel, digest: str, interfaces, model_file: str = "") -> str:
    """NAME.h: the prototypes of every exported function, from their recorded interfaces."""
    context = header_context(model, digest, interfaces, model_file)
    return environment().get_template(HEADER_TEMPLATE).render(context)
