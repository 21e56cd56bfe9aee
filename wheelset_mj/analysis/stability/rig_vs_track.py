"""Any vehicle's linear stability on track and on its roller rig, for the report.

``rig_vs_track`` returns the table the report prints: per support (track, rollers) and
kinematics (paper, exact) the linear critical speed [m/s], the hunting frequency [Hz] and
wavelength [m] there and the mode (amplitudes of every body's lateral and yaw freedoms relative
to the leading wheelset's lateral one, and their phases [deg]). ``roller_radius_limit`` shows
that the rig tends to the track as r_r -> infinity. ``fixed_frame`` is a vehicle with every
body that is not a wheelset welded to its parent (optionally only the first wheelsets kept):
for the bogie, each wheelset is then the single wheelset on its primary suspension.

Linearisation: ``wheelset_mj.analysis.stability.any_model.vehicle_factory`` (finite
differences of MuJoCo's transition of the model ``Simulation`` steps, native contact; critical
speed by brentq on the least-damped hunting eigenvalue). SI units.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from contact_plugin import SupportKind
from wheelset_mj.analysis.stability.any_model import (
    AnyCriticalSpeed,
    RollingState,
    critical_speed,
    vehicle_factory,
)
from wheelset_mj.config.params import Params
from wheelset_mj.vehicles.data import WORLD, VehicleData

__all__ = [
    "DEFAULT_SPEEDS",
    "LINEAR_TIMESTEP",
    "VehicleRow",
    "fixed_frame",
    "linear_factory",
    "rig_vs_track",
    "roller_radius_limit",
]

DEFAULT_SPEEDS = tuple(float(v) for v in np.arange(10.0, 200.0 + 1e-9, 10.0))  # [m/s]
LINEAR_TIMESTEP = 2.5e-4  # [s] of the linearised transition (the report's, as before)


def fixed_frame(vehicle: VehicleData, wheelsets: int | None = None) -> VehicleData:
    """``vehicle`` with every body that is not a wheelset welded to its parent (no joints;
    the suspension elements between such bodies and the world dropped: they cannot move) and
    only its first ``wheelsets`` wheelsets (None: all)."""
    kept = vehicle.wheelsets if wheelsets is None else vehicle.wheelsets[:wheelsets]
    names = {w.name for w in kept}
    solid = {b.name for b in vehicle.bodies} | {WORLD}
    springs = tuple(
        s for s in vehicle.springs if not set(s.bodies) <= solid and set(s.bodies) <= solid | names
    )
    return dataclasses.replace(
        vehicle,
        name=f"{vehicle.name} (frames fixed)",
        bodies=tuple(dataclasses.replace(b, joints=()) for b in vehicle.bodies),
        wheelsets=kept,
        springs=springs,
    )


def linear_factory(
    params: Params,
    vehicle: VehicleData,
    kinematics: str = "exact",
    creep_model: str = "linear",
    check_rollers: bool = True,
    reuse: bool = True,
) -> Callable[[float], RollingState]:
    """``vehicle_factory`` at ``LINEAR_TIMESTEP`` (``V -> RollingState``; one compiled model
    for every speed unless ``reuse=False``)."""
    return vehicle_factory(
        params, vehicle, kinematics, creep_model, dt=LINEAR_TIMESTEP,
        check_rollers=check_rollers, reuse=reuse,
    )  # fmt: skip


@dataclass(frozen=True)
class VehicleRow:
    """One line of the rig-vs-track table."""

    support: str  # "track" or "rollers"
    kinematics: str  # "paper" or "exact"
    roller_radius: float  # r_r [m], inf on track
    critical_speed: float | None  # V_c [m/s]
    frequency: float | None  # hunting frequency at V_c [Hz]
    wavelength: float | None  # V_c / f [m]
    mode: dict[str, tuple[float, float]]  # dof name -> (|amplitude|, phase [deg]) at V_c
    reason: str  # why there is no V_c, else ""
    seconds: float  # wall time of the search [s]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (SI; inf as None)."""
        out = dataclasses.asdict(self)
        out["roller_radius"] = None if math.isinf(self.roller_radius) else self.roller_radius
        out["mode"] = {k: list(v) for k, v in self.mode.items()}
        return out


def _mode(state: RollingState, crit: AnyCriticalSpeed, lead: str) -> dict[str, tuple[float, float]]:
    """Every lateral and yaw freedom's amplitude and phase relative to ``lead``'s lateral."""
    if crit.at_critical is None:
        return {}
    vec = crit.at_critical.mode
    names = list(state.names)
    reference = f"{lead}/lateral"
    if reference not in names:
        return {}
    ref = vec[names.index(reference)]
    out = {}
    for k, name in enumerate(names):
        if name.rsplit("/", 1)[-1] in ("lateral", "yaw"):
            z = vec[k] / ref
            out[name] = (float(abs(z)), float(math.degrees(math.atan2(z.imag, z.real))))
    return out


def _row(
    params: Params,
    vehicle: VehicleData,
    kinematics: str,
    creep_model: str,
    speeds: Sequence[float],
    check_rollers: bool = True,
) -> VehicleRow:
    start = time.perf_counter()
    factory = linear_factory(params, vehicle, kinematics, creep_model, check_rollers)
    crit = critical_speed(factory, speeds)
    seconds = time.perf_counter() - start
    freq = None if crit.at_critical is None else crit.at_critical.frequency
    lead = vehicle.wheelsets[0].name
    mode = {} if crit.speed is None else _mode(factory(crit.speed), crit, lead)
    return VehicleRow(
        support=params.support.kind.value,
        kinematics=kinematics,
        roller_radius=params.support_radius,
        critical_speed=crit.speed,
        frequency=freq,
        wavelength=None if crit.speed is None or not freq else crit.speed / freq,
        mode=mode,
        reason=crit.reason,
        seconds=seconds,
    )


def rig_vs_track(
    params: Params,
    vehicle: VehicleData,
    creep_model: str = "linear",
    speeds: Sequence[float] = DEFAULT_SPEEDS,
    kinematics: Sequence[str] = ("paper", "exact"),
) -> list[VehicleRow]:
    """The vehicle's linear critical speed, hunting frequency, wavelength and mode on track and
    on its rig (r_r of the parameter set), for each kinematics."""
    rows = []
    for kind in (SupportKind.TRACK, SupportKind.ROLLERS):
        for kin in kinematics:
            rows.append(_row(params.with_support(kind), vehicle, kin, creep_model, speeds))
    return rows


def roller_radius_limit(
    params: Params,
    vehicle: VehicleData,
    radii: Sequence[float],
    kinematics: str = "exact",
    creep_model: str = "linear",
    speeds: Sequence[float] = DEFAULT_SPEEDS,
) -> list[VehicleRow]:
    """The rig's critical speed at each roller radius [m] (ascending), then the track's: the
    rig tends to the track as r_r -> infinity (ideal rollers; overlapping pairs allowed, the
    mathematical limit: ``Simulation(check_rollers=False)``)."""
    rows = []
    for radius in radii:
        p = params.with_overrides({"support.roller_radius": float(radius)})
        rig = p.with_support(SupportKind.ROLLERS)
        rows.append(_row(rig, vehicle, kinematics, creep_model, speeds, check_rollers=False))
    track = params.with_support(SupportKind.TRACK)
    rows.append(_row(track, vehicle, kinematics, creep_model, speeds))
    return rows
