"""Parameter-set plugins that misbehave (issue 20, "plugins are trusted too much"): a plugin that
raises, returns the wrong type, or supplies values the model file's signs and ranges refuse is one
line naming the set and the method or key (exit 2 on the command line), refused when the model is
loaded, before any build or run; never a traceback, never a silent wrong number.

One plugin, installed as a user's package would be (a dist-info with entry points on sys.path), does
the right thing unless a test puts a trick in its MISCHIEF table: a function of what the method would
return, giving what it returns instead (or raising). Further entry points of the same package break
the plugin's own attributes and its import.
"""

from __future__ import annotations

import math
import sys

import pytest

import modelgen
from modelgen import parameter_sets
from modelgen.cli import main
from modelgen.declared_values import check_input_signs
from modelgen.errors import ModelgenError, ParameterError
from modelgen.fourier import MAX_HARMONICS, FourierSeries
from modelgen.parameter_sets import Inputs, MarkedSpeed, ModelParameters, OperatingRange, Reference
from modelgen.runtime import GeneratedModel

PLUGIN = '''
"""A user's parameter set that does whatever a test's MISCHIEF says."""
import math

from modelgen.errors import ParameterError
from modelgen.fourier import FourierSeries
from modelgen.parameter_sets import (DerivationNotes, Inputs, MarkedSpeed, ModelParameters, OperatingRange,
                                     ParameterSet, Reference)

MISCHIEF = {}  # method -> function of its proper result, giving what it returns (or raising)
DEFAULTS = {"mass_kg": 1.0, "stiffness_N_per_m": 1.0e8, "damping_ratio": 0.05, "half_backlash_um": 10.0}


class Hostile(ParameterSet):
    name = "hostile"
    cases = ("smooth", "ripple")
    default_case = "smooth"
    supplies = ("m_e", "c_m", "B")
    notes = DerivationNotes()

    def _odd(self, method, proper):
        trick = MISCHIEF.get(method)
        return proper if trick is None else trick(proper)

    def check_case(self, case):
        return self._odd("check_case", super().check_case(case))

    def resolve(self, path, overrides):
        values = dict(DEFAULTS, **(overrides or {}))
        return self._odd("resolve", ModelParameters(values, {}, str(path or ""), {}, self.name))

    def model_values(self, params):
        k, m = params["stiffness_N_per_m"], params["mass_kg"]
        c = 2 * params["damping_ratio"] * math.sqrt(k * m)
        return self._odd("model_values", {"m_e": m, "c_m": c, "B": params["half_backlash_um"] * 1e-6})

    def inputs(self, params, case):
        k0 = params["stiffness_N_per_m"]
        ripple = 0.2 * k0 if case == "ripple" else 0.0
        series = {"k": FourierSeries(k0, (ripple,), ()), "eta": FourierSeries(1.0, (), (0.05,))}
        return self._odd("inputs", Inputs(series, 20 / 60.0))

    def reference(self, params):
        f = math.sqrt(params["stiffness_N_per_m"] / params["mass_kg"]) / (2 * math.pi)
        return self._odd("reference", Reference("Catalogue", (f,)))

    def operating_range(self, params):
        return self._odd("operating_range", OperatingRange((1000.0, 9000.0), (500.0,)))

    def marked_speeds(self):
        return self._odd("marked_speeds", (MarkedSpeed(4775.0, "Catalogue p. 3", "resonance"),))


PARAMETER_SET = Hostile()


class WrongName(Hostile):
    name = "somebody_else"


class WrongCases(Hostile):
    name = "badcases"
    cases = "smooth"


class FloatCases(Hostile):
    name = "floatcases"
    cases = (1.5, 2.5)
    default_case = 1.5


class WrongDefault(Hostile):
    name = "baddefault"
    default_case = "rough"


class WrongSupplies(Hostile):
    name = "badsupplies"
    supplies = "m_e"


class WrongNotes(Hostile):
    name = "badnotes"
    notes = {"energies": "Sect. 1"}


class RaisingAttribute(Hostile):
    name = "badattribute"

    @property
    def supplies(self):
        raise RuntimeError("no supplies today")


BAD = {cls.name if cls is not WrongName else "wrongname": cls() for cls in
       (WrongName, WrongCases, FloatCases, WrongDefault, WrongSupplies, WrongNotes, RaisingAttribute)}
'''

ENTRY_POINTS = """[modelgen.parameter_sets]
hostile = hostile_set:PARAMETER_SET
wrongname = hostile_set:WRONG_NAME
badcases = hostile_set:WRONG_CASES
floatcases = hostile_set:FLOAT_CASES
baddefault = hostile_set:WRONG_DEFAULT
badsupplies = hostile_set:WRONG_SUPPLIES
badnotes = hostile_set:WRONG_NOTES
badattribute = hostile_set:RAISING_ATTRIBUTE
brokenimport = hostile_broken:PARAMETER_SET
missingobject = hostile_set:NO_SUCH_OBJECT
"""

MODEL = """
[model]
name = "hostile"
title = "One gear mesh with backlash whose values a hostile plugin supplies"
source = "m x'' + c x' + k(t) f(x) = F eta(t)"

[coordinates]
x = { description = "mesh deflection along the line of action", unit = "m" }

[parameters]
m_e = { description = "equivalent mass", unit = "kg", sign = "positive" }
c_m = { description = "mesh damping", unit = "N s/m", sign = "nonnegative" }
B = { description = "half backlash", unit = "m", sign = "nonnegative", range = [0.0, 0.001] }
F = { description = "transmitted force", unit = "N", sign = "nonnegative" }

[inputs]
k = { description = "mesh stiffness", unit = "N/m", sign = "positive" }
eta = { description = "excitation factor", unit = "1", sign = "nonnegative" }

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
parameter_set = "hostile"
"""


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """The plugin on sys.path as an installed distribution, and its model regenerated: the folder."""
    root = tmp_path_factory.mktemp("hostile")
    site = root / "site"
    info = site / "hostile_set-0.1.dist-info"
    info.mkdir(parents=True)
    aliases = "\n".join(
        f"{alias} = BAD[{key!r}]"
        for alias, key in (
            ("WRONG_NAME", "wrongname"),
            ("WRONG_CASES", "badcases"),
            ("FLOAT_CASES", "floatcases"),
            ("WRONG_DEFAULT", "baddefault"),
            ("WRONG_SUPPLIES", "badsupplies"),
            ("WRONG_NOTES", "badnotes"),
            ("RAISING_ATTRIBUTE", "badattribute"),
        )
    )
    (site / "hostile_set.py").write_text(PLUGIN + "\n" + aliases + "\n")
    (site / "hostile_broken.py").write_text("import no_such_module_anywhere\n")
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: hostile-set\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(ENTRY_POINTS)
    (root / "hostile.toml").write_text(MODEL)
    sys.path.insert(0, str(site))
    try:
        assert main(["regenerate", "--model", str(root / "hostile.toml"), "--out", str(root / "gen")]) == 0
        yield str(root / "gen" / "hostile")
    finally:
        sys.path.remove(str(site))


@pytest.fixture
def mischief(folder):
    """The plugin's MISCHIEF table, emptied after each test."""
    import hostile_set

    hostile_set.MISCHIEF.clear()
    yield hostile_set.MISCHIEF
    hostile_set.MISCHIEF.clear()


class BrokenMessage(Exception):
    """An exception whose message cannot even be printed."""

    def __str__(self) -> str:
        raise RuntimeError("no message")


def raising(exc: BaseException):
    def trick(_proper):
        raise exc

    return trick


def with_values(**changes):
    return lambda values: {**values, **changes}


def with_inputs(series=None, frequency=None, drop=()):
    def trick(proper: Inputs) -> Inputs:
        given = {k: v for k, v in proper.series.items() if k not in drop}
        given.update(series or {})
        return Inputs(given, proper.frequency_per_speed if frequency is None else frequency)

    return trick


def refused(folder: str, pattern: str, case: object = None) -> str:
    """Loading the model is refused with one line matching `pattern`; the message."""
    with pytest.raises(ParameterError, match=pattern) as caught:
        modelgen.load_model(model=folder, case=case)
    message = str(caught.value)
    assert "\n" not in message and "Traceback" not in message
    return message


def test_the_well_behaved_plugin_loads_and_its_numbers_are_right(mischief, folder):
    model = modelgen.load_model(model=folder)
    assert model.natural_frequencies()[0] == pytest.approx(math.sqrt(1.0e8) / (2 * math.pi), rel=1e-12)
    assert model.operating_range == OperatingRange((1000.0, 9000.0), (500.0,))
    assert model.reference.label == "Catalogue" and model.marked_speeds[0].speed == 4775.0
    assert model.frequency_per_speed == pytest.approx(1 / 3)
    # lists where tuples are asked for are taken, as tuples
    mischief["marked_speeds"] = list
    mischief["operating_range"] = lambda r: OperatingRange([1000, 9000], [500])
    model = modelgen.load_model(model=folder)
    assert model.marked_speeds == (MarkedSpeed(4775.0, "Catalogue p. 3", "resonance"),)
    assert model.operating_range == OperatingRange((1000.0, 9000.0), (500.0,))


@pytest.mark.parametrize(
    "method",
    ["check_case", "resolve", "model_values", "inputs", "reference", "operating_range", "marked_speeds"],
)
@pytest.mark.parametrize(
    "exc, shown",
    [
        (ValueError("bad\nthing"), "ValueError: bad thing"),
        (ZeroDivisionError("division by zero"), "ZeroDivisionError: division by zero"),
        (KeyError("mass_kg"), "KeyError: 'mass_kg'"),
        (RecursionError("maximum recursion depth exceeded"), "RecursionError: maximum recursion"),
        (ParameterError("two\nlines"), "ParameterError: two lines"),
        (BrokenMessage(), "BrokenMessage: (a BrokenMessage that cannot be shown)"),
    ],
)
def test_a_plugin_that_raises_is_one_line_naming_the_set_and_the_method(mischief, folder, method, exc, shown):
    mischief[method] = raising(exc)
    message = refused(folder, f"^parameter set 'hostile' failed in {method}: ")
    assert shown in message


def test_a_plugins_own_one_line_refusal_reaches_the_user_as_it_is(mischief, folder):
    for method in ("resolve", "model_values", "inputs", "operating_range"):
        mischief.clear()
        mischief[method] = raising(ParameterError(f"hostile parameter 'k_0' is unknown ({method})"))
        refused(folder, rf"^hostile parameter 'k_0' is unknown \({method}\)$")


@pytest.mark.parametrize(
    "method, returned, expected",
    [
        ("resolve", None, "a modelgen.parameter_sets.ModelParameters"),
        ("resolve", [1.0, 2.0], "a modelgen.parameter_sets.ModelParameters"),
        ("resolve", {"mass_kg": 1.0}, "a modelgen.parameter_sets.ModelParameters"),
        ("model_values", None, "a mapping of parameter names to numbers"),
        ("model_values", [("m_e", 1.0)], "a mapping of parameter names to numbers"),
        ("model_values", "m_e=1", "a mapping of parameter names to numbers"),
        ("inputs", None, "a modelgen.parameter_sets.Inputs"),
        ("inputs", [FourierSeries(1.0)], "a modelgen.parameter_sets.Inputs"),
        ("inputs", ({"k": FourierSeries(1.0)}, 0.3), "a modelgen.parameter_sets.Inputs"),
        ("reference", [967.0], "None or a modelgen.parameter_sets.Reference"),
        ("reference", "Table 3", "None or a modelgen.parameter_sets.Reference"),
        ("operating_range", None, "a modelgen.parameter_sets.OperatingRange"),
        ("operating_range", (1000.0, 9000.0), "a modelgen.parameter_sets.OperatingRange"),
        ("marked_speeds", None, "a tuple of modelgen.parameter_sets.MarkedSpeed"),
        ("marked_speeds", 4775.0, "a tuple of modelgen.parameter_sets.MarkedSpeed"),
        ("marked_speeds", {"speed": 4775.0}, "a tuple of modelgen.parameter_sets.MarkedSpeed"),
        ("check_case", "rough", "one of its cases"),
        ("check_case", None, "one of its cases"),
        ("check_case", True, "one of its cases"),
    ],
)
def test_a_plugin_that_returns_the_wrong_type_is_refused_naming_the_method(
    mischief, folder, method, returned, expected
):
    mischief[method] = lambda _proper: returned
    message = refused(folder, f"^parameter set 'hostile' {method} returned ")
    assert message.endswith(f"expected {expected}")


@pytest.mark.parametrize(
    "changes, pattern",
    [
        ({"m_e": -1}, r"model_values: parameter 'm_e' = -1.0 is refused: it must be a finite number > 0"),
        (
            {"m_e": 0.0},
            r"model_values: parameter 'm_e' = 0.0 is refused: it must be a finite number > 0 \(equivalent mass, kg\)",
        ),
        ({"m_e": math.nan}, r"model_values: parameter 'm_e' = nan is refused"),
        ({"m_e": math.inf}, r"model_values: parameter 'm_e' = inf is refused"),
        ({"m_e": 10**400}, r"model_values gives m_e = an int 1000.*, expected a number"),
        ({"m_e": "2.0"}, r"model_values gives m_e = a str '2.0', expected a number"),
        ({"m_e": None}, r"model_values gives m_e = None, expected a number"),
        ({"m_e": True}, r"model_values gives m_e = a bool True, expected a number"),
        ({"m_e": [1.0]}, r"model_values gives m_e = a list \[1.0\], expected a number"),
        ({"c_m": -5.0}, r"model_values: parameter 'c_m' = -5.0 is refused: it must be a finite number >= 0"),
        ({"B": -1e-6}, r"model_values: parameter 'B' = -1e-06 is refused: it must be a finite number >= 0"),
        (
            {"B": 0.01},
            r"model_values: parameter 'B' = 0.01 is refused: it must be a finite number >= 0 and in \[0, 0.001\]",
        ),
        ({"k_0": 1.0}, r"model_values gives 'k_0', which is not in its supplies \(m_e, c_m, B\)"),
        ({1: 1.0}, r"model_values gives 1, which is not in its supplies"),
    ],
)
def test_values_a_plugin_supplies_are_checked_as_the_model_files_own(mischief, folder, changes, pattern):
    mischief["model_values"] = lambda values: {**values, **changes}
    message = refused(folder, f"^parameter set 'hostile' {pattern}")
    assert "hostile" in message


def test_a_supplied_value_left_out_is_refused_by_name(mischief, folder):
    mischief["model_values"] = lambda values: {k: v for k, v in values.items() if k != "c_m"}
    refused(folder, r"^parameter set 'hostile' model_values gives no value to c_m, which it supplies$")


@pytest.mark.parametrize(
    "frequency", [-1 / 3, 0.0, -0.0, math.nan, math.inf, -math.inf, "0.33", None, True, [0.3]]
)
def test_frequency_per_speed_must_be_a_finite_number_above_zero(mischief, folder, frequency):
    mischief["inputs"] = lambda proper: Inputs(proper.series, frequency)
    refused(
        folder,
        r"^parameter set 'hostile' inputs returned frequency_per_speed = .*, expected a finite number > 0$",
    )


@pytest.mark.parametrize(
    "trick, pattern",
    [
        (
            with_inputs({"k": FourierSeries(math.nan)}),
            r"inputs returned input 'k' mean = a float nan, expected a finite",
        ),
        (
            with_inputs({"k": FourierSeries(1e8, (math.inf,))}),
            r"input 'k' cos\[0\] = a float inf, expected a finite",
        ),
        (
            with_inputs({"k": FourierSeries(1e8, ("a",))}),
            r"input 'k' cos\[0\] = a str 'a', expected a finite number",
        ),
        (with_inputs({"k": FourierSeries("1e8")}), r"input 'k' mean = a str '1e8', expected a finite number"),
        (
            with_inputs({"k": FourierSeries(1e8, 5.0)}),
            r"input 'k' cos = a float 5.0, expected a tuple of numbers",
        ),
        (
            with_inputs({"k": 1e8}),
            r"inputs returned input 'k' = a float 100000000.0, expected a modelgen.fourier",
        ),
        (
            with_inputs({"k": None}),
            r"inputs returned input 'k' = None, expected a modelgen.fourier.FourierSeries",
        ),
        (
            with_inputs({"k": FourierSeries(1e8, (0.0,) * (MAX_HARMONICS + 1))}),
            rf"input 'k' with {MAX_HARMONICS + 1} cos harmonics, more than the limit of {MAX_HARMONICS}",
        ),
        (
            with_inputs({"k": FourierSeries(-1e8)}),
            r"inputs: input 'k' falls to -1e\+08 over a mesh period: .* positive",
        ),
        (with_inputs({"k": FourierSeries(0.0)}), r"inputs: input 'k' falls to 0 over a mesh period"),
        (
            with_inputs({"k": FourierSeries(1e8, (2e8,))}),
            r"inputs: input 'k' falls to -1e\+08 over a mesh period",
        ),
        (
            with_inputs({"k": FourierSeries(1e8, (), (0.0, 0.0, 1.5e8))}),
            r"inputs: input 'k' falls to -[45]\.?\d*e\+07 over",
        ),
        (with_inputs({"eta": FourierSeries(1.0, (), (1.2,))}), r"input 'eta' falls to -0.2 .* nonnegative"),
        (with_inputs(drop=("k",)), r"^model 'hostile': parameter set hostile supplies no input k$"),
        (
            lambda proper: Inputs([("k", FourierSeries(1.0))], 0.3),
            r"inputs returned series a list .*, expected a mapping",
        ),
    ],
)
def test_input_series_a_plugin_supplies_are_checked(mischief, folder, trick, pattern):
    mischief["inputs"] = trick
    message = refused(folder, pattern)
    assert "hostile" in message


@pytest.mark.parametrize(
    "returned, pattern",
    [
        (
            OperatingRange((9000.0, 1000.0)),
            r"speeds = \(9000, 1000\), expected \(low, high\) with low < high",
        ),
        (
            OperatingRange((1000.0, 1000.0)),
            r"speeds = \(1000, 1000\), expected \(low, high\) with low < high",
        ),
        (OperatingRange((math.nan, 9000.0)), r"speeds low = a float nan, expected a finite number > 0"),
        (OperatingRange((1000.0, math.inf)), r"speeds high = a float inf, expected a finite number > 0"),
        (OperatingRange((-5.0, 9000.0)), r"speeds low = a float -5.0, expected a finite number > 0"),
        (OperatingRange((0.0, 9000.0)), r"speeds low = a float 0.0, expected a finite number > 0"),
        (OperatingRange(("1000", 9000.0)), r"speeds low = a str '1000', expected a finite number > 0"),
        (OperatingRange((1000.0, 5000.0, 9000.0)), r"speeds = a tuple .*, expected None or \(low, high\)"),
        (OperatingRange("1000-9000"), r"speeds = a str '1000-9000', expected None or \(low, high\)"),
        (OperatingRange(None, None), r"loads = None, expected a tuple of numbers"),
        (OperatingRange(None, (math.nan,)), r"loads\[0\] = a float nan, expected a finite number"),
        (OperatingRange(None, ("500",)), r"loads\[0\] = a str '500', expected a finite number"),
        (
            OperatingRange(None, (500.0, -10.0)),
            r"operating_range: parameter 'F' = -10.0 is refused: it must be",
        ),
    ],
)
def test_an_operating_range_is_checked(mischief, folder, returned, pattern):
    mischief["operating_range"] = lambda _proper: returned
    refused(
        folder,
        "^parameter set 'hostile' operating_range" + (":" if "parameter 'F'" in pattern else " returned"),
    )
    refused(folder, pattern)


@pytest.mark.parametrize(
    "method, returned, pattern",
    [
        (
            "reference",
            Reference("T", ()),
            r"reference returned natural_frequencies_hz = a tuple \(\), expected",
        ),
        (
            "reference",
            Reference("T", (math.nan,)),
            r"natural_frequencies_hz\[0\] = a float nan, expected a finite",
        ),
        ("reference", Reference("T", (967.0, -1.0)), r"natural_frequencies_hz\[1\] = a float -1.0, expected"),
        (
            "reference",
            Reference("T", ("967",)),
            r"natural_frequencies_hz\[0\] = a str '967', expected a finite",
        ),
        ("reference", Reference("T", 967.0), r"natural_frequencies_hz = a float 967.0, expected a tuple"),
        ("reference", Reference(None, (967.0,)), r"reference returned label = None, expected a str"),
        ("reference", Reference("T", (967.0,), 5), r"reference returned note = an int 5, expected a str"),
        (
            "reference",
            Reference("T", (967.0,), "", "hostile"),
            r"models = a str 'hostile', expected a tuple of str",
        ),
        (
            "marked_speeds",
            (MarkedSpeed(-1.0, "Fig", "x"),),
            r"\[0\].speed = a float -1.0, expected a finite number > 0",
        ),
        (
            "marked_speeds",
            (MarkedSpeed(math.nan, "Fig", "x"),),
            r"\[0\].speed = a float nan, expected a finite",
        ),
        (
            "marked_speeds",
            (MarkedSpeed("4775", "Fig", "x"),),
            r"\[0\].speed = a str '4775', expected a finite",
        ),
        ("marked_speeds", (MarkedSpeed(4775.0, None, "x"),), r"\[0\].where = None, expected a str"),
        ("marked_speeds", (MarkedSpeed(4775.0, "Fig", 3),), r"\[0\].what = an int 3, expected a str"),
        ("marked_speeds", (4775.0,), r"marked_speeds returned \[0\] = a float 4775.0, expected a modelgen"),
    ],
)
def test_a_reference_and_marked_speeds_are_checked(mischief, folder, method, returned, pattern):
    mischief[method] = lambda _proper: returned
    refused(folder, f"^parameter set 'hostile' {method} returned ")
    refused(folder, pattern)


@pytest.mark.parametrize(
    "trick, pattern",
    [
        (
            lambda p: ModelParameters(p.values, {}, "", {}, "facegear"),
            r"resolve returned values of parameter set 'facegear', expected its own name",
        ),
        (lambda p: ModelParameters(p.values, {}, "", {}, ""), r"resolve returned values of parameter set ''"),
        (
            lambda p: ModelParameters([1.0], {}, "", {}, "hostile"),
            r"resolve returned values a list \[1.0\], expected a",
        ),
        (
            lambda p: ModelParameters({1: 1.0}, {}, "", {}, "hostile"),
            r"resolve returned values a dict \{1: 1.0\}, expected a mapping of str keys",
        ),
        (
            lambda p: ModelParameters(p.values, None, "", {}, "hostile"),
            r"resolve returned sources None, expected",
        ),
        (
            lambda p: ModelParameters(p.values, {}, "", {"x": 1}, "hostile"),
            r"resolve returned tables that are not",
        ),
        (
            lambda p: ModelParameters(p.values, {}, None, {}, "hostile"),
            r"resolve returned path None, expected a str",
        ),
        (
            lambda p: ModelParameters({**p.values, "f": lambda: 1}, {}, "", {}, "hostile"),
            r"resolve returned values that cannot be pickled \(worker processes rebuild",
        ),
    ],
)
def test_values_a_plugin_resolves_are_checked(mischief, folder, trick, pattern):
    mischief["resolve"] = trick
    refused(folder, f"^parameter set 'hostile' {pattern}")


@pytest.mark.parametrize(
    "name, pattern",
    [
        (
            "wrongname",
            r"^parameter set 'wrongname' \(hostile_set:WRONG_NAME\) names itself a str 'somebody_else'",
        ),
        (
            "badcases",
            r"^parameter set 'badcases' cases is a str 'smooth', expected a tuple \(each an int or a str\)$",
        ),
        ("floatcases", r"^parameter set 'floatcases' cases holds a float 1.5, expected an int or a str$"),
        (
            "baddefault",
            r"^parameter set 'baddefault' default_case is a str 'rough', expected one of its cases$",
        ),
        (
            "badsupplies",
            r"^parameter set 'badsupplies' supplies is a str 'm_e', expected a tuple \(each a str\)$",
        ),
        ("badnotes", r"^parameter set 'badnotes' notes is a dict .*, expected a DerivationNotes of strings"),
        (
            "badattribute",
            r"^parameter set 'badattribute' failed in supplies: RuntimeError: no supplies today$",
        ),
        ("brokenimport", r"^parameter set 'brokenimport' \(hostile_broken:PARAMETER_SET\) failed to load: "),
        ("missingobject", r"^parameter set 'missingobject' .* failed to load: AttributeError: "),
    ],
)
def test_a_plugins_attributes_and_its_import_are_checked_when_it_is_found(folder, name, pattern):
    with pytest.raises(ParameterError, match=pattern) as caught:
        parameter_sets.find(name)
    assert "\n" not in str(caught.value)


def test_the_face_gears_own_plugin_passes_every_check():
    face = parameter_sets.find("facegear")
    assert isinstance(face, parameter_sets.CheckedParameterSet) and face.plugin.name == "facegear"
    params = face.resolve(None, None)
    assert face.model_values(params)["m_p"] == 0.19
    signs = GeneratedModel.read("facegear").input_signs
    assert signs == {"k_m": "positive", "r_m": "positive", "eta": "real"}
    for case in face.cases:
        inputs = face.inputs(params, case)
        check_input_signs("parameter set 'facegear'", inputs.series, signs)
        assert inputs.frequency_per_speed == pytest.approx(19 / 60)
    assert face.operating_range(params) == OperatingRange((100.0, 10000.0), (10.0, 600.0))
    assert face.reference(params).natural_frequencies_hz == (967.0, 1294.0, 6515.0, 7065.0, 10430.0)
    assert len(face.marked_speeds()) == 14


@pytest.mark.parametrize(
    "command, method, trick, names",
    [
        ("modes", "model_values", with_values(m_e=-1), "parameter 'm_e' = -1.0 is refused"),
        ("sweep", "model_values", with_values(B=-1e-5), "parameter 'B' = -1e-05 is refused"),
        (
            "sweep",
            "inputs",
            with_inputs(frequency=-1 / 3),
            "inputs returned frequency_per_speed = a float -0.333",
        ),
        ("modes", "inputs", with_inputs(frequency="0.3"), "frequency_per_speed = a str '0.3'"),
        (
            "campbell",
            "operating_range",
            lambda r: OperatingRange((9000.0, 1000.0)),
            "operating_range returned speeds",
        ),
        ("modes", "resolve", raising(ValueError("no\nfile")), "failed in resolve: ValueError: no file"),
        ("modes", "reference", lambda r: [967.0], "reference returned a list [967.0], expected None or"),
        ("campbell", "marked_speeds", raising(TypeError("oops")), "failed in marked_speeds: TypeError: oops"),
    ],
)
def test_the_command_line_says_one_line_with_exit_code_2(
    mischief, folder, tmp_path, capsys, command, method, trick, names
):
    mischief[method] = trick
    argv = {
        "modes": ["modes", "--model", folder],
        "sweep": [
            "sweep",
            "--model",
            folder,
            "--rpm",
            "3000,6000",
            "--torque",
            "500",
            "--transient",
            "20",
            "--record",
            "4",
            "--out",
            str(tmp_path / "s.nc"),
        ],
        "campbell": ["campbell", "--model", folder, "--out", str(tmp_path / "campbell")],
    }[command]
    assert main(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in captured.err, captured.err
    assert lines[0].startswith("modelgen: error: parameter set 'hostile' ") and names in lines[0], lines[0]
    assert not (tmp_path / "s.nc").exists() and not (tmp_path / "campbell").exists()


def test_a_model_file_without_a_parameter_set_is_checked_the_same_way():
    # its inputs' signs too: the spur pair's mesh stiffness is positive, its error real
    signs = GeneratedModel.read("spur").input_signs
    assert signs == {"k": "positive", "e": "real"}
    with pytest.raises(
        ModelgenError, match=r"^model 'spur' inputs: input 'k' falls to -0.5 over a mesh period"
    ):
        check_input_signs("model 'spur'", {"k": FourierSeries(0.5, (1.0,))}, signs)
    check_input_signs(
        "model 'spur'", {"k": FourierSeries(1.0, (0.5,)), "e": FourierSeries(0.0, (5.0,))}, signs
    )


@pytest.mark.parametrize(
    "line, pattern",
    [
        (
            "speed_range_rpm = [9000.0, 100.0]",
            r"speed_range_rpm = \[9000.0, 100.0\] in \[operation\] of .* low < high",
        ),
        (
            "speed_range_rpm = [0.0, 100.0]",
            r"speed_range_rpm = \[0.0, 100.0\] in \[operation\] .* finite numbers > 0",
        ),
        (
            "speed_range_rpm = ['a', 100.0]",
            r"speed_range_rpm = \['a', 100.0\] in \[operation\] of .* is refused",
        ),
        ("speed_range_rpm = [100.0]", r"speed_range_rpm = \[100.0\] in \[operation\] of .* \[low, high\]"),
        ("speed_range_rpm = 5", r"speed_range_rpm = 5 in \[operation\] of .* \[low, high\]"),
        (
            "pinion_torques = 600",
            r"pinion_torques = 600 in \[operation\] of .* a list of finite numbers \(N m\)",
        ),
        (
            "pinion_torques = [true]",
            r"pinion_torques = \[True\] in \[operation\] of .* a list of finite numbers",
        ),
        (
            "natural_frequencies_hz = [967.0, -3]",
            r"natural_frequencies_hz = \[967.0, -3\] in \[expected\] .* > 0",
        ),
    ],
)
def test_the_face_gears_operation_and_expected_tables_are_checked_by_key(tmp_path, capsys, line, pattern):
    from modelgen.models.facegear.parameter_file import REFERENCE_FILE

    key = line.split(" =")[0]
    text = "\n".join(
        line if row.startswith(f"{key} =") else row for row in REFERENCE_FILE.read_text().splitlines()
    )
    assert line in text
    (tmp_path / "bad.toml").write_text(text)
    with pytest.raises(ParameterError, match=pattern):
        modelgen.load_model(tmp_path / "bad.toml")
    assert main(["modes", "--params", str(tmp_path / "bad.toml")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and key in err and "Traceback" not in err
