"""Speed x load regime charts: each load's chain (a lane) equals the up or down sweep of that load
bit for bit, with the motion classes of that sweep; the command writes the chart and its map."""

import numpy as np
import pytest
import xarray as xr

import modelgen
from modelgen.analysis import motion_classes
from modelgen.analysis.motion import motion_name
from modelgen.cli import main
from modelgen.errors import ParameterError

SPEEDS = np.linspace(0.6, 1.3, 8)
LOADS = [0.03, 0.06, 0.1]
RUN = dict(transient_periods=200, record_periods=16)


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur")


@pytest.mark.parametrize("direction", ["up", "down"])
def test_each_loads_chain_is_its_sweep(spur, direction):
    chart = modelgen.regime_chart(spur, SPEEDS, LOADS, direction=direction, workers=2, **RUN)
    assert chart["motion"].dims == ("load_value", "speed") and chart.attrs["direction"] == direction
    for i, q in enumerate(LOADS):
        swept = modelgen.sweep(spur, SPEEDS, q, direction=direction, workers=1, **RUN)
        assert np.array_equal(chart["delta_rms"].values[i], swept["delta_rms"].values)
        assert [motion_name(m) for m in motion_classes(swept)] == list(chart["motion"].values[i])
        impacts = np.where(
            swept["backside_periods"].values > 0,
            "double-sided impact",
            np.where(swept["separation_periods"].values > 0, "single-sided impact", "no impact"),
        )
        assert list(chart["impact"].values[i]) == list(impacts)
    assert (chart["impact"].values != "no impact").any() and (chart["impact"].values == "no impact").any()


def test_the_command_writes_the_chart_and_refuses_what_it_cannot_do(spur, tmp_path, capsys):
    assert (
        main(
            [
                "regimes",
                "--model",
                "spur",
                "--speed",
                "0.6:1.3:8",
                "--load",
                "0.03,0.1",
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
    assert "2 loads x 8 speeds, up chains" in out and "F_m = 0.03: impacts from" in out
    assert xr.load_dataset(tmp_path / "regimes.nc")["motion"].shape == (2, 8)
    assert (tmp_path / "regimes.png").stat().st_size > 10_000
    with pytest.raises(ParameterError, match="direction 'both' is refused"):
        modelgen.regime_chart(spur, SPEEDS, LOADS, direction="both")
    with pytest.raises(ParameterError, match="must be distinct"):
        modelgen.regime_chart(spur, [1.0, 1.0], LOADS)
    with pytest.raises(ParameterError, match="parameter 'F_m' = 500.0 is refused"):
        modelgen.regime_chart(spur, SPEEDS, [0.1, 500.0])


def test_the_load_coordinate_is_an_attribute_not_shadowed_by_dataset_load(spur):
    chart = modelgen.regime_chart(spur, [0.6, 0.9], LOADS, workers=1, **RUN)
    assert chart.load_value.values.tolist() == LOADS  # an attribute: xarray's Dataset.load is a method
    assert chart["load_value"].attrs["units"] == spur.drive.load_unit
    assert "F_m" in chart.load_value.attrs["long_name"]
    assert callable(chart.load)  # the method, as xarray has it
    with pytest.raises(KeyError):  # the old name fails loudly, never gives something else
        chart["load"]
    assert chart.sel(load_value=0.06)["motion"].shape == (2,)


def test_a_chart_of_operating_points_with_a_plan_is_the_keyword_form():
    from modelgen.analysis.regimes import regime_chart_points

    spur = modelgen.load_model(model="spur")
    speeds, loads, run = [0.5, 0.9, 1.3], [0.05, 0.1], dict(transient_periods=100, record_periods=8)
    by_keyword = modelgen.regime_chart(spur, speeds, loads, direction="down", workers=1, **run)
    rows = [[spur.at(s, q) for s in speeds] for q in loads]
    by_points = regime_chart_points(rows, modelgen.RunPlan(**run), direction="down", workers=1)
    xr.testing.assert_identical(by_points, by_keyword)
    with pytest.raises(ParameterError, match="each row's load and each column's speed"):
        regime_chart_points([rows[0], rows[1][::-1]], modelgen.RunPlan(**run), workers=1)
