"""MjSpec builder of a driven roller rig, and the wheelset's axle motor.

The ideal rig (``[rig]`` absent or ``drive = "ideal"``) is ``wheelset_mj.models.builder``'s scene
unchanged: the support is the world and the mocap body "rollers" is only drawn. A driven rig
(``wheelset_mj.config.rig``) replaces that mocap body by rollers on hinge joints:

- ``common_shaft``: ONE body "roller_shaft" carrying both roller discs on ONE hinge
  "roller_shaft_spin", so the two roller speeds are equal by construction; inertia about the
  axis ``2 J_r`` (body) plus ``J_m`` (armature of the hinge: the motor and gear reflected to the
  shaft); one PI speed loop;
- ``independent``: bodies "roller_right" and "roller_left", each on its own hinge
  "roller_right_spin" / "roller_left_spin" with inertia ``J_r`` plus armature ``J_m`` and its own
  PI speed loop.

Every hinge turns about world +y through the roller axis, x = 0, z = -r0 - r_r below the
wheelset's nominal centre (the world origin), as the contact kernel's roller supports require
(``contact_plugin.component.pairs``, ``PairSlot.SUPPORT_DOF``). Rolling forward at V the rollers
turn at ``Omega = -V / r_r`` (their top surface moves at -V along x). The roller geometry seen by
the contact is still the analytic body of revolution (radius r_r, crown R_R), or with a
``[profiles]`` set the rail-head section revolved about the roller axis (profile pairs, one force
per contact point); the real spin enters every relative velocity, and the roller receives the
reaction (-F at each contact point and -M). The motor torque of each loop is ``pairs.DriveSlot``'s.

The wheelset's axle motor (``axle_motor=True``): a MuJoCo ``motor`` actuator named
``AXLE_MOTOR`` on the wheelset's spin hinge, ``ctrl`` = torque [N m] about +y (positive drives
the wheelset forward: traction; negative brakes), unlimited. On track the vehicle speed V stays
prescribed (the rails move at -V whatever the axle torque: a vehicle of infinite mass).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from contact_plugin import (
    DRIVE_T0,
    DRIVE_THETA_REF0,
    ContactSetup,
    DriveSlot,
    GeometryParam,
    RollerDrive,
    WheelPair,
    declare_pairs,
    drive_slots,
    drive_torques,
    set_drive_speed,
    wheelset_pairs,
)
from wheelset_mj.config.params import Params, SupportKind
from wheelset_mj.config.rig import DriveKind, RigParams
from wheelset_mj.models.builder import ROLLER_BODY, WHEELSET_BODY, BuiltModel, build_spec
from wheelset_mj.track.support import PairMotion, moved_pairs

AXLE_MOTOR = "axle_motor"
SHAFT_BODY = "roller_shaft"
SIDE_BODIES = ("roller_right", "roller_left")  # side 0 (y = -a0), side 1 (y = +a0)
ROLLER_MASS_DENSITY = 7850.0  # [kg/m^3] steel, for the drawn disc's mass only (no dynamic effect)
ROLLER_WIDTH = 0.14  # [m] drawn disc width


@dataclass(frozen=True)
class RigLayout:
    """Where the rollers of a built rig are: per side (right, left) its support body and the
    index of the shaft that carries it; per shaft its hinge name and qpos / qvel addresses."""

    drive: DriveKind
    support_bodies: tuple[str, ...]  # per contact pair (right, left of each wheelset)
    shaft_of_side: tuple[int, ...]  # per contact pair, the index of its shaft
    joints: tuple[str, ...]
    qpos: tuple[int, ...]
    dof: tuple[int, ...]
    shaft_inertia: float  # J about one hinge, body plus armature [kg m^2]
    n_drives: int  # 0 (free-wheeling: kp = ki = 0) or one per shaft


def is_driven(params: Params) -> bool:
    """True when ``params`` describes rollers on hinges (a driven ``[rig]`` on rollers); a
    ``[rig]`` section on track is ignored."""
    return params.support.kind is SupportKind.ROLLERS and params.rig_or_ideal.driven


def roller_speed_ref(params: Params, speed: float) -> float:
    """The rollers' nominal spin ``-V / r_r`` [rad/s] about +y at speed V [m/s]."""
    return -float(speed) / params.support.roller_radius


def _add_roller_body(
    spec: mujoco.MjSpec,
    params: Params,
    name: str,
    sides: tuple[int, ...],
    inertia: float,
    r0: float,
    centre: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> None:
    """A body on the roller axis (below the wheelset's nominal ``centre`` [m], world, at
    z = -r0 - r_r, ``r0`` [m] the contact geometry's nominal rolling radius) with one hinge
    about +y and the discs of ``sides``."""
    rig = params.rig_or_ideal
    rr = params.support.roller_radius
    a0 = params.wheelset.contact_half_distance
    body = spec.worldbody.add_body(name=name, pos=[centre[0], centre[1], centre[2] - r0 - rr])
    body.explicitinertial = True
    mass = ROLLER_MASS_DENSITY * math.pi * rr * rr * ROLLER_WIDTH * len(sides)
    body.mass = mass
    body.inertia = [inertia, inertia, inertia]
    body.ipos = [0.0, 0.0, 0.0]
    joint = body.add_joint(name=f"{name}_spin", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])
    joint.armature = rig.motor_inertia
    joint.damping = [0.0, 0.0, 0.0]
    joint.stiffness = [0.0, 0.0, 0.0]
    visual = {"contype": 0, "conaffinity": 0, "density": 0.0, "group": 1}
    for side in sides:
        sign = -1.0 if side == 0 else 1.0
        tag = "right" if side == 0 else "left"
        body.add_geom(
            name=f"{name}_disc_{tag}",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[rr, 0.5 * ROLLER_WIDTH, 0.0],
            pos=[0.0, sign * a0, 0.0],
            quat=[math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0],
            rgba=[0.5, 0.52, 0.58, 1.0],
            **visual,
        )
        body.add_geom(
            name=f"{name}_marker_{tag}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.03, 0.5 * ROLLER_WIDTH + 0.002, 0.45 * rr],
            pos=[0.0, sign * a0, 0.5 * rr],
            rgba=[0.9, 0.75, 0.2, 1.0],
            **visual,
        )
    half = a0 if len(sides) == 2 else 0.5 * a0
    offset = 0.0 if len(sides) == 2 else (-0.5 * a0 if sides[0] == 0 else 0.5 * a0)
    body.add_geom(
        name=f"{name}_axle",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[0.1, half, 0.0],
        pos=[0.0, offset, 0.0],
        quat=[math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0],
        rgba=[0.5, 0.52, 0.58, 1.0],
        **visual,
    )


def add_driven_rollers(
    spec: mujoco.MjSpec, params: Params, r0: float | None = None
) -> tuple[str, ...]:
    """Replace the drawn mocap rollers of ``spec`` by roller bodies on hinges (module
    docstring); returns the hinge names (one per shaft). ``r0`` [m]: the nominal rolling
    radius of the contact geometry that places the roller axis (default the wheelset's r0;
    a profile set's is its ``profiles.nominal_radius``)."""
    rig = params.rig_or_ideal
    r0 = params.wheelset.rolling_radius if r0 is None else float(r0)
    drawn = spec.body(ROLLER_BODY)
    if drawn is not None:
        spec.delete(drawn)
    if rig.drive is DriveKind.COMMON_SHAFT:
        _add_roller_body(spec, params, SHAFT_BODY, (0, 1), 2.0 * rig.roller_inertia, r0)
        return (f"{SHAFT_BODY}_spin",)
    for side, name in enumerate(SIDE_BODIES):
        _add_roller_body(spec, params, name, (side,), rig.roller_inertia, r0)
    return tuple(f"{name}_spin" for name in SIDE_BODIES)


def add_roller_pair(
    spec: mujoco.MjSpec,
    params: Params,
    prefix: str,
    centre: tuple[float, float, float],
    r0: float,
) -> tuple[tuple[str, ...], tuple[str, str]]:
    """The driven roller pair of one wheelset of a vehicle, under its nominal ``centre`` [m]
    (bodies ``<prefix>roller_shaft`` or ``<prefix>roller_right`` / ``_left``, as
    ``add_driven_rollers``); returns the hinge names (one per shaft) and the support body of
    each side (right, left)."""
    rig = params.rig_or_ideal
    if rig.drive is DriveKind.COMMON_SHAFT:
        name = prefix + SHAFT_BODY
        _add_roller_body(spec, params, name, (0, 1), 2.0 * rig.roller_inertia, r0, centre)
        return (f"{name}_spin",), (name, name)
    names = tuple(prefix + n for n in SIDE_BODIES)
    for side, name in enumerate(names):
        _add_roller_body(spec, params, name, (side,), rig.roller_inertia, r0, centre)
    return tuple(f"{n}_spin" for n in names), (names[0], names[1])


def roller_drives(params: Params, joints: tuple[str, ...], speed: float) -> list[RollerDrive]:
    """One PI speed loop per roller hinge of ``joints`` at speed V [m/s] (none when the rig
    free-wheels: ``speed_kp = speed_ki = 0``)."""
    return _drives(params, joints, speed)


def rig_layout(
    model: mujoco.MjModel,
    params: Params,
    joints: tuple[str, ...],
    support_bodies: tuple[str, ...],
    shaft_of_side: tuple[int, ...],
    n_drives: int,
) -> RigLayout:
    """The layout of a compiled rig's roller hinges (``RigLayout``)."""
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints]
    rig = params.rig_or_ideal
    return RigLayout(
        drive=rig.drive,
        support_bodies=support_bodies,
        shaft_of_side=shaft_of_side,
        joints=joints,
        qpos=tuple(int(model.jnt_qposadr[j]) for j in ids),
        dof=tuple(int(model.jnt_dofadr[j]) for j in ids),
        shaft_inertia=rig.shaft_inertia,
        n_drives=n_drives,
    )


def add_axle_motor(spec: mujoco.MjSpec) -> None:
    """A motor actuator ``AXLE_MOTOR`` on the wheelset's spin hinge (ctrl = torque [N m])."""
    act = spec.add_actuator(name=AXLE_MOTOR, target="spin", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.set_to_motor()
    act.ctrllimited = False


def _drives(params: Params, joints: tuple[str, ...], speed: float) -> list[RollerDrive]:
    rig: RigParams = params.rig_or_ideal
    if rig.speed_kp == 0.0 and rig.speed_ki == 0.0:
        return []  # free-wheeling rollers: no motor
    w = roller_speed_ref(params, speed)
    return [RollerDrive(j, rig.speed_kp, rig.speed_ki, rig.torque_limit, w) for j in joints]


def build_scene(
    params: Params,
    dt: float,
    setup: ContactSetup,
    speed: float,
    axle_motor: bool = False,
    profile: np.ndarray | None = None,
    motion: PairMotion | None = None,
) -> tuple[BuiltModel, RigLayout | None]:
    """The scene of ``params`` with its contact pairs (and roller drives) declared; the layout
    of the driven rollers, or None for rails and the ideal rig. ``profile``: the packed
    profile table (``ProfileContactSetup.pack``) making both pairs profile pairs (no flange
    spring; ``wheelset_mj.sim.profile_contact``); on a driven rig each profile pair's support
    is its roller body, whose real spin enters the relative velocity of every contact point
    and which receives each point's reaction (``contact_plugin.component.native``, step 4).
    ``motion``: the pairs' supports moved (``wheelset_mj.track.support``, e.g. the rollers
    playing back a track's irregularity). The roller axis is placed at ``z = -R0 - r_r`` with
    R0 the pair geometry's nominal radius (``GeometryParam.R0``), the axis the contact kernel
    turns the support about."""
    spec = build_spec(params, dt)
    if axle_motor:
        add_axle_motor(spec)
    layout: RigLayout | None = None
    drives: list[RollerDrive] = []
    if is_driven(params):
        joints = add_driven_rollers(spec, params, float(setup.geometry[GeometryParam.R0]))
        common = params.rig_or_ideal.drive is DriveKind.COMMON_SHAFT
        bodies = (SHAFT_BODY, SHAFT_BODY) if common else SIDE_BODIES
        pairs = [
            WheelPair(
                WHEELSET_BODY, side, setup, bodies[side], (0.0, 0.0, 0.0),
                flange=(side == 0 and profile is None), profile=profile,
            )
            for side in (0, 1)
        ]  # fmt: skip
        drives = _drives(params, joints, speed)
        model = declare_pairs(spec, moved_pairs(pairs, motion), drives)
        ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints]
        rig = params.rig_or_ideal
        layout = RigLayout(
            drive=rig.drive,
            support_bodies=(bodies[0], bodies[1]),
            shaft_of_side=(0, 0) if common else (0, 1),
            joints=joints,
            qpos=tuple(int(model.jnt_qposadr[j]) for j in ids),
            dof=tuple(int(model.jnt_dofadr[j]) for j in ids),
            shaft_inertia=rig.shaft_inertia,
            n_drives=len(drives),
        )
    else:
        pairs = moved_pairs(wheelset_pairs(WHEELSET_BODY, setup, profile=profile), motion)
        model = declare_pairs(spec, pairs)
    body_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, WHEELSET_BODY)
    roller_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, ROLLER_BODY)
    roller_mocap = int(model.body_mocapid[roller_id]) if roller_id >= 0 else -1
    built = BuiltModel(model=model, spec=spec, wheelset_body=body_id, roller_mocap=roller_mocap)
    return built, layout


class DrivenRig:
    """Run-time side of a driven rig: start, speed set point, and per-sample roller series.

    Recorded per kept sample: ``roller_speed`` (n, 2) [rad/s], the spin of the roller under
    each wheel (right, left) about +y (``-V / r_r`` at nominal rolling), and
    ``roller_torque`` (n, n_drives) [N m], each motor's torque about +y (empty columns for
    free-wheeling rollers).
    """

    def __init__(self, model: mujoco.MjModel, layout: RigLayout, n_pairs: int = 2) -> None:
        self.model = model
        self.layout = layout
        self.n_pairs = n_pairs
        self._speeds: list[np.ndarray] = []
        self._torques: list[np.ndarray] = []
        self._first = 0

    def reset(self, data: mujoco.MjData, params: Params, speed: float) -> None:
        """Rollers at angle 0 turning at ``-V / r_r``, each loop's set point there with its
        reference angle restarted at t = 0 (after ``mj_resetData``)."""
        w = roller_speed_ref(params, speed)
        for qpos, dof in zip(self.layout.qpos, self.layout.dof, strict=True):
            data.qpos[qpos] = 0.0
            data.qvel[dof] = w
        for k in range(self.layout.n_drives):
            slots = drive_slots(self.model, k)
            slots[DriveSlot.SPEED_REF] = w
            slots[DRIVE_THETA_REF0] = 0.0
            slots[DRIVE_T0] = float(data.time)
        self._speeds, self._torques, self._first = [], [], 0

    def set_speed(self, data: mujoco.MjData, params: Params, speed: float) -> None:
        """Every loop's set point to ``-V / r_r`` for vehicle speed V [m/s] from now on."""
        w = roller_speed_ref(params, speed)
        for k in range(self.layout.n_drives):
            set_drive_speed(self.model, data, k, w)

    def roller_speeds(self, data: mujoco.MjData) -> np.ndarray:
        """(pairs,) spin of the roller under each wheel (right, left of each wheelset) [rad/s]
        about +y."""
        dof = self.layout.dof
        return np.array([data.qvel[dof[s]] for s in self.layout.shaft_of_side])

    def motor_torques(self, data: mujoco.MjData) -> np.ndarray:
        """(n_drives,) each motor's last torque [N m] about +y."""
        return np.array(drive_torques(data, self.n_pairs, self.layout.n_drives))

    def record(self, index: int, data: mujoco.MjData) -> None:
        """Keep sample ``index`` (index 0 restarts the series)."""
        if index == 0:
            self._speeds, self._torques = [], []
        self._speeds.append(self.roller_speeds(data))
        self._torques.append(self.motor_torques(data))

    def series(self, first: int, kept: int) -> dict[str, np.ndarray]:
        """The recorded ``roller_speed`` and ``roller_torque`` of samples ``first..kept-1``."""
        n_drives = self.layout.n_drives
        speeds = np.array(self._speeds[first:kept]).reshape(-1, len(self.layout.shaft_of_side))
        rows = len(speeds)  # reshape(-1, 0) cannot infer the rows of a free-wheeling rig
        torques = np.array(self._torques[first:kept]).reshape(rows, n_drives)
        return {"roller_speed": speeds, "roller_torque": torques}


__all__ = [
    "AXLE_MOTOR",
    "SHAFT_BODY",
    "SIDE_BODIES",
    "DrivenRig",
    "RigLayout",
    "add_axle_motor",
    "add_driven_rollers",
    "add_roller_pair",
    "build_scene",
    "is_driven",
    "rig_layout",
    "roller_drives",
    "roller_speed_ref",
]
