"""The ramp-down method: one run on the large limit cycle with the speed lowered within it.

The run holds the top speed for ``hold`` seconds, then the speed is lowered at ``rate``
(default 5 km/h per s) within the run (``Simulation.run(speed_profile=...)``). The critical
speed is the speed at the last peak of |v| above ``threshold_fraction`` (default 5 %) of the
amplitude at the start of the ramp: where hunting dies out. A finite rate lags the
quasi-static answer (slow passage through the bifurcation): lower the rate to check.

Any vehicle ramps the same way (``vehicle``, ``wheelset_mj.vehicles``): the leading wheelset
starts from v0 and its lateral displacement is the measured signal (``hunting.measure``, as the
sweep's ``RunSpec.measure``); every wheelset's spin follows the speed (``Simulation``'s speed
profile), and the time step is the whole model's stable step at the end speed.

SI units: speeds V [m/s], rate [m/s^2], v lateral (y left) [m], times [s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from wheelset_mj.analysis.hunting.critical import NonlinearCritical
from wheelset_mj.analysis.hunting.measure import ABSOLUTE, hunting_signal
from wheelset_mj.analysis.hunting.runs import (
    DEFAULT_SAMPLE_RATE,
    LARGE_DISTURBANCE_FACTOR,
)
from wheelset_mj.analysis.signals import peak_envelope
from wheelset_mj.config.params import Params
from wheelset_mj.errors import ScenarioError
from wheelset_mj.vehicles.data import VehicleData

__all__ = ["DEFAULT_RAMP_RATE", "RampResult", "ramp"]

DEFAULT_RAMP_RATE = 5.0 / 3.6  # [m/s^2], 5 km/h per s


@dataclass(frozen=True)
class RampResult:
    """One ramp-down run: the peaks of |v| against the speed at which they occurred."""

    start_speed: float  # [m/s]
    end_speed: float  # [m/s]
    rate: float  # [m/s^2], speed lowered per second
    hold: float  # [s] at start_speed before the ramp
    status: str
    peak_time: np.ndarray  # [s] local maxima of |v| after the hold
    peak_speed: np.ndarray  # V [m/s] at each peak
    peak_amplitude: np.ndarray  # |v| [m] at each peak
    start_amplitude: float  # mean peak |v| over the last second of the hold [m]
    threshold: float  # [m], hunting has died once the peaks stay below it
    critical: NonlinearCritical

    def amplitude_at(self, speed: float, half_width: float) -> tuple[float, float | None]:
        """Largest peak |v| [m] with |V - speed| <= half_width [m/s], and the local frequency
        [Hz] from the peak spacing (None if fewer than 3 peaks), 0 and None without peaks."""
        sel = np.abs(self.peak_speed - speed) <= half_width
        if not np.any(sel):
            return 0.0, None
        amp = float(np.max(self.peak_amplitude[sel]))
        times = self.peak_time[sel]
        freq = 1.0 / (2.0 * float(np.mean(np.diff(times)))) if times.size >= 3 else None
        if amp < self.threshold:
            return 0.0, None
        return amp, freq


def ramp(
    params: Params,
    start_speed: float,
    end_speed: float,
    creep_model: str = "fastsim",
    kinematics: str = "exact",
    flange: bool = True,
    rate: float = DEFAULT_RAMP_RATE,
    hold: float = 4.0,
    initial_lateral: float | None = None,
    threshold_fraction: float = 0.05,
    sample_rate: float = DEFAULT_SAMPLE_RATE,
    fastsim_grid: tuple[int, int] = (20, 20),
    vehicle: VehicleData | None = None,
    measure: str = ABSOLUTE,
) -> RampResult:
    """Ramp-down method: hold ``start_speed`` [m/s] for ``hold`` [s] from v0 =
    ``initial_lateral`` [m] (default the large disturbance), then lower the speed at ``rate``
    [m/s^2] to ``end_speed`` [m/s]; hunting has died at the last peak of |v| above
    ``threshold_fraction`` x the amplitude at the start of the ramp. ``vehicle``: the vehicle
    ramped (None: the single wheelset of ``params``), ``measure`` its hunting signal (module
    docstring)."""
    from wheelset_mj.sim.simulation import Simulation
    from wheelset_mj.sim.timestep import stable_time_step

    if not (0.0 < end_speed < start_speed):
        raise ScenarioError(
            f"ramp needs 0 < end_speed < start_speed [m/s], got {end_speed!r}, {start_speed!r}"
        )
    if not (math.isfinite(rate) and rate > 0.0):
        raise ScenarioError(f"ramp rate must be > 0 [m/s^2], got {rate!r}")
    v0 = (
        LARGE_DISTURBANCE_FACTOR * params.flange.clearance
        if initial_lateral is None
        else initial_lateral
    )
    ramp_time = (start_speed - end_speed) / rate
    duration = hold + ramp_time + 1.0

    def profile(t: float) -> float:
        return max(end_speed, start_speed - rate * max(0.0, t - hold))

    options: dict[str, Any] = {
        "creep_model": creep_model, "kinematics": kinematics, "flange": flange,
        "fastsim_grid": fastsim_grid, "vehicle": vehicle,
    }  # fmt: skip
    if vehicle is None:
        dt = stable_time_step(params, end_speed, flange=flange).default
    else:  # the whole model's guard at the lowest speed of the ramp
        dt = Simulation(params, end_speed, **options).step_limit.default
    sim = Simulation(params, start_speed, dt=dt, **options)
    result = sim.run(duration, initial_lateral=v0, sample_rate=sample_rate, speed_profile=profile)
    speeds = result.metadata["speed"]
    t_peak, a_peak = peak_envelope(result.time, hunting_signal(result, vehicle, measure))
    v_peak = np.interp(t_peak, result.time, speeds)
    in_hold = (t_peak >= hold - 1.0) & (t_peak < hold)
    start_amp = float(np.mean(a_peak[in_hold])) if np.any(in_hold) else 0.0
    after = t_peak >= hold
    t_peak, v_peak, a_peak = t_peak[after], v_peak[after], a_peak[after]
    floor = 1.0e-5
    threshold = threshold_fraction * start_amp
    if start_amp < floor:
        crit = NonlinearCritical(
            None, None, f"no hunting at the start speed {start_speed:g} m/s (raise it)"
        )
    else:
        above = np.flatnonzero(a_peak > threshold)
        if above.size == 0:
            crit = NonlinearCritical(None, None, "hunting died before the ramp began")
        elif above[-1] == a_peak.size - 1 or v_peak[above[-1]] <= end_speed:
            crit = NonlinearCritical(
                None, None, f"still hunting at the end speed {end_speed:g} m/s (lower it)"
            )
        else:
            crit = NonlinearCritical(float(v_peak[above[-1]]), None, "")
    return RampResult(
        start_speed=float(start_speed),
        end_speed=float(end_speed),
        rate=float(rate),
        hold=float(hold),
        status=result.status.value,
        peak_time=t_peak,
        peak_speed=v_peak,
        peak_amplitude=a_peak,
        start_amplitude=start_amp,
        threshold=threshold,
        critical=crit,
    )
