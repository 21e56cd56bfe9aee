"""Driven roller rig: ideal unchanged, torque balance on the rollers, common shaft,
limits (inertia -> infinity, stiff speed loop -> ideal), speed profile, sliding, bad input."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from contact_plugin.component.forces import WheelOut
from contact_plugin.component.pairs import drive_torques, pair_records
from tests.paths import ROOT
from wheelset_mj.config.params import load_params
from wheelset_mj.config.rig import DriveKind
from wheelset_mj.config.scenario import load_scenario
from wheelset_mj.errors import ParameterError
from wheelset_mj.models.rig import roller_speed_ref
from wheelset_mj.sim.result import RunStatus
from wheelset_mj.sim.simulation import Simulation

SCENARIOS = sorted(  # the single wheelset's scenarios (a scenario may name another vehicle)
    p for p in (ROOT / "scenarios").glob("*.toml") if load_scenario(p).vehicle in (None, "wheelset")
)
SPEED = 30.0
BRAKE = -1000.0  # [N m] axle torque: creep forces far above the free-rolling ones


def driven(drive: str, *overrides: str):  # type: ignore[no-untyped-def]
    return load_params("paper_dicone_driven").with_overrides([f"rig.drive={drive}", *overrides])


def braked_run(params, duration: float = 0.4):  # type: ignore[no-untyped-def]
    sim = Simulation(params, speed=SPEED, axle_motor=True)
    sim.data.ctrl[0] = BRAKE
    return sim.run(duration, initial_lateral=5e-4, sample_rate=500.0)


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_ideal_rig_and_idle_axle_motor_reproduce_todays_runs(path: Path) -> None:
    """``[rig] drive = "ideal"`` builds today's scene: every series equal (bit for bit; the
    compiled-vs-reference tolerance 1e-10 is the acceptance). An axle motor at ctrl = 0 adds no
    force either."""
    sc = load_scenario(path)
    base = load_params(sc.params)
    if sc.support:
        base = base.with_support(sc.support)
    runs = []
    for params, motor in ((base, False), (base.with_overrides(["rig.drive=ideal"]), False),
                          (base, True)):  # fmt: skip
        sim = Simulation(
            params, speed=sc.run.speed, creep_model=sc.run.creep_model, axle_motor=motor
        )
        assert sim.rig is None
        runs.append(sim.run(min(sc.run.duration, 0.3), initial_lateral=sc.run.initial_lateral))
    for other in runs[1:]:
        assert other.status is runs[0].status
        for name in runs[0].pose:
            np.testing.assert_allclose(other.pose[name], runs[0].pose[name], rtol=0, atol=1e-10)
        np.testing.assert_array_equal(runs[1].pose["lateral"], runs[0].pose["lateral"])
        np.testing.assert_allclose(other.spin_rate, runs[0].spin_rate, rtol=0, atol=1e-10)


def roller_balance(sim: Simulation) -> tuple[np.ndarray, np.ndarray]:
    """Per shaft (motor torque - J x angular acceleration, sum over its contacts of the
    wheel's contact force and moment about the roller axis), MuJoCo's accelerations at the
    current state (``mj_forward`` with the native contact)."""
    m, d = sim.model, sim.data
    mujoco.mj_forward(m, d)
    layout = sim.rig.layout  # type: ignore[union-attr]
    rec = pair_records(d, 2)
    tau = np.zeros(len(layout.dof))
    tau[: layout.n_drives] = drive_torques(d, 2, layout.n_drives)
    p = sim.params
    axis_z = -p.wheelset.rolling_radius - p.support.roller_radius
    lhs = np.array([tau[k] - layout.shaft_inertia * d.qacc[dof] for k, dof in
                    enumerate(layout.dof)])  # fmt: skip
    rhs = np.zeros(len(layout.dof))
    for side in (0, 1):
        px, _, pz = rec[side, WheelOut.PX : WheelOut.PX + 3]
        fx, _, fz = rec[side, WheelOut.FX : WheelOut.FX + 3]
        my = rec[side, WheelOut.MX + 1]
        rhs[layout.shaft_of_side[side]] += (pz - axis_z) * fx - px * fz + my
    return lhs, rhs


@pytest.mark.parametrize("drive", ["common_shaft", "independent"])
def test_roller_torque_balance_at_every_sample(drive: str) -> None:
    """J dOmega/dt = tau_motor - sum (p - a) x F_wheel . y (the reaction of the wheel's force
    and moment), within 1e-6 of the torques' size, while a braked wheelset hunts."""
    sim = Simulation(driven(drive), speed=SPEED, axle_motor=True)
    sim.reset(initial_lateral=5e-4)
    sim.data.ctrl[0] = BRAKE
    worst = 0.0
    for _ in range(40):
        sim.step(10)
        lhs, rhs = roller_balance(sim)
        scale = max(np.abs(rhs).max(), 1.0)
        worst = max(worst, float(np.abs(lhs - rhs).max() / scale))
        assert np.abs(rhs).max() > 100.0  # the brake's reaction reaches the rollers
    assert worst < 1e-6


def test_common_shaft_rollers_turn_at_one_speed_and_independent_ones_do_not() -> None:
    shaft = braked_run(driven("common_shaft"))
    speeds = shaft.metadata["roller_speed"]
    assert shaft.status is RunStatus.COMPLETED
    np.testing.assert_array_equal(speeds[:, 0], speeds[:, 1])
    assert shaft.metadata["roller_torque"].shape[1] == 1
    independent = braked_run(driven("independent"))
    diff = independent.metadata["roller_speed"][:, 0] - independent.metadata["roller_speed"][:, 1]
    assert np.abs(diff).max() > 1e-6
    assert independent.metadata["roller_torque"].shape[1] == 2


def deviation(params, ideal) -> float:  # type: ignore[no-untyped-def]
    return float(np.abs(braked_run(params).spin_rate - ideal.spin_rate).max())


@pytest.mark.parametrize("drive", ["common_shaft", "independent"])
def test_roller_inertia_to_infinity_tends_to_the_ideal_rig(drive: str) -> None:
    """The wheelset spin's deviation from the ideal rig falls as 1 / J: a decade per decade of
    roller and motor inertia (10x, 100x, 1000x the shipped values), to below 1e-3 rad/s."""
    ideal = braked_run(driven("ideal"))
    errors = [
        deviation(driven(drive, f"rig.roller_inertia={1600 * f}", f"rig.motor_inertia={100 * f}"),
                  ideal)
        for f in (10.0, 100.0, 1000.0)
    ]  # fmt: skip
    assert 5.0 < errors[0] / errors[1] < 20.0
    assert 5.0 < errors[1] / errors[2] < 20.0
    assert errors[2] < 1e-3


@pytest.mark.parametrize("drive", ["common_shaft", "independent"])
def test_stiff_speed_loop_tends_to_the_ideal_rig(drive: str) -> None:
    """Loop bandwidth x 10 (kp x 10, ki x 100): the deviation from ideal shrinks > 10x."""
    ideal = braked_run(driven("ideal"))
    errors = [
        deviation(driven(drive, f"rig.speed_kp={1.5e4 * f}", f"rig.speed_ki={6.7e4 * f * f}"),
                  ideal)
        for f in (1.0, 10.0, 100.0)
    ]  # fmt: skip
    assert errors[0] / errors[1] > 10.0
    assert errors[1] / errors[2] > 10.0


def test_rollers_start_at_the_set_point_and_follow_a_speed_profile() -> None:
    params = driven("independent")
    sim = Simulation(params, speed=SPEED)
    w0 = roller_speed_ref(params, SPEED)
    np.testing.assert_allclose(sim.data.qvel[list(sim.rig.layout.dof)], w0, rtol=0, atol=1e-12)  # type: ignore[union-attr]

    def profile(t: float) -> float:  # ramp-down 2.5 m/s^2 for 2 s, then hold 25 m/s
        return SPEED - 2.5 * min(t, 2.0)

    result = sim.run(4.0, speed_profile=profile, sample_rate=100.0)
    assert result.status is RunStatus.COMPLETED
    assert np.abs(result.metadata["roller_torque"]).max() < params.rig.torque_limit  # type: ignore[union-attr]
    final = result.metadata["roller_speed"][-1]
    np.testing.assert_allclose(final, roller_speed_ref(params, 25.0), rtol=2e-3)
    np.testing.assert_allclose(
        result.spin_rate[-1] * params.wheelset.rolling_radius, 25.0, rtol=2e-3
    )
    # a second run starts over at the initial set point
    again = sim.run(0.1)
    np.testing.assert_allclose(again.metadata["roller_speed"][0], w0, rtol=1e-12)


def test_braking_beyond_adhesion_is_sliding_not_completed() -> None:
    """The issue's new-user run: a brake torque above 2 mu N r0 on the rig slides the wheels."""
    params = driven("common_shaft")
    limit = 2.0 * params.material.friction_coefficient * params.normal_load_per_wheel
    sim = Simulation(params, speed=SPEED, creep_model="fastsim", axle_motor=True)
    sim.data.ctrl[0] = -2.0 * limit * params.wheelset.rolling_radius
    result = sim.run(1.0, sample_rate=500.0)
    assert result.status is RunStatus.SLIDING
    assert "slides" in result.message


@pytest.mark.parametrize(
    ("override", "field"),
    [
        ("rig.roller_inertia=-1", "rig.roller_inertia"),
        ("rig.motor_inertia=-5", "rig.motor_inertia"),
        ("rig.speed_kp=-1", "rig.speed_kp"),
        ("rig.speed_ki=-1", "rig.speed_ki"),
        ("rig.torque_limit=0", "rig.torque_limit"),
        ("rig.drive=turbo", "rig.drive"),
        ("rig.roller_inertia=0", "rig.roller_inertia"),
        ("rig.gear=3", "rig.gear"),
    ],
)
def test_bad_rig_input_is_a_one_line_error_naming_the_field(override: str, field: str) -> None:
    with pytest.raises(ParameterError) as err:
        driven("common_shaft", override)
    message = str(err.value)
    assert field in message and "\n" not in message


def test_sets_without_rig_load_unchanged_and_the_driven_set_states_its_loop() -> None:
    reference = load_params()
    assert reference.rig is None and "rig" not in reference.to_dict()
    rig = load_params("paper_dicone_driven").rig
    assert rig is not None and rig.drive is DriveKind.COMMON_SHAFT
    omega_n, zeta = rig.loop_bandwidth()
    np.testing.assert_allclose(omega_n, np.sqrt(6.7e4 / 3300.0), rtol=1e-12)
    np.testing.assert_allclose(zeta, 1.5e4 / (2.0 * np.sqrt(6.7e4 * 3300.0)), rtol=1e-12)
    # the same set on track ignores [rig]
    assert Simulation(load_params("paper_dicone_driven").with_support("track"), 30.0).rig is None
