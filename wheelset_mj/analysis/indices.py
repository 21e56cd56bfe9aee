"""Railway indices of a run: Y, Q, Y/Q, sum Y, T-gamma; the Nadal and Prud'homme limits and the
EN 14363 stability criterion.

Frames and signs (the track frame: x forward, y left, z up; wheel 0 the right wheel at
y = -a0, wheel 1 the left at y = +a0; ``Wheel``):

- ``lateral_force`` F_y [N]: the lateral (y) component, in the track frame, of the force of the
  support on the wheel: the contact force of the per-wheel record
  (``contact_plugin.component.forces.WheelOut.FX`` .. ``FX + 2``, world = track frame, on the
  wheel) plus, with the flange on, the dicone's lateral flange spring force
  (``contact_plugin.component.forces.flange_force``: ``-k_f (|v| - clearance) sign(v)`` on the
  wheelset centre) attributed to the flanging wheel: the right wheel when the spring pushes
  towards +y (the wheelset has moved right, v < 0), the left one when it pushes towards -y.
  The flange spring is purely lateral: it adds nothing to Q.
- ``guiding_force`` Y [N] per wheel: F_y counted positive towards the track centre (the sense
  in which the rail pushes a flange that presses on it): Y_right = +F_y,right,
  Y_left = -F_y,left. The derailment quotient Y/Q uses this Y.
- ``vertical_force`` Q [N] per wheel: F_z, positive upwards (the wheel load carried).
- ``sum_y`` (sum Y) [N] per axle: F_y,right + F_y,left, the lateral force of the track on the
  axle along +y (its opposite is the track-shifting force of the axle on the track).
- ``t_gamma`` [N] per wheel: the creep work per distance rolled,
  T gamma = -(Tx vx + Ty vy), with the creep forces on the wheel and the creepages
  (wheel - support) / V of the contact frame (``WheelOut.TX``, ``TY``, ``VX``, ``VY``); >= 0
  for a dissipative creep law. The spin moment's share (Mz phi_s) is not included.

Assessment quantities (EN 14363:2016, 7.5, the same as UIC 518): Y/Q and sum Y are judged as
sliding means over ``SLIDING_MEAN_LENGTH`` = 2 m of running (``sliding_mean``: the mean of the
samples in [s, s + 2 m) for every sample s from which a whole window fits), not as
instantaneous values; the summary gives the maxima of both, under names that say which
(``y_over_q_max`` and ``sum_y_max`` the 2 m means, ``*_instantaneous_max`` the samples).

Limits:

- Nadal (1908), the flange-climbing limit of a single wheel, e.g. Iwnicki (ed.), *Handbook of
  Railway Vehicle Dynamics*, CRC 2006, ch. 8: (Y/Q)_lim = (tan beta - mu) / (1 + mu tan beta),
  beta the flange angle, mu the wheel-rail friction coefficient. The summary gives it only
  where there is a flange angle: a profile parameter set's wheel (``flange_angle_of``: the
  steepest slope of the flange face, 70.0 deg for the shipped S1002, the standard's 70 deg) or
  one passed by the caller; the dicone has none (``nadal_limit`` None, ``nadal_reason`` says
  why).
- Prud'homme (1970), the track-shifting limit for sum Y, as adopted in UIC 518 and EN 14363:
  (sum Y)_lim = 10 kN + P / 3, P the static axle load in kN (here m g + extra_axle_load).
- EN 14363:2016 (running stability, normal measuring method; the same as UIC 518): sum Y
  band-pass filtered about the instability frequency f0 (f0 +- 2 Hz), its rms over a sliding
  window of 100 m of running, advanced in steps of 10 m; the criterion is
  (sum Y)_rms <= (sum Y)_rms,lim = (10 kN + 2 Q0 / 3) / 2, 2 Q0 the static axle load (half the
  Prud'homme limit). The filter and the sliding rms are listed in the assessment-quantity
  table of the GENSYS course notes "Acceptance test according to UIC 518 and EN 14363"
  (gensys.se/course/UIC518_tests.html); the 100 m window, the 10 m step and the limit are the
  standard's (EN 14363:2016, 7.6; not quoted verbatim here). The filter is a 4th-order
  Butterworth band-pass applied forwards and backwards (zero phase; the standard does not fix
  the filter's order). Which frequency is f0 (the user's, the linear model's least-damped
  hunting mode on an excited run, or the lateral displacement's spectral peak) is
  ``wheelset_mj.analysis.en14363_band``'s rule.

  On a bare wheelset (no bogie: the suspension is tied to the ground) the criterion measures
  inertia: Newton's lateral law gives sum Y = m v'' + k_y v + c_y v', so a limit cycle of
  amplitude A at f0 has (sum Y)_rms ~ |m (2 pi f0)^2 - k_y| A / sqrt 2, while the limit grows
  with the static load only. For the paper's wheelset (1618 kg, 7645 N limit) a run hunting on
  the flange with FASTSIM passes at 550 km/h and fails from 575 km/h
  (tests/wheelset_mj/analysis/test_en14363_hunting.py). An added axle load raises the limit by
  P/6 and also the creep forces that drive the cycle into the flange spring: with 107.9 kN
  added, the run passes at 400 km/h (linear law; 6.8 kN against 25.6 kN) and fails at
  600 km/h (FASTSIM; 31.5 kN, the cycle at 15.8 mm and 7.7 Hz).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum
from typing import TYPE_CHECKING, Any

import numpy as np

from contact_plugin import N_CONTACT, ContactParam, WheelOut, flange_force
from wheelset_mj.config.params import Params
from wheelset_mj.errors import ParameterError, ScenarioError

if TYPE_CHECKING:
    from wheelset_mj.analysis.en14363_band import BandCentre, BandRule

NADAL_FLANGE_ANGLE = math.radians(70.0)  # beta [rad] of the S1002 flange (EN 13715), for reference
SLIDING_MEAN_LENGTH = 2.0  # [m of running] of the Y/Q and sum Y sliding means (EN 14363 7.5)
PRUDHOMME_CONSTANT = 10e3  # [N]
EN14363_WINDOW = 100.0  # sliding window [m of running]
EN14363_STEP = 10.0  # window step [m]
EN14363_HALF_BAND = 2.0  # band-pass f0 +- 2 Hz
EN14363_FILTER_ORDER = 4  # Butterworth order of each half (band-pass order 8)
MIN_BAND_EDGE = 0.1  # [Hz] lowest lower band edge (f0 < 2.1 Hz: the band starts here)


class Wheel(IntEnum):
    """Wheel index of the per-wheel arrays."""

    RIGHT = 0  # y = -a0
    LEFT = 1  # y = +a0


@dataclass(frozen=True)
class WheelIndices:
    """Per-sample forces and indices of one run; (n, 2) arrays indexed by ``Wheel``."""

    time: np.ndarray  # [s]
    lateral_force: np.ndarray  # F_y [N], track frame, support on wheel, flange spring included
    flange_force: np.ndarray  # (n,) the flange spring's lateral force on the wheelset [N]
    guiding_force: np.ndarray  # Y [N], positive towards the track centre
    vertical_force: np.ndarray  # Q [N], positive up
    sum_y: np.ndarray  # (n,) F_y,right + F_y,left [N]
    y_over_q: np.ndarray  # Y / Q [-], NaN where Q <= 0 (wheel lifted)
    t_gamma: np.ndarray  # -(Tx vx + Ty vy) [N]
    speed: float  # V [m/s] (distance run = V t)
    lateral: np.ndarray  # (n,) v [m], the wheelset's lateral displacement


@dataclass(frozen=True)
class StabilityCriterion:
    """EN 14363's running-stability criterion on sum Y."""

    frequency: float  # f0 [Hz], centre of the band-pass
    band: tuple[float, float]  # filter band [Hz]
    window_start: np.ndarray  # distance at each window's start [m]
    sliding_rms: np.ndarray  # rms of the filtered sum Y over each window [N]
    limit: float  # (10 kN + P/3) / 2 [N]

    @property
    def rms_max(self) -> float | None:
        """Largest sliding rms [N] (None when the run covers less than one window)."""
        return float(self.sliding_rms.max()) if self.sliding_rms.size else None

    @property
    def passed(self) -> bool | None:
        """rms_max <= limit (None without a window)."""
        m = self.rms_max
        return None if m is None else m <= self.limit

    @property
    def margin(self) -> float | None:
        """limit - rms_max [N] (> 0: passes)."""
        m = self.rms_max
        return None if m is None else self.limit - m


def _flange_contact(params: Params, flange: bool) -> np.ndarray:
    """The contact-settings slots ``flange_force`` reads (``ContactParam``)."""
    contact = np.zeros(N_CONTACT)
    contact[ContactParam.FLANGE_ON] = 1.0 if flange else 0.0
    contact[ContactParam.FLANGE_CLEARANCE] = params.flange.clearance
    contact[ContactParam.FLANGE_STIFFNESS] = params.flange.stiffness
    return contact


def indices_from_record(
    time: np.ndarray,
    lateral: np.ndarray,
    record: np.ndarray,
    params: Params,
    speed: float,
    flange: bool = True,
) -> WheelIndices:
    """Y, Q, sum Y, Y/Q and T-gamma at every sample (module docstring for frames and signs).

    time (n,) [s]; lateral v (n,) [m] (the wheelset's lateral displacement, for the flange
    spring); record (n, 2, N_WHEEL_OUTPUTS), the per-wheel contact record
    (``Simulation.samples.wheels[:n]``); speed V [m/s]; flange: whether the run had the flange
    spring on (``Simulation(..., flange=True)``, the default).
    """
    record = np.asarray(record, dtype=np.float64)
    n = np.asarray(time).size
    if record.ndim != 3 or record.shape[:2] != (n, 2) or record.shape[2] <= WheelOut.FX + 2:
        raise ScenarioError(
            f"record must be the per-wheel contact record of shape ({n}, 2, K) with the force "
            f"vector (WheelOut.FX), got shape {record.shape}; pass Simulation.samples.wheels[:n]"
        )
    lat = np.asarray(lateral, dtype=np.float64)
    contact = _flange_contact(params, flange)
    f_flange = np.zeros(lat.size)
    if flange:  # flange_force is 0 inside the clearance: evaluate it only beyond
        for k in np.flatnonzero(np.abs(lat) > params.flange.clearance):
            f_flange[k] = flange_force(float(lat[k]), contact)
    fy = record[:, :, WheelOut.FX + 1].copy()
    fy[:, Wheel.RIGHT] += np.where(f_flange > 0.0, f_flange, 0.0)
    fy[:, Wheel.LEFT] += np.where(f_flange < 0.0, f_flange, 0.0)
    q = record[:, :, WheelOut.FX + 2].copy()
    y = fy * np.array([1.0, -1.0])
    with np.errstate(divide="ignore", invalid="ignore"):
        y_over_q = np.where(q > 0.0, y / np.where(q > 0.0, q, 1.0), np.nan)
    t_gamma = -(
        record[:, :, WheelOut.TX] * record[:, :, WheelOut.VX]
        + record[:, :, WheelOut.TY] * record[:, :, WheelOut.VY]
    )
    return WheelIndices(
        time=np.asarray(time, dtype=np.float64),
        lateral_force=fy,
        flange_force=f_flange,
        guiding_force=y,
        vertical_force=q,
        sum_y=fy.sum(axis=1),
        y_over_q=y_over_q,
        t_gamma=t_gamma,
        speed=float(speed),
        lateral=lat,
    )


def nadal_limit(flange_angle: float, friction_coefficient: float) -> float:
    """Nadal's limit (Y/Q)_lim = (tan beta - mu) / (1 + mu tan beta) [-].

    flange_angle beta [rad] in (0, pi/2), friction_coefficient mu [-] >= 0 (module docstring).
    """
    beta, mu = float(flange_angle), float(friction_coefficient)
    if not (math.isfinite(beta) and 0.0 < beta < 0.5 * math.pi):
        raise ParameterError(f"flange_angle must be in (0, pi/2) rad, got {flange_angle!r}")
    if not (math.isfinite(mu) and mu >= 0.0):
        raise ParameterError(f"friction_coefficient must be >= 0, got {friction_coefficient!r}")
    t = math.tan(beta)
    return (t - mu) / (1.0 + mu * t)


def prudhomme_limit(axle_load: float) -> float:
    """Prud'homme's limit (sum Y)_lim = 10 kN + P/3 [N], P the static axle load [N] >= 0."""
    if not (math.isfinite(axle_load) and axle_load >= 0.0):
        raise ParameterError(f"axle_load must be a finite load >= 0 [N], got {axle_load!r}")
    return PRUDHOMME_CONSTANT + float(axle_load) / 3.0


def en14363_limit(axle_load: float) -> float:
    """EN 14363's (sum Y)_rms,lim = (10 kN + 2 Q0 / 3) / 2 [N], 2 Q0 = ``axle_load`` [N]."""
    return 0.5 * prudhomme_limit(axle_load)


def band_pass(signal: np.ndarray, sample_rate: float, band: tuple[float, float]) -> np.ndarray:
    """Zero-phase Butterworth band-pass (order ``EN14363_FILTER_ORDER`` per edge) of a uniformly
    sampled ``signal`` at ``sample_rate`` [Hz] over ``band`` [Hz] (upper edge clipped below
    Nyquist)."""
    from scipy.signal import butter, sosfiltfilt

    low, high = band
    high = min(high, 0.45 * sample_rate)
    if not 0.0 < low < high:
        raise ScenarioError(
            f"band-pass {band} Hz is empty at a sample rate of {sample_rate:g} Hz; "
            "sample the run faster"
        )
    sos = butter(EN14363_FILTER_ORDER, [low, high], btype="bandpass", fs=sample_rate, output="sos")
    x = np.asarray(signal, dtype=np.float64)
    # scipy's default edge padding (3 (2 sections + 1) samples), shortened for a short run
    padlen = min(3 * (2 * len(sos) + 1), max(x.size - 1, 0))
    return np.asarray(sosfiltfilt(sos, x, padlen=padlen))


def sliding_rms(
    signal: np.ndarray, distance: np.ndarray, window: float, step: float
) -> tuple[np.ndarray, np.ndarray]:
    """rms of ``signal`` over windows of ``window`` [m] of ``distance`` (n,) [m, increasing,
    uniform], starting at 0, step, 2 step, ... while a whole window fits; returns (starts [m],
    rms [signal's unit]). Each sample stands for the interval up to the next one, so n samples
    spaced ds cover n ds; a window [s0, s0 + window) holds the samples inside it."""
    x = np.asarray(signal, dtype=np.float64)
    s = np.asarray(distance, dtype=np.float64) - float(distance[0])
    if s.size < 2:
        return np.array([]), np.array([])
    covered = s[-1] + s[-1] / (s.size - 1)
    tol = 1e-9 * max(1.0, covered)
    starts = (
        np.arange(0.0, covered - window + tol, step) if covered >= window - tol else np.array([])
    )
    cum = np.concatenate([[0.0], np.cumsum(x * x)])
    rms = np.empty(starts.size)
    for k, s0 in enumerate(starts):
        i0 = int(np.searchsorted(s, s0 - tol))
        i1 = int(np.searchsorted(s, s0 + window - tol))  # samples in [s0, s0 + window)
        rms[k] = math.sqrt((cum[i1] - cum[i0]) / max(1, i1 - i0))
    return starts, rms


def sliding_mean(signal: np.ndarray, distance: np.ndarray, length: float) -> np.ndarray:
    """Means of ``signal`` (n,) over [s_i, s_i + ``length``) of ``distance`` (n,) [m,
    increasing, uniform], one for every sample i from which a whole window fits in the run
    (each sample stands for the interval up to the next, as in ``sliding_rms``); empty when
    the run is shorter than one window. A window holding a NaN (a lifted wheel's Y/Q) is NaN."""
    x = np.asarray(signal, dtype=np.float64)
    s = np.asarray(distance, dtype=np.float64) - float(distance[0])
    if s.size < 2:
        return np.array([])
    covered = s[-1] + s[-1] / (s.size - 1)
    tol = 1e-9 * max(1.0, covered)
    ends = np.searchsorted(s, s + length - tol)  # samples in [s_i, s_i + length)
    fits = s + length <= covered + tol
    cum = np.concatenate([[0.0], np.cumsum(x)])
    starts = np.flatnonzero(fits)
    counts = ends[starts] - starts
    return (cum[ends[starts]] - cum[starts]) / np.maximum(counts, 1)


def en14363_criterion(
    time: np.ndarray,
    sum_y: np.ndarray,
    speed: float,
    axle_load: float,
    frequency: float | None = None,
) -> StabilityCriterion:
    """EN 14363's stability criterion on ``sum_y`` (n,) [N] sampled at ``time`` (n,) [s]
    (uniform), running at ``speed`` V [m/s] (distance V t), static axle load [N].

    ``frequency`` f0 [Hz]: the band's centre; default the spectral peak of sum Y
    (``wheelset_mj.analysis.signals.dominant_frequency``). The band is
    [max(f0 - 2, 0.1), f0 + 2] Hz.
    """
    from wheelset_mj.analysis.signals import dominant_frequency

    t = np.asarray(time, dtype=np.float64)
    if t.size < 8:
        raise ScenarioError(f"the run has {t.size} samples; the EN 14363 criterion needs >= 8")
    rate = (t.size - 1) / (t[-1] - t[0])
    f0 = frequency if frequency is not None else dominant_frequency(t, np.asarray(sum_y))
    if f0 is None or not math.isfinite(f0) or f0 <= 0.0:
        f0 = EN14363_HALF_BAND + MIN_BAND_EDGE  # a constant signal: any band gives rms 0
    band = (max(f0 - EN14363_HALF_BAND, MIN_BAND_EDGE), f0 + EN14363_HALF_BAND)
    filtered = band_pass(np.asarray(sum_y), rate, band)
    starts, rms = sliding_rms(filtered, speed * (t - t[0]), EN14363_WINDOW, EN14363_STEP)
    return StabilityCriterion(float(f0), band, starts, rms, en14363_limit(axle_load))


def _max_abs(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(np.max(np.abs(finite))) if finite.size else math.nan


def flange_angle_of(params: Params) -> float | None:
    """The flange angle beta [rad] of ``params``'s wheel: the steepest slope of the flange face
    of its wheel profile (``[profiles]``; points read by ``contact_plugin.read_profile``, the
    flange on the -y side where the radius grows towards it), or None for the dicone, which
    has no flange."""
    if params.profiles is None:
        return None
    from contact_plugin import ProfileKind, read_profile
    from wheelset_mj.sim.profile_contact import resolve_profile

    wheel_file = resolve_profile(params.profiles.wheel_profile, params.source)
    wheel = read_profile(wheel_file, kind=ProfileKind.WHEEL)
    slope = -np.diff(wheel.z) / np.diff(wheel.y)  # d(radius)/d(-y): up the flange face
    face = slope[0.5 * (wheel.y[1:] + wheel.y[:-1]) < 0.0]
    return float(math.atan(face.max())) if face.size and face.max() > 0.0 else None


def _window_max(values: np.ndarray) -> float | None:
    finite = values[np.isfinite(values)]
    return float(np.max(np.abs(finite))) if finite.size else None


def indices_summary(
    idx: WheelIndices,
    params: Params,
    flange_angle: float | None = None,
    rule: BandRule | None = None,
) -> dict[str, Any]:
    """The JSON summary (keys of ``summary_indices``) from per-sample indices.

    ``flange_angle`` beta [rad] for Nadal's limit; default the wheel profile's
    (``flange_angle_of``; None for the dicone: no Nadal limit, ``nadal_reason`` says why).
    The EN 14363 band's centre f0 follows ``rule`` (``en14363_band.band_centre``; default a
    run without excitation: the spectral peak of the lateral displacement v,
    ``wheelset_mj.analysis.signals.dominant_frequency``, not of sum Y, whose flange impacts put
    its peak on a harmonic); ``en14363_frequency_source`` and ``en14363_frequency_note`` say
    which, beside both candidates.
    """
    from wheelset_mj.analysis.en14363_band import BandRule, band_centre

    axle_load = params.axle_load
    distance = idx.speed * (idx.time - idx.time[0]) if idx.time.size else idx.time
    covered = (
        float(distance[-1]) * idx.time.size / max(idx.time.size - 1, 1) if idx.time.size else 0.0
    )
    criterion: StabilityCriterion | None = None
    centre = None
    en_reason: str | None = None
    if idx.time.size >= 8 and covered >= EN14363_WINDOW:
        centre = band_centre(rule or BandRule(), idx.time, idx.lateral)
        criterion = en14363_criterion(idx.time, idx.sum_y, idx.speed, axle_load, centre.frequency)
    else:
        en_reason = (
            f"the run covers {covered:.4g} m ({idx.time.size} samples), less than one "
            f"{EN14363_WINDOW:g} m window of the EN 14363 stability criterion (7.6); run at "
            f"least {EN14363_WINDOW / idx.speed:.4g} s at {idx.speed:g} m/s"
        )
    means_q = [sliding_mean(idx.y_over_q[:, j], distance, SLIDING_MEAN_LENGTH) for j in Wheel]
    means_sum = sliding_mean(idx.sum_y, distance, SLIDING_MEAN_LENGTH)
    mean_reason = None
    if means_sum.size == 0:
        mean_reason = (
            f"the run covers {covered:.4g} m, less than the {SLIDING_MEAN_LENGTH:g} m of the "
            "Y/Q and sum Y sliding means (EN 14363 7.5)"
        )
    beta = flange_angle if flange_angle is not None else flange_angle_of(params)
    mu = params.material.friction_coefficient
    return {
        "sliding_mean_length": SLIDING_MEAN_LENGTH,
        "y_over_q_max": [_window_max(m) for m in means_q],
        "sum_y_max": _window_max(means_sum),
        "sliding_mean_reason": mean_reason,
        "y_over_q_instantaneous_max": [_max_abs(idx.y_over_q[:, j]) for j in Wheel],
        "sum_y_instantaneous_max": _max_abs(idx.sum_y),
        "nadal_limit": None if beta is None else nadal_limit(beta, mu),
        "nadal_flange_angle_deg": None if beta is None else math.degrees(beta),
        "nadal_reason": None
        if beta is not None
        else "the dicone wheel has no flange angle (its flange is a lateral spring); Nadal's "
        "limit needs one: a [profiles] parameter set, or flange_angle",
        "prudhomme_limit": prudhomme_limit(axle_load),
        "en14363_sum_y_rms_max": None if criterion is None else criterion.rms_max,
        "en14363_limit": en14363_limit(axle_load),
        "en14363_pass": None if criterion is None else criterion.passed,
        "en14363_margin": None if criterion is None else criterion.margin,
        "en14363_frequency": None if criterion is None else criterion.frequency,
        "en14363_reason": en_reason,
        **_centre_keys(centre, rule),
        "t_gamma_mean": [float(np.mean(idx.t_gamma[:, j])) for j in Wheel],
    }


def _centre_keys(centre: BandCentre | None, rule: BandRule | None) -> dict[str, Any]:
    """The band centre's source and candidates (``en14363_band``); the linear mode's even
    without a criterion (a run shorter than one window)."""
    linear = None if rule is None else rule.linear
    return {
        "en14363_frequency_source": None if centre is None else centre.source.value,
        "en14363_frequency_note": None if centre is None else centre.note,
        "en14363_peak_frequency": None if centre is None else centre.peak_frequency,
        "en14363_linear_frequency": None if linear is None else linear.frequency,
        "en14363_linear_growth_rate": None if linear is None else linear.growth_rate,
    }


def summary_indices(
    result: Any,
    params: Params,
    record: np.ndarray | None = None,
    flange: bool = True,
    rule: BandRule | None = None,
) -> dict[str, Any]:
    """The railway indices of a run for ``simulate --json``: ``y_over_q_max`` [right, left]
    [-] and ``sum_y_max`` [N], the largest |2 m sliding mean| (None with
    ``sliding_mean_reason`` for a run shorter than 2 m); ``y_over_q_instantaneous_max``,
    ``sum_y_instantaneous_max``: the largest |sample|; ``nadal_limit`` [-] where there is a
    flange angle (else None and ``nadal_reason``), ``nadal_flange_angle_deg``;
    ``prudhomme_limit`` [N]; ``en14363_sum_y_rms_max`` [N], ``en14363_limit`` [N],
    ``en14363_pass``, ``en14363_margin`` [N], ``en14363_frequency`` [Hz] (None, with
    ``en14363_reason``, when the run covers less than 100 m) with its
    ``en14363_frequency_source`` (``user``, ``linear_mode``, ``spectral_peak``) and
    ``en14363_frequency_note``, ``en14363_peak_frequency`` [Hz], ``en14363_linear_frequency``
    [Hz] and ``en14363_linear_growth_rate`` [1/s] (``rule``, ``en14363_band``: default a run
    without excitation); ``t_gamma_mean`` [right, left] [N].

    ``result``: a ``Result`` (time, lateral, speed). ``record``: the per-wheel contact record
    (``sim.samples.wheels[:n]``); without it the Result's ``wheels`` must hold ``force_x``,
    ``force_y``, ``force_z`` and the creep forces and creepages.
    """
    n = result.time.size
    if record is None:
        missing = [k for k in ("force_x", "force_y", "force_z") if k not in result.wheels]
        if missing:
            raise ScenarioError(
                f"Result.wheels lacks {', '.join(missing)}: pass record="
                "sim.samples.wheels[:n] (the per-wheel contact record) to summary_indices"
            )
        record = np.full((n, 2, WheelOut.ITER + 1), np.nan)
        for name, col in (
            ("force_x", WheelOut.FX),
            ("force_y", WheelOut.FX + 1),
            ("force_z", WheelOut.FX + 2),
            ("creep_force_x", WheelOut.TX),
            ("creep_force_y", WheelOut.TY),
            ("creepage_x", WheelOut.VX),
            ("creepage_y", WheelOut.VY),
        ):
            record[:, :, col] = result.wheels[name]
    idx = indices_from_record(result.time, result.lateral, record, params, result.speed, flange)
    return indices_summary(idx, params, rule=rule)


def wheelset_indices(
    result: Any,
    record: np.ndarray,
    params: dict[str, Params],
    flange: bool = True,
    rule: BandRule | None = None,
) -> dict[str, dict[str, Any]]:
    """``summary_indices`` of every wheelset of a vehicle's run, by wheelset name.

    ``result``: a vehicle's ``Result`` (``Result.bodies`` has each wheelset's lateral
    displacement in the track frame, which the flange spring sees); ``record`` (n, pairs,
    N_WHEEL_OUTPUTS): the contact record of every pair, two per wheelset in ``result.
    wheelsets`` order (``sim.samples.wheels[:n]``); ``params``: each wheelset's parameter set
    (its axle load for the limits). Each entry also has ``lateral_amplitude`` [m] (max |v| over
    the last 20 % of the run) and ``normal_force_mean`` [N] (right, left). ``rule``: the
    EN 14363 band centre's (``en14363_band``), one for the vehicle; a wheelset's own spectral
    peak where the rule takes the peak."""
    out: dict[str, dict[str, Any]] = {}
    n = result.time.size
    tail = slice(int(0.8 * n), n)
    for k, name in enumerate(result.wheelsets):
        lateral = result.bodies[name]["lateral"]
        rows = record[:, 2 * k : 2 * k + 2]
        idx = indices_from_record(result.time, lateral, rows, params[name], result.speed, flange)
        entry = indices_summary(idx, params[name], rule=rule)
        entry["lateral_amplitude"] = float(np.max(np.abs(lateral[tail])))
        entry["normal_force_mean"] = [float(np.mean(rows[:, j, WheelOut.N])) for j in (0, 1)]
        out[name] = entry
    return out


__all__ = [
    "NADAL_FLANGE_ANGLE",
    "SLIDING_MEAN_LENGTH",
    "StabilityCriterion",
    "Wheel",
    "WheelIndices",
    "band_pass",
    "en14363_criterion",
    "en14363_limit",
    "flange_angle_of",
    "indices_from_record",
    "indices_summary",
    "nadal_limit",
    "prudhomme_limit",
    "sliding_mean",
    "sliding_rms",
    "summary_indices",
    "wheelset_indices",
]
