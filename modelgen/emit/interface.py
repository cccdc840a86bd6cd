"""The interface of every exported generated C function, filled into the records of
`modelgen.kernel_interface` (`KernelArgument`, `KernelInterface`).

From these records come the prototypes of the generated header NAME.h, the prose above each kernel
in NAME.c, the "functions" and "kernels" entries of model.json, and (through model.json) the ctypes
bindings of the runtime: the signature is written down here and nowhere else.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from modelgen.emit.c_code import MatrixFunction
from modelgen.kernel_interface import KernelArgument, KernelInterface


@dataclass(frozen=True)
class Sizes:
    n_states: int
    n_inputs: int
    n_parameters: int
    n_meshes: int = 1

    def count_rows(self, located: bool) -> int:
        """A run's counts: separation and back-side periods per mesh, periods completed, and (located)
        crossings per mesh: 3 and 4 for one mesh."""
        return (3 if located else 2) * self.n_meshes + 1


def _in(name: str, description: str, *shape: int | str) -> KernelArgument:
    return KernelArgument(name, "const double *", "in", description, shape)


def _out(name: str, description: str, *shape: int | str, c_type: str = "double *") -> KernelArgument:
    return KernelArgument(name, c_type, "out", description, shape)


def _scalar(name: str, c_type: str, description: str) -> KernelArgument:
    return KernelArgument(name, c_type, "in", description, ())


_ROLES = {
    "X": "the state, in the order of `states`",
    "u": "the inputs at the same time, in the order of `inputs`",
    "p": "the parameters, in the order of `parameters`",
}


def matrix_interface(model: str, fn: MatrixFunction, sizes: Sizes) -> KernelInterface:
    """out = matrix(X, u, p) (a subset of them), row-major."""
    lengths = {"X": sizes.n_states, "u": sizes.n_inputs, "p": sizes.n_parameters}
    rows, cols = fn.matrix.shape
    arguments = tuple(_in(a, _ROLES[a], lengths[a]) for a in fn.arguments)
    out = _out(fn.output, f"the result, {rows} x {cols} row-major", rows * cols)
    return KernelInterface(fn.name, f"{model}_{fn.name}", fn.doc, arguments + (out,))


# the return codes of the whole-run kernels, for the caller's messages
RUN_CODES = (
    (0, "finished"),
    (1, "the state became non-finite (counts[2] the period)"),
    (
        2,
        "some |X_i| exceeded bound, checked at the end of every period (counts[2] the period; X_final the "
        "last finite state)",
    ),
)
FLOW_CODES = ((0, "finished"), (1, "the state or Phi became non-finite"))
LANES_CODES = ((0, "finished (each lane's own code in codes)"), (3, "lanes differs from the library's LANES"))

U_TABLE = "the inputs at the 2*steps half steps of one mesh period, row k at half step k"
COEF = "per input [mean, cos_1 .. cos_H, sin_1 .. sin_H] of its series in the mesh phase: N_INPUTS rows of 1 + 2 H"
STATS = (
    "over the samples at the start of every recorded step: sum, sum of squares, max, min of the mesh "
    "deflection, then of the mesh force"
)
COUNTS = (
    "periods with a sample in tooth separation |delta| <= B, periods with one in back-side contact "
    "delta < -B, periods completed"
)
STATS_MESHES = (
    "per mesh m, at [8 m .. 8 m + 7], over the samples at the start of every recorded step: sum, sum of "
    "squares, max, min of its deflection, then of its force"
)
COUNTS_MESHES = (
    "periods with a sample in tooth separation |delta_m| <= B_m, per mesh; periods with one in back-side "
    "contact delta_m < -B_m, per mesh; periods completed"
)


def _series_arguments() -> tuple[KernelArgument, ...]:
    coef = KernelArgument("coef", "const double *", "in", COEF, None)
    return coef, _scalar("H", "long", "harmonics per row of coef")


def _periods(lanes: bool) -> tuple[KernelArgument, ...]:
    return (
        _scalar("steps", "long", "RK4 steps per mesh period"),
        *(() if lanes else (_scalar("h", "double", "the step (mesh period / steps)"),)),
        _scalar("n_transient", "long", "mesh periods run before recording"),
        _scalar("n_record", "long", "mesh periods recorded"),
        _scalar("bound", "double", "|X_i| beyond this is a blow-up"),
    )


def _stats_text(sizes: Sizes) -> str:
    return STATS if sizes.n_meshes == 1 else STATS_MESHES


def _counts_text(sizes: Sizes, located: bool) -> str:
    if sizes.n_meshes == 1:
        return COUNTS + (", crossings located in the recorded periods" if located else "")
    return COUNTS_MESHES + (", then crossings located in the recorded periods, per mesh" if located else "")


def _run(model: str, sizes: Sizes, located: bool) -> KernelInterface:
    """NAME_run_rk4 or NAME_run_rk4_located: one whole run of fixed RK4 steps."""
    n, rows, m = sizes.n_states, sizes.count_rows(located), sizes.n_meshes
    arguments = (
        _in("X0", "the initial state", n),
        _in("u_table", U_TABLE, 2, "steps", sizes.n_inputs),
        _in("p", _ROLES["p"], sizes.n_parameters),
        *(_series_arguments() if located else ()),
        *_periods(False),
        _out("X_final", "the state at the end (the last finite one)", n),
        _out("poincare", "the state at the end of each recorded period", "n_record", n),
        _out("stats", _stats_text(sizes), 8 * m),
        _out("counts", _counts_text(sizes, located), rows, c_type="long *"),
        replace(
            _out(
                "series",
                f"every stride-th recorded sample [X, delta, mesh force] ({n + 2} values)"
                if m == 1
                else f"every stride-th recorded sample [X, delta per mesh, mesh force per mesh] ({n + 2 * m} values)",
            ),
            shape=None,
            optional=True,
        ),
        _scalar("stride", "long", "samples between two rows of series (>= 1)"),
    )
    what = (
        "run_rk4 with every step split where delta crosses +-B, so that impacts keep RK4's order"
        if located
        else "n_transient + n_record mesh periods of `steps` fixed RK4 steps, recording the last n_record"
    )
    name = "run_rk4_located" if located else "run_rk4"
    codes = (
        RUN_CODES if m == 1 else tuple((c, t.replace("counts[2]", f"counts[{2 * m}]")) for c, t in RUN_CODES)
    )
    return KernelInterface(name, f"{model}_{name}", what, arguments, "int", codes)


def _lanes(model: str, sizes: Sizes, located: bool) -> KernelInterface:
    """run_rk4 (or run_rk4_located) for LANES trajectories at once: the same arguments laid out
    [i * LANES + l], each lane its own step and parameter vector, a code per lane."""
    n, rows, m = sizes.n_states, sizes.count_rows(located), sizes.n_meshes
    scalar = "run_rk4_located" if located else "run_rk4"
    arguments = (
        _in("X0", "the initial states, [state * LANES + lane]", n, "lanes"),
        _in("u_table", U_TABLE, 2, "steps", sizes.n_inputs),
        *(_series_arguments() if located else ()),
        _in("p", "the lanes' parameter vectors, [parameter * LANES + lane]", sizes.n_parameters, "lanes"),
        _in("h", "each lane's step (its mesh period / steps)", "lanes"),
        _scalar("lanes", "long", "LANES, as the library's NAME_lanes() says (checked)"),
        *_periods(True),
        _out("X_final", "each lane's state at the end (its last finite one)", n, "lanes"),
        _out(
            "poincare",
            "the states at the end of each recorded period, [(period * N + state) * LANES + lane]",
            "n_record",
            n,
            "lanes",
        ),
        _out("stats", f"{scalar}'s {8 * m} figures per lane, [figure * LANES + lane]", 8 * m, "lanes"),
        _out(
            "counts",
            f"{scalar}'s {rows} counts per lane, [count * LANES + lane]",
            rows,
            "lanes",
            c_type="long *",
        ),
        _out(
            "codes",
            f"per lane, {scalar}'s code: 0, 1 non-finite, 2 beyond the bound",
            "lanes",
            c_type="long *",
        ),
        replace(
            _out(
                "series",
                f"{scalar}'s series per lane, [(row * {n + 2 * m} + value) * LANES + lane] (a lane that stops "
                "writes no more rows)",
            ),
            shape=None,
            optional=True,
        ),
        _scalar("stride", "long", "samples between two rows of series (>= 1)"),
    )
    what = f"{scalar} for LANES trajectories at once, arrays laid out [i * LANES + l]; codes per lane" + (
        " (a lane whose step crosses +-B takes the scalar split step)" if located else ""
    )
    name = f"run_rk4_lanes{'_located' if located else ''}"
    return KernelInterface(name, f"{model}_{name}", what, arguments, "int", LANES_CODES)


def _flow(model: str, sizes: Sizes) -> KernelInterface:
    """NAME_flow: the state and its derivative over whole mesh periods."""
    n = sizes.n_states
    arguments = (
        _in("X0", "the initial state", n),
        *_series_arguments(),
        _scalar("omega", "double", "the mesh angular frequency 2 pi f_m"),
        _in("p", _ROLES["p"], sizes.n_parameters),
        _scalar("steps", "long", "RK4 steps per mesh period"),
        _scalar("n_periods", "long", "mesh periods"),
        _out("X_final", "the state at the end", n),
        replace(_out("Phi", "d X_final / d X0, row-major (NULL: the state alone)", n * n), optional=True),
        _out(
            "counts",
            "the number of split steps" if sizes.n_meshes == 1 else "the crossings located, per mesh",
            sizes.n_meshes,
            c_type="long *",
        ),
    )
    what = "n_periods mesh periods of the state and of Phi' = J Phi, Phi(0) = I, steps split at +-B"
    return KernelInterface("flow", f"{model}_flow", what, arguments, "int", FLOW_CODES)


def _rhs_batch(model: str, sizes: Sizes) -> KernelInterface:
    arguments = (
        _scalar("n", "long", "the number of states"),
        _in("X", "n states, row-major", "n", sizes.n_states),
        _in("u", "n input vectors, row-major", "n", sizes.n_inputs),
        _in("p", _ROLES["p"], sizes.n_parameters),
        _out("dX", "n right-hand sides, row-major", "n", sizes.n_states),
    )
    return KernelInterface(
        "rhs_batch",
        f"{model}_rhs_batch",
        "rhs over n states at once (X, u: n rows each; p shared)",
        arguments,
    )


def _query(model: str, name: str, description: str, returns: str = "int") -> KernelInterface:
    return KernelInterface(name, f"{model}_{name}", description, (), returns)


def kernel_interfaces(model: str, sizes: Sizes) -> tuple[KernelInterface, ...]:
    """The exported functions other than the matrix functions: sizes, the batch rhs, whole runs, the flow."""
    return (
        _query(model, "input_hash", "the input hash the source was generated from", "const char *"),
        _query(model, "n_states", "N_STATES"),
        _query(model, "n_inputs", "N_INPUTS"),
        _query(model, "n_parameters", "N_PARAMETERS"),
        _rhs_batch(model, sizes),
        _run(model, sizes, False),
        _run(model, sizes, True),
        _query(model, "lanes", "the lanes of run_rk4_lanes (fixed at build time)"),
        _lanes(model, sizes, False),
        _lanes(model, sizes, True),
        _flow(model, sizes),
    )
