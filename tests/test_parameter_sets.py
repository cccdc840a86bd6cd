"""A parameter set and a model file written outside the package (in a temporary folder), installed
as a plugin the way a user's package would be (a dist-info with an entry point on sys.path), then
regenerated and run with `modes`, `sweep` and `continue`: no change to modelgen.

The drive: one mesh spring with backlash in physical units, m x'' + c x' + k(t) f(x) = F eta(t),
eta = 1 + rho sin(theta), its values (and the derived c = 2 zeta sqrt(k m)) from the plugin's own
parameter file. Its linear steady response is known in closed form, so the numbers are checked too.
"""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest
import xarray as xr

import modelgen
from modelgen import parameter_sets
from modelgen.cli import main
from modelgen.errors import ParameterError

PLUGIN = '''
"""A user's parameter set: one gear mesh with backlash, in SI units."""
import math
import tomllib
from pathlib import Path

from modelgen.errors import ParameterError
from modelgen.parameter_sets import (DerivationNotes, Inputs, ModelParameters, OperatingRange, ParameterSet,
                                     Reference)
from modelgen.fourier import FourierSeries

DEFAULTS = {"mass_kg": 1.0, "stiffness_N_per_m": 1.0e8, "damping_ratio": 0.05, "half_backlash_um": 10.0,
            "teeth": 20, "ripple": 0.2, "load_ratio": 0.05}


class GearPair(ParameterSet):
    name = "gearpair"
    cases = ("smooth", "ripple")
    default_case = "smooth"
    supplies = ("m_e", "c_m", "B")
    notes = DerivationNotes({"energies": "Sect. 1"}, {"external_force": "GEARPAIR: the force carries eta(t)."})

    def resolve(self, path, overrides):
        given = tomllib.loads(Path(path).read_text()) if path else {}
        values, sources = dict(DEFAULTS), {k: "default" for k in DEFAULTS}
        for origin, table in (("file", given), ("override", overrides or {})):
            for key, value in table.items():
                if key not in DEFAULTS:
                    raise ParameterError(f"gearpair parameter '{key}' is unknown")
                values[key], sources[key] = value, origin
        values["c"] = 2 * values["damping_ratio"] * math.sqrt(values["stiffness_N_per_m"] * values["mass_kg"])
        sources["c"] = "derived (2 zeta sqrt(k m))"
        return ModelParameters(values, sources, str(path or ""), {}, self.name)

    def model_values(self, params):
        return {"m_e": params["mass_kg"], "c_m": params["c"], "B": params["half_backlash_um"] * 1e-6}

    def inputs(self, params, case):
        k0 = params["stiffness_N_per_m"]
        ripple = params["ripple"] * k0 if self.check_case(case) == "ripple" else 0.0
        return Inputs({"k": FourierSeries(k0, (ripple,), ()), "eta": FourierSeries(1.0, (), (params["load_ratio"],))},
                      params["teeth"] / 60.0)

    def reference(self, params):
        f = math.sqrt(params["stiffness_N_per_m"] / params["mass_kg"]) / (2 * math.pi)
        return Reference("Catalogue", (f,))

    def operating_range(self, params):
        return OperatingRange((1000.0, 9000.0), (500.0,))


PARAMETER_SET = GearPair()
'''

MODEL = """
[model]
name = "gearpair"
title = "One gear mesh with backlash, SI units (a user's model)"
source = "m x'' + c x' + k(t) f(x) = F eta(t)"

[coordinates]
x = { description = "mesh deflection along the line of action", unit = "m" }

[parameters]
m_e = { description = "equivalent mass", unit = "kg", sign = "positive" }
c_m = { description = "mesh damping", unit = "N s/m", sign = "nonnegative" }
B = { description = "half backlash", unit = "m", sign = "nonnegative" }
F = { description = "transmitted force", unit = "N", sign = "real" }

[inputs]
k = { description = "mesh stiffness", unit = "N/m", sign = "positive" }
eta = { description = "excitation factor", unit = "1", sign = "positive" }

[energy]
kinetic = "1/2*m_e*dot(x)**2"
potential = "0"

[mesh]
coordinate = "x"
coordinate_unit = "m"
stiffness = "k"
damping = "c_m"
nonlinearity = "backlash"
half_backlash = "B"

[forces]
virtual_work = "F*eta*x"

[drive]
speed = "rpm"
speed_unit = "rpm"
speed_description = "pinion speed"
load = "F"
load_unit = "N"
parameter_set = "gearpair"
"""


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The plugin on sys.path as an installed distribution would be, and the model regenerated."""
    root = tmp_path_factory.mktemp("user")
    site = root / "site"
    (site / "gearpair_set-0.1.dist-info").mkdir(parents=True)
    (site / "gearpair_set.py").write_text(PLUGIN)
    (site / "gearpair_set-0.1.dist-info" / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: gearpair-set\nVersion: 0.1\n"
    )
    (site / "gearpair_set-0.1.dist-info" / "entry_points.txt").write_text(
        "[modelgen.parameter_sets]\ngearpair = gearpair_set:PARAMETER_SET\n"
    )
    (root / "gearpair.toml").write_text(MODEL)
    (root / "pair.toml").write_text("mass_kg = 2.0\nstiffness_N_per_m = 2.0e8\n")
    sys.path.insert(0, str(site))
    try:
        assert (
            main(["regenerate", "--model", str(root / "gearpair.toml"), "--out", str(root / "generated")])
            == 0
        )
        yield root
    finally:
        sys.path.remove(str(site))


def test_the_plugin_is_found_by_name_and_annotates_the_derivation(installed):
    assert "gearpair" in parameter_sets.available() and "facegear" in parameter_sets.available()
    document = (installed / "generated" / "gearpair" / "derivation.md").read_text()
    assert "## 1. Coordinates and energies (Sect. 1)" in document
    assert "GEARPAIR: the force carries eta(t)." in document and "Table 3" not in document
    info = json.loads((installed / "generated" / "gearpair" / "model.json").read_text())
    assert info["drive"]["parameter_set"] == "gearpair"


def test_modes_of_the_users_model_beside_its_own_reference(installed, capsys):
    folder = str(installed / "generated" / "gearpair")
    assert main(["modes", "--model", folder, "--params", str(installed / "pair.toml"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    expected = math.sqrt(2.0e8 / 2.0) / (2 * math.pi)
    assert data["reference"] == "Catalogue"
    assert data["modes"][0]["frequency_hz"] == pytest.approx(expected, rel=1e-12)
    assert abs(data["modes"][0]["relative_error"]) < 1e-12
    assert main(["modes", "--model", folder]) == 0
    assert "largest deviation from Catalogue" in capsys.readouterr().out


def _linear_amplitude(rpm: float, *, m=1.0, k=1.0e8, zeta=0.05, force=500.0, rho=0.05, teeth=20) -> float:
    w = 2 * math.pi * teeth * rpm / 60.0
    return force * rho / abs(k - m * w**2 + 2j * zeta * math.sqrt(k * m) * w)


def test_sweep_of_the_users_model_matches_the_closed_form_and_runs_in_worker_processes(
    installed, tmp_path, capsys
):
    folder = str(installed / "generated" / "gearpair")
    out = tmp_path / "sweep.nc"
    assert (
        main(
            [
                "sweep",
                "--model",
                folder,
                "--rpm",
                "3000,4775,6000",
                "--torque",
                "500",
                "--transient",
                "200",
                "--record",
                "20",
                "--out",
                str(out),
                "--workers",
                "2",
            ]
        )
        == 0
    )
    ds = xr.load_dataset(out)
    assert ds.attrs["case"] == "smooth" and ds.attrs["load_parameter"] == "F"
    assert ds.attrs["source_c"] == "derived (2 zeta sqrt(k m))"
    amplitude = (ds["delta_max"].values - ds["delta_min"].values) / 2
    expected = [_linear_amplitude(r) for r in (3000.0, 4775.0, 6000.0)]
    np.testing.assert_allclose(amplitude, expected, rtol=2e-3)
    np.testing.assert_allclose(ds["delta_mean"].values, 10e-6 + 500.0 / 1e8, rtol=1e-3)  # B + F / k
    assert int(ds["separation_periods"].sum()) == 0
    # the API, with a worker process that rebuilds the model from its recipe
    model = modelgen.load_model(model=folder, case="ripple")
    swept = modelgen.sweep(
        model, [4000.0, 9000.0], 500.0, transient_periods=100, record_periods=10, workers=2
    )
    alone = modelgen.run(model, 9000.0, 500.0, transient_periods=100, record_periods=10)
    np.testing.assert_allclose(swept["poincare"].values[1], alone.poincare, rtol=1e-12, atol=1e-18)


def test_continue_on_the_users_model(installed, tmp_path, capsys):
    folder = str(installed / "generated" / "gearpair")
    assert (
        main(
            [
                "continue",
                "--model",
                folder,
                "--torque",
                "500",
                "--rpm",
                "4000:5500",
                "--points",
                "7",
                "--transient",
                "100",
                "--record",
                "8",
                "--workers",
                "1",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "branch" in out.lower()
    assert any(tmp_path.iterdir())


def test_the_users_cases_and_values_are_refused_as_its_plugin_says(installed):
    folder = str(installed / "generated" / "gearpair")
    with pytest.raises(ParameterError, match=r"case 2 is unknown: choose one of 'smooth' or 'ripple'"):
        modelgen.load_model(model=folder, case=2)
    with pytest.raises(ParameterError, match="gearpair parameter 'k_0' is unknown"):
        modelgen.load_model(model=folder, overrides={"k_0": 1.0})
    facegear_values = parameter_sets.find("facegear").resolve(None, None)
    with pytest.raises(ParameterError, match="takes values of 'gearpair', these are of 'facegear'"):
        modelgen.load_model(facegear_values, model=folder)


def test_an_uninstalled_parameter_set_is_refused_by_name(tmp_path):
    text = MODEL.replace('parameter_set = "gearpair"', 'parameter_set = "nosuchset"')
    (tmp_path / "m.toml").write_text(text)
    from modelgen.errors import ModelFileError
    from modelgen.modelfile.loader import load_model_file

    with pytest.raises(
        ModelFileError, match=r"parameter set 'nosuchset' is not installed: installed are .*facegear"
    ):
        load_model_file(tmp_path / "m.toml")
