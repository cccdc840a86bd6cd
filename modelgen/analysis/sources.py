"""Which resonance a phenomenon comes from, read off the response itself.

A crossing near in speed on the Campbell diagram is no evidence: the mesh harmonic that carries the
response must meet the mode. So the source at a speed is the largest dominant harmonic of the
in-contact linear steady state (`dynamic_factor.steady_state`, the unloading ratio's solution) whose
frequency n f_m lies within `NEAR_MODE` of a natural frequency of a mode with mesh strain
(`resonance.modes`), printed with the amplitudes of every harmonic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from modelgen.analysis.dynamic_factor import steady_state
from modelgen.analysis.resonance import Mode, campbell_orders, modes
from modelgen.runtime import Model
from modelgen.value_rules import check_integer

NEAR_MODE = 0.10  # a harmonic within 10 % of a natural frequency meets that mode
DOMINANT = 0.25  # a source harmonic carries at least this share of the largest harmonic's amplitude


@dataclass(frozen=True)
class ResponseSource:
    """Which resonance a response at one speed comes from, read off the response itself: the
    largest mesh harmonic of the in-contact steady state that meets a mode (n f_m within
    `NEAR_MODE` of f_i) and is dominant (at least `DOMINANT` of the largest), beside the amplitudes
    of all harmonics."""

    speed: float
    amplitudes: np.ndarray  # of mesh orders 1 .. len, of the mesh deflection (m, or the model's unit)
    order: int | None  # n of the source harmonic; None: no dominant harmonic meets a mode
    mode: int | None  # the mode it meets
    mode_frequency: float  # f_i (nan if none)
    detuning: float  # n f_m / f_i - 1 at `speed` (nan if none)
    crossing_speed: float  # the speed of the Campbell crossing n f_m = f_i (nan if none)

    def ranked(self) -> list[tuple[int, float]]:
        """(order, amplitude) of every harmonic, largest first."""
        return sorted(((n + 1, float(a)) for n, a in enumerate(self.amplitudes)), key=lambda t: -t[1])


def response_source(
    model: Model,
    speed: float,
    load: float,
    *,
    found: tuple[Mode, ...] | None = None,
    orders: int | None = None,
    near: float = NEAR_MODE,
    dominant: float = DOMINANT,
) -> ResponseSource:
    """The resonance a phenomenon at `speed` comes from, attributed from the response: the mesh
    harmonics of the linear steady state in contact (the dynamic factor's solution,
    `dynamic_factor.steady_state`) there, and, of the dominant ones (at least `dominant` of the
    largest) whose frequency n f_m lies within `near` of a natural frequency of a mode with mesh
    strain, the largest. A crossing near in speed is no evidence: the harmonic must carry the
    response.

    Parameters
    ----------
    model, load :
        As for `run`.
    speed : float
        The phenomenon's speed, in the model's unit.
    found : tuple of Mode, optional
        `modes(model)`, if computed already.
    orders : int, optional
        Mesh orders measured (default: `campbell_orders(model)`, at least 10).
    near : float
        Relative detuning ``abs(n f_m / f_i - 1)`` within which a harmonic meets mode i.
    dominant : float
        The share of the largest harmonic's amplitude a source harmonic must carry at least.

    Returns
    -------
    ResponseSource
        The harmonic amplitudes and the source order, mode, detuning and crossing speed.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.sources import response_source
    >>> spur = modelgen.load_model(model="spur")  # one mode, at Omega = 1
    >>> source = response_source(spur, 0.95, 0.1, orders=3)
    >>> source.order, source.mode, round(source.detuning, 3), round(source.crossing_speed, 6)
    (1, 1, -0.05, 1.0)
    """
    (out,) = response_sources(model, [speed], load, found=found, orders=orders, near=near, dominant=dominant)
    return out


def response_sources(
    model: Model,
    speeds,
    load: float,
    *,
    found: tuple[Mode, ...] | None = None,
    orders: int | None = None,
    near: float = NEAR_MODE,
    dominant: float = DOMINANT,
) -> tuple[ResponseSource, ...]:
    """`response_source` at several speeds at once (the steady states of speeds that share a step
    count share one integration), in the order given.

    Parameters
    ----------
    model, load, found, orders, near, dominant :
        As for `response_source`.
    speeds : sequence of float
        The phenomena's speeds, in the model's unit.

    Returns
    -------
    tuple of ResponseSource
        One per speed, in the order of `speeds`.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.sources import response_sources
    >>> spur = modelgen.load_model(model="spur")
    >>> [(s.speed, s.order) for s in response_sources(spur, [1.3, 0.95], 0.1, orders=3)]
    [(1.3, None), (0.95, 1)]
    """
    found = modes(model) if found is None else found
    count = max(campbell_orders(model), 10) if orders is None else check_integer("orders", orders, 1)
    wanted = [float(s) for s in np.asarray(speeds, dtype=float).reshape(-1)]
    states = {state.speed: state for state in steady_state(model, wanted, load)}
    live = [
        m
        for m in found
        if m.frequency > 0 and not math.isnan(m.mesh_participation) and m.mesh_participation > 1e-9
    ]
    out = []
    for speed in wanted:
        amplitudes = states[speed].harmonics(count)
        f_m = model.mesh_frequency(speed)
        best = None
        for n in np.argsort(-amplitudes) + 1:
            if not live or amplitudes[n - 1] <= 0 or amplitudes[n - 1] < dominant * amplitudes.max():
                break
            m = min(live, key=lambda m: abs(n * f_m / m.frequency - 1.0))
            if abs(n * f_m / m.frequency - 1.0) <= near:
                best = (int(n), m)
                break
        if best is None:
            out.append(ResponseSource(speed, amplitudes, None, None, math.nan, math.nan, math.nan))
            continue
        n, m = best
        out.append(
            ResponseSource(
                speed,
                amplitudes,
                n,
                m.number,
                m.frequency,
                n * f_m / m.frequency - 1.0,
                m.frequency / (n * model.frequency_per_speed),
            )
        )
    return tuple(out)
