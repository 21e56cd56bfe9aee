"""Put a wheelset with its contact into a user's own MuJoCo model.

``add_wheelset(spec, parent, params, speed)`` attaches the parameterised wheelset of
``models/wheelset.xml`` under the body ``parent`` of the user's ``mujoco.MjSpec`` (a bogie
frame, a car body, or the world) and returns its two contact pairs; ``declare_pairs`` then
compiles the model with them. The contact is evaluated by the native component for whatever
kinematic tree holds the wheelset.

    spec = mujoco.MjSpec()                       # the user's model
    frame = spec.worldbody.add_body(name="frame", pos=[0, 0, 0.3])
    for axis in ([1, 0, 0], [0, 1, 0], [0, 0, 1]):
        frame.add_joint(type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
    pairs = add_wheelset(spec, "frame", params, speed=30.0, joints=("yaw", "roll", "spin"))
    model = declare_pairs(spec, pairs)   # the wheelset is body "axle1/wheelset"

The wheelset's track-frame origin (its nominal centre) is the parent's initial world position
plus ``pos``; joints not in ``joints`` are dropped (the parent then carries that freedom), and
the primary suspension of the parameter set stays on the joints that remain.

The parameter sets' primary suspension is lateral and longitudinal (with its yaw stiffness):
the single wheelset's frame is inertial and the wheelset rests on its contacts. A parent that
can move vertically (a slide with a vertical component or a free joint on its path to the
world) and that keeps the wheelset's ``vertical`` joint rests on the wheelset through that
joint, so it needs a vertical spring: ``vertical_suspension=(k_z [N/m], c_z [N s/m])`` (the
wheelset's primary vertical stiffness and damping, both sides together); without one
``add_wheelset`` refuses the joint in one line (drop "vertical" from ``joints`` to let the
parent carry that freedom instead).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np

from contact_plugin import (
    ContactSetup,
    CreepModel,
    GeometryModel,
    ParameterError,
    WheelPair,
    build_contact_setup,
    wheelset_pairs,
)
from wheelset_mj.config.params import Params
from wheelset_mj.models.builder import JOINT_NAMES, WHEELSET_BODY, build_spec


def add_wheelset(
    spec: mujoco.MjSpec,
    parent: str,
    params: Params,
    speed: float,
    prefix: str = "axle1/",
    pos: Sequence[float] = (0.0, 0.0, 0.0),
    joints: Sequence[str] = JOINT_NAMES,
    creep_model: CreepModel | str = CreepModel.LINEAR,
    kinematics: GeometryModel | str = GeometryModel.EXACT,
    setup: ContactSetup | None = None,
    profile: np.ndarray | None = None,
    vertical_suspension: tuple[float, float] = (0.0, 0.0),
) -> list[WheelPair]:
    """Attach a wheelset named ``prefix + "wheelset"`` under body ``parent`` of ``spec`` at
    ``pos`` (parent frame [m]) and return its two contact pairs (speed V [m/s]); ``setup``:
    the pairs' packed contact (default: ``creep_model`` and ``kinematics`` with the flange,
    ``forces.build_contact_setup``); ``profile``: a packed profile table
    (``ProfileContactSetup.pack``) making both pairs profile pairs; ``vertical_suspension``:
    the primary vertical spring (k_z [N/m], c_z [N s/m]) on the kept ``vertical`` joint
    (module docstring: required when the parent can move vertically)."""
    unknown = [j for j in joints if j not in JOINT_NAMES]
    if unknown:
        raise ParameterError(
            f"add_wheelset: unknown joint(s) {unknown}; choose from {', '.join(JOINT_NAMES)}"
        )
    target = spec.worldbody if parent == "world" else spec.body(parent)
    if target is None:
        raise ParameterError(f"add_wheelset: parent body '{parent}' does not exist in the spec")
    child = build_spec(params, spec.option.timestep)
    child.option.integrator = spec.option.integrator
    k_z, c_z = (float(x) for x in vertical_suspension)
    if not (math.isfinite(k_z) and math.isfinite(c_z) and k_z >= 0.0 and c_z >= 0.0):
        raise ParameterError(
            f"add_wheelset: vertical_suspension must be (k_z >= 0 [N/m], c_z >= 0 [N s/m]), "
            f"got {tuple(vertical_suspension)}"
        )
    for name in JOINT_NAMES:
        if name not in joints:
            child.delete(child.joint(name))
    if "vertical" in joints:
        child.joint("vertical").stiffness = [k_z, 0.0, 0.0]
        child.joint("vertical").damping = [c_z, 0.0, 0.0]
    frame = target.add_frame(pos=[float(p) for p in pos])
    frame.attach_body(child.body(WHEELSET_BODY), prefix, "")
    probe = spec.compile()
    body = mujoco.mj_name2id(probe, mujoco.mjtObj.mjOBJ_BODY, prefix + WHEELSET_BODY)
    data = mujoco.MjData(probe)
    mujoco.mj_kinematics(probe, data)
    origin = np.array(data.xpos[body])
    sprung = _vertically_free_ancestor(probe, data, int(probe.body_parentid[body]))
    if "vertical" in joints and k_z == 0.0 and sprung is not None:
        raise ParameterError(
            f"add_wheelset: the kept joint 'vertical' carries body '{sprung}', which can move "
            "vertically, but the wheelset has no vertical spring (it would sink through the "
            "axle); pass vertical_suspension=(k_z, c_z) or drop 'vertical' from joints"
        )
    if setup is None:
        setup = build_contact_setup(
            params, speed, CreepModel(creep_model), GeometryModel(kinematics), flange=True
        )
    return wheelset_pairs(
        prefix + WHEELSET_BODY, setup, tuple(float(x) for x in origin), profile=profile
    )


def _vertically_free_ancestor(model: mujoco.MjModel, data: mujoco.MjData, body: int) -> str | None:
    """The name of the first body from ``body`` up to the world that has a free joint or a
    slide with a vertical component (world z; after ``mj_kinematics``), or None."""
    while body > 0:
        for j in range(model.body_jntadr[body], model.body_jntadr[body] + model.body_jntnum[body]):
            kind = model.jnt_type[j]
            free = kind == mujoco.mjtJoint.mjJNT_FREE
            slide = kind == mujoco.mjtJoint.mjJNT_SLIDE and abs(data.xaxis[j][2]) > 1e-9
            if free or slide:
                return str(model.body(body).name)
        body = int(model.body_parentid[body])
    return None
