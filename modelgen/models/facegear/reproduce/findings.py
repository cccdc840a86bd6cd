"""What one reproduction gathers, shared by its runs, its claims and its report: the speed grids and
period counts (`Grids`), what the zoom sweeps of one case show (`ZoomFindings`) and the full sweeps
(`FullSweeps`), with the speeds and load of the paper's Sect. 3.3 they are run at.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from modelgen.analysis.dynamic_factor import DynamicFactorMap
from modelgen.analysis.resonance import Crossing
from modelgen.orbits.continuation import Branch

ZOOM_RPM = (5000.0, 7500.0)  # the paper's 5500-7500 rpm, widened so that a shifted phenomenon is seen
PAPER_ZOOM = (5500.0, 7500.0)
ZOOM_CASES = (2, "unmodified")  # Sect. 3.3's text names case 2; Fig 15's caption, Fig 7 (unmodified)
LOAD = 600.0  # N m: the heavy load of Sect. 3.3 (Figs 7, 13-15)


@dataclass(frozen=True)
class Grids:
    """Speed grids and period counts of one reproduction."""

    full_rpm: np.ndarray  # the maps 100 .. 10000 rpm (Figs 6-12)
    zoom_rpm: np.ndarray  # 5000 .. 7500 rpm up and down (Figs 13, 15)
    df_rpm: np.ndarray  # the dynamic-factor maps
    transient: int  # long: above 6000 rpm the support modes need ~1000 mesh periods to die out
    record: int
    samples_per_period: int
    starts: int  # random initial states of the coexisting-solution search (besides the sweeps' states)
    search_transient: int  # transient mesh periods of each search run
    lyapunov_checks: int  # chaotic speeds per sweep direction whose Lyapunov exponent is computed
    continuation: tuple  # cases whose period-1 branch is continued through the zoom range

    @staticmethod
    def quick() -> "Grids":
        return Grids(
            np.linspace(100, 10000, 100),
            np.linspace(*ZOOM_RPM, 41),
            np.linspace(1000, 10000, 46),
            800,
            32,
            16,
            4,
            800,
            2,
            (2,),
        )

    @staticmethod
    def paper() -> "Grids":
        return Grids(
            np.linspace(100, 10000, 991),
            np.linspace(*ZOOM_RPM, 501),
            np.linspace(100, 10000, 496),
            2000,
            100,
            32,
            32,
            4000,
            6,
            (2, "unmodified"),
        )


@dataclass(frozen=True)
class ZoomFindings:
    """What the up and down sweeps 5000-7500 rpm and the tools on top of them show for one case."""

    case: object
    model: object  # the drive of this case
    modes: tuple  # its modes (frequencies, mesh participation, damping)
    zoom: xr.Dataset
    dynamic_factor: DynamicFactorMap
    crossings: tuple[Crossing, ...]
    windows: list
    impacts: xr.DataArray
    classes: dict  # direction -> [Motion]
    doublings: list  # (rpm, direction, "P1 -> P2")
    chaos: list  # (rpm, direction, Lyapunov exponent per mesh period): non-periodic speeds it confirms
    searches: dict  # rpm -> [Attractor]
    branch: Branch | str | None


@dataclass(frozen=True)
class FullSweeps:
    """The sweeps 100-10000 rpm from rest and what the Sect. 3.1 claims read off them."""

    grids: Grids
    light: xr.Dataset  # unmodified, 10 N m
    heavy: xr.Dataset  # unmodified, 600 N m
    cases: dict  # case -> its sweep at 600 N m
    light_harmonics: np.ndarray  # (rpm, 8) mesh harmonics of delta, 10 N m
    per_speed: float  # mesh frequency per rpm
    model: object  # the unmodified drive the sweeps ran
    light_classes: list  # motion class per speed, 10 N m
    heavy_classes: list  # motion class per speed, 600 N m

    @property
    def rpm(self) -> np.ndarray:
        return self.light["speed"].values
