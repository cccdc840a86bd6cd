"""The options several commands share, stated once: which model (--model, --case, --params), its
speed and load (--speed/--rpm, --load/--torque, remembering which the user typed), the periods of a
run (--transient, --record), --locate-impacts and --workers."""

from __future__ import annotations

import argparse

from modelgen.resources import DEFAULT_MODEL, generated_dir


def model_help() -> str:
    """--model's help, naming the shipped models as generated/ holds them (the CLI names none)."""
    shipped = sorted(p.parent.name for p in generated_dir().glob("*/model.json"))
    return (
        f"a shipped model ({', '.join(shipped)}) or the folder of a generated model "
        "(what `modelgen regenerate --model FILE --out DIR` writes as DIR/NAME)"
    )


CASE_HELP = "the parameter set's case (the face gear's: 1 (default), 2, 3 or unmodified)"


def _case(text: str) -> object:
    return int(text) if text.isdigit() else text


class Said(argparse.Action):
    """Stores the value and the option string the user typed (--speed or --rpm), so that an error
    names the option as it was given."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        setattr(namespace, f"said_{self.dest}", option_string)


def model_options(p: argparse.ArgumentParser, case_help: str = CASE_HELP) -> None:
    """--model, --case, --params: which generated model, its case and its parameter file."""
    p.add_argument("--model", default=DEFAULT_MODEL, help=model_help())
    p.add_argument("--case", type=_case, help=case_help)
    p.add_argument("--params", help="parameter TOML file (default: the reference set)")


def speed_option(p: argparse.ArgumentParser, help: str, *, metavar: str = "SPEED", **kwargs) -> None:
    """--speed (alias --rpm) into `args.speed`, with the option string typed in `args.said_speed`."""
    p.add_argument("--speed", "--rpm", dest="speed", action=Said, metavar=metavar, help=help, **kwargs)


def load_option(p: argparse.ArgumentParser, help: str, *, metavar: str = "LOAD", **kwargs) -> None:
    """--load (alias --torque) into `args.load`, with the option string typed in `args.said_load`."""
    p.add_argument("--load", "--torque", dest="load", action=Said, metavar=metavar, help=help, **kwargs)


def locate_option(p: argparse.ArgumentParser) -> None:
    """--locate-impacts: the rk4 runs split each step at the crossings of +-B."""
    p.add_argument(
        "--locate-impacts",
        action="store_true",
        help="rk4: split each step where delta crosses +-B at "
        "the crossing (accurate through impacts; about 1.1-1.3x the cost)",
    )


def period_options(p: argparse.ArgumentParser) -> None:
    """--transient, --record: the mesh periods each run throws away, then records."""
    p.add_argument("--transient", type=int, default=300, help="transient mesh periods")
    p.add_argument("--record", type=int, default=100, help="recorded mesh periods")


def _scheduler(text: str) -> str:
    """--scheduler's value: an address of a Dask scheduler, refused at the command line otherwise."""
    from modelgen.errors import ClusterError  # noqa: PLC0415 (the parser stays light)
    from modelgen.execute import scheduler_address  # noqa: PLC0415

    try:
        scheduler_address(text)
    except ClusterError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def workers_option(p: argparse.ArgumentParser, what: str = "") -> None:
    """--workers and --scheduler: where the runs run, local processes or a Dask cluster."""
    p.add_argument("--workers", type=int, help=f"local processes{what} (default: all cores)")
    p.add_argument(
        "--scheduler",
        type=_scheduler,
        metavar="ADDRESS",
        help=f"a Dask scheduler (tcp://host:port) to run{what or ' the runs'} on instead of local processes",
    )


def run_options(p: argparse.ArgumentParser) -> None:
    """What a run of sweep and simulate takes: the model, its load, periods, method, --locate-impacts."""
    model_options(p)
    load_option(
        p,
        "the run's load, the model's drive.load (the face gear's pinion torque T_1 in N m, the spur's F_m; "
        "default: its model file's default, where it declares one)",
        type=float,
    )
    period_options(p)
    p.add_argument("--method", default="rk4", help="rk4 (generated C, default) or cvodes (CasADi, adaptive)")
    locate_option(p)
