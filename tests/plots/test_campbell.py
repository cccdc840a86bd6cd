"""`modelgen campbell` on the unmodified drive: the table reaches 6 f_m = f5, the figure draws every
order it lists, its marks neither overlap nor share a colour with a source."""

import re
import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import modelgen  # noqa: E402
from modelgen import plots  # noqa: E402
from modelgen.plots import campbell as campbell_figure  # noqa: E402
from modelgen.analysis.dynamic_factor import dynamic_factor_map  # noqa: E402
from modelgen.analysis.resonance import campbell_crossings, modes  # noqa: E402
from modelgen.cli import main  # noqa: E402


def test_campbell_lists_six_mesh_orders_meeting_mode_5_at_5485_6_rpm(tmp_path, capsys):
    args = ["campbell", "--case", "unmodified", "--rpm", "5400:5600", "--points", "2", "--out", str(tmp_path)]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "5485.6      6  direct       5" in out and "mesh orders 1..12" in out
    # the marked speeds are attributed from the response, not the nearest crossing
    assert "nearest weighted crossing" not in out
    assert "5631 rpm Fig 13: jump window opens (single-sided impact); largest harmonics" in out
    assert re.search(r"order 6 \([0-9.]+ µm\) meets mode 5 \(6 f_m = f5 at 5486 rpm\)", out), out
    head = (tmp_path / "dynamic-factor.csv").read_text().splitlines()[0]
    assert "DF_all" in head and "rating_all" in head


@pytest.fixture(scope="module")
def drawn():
    model = modelgen.load_model(case="unmodified", backend="c")
    found = modes(model)
    crossings = campbell_crossings(model, (100, 10000), found=found)
    df = dynamic_factor_map(model, np.linspace(1000, 10000, 10), 600.0)
    marks = tuple((s, f"{s:g}") for s in (5631.0, 5651.0, 5701.0, 5762.0, 5781.0, 6545.0, 6585.0))
    kept = {}
    original = campbell_figure.save_figure  # the name campbell_diagram saves through
    campbell_figure.save_figure = lambda fig, path: kept.setdefault("fig", fig)
    try:
        plots.campbell_diagram(
            found, crossings, model.drive, model.frequency_per_speed, (100, 10000), None,
            orders=1, dynamic_factor=df, marks=marks,
        )  # fmt: skip
    finally:
        campbell_figure.save_figure = original
    return kept["fig"], crossings, marks


def test_the_figure_draws_every_order_the_table_lists(drawn):
    fig, crossings, _ = drawn
    labels = {t.get_text() for t in fig.axes[0].texts}
    assert {f"{n}×" for n in {c.order for c in crossings}} <= labels  # even with orders=1 passed


def test_speed_labels_do_not_overlap_and_marks_have_their_own_colour(drawn):
    fig, _, marks = drawn
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    shown = {text for _, text in marks}
    boxes = [t.get_window_extent(renderer) for t in fig.axes[0].texts if t.get_text() in shown]
    assert len(boxes) == len(marks)
    assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1 :])
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "marked speeds" in legend
    mark_colours = {line.get_color() for line in fig.axes[1].get_lines() if line.get_linestyle() == "-."}
    source_colours = {
        line.get_color() for line in fig.axes[1].get_lines() if line.get_label().endswith(" alone")
    }
    assert mark_colours and source_colours and not mark_colours & source_colours


def test_order_and_mode_labels_overlap_neither_each_other_nor_the_speed_labels(drawn):
    fig, _, marks = drawn
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    shown = {text for _, text in marks}
    texts = fig.axes[0].texts
    speed_boxes = [t.get_window_extent(renderer) for t in texts if t.get_text() in shown]
    order_boxes = [t.get_window_extent(renderer) for t in texts if t.get_text().endswith("×")]
    mode_boxes = [t.get_window_extent(renderer) for t in texts if t.get_text().startswith("mode ")]
    assert order_boxes and mode_boxes
    for group in (order_boxes, mode_boxes):
        assert not any(a.overlaps(b) for i, a in enumerate(group) for b in group[i + 1 :])
    assert not any(a.overlaps(b) for a in order_boxes for b in speed_boxes)


def test_a_planetary_sets_mode_labels_are_grouped_and_never_overlap():
    """planetary4's 21 modes, 7 of them in translational pairs and 12 below 2.7 kHz on a 27 kHz axis:
    a pair is labelled once with both numbers, no two labels overlap, and those left out are named."""
    model = modelgen.load_model(model="planetary4", backend="casadi")
    found = modes(model)
    kept = {}
    original = campbell_figure.save_figure
    campbell_figure.save_figure = lambda fig, path: kept.setdefault("fig", fig)
    try:
        plots.campbell_diagram(
            found, (), model.drive, model.frequency_per_speed, (2000, 26000), None, orders=3
        )
    finally:
        campbell_figure.save_figure = original
    fig = kept["fig"]
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    labels = [t for t in fig.axes[0].texts if t.get_text().startswith("mode")]
    boxes = [t.get_window_extent(renderer) for t in labels]
    assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1 :])
    texts = [t.get_text() for t in labels]
    assert any(t.startswith("modes 2, 3: 727.3 Hz") for t in texts), texts  # the lowest pair, once
    assert any(t.startswith("mode 1: 0 Hz, rigid body") for t in texts), texts
    named = set()
    for t in texts:
        named |= {int(n) for n in t.split(":")[0].replace("modes", "").replace("mode", "").split(",")}
    note = [t.get_text() for t in fig.axes[0].texts if t.get_text().startswith("(modes")]
    if note:
        named |= {int(n) for n in note[0][len("(modes ") :].split(":")[0].split(",")}
    assert named == set(range(1, 22))  # every mode labelled or named as left out
