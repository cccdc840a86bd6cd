"""A model file's [reference] (modelgen.modelfile.reference): published natural frequencies of its
defaults, each refusal naming the key and the rule."""

import tomllib
from pathlib import Path

import pytest

from modelgen.errors import ModelFileError
from modelgen.modelfile.loader import load_model_file

MODELS = Path(__file__).resolve().parents[2] / "modelgen" / "models"
SPUR = (MODELS / "spur" / "model.toml").read_text()  # one coordinate: at most one frequency


def _load(tmp_path, table: str):
    path = tmp_path / "m.toml"
    path.write_text(SPUR + "\n[reference]\n" + table)
    return load_model_file(path)


def test_the_planetary_files_carry_lin_and_parkers_table():
    """planetary4 read whole; planetary3 and 5 (the same file but for the count and the table, as
    test_planetary_models checks) by their [reference] alone."""
    ref = load_model_file(MODELS / "planetary4" / "model.toml").reference
    assert ref.label == "Lin & Parker 1999" and len(ref.natural_frequencies_hz) == 21
    for n in (3, 4, 5):
        table = tomllib.loads((MODELS / f"planetary{n}" / "model.toml").read_text())["reference"]
        values = table["natural_frequencies_hz"]
        assert len(values) == 3 * (n + 3) and values[0] == 0.0 and values == sorted(values)
    assert load_model_file(MODELS / "spur" / "model.toml").reference is None


def test_a_reference_is_read_and_checked(tmp_path):
    spec = _load(tmp_path, 'label = "Mine"\nnote = "a note"\nnatural_frequencies_hz = [0.159]\n')
    assert (spec.reference.label, spec.reference.note, spec.reference.natural_frequencies_hz) == (
        "Mine",
        "a note",
        (0.159,),
    )


@pytest.mark.parametrize(
    "table, message",
    [
        ("natural_frequencies_hz = [1.0]\n", "label must be a non-empty string"),
        ('label = "  "\nnatural_frequencies_hz = [1.0]\n', "label must be a non-empty string"),
        (f'label = "{"x" * 41}"\nnatural_frequencies_hz = [1.0]\n', "label is refused"),
        ('label = "a */ b"\nnatural_frequencies_hz = [1.0]\n', "label is refused"),
        ('label = "L"\nnote = "one\\ntwo"\nnatural_frequencies_hz = [1.0]\n', "note is refused"),
        ('label = "L"\n', "natural_frequencies_hz must be a list of 1 to 1 finite numbers >= 0"),
        ('label = "L"\nnatural_frequencies_hz = [1.0, 2.0]\n', "a list of 1 to 1 finite numbers"),
        ('label = "L"\nnatural_frequencies_hz = [-1.0]\n', "-1.0 is refused"),
        ('label = "L"\nnatural_frequencies_hz = [true]\n', "True is refused"),
        ('label = "L"\nnatural_frequencies_hz = ["1"]\n', "'1' is refused"),
        ('label = "L"\nnatural_frequencies_hz = [nan]\n', "nan is refused"),
        ('label = "L"\nnatural_frequencies_hz = [1.0]\nsource = "x"\n', "[reference]"),
    ],
)
def test_a_bad_reference_is_refused_naming_the_key_and_the_rule(tmp_path, table, message):
    with pytest.raises(ModelFileError) as caught:
        _load(tmp_path, table)
    assert message in str(caught.value) and "\n" not in str(caught.value)


def test_frequencies_must_ascend_one_per_mode(tmp_path):
    """The idler train has three coordinates: up to three frequencies, ascending."""
    path = tmp_path / "m.toml"
    idler = (MODELS / "idler" / "model.toml").read_text()
    path.write_text(idler + '\n[reference]\nlabel = "L"\nnatural_frequencies_hz = [0.0, 6156.0, 10410.0]\n')
    assert load_model_file(path).reference.natural_frequencies_hz == (0.0, 6156.0, 10410.0)
    path.write_text(idler + '\n[reference]\nlabel = "L"\nnatural_frequencies_hz = [6156.0, 0.0]\n')
    with pytest.raises(ModelFileError, match=r"natural_frequencies_hz must be ascending \(mode by mode\)"):
        load_model_file(path)
