"""Signal analysis of simulated time series: dominant frequency, damped-sine fits.

The fit compares the time-domain simulation with the linear model: a single least-damped
mode gives ``y(t) = A exp(sigma t) cos(2 pi f t + phase) + offset``, whose growth rate sigma
[1/s] and frequency f [Hz] are the real part and the imaginary part / (2 pi) of the
least-damped eigenvalue.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np
from scipy.optimize import curve_fit

from contact_plugin import ContactError
from wheelset_mj.errors import NumericalError


def dominant_frequency(
    time: np.ndarray, signal: np.ndarray, band: tuple[float, float] | None = None
) -> float | None:
    """Frequency [Hz] of the largest spectral peak of ``signal`` (mean removed), or None for a
    constant or too short signal. Zero-padded 4x, Hann window; uniform sampling assumed.
    ``band`` (lo, hi) [Hz]: the largest peak within it (None where no line falls inside)."""
    if time.size < 8:
        return None
    centred = signal - signal.mean()
    if not np.any(centred):
        return None
    dt = float(time[1] - time[0])
    n_fft = 1 << (4 * time.size - 1).bit_length()
    spectrum = np.abs(np.fft.rfft(centred * np.hanning(time.size), n=n_fft))
    freqs = np.fft.rfftfreq(n_fft, dt)
    if band is None:
        return float(freqs[1 + int(np.argmax(spectrum[1:]))])
    inside = np.flatnonzero((freqs >= band[0]) & (freqs <= band[1]) & (freqs > 0.0))
    if inside.size == 0:
        return None
    return float(freqs[inside[int(np.argmax(spectrum[inside]))]])


@dataclass(frozen=True)
class DampedSineFit:
    """``y = amplitude exp(growth_rate t) cos(2 pi frequency t + phase) + offset``."""

    growth_rate: float  # sigma [1/s], > 0 growing
    frequency: float  # f [Hz]
    amplitude: float  # [units of y] at t = t0 of the fitted window
    phase: float  # [rad]
    offset: float  # [units of y]
    relative_residual: float  # rms(residual) / rms(y - offset) [-]


def _model(
    t: np.ndarray, amp: float, sigma: float, omega: float, phase: float, offset: float
) -> np.ndarray:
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
                _model,
                t,
                y,
                p0=[amp0, sigma0, 2 * math.pi * f0, phase0, float(y.mean())],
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


# ---- limit-cycle detection ------------------------------------------------------------------


class OscillationKind(Enum):
    """What a run's oscillation does once its transient has settled (``classify_oscillation``)."""

    DECAYED = "decayed"  # the envelope fell below the absolute floor: back to centre
    DECAYING = "decaying"  # still above the floor, shrinking window after window towards 0
    LIMIT_CYCLE = "limit_cycle"  # the envelope is steady within the relative tolerance
    CONVERGING = "converging"  # shrinking window after window towards a nonzero limit cycle
    GROWING = "growing"  # the envelope grows window after window (not yet saturated)
    IRREGULAR = "irregular"  # none of the above (beating, chaotic, or too short to tell)

    @property
    def hunting(self) -> bool:
        """True if the run does not return to centre (limit cycle, growing or irregular)."""
        return self not in (OscillationKind.DECAYED, OscillationKind.DECAYING)


@dataclass(frozen=True)
class Oscillation:
    """The settled oscillation of a signal (``classify_oscillation``)."""

    kind: OscillationKind
    amplitude: float  # peak |y| of the last window [units of y]; 0 for decayed / decaying
    frequency: float | None  # dominant frequency of the settled part [Hz]; None if decayed
    envelope: tuple[float, ...]  # peak |y| of each window after the settling time
    relative_change: float  # max(max |e_k+1 - e_k|, |e_last - e_first|) / e_last [-]
    limit: float | None = None  # Aitken extrapolation of a shrinking envelope [units of y]


def classify_oscillation(
    time: np.ndarray,
    signal: np.ndarray,
    settle_time: float,
    windows: int = 4,
    relative_tolerance: float = 0.02,
    floor: float = 1.0e-5,
) -> Oscillation:
    """Limit cycle, decay to centre, or growth, of ``signal`` (e.g. the lateral v [m]) about 0.

    Criterion (the settled part is ``time >= time[0] + settle_time``, split into ``windows``
    equal windows, each of which should hold several periods; ``e_k`` = peak |y| in window k):

    - ``e_last < floor`` (absolute, units of y; default 10 um for v): DECAYED, amplitude 0;
    - ``max(max_k |e_k+1 - e_k|, |e_last - e_first|) / e_last < relative_tolerance``:
      LIMIT_CYCLE, amplitude e_last (the growth-rate resolution is about
      ``relative_tolerance / settled duration`` [1/s]: a mode this close to neutral is
      reported as a limit cycle);
    - every ``e_k+1 < e_k``: the limit of the envelope is extrapolated from the last three
      windows (Aitken's delta-squared: ``e_inf = e3 - (e3 - e2)^2 / (e3 - 2 e2 + e1)``, which
      is exactly 0 for a geometric decay ``e_k = A q^k``); ``e_inf < CENTRE_FRACTION e_last``
      (or decrements that do not shrink): DECAYING (it returns to centre, only slowly),
      amplitude 0; otherwise CONVERGING (onto a limit cycle from above), amplitude e_last;
    - every ``e_k+1 > e_k``: GROWING, amplitude e_last;
    - otherwise IRREGULAR, amplitude e_last.

    The frequency is ``dominant_frequency`` of the settled part (None when decayed). Raises
    ``NumericalError`` unless the settled part has at least 8 samples per window.
    """
    t = np.asarray(time, dtype=float)
    y = np.asarray(signal, dtype=float)
    if windows < 2:
        raise NumericalError(f"classify_oscillation: windows must be >= 2, got {windows}")
    settled = t >= t[0] + settle_time if t.size else np.zeros(0, dtype=bool)
    ts, ys = t[settled], y[settled]
    if ts.size < 8 * windows:
        raise NumericalError(
            f"classify_oscillation: {ts.size} samples after settle_time = {settle_time:g} s; "
            f"need >= {8 * windows} (a longer run or a shorter settle_time)"
        )
    chunks = np.array_split(np.abs(ys), windows)
    envelope = tuple(float(np.max(c)) for c in chunks)
    last = envelope[-1]
    steps = np.diff(np.asarray(envelope))
    spread = max(float(np.max(np.abs(steps))), abs(last - envelope[0]))
    change = spread / last if last > 0.0 else math.inf
    if last < floor:
        return Oscillation(OscillationKind.DECAYED, 0.0, None, envelope, change)
    frequency = dominant_frequency(ts, ys)
    if change < relative_tolerance:
        kind, amplitude = OscillationKind.LIMIT_CYCLE, last
    elif np.all(steps < 0.0):
        limit = _aitken_limit(envelope[-3:]) if len(envelope) >= 3 else 0.0
        if limit < CENTRE_FRACTION * last:
            return Oscillation(OscillationKind.DECAYING, 0.0, frequency, envelope, change, limit)
        return Oscillation(OscillationKind.CONVERGING, last, frequency, envelope, change, limit)
    elif np.all(steps > 0.0):
        kind, amplitude = OscillationKind.GROWING, last
    else:
        kind, amplitude = OscillationKind.IRREGULAR, last
    return Oscillation(kind, amplitude, frequency, envelope, change)


CENTRE_FRACTION = 0.25  # [-] an extrapolated envelope limit below this x e_last: to centre


def _aitken_limit(e: tuple[float, ...]) -> float:
    """Aitken delta-squared limit of three decreasing values; 0 if the decrements do not shrink
    (geometric or faster decay)."""
    e1, e2, e3 = e
    curvature = e3 - 2.0 * e2 + e1
    if curvature <= 0.0:
        return 0.0
    return max(0.0, e3 - (e3 - e2) ** 2 / curvature)


def peak_envelope(time: np.ndarray, signal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] and values of the local maxima of |signal| (one per half period of an
    oscillation about 0): the envelope of a slowly varying oscillation, e.g. during a ramp."""
    t = np.asarray(time, dtype=float)
    a = np.abs(np.asarray(signal, dtype=float))
    if a.size < 3:
        return np.zeros(0), np.zeros(0)
    inner = (a[1:-1] >= a[:-2]) & (a[1:-1] > a[2:])
    idx = np.flatnonzero(inner) + 1
    return t[idx], a[idx]


@dataclass(frozen=True)
class RunFrequency:
    """The oscillation a run summary reports, and how it was found."""

    frequency: float | None  # [Hz]
    growth_rate: float | None  # sigma [1/s] (damped-sine fit only)
    method: str  # "damped-sine fit" | "limit cycle" | "spectral peak" | "none"


FIT_RESIDUAL_LIMIT = 0.2  # relative rms residual below which a damped-sine fit is believed [-]


def run_frequency(time: np.ndarray, signal: np.ndarray) -> RunFrequency:
    """The frequency a run's summary states: the damped-sine fit over the run after its first
    10 % (transient from the initial kick) when it fits (relative residual below
    ``FIT_RESIDUAL_LIMIT``), else the limit cycle's frequency of the settled half
    (``classify_oscillation``), else the spectral peak of the mean-free signal."""
    t = np.asarray(time, dtype=float)
    y = np.asarray(signal, dtype=float)
    if t.size < 16 or not np.all(np.isfinite(y)):
        return RunFrequency(None, None, "none")
    start = t.size // 10
    try:
        fit = fit_damped_sine(t[start:], y[start:])
        if fit.relative_residual < FIT_RESIDUAL_LIMIT and fit.frequency > 0.0:
            return RunFrequency(fit.frequency, fit.growth_rate, "damped-sine fit")
    except NumericalError:
        pass
    try:
        osc = classify_oscillation(t, y, settle_time=0.5 * float(t[-1] - t[0]))
        if osc.kind is OscillationKind.LIMIT_CYCLE and osc.frequency is not None:
            return RunFrequency(osc.frequency, None, "limit cycle")
    except ContactError:  # too few samples to tell
        pass
    peak = dominant_frequency(t, y - float(np.mean(y)))
    return RunFrequency(peak, None, "spectral peak" if peak is not None else "none")
