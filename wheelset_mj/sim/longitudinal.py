"""The vehicle's longitudinal dynamics on track: the speed V follows the creep forces.

By default the vehicle speed V is prescribed (the rails move at -V whatever the forces: a
vehicle of infinite mass). With a mass per axle M [kg] (``Simulation(vehicle_mass=M)``) the
track speed obeys Newton's law for the vehicle share carried by this axle,

    M dV/dt = F_x,    F_x = sum over the wheels of the contact force on the wheel along x   (1)

(track frame, x forward: ``WheelOut.FX``, the creep and normal forces' x component; a braking
wheel has F_x < 0). M is the whole translating mass per axle, the wheelset's own included. A
vehicle of several wheelsets (``Simulation(vehicle=...)``) obeys (1) as a whole: its mass is
M x (number of wheelsets) and F_x sums every wheel of every wheelset.

Integration, every MuJoCo step (``advance``): MuJoCo's step k applies the contact force F_k
evaluated at the state at its start (``implicitfast``: one passive-force evaluation per step),
and records it in each pair's record (``pairs.pair_records``); then

    V_{k+1} = V_k + dt F_k / M,                                                           (2)

the same semi-implicit Euler MuJoCo uses for the wheelset, and V_{k+1} is written into the
contact pairs (the rails' surface velocity and the creepage normalisation,
``ContactParam.SPEED``) before step k+1. So ``M (V_k - V_0) = sum F_j dt`` holds exactly in
exact arithmetic (the impulse is kept beside V: ``impulse``). The wheelset's spin is NOT
adjusted (unlike a ``speed_profile``): it follows its own dynamics (axle torque and the creep
moment), so the braking creepage appears. The frame of the vehicle decelerates: the inertial
force ``-m_ws dV/dt`` on the wheelset in that frame is neglected, as with a speed profile (it
moves the wheelset's longitudinal suspension deflection, by m_ws |dV/dt| / (2 k_x), not the
creep force).

Closed form (the test's reference). A brake torque T_b > 0 on the axle (the axle motor's
ctrl = -T_b) and small creepage: the spin obeys ``I_y d omega/dt = -T_b - r0 F_x`` (the contact
force F_x at the contact point, r0 below the axle, gives the moment -r0 F_x about +y) and
rolling keeps ``omega = V / r0`` up to the creepage, so with (1)

    (I_y / r0) dV/dt = -T_b - r0 M dV/dt   =>   dV/dt = -T_b / (r0 (M + I_y / r0^2)).      (3)

A torque beyond the adhesion limit sum(mu N) r0 cannot be carried: the wheels slide (the run's
status "sliding", ``wheelset_mj.sim.sliding``).

On rollers the option is refused: there the rollers' own inertia (``[rig]``, a driven rig)
plays this role.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from contact_plugin import WheelOut
from wheelset_mj.config.params import Params, SupportKind
from wheelset_mj.errors import ScenarioError

__all__ = ["MAX_VEHICLE_MASS", "VehicleDynamics", "check_vehicle_mass"]

MAX_VEHICLE_MASS = 1.0e6  # [kg] per axle: a heavy freight axle carries ~3e4 kg (30 t)


def check_vehicle_mass(mass: float | None, params: Params) -> float | None:
    """``mass`` [kg] checked (None: prescribed speed), or a one-line ``ScenarioError``."""
    if mass is None:
        return None
    if not (isinstance(mass, int | float) and math.isfinite(mass) and mass > 0.0):
        raise ScenarioError(
            f"vehicle_mass_per_axle must be a finite mass > 0 [kg], got {mass!r} "
            "(e.g. 15000; leave it out for a prescribed speed)"
        )
    if mass > MAX_VEHICLE_MASS:
        raise ScenarioError(
            f"vehicle_mass_per_axle = {mass:g} kg is above {MAX_VEHICLE_MASS:g} kg (a heavy "
            "freight axle carries ~3e4 kg); lower it, or leave it out for a prescribed speed"
        )
    if params.support.kind is not SupportKind.TRACK:
        raise ScenarioError(
            "vehicle_mass_per_axle applies on track only: on rollers the rollers' own inertia "
            "plays that role (give a driven [rig] with rig.roller_inertia); remove the mass"
        )
    return float(mass)


class VehicleDynamics:
    """Eq (2) per MuJoCo step: V and the impulse sum F dt since the start of the run."""

    def __init__(self, mass: float, speed: float, dt: float) -> None:
        self.mass = float(mass)  # M [kg]
        self.dt = float(dt)  # [s]
        self.speed = float(speed)  # V [m/s] now
        self.impulse = 0.0  # sum F_x dt since reset [N s]

    def reset(self, speed: float) -> None:
        """V = ``speed`` [m/s], impulse 0."""
        self.speed = float(speed)
        self.impulse = 0.0

    def advance(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        n: int,
        records: Callable[[], np.ndarray],
        write_speed: Callable[[float], None],
    ) -> None:
        """``n`` MuJoCo steps, each followed by eq (2) with the force its callback applied
        (``records()``: the (pairs, N_WHEEL_OUTPUTS) contact records of that step, every
        wheel of the vehicle) and the new V written with ``write_speed``."""
        scale = self.dt / self.mass
        for _ in range(n):
            mujoco.mj_step(model, data)
            rec = records()
            force = float(rec[0, WheelOut.FX])
            for k in range(1, rec.shape[0]):  # the order of the two-wheel sum: wheel by wheel
                force += float(rec[k, WheelOut.FX])
            self.impulse += force * self.dt
            self.speed += force * scale
            write_speed(self.speed)
