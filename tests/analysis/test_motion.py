"""The motion classifier on sequences whose motion is known by construction: rotations seen through
one or two (also nonlinear) coordinates, chaotic maps, periodic orbits with noise, geometric
convergence onto a fixed point or a period-2 orbit, runs that blew up, and input that is no sequence."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import modelgen
from modelgen.analysis import classify_motion
from modelgen.analysis.motion import (
    _normalise,
    delay_embed,
    divergence_rate,
    embedding_dimension,
    skeleton_removed,
    zero_one_k,
)
from modelgen.errors import ModelgenError

GOLDEN = (np.sqrt(5) - 1) / 2
ROTATIONS = {"golden mean": GOLDEN, "sqrt(2) - 1": np.sqrt(2) - 1, "0.2 + 1e-3 pi": 0.2 + 1e-3 * np.pi}
TOL = 1e-6  # classify_motion's default


def rotation(w: float, points: int, phase: float = 0.3) -> np.ndarray:
    """(cos, sin) of the rotation by w turns per iteration."""
    angle = 2 * np.pi * w * np.arange(points) + phase
    return np.c_[np.cos(angle), np.sin(angle)]


def bent(xy: np.ndarray) -> np.ndarray:
    """A smooth nonlinear image of the circle (still an invariant curve, no longer round)."""
    c, s = xy.T
    return np.c_[c + 0.4 * c * s + 0.2 * s**3, np.exp(0.5 * s) * (1 + 0.3 * c)]


def observed(xy: np.ndarray, view: str) -> np.ndarray:
    return {"one coordinate": xy[:, 0], "both": xy, "bent, one": bent(xy)[:, 1], "bent, both": bent(xy)}[view]


def logistic(r: float, points: int, x0: float = 0.3141, skip: int = 200) -> np.ndarray:
    x = np.empty(points + skip)
    x[0] = x0
    for k in range(len(x) - 1):
        x[k + 1] = r * x[k] * (1 - x[k])
    return x[skip:]


def henon(points: int, skip: int = 200) -> np.ndarray:
    x = np.zeros((points + skip, 2))
    x[0] = (0.1, 0.1)
    for k in range(len(x) - 1):
        x[k + 1] = (1 - 1.4 * x[k, 0] ** 2 + x[k, 1], 0.3 * x[k, 0])
    return x[skip:]


def logistic_exponent(r: float) -> float:
    """The map's Lyapunov exponent, the mean of log|f'| along a long orbit."""
    return float(np.mean(np.log(np.abs(r * (1 - 2 * logistic(r, 20000))))))


def converging(r: float, points: int, target: int, spiral: bool) -> np.ndarray:
    """x_k = p_{k mod target} + r^k v_k: geometric approach (straight in, or spiralling) to a fixed
    point (target 1) or a period-2 orbit (target 2)."""
    k = np.arange(points)
    orbit = np.array([[0.5, -0.2], [-0.7, 0.4]])[:target][k % target]
    if spiral:
        return orbit + r ** k[:, None] * np.c_[np.cos(2 * np.pi * 0.13 * k), np.sin(2 * np.pi * 0.13 * k)]
    return orbit + np.outer(r**k, [1.0, 0.6])


# -- quasi-periodic ------------------------------------------------------------------------------


@pytest.mark.parametrize("view", ["one coordinate", "both", "bent, one", "bent, both"])
@pytest.mark.parametrize("name", ROTATIONS)
@pytest.mark.parametrize("points", [200, 1000])
def test_rotations_are_quasi_periodic_in_any_view(name, view, points):
    m = classify_motion(observed(rotation(ROTATIONS[name], points), view))
    assert m.kind == "quasi-periodic", m.evidence
    assert m.period is None and m.divergence_rate < 0.05
    assert m.zero_one_k < 0.5  # both tests say regular, not only the rule that chaos needs both


def test_one_coordinate_of_a_rotation_needs_two_delays():
    """Why the old classifier called cos(2 pi w k) chaotic: without the embedding a neighbour in value
    may be a neighbour across the circle (theta against -theta), and the two then separate."""
    x = _normalise(rotation(GOLDEN, 600)[:, 0])
    assert divergence_rate(x)[0] > 0.1
    dimension, false_share = embedding_dimension(x)
    assert dimension == 2 and false_share < 0.05
    assert abs(divergence_rate(delay_embed(x, 2))[0]) < 0.01


def test_embedding_dimensions_of_known_maps():
    assert embedding_dimension(_normalise(rotation(GOLDEN, 400)))[0] == 1  # the full state
    assert embedding_dimension(_normalise(logistic(4.0, 400)))[0] == 1  # x_{k+1} = f(x_k)
    assert embedding_dimension(_normalise(henon(400)[:, 0]))[0] == 2  # x_{k+1} = f(x_k, x_{k-1})


def test_a_short_near_resonant_rotation_is_not_called_chaotic():
    """100 points of a bent rotation near 1/3: about one slow drift of the three branches, short
    for the 0-1 test (its K comes out near the threshold here)."""
    m = classify_motion(bent(rotation(1 / 3 + 1e-3 * np.pi, 100))[:, 1])
    assert m.kind == "quasi-periodic", m.evidence
    assert m.divergence_rate < 0.05


def test_scales_and_roundoff_coordinates_do_not_matter():
    """A full state whose coordinates differ by six orders of magnitude, one of them only rounding off."""
    rng = np.random.default_rng(1)
    steady = 5.0 * (1 + 1e-15 * rng.normal(size=(600, 1)))
    rotating = np.c_[1e-3 * rotation(GOLDEN, 600), steady]
    chaotic = np.c_[henon(600) * [1e-3, 1e3], steady]
    assert classify_motion(rotating).kind == "quasi-periodic"
    assert classify_motion(chaotic).kind == "chaotic"


def near_low_order_rational(w: float, points: int) -> bool:
    """Within 0.005 of p/q for q <= 6, or periodic within the record (q w within 1e-4 of an integer,
    q up to half the points: the floats hypothesis likes, 1/8 say, are such rationals)."""
    q = np.arange(1, points // 2 + 1)
    return min(abs(w - p / q) for q in range(1, 7) for p in range(q + 1)) < 0.005 or bool(
        np.any(np.abs(q * w - np.round(q * w)) < 1e-4)
    )


@settings(max_examples=25, deadline=None)
@given(
    w=st.floats(0.0, 0.5),
    points=st.integers(200, 600),
    phase=st.floats(0, 2 * np.pi),
    view=st.sampled_from(["one coordinate", "both", "bent, one", "bent, both"]),
)
def test_rotations_away_from_low_order_rationals_are_quasi_periodic(w, points, phase, view):
    assume(not near_low_order_rational(w, points))
    m = classify_motion(observed(rotation(w, points, phase), view))
    assert m.kind == "quasi-periodic", (w, m.evidence)


# -- chaotic -------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "name, samples, exponent",
    [
        ("logistic r=4, x", logistic(4.0, 500), np.log(2.0)),
        ("logistic r=4, (x_k, x_k+1)", np.c_[logistic(4.0, 501)[:-1], logistic(4.0, 501)[1:]], np.log(2.0)),
        ("logistic r=3.9, x", logistic(3.9, 500), logistic_exponent(3.9)),
        ("Henon, x", henon(500)[:, 0], 0.419),  # the Henon map's largest exponent (a=1.4, b=0.3)
        ("Henon, y", henon(500)[:, 1], 0.419),
        ("Henon, (x, y)", henon(500), 0.419),
    ],
)
def test_chaotic_maps_in_one_and_two_coordinates(name, samples, exponent):
    m = classify_motion(samples)
    assert m.kind == "chaotic", m.evidence
    assert m.zero_one_k > 0.9
    assert m.divergence_rate == pytest.approx(exponent, rel=0.25)


def test_banded_chaos_is_chaotic_without_its_period_2_skeleton():
    """The logistic map at r=3.6 hops between two bands: a period-2 skeleton carrying most of the
    spread, which keeps the 0-1 test of the raw series near regular for hundreds of points."""
    x = logistic(3.6, 400)
    assert logistic_exponent(3.6) > 0.1
    rest, q = skeleton_removed(_normalise(x))
    assert q == 2
    assert zero_one_k(rest[:, 0]) > 0.9
    m = classify_motion(x)
    assert m.kind == "chaotic", m.evidence


def test_weak_chaos_below_chaos_rate_is_not_called_chaotic_and_says_the_tests_disagree():
    """Logistic r=3.571, just past the period-doubling cascade: chaos with an exponent under the
    default chaos_rate. The 0-1 test sees it, the divergence (rightly) measures under 0.05: chaos
    needs both, so it is quasi-periodic by default and chaotic with a lower chaos_rate."""
    exponent = logistic_exponent(3.571)
    assert 0.02 < exponent < 0.05
    x = logistic(3.571, 1000)
    m = classify_motion(x)
    assert m.kind == "quasi-periodic" and m.zero_one_k > 0.5 and "disagree" in m.evidence
    assert m.divergence_rate == pytest.approx(exponent, abs=0.01)
    assert classify_motion(x, chaos_rate=0.02).kind == "chaotic"


def test_zero_one_k_of_regular_and_random_series():
    rng = np.random.default_rng(0)
    assert abs(zero_one_k(rotation(GOLDEN, 1000)[:, 0])) < 0.2
    assert abs(zero_one_k(np.tile([1.0, -0.5, 0.2], 300))) < 0.2  # periodic
    assert zero_one_k(rng.normal(size=1000)) > 0.9  # independent draws diffuse like chaos


# -- periodic ------------------------------------------------------------------------------------


@pytest.mark.parametrize("period", [1, 2, 3, 5, 7])
@pytest.mark.parametrize("coordinates", [1, 4])
def test_period_n_with_noise_at_1e_9(period, coordinates):
    rng = np.random.default_rng(period)
    orbit = rng.normal(size=(period, coordinates))
    samples = np.tile(orbit, (200 // period + 1, 1))[:200] * (1 + 1e-9 * rng.normal(size=(200, coordinates)))
    m = classify_motion(samples)
    assert (m.kind, m.period) == ("period-n", period), m.evidence


@pytest.mark.parametrize("period", [8, 13, 16])
def test_longer_periods_with_roundoff(period):
    rng = np.random.default_rng(period)
    orbit = rng.normal(size=(period, 4))
    samples = np.tile(orbit, (64 // period + 2, 1))[:64] * (1 + 1e-14 * rng.normal(size=(64, 4)))
    m = classify_motion(samples)
    assert (m.kind, m.period) == ("period-n", period), m.evidence


@settings(max_examples=25, deadline=None)
@given(
    period=st.integers(1, 12),
    coordinates=st.integers(1, 5),
    repeats=st.integers(3, 20),
    seed=st.integers(0, 2**31),
)
def test_random_periodic_sequences_are_period_n(period, coordinates, repeats, seed):
    rng = np.random.default_rng(seed)
    orbit = rng.uniform(-1, 1, size=(period, coordinates)) * 10.0 ** rng.uniform(-6, 6, size=coordinates)
    points = period * repeats + int(rng.integers(0, period))
    samples = np.tile(orbit, (repeats + 1, 1))[:points] * (1 + 1e-9 * rng.normal(size=(points, coordinates)))
    m = classify_motion(samples)
    assert (m.kind, m.period) == ("period-n", period), m.evidence


# -- transient -----------------------------------------------------------------------------------


def settling_iteration(samples_far: np.ndarray, size: np.ndarray, n: int) -> int:
    """Where |x[k+n] - x[k]| (relative to the record's largest magnitudes) is within TOL for good."""
    d = np.max(np.abs(samples_far[n:] - samples_far[:-n]) / size, axis=1)
    return int(np.nonzero(d > TOL)[0][-1]) + 1


@pytest.mark.parametrize("spiral", [False, True], ids=["straight in", "spiralling"])
@pytest.mark.parametrize("target", [1, 2])
@pytest.mark.parametrize("r, points", [(0.95, 150), (0.99, 600), (0.999, 3000)])
def test_geometric_convergence_is_transient_with_its_rate_and_target(r, points, target, spiral):
    """decay_rate is per iteration, of |x[k+n] - x[k]|: -log r for x_k = x* + a r^k. settles_at is
    the trend's extrapolation; it is checked against the sequence continued past the record."""
    samples = converging(r, points, target, spiral)
    m = classify_motion(samples)
    assert (m.kind, m.period) == ("transient", target), m.evidence
    assert m.decay_rate == pytest.approx(-np.log(r), rel=0.1)
    continued = converging(r, 20 * points, target, spiral)
    truth = settling_iteration(continued, np.max(np.abs(samples), axis=0), target)
    assert truth > points  # not yet settled in the record
    assert m.settles_at == pytest.approx(truth, rel=0.1)


@pytest.mark.parametrize("spiral", [False, True], ids=["straight in", "spiralling"])
def test_a_slow_decay_seen_too_briefly_is_not_called_chaotic(spiral):
    """r = 0.999 over 300 points: the differences fall by a quarter, too little to claim a transient."""
    m = classify_motion(converging(0.999, 300, 1, spiral))
    assert m.kind in ("transient", "quasi-periodic"), m.evidence


@pytest.mark.parametrize("target", [1, 2])
def test_convergence_finished_inside_the_record_is_still_transient(target):
    samples = converging(0.9, 400, target, spiral=False)
    m = classify_motion(samples)
    assert (m.kind, m.period) == ("transient", target), m.evidence
    assert m.settles_at == settling_iteration(samples, np.max(np.abs(samples), axis=0), target) < 400
    assert m.decay_rate == pytest.approx(-np.log(0.9), rel=0.1)


@settings(max_examples=20, deadline=None)
@given(r=st.floats(0.9, 0.99), target=st.integers(1, 2), spiral=st.booleans(), longer=st.floats(1.0, 3.0))
def test_geometric_convergence_at_any_rate_is_transient(r, target, spiral, longer):
    """Records from a factor-50 fall of the differences (the envelope's line must fall tenfold
    between its first and last block maxima) to well past their settling."""
    rate = -np.log(r)
    m = classify_motion(converging(r, int(longer * np.log(50.0) / rate), target, spiral))
    assert (m.kind, m.period) == ("transient", target), m.evidence
    assert m.decay_rate == pytest.approx(rate, rel=0.1)


def test_the_gear_settles_to_period_1_and_before_that_is_transient():
    model = modelgen.load_model(case=1)

    def motion(transient_periods: int):
        run = modelgen.run(model, 6000, 600, transient_periods=transient_periods, record_periods=100)
        return classify_motion(run.poincare)

    settled = motion(300)
    assert (settled.kind, settled.period) == ("period-n", 1), settled.evidence
    early = motion(20)
    assert (early.kind, early.period) == ("transient", 1), early.evidence
    # the early record starts at period 20, the settled one at period 300 (index 280 of the early)
    assert 100 < early.settles_at < 280


# -- diverged and malformed ----------------------------------------------------------------------


@pytest.mark.parametrize("where", [0, 37, 99])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_values_are_diverged_with_the_iteration(where, bad):
    samples = henon(100)
    samples[where:, 1] = bad
    m = classify_motion(samples)
    assert (m.kind, m.period, m.diverged_at) == ("diverged", None, where)
    assert str(where) in m.evidence


@pytest.mark.parametrize(
    "samples",
    [[], [1.0], 3.0, np.zeros((5, 2, 2)), np.zeros((5, 0)), ["a", "b"]],
    ids=["empty", "one point", "a scalar", "3-d", "no coordinates", "not numbers"],
)
def test_input_that_is_no_sequence_is_refused(samples):
    with pytest.raises(ModelgenError, match="classify_motion needs"):
        classify_motion(samples)
