"""The package imports its entry points on first use: the symbolic stages load no CasADi or xarray."""

import subprocess
import sys

import modelgen


def test_import_of_derive_leaves_casadi_and_xarray_unloaded_and_the_entry_points_still_work():
    code = (
        "import sys, modelgen.derive; heavy = sorted({'casadi', 'xarray'} & set(sys.modules)); "
        "assert not heavy, heavy; import modelgen; "
        "assert all(callable(getattr(modelgen, n)) for n in ('load_model', 'sweep', 'run', 'shoot', 'continue_orbit', 'trace')); "
        "assert modelgen.analysis.classify_motion and callable(modelgen.orbits.flow.flow)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr


def test_the_lazy_names_are_the_defining_modules_objects_and_unknown_names_are_refused():
    from modelgen.analysis.bifurcations import period_doublings
    from modelgen.orbits.continuation import continue_orbit
    from modelgen.runtime import load_model

    assert modelgen.load_model is load_model and modelgen.continue_orbit is continue_orbit
    assert modelgen.period_doublings is period_doublings
    assert {"load_model", "sweep", "shoot", "trace"} <= set(dir(modelgen)) and set(modelgen.__all__) <= set(
        dir(modelgen)
    )
    try:
        modelgen.no_such_thing
    except AttributeError as exc:
        assert "no_such_thing" in str(exc)
    else:
        raise AssertionError("an unknown name must raise AttributeError")
