"""modelgen.plots, the generic figures: importing it leaves the user's matplotlib backend as it was,
it reaches no model's own figures (the face gear's tooth contact lives in its wing), and each name
it exports is its defining module's object."""

import os
import subprocess
import sys

import modelgen.plots as plots


def _child(code: str, **env: str) -> subprocess.CompletedProcess:
    environment = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"} | env
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=environment
    )


def test_importing_the_figures_leaves_the_users_backend_as_it_was():
    code = (
        "import matplotlib; before = matplotlib.get_backend(); import modelgen.plots; "
        "after = matplotlib.get_backend(); assert before == after == 'svg', (before, after)"
    )
    done = _child(code, MPLBACKEND="svg")
    assert done.returncode == 0, done.stderr
    chosen = (
        "import matplotlib; matplotlib.use('pdf'); import modelgen.plots; "
        "assert matplotlib.get_backend() == 'pdf', matplotlib.get_backend()"
    )
    done = _child(chosen)
    assert done.returncode == 0, done.stderr


def test_the_generic_figures_neither_import_nor_export_the_face_gears():
    code = (
        "import sys, modelgen.plots as p; "
        "loaded = sorted(m for m in sys.modules if m.startswith(('modelgen.models', 'modelgen.plots_tooth'))); "
        "assert not loaded, loaded; "
        "assert not {'contact_path', 'arm_of_meshing_force', 'on_tooth'} & set(dir(p))"
    )
    done = _child(code)
    assert done.returncode == 0, done.stderr


def test_each_exported_name_is_its_defining_modules_object():
    from modelgen.plots import campbell, figure_tools, maps, runs, stability, state_grids

    modules = (campbell, figure_tools, maps, runs, stability, state_grids)
    for name in plots.__all__:
        owners = [m for m in modules if getattr(m, name, None) is getattr(plots, name)]
        assert owners, name
