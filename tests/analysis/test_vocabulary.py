"""One motion vocabulary (motion_name's): period-1, period-2, ..., transient, quasi-periodic, chaotic,
diverged, not settled, in the regime chart's Dataset and map, the basins Dataset and printout, the
regimes printout and the report's class counts; never the internal 'period-n' for a period-1 motion."""

import re

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

import modelgen
from modelgen.analysis import Motion, classify_motion
from modelgen.analysis.motion import NAMES, motion_name
from modelgen.cli import main
from modelgen.errors import ModelgenError
from modelgen.plots import REGIMES, regime_labels
from modelgen.models.facegear.reproduce.claims import _describe_classes

WORD = re.compile(r"^(period-[1-9][0-9]*|" + "|".join(NAMES) + ")$")


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur")


def test_motion_name_names_each_class():
    assert motion_name(Motion("period-n", 1, None, 1, "")) == "period-1"
    assert motion_name("period-n", 4) == "period-4" and motion_name("period-4") == "period-4"
    for name in NAMES:
        assert motion_name(name) == name
    assert motion_name(classify_motion(np.tile([0.1, 0.7, 0.3], 20))) == "period-3"
    for bad in (("period-n", None), ("period-n", 0), ("period-0", None), ("periodic", None)):
        with pytest.raises(ModelgenError, match="motion_name"):
            motion_name(*bad)


def test_the_chart_and_its_map_share_the_names():
    names = np.array([["period-1", "period-2", "transient"], ["quasi-periodic", "chaotic", "diverged"]])
    periods = np.array([[1, 2, 1], [0, 0, 0]])
    assert regime_labels(names, periods).tolist() == [[0, 1, 2], [3, 4, 5]]
    assert [REGIMES[k] for k in regime_labels(names, periods).ravel()][:2] == ["period-1", "period-n (n > 1)"]
    legacy = regime_labels(np.array(["period-n", "period-n"]), np.array([1, 3]))  # a chart written before
    assert legacy.tolist() == [0, 1]


def test_chart_dataset_and_printout_say_period_1(spur, tmp_path, capsys):
    args = ["regimes", "--model", "spur", "--speed", "0.5,0.9,1.3", "--load", "0.05,0.1"]
    assert main([*args, "--record", "16", "--workers", "1", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "period-n" not in out and re.search(r"period-1 \d+", out), out
    chart = modelgen.regime_chart(spur, [0.5, 0.9, 1.3], [0.05, 0.1], record_periods=16, workers=1)
    words = set(chart["motion"].values.ravel())
    assert "period-1" in words and all(WORD.match(w) for w in words), words
    for word, period in zip(chart["motion"].values.ravel(), chart["period"].values.ravel()):
        assert not word.startswith("period-") or word == f"period-{period}"


def test_basins_dataset_and_printout_say_period_1(tmp_path, capsys):
    grid = "delta:-2:3:4,delta_dot:-1.5:1.5:3"
    args = ["basins", "--model", "spur", "--speed", "0.85", "--load", "0.1", "--grid", grid]
    assert main([*args, "--record", "16", "--workers", "1", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "attractor 0: period-1," in out and "period-n" not in out and "(period " not in out, out
    ds = modelgen.basins(
        modelgen.load_model(model="spur"),
        0.85,
        0.1,
        grid={"delta": (-2.0, 3.0, 4), "delta_dot": (-1.5, 1.5, 3)},
        record_periods=16,
        workers=1,
    )
    assert list(ds["kind"].values) == ["period-1", "period-1"]
    assert set(ds["motion"].values.ravel()) == {"period-1"}


def test_the_reports_class_counts_say_period_1():
    classes = [Motion("period-n", 1, None, 1, "")] * 3 + [Motion("period-n", 2, None, 2, "")]
    classes += [Motion("chaotic", None, 0.1, 50, "")]
    assert _describe_classes(classes) == "period-1: 3, period-2: 1, chaotic: 1"
