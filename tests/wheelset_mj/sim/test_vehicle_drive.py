"""Every vehicle's axle motors, its longitudinal dynamics (``vehicle_mass``) and its Python
reference path (``compiled=False``), against closed forms and the native kernel."""

from __future__ import annotations

import numpy as np
import pytest

from contact_plugin import WheelOut
from wheelset_mj.config.params import Params, load_params
from wheelset_mj.errors import ParameterError
from wheelset_mj.sim.result import RunStatus
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.vehicles.user_model import user_model

SPEED = 30.0  # [m/s]
DRIVEN = [
    "rig.roller_inertia=500", "rig.motor_inertia=50", "rig.speed_kp=5e3",
    "rig.speed_ki=1e5", "rig.torque_limit=2e4",
]  # fmt: skip


@pytest.fixture(scope="module")
def damped() -> Params:
    """The bogie's set with its longitudinal primary suspension damped (2e4 N s/m per axle
    box): undamped, the sudden axle torque rings the axle-in-its-springs mode for seconds
    (as for the single wheelset, ``test_longitudinal``); the steady state does not depend on
    it."""
    return load_params("cooperrider_bogie").with_overrides(["suspension.longitudinal_damping=2e4"])


def _supported(params: Params, support: str) -> Params:
    if support == "driven":
        return params.with_support("rollers").with_overrides(["rig.drive=independent", *DRIVEN])
    return params.with_support(support)


@pytest.mark.parametrize("vehicle", ["bogie", "car"])
@pytest.mark.parametrize("support", ["track", "rollers", "driven"])
def test_axle_torque_is_carried_as_the_longitudinal_creep_force(
    damped: Params, vehicle: str, support: str
) -> None:
    """A traction torque T = 2 kN m on every axle at a prescribed speed: at steady state each
    wheelset's spin is balanced, so its wheels' contact forces carry T. Exactly: T plus the
    moment about the axle of the contact forces at their points and the spin moments is 0
    (within 1e-6 T, what is left of the transient after 3 s; the records' points are relative to
    the wheelset's nominal centre); to first order the longitudinal creep force sum = T / r0,
    within 1e-3 (measured 2.5e-4 on track, 3.6e-4 on rollers: the spin moments' y components
    and the contact point's height; on rollers the total force's x component also holds the
    normal force's, tilted as the axle stands off the roller apex under traction)."""
    params = _supported(damped, support)
    sim = Simulation(params, SPEED, vehicle=vehicle, axle_motor=True, flange=False)
    assert len(sim.axle_motors) == (2 if vehicle == "bogie" else 4)
    torque = 2000.0
    for motor in sim.axle_motors:
        sim.data.ctrl[motor] = torque
    result = sim.run(3.0, sample_rate=20.0)
    assert result.status is RunStatus.COMPLETED
    r0 = params.wheelset.rolling_radius
    rec = sim.wheel_records
    assert sim.fleet is not None
    creep = result.wheels["creep_force_x"][-1]  # the creep force along the rolling direction
    for ws in sim.fleet.built.wheelsets:
        rows = rec[list(ws.pairs)]
        assert float(creep[list(ws.pairs)].sum()) == pytest.approx(torque / r0, rel=1e-3)
        centre = sim.data.xpos[ws.body] - np.array(ws.origin)  # the records' frame
        axis = sim.data.xmat[ws.body].reshape(3, 3)[:, 1]  # the spin axis, body y
        moment = 0.0
        for row in rows:
            force = row[WheelOut.FX : WheelOut.FX + 3]
            lever = row[WheelOut.PX : WheelOut.PX + 3] - centre
            moment += float(axis @ (np.cross(lever, force) + row[WheelOut.MX : WheelOut.MX + 3]))
        assert abs(torque + moment) < 1e-6 * torque


@pytest.mark.parametrize("vehicle", ["bogie", "car"])
def test_vehicle_deceleration_is_the_creep_forces_over_its_mass(
    damped: Params, vehicle: str
) -> None:
    """Braking T_b = 1.5 kN m on every axle, M = 20 t per axle: (a) M_total dV = sum over
    every wheel of F_x dt at every sample (M_total = M x wheelsets; within 1e-9 of the
    largest impulse step); (b) the deceleration is eq (3) of ``sim.longitudinal``,
    dV/dt = -T_b / (r0 (M + I_y / r0^2)), within 1 % (measured 3.4e-4)."""
    mass, brake = 20000.0, 1500.0
    sim = Simulation(
        damped, SPEED, vehicle=vehicle, axle_motor=True, flange=False, vehicle_mass=mass
    )
    for motor in sim.axle_motors:
        sim.data.ctrl[motor] = -brake
    result = sim.run(2.0, sample_rate=500.0)
    assert result.status is RunStatus.COMPLETED
    speed, impulse = result.metadata["speed"], result.metadata["vehicle_impulse"]
    total = mass * len(sim.axle_motors)
    d_impulse = np.diff(impulse)
    assert np.max(np.abs(total * np.diff(speed) - d_impulse)) < 1e-9 * np.max(np.abs(d_impulse))
    window = result.time >= 0.5
    measured = np.polyfit(result.time[window], speed[window], 1)[0]
    r0, iy = damped.wheelset.rolling_radius, damped.wheelset.spin_inertia
    assert measured == pytest.approx(-brake / (r0 * (mass + iy / r0**2)), rel=0.01)


def test_vehicle_impulse_is_the_force_mujoco_applied(damped: Params) -> None:
    """Stepping the car by hand: the sum of all eight wheels' F_x read before each step times
    dt equals the impulse kept and M_total times the speed change (within 1e-9)."""
    mass = 15000.0
    sim = Simulation(damped, SPEED, vehicle="car", axle_motor=True, flange=False, vehicle_mass=mass)
    for motor in sim.axle_motors:
        sim.data.ctrl[motor] = -800.0
    v0, by_hand = sim.current_speed, 0.0
    for _ in range(300):
        by_hand += float(sim.wheel_records[:, WheelOut.FX].sum()) * sim.dt
        sim.step(1)
    assert sim.vehicle is not None
    assert sim.vehicle.impulse == pytest.approx(by_hand, rel=1e-9)
    assert 4 * mass * (sim.current_speed - v0) == pytest.approx(by_hand, rel=1e-9)


@pytest.mark.parametrize("vehicle", ["bogie", "car"])
@pytest.mark.parametrize("support", ["track", "rollers", "driven"])
def test_reference_path_equals_the_native_kernel(vehicle: str, support: str) -> None:
    """``compiled=False`` (contact_plugin's independent reference of the kernel, Python per
    pair and step) equals the native kernel over 0.1 s from a 2 mm start with FASTSIM: every
    body's pose within 1e-10 (m, rad), every contact record within 1e-10 of the static wheel
    load (measured: poses 2e-15, normal forces 4e-7 N of 66 kN)."""
    params = _supported(load_params("cooperrider_bogie"), support)
    runs = [
        Simulation(params, 40.0, creep_model="fastsim", vehicle=vehicle, compiled=c).run(
            0.1, initial_lateral=2e-3, sample_rate=1000.0
        )
        for c in (True, False)
    ]
    native, reference = runs
    assert reference.status is RunStatus.COMPLETED
    for body, channels in native.bodies.items():
        for channel, series in channels.items():
            assert np.max(np.abs(series - reference.bodies[body][channel])) < 1e-10, body
    scale = params.normal_load_per_wheel
    for name in ("normal_force", "creep_force_x", "creep_force_y", "spin_moment"):
        assert np.max(np.abs(native.wheels[name] - reference.wheels[name])) < 1e-10 * scale


def test_a_user_model_gets_a_motor_on_its_named_spin_hinge(track_params: Params) -> None:
    """A user's MJCF: the motor sits on the named spin hinge (its torque reaches the spin
    dof); an unnamed spin hinge is refused in one line."""
    xml = """<mujoco><worldbody><body name="ws" pos="0 0 0">
      <joint name="y" type="slide" axis="0 1 0" stiffness="1e5"/>
      <joint name="{spin}" type="hinge" axis="0 1 0"/>
      <inertial pos="0 0 0" mass="1200" diaginertia="700 120 700"/></body></worldbody></mujoco>"""
    sim = Simulation(
        track_params, SPEED, vehicle=user_model(xml.format(spin="axle"), ["ws"]),
        axle_motor=True,
    )  # fmt: skip
    (motor,) = sim.axle_motors
    sim.data.ctrl[motor] = 100.0
    sim.step(1)
    assert sim.data.qfrc_actuator[sim.model.jnt_dofadr[1]] == 100.0
    unnamed = xml.replace('name="{spin}" ', "")
    with pytest.raises(ParameterError, match="spin hinge has no name") as exc:
        Simulation(track_params, SPEED, vehicle=user_model(unnamed, ["ws"]), axle_motor=True)
    assert "\n" not in str(exc.value)
