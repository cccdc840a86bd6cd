"""The backends' row evaluation: `rows` gives what one call a row gives, bit for bit, on the C and
the CasADi backend, and refuses arguments of different row counts."""

import numpy as np
import pytest

import modelgen


@pytest.mark.parametrize("backend", ["c", "casadi"])
def test_rows_equal_one_call_a_row_bit_for_bit(backend):
    model = modelgen.load_model(case="unmodified", backend=backend)
    n, rng = len(model.state_names), np.random.default_rng(4)
    X = rng.normal(scale=1e-5, size=(7, n))
    U = model.inputs_at_phase(np.linspace(0.0, 2.0 * np.pi, 7, endpoint=False))
    p = model.parameter_vector(600.0)
    for name, shape in (("jacobian", (7, n, n)), ("rhs", (7, n)), ("mesh_force", (7, 1))):
        together = model.backend.rows(name, X, U, p)
        assert together.shape == shape
        for r in range(7):
            assert np.array_equal(together[r].reshape(-1), np.ravel(model.backend(name, X[r], U[r], p)))
    # a 1-D argument is the same at every row
    fixed = model.backend.rows("rhs", X[2], U, p)
    assert all(np.array_equal(fixed[r], np.ravel(model.backend("rhs", X[2], U[r], p))) for r in range(7))
    with pytest.raises(ValueError, match=r"the 2-D arguments hold \[6, 7\] rows"):
        model.backend.rows("rhs", X[:6], U, p)
