"""A resonance's source is read off the response (issue 21): the harmonic that carries it, not the
crossing nearest in speed."""

import pytest

import modelgen
from modelgen.analysis.sources import response_source


@pytest.fixture(scope="module")
def unmodified():
    return modelgen.load_model(case="unmodified", backend="c")


def test_a_resonance_is_attributed_from_the_response_not_the_nearest_crossing(unmodified):
    """At 5300 rpm (the jump window) the 6th harmonic of delta carries 33 um, the 4th 2.4 um
    (order 4 of mode 3 is the crossing nearest in speed, at 5134 rpm): the source is 6 f_m = f_5."""
    source = response_source(unmodified, 5300.0, 600.0)
    assert (source.order, source.mode) == (6, 5)
    assert source.amplitudes[5] == pytest.approx(33e-6, rel=0.03)
    assert source.amplitudes[3] == pytest.approx(2.4e-6, rel=0.05)
    assert source.crossing_speed == pytest.approx(5485.6, abs=0.05)
    # near 6585 rpm the 3rd harmonic (3 f_m = f_3 at 6845 rpm) dominates the 5th
    near = response_source(unmodified, 6585.0, 600.0)
    assert (near.order, near.mode) == (3, 3) and near.amplitudes[2] > 1.8 * near.amplitudes[4]
