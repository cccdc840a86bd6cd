"""Spine benchmark: time of a full regeneration, and ns per right-hand-side evaluation of the
compiled C, the CasADi Function and a lambdified numpy version, on the same states.

Prints figures; asserts nothing. Run: python benchmarks/bench_spine.py [--n 20000] [--repeat 5]
Per-evaluation costs are measured two ways: batched (one call over n states: the C loop
`facegear_rhs_batch`, CasADi's `Function.map`, numpy broadcasting) and per call from Python
(which is what a Python integrator pays). Ratios are against the compiled C of the same run.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile

import casadi
import numpy as np
import sympy as sp

import modelgen
from timing import best  # benchmarks/timing.py, beside this script
from modelgen.derive import derive
from modelgen.modelfile.loader import load_model_file
from modelgen.models.facegear import MODEL_FILE
from modelgen.regenerate import generate_all
from modelgen.runtime import CasadiBackend, CBackend


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=20000, help="states per batch")
    ap.add_argument("--calls", type=int, default=5000, help="single calls from Python")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()

    regen = [best(generate_all, 1) for _ in range(3)]
    print(
        f"regenerate in memory (derive + docs + C + CasADi): median {statistics.median(regen):.2f} s over 3 runs"
    )
    with tempfile.TemporaryDirectory() as tmp:
        command = [sys.executable, "-m", "modelgen.cli", "regenerate", "--out", tmp]
        whole = [best(lambda: subprocess.run(command, check=True, capture_output=True), 1) for _ in range(3)]
    print(
        "`modelgen regenerate` as a command (with interpreter start and imports): median "
        f"{statistics.median(whole):.2f} s (goal < 10 s)"
    )

    model = modelgen.load_model(case=3, backend="c")
    rng = np.random.default_rng(0)
    n = args.n
    X = np.ascontiguousarray(
        np.c_[rng.normal(size=(n, 4)) * 1e-5, rng.uniform(-2e-4, 2e-4, n), rng.normal(size=(n, 5)) * 1e-2]
    )
    u = np.ascontiguousarray(np.c_[rng.uniform(2e8, 4e8, n), np.full(n, 0.0524), rng.uniform(0.8, 1.2, n)])
    p = model.parameter_vector(600.0)

    c = CBackend(model.generated)
    out = np.empty_like(X)
    t_c = (
        best(
            lambda: c.rhs_batch(n, X.ctypes.data, u.ctypes.data, p.ctypes.data, out.ctypes.data), args.repeat
        )
        / n
    )

    cas = CasadiBackend(model.generated).function("rhs")
    mapped = cas.map(n, "serial")
    XT, uT, pT = casadi.DM(X.T), casadi.DM(u.T), casadi.DM(np.repeat(p[:, None], n, axis=1))
    t_cas = best(lambda: mapped(XT, uT, pT), args.repeat) / n

    d = derive(load_model_file(MODEL_FILE))
    syms = [*d.state.state, *(q.symbol for q in d.inputs), *(q.symbol for q in d.parameters)]
    f_np = sp.lambdify(syms, list(d.state.rhs), modules="numpy", cse=True)
    cols = [*X.T, *u.T, *(np.full(n, v) for v in p)]
    t_np = best(lambda: f_np(*cols), args.repeat) / n

    check = np.array([np.broadcast_to(v, n) for v in f_np(*cols)]).T
    agreement = np.max(np.abs(check - out) / np.maximum(np.abs(out).max(axis=0), 1e-300))

    calls = args.calls
    Xs, us = X[:calls], u[:calls]
    t_c1 = best(lambda: [c("rhs", Xs[k], us[k], p) for k in range(calls)], args.repeat) / calls
    t_cas1 = best(lambda: [cas(Xs[k], us[k], p) for k in range(calls)], args.repeat) / calls
    t_np1 = best(lambda: [f_np(*Xs[k], *us[k], *p) for k in range(calls)], args.repeat) / calls

    print(f"\nns per rhs evaluation, facegear (10 states), best of {args.repeat}:")
    print(f"{'backend':<28}{'batched (n=%d)' % n:>18}{'x C':>8}{'per Python call':>18}{'x C':>8}")
    for name, tb, t1 in (
        ("compiled C (ctypes)", t_c, t_c1),
        ("CasADi Function", t_cas, t_cas1),
        ("numpy lambdify (cse)", t_np, t_np1),
    ):
        print(f"{name:<28}{tb * 1e9:>18.1f}{tb / t_c:>8.1f}{t1 * 1e9:>18.0f}{t1 / t_c1:>8.1f}")
    print(f"(numpy and C outputs agree to {agreement:.1e} of each output's largest magnitude)")


if __name__ == "__main__":
    main()
