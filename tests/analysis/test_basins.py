"""Basins of attraction: on the spur pair inside its jump window (two coexisting period-1
attractors) every grid point's label is the attractor its own scalar run reaches; the attractors
are those `coexisting_attractors` finds; the command writes the map and refuses a bad grid."""

import numpy as np
import pytest
import xarray as xr

import modelgen
from modelgen.analysis import coexisting_attractors
from modelgen.cli import grid_from_text, main
from modelgen.errors import ParameterError

GRID = {"delta": (-2.0, 3.0, 7), "delta_dot": (-1.5, 1.5, 5)}
RUN = dict(transient_periods=300, record_periods=16)


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur")


@pytest.fixture(scope="module")
def basins(spur):
    return modelgen.basins(spur, 0.85, 0.1, grid=GRID, workers=2, **RUN)


def test_every_label_is_the_attractor_its_own_run_reaches(spur, basins):
    assert basins["basin"].dims == ("delta", "delta_dot") and basins["basin"].shape == (7, 5)
    assert basins.sizes["attractor"] == 2 and list(basins["kind"].values) == ["period-1", "period-1"]
    assert float(basins["share"].sum()) == pytest.approx(1.0) and (basins["basin"].values >= 0).all()
    points = basins["points"].values[:, 0]  # period 1: one point each
    assert np.linalg.norm(points[0] - points[1]) > 0.1  # two distinct attractors
    for i in range(7):
        for j in range(5):
            x0 = basins["initial_state"].values[i, j]
            alone = modelgen.run(spur, 0.85, 0.1, initial_state=x0, **RUN)
            nearest = int(np.argmin(np.linalg.norm(points - alone.poincare[-1], axis=1)))
            assert nearest == int(basins["basin"].values[i, j]), (x0, nearest)


def test_the_attractors_are_those_coexisting_attractors_finds(spur, basins):
    starts = basins["initial_state"].values.reshape(-1, 2)
    found = coexisting_attractors(spur, 0.85, 0.1, list(starts), workers=1, **RUN)
    assert sorted(round(a.share, 6) for a in found) == sorted(
        round(float(s), 6) for s in basins["share"].values
    )
    for a in found:
        gap = np.min(np.linalg.norm(basins["points"].values[:, 0] - a.poincare[-1], axis=1))
        assert gap < 1e-6


def test_the_command_writes_the_map_and_refuses_a_bad_grid(tmp_path, capsys):
    assert (
        main(
            [
                "basins",
                "--model",
                "spur",
                "--speed",
                "0.85",
                "--load",
                "0.1",
                "--grid",
                "delta:-2:3:6,delta_dot:-1.5:1.5:4",
                "--record",
                "16",
                "--workers",
                "1",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "2 attractor(s) from 24 initial states" in out and "Omega = 0.85, F_m = 0.1:" in out
    assert (tmp_path / "basins.png").stat().st_size > 10_000
    assert xr.load_dataset(tmp_path / "basins.nc")["basin"].shape == (6, 4)
    assert grid_from_text("delta:-1:1:3") == {"delta": (-1.0, 1.0, 3)}
    for bad, why in (("delta:-1:1", "give name:low:high:count"), ("delta:-1:1:3,delta:0:1:2", "given twice")):
        with pytest.raises(ParameterError, match=why):
            grid_from_text(bad)
    spur = modelgen.load_model(model="spur")
    with pytest.raises(ParameterError, match="grid axis 'theta' is not a state of spur"):
        modelgen.basins(spur, 0.85, 0.1, grid={"theta": (0.0, 1.0, 3)})
    with pytest.raises(ParameterError, match="low 1.0 must be below high 0.0"):
        modelgen.basins(spur, 0.85, 0.1, grid={"delta": (1.0, 0.0, 3)})
    with pytest.raises(ParameterError, match="a grid or initial_states"):
        modelgen.basins(spur, 0.85, 0.1)


def test_basins_at_a_point_with_a_plan_is_the_keyword_form(spur):
    from modelgen.analysis.basins import basins_at

    grid = {"delta": (-2.0, 3.0, 4), "delta_dot": (-1.5, 1.5, 3)}
    by_keyword = modelgen.basins(spur, 0.85, 0.1, grid=grid, workers=1, **RUN)
    by_point = basins_at(spur.at(0.85, 0.1), modelgen.RunPlan(**RUN), grid=grid, workers=1)
    xr.testing.assert_identical(by_point, by_keyword)
    with pytest.raises(ParameterError, match="record_periods = 1 is refused"):
        basins_at(spur.at(0.85, 0.1), modelgen.RunPlan(record_periods=1), grid=grid, workers=1)
