"""The Cooperrider bogie benchmark (Kaas-Petersen's form): its published Hopf point, our linear
critical speed of the shipped ``bogie`` vehicle and its hunting mode in the benchmark's seven
freedoms.

Published point: 68.66 m/s, the Hopf point of the "medium" axle distance (b = 1.074 m) in
B. Hassard's worksheet on Kaas-Petersen's equations (Ch. Kaas-Petersen, "Chaos in a railway
bogie", Acta Mechanica 61 (1986) 89-107). The parameter set is a reconstruction
(``models/params/cooperrider_bogie.toml``, docs/ERRATA.md "Cooperrider bogie").

Mode shape: the benchmark's freedoms are absolute (track frame): the lateral y_i and yaw psi_i of
each wheelset, the frame's y_f, psi_f, phi_f. A wheelset of the vehicle file is a child of the
frame, its joints relative to it, so to first order

    y_i = y_i,rel + y_f + x_i psi_f - z_i phi_f,    psi_i = psi_i,rel + psi_f,

with (x_i, z_i) the wheelset's position in the frame (z_i = -h1: the axle line below the
frame's centre of mass). Amplitudes and phases [deg] are relative to the front wheelset's
lateral motion (phase > 0: the freedom leads it).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from wheelset_mj.analysis.stability.any_model import AnyCriticalSpeed, RollingState, critical_speed
from wheelset_mj.vehicles.data import VehicleData

__all__ = [
    "BENCHMARK_FREEDOMS",
    "PUBLISHED_HOPF",
    "BenchmarkPoint",
    "absolute_mode",
    "benchmark_point",
]

PUBLISHED_HOPF = 68.66  # [m/s]: Hassard's worksheet, medium axle distance
BENCHMARK_FREEDOMS = (
    "axle1/lateral",
    "axle1/yaw",
    "axle2/lateral",
    "axle2/yaw",
    "frame/lateral",
    "frame/yaw",
    "frame/roll",
)
SPEEDS = (40.0, 60.0, 80.0, 100.0)  # grid of the critical-speed search [m/s]


@dataclass(frozen=True)
class BenchmarkPoint:
    """Our linear Hopf point of the bogie with one kinematics."""

    kinematics: str
    speed: float | None  # V_c [m/s]
    frequency: float | None  # [Hz]
    mode: dict[str, tuple[float, float]]  # freedom -> (|amplitude|, phase [deg]), axle1/lateral = 1

    @property
    def deviation(self) -> float | None:
        """V_c / published - 1 [-]."""
        return None if self.speed is None else self.speed / PUBLISHED_HOPF - 1.0


def absolute_mode(
    vehicle: VehicleData, names: tuple[str, ...], vector: np.ndarray
) -> dict[str, complex]:
    """The mode ``vector`` (over the dofs ``names``) in the benchmark's absolute freedoms
    (module docstring), relative to the front wheelset's lateral motion."""
    value = {name: complex(vector[k]) for k, name in enumerate(names)}

    def get(name: str) -> complex:
        return value.get(name, 0j)

    out: dict[str, complex] = {}
    for ws in vehicle.wheelsets:
        parent = ws.parent
        x, z = ws.pos[0], ws.pos[2]
        lateral = get(f"{ws.name}/lateral")
        yaw = get(f"{ws.name}/yaw")
        while parent != "world":
            lateral += get(f"{parent}/lateral") + x * get(f"{parent}/yaw")
            lateral -= z * get(f"{parent}/roll")
            yaw += get(f"{parent}/yaw")
            body = next(b for b in vehicle.bodies if b.name == parent)
            x, z = x + body.pos[0], z + body.pos[2]
            parent = body.parent
        out[f"{ws.name}/lateral"], out[f"{ws.name}/yaw"] = lateral, yaw
    for body in vehicle.bodies:
        for joint in ("lateral", "yaw", "roll"):
            out[f"{body.name}/{joint}"] = get(f"{body.name}/{joint}")
    reference = out[f"{vehicle.wheelsets[0].name}/lateral"]
    return {k: v / reference for k, v in out.items()}


def _polar(z: complex) -> tuple[float, float]:
    return float(abs(z)), float(math.degrees(math.atan2(z.imag, z.real)))


def benchmark_point(
    factory: Callable[[float], RollingState], vehicle: VehicleData, kinematics: str
) -> BenchmarkPoint:
    """V_c, frequency and mode of ``vehicle`` from ``factory`` (``rig_vs_track.linear_factory``)."""
    crit: AnyCriticalSpeed = critical_speed(factory, list(SPEEDS))
    if crit.speed is None or crit.at_critical is None:
        return BenchmarkPoint(kinematics, None, None, {})
    state = factory(crit.speed)
    mode = absolute_mode(vehicle, state.names, crit.at_critical.mode)
    return BenchmarkPoint(
        kinematics,
        crit.speed,
        crit.at_critical.frequency,
        {k: _polar(mode[k]) for k in BENCHMARK_FREEDOMS if k in mode},
    )
