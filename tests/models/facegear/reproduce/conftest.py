"""What the reproduction's tests share: the unmodified drive, its modes and a small dynamic-factor
map (made once for the package)."""

import pytest

import modelgen


@pytest.fixture(scope="package")
def unmodified():
    from modelgen.analysis.dynamic_factor import dynamic_factor_map
    from modelgen.analysis.resonance import modes

    model = modelgen.load_model(case="unmodified", backend="c")
    return model, modes(model), dynamic_factor_map(model, [5200.0, 5300.0, 6600.0], 600.0)
