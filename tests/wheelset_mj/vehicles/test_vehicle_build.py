"""The vehicle builder (``wheelset_mj.vehicles.build``): suspension elements against their
closed forms, dead bands, axle loads, rig checks, and the bogie through the general path
against the side path it replaces."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from contact_plugin.component.forces import build_contact_setup
from contact_plugin.geometry.contact import GeometryModel
from contact_plugin.mechanics.creep import CreepModel
from wheelset_mj.config.params import Params, load_params
from wheelset_mj.errors import WheelsetError
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.vehicles.build import build_vehicle, sprung_loads
from wheelset_mj.vehicles.data import (
    BodyData,
    JointData,
    SpringData,
    VehicleData,
    WheelsetData,
    load_vehicle,
)

REFERENCE = Path(__file__).parents[2] / "data" / "bogie_side_path_reference.npz"
# the Cooperrider set and bogie the reference was recorded with (before the benchmark's set)
BEFORE_PARAMS = Path(__file__).parents[2] / "data" / "cooperrider_bogie_before_benchmark.toml"
BEFORE_BOGIE = Path(__file__).parents[2] / "data" / "bogie_before_benchmark.toml"


@pytest.fixture(scope="module")
def cooperrider() -> Params:
    return load_params("cooperrider_bogie")


def _build(vehicle: VehicleData, params: Params, speed: float = 30.0):  # type: ignore[no-untyped-def]
    return build_vehicle(
        vehicle,
        params,
        2.5e-4,
        lambda p: (
            build_contact_setup(p, speed, CreepModel.LINEAR, GeometryModel.EXACT, True),
            None,
        ),
        speed,
    )


def _frame_vehicle(springs: tuple[SpringData, ...]) -> VehicleData:
    frame = BodyData(
        "frame", "world", 2918.9, (6780.0, 6780.0, 6780.0), (0.0, 0.0, 0.0762),
        (JointData("lateral"), JointData("yaw"), JointData("roll")),
    )  # fmt: skip
    axle = WheelsetData("axle1", "frame", (1.074, 0.0, -0.0762))
    return VehicleData("t", "cooperrider_bogie", (frame,), (axle,), springs)


def _passive(built, joint: str, value: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    """MuJoCo's spring forces (``qfrc_spring``: joint and tendon springs, no contact) with
    ``joint`` at ``value`` and everything else at rest."""
    model = built.model
    data = mujoco.MjData(model)
    data.qpos[model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint)]] = value
    mujoco.mj_fwdPosition(model, data)
    mujoco.mj_fwdVelocity(model, data)
    return np.array(data.qfrc_spring)


def test_longitudinal_springs_at_a_lateral_arm_are_a_yaw_spring_2_k_b2(
    cooperrider: Params,
) -> None:
    """Two springs along x at y = +-b on the frame give the yaw moment -2 k b^2 psi (eq 1,
    first order) and no lateral force."""
    k, b = 9.0335e5, 1.5
    springs = tuple(
        SpringData(f"yaw/{s}", ("world", "frame"), "x", False, (0.0, y, 0.0), k, 0.0)
        for s, y in (("left", b), ("right", -b))
    )
    built = _build(_frame_vehicle(springs), cooperrider)
    psi = 1.0e-3
    force = _passive(built, "frame/yaw", psi)
    yaw_dof = built.model.jnt_dofadr[mujoco.mj_name2id(built.model, 3, "frame/yaw")]
    lat_dof = built.model.jnt_dofadr[mujoco.mj_name2id(built.model, 3, "frame/lateral")]
    assert force[yaw_dof] == pytest.approx(-2.0 * k * b * b * psi, rel=1e-12)
    assert force[lat_dof] == pytest.approx(0.0, abs=1e-9)


def test_a_lateral_spring_above_the_roll_axis_couples_roll(cooperrider: Params) -> None:
    """A lateral spring at height h: L = y - h phi, so a roll phi gives the lateral force
    k h phi and the roll moment -k h^2 phi."""
    k, h = 3.646e5, 0.6584
    spring = SpringData("lat", ("world", "frame"), "y", False, (0.0, 0.0, h), k, 0.0)
    built = _build(_frame_vehicle((spring,)), cooperrider)
    phi = 2.0e-3
    force = _passive(built, "frame/roll", phi)
    model = built.model
    lat = model.jnt_dofadr[mujoco.mj_name2id(model, 3, "frame/lateral")]
    roll = model.jnt_dofadr[mujoco.mj_name2id(model, 3, "frame/roll")]
    assert force[lat] == pytest.approx(k * h * phi, rel=1e-12)
    assert force[roll] == pytest.approx(-k * h * h * phi, rel=1e-12)


def test_a_dead_band_spring_acts_only_beyond_its_clearance(cooperrider: Params) -> None:
    k, gap = 1.0e6, 0.01
    stop = SpringData("stop", ("world", "frame"), "y", False, (0.0, 0.0, 0.0), k, 0.0, gap)
    built = _build(_frame_vehicle((stop,)), cooperrider)
    lat = built.model.jnt_dofadr[mujoco.mj_name2id(built.model, 3, "frame/lateral")]
    assert _passive(built, "frame/lateral", 0.009)[lat] == 0.0
    assert _passive(built, "frame/lateral", 0.015)[lat] == pytest.approx(-k * 0.005, rel=1e-9)
    assert _passive(built, "frame/lateral", -0.02)[lat] == pytest.approx(k * 0.01, rel=1e-9)


def test_a_spring_on_a_wheelset_leaves_out_its_spin(cooperrider: Params) -> None:
    """An element on a wheelset acts on its axle box: no spin hinge in its tendon."""
    spring = SpringData("box", ("frame", "axle1"), "x", False, (0.0, 1.0, 0.0), 1.0e6, 0.0)
    built = _build(_frame_vehicle((spring,)), cooperrider)
    model = built.model
    wrapped = {
        mujoco.mj_id2name(model, 3, int(model.wrap_objid[w]))
        for w in range(model.tendon_adr[0], model.tendon_adr[0] + model.tendon_num[0])
    }
    assert wrapped == {"axle1/longitudinal", "axle1/yaw"}


def test_sprung_loads_split_each_body_among_the_wheelsets_below_it() -> None:
    car = load_vehicle("car")
    g = 9.81
    loads = sprung_loads(car, g)
    expected = (44388.0 / 4.0 + 2918.9 / 2.0) * g
    assert all(v == pytest.approx(expected, rel=1e-12) for v in loads.values())


def test_overlapping_roller_pairs_are_refused_in_one_line(cooperrider: Params) -> None:
    rig = cooperrider.with_support("rollers").with_overrides(["support.roller_radius=1.2"])
    with pytest.raises(WheelsetError) as info:
        Simulation(rig, 30.0, vehicle="bogie")
    message = str(info.value)
    assert "\n" not in message and "'axle1' and 'axle2'" in message and "overlap" in message


def test_the_single_wheelset_vehicle_is_todays_scene_bit_for_bit(
    track_params: Params, roller_params: Params
) -> None:
    for params in (track_params, roller_params):
        for law in ("linear", "fastsim"):
            a = Simulation(params, 30.0, creep_model=law).run(0.2, initial_lateral=1e-3)
            b = Simulation(params, 30.0, creep_model=law, vehicle="wheelset").run(
                0.2, initial_lateral=1e-3
            )
            assert np.array_equal(a.lateral, b.lateral)
            assert np.array_equal(a.wheels["normal_force"], b.wheels["normal_force"])
            assert b.bodies["wheelset"]["lateral"] is b.pose["lateral"]


@pytest.mark.parametrize("support", ["track", "rollers"])
@pytest.mark.parametrize(
    ("kinematics", "law"), [("paper", "vermeulen-johnson"), ("exact", "linear")]
)
def test_the_bogie_through_the_general_path_equals_the_side_path(
    support: str, kinematics: str, law: str
) -> None:
    """World positions of frame and wheelsets and every normal force, 1 s at 50 m/s from a
    3 mm disturbance, against the bogie side path's run recorded before it was folded in
    (``tests/data/bogie_side_path_reference.npz``: ``simulate_bogie`` of commit bbb8b36), with
    the Cooperrider set and bogie of that time (``tests/data/*_before_benchmark.toml``)."""
    ref = np.load(REFERENCE)
    key = f"{support}_{kinematics}_{law}"
    sim = Simulation(
        load_params(BEFORE_PARAMS).with_support(support), 50.0, creep_model=law,
        kinematics=kinematics, dt=2.5e-4, vehicle=load_vehicle(BEFORE_BOGIE),
    )  # fmt: skip
    result = sim.run(1.0, initial_lateral=3e-3, sample_rate=200.0)
    assert np.array_equal(result.time, ref[key + "_time"])
    nominal = sim.fleet.nominal if sim.fleet is not None else None
    assert nominal is not None
    for k, body in enumerate(("frame", "axle1", "axle2")):
        channels = result.bodies[body]
        xyz = (
            np.column_stack([channels["longitudinal"], channels["lateral"], channels["vertical"]])
            + nominal[k]
        )
        assert np.max(np.abs(xyz - ref[key + "_xpos"][:, k])) < 1e-9
    assert np.max(np.abs(result.wheels["normal_force"] - ref[key + "_normal"])) < 1e-6
    assert result.wheel_labels[0] == "axle1/right"


def test_the_car_carries_its_weight_on_every_wheel(cooperrider: Params) -> None:
    """Statics: each wheel's normal force, along the contact normal inclined by the cone
    angle, carries one eighth of the car's weight (car body, two frames, four wheelsets):
    N cos(gamma0) = share within 1e-4 (the set's prescribed creep coefficients have no spin
    term, so no lateral creep force shares the load), and equals the single wheelset's at the
    same axle load within 1e-6."""
    mass = 44388.0 + 2.0 * 2918.9 + 4.0 * 1022.0
    share = mass * cooperrider.load.gravity / 8.0
    car = Simulation(cooperrider, 10.0, vehicle="car").run(0.3)
    normal = car.wheels["normal_force"][-1]
    assert normal.shape == (8,)
    vertical = normal * math.cos(cooperrider.wheelset.cone_angle)
    assert np.max(np.abs(vertical / share - 1.0)) < 1e-4
    load = dataclasses.replace(
        cooperrider.load, extra_axle_load=(44388.0 / 4.0 + 2918.9 / 2.0) * 9.81
    )
    lone = Simulation(dataclasses.replace(cooperrider, load=load), 10.0).run(0.3)
    assert np.max(np.abs(normal / lone.wheels["normal_force"][-1, 0] - 1.0)) < 1e-6
    assert not math.isnan(float(car.bodies["car"]["lateral"][-1]))
