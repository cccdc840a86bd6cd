"""Calibration of what the paper does not give, against the speeds of its Sect. 3.3 phenomena.

The levers are the ones that decide whether and where the teeth separate: the case (whether the
mesh stiffness varies, eq 40), the contact ratio (it sets the stiffness harmonics), the number of
stiffness harmonics, Rayleigh alpha and beta apart (mode 1's damping comes almost all from them),
the mesh damping ratio, the load ratio rho and the backlash B. None of them moves the undamped
natural frequencies, so every candidate keeps Table 3 (checked, to 0.2 %).

The search has two stages, because a sweep is dear and the dynamic factor is not:
  1. every combination but B (DF does not depend on B) is screened by its dynamic-factor map over
     5000-7500 rpm: how close its first separation comes to the paper's jump (5631 rpm) and
     whether it reaches the back flank near the paper's double-sided impacts (6545-6585 rpm);
  2. the best screened combinations, each with every B, and the reference set are scored by up and
     down sweeps with located impacts: each phenomenon 1 at the paper's speed (within
     `SPEED_TOL`), 0.5 in kind at another speed in the range, 0 absent.
`modelgen calibrate` writes the whole search; `modelgen reproduce` reports it.
"""

from __future__ import annotations

import itertools
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from modelgen.analysis import jump_windows
from modelgen.analysis.bifurcations import (
    chaotic_speeds,
    first_impact,
    matched,
    motion_classes,
    period_doublings,
    up_down_classes,
    windows_at,
)
from modelgen.analysis.dynamic_factor import dynamic_factor_map
from modelgen.errors import ModelgenError, ParameterError
from modelgen.fileio import write_atomic
from modelgen.runtime import load_model
from modelgen.lanes import lane_key
from modelgen.sweeps import sweep, sweep_variants
from modelgen.execute import check_scheduler
from modelgen.value_rules import check_integer, check_workers, is_number

# Plausible ranges (gear-dynamics literature: mesh damping ratios of 1-10 %, backlash of tens of
# micrometres for a module of 2.5 mm, transmission-error excitation of 5-50 % of the load; a
# contact ratio in [1, 2) where eq 40 holds)
SCREEN_SPACE = {
    "case": (2, 3, "unmodified"),
    "contact_ratio": (1.3, 1.4, 1.506, 1.6, 1.7),
    "mesh_stiffness_harmonics": (5, 8),
    "alpha_scale": (0.25, 1.0),  # on the reference rayleigh_alpha
    "beta_scale": (0.25, 1.0),  # on the reference rayleigh_beta
    "mesh_damping_ratio": (0.01, 0.02),
    "load_ratio": (0.1, 0.2, 0.3),
}
BACKLASH = (20e-6, 50e-6, 100e-6)
REFERENCE = {
    "case": 2,
    "contact_ratio": 1.506,
    "mesh_stiffness_harmonics": 5,
    "alpha_scale": 1.0,
    "beta_scale": 1.0,
    "mesh_damping_ratio": 0.02,
    "load_ratio": 0.2,
    "half_backlash": 50e-6,
}
CALIBRATION_FILE = Path(__file__).resolve().with_name("calibration.json")  # the shipped search (reproduce)
SPEED_TOL = 0.02  # "at the paper's speed": within 2 %
RANGE = (5000.0, 7500.0)
PHENOMENA = (
    "light load periodic below 2500 rpm",
    "jump window 5631-5701 rpm (both ends within the tolerance)",
    "single-sided impact from 5631 rpm",
    "period doubling at 5762, 6545, 6947, 7068 rpm",
    "chaos near 6033, 6143 rpm",
)
PAPER_JUMP = (5631.0, 5701.0)  # the jump window of Fig 13, rpm
PAPER_DOUBLINGS = (5762.0, 6545.0, 6947.0, 7068.0)
PAPER_CHAOS = (6033.0, 6143.0)


@dataclass(frozen=True)
class Candidate:
    values: dict
    shown: tuple[float, ...]  # per PHENOMENA: 1 at the paper's speed, 0.5 in kind elsewhere, 0 absent
    screen: float  # the dynamic-factor screen's score (0..2)
    table3_deviation: float  # largest relative deviation of the natural frequencies from Table 3
    speeds: int = 0  # of the diagnostic up/down sweeps that scored it
    transient: int = 0

    @property
    def score(self) -> float:
        return float(sum(self.shown))


def _overrides(reference, choice: dict) -> dict:
    out = {
        "contact_ratio": choice["contact_ratio"],
        "mesh_stiffness_harmonics": choice["mesh_stiffness_harmonics"],
        "rayleigh_alpha": reference["rayleigh_alpha"] * choice["alpha_scale"],
        "rayleigh_beta": reference["rayleigh_beta"] * choice["beta_scale"],
        "mesh_damping_ratio": choice["mesh_damping_ratio"],
        "load_ratio": choice["load_ratio"],
    }
    if "half_backlash" in choice:
        out["half_backlash"] = choice["half_backlash"]
    return out


def _table3_deviation(model) -> float:
    expected = np.asarray(model.reference.natural_frequencies_hz, dtype=float)
    return float(np.max(np.abs(model.natural_frequencies() / expected - 1.0)))


def _closeness(speeds, target: float) -> float:
    """1 at the target, falling linearly to 0 at 10 % away."""
    return max((max(0.0, 1.0 - abs(s / target - 1.0) / 0.1) for s in speeds), default=0.0)


def screen(choice: dict, *, points: int = 51) -> float:
    """Dynamic-factor score (0..2): first separation near 5631 rpm, back-side level near 6545-6585."""
    reference = load_model().params
    model = load_model(case=choice["case"], overrides=_overrides(reference, choice))
    df = dynamic_factor_map(model, np.linspace(*RANGE, points), 600.0, sources=("all",))
    separation = df.reaching(1.0)
    backside = df.reaching(df.backside_level)
    return _closeness(separation[:1], 5631.0) + max(
        _closeness(backside, 6545.0), _closeness(backside, 6585.0)
    )


SWEEP_OPTIONS = ("speeds", "transient", "record", "lanes")  # what calibrate passes on to score_many


def _check_sweeps(
    speeds, transient, record, workers, lanes: bool = True, scheduler: str | None = None
) -> None:
    """Refuse the diagnostic sweeps' settings before any sweep (a motion class needs two points)."""
    check_integer("speeds", speeds, 2, "(speeds of each diagnostic sweep)")
    check_integer("transient", transient, 0, "(transient mesh periods)")
    check_integer("record", record, 2, "(recorded mesh periods: a motion class needs two)")
    check_workers(workers)
    check_scheduler(scheduler)
    if not isinstance(lanes, (bool, np.bool_)):
        raise ParameterError(f"lanes = {lanes!r} is refused: it must be True or False")


def _check_space(space, backlash) -> None:
    """Refuse a search space or backlash list that is not what the search reads, and every value a
    candidate model would refuse (each lever's values tried on the reference), before any screening."""
    if not isinstance(space, Mapping) or set(space) != set(SCREEN_SPACE):
        given = sorted(space) if isinstance(space, Mapping) else space
        raise ParameterError(
            f"space = {given!r} is refused: it must map each lever ({', '.join(SCREEN_SPACE)}) to its values"
        )
    levers = {**{name: space[name] for name in space}, "half_backlash": backlash}
    for name, values in levers.items():
        what = "backlash" if name == "half_backlash" else f"space[{name!r}]"
        if (
            isinstance(values, (str, bytes, Mapping))
            or not isinstance(values, (Sequence, np.ndarray))
            or not len(values)
        ):
            raise ParameterError(f"{what} = {values!r} is refused: it must be a non-empty sequence of values")
    reference = load_model().params
    for name, values in levers.items():
        what = "backlash" if name == "half_backlash" else f"space[{name!r}]"
        for value in values:
            if name != "case" and not (is_number(value) and math.isfinite(value)):
                raise ParameterError(f"{what} value {value!r} is refused: it must be a finite number")
            choice = dict(REFERENCE, **{name: value})
            try:
                load_model(case=choice["case"], overrides=_overrides(reference, choice))
            except ModelgenError as error:
                raise ParameterError(f"{what} value {value!r} is refused: {error}") from None


def _graded(found, paper) -> float:
    if matched(found, paper, SPEED_TOL):
        return 1.0
    return 0.5 if len(found) else 0.0


def score(
    choice: dict,
    *,
    speeds: int = 51,
    transient: int = 1000,
    record: int = 100,
    workers: int | None = None,
    screened: float = math.nan,
    scheduler: str | None = None,
) -> Candidate:
    """The phenomena a parameter choice shows at the paper's speeds, from diagnostic sweeps."""
    return score_many(
        [choice],
        speeds=speeds,
        transient=transient,
        record=record,
        workers=workers,
        screened=[screened],
        scheduler=scheduler,
    )[0]


def _lane_groups(models: list) -> list[list[int]]:
    """The models in groups that can be lanes of one call (equal `lane_key`: the same inputs and
    frequencies; they differ in backlash, damping), in order."""
    groups: dict = {}
    for k, m in enumerate(models):
        groups.setdefault(lane_key(m), []).append(k)
    return list(groups.values())


def score_many(
    choices: list[dict],
    *,
    speeds: int = 51,
    transient: int = 1000,
    record: int = 100,
    workers: int | None = None,
    screened=None,
    lanes: bool = True,
    scheduler: str | None = None,
) -> list[Candidate]:
    """`score` of each choice. Choices that differ only in values the lanes may vary (backlash,
    Rayleigh and mesh damping: the same inputs) run their up and down sweeps side by side, a lane per
    choice (`sweep_variants`), which gives each the numbers of its own sweep bit for bit;
    lanes=False sweeps them one by one. scheduler: a Dask scheduler's address ("tcp://host:port")
    to run every sweep's tasks on instead of local processes (the same scores)."""
    _check_sweeps(speeds, transient, record, workers, lanes, scheduler)
    reference = load_model().params
    screened = [math.nan] * len(choices) if screened is None else list(screened)
    overrides = [_overrides(reference, c) for c in choices]
    models = [load_model(case=c["case"], overrides=o) for c, o in zip(choices, overrides)]
    grid = np.linspace(*RANGE, speeds)
    options = dict(
        direction="both",
        transient_periods=transient,
        record_periods=record,
        workers=workers,
        scheduler=scheduler,
    )
    zooms: dict[int, object] = {}
    for group in _lane_groups(models) if lanes else [[k] for k in range(len(models))]:
        if lanes:
            found = sweep_variants([models[k] for k in group], grid, 600.0, locate_impacts=True, **options)
        else:
            found = [sweep(models[k], grid, 600.0, locate_impacts=True, **options) for k in group]
        zooms.update(zip(group, found))
    out = []
    for k, choice in enumerate(choices):
        light = load_model(case="unmodified", overrides=overrides[k])
        low = sweep(
            light,
            np.linspace(300, 2400, 5),
            10.0,
            transient_periods=transient,
            record_periods=record,
            workers=workers,
            scheduler=scheduler,
        )
        periodic_low = all(m.kind == "period-n" for m in motion_classes(low))
        shown = (1.0 if periodic_low else 0.0, *_phenomena(zooms[k]))
        out.append(
            Candidate(dict(choice), shown, screened[k], _table3_deviation(models[k]), speeds, transient)
        )
    return out


def _phenomena(zoom) -> tuple[float, float, float, float]:
    """Jump window, first single-sided impact, period doublings and chaos of an up/down sweep over
    RANGE, each graded against the paper."""
    rpm = zoom["speed"].values
    windows = jump_windows(zoom)
    if windows_at(windows, *PAPER_JUMP, SPEED_TOL):
        jump = 1.0
    else:
        jump = 0.5 if windows else 0.0
    first_single = first_impact(zoom, "single-sided impact", "up")
    impacts = _graded([] if first_single is None else [first_single], PAPER_JUMP[:1])
    doublings, chaos = [], []
    for motions in up_down_classes(zoom).values():
        doublings += [p.speed for p in period_doublings(rpm, motions)]
        chaos += chaotic_speeds(rpm, motions)
    at_paper = len(matched(doublings, PAPER_DOUBLINGS, SPEED_TOL))
    doubling = at_paper / len(PAPER_DOUBLINGS) if at_paper else (0.5 if doublings else 0.0)
    return jump, impacts, doubling, _graded(chaos, PAPER_CHAOS)


def combinations(space: dict) -> list[dict]:
    """Every combination; for a constant-stiffness case the stiffness levers are fixed (they do nothing)."""
    names = list(space)
    seen, out = set(), []
    for values in itertools.product(*(space[n] for n in names)):
        choice = dict(zip(names, values))
        if choice["case"] in (1, 2):
            choice["contact_ratio"], choice["mesh_stiffness_harmonics"] = (
                REFERENCE["contact_ratio"],
                REFERENCE["mesh_stiffness_harmonics"],
            )
        key = tuple(sorted(choice.items(), key=lambda kv: kv[0]))
        if key not in seen:
            seen.add(key)
            out.append(choice)
    return out


def is_baseline(values: dict) -> bool:
    """The reference values, on any case."""
    return all(values.get(k) == v for k, v in REFERENCE.items() if k != "case")


def calibrate(
    space: dict | None = None,
    backlash: tuple[float, ...] = BACKLASH,
    *,
    top: int = 4,
    confirm: int = 3,
    confirm_speeds: int = 251,
    confirm_transient: int = 2000,
    workers: int | None = None,
    log: Callable[[str], None] = lambda _: None,
    scheduler: str | None = None,
    **options,
) -> list[Candidate]:
    """Screen every combination; sweep the `top` screened ones with every backlash, and the
    reference values on every case of the space (the baselines); then score again the best
    `confirm` candidates and every baseline on the paper's grid (`confirm_speeds` speeds, 10 rpm by
    default, `confirm_transient` periods), since a coarse grid can merge or miss windows. Confirmed
    candidates first, best first (ties: the smallest change from the reference)."""
    space = SCREEN_SPACE if space is None else space
    # every argument is checked before the screening (minutes) starts
    check_integer("top", top, 1, "(screened combinations swept)")
    check_integer("confirm", confirm, 0, "(candidates confirmed on the fine grid)")
    check_integer("confirm_speeds", confirm_speeds, 2)
    check_integer("confirm_transient", confirm_transient, 0)
    if not callable(log):
        raise ParameterError(f"log = {log!r} is refused: it must be a function of a message")
    unknown = sorted(set(options) - set(SWEEP_OPTIONS))
    if unknown:
        raise ParameterError(
            f"calibrate does not know {', '.join(unknown)}: its sweep options are {', '.join(SWEEP_OPTIONS)}"
        )
    _check_sweeps(
        options.get("speeds", 51),
        options.get("transient", 1000),
        options.get("record", 100),
        workers,
        options.get("lanes", True),
        scheduler,
    )
    _check_space(space, backlash)
    combos = combinations(space)
    log(f"screening {len(combos)} combinations by their dynamic-factor maps")
    screened = sorted(((screen(c), c) for c in combos), key=lambda sc: -sc[0])
    chosen = [(s, dict(c, half_backlash=b)) for s, c in screened[:top] for b in backlash]
    for case in space["case"]:
        baseline = dict(REFERENCE, case=case)
        if not any(c == baseline for _, c in chosen):
            ref_screen = next((s for s, c in screened if all(c.get(k) == baseline[k] for k in c)), math.nan)
            chosen.append((ref_screen, baseline))
    log(f"scoring {len(chosen)} candidates by up and down sweeps")
    candidates = score_many(
        [c for _, c in chosen],
        workers=workers,
        screened=[s for s, _ in chosen],
        scheduler=scheduler,
        **options,
    )
    for c in candidates:
        log(f"  {c.score:.2f}: {c.values}")

    def distance(c: Candidate) -> float:
        return sum(1 for k, v in REFERENCE.items() if c.values.get(k) != v)

    def order(found: list[Candidate]) -> list[Candidate]:
        return sorted(found, key=lambda c: (-c.score, distance(c)))

    candidates = order(candidates)
    again = [c for c in candidates if not is_baseline(c.values)][:confirm]
    again += [c for c in candidates if is_baseline(c.values)] if confirm else []
    if again:
        log(
            f"confirming {len(again)} candidates on {confirm_speeds} speeds, {confirm_transient} transient periods"
        )
    confirmed = score_many(
        [c.values for c in again],
        workers=workers,
        scheduler=scheduler,
        screened=[c.screen for c in again],
        speeds=confirm_speeds,
        transient=confirm_transient,
        **{k: v for k, v in options.items() if k == "record"},
    )
    for c, first in zip(confirmed, again):
        log(f"  {c.score:.2f} (coarse {first.score:.2f}): {c.values}")
    return order(confirmed) + [c for c in candidates if c not in again]


def write_outcome(
    candidates: list[Candidate], path, space: dict | None = None, screened: int | None = None
) -> object:
    """The whole search as JSON (what `modelgen reproduce` reports)."""
    space = SCREEN_SPACE if space is None else space
    data = {
        "phenomena": list(PHENOMENA),
        "space": {k: list(v) for k, v in space.items()},
        "backlash": list(BACKLASH),
        "screened": screened,
        "reference": REFERENCE,
        "speed_tolerance": SPEED_TOL,
        "candidates": [dict(asdict(c), score=c.score) for c in candidates],
    }
    write_atomic(path, json.dumps(data, indent=1) + "\n")
    return path
