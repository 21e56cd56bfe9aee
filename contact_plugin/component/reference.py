"""An independent reference of the native kernel (``native.pairs_passive_nb``) for any model.

It shares the pure contact law with the kernel (the contact geometry
``geometry.contact.wheel_contact``, the Hertz normal force and creep law
``forces.contact_law_nb``, a profile wheel's contacts ``profile_law.profile_wheel_law_nb``, the
flange spring ``forces.flange_force``) and nothing of the kernel's MuJoCo side: here the body
state comes from MuJoCo's own kinematics and the forces go through MuJoCo's own
``mj_applyFT``, where the kernel walks ``cdof`` and ``subtree_com`` itself. Per pair k of the
block (``pairs.BLOCK_NAME``, found by name) with wheel body b:

1. pose: centre ``xpos[b] - origin``, rotation ``xmat[b]`` (world <- body); twist from
   ``mj_objectVelocity(..., mjOBJ_BODY, b, flg_local=0)``: [angular, linear] at the body
   origin in world axes; the linear one minus the frame speed along x;
2. a moved support (``PairSlot.MOTION``: ``geometry.support_motion``): the support frame S of
   the table at ``u = phase + rate t`` (scipy's Hermite spline and rotation,
   ``support_frame_ref``); the wheel state relative to it, in S axes, by matrix products:
   ``c_S = R_s^T (c - d)``, ``R_S = R_s^T R``, ``v_S = R_s^T (v - d' - w x (c - d) - Omega e_z
   x (c - x_pivot e_x))``, ``omega_S = R_s^T (omega - w - Omega e_z)``; after the contact law
   the records' points ``d + R_s p`` and vectors ``R_s F`` are the track frame's, the wheel
   takes those and a roller body the S values (its nominal body stands for the moved one);
3. a roller on its own hinge (``PairSlot.SUPPORT_DOF``): the roller turns at ``Omega``
   (its ``qvel``) instead of the ideal ``-V kappa``; the wheel's twist relative to the roller
   gains the rigid rotation ``(-V kappa - Omega)`` about the roller axis (+y through
   x = 0, z = -r0 - 1/kappa of the track frame): angular ``+= s y``, linear at the centre
   ``+= s y x (c - a)`` with ``a`` a point of the axis;
4. the contact law fills the pair's record (warm start updated), the force F at its world
   point and the spin moment M go to ``qfrc_passive`` by ``mj_applyFT`` on b, and their
   negatives on the support body (a roller), if any;
5. the flange pair adds ``(0, f(v), 0)`` (``R_s`` of it on a moved support) at the wheel
   body's origin;
6. each drive adds ``clip(kp (w_ref - w) + ki (theta_ref(t) - theta), -limit, limit)`` on its
   hinge and records it.

Slow (Python per pair and step); ``tests/contact_plugin/test_reference_kernel.py`` holds the
kernel equal to it on the single wheelset, the bogie, a driven rig and profile pairs.
"""

from __future__ import annotations

import mujoco
import numpy as np

from contact_plugin.component.forces import (
    N_CONTACT,
    N_WHEEL_OUTPUTS,
    ContactParam,
    WheelOut,
    contact_law_nb,
    flange_force,
)
from contact_plugin.component.pairs import (
    BLOCK_MAGIC,
    CONTACT_START,
    DRIVE_STRIDE,
    DRIVE_T0,
    DRIVE_THETA_REF0,
    GEOMETRY_START,
    HEADER_SIZE,
    PAIR_STRIDE,
    RECORD_START,
    USERDATA_PER_PAIR,
    BlockHeader,
    DriveSlot,
    PairSlot,
    block_matches,
    find_block,
    userdata_size,
)
from contact_plugin.component.profile_law import (
    CONTACT_REGION,
    N_CONTACT_OUTPUTS,
    ContactOut,
    profile_wheel_law_nb,
)
from contact_plugin.component.validate import block_problem_nb
from contact_plugin.geometry.contact import wheel_contact
from contact_plugin.geometry.exact import N_OUT as N_GEOMETRY_OUT
from contact_plugin.geometry.exact import GeometryParam
from contact_plugin.geometry.profiles.setup import MAX_CONTACTS
from contact_plugin.geometry.support_motion import MotionFrame, support_frame_ref


def _body_state(
    model: mujoco.MjModel, data: mujoco.MjData, body: int, origin: np.ndarray, frame_speed: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(centre, rotation, linear velocity, angular velocity) of ``body`` in the pair's frame."""
    twist = np.zeros(6)
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, body, twist, 0)
    centre = np.array(data.xpos[body]) - origin
    rot = np.array(data.xmat[body]).reshape(3, 3)
    linvel = twist[3:].copy()
    linvel[0] -= frame_speed
    return centre, rot, linvel, twist[:3].copy()


def _apply(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    force: np.ndarray,
    torque: np.ndarray,
    point: np.ndarray,
    wheel: int,
    support: int,
) -> None:
    """``force`` and ``torque`` at world ``point`` on ``wheel``; the reaction on ``support``."""
    mujoco.mj_applyFT(model, data, force, torque, point, wheel, data.qfrc_passive)
    if support >= 0:
        mujoco.mj_applyFT(model, data, -force, -torque, point, support, data.qfrc_passive)


def reference_passive(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """ADD every pair's and drive's generalized force to ``data.qfrc_passive`` and write the
    records, warm starts and drive torques into the block's userdata (module docstring); a
    model without a block of this layout is left untouched, as the kernel leaves it."""
    block = find_block(model)
    if block is None or block.size < HEADER_SIZE or not block_matches(block):
        return
    if block[BlockHeader.MAGIC] != BLOCK_MAGIC:
        return
    if block_problem_nb(block, model.nbody, model.nv, model.nq, model.nuserdata) != 0:
        return
    n_pairs, n_drives = int(block[BlockHeader.N_PAIRS]), int(block[BlockHeader.N_DRIVES])
    start = int(block[BlockHeader.USERDATA_START])
    n_user = userdata_size(n_pairs, n_drives, int(block[BlockHeader.N_CONTACT_REGIONS]))
    user = data.userdata[start : start + n_user]
    for k in range(n_pairs):
        slots = block[HEADER_SIZE + k * PAIR_STRIDE : HEADER_SIZE + (k + 1) * PAIR_STRIDE]
        _pair(model, data, block, slots, user[k * USERDATA_PER_PAIR :], user)
    drives = HEADER_SIZE + n_pairs * PAIR_STRIDE
    for k in range(n_drives):
        drive = block[drives + k * DRIVE_STRIDE : drives + (k + 1) * DRIVE_STRIDE]
        w_ref = float(drive[DriveSlot.SPEED_REF])
        theta_ref = drive[DRIVE_THETA_REF0] + w_ref * (data.time - drive[DRIVE_T0])
        dof, qadr = int(drive[DriveSlot.DOF]), int(drive[DriveSlot.QPOS])
        tau = drive[DriveSlot.KP] * (w_ref - data.qvel[dof])
        tau += drive[DriveSlot.KI] * (theta_ref - data.qpos[qadr])
        limit = float(drive[DriveSlot.TORQUE_LIMIT])
        tau = float(np.clip(tau, -limit, limit))
        data.qfrc_passive[dof] += tau
        user[n_pairs * USERDATA_PER_PAIR + k] = tau


def _pair(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    block: np.ndarray,
    slots: np.ndarray,
    own: np.ndarray,
    user: np.ndarray,
) -> None:
    """Steps 1-5 of the module docstring for one pair (``own``: its userdata slice)."""
    geometry = slots[GEOMETRY_START:CONTACT_START]
    contact = slots[CONTACT_START:PAIR_STRIDE]
    body, side = int(slots[PairSlot.WHEEL_BODY]), int(slots[PairSlot.SIDE])
    support = int(slots[PairSlot.SUPPORT_BODY])
    origin = np.array(slots[PairSlot.ORIGIN : PairSlot.ORIGIN + 3])
    centre, rot, linvel, angvel = _body_state(
        model, data, body, origin, float(contact[ContactParam.FRAME_SPEED])
    )
    moved = _Moved.of(block, slots, float(data.time))
    if moved is not None:
        centre, rot, linvel, angvel = moved.into(centre, rot, linvel, angvel)
    support_dof = int(slots[PairSlot.SUPPORT_DOF])
    if support_dof >= 0:
        kappa = float(geometry[GeometryParam.KAPPA])
        s = -float(contact[ContactParam.SPEED]) * kappa - float(data.qvel[support_dof])
        axis_point = np.array([0.0, 0.0, -float(geometry[GeometryParam.R0]) - 1.0 / kappa])
        y = np.array([0.0, 1.0, 0.0])
        angvel = angvel + s * y
        linvel = linvel + s * np.cross(y, centre - axis_point)
    warm = own[:RECORD_START]
    record = own[RECORD_START : RECORD_START + N_WHEEL_OUTPUTS]
    law_start = max(0, int(slots[PairSlot.LAW]))
    law = block[law_start : law_start + int(slots[PairSlot.LAW_SIZE])]
    profile = int(slots[PairSlot.PROFILE])
    if profile >= 0:
        hertz = int(slots[PairSlot.HERTZ])
        c0 = int(slots[PairSlot.CONTACT_RECORDS])
        region = user[c0 : c0 + CONTACT_REGION]
        n = profile_wheel_law_nb(
            centre, rot, linvel, angvel, side, geometry, contact, law,
            block[profile : profile + int(slots[PairSlot.PROFILE_SIZE])],
            block[hertz : hertz + int(slots[PairSlot.HERTZ_SIZE])],
            np.zeros((MAX_CONTACTS, N_GEOMETRY_OUT)), np.zeros(N_CONTACT), region, record,
        )  # fmt: skip
        if moved is not None:
            moved.back(record)
        for j in range(n):
            row = region[1 + j * N_CONTACT_OUTPUTS : 1 + (j + 1) * N_CONTACT_OUTPUTS]
            if moved is not None:
                if row[ContactOut.N] > 0.0:
                    moved.apply(model, data, row, origin, body, support)
                else:
                    moved.back(row)
                continue
            if row[ContactOut.N] <= 0.0:
                continue
            point = row[ContactOut.PX : ContactOut.PX + 3] + origin
            force = np.array(row[ContactOut.FX : ContactOut.FX + 3])
            torque = np.array(row[ContactOut.MX : ContactOut.MX + 3])
            _apply(model, data, force, torque, point, body, support)
        return
    geo = np.zeros(N_GEOMETRY_OUT)
    iters = wheel_contact(
        centre, rot, linvel, angvel, side, geometry, contact[ContactParam.SPEED],
        int(contact[ContactParam.GEOMETRY_MODEL]), warm, geo,
    )  # fmt: skip
    contact_law_nb(geo, geometry, contact, law, centre, linvel, angvel, record)
    record[WheelOut.ITER] = iters
    if moved is not None:
        moved.apply(model, data, record, origin, body, support)
    else:
        point = record[WheelOut.PX : WheelOut.PX + 3] + origin
        force = np.array(record[WheelOut.FX : WheelOut.FX + 3])
        torque = np.array(record[WheelOut.MX : WheelOut.MX + 3])
        _apply(model, data, force, torque, point, body, support)
    if slots[PairSlot.FLANGE] != 0.0:
        fy = flange_force(float(centre[1]), contact)
        if fy != 0.0:
            flange = np.array([0.0, fy, 0.0])
            if moved is not None:
                flange = moved.rot @ flange
            mujoco.mj_applyFT(
                model, data, flange, np.zeros(3), np.array(data.xpos[body]), body,
                data.qfrc_passive,
            )  # fmt: skip


class _Moved:
    """The support frame of a pair with a support-motion table at one instant (step 2)."""

    def __init__(self, frame: np.ndarray) -> None:
        self.d = np.array(frame[MotionFrame.D : MotionFrame.D + 3])
        self.rot = np.array(frame[MotionFrame.R : MotionFrame.R + 9]).reshape(3, 3)
        self.d_rate = np.array(frame[MotionFrame.V : MotionFrame.V + 3])
        self.w = np.array(frame[MotionFrame.W : MotionFrame.W + 3])
        self.omega = float(frame[MotionFrame.OMEGA])
        self.pivot = np.array([float(frame[MotionFrame.PIVOT_X]), 0.0, 0.0])

    @classmethod
    def of(cls, block: np.ndarray, slots: np.ndarray, time: float) -> _Moved | None:
        start = int(slots[PairSlot.MOTION])
        if start < 0:
            return None
        table = block[start : start + int(slots[PairSlot.MOTION_SIZE])]
        rate = float(slots[PairSlot.MOTION_RATE])
        u = float(slots[PairSlot.MOTION_PHASE]) + rate * time
        return cls(support_frame_ref(table, u, rate))

    def into(
        self, centre: np.ndarray, rot: np.ndarray, linvel: np.ndarray, angvel: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        ez = np.array([0.0, 0.0, 1.0])
        rel = centre - self.d
        v_support = (
            self.d_rate + np.cross(self.w, rel) + self.omega * np.cross(ez, centre - self.pivot)
        )
        rt = self.rot.T
        return (
            rt @ rel,
            rt @ rot,
            rt @ (linvel - v_support),
            rt @ (angvel - self.w - self.omega * ez),
        )

    def back(self, row: np.ndarray) -> None:
        """A record's point and vectors from S to T, in place."""
        px = slice(WheelOut.PX, WheelOut.PX + 3)
        row[px] = self.d + self.rot @ row[px]
        for col in (WheelOut.FX, WheelOut.MX, WheelOut.NX):
            row[col : col + 3] = self.rot @ row[col : col + 3]

    def apply(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        row: np.ndarray,
        origin: np.ndarray,
        wheel: int,
        support: int,
    ) -> None:
        """The wheel takes the record's T force at its T point; a roller body the reaction in
        S at the S point."""
        point_s = row[WheelOut.PX : WheelOut.PX + 3] + origin
        force_s = np.array(row[WheelOut.FX : WheelOut.FX + 3])
        torque_s = np.array(row[WheelOut.MX : WheelOut.MX + 3])
        self.back(row)
        point = row[WheelOut.PX : WheelOut.PX + 3] + origin
        force = np.array(row[WheelOut.FX : WheelOut.FX + 3])
        torque = np.array(row[WheelOut.MX : WheelOut.MX + 3])
        mujoco.mj_applyFT(model, data, force, torque, point, wheel, data.qfrc_passive)
        if support >= 0:
            mujoco.mj_applyFT(model, data, -force_s, -torque_s, point_s, support, data.qfrc_passive)


__all__ = ["reference_passive"]
