"""Signal analysis of simulated time series: dominant frequency, damped-sine fits.

The fit compares the time-domain simulation with the linear model: a single least-damped
mode gives ``y(t) = A exp(sigma t) cos(2 pi f t + phase) + offset``, whose growth rate sigma
[1/s] and frequency f [Hz] are the real part and the imaginary part / (2 pi) of the
least-damped eigenvalue.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit

from wheelset_mj.errors import NumericalError


def dominant_frequency(time: np.ndarray, signal: np.ndarray) -> float | None:
    """Frequency [Hz] of the largest spectral peak of ``signal`` (mean removed), or None for a
    constant or too short signal. Zero-padded 4x, Hann window; uniform sampling assumed."""
    if time.size < 8:
        return None
    centred = signal - signal.mean()
    if not np.any(centred):
        return None
    dt = float(time[1] - time[0])
    n_fft = 1 << (4 * time.size - 1).bit_length()
    spectrum = np.abs(np.fft.rfft(centred * np.hanning(time.size), n=n_fft))
    freqs = np.fft.rfftfreq(n_fft, dt)
    return float(freqs[1 + int(np.argmax(spectrum[1:]))])


@dataclass(frozen=True)
class DampedSineFit:
    """``y = amplitude exp(growth_rate t) cos(2 pi frequency t + phase) + offset``."""

    growth_rate: float  # sigma [1/s], > 0 growing
    frequency: float  # f [Hz]
    amplitude: float  # [units of y] at t = t0 of the fitted window
    phase: float  # [rad]
    offset: float  # [units of y]
    relative_residual: float  # rms(residual) / rms(y - offset) [-]


def _model(t: np.ndarray, amp: float, sigma: float, omega: float, phase: float,
           offset: float) -> np.ndarray:
    return amp * np.exp(sigma * t) * np.cos(omega * t + phase) + offset


def fit_damped_sine(time: np.ndarray, signal: np.ndarray) -> DampedSineFit:
    """Least-squares damped-sine fit (scipy.optimize.curve_fit), started from the spectral
    peak and the log-decrement of the envelope. Raises ``NumericalError`` when it fails."""
    t = np.asarray(time, dtype=float) - float(time[0])
    y = np.asarray(signal, dtype=float)
    f0 = dominant_frequency(t, y)
    if f0 is None or f0 <= 0.0:
        raise NumericalError("damped-sine fit: the signal has no oscillation to fit")
    half = t.size // 2
    first, second = np.max(np.abs(y[:half] - y.mean())), np.max(np.abs(y[half:] - y.mean()))
    sigma0 = math.log(max(second, 1e-300) / max(first, 1e-300)) / max(t[half], 1e-12)
    amp0 = float(np.max(np.abs(y[: max(8, t.size // 10)] - y.mean()))) or float(np.std(y))
    best: tuple[float, np.ndarray] | None = None
    for phase0 in (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi):
        try:
            popt, _ = curve_fit(
                _model, t, y, p0=[amp0, sigma0, 2 * math.pi * f0, phase0, float(y.mean())],
                maxfev=20000,
            )
        except (RuntimeError, ValueError):
            continue
        residual = float(np.sqrt(np.mean((_model(t, *popt) - y) ** 2)))
        if best is None or residual < best[0]:
            best = (residual, popt)
    if best is None:
        raise NumericalError("damped-sine fit did not converge")
    residual, (amp, sigma, omega, phase, offset) = best
    if amp < 0:
        amp, phase = -amp, phase + math.pi
    if omega < 0:
        omega, phase = -omega, -phase
    scale = float(np.sqrt(np.mean((y - offset) ** 2))) or 1.0
    return DampedSineFit(
        growth_rate=float(sigma),
        frequency=float(omega / (2 * math.pi)),
        amplitude=float(amp),
        phase=float(math.remainder(phase, 2 * math.pi)),
        offset=float(offset),
        relative_residual=residual / scale,
    )
