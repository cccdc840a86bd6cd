"""The interface of every exported generated C function, recorded once.

From these records come the prototypes of the generated header NAME.h, the "functions" and
"kernels" entries of model.json, and (through model.json) the ctypes bindings of the runtime: the
signature is written down here and nowhere else.
"""

from __future__ import annotations

from dataclasses import dataclass

from modelgen.emit.c_code import MatrixFunction

# C type -> (ctypes name the runtime binds it as, numpy dtype of the array it points to or None)
C_TYPES = {
    "const double *": ("c_void_p", "float64"),
    "double *": ("c_void_p", "float64"),
    "long *": ("c_void_p", "int64"),
    "long": ("c_long", None),
    "double": ("c_double", None),
    "int": ("c_int", None),
    "void": (None, None),
    "const char *": ("c_char_p", None),
}


@dataclass(frozen=True)
class CArgument:
    """One argument: its C type, whether the function reads or writes it, and for a pointer the
    least number of elements it must hold, a product of integers and scalar arguments' names
    (None: the length is no product, `doc` says it)."""

    name: str
    c_type: str
    role: str  # "in", "out" ("in" for every scalar)
    doc: str
    length: tuple[int | str, ...] | None = ()
    optional: bool = False  # a pointer that may be NULL

    def __post_init__(self):
        assert self.c_type in C_TYPES and self.role in ("in", "out"), self

    @property
    def pointer(self) -> bool:
        return self.c_type.endswith("*")

    def declaration(self) -> str:
        if self.pointer:
            return f"{self.c_type}restrict {self.name}"
        return f"{self.c_type} {self.name}"

    def as_json(self) -> dict:
        ctype, dtype = C_TYPES[self.c_type]
        return {
            "name": self.name,
            "c_type": self.c_type,
            "ctype": ctype,
            "dtype": dtype,
            "role": self.role,
            "doc": self.doc,
            "length": None if self.length is None else list(self.length),
            "optional": self.optional,
        }


@dataclass(frozen=True)
class CFunction:
    """One exported C function: `c_symbol`(arguments) -> `returns`, with its return codes."""

    name: str
    c_symbol: str
    doc: str
    arguments: tuple[CArgument, ...]
    returns: str = "void"
    return_codes: tuple[tuple[int, str], ...] = ()  # (code, meaning) of an int function

    def prototype(self, width: int = 110) -> str:
        """The C declarator, its arguments wrapped under the opening parenthesis past `width` columns."""
        head = f"{self.returns}{'' if self.returns.endswith('*') else ' '}{self.c_symbol}("
        parts = [a.declaration() for a in self.arguments] or ["void"]
        lines, line = [], head
        for i, part in enumerate(parts):
            text = part + (", " if i + 1 < len(parts) else ")")
            if line != head and line.strip() and len(line) + len(text.rstrip()) > width:
                lines.append(line.rstrip())
                line = " " * len(head)
            line += text
        return "\n".join(lines + [line])

    def as_json(self) -> dict:
        return {
            "name": self.name,
            "c_symbol": self.c_symbol,
            "doc": self.doc,
            "returns": self.returns,
            "restype": C_TYPES[self.returns][0],
            "arguments": [a.as_json() for a in self.arguments],
            "return_codes": [{"code": c, "meaning": m} for c, m in self.return_codes],
        }


@dataclass(frozen=True)
class Sizes:
    n_states: int
    n_inputs: int
    n_parameters: int


def _in(name: str, doc: str, *length: int | str) -> CArgument:
    return CArgument(name, "const double *", "in", doc, length)


def _scalar(name: str, c_type: str, doc: str) -> CArgument:
    return CArgument(name, c_type, "in", doc, ())


_ROLES = {
    "X": "the state, in the order of `states`",
    "u": "the inputs at the same time, in the order of `inputs`",
    "p": "the parameters, in the order of `parameters`",
}


def matrix_interface(model: str, fn: MatrixFunction, sizes: Sizes) -> CFunction:
    """out = matrix(X, u, p) (a subset of them), row-major."""
    lengths = {"X": sizes.n_states, "u": sizes.n_inputs, "p": sizes.n_parameters}
    rows, cols = fn.matrix.shape
    arguments = tuple(_in(a, _ROLES[a], lengths[a]) for a in fn.arguments)
    out = CArgument(fn.output, "double *", "out", f"the result, {rows} x {cols} row-major", (rows * cols,))
    return CFunction(fn.name, f"{model}_{fn.name}", fn.doc, arguments + (out,))


# the return codes of the whole-run kernels, for the caller's messages
RUN_CODES = (
    (0, "finished"),
    (1, "the state became non-finite (counts[2] the period)"),
    (2, "some |X_i| exceeded bound (counts[2] the period; X_final the last finite state)"),
)
FLOW_CODES = ((0, "finished"), (1, "the state or Phi became non-finite"))


def kernel_interfaces(model: str, sizes: Sizes) -> tuple[CFunction, ...]:
    """The exported functions other than the matrix functions: sizes, the batch rhs, whole runs, the flow."""
    n, ni, np_ = sizes.n_states, sizes.n_inputs, sizes.n_parameters
    coef = CArgument(
        "coef",
        "const double *",
        "in",
        "per input [mean, cos_1 .. cos_H, sin_1 .. sin_H]: N_INPUTS rows of 1 + 2 H",
        None,
    )
    H = _scalar("H", "long", "harmonics per row of coef")
    run_head = (
        _in("X0", "the initial state", n),
        _in("u_table", "the inputs at the 2*steps half steps of one mesh period, row-major", 2, "steps", ni),
        _in("p", _ROLES["p"], np_),
    )
    run_tail = (
        _scalar("steps", "long", "RK4 steps per mesh period"),
        _scalar("h", "double", "the step (mesh period / steps)"),
        _scalar("n_transient", "long", "mesh periods run before recording"),
        _scalar("n_record", "long", "mesh periods recorded"),
        _scalar("bound", "double", "|X_i| beyond this is a blow-up"),
        CArgument("X_final", "double *", "out", "the state at the end (the last finite one)", (n,)),
        CArgument(
            "poincare", "double *", "out", "the state at the end of each recorded period", ("n_record", n)
        ),
        CArgument(
            "stats",
            "double *",
            "out",
            "sum, sum of squares, max, min of the mesh deflection, then of the mesh force",
            (8,),
        ),
        CArgument("counts", "long *", "out", "", (3,)),  # filled per kernel below
        CArgument(
            "series",
            "double *",
            "out",
            f"every stride-th sample [X, delta, mesh force] ({n + 2} values), or NULL",
            None,
            optional=True,
        ),
        _scalar("stride", "long", "samples between two rows of series (>= 1)"),
    )
    plain_counts = "periods with tooth separation, with back-side contact, periods completed"

    def with_counts(tail, length, doc):
        return tuple(
            CArgument(a.name, a.c_type, a.role, doc, (length,)) if a.name == "counts" else a for a in tail
        )

    def lanes_kernel(located: bool) -> CFunction:
        """run_rk4 (or run_rk4_located) for LANES trajectories at once: the same arguments laid out
        [i * LANES + l], each lane its own step and parameter vector, a code per lane."""
        rows = 4 if located else 3
        head = (
            _in("X0", "the initial states, [state * LANES + lane]", n, "lanes"),
            _in(
                "u_table",
                "the inputs at the 2*steps half steps of one mesh period, row-major",
                2,
                "steps",
                ni,
            ),
        )
        return CFunction(
            "run_rk4_lanes_located" if located else "run_rk4_lanes",
            f"{model}_run_rk4_lanes_located" if located else f"{model}_run_rk4_lanes",
            (
                "run_rk4_located for LANES trajectories at once (a lane whose step crosses +-B takes the scalar "
                "split step), arrays laid out [i * LANES + l]; codes per lane"
                if located
                else "run_rk4 for LANES trajectories at once, arrays laid out [i * LANES + l]; codes per lane"
            ),
            head
            + ((coef, H) if located else ())
            + (
                _in("p", "the lanes' parameter vectors, [parameter * LANES + lane]", np_, "lanes"),
                _in("h", "each lane's step (its mesh period / steps)", "lanes"),
                _scalar("lanes", "long", "LANES, as the library's NAME_lanes() says (checked)"),
                _scalar("steps", "long", "RK4 steps per mesh period"),
                _scalar("n_transient", "long", "mesh periods run before recording"),
                _scalar("n_record", "long", "mesh periods recorded"),
                _scalar("bound", "double", "|X_i| beyond this is a blow-up"),
                CArgument(
                    "X_final",
                    "double *",
                    "out",
                    "each lane's state at the end (its last finite one)",
                    (n, "lanes"),
                ),
                CArgument(
                    "poincare",
                    "double *",
                    "out",
                    "the states at the end of each recorded period, [(period * N + state) * LANES + lane]",
                    ("n_record", n, "lanes"),
                ),
                CArgument(
                    "stats",
                    "double *",
                    "out",
                    "run_rk4's 8 figures per lane, [figure * LANES + lane]",
                    (8, "lanes"),
                ),
                CArgument(
                    "counts",
                    "long *",
                    "out",
                    f"{'run_rk4_located' if located else 'run_rk4'}'s {rows} counts per lane, [count * LANES + lane]",
                    (rows, "lanes"),
                ),
                CArgument(
                    "codes", "long *", "out", "per lane: 0, 1 non-finite, 2 beyond the bound", ("lanes",)
                ),
            ),
            "int",
            ((0, "finished (each lane's own code in codes)"), (3, "lanes differs from the library's LANES")),
        )

    return (
        CFunction(
            "input_hash",
            f"{model}_input_hash",
            "the input hash the source was generated from",
            (),
            "const char *",
        ),
        CFunction("n_states", f"{model}_n_states", "N_STATES", (), "int"),
        CFunction("n_inputs", f"{model}_n_inputs", "N_INPUTS", (), "int"),
        CFunction("n_parameters", f"{model}_n_parameters", "N_PARAMETERS", (), "int"),
        CFunction(
            "rhs_batch",
            f"{model}_rhs_batch",
            "rhs over n states at once (X, u: n rows each; p shared)",
            (
                _scalar("n", "long", "the number of states"),
                _in("X", "n states, row-major", "n", n),
                _in("u", "n input vectors, row-major", "n", ni),
                _in("p", _ROLES["p"], np_),
                CArgument("dX", "double *", "out", "n right-hand sides, row-major", ("n", n)),
            ),
        ),
        CFunction(
            "run_rk4",
            f"{model}_run_rk4",
            "n_transient + n_record mesh periods of `steps` fixed RK4 steps, recording the last n_record",
            run_head + with_counts(run_tail, 3, plain_counts),
            "int",
            RUN_CODES,
        ),
        CFunction(
            "run_rk4_located",
            f"{model}_run_rk4_located",
            "run_rk4 with every step split where delta crosses +-B",
            run_head + (coef, H) + with_counts(run_tail, 4, plain_counts + ", crossings located"),
            "int",
            RUN_CODES,
        ),
        CFunction("lanes", f"{model}_lanes", "the lanes of run_rk4_lanes (fixed at build time)", (), "int"),
        lanes_kernel(False),
        lanes_kernel(True),
        CFunction(
            "flow",
            f"{model}_flow",
            "n_periods mesh periods of the state and of Phi' = J Phi, Phi(0) = I, steps split at +-B",
            (
                _in("X0", "the initial state", n),
                coef,
                H,
                _scalar("omega", "double", "the mesh angular frequency 2 pi f_m"),
                _in("p", _ROLES["p"], np_),
                _scalar("steps", "long", "RK4 steps per mesh period"),
                _scalar("n_periods", "long", "mesh periods"),
                CArgument("X_final", "double *", "out", "the state at the end", (n,)),
                CArgument("Phi", "double *", "out", "d X_final / d X0, row-major", (n * n,)),
                CArgument("counts", "long *", "out", "the number of split steps", (1,)),
            ),
            "int",
            FLOW_CODES,
        ),
    )
