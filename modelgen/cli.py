"""The `modelgen` command: a thin layer that turns arguments into calls and errors into one line."""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import re
import sys
import time
import warnings
from collections.abc import Callable

from modelgen.commands.common import busy, grid_from_text, speeds_from_text, with_bar  # noqa: F401 (modelgen.cli.NAME)
from modelgen.commands.maps import _basins, _chart, _regimes
from modelgen.commands.paper import _calibrate, _reproduce
from modelgen.commands.resonance import _campbell, _modes, _tca
from modelgen.commands.runs import _continue, _regenerate, _simulate, _sweep
from modelgen.errors import Interrupted, ModelgenError
from modelgen.fileio import check_input_file, check_output_file, check_output_folder
from modelgen.resources import DEFAULT_MODEL, generated_dir

MODEL_HELP = (
    "a shipped model (facegear, facegear8, spur) or the folder of a generated model "
    "(what `modelgen regenerate --model FILE --out DIR` writes as DIR/NAME)"
)


def version_text() -> str:
    """'modelgen 0.1.0; generated/ written with sympy 1.14.0 (facegear, spur)': the package's version and
    sympy's that wrote the shipped generated models (their model.json), without importing sympy."""
    from importlib import metadata

    from modelgen.version import __version__

    written: dict[str, list[str]] = {}
    for info in sorted(generated_dir().glob("*/model.json")):
        try:
            found = str(json.loads(info.read_text()).get("sympy_version") or "an unrecorded version")
        except (OSError, ValueError):
            found = "an unreadable model.json"
        written.setdefault(found, []).append(info.parent.name)
    if not written:
        return f"modelgen {__version__}; no generated model in {generated_dir()}"
    parts = [f"sympy {found} ({', '.join(names)})" for found, names in written.items()]
    text = f"modelgen {__version__}; generated/ written with {' and '.join(parts)}"
    try:
        installed = metadata.version("sympy")
    except metadata.PackageNotFoundError:
        installed = None
    if installed is not None and set(written) != {installed}:
        text += f"; sympy {installed} is installed"
    return text


class _Version(argparse.Action):
    """--version: `version_text()`, then exit 0."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest, nargs=0, default=default, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        print(version_text())
        parser.exit()


BAR_DELAY = 2.0  # seconds before a progress bar shows: a quick step shows none


def _busy(desc: str) -> contextlib.AbstractContextManager:
    """A progress bar on stderr for a step that reports no progress of its own (`busy`), shown after
    BAR_DELAY s."""
    return busy(BAR_DELAY, desc)


def _with_bar(desc: str, function: Callable) -> Callable:
    """`function`, run under `_busy(desc)` (a call that reports no progress of its own)."""
    return with_bar(BAR_DELAY, desc, function)


def _case(text: str) -> object:
    return int(text) if text.isdigit() else text


class _Said(argparse.Action):
    """Stores the value and the option string the user typed (--speed or --rpm), so that an error
    names the option as it was given."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        setattr(namespace, f"said_{self.dest}", option_string)


CASE_HELP = "the parameter set's case (the face gear's: 1 (default), 2, 3 or unmodified)"


def _model_options(p: argparse.ArgumentParser, case_help: str = CASE_HELP) -> None:
    """--model, --case, --params: which generated model, its case and its parameter file."""
    p.add_argument("--model", default=DEFAULT_MODEL, help=MODEL_HELP)
    p.add_argument("--case", type=_case, help=case_help)
    p.add_argument("--params", help="parameter TOML file (default: the reference set)")


def _locate_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--locate-impacts",
        action="store_true",
        help="rk4: split each step where delta crosses +-B at "
        "the crossing (accurate through impacts; about 1.1-1.3x the cost)",
    )


def _period_options(p: argparse.ArgumentParser) -> None:
    """--transient, --record: the mesh periods each run throws away, then records."""
    p.add_argument("--transient", type=int, default=300, help="transient mesh periods")
    p.add_argument("--record", type=int, default=100, help="recorded mesh periods")


def _workers_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--workers", type=int, help="local processes (default: all cores)")


class _DefaultsInHelp(argparse.HelpFormatter):
    """Every option's default at the end of its help (argparse's own, without None and False)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default in (None, False, argparse.SUPPRESS) or not action.option_strings:
            return text
        return f"{text} (default: %(default)s)"


_STATED_DEFAULT = re.compile(r"\s*\(default:? [^()]*(\([^()]*\)[^()]*)*\)")


def _defaults_in_help(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """One way of stating defaults: the help texts' own "(default ...)" give way to the formatter's."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                _defaults_in_help(sub)
        elif action.help and action.default not in (None, False, argparse.SUPPRESS):
            action.help = _STATED_DEFAULT.sub("", action.help)
    parser.formatter_class = _DefaultsInHelp
    return parser


def parser() -> argparse.ArgumentParser:
    return _defaults_in_help(_parser())


class _OneLineParser(argparse.ArgumentParser):
    """argparse, whose refusals are one line like every other error (`--help` shows the usage)."""

    def error(self, message: str):
        self.exit(2, f"modelgen: error: {self.prog}: {message} (see --help)\n")


def _parser() -> argparse.ArgumentParser:
    top = _OneLineParser(prog="modelgen", description=__doc__)
    top.add_argument(
        "--version",
        action=_Version,
        help="print the package's version and the sympy version that wrote generated/, and exit",
    )
    top.add_argument(
        "-v", "--verbose", action="store_true", help="log what each stage does and how long it takes"
    )
    top.set_defaults(bar_delay=BAR_DELAY)  # the commands' progress bars show after it (read when parsed)
    sub = top.add_subparsers(dest="command", required=True)
    regen = sub.add_parser(
        "regenerate", help="rewrite generated/ (derivation docs, C, CasADi) deterministically"
    )
    regen.add_argument("--check", action="store_true", help="write nothing; exit 1 naming the stale files")
    regen.add_argument(
        "--out", help="output folder (default: generated/ of this checkout or of the installed package)"
    )
    regen.add_argument(
        "--model",
        action="append",
        help="a model file (TOML) to generate instead of the shipped models; repeatable",
    )
    regen.set_defaults(run=_regenerate, paths={"model": "file", "out": "folder"})
    modes = sub.add_parser(
        "modes",
        help="natural frequencies, mesh strain and damping of each mode (beside a reference table where the "
        "parameter set has one: the face gear's Table 3)",
    )
    _model_options(modes)
    modes.add_argument("--json", action="store_true", help="print JSON")
    modes.set_defaults(run=_modes, paths={"params": "file"})

    camp = sub.add_parser(
        "campbell", help="Campbell diagram (modes, mesh orders, parametric resonances) and dynamic factor"
    )
    _model_options(camp)
    camp.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        help="speed range low:high (default: the parameter file's operating range, 100:10000 rpm for the "
        "face gear; else up to 1.5x "
        "the speed where the mesh frequency meets the highest mode)",
    )
    camp.add_argument(
        "--load",
        "--torque",
        dest="torque",
        action=_Said,
        metavar="LOAD",
        type=float,
        help="load of the dynamic-factor map (default: the parameter file's heaviest, 600 N m for the face gear; "
        "else the load's declared default)",
    )
    camp.add_argument(
        "--points", type=int, default=400, help="speeds of the dynamic-factor map (default 400)"
    )
    camp.add_argument("--out", default="results/campbell", help="output folder (default results/campbell)")
    camp.set_defaults(run=_campbell, paths={"params": "file", "out": "folder"})

    def common(p: argparse.ArgumentParser) -> None:
        _model_options(p)
        p.add_argument(
            "--load",
            "--torque",
            dest="torque",
            action=_Said,
            metavar="LOAD",
            type=float,
            required=True,
            help="the run's load, the model's drive.load (the face gear's pinion "
            "torque T_1 in N m, the spur's F_m)",
        )
        _period_options(p)
        p.add_argument(
            "--method", default="rk4", help="rk4 (generated C, default) or cvodes (CasADi, adaptive)"
        )
        _locate_option(p)

    sw = sub.add_parser("sweep", help="speed sweep: Poincare sections and per-speed figures to NetCDF")
    common(sw)
    sw.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        required=True,
        help="speeds, start:stop:count (e.g. 100:10000:991) or a,b,c, of the "
        "model's drive.speed (the face gear's pinion rpm, the spur's Omega)",
    )
    sw.add_argument("--direction", default="independent", help="independent, up, down or both")
    sw.add_argument("--out", required=True, help="NetCDF file; an interrupted sweep resumes from it")
    _workers_option(sw)
    sw.add_argument("--scheduler", help="address of a Dask scheduler (tcp://host:port) to run on")
    sw.add_argument("--plot", help="write the bifurcation map to this PNG")
    sw.add_argument(
        "--no-lanes",
        action="store_true",
        help="run independent speeds one by one with the scalar "
        "kernel (default: W neighbouring speeds per call of the lane kernel, W = 8 on AVX-512)",
    )
    sw.set_defaults(run=_sweep, paths={"params": "file", "out": "output", "plot": "output"})

    sim = sub.add_parser("simulate", help="one speed: time series, phase portrait, spectrum")
    common(sim)
    sim.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        type=float,
        required=True,
        help="the model's drive.speed (the face gear's pinion rpm, the spur's Omega)",
    )
    sim.add_argument("--out", default="results", help="output folder (default: results)")
    sim.add_argument(
        "--csv",
        action="store_true",
        help="also write every sample of the recorded periods as CSV (tens of MB at the default 100 periods)",
    )
    sim.set_defaults(run=_simulate, paths={"params": "file", "out": "folder"})

    tca = sub.add_parser(
        "tca", help="tooth contact analysis: contact path, arm of meshing force, eq 36 series"
    )
    tca.add_argument(
        "--modified", action="store_true", help="the modified drive (shaper N_s, profile modification)"
    )
    tca.add_argument(
        "--calibrate", action="store_true", help="first calibrate the modification to the paper's arm range"
    )
    tca.add_argument("--params", help="parameter TOML file (default: the reference set)")
    tca.add_argument("--out", default="results/tca", help="folder for the Fig 3a/3b analogs")
    tca.set_defaults(run=_tca, paths={"params": "file", "out": "folder"})

    con = sub.add_parser(
        "continue", help="periodic orbits continued in speed: branches, folds, period doublings"
    )
    _model_options(con)
    con.add_argument(
        "--load",
        "--torque",
        dest="torque",
        action=_Said,
        metavar="LOAD",
        type=float,
        required=True,
        help="the run's load, the model's drive.load (the face gear's pinion torque T_1 in N m)",
    )
    con.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        required=True,
        help="speed range low:high (e.g. 5500:7500)",
    )
    con.add_argument(
        "--points", type=int, default=101, help="speeds of the up and down sweeps drawn under the branches"
    )
    con.add_argument(
        "--transient", type=int, default=300, help="transient mesh periods of the sweeps (default 300)"
    )
    con.add_argument(
        "--record", type=int, default=32, help="recorded mesh periods of the sweeps (default 32)"
    )
    con.add_argument(
        "--speed-tol",
        type=float,
        help="tolerance of the located bifurcation speeds (default 1e-4 of the range)",
    )
    con.add_argument("--workers", type=int, help="local processes for the sweeps (default: all cores)")
    con.add_argument("--out", default="results/continue", help="output folder (default results/continue)")
    con.set_defaults(run=_continue, paths={"params": "file", "out": "folder"})

    chart = sub.add_parser(
        "chart", help="parametric-instability chart of the linear time-varying model (Floquet)"
    )
    _model_options(
        chart,
        case_help="the parameter set's case (default: the first whose mesh stiffness varies, the face "
        "gear's 3; its 1 and 2 hold it constant)",
    )
    chart.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        required=True,
        help="speeds, start:stop:count or a,b,c",
    )
    chart.add_argument(
        "--variation",
        default="0:3:31",
        help="factors on the mesh stiffness's variation, start:stop:count (default 0:3:31)",
    )
    chart.add_argument(
        "--input",
        help="the mesh-stiffness input whose variation is scaled (default: the model's mesh stiffness, "
        "the face gear's k_m)",
    )
    chart.add_argument("--out", default="results/chart", help="output folder (default results/chart)")
    chart.set_defaults(run=_chart, paths={"params": "file", "out": "folder"})

    bas = sub.add_parser(
        "basins", help="basins of attraction at one speed over a grid of initial states (lanes)"
    )
    _model_options(bas)
    bas.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        type=float,
        required=True,
        help="the model's drive.speed (the face gear's pinion rpm)",
    )
    bas.add_argument(
        "--load",
        "--torque",
        dest="torque",
        action=_Said,
        metavar="LOAD",
        type=float,
        required=True,
        help="the run's load, the model's drive.load (the face gear's T_1 in N m)",
    )
    bas.add_argument(
        "--grid",
        required=True,
        help="name:low:high:count for one or two states, comma-separated "
        "(states as in the sweep Dataset; the others start at 0), e.g. "
        "delta:-2e-4:4e-4:200,delta_dot:-0.2:0.2:200",
    )
    _period_options(bas)
    _workers_option(bas)
    bas.add_argument("--out", default="results/basins", help="output folder (default results/basins)")
    bas.set_defaults(run=_basins, paths={"params": "file", "out": "folder"})

    reg = sub.add_parser(
        "regimes", help="speed x load chart of the motion type and the impacts (a chain per load, lanes)"
    )
    _model_options(reg)
    reg.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEEDS",
        required=True,
        help="speeds, start:stop:count or a,b,c (the model's drive.speed)",
    )
    reg.add_argument(
        "--load",
        "--torque",
        dest="torque",
        action=_Said,
        metavar="LOADS",
        required=True,
        help="loads, start:stop:count or a,b,c (the model's drive.load)",
    )
    reg.add_argument("--direction", default="up", choices=("up", "down"), help="order of each load's chain")
    _period_options(reg)
    _locate_option(reg)
    _workers_option(reg)
    reg.add_argument("--out", default="results/regimes", help="output folder (default results/regimes)")
    reg.set_defaults(run=_regimes, paths={"params": "file", "out": "folder"})

    rep = sub.add_parser("reproduce", help="the paper's Figs 6-15 from this model, and report.md")
    rep.add_argument("--quick", action="store_true", help="coarser speed grids and fewer periods (minutes)")
    rep.add_argument("--out", default="results/reproduce", help="output folder (default results/reproduce)")
    _workers_option(rep)
    rep.set_defaults(run=_reproduce, paths={"out": "folder"})

    cal = sub.add_parser(
        "calibrate",
        help="search of case, contact ratio, stiffness harmonics, damping, load ratio and "
        "backlash against the speeds of Sect. 3.3 (dynamic-factor screen, then sweeps)",
    )
    cal.add_argument("--out", default="results/calibration.json", help="where the search is written (JSON)")
    cal.add_argument(
        "--transient",
        type=int,
        default=1000,
        help="transient mesh periods of each diagnostic run (default 1000)",
    )
    cal.add_argument(
        "--top", type=int, default=4, help="screened combinations swept, each with every backlash (default 4)"
    )
    cal.add_argument(
        "--confirm",
        type=int,
        default=3,
        help="best candidates swept again on the 10 rpm grid, with the reference values (default 3; 0: none)",
    )
    _workers_option(cal)
    cal.set_defaults(run=_calibrate, paths={"out": "output"})
    return top


def _check_paths(args: argparse.Namespace) -> None:
    """Refuse an unusable path before any work: inputs readable files, outputs writable (see `paths=`)."""
    for option, kind in args.paths.items():
        value = getattr(args, option)
        if value is None or (
            kind != "file" and getattr(args, "check", False)
        ):  # regenerate --check writes nothing
            continue
        for item in value if isinstance(value, list) else [value]:
            {"file": check_input_file, "folder": check_output_folder, "output": check_output_file}[kind](
                item, f"--{option}"
            )


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as one line (what and why), not the source line that raised it."""
    text = str(message).splitlines()[0] if str(message) else category.__name__
    print(text if text.startswith("modelgen:") else f"modelgen: warning: {text}", file=sys.stderr)


INTERRUPTED = 130  # the shell's code for a process ended by SIGINT (128 + 2)


def main(argv: list[str] | None = None) -> int:
    """Run one command; a ModelgenError is one line and exit code 2, Ctrl-C one line and 130."""
    args = parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(message)s")
    shown = warnings.showwarning
    warnings.showwarning = _show_warning
    started = time.perf_counter()
    try:
        _check_paths(args)
        code = args.run(args)
        logging.getLogger("modelgen").info("%s took %.2f s", args.command, time.perf_counter() - started)
        return code
    except ModelgenError as exc:
        print(f"modelgen: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        said = (
            f"modelgen: {exc}"
            if isinstance(exc, Interrupted) and args.command == "sweep"
            else (f"modelgen: {args.command} interrupted: its outputs may be incomplete; run it again")
        )
        print(said, file=sys.stderr)
        return INTERRUPTED
    finally:
        warnings.showwarning = shown


def regenerate_main(argv: list[str] | None = None) -> int:
    """`regenerate-model`: the same as `modelgen regenerate`."""
    return main(["regenerate", *(sys.argv[1:] if argv is None else argv)])


if __name__ == "__main__":
    sys.exit(main())
