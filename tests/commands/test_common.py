"""The option values read from text (speeds_from_text)."""

import numpy as np
import pytest

from modelgen.cli import speeds_from_text
from modelgen.errors import ParameterError


def test_speed_grid_text():
    assert np.allclose(speeds_from_text("100:10000:991")[:3], [100, 110, 120])
    assert len(speeds_from_text("100:10000:991")) == 991
    assert list(speeds_from_text("5651,5781")) == [5651.0, 5781.0]
    with pytest.raises(ParameterError, match="start:stop:count"):
        speeds_from_text("100-200")
