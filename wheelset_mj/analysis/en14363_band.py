"""The centre f0 of EN 14363's running-stability band: where it comes from, and the rule.

EN 14363:2016 (7.6, normal measuring method; the same as UIC 518) band-passes sum Y about the
vehicle's instability frequency f0 (f0 +- 2 Hz, ``indices.EN14363_HALF_BAND``) before its
100 m sliding rms. Which frequency is f0 depends on what moved the vehicle (``band_centre``):

1. the user's f0 (``simulate --en14363-frequency F``, ``BandRule.user``): F, whatever the
   run; source ``user``.
2. A run without excitation (perfect track, round rollers and wheels: ``BandRule.excited``
   False): the spectral peak of the wheelset's lateral displacement v
   (``signals.dominant_frequency``). The only motion is the vehicle's own (a hunting
   oscillation decaying from its initial offset, or a limit cycle), so its frequency is the
   measured one. Source ``spectral_peak``. v and not sum Y: flange impacts put sum Y's peak on
   a harmonic of the cycle.
3. An excited run (an irregular track, the rig playing it back, out-of-roundness): the
   least-damped hunting mode of the linear model at the run's speed and support
   (``linear_mode``: the same vehicle, support, roller radius and kinematics, Kalker's linear
   creep law, linearised at the centred rolling state by
   ``analysis.stability.any_model.hunting_eigen``, the mode chosen by the wheelsets'
   participation in lateral and yaw motion), source ``linear_mode``, while that mode is
   damped (Re s < 0). The vehicle is stable there, and v's spectral peak is the track's long
   wavelengths (V / L, 0.2-0.6 Hz at 30 m/s on German low track of 3-70 m), not a hunting
   frequency; the linear mode is where an instability would show. When the linear mode grows
   (Re s >= 0) the run hunts and the band goes where it hunts: the spectral peak of v within
   ``HUNTING_RANGE`` (half to twice the linear mode's frequency: a limit cycle's frequency
   moves with its amplitude, stiffer on a flange, while the track's long wavelengths, which
   may still carry v's largest peak, lie below), source ``spectral_peak``. When the linear
   model finds no hunting mode (a user model, say) v's spectral peak over all frequencies is
   taken and ``BandCentre.note`` says why.

Not caught by the rule: an excited run hunting on a limit cycle below the linear critical
speed (between the nonlinear and the linear critical speed, kicked there by the track) keeps
the linear mode's band; both frequencies are in the output (``en14363_linear_frequency``,
``en14363_peak_frequency``) so that a mismatch shows, and ``--en14363-frequency`` gives the
cycle's frequency. Near the critical speed the two agree within a few per cent
(tests/wheelset_mj/analysis/test_en14363_band.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import Any

import numpy as np

from wheelset_mj.config.params import Params
from wheelset_mj.errors import ScenarioError, WheelsetError

__all__ = [
    "FREQUENCY_OPTION",
    "HUNTING_RANGE",
    "BandCentre",
    "BandRule",
    "CentreSource",
    "LinearMode",
    "band_centre",
    "check_user_frequency",
    "linear_mode",
    "simulation_rule",
]

FREQUENCY_OPTION = "--en14363-frequency"  # the user's f0 on the command line
HUNTING_RANGE = (0.5, 2.0)  # where a hunting run's peak is sought, x the linear mode's f [-]


class CentreSource(Enum):
    """Where the band's centre f0 came from (module docstring)."""

    USER = "user"
    LINEAR_MODE = "linear_mode"
    SPECTRAL_PEAK = "spectral_peak"


@dataclass(frozen=True)
class LinearMode:
    """The linear model's least-damped hunting mode at one speed and support."""

    frequency: float  # |Im s| / (2 pi) [Hz]
    growth_rate: float  # Re s [1/s], > 0 unstable
    speed: float  # V [m/s]
    support: str  # "track" or "rollers r_r = ... m"


@dataclass(frozen=True)
class BandRule:
    """What decides f0 for a run (module docstring): the user's f0 [Hz] or None, whether the
    run is excited, the linear model's hunting mode (None: none computed, ``reason`` why)."""

    user: float | None = None
    excited: bool = False
    linear: LinearMode | None = None
    reason: str = ""


@dataclass(frozen=True)
class BandCentre:
    """The band's centre f0 [Hz] (None: the signal is constant, any band gives rms 0), its
    source, a one-line note saying why, and both candidates [Hz, 1/s] for the record."""

    frequency: float | None
    source: CentreSource
    note: str
    peak_frequency: float | None  # v's spectral peak [Hz]
    linear_frequency: float | None  # the linear hunting mode's frequency [Hz]
    linear_growth_rate: float | None  # its Re s [1/s]


def band_centre(rule: BandRule, time: np.ndarray, lateral: np.ndarray) -> BandCentre:
    """f0 by the module docstring's rule from ``rule`` and the wheelset's lateral displacement
    v ``lateral`` [m] sampled at ``time`` [s] (uniform)."""
    from wheelset_mj.analysis.signals import dominant_frequency

    peak = dominant_frequency(time, lateral)
    lin = rule.linear
    both = (peak, None if lin is None else lin.frequency, None if lin is None else lin.growth_rate)
    if rule.user is not None:
        return BandCentre(rule.user, CentreSource.USER, f"f0 = {rule.user:.4g} Hz, given", *both)
    peak_text = "-" if peak is None else f"{peak:.4g}"
    if not rule.excited:
        note = (
            f"f0 = {peak_text} Hz, spectral peak of the lateral displacement (no excitation: "
            "the motion is the vehicle's own)"
        )
        return BandCentre(peak, CentreSource.SPECTRAL_PEAK, note, *both)
    if lin is None:
        note = (
            f"f0 = {peak_text} Hz, spectral peak of the lateral displacement (no linear hunting "
            f"mode: {rule.reason})"
        )
        return BandCentre(peak, CentreSource.SPECTRAL_PEAK, note, *both)
    mode = f"Re s = {lin.growth_rate:+.3g} 1/s at {lin.speed:g} m/s on {lin.support}"
    if lin.growth_rate >= 0.0:
        low, high = HUNTING_RANGE[0] * lin.frequency, HUNTING_RANGE[1] * lin.frequency
        hunting = dominant_frequency(time, lateral, (low, high))
        f0 = peak if hunting is None else hunting
        note = (
            f"f0 = {'-' if f0 is None else format(f0, '.4g')} Hz, spectral peak of the lateral "
            f"displacement within {low:.3g}-{high:.3g} Hz (the linear model's hunting mode "
            f"at {lin.frequency:.4g} Hz grows, {mode}: the run hunts)"
        )
        return BandCentre(f0, CentreSource.SPECTRAL_PEAK, note, *both)
    note = f"f0 = {lin.frequency:.4g} Hz, least-damped hunting mode of the linear model ({mode})"
    return BandCentre(lin.frequency, CentreSource.LINEAR_MODE, note, *both)


def _support(params: Params) -> str:
    kind = str(getattr(params.support.kind, "value", params.support.kind))
    if kind == "rollers":
        return f"rollers r_r = {params.support.roller_radius:g} m"
    return kind


def linear_mode(
    params: Params,
    vehicle: Any,
    speed: float,
    kinematics: str = "exact",
    check_rollers: bool = True,
) -> LinearMode:
    """The least-damped hunting mode of ``vehicle`` (None: the single wheelset of ``params``;
    a ``VehicleData``, a user model) on ``params.support`` at ``speed`` [m/s]: the run's model
    with Kalker's linear creep law, linearised at its centred rolling state
    (``any_model.vehicle_factory``, ``any_model.hunting_eigen``; no irregularity, round
    rollers and wheels). Raises ``WheelsetError`` where the linear model has no hunting mode."""
    from wheelset_mj.analysis.stability.any_model import hunting_eigen, vehicle_factory

    build = vehicle_factory(
        params, vehicle, kinematics=kinematics, creep_model="linear", check_rollers=check_rollers
    )
    mode = hunting_eigen(build(float(speed)))
    return LinearMode(mode.frequency, mode.growth_rate, float(speed), _support(params))


def simulation_rule(sim: Any, user: float | None = None, check_rollers: bool = True) -> BandRule:
    """The ``BandRule`` of a ``Simulation`` ``sim``'s run: excited when it has an irregularity
    or out-of-roundness (``sim.excitation``, ``sim.roundness``; a curve alone is not); then
    (without ``user``) its linear hunting mode at its speed (the initial one, ``sim.speed``,
    where the speed follows the longitudinal dynamics), support and kinematics, without the
    curve or the excitation (``linear_mode``), or the reason there is none."""
    excited = getattr(sim, "excitation", None) is not None or (
        getattr(sim, "roundness", None) is not None
    )
    if user is not None or not excited:
        return BandRule(user, excited)
    kinematics = getattr(sim.kinematics, "value", sim.kinematics)
    try:
        mode = linear_mode(sim.params, sim.vehicle_data, sim.speed, kinematics, check_rollers)
    except WheelsetError as exc:
        return BandRule(None, True, None, str(exc))
    return BandRule(None, True, mode)


def check_user_frequency(value: float, sample_rate: float, option: str = FREQUENCY_OPTION) -> float:
    """The user's f0 [Hz] if the run's samples resolve its band (0 < f0, f0 + 2 Hz below the
    Nyquist frequency sample_rate / 2), else a one-line ``ScenarioError`` naming ``option``."""
    from wheelset_mj.analysis.indices import EN14363_HALF_BAND

    if not (isinstance(value, int | float) and math.isfinite(value) and value > 0.0):
        raise ScenarioError(f"{option} must be a finite frequency > 0 Hz, got {value!r}")
    nyquist = 0.5 * sample_rate
    if value + EN14363_HALF_BAND >= nyquist:
        raise ScenarioError(
            f"{option} {value:g} Hz: the band's upper edge f0 + {EN14363_HALF_BAND:g} Hz is at "
            f"or beyond the Nyquist frequency {nyquist:g} Hz of the run's {sample_rate:g} Hz "
            f"samples; give f0 below {nyquist - EN14363_HALF_BAND:g} Hz or sample faster"
        )
    return float(value)
