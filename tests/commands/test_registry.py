"""The commands are entry points (group modelgen.commands): modelgen's own in its order, a plugin's
after them, and a plugin command that does not load, is no Command, names itself otherwise, breaks
in add_arguments or takes a name already taken is refused in one line while the others still run."""

from __future__ import annotations

import sys

import pytest

from modelgen.cli import main, parser
from modelgen.commands.registry import CommandWarning, registered

OWN = ["regenerate", "modes", "campbell", "sweep", "simulate", "tca", "continue", "chart", "basins", "regimes",
       "reproduce", "calibrate"]  # fmt: skip

PLUGIN = """
from modelgen.commands import Command


def _add(p):
    p.add_argument("--word", default="hello", help="what to say")


def _run(args):
    print(f"said {args.word}")
    return 0


def _bad_add(p):
    p.add_argument("--x")
    p.add_argument("--x")  # argparse refuses the second


SAY = Command("say", "say a word", _add, _run)
MISNAMED = Command("other", "names itself otherwise", _add, _run)
SWEEP = Command("sweep", "a second sweep", _add, _run)
BAD_ADD = Command("badadd", "breaks while adding its options", _bad_add, _run)
NOT_A_COMMAND = object()
"""

ENTRY_POINTS = """[modelgen.commands]
say = say_commands:SAY
misnamed = say_commands:MISNAMED
sweep = say_commands:SWEEP
badadd = say_commands:BAD_ADD
notacommand = say_commands:NOT_A_COMMAND
broken = no_such_module_anywhere:COMMAND
"""


@pytest.fixture
def plugin(tmp_path):
    """A package with commands, installed as a user's would be (a dist-info on sys.path)."""
    site = tmp_path / "site"
    info = site / "say_commands-0.1.dist-info"
    info.mkdir(parents=True)
    (site / "say_commands.py").write_text(PLUGIN)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: say-commands\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(ENTRY_POINTS)
    sys.path.insert(0, str(site))
    try:
        yield
    finally:
        sys.path.remove(str(site))
        sys.modules.pop("say_commands", None)


def test_modelgen_offers_its_own_commands_in_their_order():
    assert [c.name for c in registered()] == OWN
    (sub,) = [a for a in parser()._actions if a.dest == "command"]
    assert list(sub.choices) == OWN


def test_a_plugin_command_runs_and_the_misbehaving_ones_are_refused_in_one_line_each(plugin, capsys):
    with pytest.warns(CommandWarning) as caught:
        names = [c.name for c in registered()]
    assert names == [*OWN, "say"]  # modelgen's own first; the good plugin command after them
    refused = sorted(str(w.message) for w in caught)
    assert len(refused) == 5 and all("\n" not in text for text in refused)
    said = {text.split("'")[1]: text for text in refused}
    assert "failed to load (ModuleNotFoundError" in said["broken"]
    assert "not a modelgen.commands.Command" in said["notacommand"]
    assert "names itself 'other'" in said["misnamed"]
    assert "the name is taken" in said["sweep"]
    assert "add_arguments failed (ArgumentError" in said["badadd"]
    assert main(["say", "--word", "hi"]) == 0
    printed = capsys.readouterr()
    assert printed.out == "said hi\n"
    assert len(printed.err.splitlines()) == 5  # each refusal one line, through the command line's warnings
    assert all(line.startswith("modelgen: warning: command '") for line in printed.err.splitlines())


def test_without_any_registered_command_the_command_line_says_how_to_mend_it(monkeypatch, capsys):
    import modelgen.cli as cli

    monkeypatch.setattr(cli, "registered", lambda: ())
    assert main(["modes"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("modelgen: error: no command is registered") and "reinstall" in err
