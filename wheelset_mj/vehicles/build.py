"""Build a vehicle (``wheelset_mj.vehicles.data``) as a MuJoCo model with its contact pairs.

The tree: every ``[[body]]`` under its parent with its joints (relative to the parent, at the
body origin, in the file's order; a joint's spring and damper are MuJoCo joint springs), every
wheelset attached with ``wheelset_mj.models.embed.add_wheelset`` (its six joints relative to
its parent, the parameter set's primary suspension on them), then every ``[[spring]]`` as a
MuJoCo fixed tendon of the joints between its two bodies:

    L = sum_j c_j q_j,   c_j = e . (d_j(b) - d_j(a))                                  (1)

where d_j(X) is the motion of the element's point P (translational element; P = ``at`` in body
b's frame) or the rotation (torsional element) that a unit q_j of joint j gives body X, at the
nominal pose: a slide along unit a gives d = a; a hinge about unit w through its anchor c gives
d = w x (P - c) for a translational element and d = w for a torsional one. Joints shared by
the two bodies' paths cancel; a wheelset's spin hinge is left out (the element acts on its axle
box). So every element is a linear spring-damper in the joint coordinates, first order in the
rotations, the same kinematics as the primary suspension; its dead band ``clearance`` is the
tendon's spring length range ``[-clearance, clearance]`` (MuJoCo's dead-band tendon spring).

Supports: on track every pair's support is the world (rails); on the roller rig each wheelset
gets its own roller pair at its nominal position: ideal (the pairs' support curvature 1/r_r,
surface speed analytic), drawn as a mocap body ``rollers/<wheelset>`` that the simulation
turns, or with a driven ``[rig]`` real roller bodies on hinges below it
(``wheelset_mj.models.rig.add_roller_pair``: one common shaft or one hinge per roller, each
with its PI speed loop), the pairs' supports.
A rig whose roller pairs would overlap (two wheelsets on one line closer than 2 r_r) is refused.

The static axle load: ``axle_load = "params"`` applies the set's ``load.extra_axle_load`` on the
wheelset body; ``"sprung"`` applies the weight of the modelled bodies above it (each body's
weight split equally among the wheelsets of its subtree), so that in statics every wheel
carries its share of the vehicle's weight.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from contact_plugin import ContactSetup, GeometryParam, SupportKind, WheelPair, declare_pairs
from wheelset_mj.config.params import LoadParams, Params
from wheelset_mj.errors import ParameterError
from wheelset_mj.models.builder import WHEELSET_BODY
from wheelset_mj.models.embed import add_wheelset
from wheelset_mj.models.rig import (
    AXLE_MOTOR,
    RigLayout,
    add_roller_pair,
    is_driven,
    rig_layout,
    roller_drives,
)
from wheelset_mj.track.support import PairMotion, moved_pairs
from wheelset_mj.vehicles.data import (
    AXES,
    BODY_JOINTS,
    WHEELSET_JOINTS,
    WORLD,
    AxleLoad,
    BodyData,
    SpringData,
    VehicleData,
)

__all__ = [
    "BuiltVehicle",
    "BuiltWheelset",
    "ROLLER_MOCAP_PREFIX",
    "add_axle_motors",
    "add_roller_mocap",
    "axle_motor_ids",
    "build_vehicle",
    "check_roller_pairs",
    "roller_mocaps",
    "mujoco_body_name",
    "wheelset_params",
]

ROLLER_MOCAP_PREFIX = "rollers/"
_JOINT_TYPES = {"slide": mujoco.mjtJoint.mjJNT_SLIDE, "hinge": mujoco.mjtJoint.mjJNT_HINGE}


@dataclass(frozen=True)
class BuiltWheelset:
    """One wheelset of a built vehicle."""

    name: str  # the vehicle file's name
    body: int  # MuJoCo body id
    dofs: tuple[int, ...]  # dof index of each of its six joints in ``Dof`` order, -1 if absent
    qpos: tuple[int, ...]  # qpos address of each, -1 if absent
    pairs: tuple[int, int]  # indices of its right and left contact pairs
    params: Params  # its parameter set (axle load resolved)
    setup: ContactSetup
    origin: tuple[float, float, float]  # nominal centre, world [m]


@dataclass(frozen=True)
class BuiltVehicle:
    """A compiled vehicle and the indices the simulation and the analyses need."""

    vehicle: VehicleData
    model: mujoco.MjModel
    spec: mujoco.MjSpec
    wheelsets: tuple[BuiltWheelset, ...]  # file order (front first)
    body_names: tuple[str, ...]  # every body's vehicle name: bodies, then wheelsets
    body_ids: tuple[int, ...]  # their MuJoCo ids
    roller_mocaps: tuple[int, ...]  # mocap index of each wheelset's drawn roller pair (rig)
    roller_radius: float  # r_r [m] (inf on track)
    rig: RigLayout | None = None  # the driven rollers' hinges ([rig] drive), None otherwise
    axle_motors: tuple[int, ...] = ()  # actuator id of each wheelset's axle motor (or none)

    @property
    def n_pairs(self) -> int:
        """Contact pairs (two per wheelset)."""
        return 2 * len(self.wheelsets)

    def lateral_dofs(self, wheelsets_only: bool = False) -> tuple[int, ...]:
        """Dofs of the lateral motions (lateral slides, yaw and roll hinges) of every body, or
        of the wheelsets only (their joints relative to their parents: the hunting mode's
        signature, which a slow drift of the whole vehicle on its creep forces lacks), for
        ``any_model.RollingState``."""
        wheelset_prefixes = tuple(f"{w.name}/" for w in self.wheelsets)
        out = []
        for j in range(self.model.njnt):
            name = mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_JOINT, j) or ""
            if name.rsplit("/", 1)[-1] not in ("lateral", "yaw", "roll"):
                continue
            if wheelsets_only and not name.startswith(wheelset_prefixes):
                continue
            out.append(int(self.model.jnt_dofadr[j]))
        return tuple(out)

    def dof_names(self) -> tuple[str, ...]:
        """Every dof's joint name (``<body>/<joint>``)."""
        return tuple(
            mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_JOINT, int(j)) or ""
            for j in self.model.dof_jntid
        )


def mujoco_body_name(vehicle: VehicleData, name: str) -> str:
    """The MuJoCo body name of vehicle body ``name`` (a wheelset is ``<name>/wheelset``)."""
    if any(w.name == name for w in vehicle.wheelsets):
        return f"{name}/{WHEELSET_BODY}"
    return name


def _joint_name(body: str, joint: str) -> str:
    return f"{body}/{joint}"


def sprung_loads(vehicle: VehicleData, gravity: float) -> dict[str, float]:
    """Per wheelset the weight [N] of the modelled bodies above it (module docstring)."""
    below: dict[str, list[str]] = {b.name: [] for b in vehicle.bodies}
    for ws in vehicle.wheelsets:
        parent = ws.parent
        while parent != WORLD:
            below[parent].append(ws.name)
            parent = vehicle.parent_of(parent)
    loads = {ws.name: 0.0 for ws in vehicle.wheelsets}
    for body in vehicle.bodies:
        carried = below[body.name]
        for name in carried:
            loads[name] += body.mass * gravity / len(carried)
    return loads


def wheelset_params(vehicle: VehicleData, params: Params) -> dict[str, Params]:
    """Each wheelset's parameter set: ``params`` with its axle load resolved."""
    sprung = sprung_loads(vehicle, params.load.gravity)
    out = {}
    for ws in vehicle.wheelsets:
        if ws.axle_load is AxleLoad.SPRUNG:
            load = LoadParams(extra_axle_load=sprung[ws.name], gravity=params.load.gravity)
            out[ws.name] = dataclasses.replace(params, load=load)
        else:
            out[ws.name] = params
    return out


def _add_body(spec: mujoco.MjSpec, body: BodyData, half_width: float) -> None:
    parent = spec.worldbody if body.parent == WORLD else spec.body(body.parent)
    node = parent.add_body(name=body.name, pos=list(body.pos))
    node.explicitinertial = True
    node.mass = body.mass
    node.inertia = list(body.inertia)
    node.ipos = [0.0, 0.0, 0.0]
    size = body.size if body.size is not None else (1.0, half_width, 0.1)
    node.add_geom(
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=list(size),
        contype=0,
        conaffinity=0,
        group=2,
        density=0.0,
        rgba=[0.3, 0.45, 0.6, 0.5],
    )
    for joint in body.joints:
        kind, axis = BODY_JOINTS[joint.name]
        mj = node.add_joint(name=_joint_name(body.name, joint.name), type=_JOINT_TYPES[kind])
        mj.axis = list(axis)
        mj.stiffness = [joint.stiffness, 0.0, 0.0]
        mj.damping = [joint.damping, 0.0, 0.0]
        mj.springref = 0.0


def _path_joints(model: mujoco.MjModel, body: int, skip: set[int]) -> list[int]:
    """Joint ids on the path from the world to ``body`` (``skip`` excluded)."""
    out: list[int] = []
    while body > 0:
        start, count = int(model.body_jntadr[body]), int(model.body_jntnum[body])
        out.extend(j for j in range(start, start + count) if j not in skip)
        body = int(model.body_parentid[body])
    return out


def tendon_coefficients(
    model: mujoco.MjModel, data: mujoco.MjData, spring: SpringData, ids: tuple[int, int],
    skip: set[int],
) -> dict[int, float]:  # fmt: skip
    """Eq (1)'s c_j per joint id for ``spring`` between bodies ``ids`` (0 is the world), at
    the kinematics of ``data`` (the nominal pose)."""
    e = np.array(AXES[spring.axis])
    b = ids[1]
    point = data.xpos[b] + data.xmat[b].reshape(3, 3) @ np.array(spring.at)
    coef: dict[int, float] = {}
    for sign, body in ((1.0, ids[1]), (-1.0, ids[0])):
        for j in _path_joints(model, body, skip):
            axis = np.array(data.xaxis[j])
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE:
                motion = np.zeros(3) if spring.rotational else axis
            elif spring.rotational:
                motion = axis
            else:
                motion = np.cross(axis, point - data.xanchor[j])
            coef[j] = coef.get(j, 0.0) + sign * float(e @ motion)
    scale = 1.0 + float(np.max(np.abs(point)))
    return {j: c for j, c in coef.items() if abs(c) > 1e-12 * scale}


def check_roller_pairs(vehicle: VehicleData, origins: dict[str, np.ndarray], radius: float) -> None:
    """Refuse roller pairs that would overlap: two wheelsets on one line (same y) closer than
    the roller diameter 2 r_r (``origins``: each wheelset's nominal centre [m])."""
    names = [w.name for w in vehicle.wheelsets]
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            dx = abs(float(origins[a][0] - origins[b][0]))
            same_line = abs(float(origins[a][1] - origins[b][1])) < 1e-9
            if same_line and dx <= 2.0 * radius:
                raise ParameterError(
                    f"{vehicle.source}: wheelsets '{a}' and '{b}' are {dx:.4g} m apart, not more "
                    f"than the roller diameter 2 r_r = {2.0 * radius:.4g} m: their roller pairs "
                    "would overlap (use support.roller_radius < "
                    f"{0.5 * dx:.4g} m or place the wheelsets further apart)"
                )


def roller_mocaps(model: mujoco.MjModel, wheelsets: Sequence[str]) -> tuple[int, ...]:
    """The mocap index of each wheelset's drawn roller pair (``add_roller_mocap``)."""
    return tuple(
        int(
            model.body_mocapid[
                mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, ROLLER_MOCAP_PREFIX + name)
            ]
        )
        for name in wheelsets
    )


def add_roller_mocap(spec: mujoco.MjSpec, name: str, origin: np.ndarray, params: Params) -> None:
    rr = params.support.roller_radius
    r0, a0 = params.wheelset.rolling_radius, params.wheelset.contact_half_distance
    body = spec.worldbody.add_body(
        name=ROLLER_MOCAP_PREFIX + name,
        pos=[float(origin[0]), float(origin[1]), float(origin[2]) - r0 - rr],
        mocap=True,
    )
    for sign in (-1.0, 1.0):
        body.add_geom(
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[rr, 0.07, 0.0],
            pos=[0.0, sign * a0, 0.0],
            euler=[0.5 * math.pi, 0.0, 0.0],
            contype=0,
            conaffinity=0,
            group=2,
            rgba=[0.5, 0.5, 0.45, 1.0],
        )
        body.add_geom(
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.03, 0.072, 0.45 * rr],
            pos=[0.0, sign * a0, 0.5 * rr],
            contype=0,
            conaffinity=0,
            group=2,
            rgba=[0.9, 0.75, 0.2, 1.0],
        )


def add_axle_motors(spec: mujoco.MjSpec, wheelsets: Sequence[str], spins: Sequence[str]) -> None:
    """A motor actuator ``<wheelset>/axle_motor`` on each wheelset's spin hinge ``spins[k]``
    (``ctrl`` = axle torque [N m] about +y: positive drives forward, negative brakes;
    unlimited), as the single wheelset's ``models.rig.add_axle_motor``."""
    for name, spin in zip(wheelsets, spins, strict=True):
        act = spec.add_actuator(
            name=f"{name}/{AXLE_MOTOR}", target=spin, trntype=mujoco.mjtTrn.mjTRN_JOINT
        )
        act.set_to_motor()
        act.ctrllimited = False


def axle_motor_ids(model: mujoco.MjModel, wheelsets: Sequence[str]) -> tuple[int, ...]:
    """The actuator id of each wheelset's axle motor (``add_axle_motors``)."""
    return tuple(
        mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{name}/{AXLE_MOTOR}")
        for name in wheelsets
    )


def build_vehicle(
    vehicle: VehicleData,
    params: Params,
    timestep: float,
    setup_for: Callable[[Params], tuple[ContactSetup, np.ndarray | None]],
    speed: float,
    check_rollers: bool = True,
    axle_motor: bool = False,
    motion: PairMotion | None = None,
) -> BuiltVehicle:
    """Compile ``vehicle`` on ``params.support`` with its contact pairs declared (``motion``:
    their rails or rollers moved, ``wheelset_mj.track.support``).

    ``setup_for(params)`` packs one wheelset's contact (the simulation's creep law, kinematics,
    flange and law data; ``forces.build_contact_setup``) and its packed profile table (None:
    the dicone's analytic pairs; a table: profile pairs); ``speed`` V [m/s] is only written
    into the pairs' nominal settings. ``check_rollers=False`` lets ideal roller pairs overlap
    (only for the mathematical limit r_r -> infinity at a fixed wheelbase); ``axle_motor``:
    a motor on every wheelset's axle (``add_axle_motors``)."""
    per_ws = wheelset_params(vehicle, params)
    spec = mujoco.MjSpec()
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = [0.0, 0.0, -params.load.gravity]
    half_width = params.wheelset.contact_half_distance
    for body in vehicle.bodies:
        _add_body(spec, body, half_width)
    pairs: list[WheelPair] = []
    setups: dict[str, ContactSetup] = {}
    origins: dict[str, np.ndarray] = {}
    for ws in vehicle.wheelsets:
        setups[ws.name], table = setup_for(per_ws[ws.name])
        parent = "world" if ws.parent == WORLD else ws.parent
        attached = add_wheelset(
            spec, parent, per_ws[ws.name], speed, prefix=f"{ws.name}/", pos=ws.pos,
            joints=ws.joints, setup=setups[ws.name], profile=table,
        )  # fmt: skip
        pairs += attached
        origins[ws.name] = np.array(attached[0].origin)
    names_ws = [w.name for w in vehicle.wheelsets]
    if axle_motor:
        for ws in vehicle.wheelsets:
            if "spin" not in ws.joints:
                raise ParameterError(
                    f"{vehicle.source}: [[wheelset]] '{ws.name}' has no spin joint: an axle "
                    "motor turns the axle on it (add 'spin' to its joints, or run without "
                    "the motor)"
                )
        add_axle_motors(spec, names_ws, [f"{n}/spin" for n in names_ws])
    rollers = params.support.kind is SupportKind.ROLLERS
    driven = is_driven(params)
    hinges: list[str] = []
    drives = []
    supports: list[str] = []
    shaft_of_side: list[int] = []
    if rollers:
        if check_rollers:
            check_roller_pairs(vehicle, origins, params.support.roller_radius)
        for k, ws in enumerate(vehicle.wheelsets):
            if not driven:
                add_roller_mocap(spec, ws.name, origins[ws.name], params)
                continue
            o = origins[ws.name]
            r0 = float(setups[ws.name].geometry[GeometryParam.R0])
            joints, bodies = add_roller_pair(
                spec, per_ws[ws.name], f"{ws.name}/", (float(o[0]), float(o[1]), float(o[2])), r0
            )
            first = len(hinges)
            hinges += joints
            supports += bodies
            shaft_of_side += [first, first + len(joints) - 1]
            for side in (0, 1):
                pair = pairs[2 * k + side]
                pairs[2 * k + side] = dataclasses.replace(pair, support_body=bodies[side])
        if driven:
            drives = roller_drives(params, tuple(hinges), speed)
    if vehicle.springs:
        probe = spec.compile()
        probe_data = mujoco.MjData(probe)
        mujoco.mj_kinematics(probe, probe_data)
        spin = {
            mujoco.mj_name2id(probe, mujoco.mjtObj.mjOBJ_JOINT, f"{w.name}/spin")
            for w in vehicle.wheelsets
        } - {-1}
        for spring in vehicle.springs:
            ids = tuple(
                0
                if b == WORLD
                else mujoco.mj_name2id(
                    probe, mujoco.mjtObj.mjOBJ_BODY, mujoco_body_name(vehicle, b)
                )
                for b in spring.bodies
            )
            coef = tendon_coefficients(probe, probe_data, spring, (ids[0], ids[1]), spin)
            tendon = spec.add_tendon(name=f"spring/{spring.name}")
            tendon.stiffness = [spring.stiffness, 0.0, 0.0]
            tendon.damping = [spring.damping, 0.0, 0.0]
            tendon.springlength = [-spring.clearance, spring.clearance]
            for j in sorted(coef):
                name = mujoco.mj_id2name(probe, mujoco.mjtObj.mjOBJ_JOINT, j)
                tendon.wrap_joint(name, coef[j])
    model = declare_pairs(spec, moved_pairs(pairs, motion), drives)
    layout = None
    if driven and rollers:
        layout = rig_layout(
            model, params, tuple(hinges), tuple(supports), tuple(shaft_of_side), len(drives)
        )
    built_ws = []
    for k, ws in enumerate(vehicle.wheelsets):
        dofs, qpos = [], []
        for joint in WHEELSET_JOINTS:
            jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{ws.name}/{joint}")
            dofs.append(int(model.jnt_dofadr[jid]) if jid >= 0 else -1)
            qpos.append(int(model.jnt_qposadr[jid]) if jid >= 0 else -1)
        built_ws.append(
            BuiltWheelset(
                name=ws.name,
                body=mujoco.mj_name2id(
                    model, mujoco.mjtObj.mjOBJ_BODY, mujoco_body_name(vehicle, ws.name)
                ),
                dofs=tuple(dofs),
                qpos=tuple(qpos),
                pairs=(2 * k, 2 * k + 1),
                params=per_ws[ws.name],
                setup=setups[ws.name],
                origin=(
                    float(origins[ws.name][0]),
                    float(origins[ws.name][1]),
                    float(origins[ws.name][2]),
                ),
            )
        )
    names = vehicle.body_names
    ids = tuple(
        mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, mujoco_body_name(vehicle, n))
        for n in names
    )
    mocaps = (
        roller_mocaps(model, [w.name for w in vehicle.wheelsets]) if rollers and not driven else ()
    )
    return BuiltVehicle(
        vehicle=vehicle,
        model=model,
        spec=spec,
        wheelsets=tuple(built_ws),
        body_names=names,
        body_ids=ids,
        roller_mocaps=mocaps,
        roller_radius=params.support.roller_radius if rollers else math.inf,
        rig=layout,
        axle_motors=axle_motor_ids(model, names_ws) if axle_motor else (),
    )
