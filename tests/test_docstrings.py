"""The public entry points carry numpydoc sections, and their examples (on the spur pair) run."""

import doctest

import pytest

import modelgen
from modelgen.analysis import (
    classify_motion,
    coexisting_attractors,
    impact_class,
    jump_windows,
    motion_classes,
    period_doublings,
)
from modelgen.analysis.dynamic_factor import dynamic_factor_map
from modelgen.analysis.lyapunov import lyapunov, lyapunov_speeds
from modelgen.analysis.resonance import campbell_crossings, modes
from modelgen.flow import flow
from modelgen.lanes import chain_lanes, run_lanes, variant_vectors

ENTRY_POINTS = [
    modelgen.load_model,
    modelgen.run,
    modelgen.sweep,
    modelgen.sweep_variants,
    modelgen.sweep_states,
    flow,
    modelgen.shoot,
    modelgen.continue_orbit,
    modes,
    campbell_crossings,
    dynamic_factor_map,
    lyapunov,
    classify_motion,
    motion_classes,
    period_doublings,
    impact_class,
    jump_windows,
    coexisting_attractors,
    run_lanes,
    chain_lanes,
    variant_vectors,
    modelgen.basins,
    modelgen.regime_chart,
    lyapunov_speeds,
]


@pytest.mark.parametrize("function", ENTRY_POINTS, ids=lambda f: f.__name__)
def test_entry_point_is_documented_and_its_example_runs(function):
    doc = function.__doc__ or ""
    for section in ("Parameters\n    ----------", "Returns\n    -------", "Examples\n    --------"):
        assert section in doc, f"{function.__name__} lacks {section.split()[0]}"
    finder = doctest.DocTestFinder(recurse=False)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    tests = finder.find(function, function.__name__, globs={})
    assert tests and tests[0].examples
    for test in tests:
        runner.run(test)
    assert runner.failures == 0, f"{runner.failures} example(s) of {function.__name__} failed"
