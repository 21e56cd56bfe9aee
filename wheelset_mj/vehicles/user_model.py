"""A user's own MuJoCo model as a vehicle: an MJCF file, MJCF text or an ``mujoco.MjSpec`` that
names its wheelset bodies.

``user_model(source, wheelsets)`` wraps it; ``Simulation(params, speed, vehicle=that)`` then
declares two contact pairs on each named body (right and left wheel of ``params``'s wheel,
support and contact data; their track-frame origin is the body's position at the model's
initial pose, ``qpos0``) and runs it like any vehicle. Each named body's joints are read by
their kind and their world axis at ``qpos0``: slides along x, y, z are its longitudinal,
lateral and vertical freedoms, hinges about z, x, y its yaw, roll and spin (the spin hinge is
required: the wheelset rolls on it); a ball or free joint, or a joint on another axis, is
refused in one line. The model's own masses, inertias, joints, springs and actuators are kept as
they are (the parameter set's wheelset mass and primary suspension are not applied); each
wheelset carries the set's ``load.extra_axle_load`` on its body as for the single wheelset. On
``support.kind = rollers`` each wheelset gets an ideal roller pair (drawn as a mocap body
``rollers/<name>``), overlapping pairs refused as for a vehicle file. The user's spec is
copied, never changed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from contact_plugin import ContactSetup, SupportKind, declare_pairs, wheelset_pairs
from wheelset_mj.config.params import Params
from wheelset_mj.dofs import Dof
from wheelset_mj.errors import ParameterError
from wheelset_mj.track.support import PairMotion, moved_pairs
from wheelset_mj.vehicles.build import (
    ROLLER_MOCAP_PREFIX,
    BuiltVehicle,
    BuiltWheelset,
    add_axle_motors,
    add_roller_mocap,
    axle_motor_ids,
    check_roller_pairs,
    roller_mocaps,
)
from wheelset_mj.vehicles.data import VehicleData, WheelsetData

__all__ = ["UserModel", "build_user_model", "user_model", "wheelset_dofs"]

_SLIDES = {0: Dof.LONGITUDINAL, 1: Dof.LATERAL, 2: Dof.VERTICAL}
_HINGES = {2: Dof.YAW, 0: Dof.ROLL, 1: Dof.SPIN}


@dataclass(frozen=True)
class UserModel:
    """A user's MuJoCo model with its wheelset bodies named (front first)."""

    spec: mujoco.MjSpec
    wheelsets: tuple[str, ...]
    name: str = "user model"


def user_model(
    source: mujoco.MjSpec | str | Path, wheelsets: Sequence[str], name: str = "user model"
) -> UserModel:
    """A ``UserModel`` from an ``MjSpec``, the path of an MJCF file or MJCF text; ``wheelsets``:
    the names of its wheelset bodies, front first (at least one)."""
    if isinstance(source, mujoco.MjSpec):
        spec = source.copy()
    else:
        text = str(source)
        try:
            if text.lstrip().startswith("<"):
                spec = mujoco.MjSpec.from_string(text)
            else:
                spec = mujoco.MjSpec.from_file(text)
        except Exception as exc:  # MuJoCo raises ValueError for files and parse errors
            raise ParameterError(f"user model: cannot read {text[:60]!r} ({exc})") from None
    names = tuple(str(w) for w in wheelsets)
    if not names:
        raise ParameterError("user model: name at least one wheelset body (wheelsets=[...])")
    return UserModel(spec, names, name)


def wheelset_dofs(
    model: mujoco.MjModel, data: mujoco.MjData, body: int, name: str
) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """(dof, qpos) address of each of the six freedoms of body ``body`` in ``Dof`` order, -1
    where the body has no such joint (module docstring)."""
    dofs, qpos = [-1] * 6, [-1] * 6
    start, count = int(model.body_jntadr[body]), int(model.body_jntnum[body])
    for j in range(start, start + count):
        kind = int(model.jnt_type[j])
        axis = np.asarray(data.xaxis[j])
        k = int(np.argmax(np.abs(axis)))
        aligned = abs(abs(float(axis[k])) - 1.0) < 1e-9
        if kind == mujoco.mjtJoint.mjJNT_SLIDE and aligned:
            slot = _SLIDES[k]
        elif kind == mujoco.mjtJoint.mjJNT_HINGE and aligned:
            slot = _HINGES[k]
        else:
            raise ParameterError(
                f"user model: wheelset body '{name}' has a joint that is not a slide or hinge "
                "along x, y or z at its initial pose; give it slides and hinges on the track "
                "frame's axes"
            )
        if dofs[slot] >= 0:
            raise ParameterError(
                f"user model: wheelset body '{name}' has two joints for its "
                f"{Dof(slot).name.lower()}"
            )
        dofs[slot], qpos[slot] = int(model.jnt_dofadr[j]), int(model.jnt_qposadr[j])
    if dofs[Dof.SPIN] < 0:
        raise ParameterError(
            f"user model: wheelset body '{name}' has no spin hinge (a hinge about y): a "
            "wheelset must roll"
        )
    return tuple(dofs), tuple(qpos)


def build_user_model(
    user: UserModel,
    params: Params,
    timestep: float,
    setup_for: Callable[[Params], tuple[ContactSetup, np.ndarray | None]],
    check_rollers: bool = True,
    axle_motor: bool = False,
    motion: PairMotion | None = None,
) -> BuiltVehicle:
    """The ``BuiltVehicle`` of ``user`` (module docstring), with ``setup_for``, ``axle_motor``
    and ``motion`` as in ``wheelset_mj.vehicles.build.build_vehicle`` (the motor on each
    wheelset's spin hinge, which must then be named)."""
    spec = user.spec.copy()
    spec.option.timestep = timestep
    probe = spec.compile()
    data = mujoco.MjData(probe)
    mujoco.mj_kinematics(probe, data)
    setup, table = setup_for(params)
    pairs = []
    origins: dict[str, np.ndarray] = {}
    for name in user.wheelsets:
        body = mujoco.mj_name2id(probe, mujoco.mjtObj.mjOBJ_BODY, name)
        if body < 0:
            raise ParameterError(f"user model: no body named '{name}' (name a wheelset body)")
        origins[name] = np.array(data.xpos[body])
        pairs += wheelset_pairs(name, setup, tuple(float(x) for x in origins[name]), profile=table)
    entries = tuple(WheelsetData(n, "world", tuple(origins[n])) for n in user.wheelsets)
    vehicle = VehicleData(user.name, params.source, (), entries, (), source="<user model>")
    rollers = params.support.kind is SupportKind.ROLLERS
    if rollers:
        if check_rollers:
            check_roller_pairs(vehicle, origins, params.support.roller_radius)
        for name in user.wheelsets:
            add_roller_mocap(spec, name, origins[name], params)
    if axle_motor:
        add_axle_motors(spec, user.wheelsets, _spin_joints(probe, data, user.wheelsets))
    model = declare_pairs(spec, moved_pairs(pairs, motion))
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    built = []
    for k, name in enumerate(user.wheelsets):
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        dofs, qpos = wheelset_dofs(model, data, body, name)
        o = origins[name]
        built.append(
            BuiltWheelset(
                name,
                body,
                dofs,
                qpos,
                (2 * k, 2 * k + 1),
                params,
                setup,
                (float(o[0]), float(o[1]), float(o[2])),
            )  # fmt: skip
        )
    body_ids = [
        b
        for b in range(1, model.nbody)
        if not (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) or "").startswith(
            ROLLER_MOCAP_PREFIX
        )
    ]
    names = tuple(
        mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) or f"body{b}" for b in body_ids
    )
    mocaps = roller_mocaps(model, user.wheelsets) if rollers else ()
    return BuiltVehicle(
        vehicle=vehicle,
        model=model,
        spec=spec,
        wheelsets=tuple(built),
        body_names=names,
        body_ids=tuple(body_ids),
        roller_mocaps=mocaps,
        roller_radius=params.support.roller_radius if rollers else math.inf,
        axle_motors=axle_motor_ids(model, user.wheelsets) if axle_motor else (),
    )


def _spin_joints(model: mujoco.MjModel, data: mujoco.MjData, wheelsets: Sequence[str]) -> list[str]:
    """The name of each wheelset body's spin hinge (an axle motor's target)."""
    names = []
    for name in wheelsets:
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        dofs, _ = wheelset_dofs(model, data, body, name)
        joint = mujoco.mj_id2name(
            model, mujoco.mjtObj.mjOBJ_JOINT, int(model.dof_jntid[dofs[Dof.SPIN]])
        )
        if not joint:
            raise ParameterError(
                f"user model: wheelset body '{name}': its spin hinge has no name; name it "
                "(the axle motor is attached to it by name)"
            )
        names.append(joint)
    return names
