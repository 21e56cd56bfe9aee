"""The upper (flange) branch of limit cycles followed down in speed, and its fold: the hard loss
of stability of a vehicle whose Hopf point is subcritical.

A sweep started from a displaced front wheelset (``hunting.sweep``) finds the stable cycles
whose basin holds that start; the flange cycle below the Hopf speed may not be among them. Here
each run starts ON the cycle: the vehicle runs at ``start_speed`` (above the linear critical
speed, where every start hunts) for ``settle`` seconds, slows linearly to the target speed V in
``ramp`` seconds (the speed profile of ``Simulation.run``; the wheelsets' spin follows the
speed) and holds V for ``hold`` seconds. The branch's amplitude at V is the largest |lateral
displacement| of the front wheelset (absolute, track frame) over the last ``SETTLED`` of the
hold; the branch exists at V when that stays above ``BRANCH_FRACTION`` of the flange dead band
(a flange cycle; a collapsing one falls through it within the hold). The fold speed is
the lowest grid speed at which it exists, bracketed by the next lower grid speed (where the
cycle collapsed to centred running).

Measured for the Cooperrider benchmark (knife-edge kinematics, Vermeulen-Johnson law, flange
9.1 mm dead band): the branch runs at ~9.5-10.5 mm (the flange) from 72 m/s down to ~66.8 m/s,
below the Hopf speed 68.66 m/s.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wheelset_mj.config.params import Params
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.vehicles.data import VehicleData

__all__ = ["BranchPoint", "Fold", "flange_branch", "fold_of"]

SETTLED = 0.25  # the last quarter of the hold is the settled part [-]
BRANCH_FRACTION = 0.5  # of the flange clearance: a settled amplitude above it is on the branch
SAMPLE_RATE = 200.0  # [Hz]


@dataclass(frozen=True)
class BranchPoint:
    """The upper branch at one speed."""

    speed: float  # V [m/s]
    amplitude: float  # settled max |y| of the front wheelset [m]
    threshold: float  # BRANCH_FRACTION x the flange clearance [m]

    @property
    def on_branch(self) -> bool:
        """The run stayed on the flange cycle."""
        return self.amplitude > self.threshold


@dataclass(frozen=True)
class Fold:
    """The fold of the upper branch on a grid."""

    speed: float | None  # lowest grid speed with the cycle [m/s], None: nowhere on the grid
    bracket: tuple[float, float] | None  # (collapsed, held) [m/s]


def branch_run(
    params: Params,
    vehicle: VehicleData,
    speed: float,
    kinematics: str,
    creep_model: str,
    start_speed: float,
    settle: float = 4.0,
    ramp: float = 2.0,
    hold: float = 16.0,
    dt: float = 2.5e-4,
) -> BranchPoint:
    """One run onto the cycle at ``start_speed`` and down to ``speed`` [m/s] (module docstring)."""
    start = 0.013  # [m]: front wheelset displaced by ~1.4 x the benchmark's flange dead band
    total = settle + ramp + hold

    def profile(t: float) -> float:
        if t <= settle:
            return start_speed
        return max(speed, start_speed - (start_speed - speed) * (t - settle) / ramp)

    sim = Simulation(
        params, min(speed, start_speed), creep_model=creep_model, kinematics=kinematics,
        vehicle=vehicle, dt=dt,
    )  # fmt: skip
    result = sim.run(total, initial_lateral=start, sample_rate=SAMPLE_RATE, speed_profile=profile)
    late = result.time >= total - SETTLED * hold
    amplitude = float(np.max(np.abs(result.lateral[late])))
    return BranchPoint(speed, amplitude, BRANCH_FRACTION * params.flange.clearance)


def flange_branch(
    params: Params,
    vehicle: VehicleData,
    speeds: Sequence[float],
    kinematics: str,
    creep_model: str,
    start_speed: float,
    **options: float,
) -> tuple[BranchPoint, ...]:
    """The upper branch at each of ``speeds`` [m/s] (ascending in the result)."""
    return tuple(
        branch_run(params, vehicle, v, kinematics, creep_model, start_speed, **options)
        for v in sorted(speeds)
    )


def fold_of(points: Sequence[BranchPoint]) -> Fold:
    """The lowest speed of the held cycle and the grid speed below it (module docstring)."""
    held = [p.speed for p in points if p.on_branch]
    if not held:
        return Fold(None, None)
    low = min(held)
    below = [p.speed for p in points if p.speed < low]
    return Fold(low, (max(below), low) if below else (-math.inf, low))
