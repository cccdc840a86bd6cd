"""Motion class from a Poincaré sequence, with the evidence: diverged, period-n, transient,
quasi-periodic or chaotic.

The rules, in this order (x_k the k-th point, differences taken per coordinate relative to the
coordinate's largest magnitude, so that very different scales count alike):

diverged        a value is not finite (a run that blew up); the evidence names the iteration.
period-n        |x_{k+n} - x_k| <= tol for every k, the smallest such n, and minimal: if the
                differences at a shorter period m are within tol over a tail of the record (at
                least max(2m, 4, n) pairs), the record is a transient onto period m (below), not
                period n. (A record whose first pairs at m = 1 are just over tol while those at
                n = 2 all pass is converging onto period 1, not period 2.)
transient       for the smallest n, d_k = |x_{k+n} - x_k| is still converging: either it is within
                tol only from some iteration on (settled inside the record: at least 2n, and 4,
                pairs at the end), or its envelope (the maxima of 4..12 blocks, so that an
                oscillating approach counts) falls on a line in log with R^2 >= 0.9, by a factor 10
                or more between its first and last block, and not faster in its later half than
                1.5 times the earlier (the modes of a linear transient die out slowest last; a
                near-resonant rotation drifting through a small difference falls ever faster, and
                over a factor 2 or 4 a drift can pass for a decay). `decay_rate` is minus the
                line's slope per iteration (-log r for x_k = x* + a r^k); `period` is n, the orbit
                it converges to; `settles_at` is the iteration from which d_k is within tol,
                measured or, by the line, extrapolated. So a barely damped mode ringing down is not
                taken for a rotation, if the record shows it fall tenfold (r = 0.999 needs some
                2500 points); n runs to a third of the sequence.
quasi-periodic  the rest: not periodic, not converging, not shown to be chaotic (also when too
                few points are left to measure divergence).
chaotic         two tests agree, each valid for a scalar series as well as a full state:
                - divergence (Rosenstein et al. 1993) in a delay embedding: the sequence is embedded
                  in the smallest number of delays with under 5 % false nearest neighbours (Kennel
                  et al. 1992; a full state needs none, one coordinate of a rotation needs two,
                  since cos(theta) alone does not tell theta from -theta and its neighbours then seem
                  to separate); the mean growth of log distance of nearest neighbours over 4
                  iterations must exceed `chaos_rate` and twice its standard error;
                - the 0-1 test (Gottwald & Melbourne 2009, correlation method, median K over 64
                  values of c in (pi/5, 4pi/5)) on the first principal component, less the sequence's
                  period-q skeleton when one holds most of its spread (banded chaos near a period-q
                  orbit otherwise reads as regular for hundreds of points): K > 0.5. It needs 100
                  points; with fewer, the divergence test decides alone.
                When the two disagree the motion is called quasi-periodic and the evidence says so:
                chaos is claimed only on both. Confirm chaos with `modelgen.analysis.lyapunov`.

Users read the names of `motion_name`, one vocabulary everywhere: 'period-1', 'period-2', ... (the
charts' 'period-n (n > 1)' are the periods above 1), 'transient', 'quasi-periodic', 'chaotic',
'diverged', and 'not settled' for a basin-map run still unsettled at its longest transient
(`unsettled` is the test). The internal kind stays 'period-n' with its period.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from modelgen.errors import ModelgenError
from modelgen.value_rules import check_integer, check_positive, check_tolerance, is_number

MAX_EMBEDDING = 6  # delays tried by the false-nearest-neighbour test
FALSE_NEIGHBOURS = 0.05  # fraction below which an embedding is taken as unfolded
DIVERGENCE_HORIZON = 4  # iterations: long enough to see growth, short enough not to saturate
ZERO_ONE_POINTS = 100  # fewest points for the 0-1 test (its lags run to a tenth of them)
ZERO_ONE_LONGEST = 10000  # the latest points it uses (memory grows as 64 times the length)
ZERO_ONE_THRESHOLD = 0.5
TRANSIENT_FIT = 0.9  # R^2 of the log envelope's line
TRANSIENT_DROP = np.log(10.0)  # the envelope must fall by this (in log) over the record
TRANSIENT_SPEEDUP = 1.5  # the later half may fall at most this much faster than the earlier


@dataclass(frozen=True)
class Motion:
    """What a Poincaré sequence does, with the numbers that decided it."""

    kind: str  # "period-n", "quasi-periodic", "chaotic", "transient" or "diverged"
    period: int | None  # n for period-n; the period converged to for a transient
    divergence_rate: float | None  # per iteration, in the delay embedding (when quasi/chaos was judged)
    distinct_points: int
    evidence: str
    decay_rate: float | None = None  # transient: per iteration, of |x[k+n] - x[k]|
    zero_one_k: float | None = None  # the 0-1 test's median K (0 regular, 1 chaotic)
    settles_at: int | None = None  # transient: iteration from which |x[k+n] - x[k]| <= tol
    diverged_at: int | None = None  # diverged: first iteration with a value not finite


def _normalise(samples: np.ndarray) -> np.ndarray:
    x = np.asarray(samples, dtype=float)
    x = x.reshape(len(x), -1)
    # each coordinate by its spread, but a coordinate that only rounds off (spread ~1e-16 of its
    # size) by a millionth of its size, so that roundoff does not pass for motion
    scale = np.maximum(np.ptp(x, axis=0), 1e-6 * np.max(np.abs(x), axis=0))
    scale[scale == 0] = 1.0
    return (x - x.mean(axis=0)) / scale


def _as_sequence(samples) -> np.ndarray:
    """(points, coordinates) floats, or ModelgenError if `samples` is no sequence of points."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # complex points: numpy's ComplexWarning is refused too
            given = np.asarray(samples)
            if given.dtype.kind not in "iufO" or (
                given.dtype.kind == "O" and not all(is_number(v) for v in given.reshape(-1))
            ):
                raise TypeError(f"its values are of type {given.dtype}, not all real numbers")
            raw = given.astype(float)
    except (TypeError, ValueError, Warning) as error:
        raise ModelgenError(
            f"classify_motion needs a numeric sequence of Poincaré points ({error})"
        ) from None
    if raw.ndim not in (1, 2):
        raise ModelgenError(
            f"classify_motion needs a sequence of points, shape (points,) or (points, "
            f"coordinates), not an array of shape {raw.shape}"
        )
    if len(raw) < 2 or raw.size == 0:
        raise ModelgenError(
            f"classify_motion needs at least two Poincaré points with a coordinate, got shape {raw.shape}"
        )
    return raw.reshape(len(raw), -1)


def _check_options(tol, max_period) -> None:
    """Refuse a tolerance at which no two points (or all) match, and a period bound that is no count."""
    check_tolerance("tol", tol)
    if max_period is not None:
        check_integer("max_period", max_period, 1, "(or None: half the sequence)")


def _size(raw: np.ndarray) -> np.ndarray:
    """Each coordinate's largest magnitude (1 where it is 0): what tol is relative to."""
    size = np.max(np.abs(raw), axis=0)
    size[size == 0] = 1.0
    return size


def _distinct(raw: np.ndarray, tol: float) -> int:
    """Points that differ by more than about tol (relative)."""
    if len(raw) == 0:
        return 0
    return len(np.unique(np.round(raw / _size(raw) / max(tol, 1e-12)), axis=0))


def delay_embed(x: np.ndarray, dimension: int) -> np.ndarray:
    """Rows (x_k, x_{k+1}, ..., x_{k+dimension-1}) of a (points, coordinates) sequence."""
    n = len(x) - dimension + 1
    return np.hstack([x[i : i + n] for i in range(dimension)])


def false_neighbours(x: np.ndarray, dimension: int, ratio: float = 10.0, spread: float = 2.0) -> float:
    """Share of nearest neighbours in `dimension` delays that the next delay tears apart (Kennel
    et al. 1992: the added distance over `ratio` times the old, or beyond `spread` attractor sizes)."""
    y, added = delay_embed(x, dimension)[:-1], x[dimension:]
    distance, j = cKDTree(y).query(y, k=2)
    distance, j = distance[:, 1], j[:, 1]
    torn = np.linalg.norm(added - added[j], axis=1)
    size = np.sqrt(np.sum(np.var(x, axis=0)))
    ok = distance > 0
    false = (torn[ok] > ratio * distance[ok]) | (np.hypot(distance[ok], torn[ok]) > spread * size)
    return float(false.mean()) if ok.any() else 0.0


def embedding_dimension(x: np.ndarray) -> tuple[int, float]:
    """Smallest delay count with under FALSE_NEIGHBOURS false neighbours (else the one with the
    fewest), and that share."""
    shares = []
    for m in range(1, MAX_EMBEDDING + 1):
        if len(x) - m < 12:
            break
        shares.append(false_neighbours(x, m))
        if shares[-1] < FALSE_NEIGHBOURS:
            break
    if not shares:
        return 1, 0.0
    m = int(np.argmin(shares)) if shares[-1] >= FALSE_NEIGHBOURS else len(shares) - 1
    return m + 1, shares[m]


def divergence_rate(
    x: np.ndarray, horizon: int = DIVERGENCE_HORIZON, exclude: int = 3
) -> tuple[float, float]:
    """Mean slope of log(separation) of nearest-neighbour pairs (apart by more than `exclude`
    iterations) over `horizon` iterations, and its standard error over the pairs."""
    n = len(x) - horizon
    _, neighbours = cKDTree(x[:n]).query(x[:n], k=min(n, 2 * exclude + 8))
    i = np.arange(n)
    apart = np.abs(neighbours - i[:, None]) > exclude
    found = apart.any(axis=1)
    i, j = i[found], neighbours[found, np.argmax(apart[found], axis=1)]
    k = np.arange(horizon + 1)
    separation = np.linalg.norm(x[i[:, None] + k] - x[j[:, None] + k], axis=2)
    logs = np.log(separation[np.all(separation > 0, axis=1)])
    if len(logs) < 2:
        return 0.0, np.inf
    centred = k - k.mean()
    slopes = logs @ centred / (centred @ centred)
    return float(slopes.mean()), float(slopes.std() / np.sqrt(len(slopes)))


def zero_one_k(phi: np.ndarray, *, c_values: int = 64, seed: int = 0) -> float:
    """Gottwald-Melbourne 0-1 test, correlation method: median over c of corr(n, M_c(n)), n up to
    a tenth of the series. The mean is removed first, which leaves no oscillatory term to subtract."""
    phi = np.asarray(phi, dtype=float) - np.mean(phi)
    N, cut = len(phi), len(phi) // 10
    c = np.random.default_rng(seed).uniform(np.pi / 5, 4 * np.pi / 5, c_values)
    z = np.cumsum(phi * np.exp(1j * np.outer(c, np.arange(1, N + 1))), axis=1)  # p_c + i q_c
    power = np.concatenate([np.zeros((c_values, 1)), np.cumsum(np.abs(z) ** 2, axis=1)], axis=1)
    spectrum = np.fft.fft(z, 2 * N, axis=1)
    cross = np.fft.ifft(spectrum * np.conj(spectrum), axis=1).real[:, 1 : cut + 1]  # sum_j z_{j+n} z_j*
    n = np.arange(1, cut + 1)
    mean_square = (power[:, N - n] + power[:, N : N + 1] - power[:, n] - 2 * cross) / (N - n)  # M_c(n)
    centred = mean_square - mean_square.mean(axis=1, keepdims=True)
    spread = np.sqrt(np.sum(centred**2, axis=1))
    k = centred @ (n - n.mean()) / (np.maximum(spread, 1e-300) * np.linalg.norm(n - n.mean()))
    return float(np.median(k))


def skeleton_removed(x: np.ndarray, max_q: int = 8) -> tuple[np.ndarray, int]:
    """x less the mean of each residue class mod q, for the q that explains most of the spread
    (each larger q must halve what remains, and leave under a quarter): the chaos of a banded
    attractor, without its period-q skeleton."""
    total = np.sum(np.var(x, axis=0))
    best, best_q = x - x.mean(axis=0), 1
    for q in range(2, max_q + 1):
        if len(x) // q < 16:
            break
        rest = x.copy()
        for r in range(q):
            rest[r::q] -= x[r::q].mean(axis=0)
        left = np.sum(np.var(rest, axis=0))
        if left < 0.25 * total and left < 0.5 * np.sum(np.var(best, axis=0)):
            best, best_q = rest, q
    return best, best_q


def first_component(x: np.ndarray) -> np.ndarray:
    """The projection of a centred (points, coordinates) sequence on its direction of most spread."""
    if x.shape[1] == 1:
        return x[:, 0]
    _, _, directions = np.linalg.svd(x, full_matrices=False)
    return x @ directions[0]


@dataclass(frozen=True)
class _Decay:
    """A line through the log envelope of differences: the fit and its checks."""

    rate: float  # per iteration, minus the line's slope
    fit: float  # R^2
    drop: float  # the line's fall (in log) from the first to the last block
    accelerating: bool  # the later half falls faster than the earlier (by over TRANSIENT_SPEEDUP)
    intercept: float
    slope: float

    def at(self, k: float) -> float:
        return float(np.exp(self.intercept + self.slope * k))


def _geometric_decay(d: np.ndarray) -> _Decay | None:
    """Line through the log of block maxima of d (at their iterations), or None if d is too short.
    A transient of a linear(ised) system is a sum of decaying modes: its log envelope bends up, the
    slowest mode lasting. A fall that speeds up is something else (a slow drift of a near-resonant
    rotation through a near-zero of the difference, say)."""
    blocks = min(12, len(d) // 4)
    if blocks < 4:
        return None
    edges = np.linspace(0, len(d), blocks + 1).astype(int)
    at = np.array([a + int(np.argmax(d[a:b])) for a, b in zip(edges[:-1], edges[1:])])
    logs = np.log(np.maximum(d[at], 1e-300))
    slope, intercept = np.polyfit(at, logs, 1)
    residual = logs - (slope * at + intercept)
    total = np.sum((logs - logs.mean()) ** 2)
    fit = 1 - np.sum(residual**2) / total if total > 0 else 0.0
    half = blocks // 2
    early = -np.polyfit(at[: half + 1], logs[: half + 1], 1)[0]
    late = -np.polyfit(at[half:], logs[half:], 1)[0]
    return _Decay(
        float(-slope),
        float(fit),
        float(-slope * (at[-1] - at[0])),
        bool(late > TRANSIENT_SPEEDUP * max(early, 0.0)),
        intercept,
        slope,
    )


def _transient(
    raw: np.ndarray, size: np.ndarray, tol: float, max_period: int, distinct: int
) -> Motion | None:
    """The smallest n whose differences |x[k+n] - x[k]| are still converging, as a Motion, or None.
    n runs to a third of the sequence: a settled tail must show the orbit twice."""
    for n in range(1, min(max_period, len(raw) // 3) + 1):
        d = np.max(np.abs(raw[n:] - raw[:-n]) / size, axis=1)
        over = np.nonzero(d > tol)[0]
        if len(over) == 0:
            continue
        settled_from = int(over[-1]) + 1
        settled = len(d) - settled_from >= max(2 * n, 4)
        quarter = max(1, len(d) // 4)
        if not settled and 1.2 * np.max(d[-quarter:]) >= np.max(d[:quarter]):
            continue  # not falling by a factor 2 (a clean line would fall 1.7 by there): spare the fit
        decay = _geometric_decay(d[:settled_from] if settled else d)
        clean = (
            decay is not None
            and decay.rate > 0
            and decay.fit >= TRANSIENT_FIT
            and decay.drop >= TRANSIENT_DROP
            and not decay.accelerating
        )
        if not (settled or clean):
            continue
        rate = decay.rate if clean else None
        where = f"|x[k+{n}] - x[k]|"
        if settled:
            trend = (
                f", falling at {decay.rate:.3g} per iteration before (R^2 {decay.fit:.2f})" if clean else ""
            )
            return Motion(
                "transient",
                n,
                None,
                distinct,
                f"{where} <= {tol:g} only from iteration {settled_from} on (of {len(raw)}){trend}: "
                f"converging to period {n}, reached within the record",
                rate,
                None,
                settled_from,
            )
        settles_at = int(np.ceil((np.log(tol) - decay.intercept) / decay.slope))
        return Motion(
            "transient",
            n,
            None,
            distinct,
            f"no period up to {max_period} to {tol:g}; {where} falls from {decay.at(0):.2g} to "
            f"{decay.at(len(d) - 1):.2g}, geometrically at {decay.rate:.3g} per iteration "
            f"(R^2 {decay.fit:.2f}): converging to period {n}, within {tol:g} by iteration "
            f"{settles_at} if the trend holds ({settles_at - len(raw) + 1} after the record)",
            rate,
            None,
            settles_at,
        )
    return None


def _regular_or_chaotic(raw: np.ndarray, max_period: int, chaos_rate: float, distinct: int) -> Motion:
    """Quasi-periodic or chaotic, from the divergence in a delay embedding and the 0-1 test."""
    x = _normalise(raw)
    head = f"no period up to {max_period}, not converging"
    dimension, share = embedding_dimension(x)
    embedded = delay_embed(x, dimension)
    if len(embedded) - DIVERGENCE_HORIZON < 12:
        return Motion(
            "quasi-periodic",
            None,
            None,
            distinct,
            f"{head}; too few points ({len(raw)}) to measure divergence: not shown to be chaotic",
        )
    rate, error = divergence_rate(embedded, exclude=3 + dimension)
    diverging = rate > chaos_rate and rate > 2 * error
    text = (
        f"{head}; in {dimension} delay(s) ({100 * share:.0f} % false neighbours) neighbours separate "
        f"at {rate:.3f} +- {error:.3f} per iteration (chaos needs > {chaos_rate:g} and > twice the "
        f"error: {'yes' if diverging else 'no'})"
    )
    if len(raw) < ZERO_ONE_POINTS:
        kind = "chaotic" if diverging else "quasi-periodic"
        return Motion(kind, None, rate, distinct, f"{text}; too few points ({len(raw)}) for the 0-1 test")
    rest, q = skeleton_removed(x)
    k = zero_one_k(first_component(rest)[-ZERO_ONE_LONGEST:])
    chaos_k = k > ZERO_ONE_THRESHOLD
    text += (
        f"; 0-1 test K = {k:.2f}{f' without the period-{q} skeleton' if q > 1 else ''} "
        f"({'>' if chaos_k else '<='} {ZERO_ONE_THRESHOLD})"
    )
    if diverging and chaos_k:
        return Motion("chaotic", None, rate, distinct, text + ": both say chaos", zero_one_k=k)
    if not diverging and not chaos_k:
        return Motion("quasi-periodic", None, rate, distinct, text + ": both say regular", zero_one_k=k)
    return Motion(
        "quasi-periodic",
        None,
        rate,
        distinct,
        text + ": the tests disagree, so not called chaotic (see modelgen.analysis.lyapunov)",
        zero_one_k=k,
    )


def periodic_motion(samples, *, tol: float = 1e-6, max_period: int | None = None) -> Motion | None:
    """The cheap part of `classify_motion`: 'diverged' or 'period-n' (n up to max_period), else None
    (the sequence needs the full classification). Basin maps call it on every run."""
    _check_options(tol, max_period)
    raw = _as_sequence(samples)
    bad = np.nonzero(~np.all(np.isfinite(raw), axis=1))[0]
    if len(bad):
        first = int(bad[0])
        return Motion(
            "diverged",
            None,
            None,
            _distinct(raw[:first], tol),
            f"values not finite from iteration {first} on ({len(bad)} of {len(raw)} points)",
            diverged_at=first,
        )
    size = _size(raw)
    max_period = max(1, len(raw) // 2) if max_period is None else max_period
    for n in range(1, min(max_period, len(raw) - 1) + 1):
        head = min(8, len(raw) - n)
        if np.max(np.abs(raw[n : n + head] - raw[:head]) / size) > tol:
            continue  # the first pairs already differ: spare the rest
        if np.max(np.abs(raw[n:] - raw[:-n]) / size) <= tol:
            if _settles_shorter(raw, size, tol, n):
                return None  # a transient onto a shorter period: classify_motion says which
            return Motion("period-n", n, None, n, f"x[k+{n}] = x[k] to {tol:g} for all {len(raw) - n} pairs")
    return None


def _settles_shorter(raw: np.ndarray, size: np.ndarray, tol: float, n: int) -> bool:
    """Whether a record that repeats with period n settles, inside the record, onto a shorter
    period m: |x[k+m] - x[k]| <= tol over a tail of at least max(2m, 4, n) pairs (a whole period n,
    so that points which merely coincide now and then within the orbit do not count). Then n is not
    the minimal period: the record is a transient onto period m (its first pairs were over tol)."""
    for m in range(1, n):
        d = np.max(np.abs(raw[m:] - raw[:-m]) / size, axis=1)
        over = np.nonzero(d > tol)[0]
        tail = len(d) - (int(over[-1]) + 1 if len(over) else 0)
        if tail >= max(2 * m, 4, n):
            return True
    return False


NAMES = ("transient", "quasi-periodic", "chaotic", "diverged", "not settled")  # besides "period-<n>"


def motion_name(motion: Motion | str, period: int | None = None) -> str:
    """The motion as a user reads it: 'period-1', 'period-2', ..., or the class's own name.

    One vocabulary for every table, chart, Dataset and printout: a periodic motion is named by its
    period ('period-1'; 'period-n' with n > 1, as the regime chart's legend groups them, is then
    'period-2', 'period-3', ...), never by the internal kind 'period-n'. The other names are
    'transient' (still converging at the end of the record), 'quasi-periodic', 'chaotic',
    'diverged' and 'not settled' (a basin-map run that had not settled at its longest transient).

    Parameters
    ----------
    motion : Motion or str
        A Motion, or a kind ('period-n' needs `period`) or a name already ('period-3', 'chaotic').
    period : int, optional
        The period of a 'period-n' kind (a Motion carries its own).

    Returns
    -------
    str
        'period-<n>' for a periodic motion, else the class's name.

    Examples
    --------
    >>> from modelgen.analysis import classify_motion
    >>> from modelgen.analysis.motion import motion_name
    >>> motion_name(classify_motion([1.0] * 8)), motion_name(classify_motion([1.0, 2.0] * 8))
    ('period-1', 'period-2')
    >>> motion_name("period-n", 3), motion_name("chaotic"), motion_name("period-3")
    ('period-3', 'chaotic', 'period-3')
    """
    if isinstance(motion, Motion):
        motion, period = motion.kind, motion.period
    kind = str(motion)
    if kind == "period-n":
        if period is None or int(period) < 1:
            raise ModelgenError(f"motion_name: a 'period-n' motion needs its period (>= 1), not {period!r}")
        return f"period-{int(period)}"
    if kind in NAMES or (kind.startswith("period-") and kind[7:].isdigit() and int(kind[7:]) >= 1):
        return kind
    raise ModelgenError(
        f"motion_name: {kind!r} is no motion class: give 'period-n' with a period, 'period-<n>' or one of "
        + ", ".join(NAMES)
    )


UNSETTLED_FALL = np.log(2.0)  # the differences' envelope falling by this (in log) over a record


def unsettled(samples, *, tol: float = 1e-6, max_period: int | None = None) -> tuple[int, str] | None:
    """(n, evidence) if a record has not settled: for the smallest n, |x[k+n] - x[k]| is within
    tol only from some iteration on (it settled inside the record) or is still falling (its log
    envelope on a line, R^2 >= 0.9, falling by 2 or more, not ever faster); None if it settled
    (periodic throughout, or no difference falling). A weaker test than classify_motion's
    'transient' (which must also extrapolate when): its question is only whether to run on."""
    raw = _as_sequence(samples)
    if periodic_motion(raw, tol=tol, max_period=max_period) is not None:
        return None
    size = _size(raw)
    longest = len(raw) // 3 if max_period is None else min(max_period, len(raw) // 3)
    for n in range(1, longest + 1):
        d = np.max(np.abs(raw[n:] - raw[:-n]) / size, axis=1)
        over = np.nonzero(d > tol)[0]
        if len(over) == 0:
            continue  # periodic here too (periodic_motion looked no further than max_period)
        if len(d) - int(over[-1]) - 1 >= max(2 * n, 4):
            return (
                n,
                f"|x[k+{n}] - x[k]| <= {tol:g} only from iteration {int(over[-1]) + 1} on (of {len(raw)})",
            )
        quarter = max(1, len(d) // 4)
        if 2 * np.max(d[-quarter:]) >= np.max(d[:quarter]):
            continue  # not falling by 2: spare the fit
        decay = _geometric_decay(d)
        if (
            decay is not None
            and decay.rate > 0
            and decay.fit >= TRANSIENT_FIT
            and decay.drop >= UNSETTLED_FALL
            and not decay.accelerating
        ):
            return n, (
                f"|x[k+{n}] - x[k]| falls from {decay.at(0):.2g} to {decay.at(len(d) - 1):.2g} over the "
                f"record (R^2 {decay.fit:.2f}): still converging"
            )
    return None


def classify_motion(
    samples, *, tol: float = 1e-6, max_period: int | None = None, chaos_rate: float = 0.05
) -> Motion:
    """Classify a Poincaré sequence: shape (points,) for one coordinate or (points, coordinates).

    Periods are sought up to `max_period` (default: half the sequence, so that each is seen at
    least twice); `tol` is relative to each coordinate's largest magnitude; `chaos_rate` is the
    divergence per iteration above which neighbours are said to separate. Raises ModelgenError
    for input that is not a sequence of at least two points.

    Parameters
    ----------
    samples : array_like, shape (points,) or (points, coordinates)
        Poincaré points.
    tol, max_period, chaos_rate :
        As above.

    Returns
    -------
    Motion
        Its kind ('period-n', 'transient', 'quasi-periodic', 'chaotic', 'diverged'), period and the
        evidence that decided it.

    Examples
    --------
    >>> from modelgen.analysis import classify_motion
    >>> motion = classify_motion([1.0, 2.0] * 8)
    >>> motion.kind, motion.period
    ('period-n', 2)
    """
    _check_options(tol, max_period)
    check_positive("chaos_rate", chaos_rate, "(divergence per iteration)")
    raw = _as_sequence(samples)
    max_period = max(1, len(raw) // 2) if max_period is None else max_period
    found = periodic_motion(raw, tol=tol, max_period=max_period)
    if found is not None:
        return found
    size = _size(raw)
    distinct = _distinct(raw, tol)
    transient = _transient(raw, size, tol, max_period, distinct)
    if transient is not None:
        return transient
    return _regular_or_chaotic(raw, max_period, chaos_rate, distinct)
