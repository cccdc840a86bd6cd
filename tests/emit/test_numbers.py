"""The generated kernels compute what they computed before the templates were last reworded: every
exported function, whole run (plain and located), lane batch (shared and per-lane parameters) and
flow of every shipped model, called on fixed inputs (data/kernel_inputs.npz), equals bit for bit the
outputs recorded from the C as it stood before (data/kernel_digests.json: sha256 per array).

A change to the templates or the printer that changes the arithmetic fails here; one that changes
only comments and names does not. Refresh the digests only for a deliberate change of the numbers:
`python tests/emit/test_numbers.py --refresh`.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).resolve().parent / "data"
MODELS = ("facegear", "facegear8", "spur")
SCALES = (10.0, 300.0, 3000.0)  # initial states from quiet to impacting to beyond the bound

pytestmark = pytest.mark.skipif(
    shutil.which("gcc") is None and shutil.which("cc") is None, reason="needs a C compiler"
)


def digest(array: np.ndarray) -> str:
    a = np.ascontiguousarray(array)
    return hashlib.sha256(f"{a.dtype.str}{a.shape}".encode() + a.tobytes()).hexdigest()


def _functions(name, backend, generated, inp, out):
    p, Xs, us = inp[f"{name}_p"], inp[f"{name}_X"], inp[f"{name}_u"]
    for fn in generated.functions:
        values = []
        for X, u in zip(Xs, us):
            args = {"X": X, "u": u, "p": p}
            values.append(backend(fn, *(args[a] for a in generated.functions[fn].arguments)))
        out[f"{name}_fn_{fn}"] = np.array(values)
    dX = np.empty((len(Xs), len(generated.states)))
    backend.kernels["rhs_batch"](
        n=len(Xs), X=np.ascontiguousarray(Xs), u=np.ascontiguousarray(us), p=p, dX=dX
    )
    out[f"{name}_rhs_batch"] = dX


def _runs(name, backend, n, inp, out, located):
    table, coef, H, p = inp[f"{name}_table"], inp[f"{name}_coef"], int(inp[f"{name}_H"]), inp[f"{name}_p"]
    steps, X1 = int(inp[f"{name}_steps"]), inp[f"{name}_X"][0]
    for i, (h, scale) in enumerate([(h, s) for h in inp[f"{name}_h"] for s in SCALES]):
        res = dict(
            X_final=np.empty(n),
            poincare=np.full((12, n), np.nan),
            stats=np.empty(8),
            counts=np.zeros(4, dtype=np.int64),
            series=np.full((12 * steps // 5 + 1, n + 2), np.nan),
        )
        code = backend.kernels["run_rk4_located" if located else "run_rk4"](
            X0=X1 * scale, u_table=table, p=p, steps=steps, h=float(h), n_transient=20, n_record=12,
            bound=1e3, stride=5, **(dict(coef=coef, H=H) if located else {}), **res,
        )  # fmt: skip
        for k, v in res.items():
            out[f"{name}_rk4_{int(located)}_{i}_{k}"] = v
        out[f"{name}_rk4_{int(located)}_{i}_code"] = np.array(code)


def _lanes(name, backend, n, inp, out, located):
    table, coef, H, p = inp[f"{name}_table"], inp[f"{name}_coef"], int(inp[f"{name}_H"]), inp[f"{name}_p"]
    width, kernel = backend.lane_kernel(located)
    for per_lane in (False, True):
        P = np.tile(p[:, None], (1, width)) * (1.0 + 1e-3 * np.arange(width)[None, :] * per_lane)
        res = dict(
            X_final=np.zeros((n, width)),
            poincare=np.full((12, n, width), np.nan),
            stats=np.zeros((8, width)),
            counts=np.zeros((4, width), dtype=np.int64),
            codes=np.zeros(width, dtype=np.int64),
        )
        status = kernel(
            X0=np.ascontiguousarray(np.tile(inp[f"{name}_X"][0][:, None], (1, width)) * np.resize(SCALES, width)),
            u_table=table, p=np.ascontiguousarray(P), h=np.resize(inp[f"{name}_h"], width), lanes=width,
            steps=int(inp[f"{name}_steps"]), n_transient=20, n_record=12, bound=1e3, series=None, stride=1,
            **(dict(coef=coef, H=H) if located else {}), **res,
        )  # fmt: skip
        for k, v in res.items():
            out[f"{name}_lanes{width}_{int(located)}_{int(per_lane)}_{k}"] = v
        out[f"{name}_lanes{width}_{int(located)}_{int(per_lane)}_status"] = np.array(status)


def _flow(name, backend, n, inp, out):
    coef, H, p, steps = (
        inp[f"{name}_coef"],
        int(inp[f"{name}_H"]),
        inp[f"{name}_p"],
        int(inp[f"{name}_steps"]),
    )
    for scale in SCALES[:2]:
        X, Phi, counts = np.empty(n), np.empty((n, n)), np.zeros(1, dtype=np.int64)
        code = backend.kernels["flow"](
            X0=inp[f"{name}_X"][1] * scale, coef=coef, H=H, omega=2 * np.pi / (steps * inp[f"{name}_h"][1]),
            p=p, steps=steps, n_periods=3, X_final=X, Phi=Phi, counts=counts,
        )  # fmt: skip
        out[f"{name}_flow_{scale}"] = np.concatenate([X, Phi.ravel(), counts, [code]])


def kernel_outputs(root: Path | None = None) -> dict[str, np.ndarray]:
    """Every output array of the shipped models' kernels on the recorded inputs."""
    from modelgen.backends import CBackend
    from modelgen.manifest import GeneratedModel

    inp = dict(np.load(DATA / "kernel_inputs.npz"))
    out: dict[str, np.ndarray] = {}
    for name in MODELS:
        generated = GeneratedModel.read(name) if root is None else GeneratedModel.read(root / name)
        backend, n = CBackend(generated), len(generated.states)
        _functions(name, backend, generated, inp, out)
        for located in (False, True):
            _runs(name, backend, n, inp, out, located)
            _lanes(name, backend, n, inp, out, located)
        _flow(name, backend, n, inp, out)
    return out


def test_the_kernels_compute_bit_for_bit_what_they_computed_before():
    recorded = json.loads((DATA / "kernel_digests.json").read_text())
    outputs = kernel_outputs()
    compared = {k: v for k, v in outputs.items() if k in recorded}
    lanes = [k for k in outputs if "_lanes" in k and k not in recorded]  # another CPU's lane width
    assert set(compared) | set(lanes) == set(outputs) and len(compared) > 300
    differ = sorted(k for k, v in compared.items() if digest(v) != recorded[k])
    assert not differ, f"{len(differ)} arrays differ from the recorded numbers: {differ[:8]}"


if __name__ == "__main__" and sys.argv[1:] == ["--refresh"]:
    digests = {k: digest(v) for k, v in kernel_outputs().items()}
    (DATA / "kernel_digests.json").write_text(json.dumps(digests, indent=1, sort_keys=True) + "\n")
    print(f"{len(digests)} digests written")
