"""What the emission tests share: planetary3's derivation, made once per test process (its tests
of `families` and `family_loops` are kept on one worker by their xdist_group)."""

from pathlib import Path

import pytest

from modelgen.derive import derive
from modelgen.modelfile.loader import load_model_file

MODELS = Path(__file__).resolve().parents[2] / "modelgen" / "models"


@pytest.fixture(scope="session")
def planetary3_derived():
    """(spec, derived model) of planetary3 (5-6 s of sympy)."""
    spec = load_model_file(MODELS / "planetary3" / "model.toml")
    return spec, derive(spec)
