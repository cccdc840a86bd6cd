"""Spectra of a steady state in mesh orders (f / f_m), and the amplitudes of mesh harmonics."""

from __future__ import annotations

import numpy as np
from scipy import fft


def spectrum(signal: np.ndarray, dt: float, mesh_frequency: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum of the signal's fluctuation; frequency in mesh orders.

    The mean is taken off and the amplitude scaled so that a sine of amplitude A at a frequency
    of the grid shows as A; the grid's step is 1 / (len(signal) dt f_m) mesh orders.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Samples at the constant step `dt` (a run's `samples` column, say).
    dt : float
        The time between samples.
    mesh_frequency : float
        The mesh frequency f_m, in the inverse of the unit of `dt` (`model.mesh_frequency(speed)`).

    Returns
    -------
    orders : ndarray, shape (n // 2 + 1,)
        The frequencies f / f_m, from 0.
    amplitude : ndarray, shape (n // 2 + 1,)
        The amplitude at each.

    Examples
    --------
    >>> import modelgen, numpy as np
    >>> from modelgen.analysis import spectrum
    >>> spur = modelgen.load_model(model="spur")  # in mesh at Omega = 1.3: one harmonic
    >>> r = modelgen.run(spur, 1.3, 0.1, transient_periods=200, record_periods=16, series_stride=1)
    >>> orders, amplitude = spectrum(r.samples[:, 2], r.sample_interval, spur.mesh_frequency(1.3))
    >>> float(orders[1]), float(orders[np.argmax(amplitude)]), round(float(amplitude.max()), 4)
    (0.0625, 1.0, 0.0285)
    """
    x = np.asarray(signal, dtype=float) - np.mean(signal)
    amplitude = 2.0 * np.abs(fft.rfft(x)) / len(x)
    return fft.rfftfreq(len(x), dt) / mesh_frequency, amplitude


def mesh_harmonics(signal: np.ndarray, dt: float, mesh_frequency: float, orders=range(1, 9)) -> np.ndarray:
    """Amplitude at each mesh order; exact when the signal spans whole mesh periods.

    Parameters
    ----------
    signal, dt, mesh_frequency :
        As for `spectrum`.
    orders : iterable of float
        The mesh orders, each read at the nearest frequency of `spectrum` (default 1 to 8).

    Returns
    -------
    ndarray
        The amplitude at each order, in the order of `orders`.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis import mesh_harmonics
    >>> spur = modelgen.load_model(model="spur")  # at Omega = 1.0 the teeth separate every period
    >>> r = modelgen.run(spur, 1.0, 0.1, transient_periods=300, record_periods=16, series_stride=1)
    >>> amplitudes = mesh_harmonics(r.samples[:, 2], r.sample_interval, spur.mesh_frequency(1.0), range(1, 5))
    >>> r.separation_periods, amplitudes.round(3).tolist()  # so the higher harmonics are not zero
    (16, [0.139, 0.004, 0.001, 0.0])
    """
    freq, amp = spectrum(signal, dt, mesh_frequency)
    return np.array([amp[int(np.argmin(np.abs(freq - k)))] for k in orders])
