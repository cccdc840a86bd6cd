"""The store's fingerprint: the entries it has always hashed, under their names, from a run plan and
the sweep's settings, so that a store written before the run plan resumes under it."""

import json

import numpy as np

import modelgen
from modelgen.sweeps import sweep_fingerprint
from modelgen.sweeps.checks import SweepSettings
from modelgen.sweeps.store import sweep_arguments

# a spur sweep's fingerprint entries as stores written before the run plan held them (less the
# model's input hash, which changes with the generated code)
BEFORE = (
    '{"bound": 1000.0, "case": "None", "direction": "independent", "format": 1, "initial_state": [0.0, 0.0], '
    '"inputs": [{"cos": [], "mean": 1.0, "sin": []}, {"cos": [1.0], "mean": 0.0, "sin": []}], "lanes": 4, '
    '"locate_impacts": false, "method": "rk4", "p": [0.05, 1.0, 0.1, 0.02], '
    '"parameters": {"F_a": 0.02, "F_m": 0.1, "b": 1.0, "zeta": 0.05}, "record_periods": 4, "rpm": [0.8, 0.9], '
    '"samples_per_period": 0, "series": [], '
    '"steps": {"minimum": 96, "per_input_harmonic": 160, "per_natural_period": 32}, "torque": 0.1, '
    '"transient_periods": 50}'
)


def test_the_fingerprint_holds_the_entries_stores_have_always_held():
    spur = modelgen.load_model(model="spur")
    plan = modelgen.RunPlan(transient_periods=50, record_periods=4).resolved(spur)
    entries = SweepSettings(0.1, "independent", lanes=4).entries(plan)
    speeds, X0 = np.array([0.8, 0.9]), np.zeros(2)
    found = sweep_arguments(spur, speeds, X0, entries)
    assert found.pop("model") == spur.generated.input_hash
    assert json.dumps(found, sort_keys=True) == BEFORE
    # the plan's own steps, when it fixes them, take the step rule's place
    fixed = SweepSettings(0.1, "independent", lanes=4).entries(modelgen.RunPlan(steps=128).resolved(spur))
    assert sweep_arguments(spur, speeds, X0, fixed)["steps"] == 128
    assert sweep_fingerprint(spur, speeds, X0, fixed) != sweep_fingerprint(spur, speeds, X0, entries)
