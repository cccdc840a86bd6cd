"""The names a model file may give its coordinates, parameters and inputs.

Every declared name becomes a sympy symbol of the derivation and a local variable of the generated
C, so a name is refused when it would mean something else there: a name the derivation makes
itself (q_dot, q_ddot of a coordinate q, the mesh coordinate delta and delta_dot, the time t), a
name the generated C uses (its arguments and outputs X, u, p, c, dX, ..., the subexpressions
cse0, cse1, ...), a C keyword, or an identifier of <math.h> and <stddef.h> (a local `sin` would
hide the function). Refusing at load keeps the generated C identical to the names in the file.
"""

from __future__ import annotations

import re

C_KEYWORDS = frozenset(
    """
    auto break case char const continue default do double else entry enum extern float for goto if inline
    int long register restrict return short signed sizeof static struct switch typedef union unsigned void
    volatile while alignas alignof bool constexpr false nullptr static_assert thread_local true typeof
    typeof_unqual asm fortran
""".split()
)  # C89-C23 (and `entry`, which sympy's C printer renames), plus common extensions

C_STANDARD = frozenset(
    """
    acos asin atan atan2 cos sin tan acosh asinh atanh cosh sinh tanh exp exp2 expm1 frexp ilogb ldexp log
    log10 log1p log2 logb modf scalbn scalbln cbrt fabs hypot pow sqrt erf erfc lgamma tgamma ceil floor
    nearbyint rint lrint llrint round lround llround trunc fmod remainder remquo copysign nan nextafter
    nexttoward fdim fmax fmin fma
    INFINITY NAN HUGE_VAL HUGE_VALF HUGE_VALL FP_INFINITE FP_NAN FP_NORMAL FP_SUBNORMAL FP_ZERO FP_FAST_FMA
    FP_ILOGB0 FP_ILOGBNAN MATH_ERRNO MATH_ERREXCEPT math_errhandling fpclassify isfinite isinf isnan isnormal
    signbit isgreater isgreaterequal isless islessequal islessgreater isunordered float_t double_t
    M_E M_LOG2E M_LOG10E M_LN2 M_LN10 M_PI M_PI_2 M_PI_4 M_1_PI M_2_PI M_2_SQRTPI M_SQRT2 M_SQRT1_2
    NULL offsetof ptrdiff_t size_t wchar_t max_align_t
""".split()
)  # <math.h> and <stddef.h>, which the generated C includes

# The generated C's own identifiers inside the functions that unpack the names: the arguments
# (states X, inputs u, parameters p, parameter constants c, the meshes' side weights w), the outputs,
# the zeroing loop's i.
GENERATOR_NAMES = frozenset({"X", "u", "p", "c", "w", "dX", "J", "M", "K", "C", "out", "i"})
_CSE = re.compile(r"cse\d+")  # sympy's numbered common subexpressions (modelgen.emit.c_code)
# What else the functions that unpack the states and inputs use (not the parameters: those read
# them from c): the lane kernels' lane loop (l over L lanes, the constants' layout cs, ls), a family
# loop's member counter n, its subexpressions and sums over the members (mcse0, msum0, mcse0_1 ..,
# modelgen.emit.family_c) and the dead zone helper of several meshes. A state or input of such a
# name would shadow it: the generated C fails to build, or reads the wrong value.
STATE_GENERATOR_NAMES = frozenset({"L", "l", "cs", "ls", "n", "dead_zone"})
_MEMBER_CSE = re.compile(r"(mcse|msum)\d+(_\d+)?")
_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*")

CONSTANTS = {"pi": "3.14159... (pi)"}  # names with a fixed meaning in the model file's number expressions
MESH_COORDINATE = "delta"  # the derivation's symbol for the mesh coordinate; the reduced state's default name
TIME = "t"


def refusal(name: str, state: bool = False) -> str | None:
    """Why `name` may not be declared whatever the model (None if it may); `state`: a coordinate's
    or an input's name (a state or input of the generated C), which the kernels' own loop variables
    refuse too."""
    if not _IDENTIFIER.fullmatch(name):
        return "names are ASCII identifiers starting with a letter (A-Z, a-z, then digits and _)"
    if name in C_KEYWORDS:
        return f"'{name}' is a C keyword"
    if name in C_STANDARD:
        return (
            f"'{name}' is a C standard identifier of <math.h> or <stddef.h>, which the generated C includes"
        )
    if name in GENERATOR_NAMES or _CSE.fullmatch(name):
        return f"the generated C uses '{name}' for its own variables ({', '.join(sorted(GENERATOR_NAMES))}, cse0, cse1, ...)"
    if state and (name in STATE_GENERATOR_NAMES or _MEMBER_CSE.fullmatch(name)):
        return (
            f"the generated kernels use '{name}' for their own variables beside the states and inputs "
            f"({', '.join(sorted(STATE_GENERATOR_NAMES))}, mcse0, msum0, ...)"
        )
    if name == TIME:
        return "'t' is the time of the derivation"
    if name in CONSTANTS:
        return f"'{name}' is the constant {CONSTANTS[name]} in [drive] frequency_per_speed"
    if name in (MESH_COORDINATE, MESH_COORDINATE + "_dot"):
        return (
            f"'{name}' is the derivation's mesh coordinate ({MESH_COORDINATE}, {MESH_COORDINATE}_dot; "
            "the reduced state's name by default)"
        )
    return None


def derived_names(coordinates: list[str]) -> dict[str, str]:
    """The names the derivation makes from the coordinates, each with what it is."""
    out = {}
    for q in coordinates:
        out[q + "_dot"] = f"the velocity of the coordinate '{q}'"
        out[q + "_ddot"] = f"the acceleration of the coordinate '{q}'"
    return out
