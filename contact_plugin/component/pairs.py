"""Contact pairs declared in a MuJoCo model: which wheel touches which support, with what.

A model carries its wheel-support contacts as data, so that the native kernel
(``contact_plugin.component.native``) needs nothing but the ``mjModel`` and ``mjData`` it is
handed (no Python, no process-global state per step):

- ``<numeric name="wheelset_mj_contact">`` (``BLOCK_NAME``; found by its name, so a model may
  carry numeric elements of its own before or after it): a header (``BlockHeader``) and, per
  pair, a slot block (``PairSlot``) followed by the packed geometry
  (``contact_plugin.geometry.exact.GeometryParam``) and contact settings
  (``contact_plugin.component.forces.ContactParam``);
- the block's region of ``mjData.userdata``, from ``BlockHeader.USERDATA_START`` on (the model's
  own userdata, if any, stays before it; every userdata address below is relative to that
  start): per pair, ``USERDATA_PER_PAIR`` numbers: the contact
  search's warm start (s [m], theta [rad]) and the pair's last contact record
  (``forces.WheelOut`` columns), per simulation; then one motor torque per roller drive; then,
  per profile pair, its contact region (``profile_law.CONTACT_REGION`` numbers: the count and
  the per-contact records, ``profile_law.ContactOut``; ``PairSlot.CONTACT_RECORDS`` is its
  address); last, the kernel's scratch (``Scratch``, ``SCRATCH_SIZE`` numbers: the per-pair
  working arrays, so that the kernel allocates nothing per call and each ``mjData`` has its
  own, which keeps it thread-safe). Nothing is carried in the scratch from one call to the
  next.

A pair's creep law is its contact settings' (``ContactParam.MODEL`` and the Polach parameters
``ContactParam.POLACH_*``); the table law's table (``law_data.pack_table``) is stored once per
model in the extra part (``PairSlot.LAW``, ``LAW_SIZE``: its offset and length, -1 and 0 without
one); ``declare_pairs(..., creep_law=user_law(cfunc))`` makes every pair use a user-supplied law
(``contact_plugin.component.user_law``: its address in ``ContactParam.USER_LAW``).

A profile pair (``WheelPair.profile``: the packed table of
``contact_plugin.geometry.profiles.setup.ProfileContactSetup.pack``) has its profile table and
the Hertz shape table (``contact_plugin.mechanics.hertz_table``) stored after the drives, in
the block's "extra" part (``BlockHeader.EXTRA_SIZE`` numbers; ``PairSlot.PROFILE`` and
``PairSlot.HERTZ`` are their offsets in the block, -1 for a dicone pair); its packed geometry
holds r0 and kappa (``profiles.kinematics.creep_params``), and the kernel evaluates it with
``contact_plugin.component.profile_law`` (several contact points, no flange spring).

A pair may carry a support-motion table (``WheelPair.motion``, ``SupportMotion``;
``contact_plugin.geometry.support_motion``): its rail or roller displaced from its nominal place
(lateral and vertical offsets, roll and yaw, and a frame yaw rate), evaluated by the kernel at
``mjData.time``. The table sits in the extra part (``PairSlot.MOTION``, ``MOTION_SIZE``; -1 and
0 without one; pairs given the same array share it), with the abscissa ``u = MOTION_PHASE +
MOTION_RATE * t``. Without a table the kernel runs exactly as before the channel existed.

A pair is one wheel of a wheelset body (``side`` 0 right at y = -a0, 1 left) on a support: the
world (rails, or the ideal rollers of the paper, whose surface velocity is analytic). Each pair
stores the track-frame origin of its wheelset (the nominal centre, world [m]), so a wheelset
can sit anywhere in a user's tree. The dicone's flange spring acts on the wheelset centre along
the track's y; it belongs to one pair per wheelset (``FLANGE`` = 1).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import IntEnum

import mujoco
import numpy as np

from contact_plugin.component.forces import N_CONTACT, N_WHEEL_OUTPUTS, ContactParam, ContactSetup
from contact_plugin.component.profile_law import CONTACT_REGION, N_CONTACT_OUTPUTS
from contact_plugin.component.user_law import UserLaw, user_law
from contact_plugin.errors import ContactInputError
from contact_plugin.geometry.exact import N_GEOM, GeometryParam
from contact_plugin.geometry.exact import N_OUT as N_GEOMETRY_OUT
from contact_plugin.geometry.profiles.setup import MAX_CONTACTS, ProfileSlot
from contact_plugin.geometry.support_motion import (
    MOTION_HEADER,
    N_MOTION_COLUMNS,
    N_MOTION_FRAME,
    MotionHeader,
)
from contact_plugin.mechanics.creep import MODEL_USER
from contact_plugin.mechanics.hertz_table import hertz_table

BLOCK_NAME = "wheelset_mj_contact"
BLOCK_MAGIC = 917305411.0
# 2: law slots (PairSlot.LAW, ContactParam.POLACH_*, USER_LAW), scratch; 3: found by name, with
# its userdata start in the header; 4: the support-motion channel (PairSlot.MOTION*)
BLOCK_VERSION = 4.0
WORLD = -1


class BlockHeader(IntEnum):
    """Slots of the block's header."""

    MAGIC = 0  # BLOCK_MAGIC: the kernel ignores models without it
    VERSION = 1
    N_PAIRS = 2
    PAIR_STRIDE = 3  # numbers per pair
    USERDATA_PER_PAIR = 4
    N_DRIVES = 5  # roller drives, stored after the pairs
    DRIVE_STRIDE = 6
    EXTRA_SIZE = 7  # numbers after the drives (profile and Hertz tables of profile pairs)
    N_CONTACT_REGIONS = 8  # profile pairs' contact regions in userdata, after the drives'
    USERDATA_START = 9  # userdata address of the block's region (the model's own come first)


HEADER_SIZE = len(BlockHeader)


class PairSlot(IntEnum):
    """Slots of one pair, before its packed geometry and contact settings."""

    WHEEL_BODY = 0  # body id of the wheelset
    SUPPORT_BODY = 1  # body id of the support, -1 for the world
    SIDE = 2  # 0 right wheel (y = -a0), 1 left wheel
    FLANGE = 3  # 1: this pair applies the wheelset's flange spring
    ORIGIN = 4  # 4:7 track-frame origin of the wheelset (nominal centre), world [m]
    SUPPORT_DOF = 7  # qvel address of a roller's hinge (axis +y), -1: surface speed V (ideal)
    PROFILE = 8  # block offset of the pair's profile table, -1: the dicone geometry
    PROFILE_SIZE = 9  # its length
    HERTZ = 10  # block offset of the Hertz shape table (profile pairs)
    HERTZ_SIZE = 11  # its length
    CONTACT_RECORDS = 12  # address of the pair's contact region in the block's userdata, -1: none
    LAW = 13  # block offset of the pair's law data (the table law's table), -1: none
    LAW_SIZE = 14  # its length
    MOTION = 15  # block offset of the pair's support-motion table, -1: the support stays put
    MOTION_SIZE = 16  # its length
    MOTION_RATE = 17  # du/dt of the table's abscissa u (V [m/s] for a table in distance)
    MOTION_PHASE = 18  # u at t = 0 (the wheel's distance along the track [m], or 0 [s])


PAIR_SLOTS = PairSlot.MOTION_PHASE + 1
GEOMETRY_START = PAIR_SLOTS
CONTACT_START = GEOMETRY_START + N_GEOM
PAIR_STRIDE = CONTACT_START + N_CONTACT
USERDATA_PER_PAIR = 2 + N_WHEEL_OUTPUTS  # warm start (s, theta), then the contact record
RECORD_START = 2


class Scratch(IntEnum):
    """Offsets of the kernel's working arrays in the scratch at the end of ``userdata``."""

    CENTRE = 0  # (3,) wheelset centre in the pair's track frame [m]
    ROT = 3  # (3, 3) world <- body
    LINVEL = 12  # (3,) [m/s]
    ANGVEL = 15  # (3,) [rad/s]
    POINT = 18  # (3,) world point of an applied force [m]
    FORCE = 21  # (3,) [N]
    TORQUE = 24  # (3,) [N m]
    GEO = 27  # (N_GEOMETRY_OUT,) one contact row (GeometryOut)
    ROWS = 27 + N_GEOMETRY_OUT  # (MAX_CONTACTS, N_GEOMETRY_OUT) profile contact rows
    LOCAL = 27 + N_GEOMETRY_OUT * (1 + MAX_CONTACTS)  # (N_CONTACT,) one contact's settings
    MOTION = 27 + N_GEOMETRY_OUT * (1 + MAX_CONTACTS) + N_CONTACT  # (N_MOTION_FRAME,) support
    REACTION = 27 + N_GEOMETRY_OUT * (1 + MAX_CONTACTS) + N_CONTACT + N_MOTION_FRAME  # (18,)


SCRATCH_SIZE = Scratch.REACTION + 18  # a moved support: reaction (S) and wheel (T) point, F, M


class DriveSlot(IntEnum):
    """Slots of one roller drive: a PI speed loop on a hinge, evaluated from the state alone.

    Torque [N m] about the hinge axis ``tau = clip(kp (w_ref - w) + ki (theta_ref(t) - theta),
    -limit, limit)`` with ``theta_ref(t) = THETA_REF0 + w_ref (t - T0)``: the integral of the
    speed error is the angle error against the reference angle, so the loop keeps no state and
    gives the same torque however often MuJoCo evaluates it. No anti-windup: at the limit the
    angle error keeps growing.
    """

    QPOS = 0  # qpos address of the hinge
    DOF = 1  # qvel address of the hinge
    KP = 2  # proportional gain [N m s/rad]
    KI = 3  # integral gain [N m/rad]
    TORQUE_LIMIT = 4  # [N m], > 0
    SPEED_REF = 5  # w_ref [rad/s]


DRIVE_STRIDE = len(DriveSlot) + 2  # + THETA_REF0 [rad] and T0 [s]
DRIVE_THETA_REF0 = len(DriveSlot)
DRIVE_T0 = len(DriveSlot) + 1


@dataclass(frozen=True)
class WheelPair:
    """One wheel on its support, as written into a model."""

    wheel_body: str  # name of the wheelset body
    side: int  # 0 right, 1 left
    setup: ContactSetup  # the packed geometry and contact settings of the wheelset
    support_body: str | None = None  # None: the world (rails or ideal rollers)
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)  # nominal centre, world [m]
    flange: bool = False
    profile: np.ndarray | None = None  # packed profile table: a profile pair (module docstring)
    motion: SupportMotion | None = None  # the support displaced over time (None: it stays put)


@dataclass(frozen=True)
class SupportMotion:
    """A pair's support displaced from its nominal place (``geometry.support_motion``).

    ``table``: ``support_motion.pack_motion``'s packed channels against an abscissa u;
    ``rate`` = du/dt and ``phase`` = u at t = 0, so the kernel evaluates the table at
    ``u = phase + rate * mjData.time`` (a table in distance along the track [m]: ``rate`` the
    speed V [m/s], ``phase`` the wheel's distance at t = 0; a table in time: rate 1, phase 0).
    Pairs given the same table array share one copy in the block.
    """

    table: np.ndarray
    rate: float = 1.0
    phase: float = 0.0


@dataclass(frozen=True)
class RollerDrive:
    """A motor with a PI speed loop on a roller's hinge joint (``DriveSlot``)."""

    joint: str  # name of the hinge joint
    kp: float  # [N m s/rad], >= 0
    ki: float  # [N m/rad], >= 0
    torque_limit: float  # [N m], > 0
    speed_ref: float  # [rad/s], the initial set point


def wheelset_pairs(
    wheel_body: str,
    setup: ContactSetup,
    origin: Sequence[float] = (0.0, 0.0, 0.0),
    support_body: str | None = None,
    profile: np.ndarray | None = None,
) -> list[WheelPair]:
    """The two pairs (right, left) of one wheelset body; the right one carries the flange
    (none with a ``profile`` table: the flange contact is then one of the profile contacts)."""
    o = (float(origin[0]), float(origin[1]), float(origin[2]))
    return [
        WheelPair(
            wheel_body, side, setup, support_body, o, flange=(side == 0 and profile is None),
            profile=profile,
        )
        for side in (0, 1)
    ]  # fmt: skip


def _body_id(model: mujoco.MjModel, name: str, what: str) -> int:
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if body < 0:
        raise ContactInputError(
            f"contact pair: {what} body '{name}' does not exist in the model "
            "(name a body of the model's tree)"
        )
    return body


def _support_hinge(model: mujoco.MjModel, name: str) -> int:
    """The qvel address of the one hinge (axis parallel to world y) of support body ``name``."""
    body = _body_id(model, name, "support")
    n = int(model.body_jntnum[body])
    joint = int(model.body_jntadr[body])
    if n != 1 or model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_HINGE:
        raise ContactInputError(
            f"contact pair: support body '{name}' must turn on exactly one hinge joint (a roller), "
            f"it has {n} joint(s)"
        )
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    world_axis = data.xaxis[joint]
    if abs(world_axis[1] - 1.0) > 1e-9:
        raise ContactInputError(
            f"contact pair: the hinge of support body '{name}' must turn about +y "
            f"(the roller axis), got {world_axis.round(6).tolist()}"
        )
    return int(model.jnt_dofadr[joint])


def _pack_drive(model: mujoco.MjModel, drive: RollerDrive, row: np.ndarray) -> None:
    joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, drive.joint)
    if joint < 0 or model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_HINGE:
        raise ContactInputError(f"roller drive: '{drive.joint}' is not a hinge joint of the model")
    for name, value, low in (("kp", drive.kp, 0.0), ("ki", drive.ki, 0.0)):
        if not (np.isfinite(value) and value >= low):
            raise ContactInputError(
                f"roller drive: {name} must be a finite number >= 0, got {value!r}"
            )
    if not (np.isfinite(drive.torque_limit) and drive.torque_limit > 0.0):
        raise ContactInputError(
            f"roller drive: torque_limit must be > 0 [N m], got {drive.torque_limit!r} "
            "(a motor with no torque cannot follow a set point)"
        )
    if not np.isfinite(drive.speed_ref):
        raise ContactInputError(f"roller drive: speed_ref must be finite, got {drive.speed_ref!r}")
    row[DriveSlot.QPOS] = model.jnt_qposadr[joint]
    row[DriveSlot.DOF] = model.jnt_dofadr[joint]
    row[DriveSlot.KP] = drive.kp
    row[DriveSlot.KI] = drive.ki
    row[DriveSlot.TORQUE_LIMIT] = drive.torque_limit
    row[DriveSlot.SPEED_REF] = drive.speed_ref


def pack_block(
    model: mujoco.MjModel,
    pairs: Sequence[WheelPair],
    drives: Sequence[RollerDrive] = (),
    creep_law: UserLaw | None = None,
    userdata_start: int = 0,
) -> np.ndarray:
    """The numeric block for ``pairs`` and ``drives`` in the compiled ``model`` (every pair
    with the user law ``creep_law``, if given), its userdata region from ``userdata_start``."""
    if not pairs:
        raise ContactInputError("contact pairs: at least one wheel-support pair is needed")
    laws = _law_data(pairs)
    motions = _motion_data(pairs)
    extra = np.concatenate(
        [_profile_extra(pairs), *(data for data, _ in laws), *(data for data, _ in motions)]
    )
    n_regions = sum(1 for p in pairs if p.profile is not None)
    base = HEADER_SIZE + PAIR_STRIDE * len(pairs) + DRIVE_STRIDE * len(drives)
    block = np.zeros(base + extra.size)
    block[base:] = extra
    block[BlockHeader.EXTRA_SIZE] = extra.size
    block[BlockHeader.N_CONTACT_REGIONS] = n_regions
    block[BlockHeader.MAGIC] = BLOCK_MAGIC
    block[BlockHeader.VERSION] = BLOCK_VERSION
    block[BlockHeader.N_PAIRS] = len(pairs)
    block[BlockHeader.PAIR_STRIDE] = PAIR_STRIDE
    block[BlockHeader.USERDATA_PER_PAIR] = USERDATA_PER_PAIR
    block[BlockHeader.N_DRIVES] = len(drives)
    block[BlockHeader.DRIVE_STRIDE] = DRIVE_STRIDE
    block[BlockHeader.USERDATA_START] = userdata_start
    for k, pair in enumerate(pairs):
        wheel = _body_id(model, pair.wheel_body, "wheel")
        if model.body_weldid[wheel] == 0:
            raise ContactInputError(
                f"contact pair: wheel body '{pair.wheel_body}' has no joint between it and the "
                "world (give it, or a parent body, the joints it moves on)"
            )
        if pair.side not in (0, 1):
            raise ContactInputError(
                f"contact pair: side must be 0 (right) or 1 (left), got {pair.side!r}"
            )
        support, support_dof = WORLD, -1
        if pair.support_body is not None:
            support = _body_id(model, pair.support_body, "support")
            support_dof = _support_hinge(model, pair.support_body)
            if pair.setup.geometry[GeometryParam.KAPPA] <= 0.0:
                raise ContactInputError(
                    f"contact pair: support body '{pair.support_body}' is a roller, but the pair's "
                    "geometry is the track's (build the pair's setup with support kind 'rollers')"
                )
        start = HEADER_SIZE + k * PAIR_STRIDE
        row = block[start : start + PAIR_STRIDE]
        row[PairSlot.WHEEL_BODY] = wheel
        row[PairSlot.SUPPORT_BODY] = support
        row[PairSlot.SIDE] = pair.side
        row[PairSlot.FLANGE] = 1.0 if pair.flange else 0.0
        row[PairSlot.ORIGIN : PairSlot.ORIGIN + 3] = pair.origin
        row[PairSlot.SUPPORT_DOF] = support_dof
        row[GEOMETRY_START:CONTACT_START] = pair.setup.geometry
        row[CONTACT_START:PAIR_STRIDE] = pair.setup.contact
        row[PairSlot.PROFILE : PairSlot.LAW_SIZE + 1] = -1.0
        row[PairSlot.PROFILE_SIZE] = row[PairSlot.HERTZ_SIZE] = row[PairSlot.LAW_SIZE] = 0.0
        row[PairSlot.MOTION] = -1.0
        row[PairSlot.MOTION_SIZE] = row[PairSlot.MOTION_RATE] = row[PairSlot.MOTION_PHASE] = 0.0
        if pair.motion is not None:
            row[PairSlot.MOTION_RATE] = pair.motion.rate
            row[PairSlot.MOTION_PHASE] = pair.motion.phase
        law = pair.setup.user_law if creep_law is None else creep_law
        if law is not None:
            row[CONTACT_START + ContactParam.MODEL] = MODEL_USER
            row[CONTACT_START + ContactParam.USER_LAW] = float(law.address)
    _place_profiles(block, pairs, len(drives), base)
    offset = base + _profile_extra(pairs).size
    for data, users in laws:
        for k in users:
            row = block[HEADER_SIZE + k * PAIR_STRIDE : HEADER_SIZE + (k + 1) * PAIR_STRIDE]
            row[PairSlot.LAW] = offset
            row[PairSlot.LAW_SIZE] = data.size
        offset += data.size
    for data, users in motions:
        for k in users:
            row = block[HEADER_SIZE + k * PAIR_STRIDE : HEADER_SIZE + (k + 1) * PAIR_STRIDE]
            row[PairSlot.MOTION] = offset
            row[PairSlot.MOTION_SIZE] = data.size
        offset += data.size
    drives_start = HEADER_SIZE + PAIR_STRIDE * len(pairs)
    for k, drive in enumerate(drives):
        start = drives_start + k * DRIVE_STRIDE
        _pack_drive(model, drive, block[start : start + DRIVE_STRIDE])
    return block


def _hertz() -> np.ndarray:
    return hertz_table()


def _law_data(pairs: Sequence[WheelPair]) -> list[tuple[np.ndarray, list[int]]]:
    """Each distinct law data of ``pairs`` (the same array object stored once) and the pairs
    that read it."""
    found: list[tuple[np.ndarray, list[int]]] = []
    for k, pair in enumerate(pairs):
        data = pair.setup.law_data
        if data.size == 0:
            continue
        for known, users in found:
            if known is data or (known.size == data.size and np.array_equal(known, data)):
                users.append(k)
                break
        else:
            found.append((data, [k]))
    return found


def _motion_data(pairs: Sequence[WheelPair]) -> list[tuple[np.ndarray, list[int]]]:
    """Each distinct support-motion table of ``pairs`` (an array object stored once) and the
    pairs that read it; every table checked against its header and every rate and phase
    finite (one-line errors)."""
    found: list[tuple[np.ndarray, list[int]]] = []
    for k, pair in enumerate(pairs):
        if pair.motion is None:
            continue
        table = pair.motion.table
        _check_motion(k, pair.motion)
        for known, users in found:
            if known is table:
                users.append(k)
                break
        else:
            found.append((table, [k]))
    return [(np.asarray(t, dtype=float), users) for t, users in found]


def _check_motion(k: int, motion: SupportMotion) -> None:
    table = np.asarray(motion.table, dtype=float)
    for name, value in (("rate", motion.rate), ("phase", motion.phase)):
        if not np.isfinite(value):
            raise ContactInputError(
                f"contact pair {k}: support motion {name} must be finite, got {value!r}"
            )
    if table.ndim != 1 or table.size < MOTION_HEADER:
        raise ContactInputError(
            f"contact pair {k}: support motion table must be support_motion.pack_motion's 1-D "
            f"table, got shape {table.shape}"
        )
    n = table[MotionHeader.N_SAMPLES]
    if not (
        n >= 2 and float(n).is_integer() and table.size == MOTION_HEADER + n * N_MOTION_COLUMNS
    ):
        raise ContactInputError(
            f"contact pair {k}: support motion table of {table.size} numbers does not hold the "
            f"{n:g} samples its header declares (pack it with support_motion.pack_motion)"
        )
    if not (np.all(np.isfinite(table)) and table[MotionHeader.DU] > 0.0):
        raise ContactInputError(
            f"contact pair {k}: support motion table must be finite with a step du > 0"
        )


def _profile_extra(pairs: Sequence[WheelPair]) -> np.ndarray:
    """The extra part of the block: the Hertz table once, then each profile pair's table."""
    tables = [np.asarray(p.profile, dtype=float) for p in pairs if p.profile is not None]
    if not tables:
        return np.zeros(0)
    return np.concatenate([_hertz(), *tables])


def _place_profiles(
    block: np.ndarray, pairs: Sequence[WheelPair], n_drives: int, base: int
) -> None:
    """Fill the profile slots of every profile pair (offsets into the extra part, userdata
    regions after the drives' torques) and check each pair's table against its geometry."""
    if all(p.profile is None for p in pairs):
        return  # dicone pairs only: no Hertz table in the block
    hertz_size = _hertz().size
    offset = base + hertz_size
    region = USERDATA_PER_PAIR * len(pairs) + n_drives
    for k, pair in enumerate(pairs):
        if pair.profile is None:
            continue
        tab = np.asarray(pair.profile, dtype=float)
        if tab.ndim != 1 or tab.size <= len(ProfileSlot):
            raise ContactInputError(
                f"contact pair {k}: profile must be a packed profile table "
                "(ProfileContactSetup.pack()), got an array of shape "
                f"{np.shape(pair.profile)}"
            )
        geo = pair.setup.geometry
        for name, slot, gslot in (
            ("r0", ProfileSlot.R0, GeometryParam.R0),
            ("kappa", ProfileSlot.KAPPA, GeometryParam.KAPPA),
        ):
            if tab[slot] != geo[gslot]:
                raise ContactInputError(
                    f"contact pair {k}: the profile table's {name} ({tab[slot]:g}) differs from "
                    f"the pair's geometry ({geo[gslot]:g}); pack the geometry with "
                    "contact_plugin.geometry.profiles.kinematics.creep_params(setup)"
                )
        if pair.setup.contact[ContactParam.FLANGE_ON] != 0.0 or pair.flange:
            raise ContactInputError(
                f"contact pair {k}: a profile pair has no flange spring (the flange contact "
                "comes from the profiles); build its setup with flange=False"
            )
        row = block[HEADER_SIZE + k * PAIR_STRIDE : HEADER_SIZE + (k + 1) * PAIR_STRIDE]
        row[PairSlot.PROFILE] = offset
        row[PairSlot.PROFILE_SIZE] = tab.size
        row[PairSlot.HERTZ] = base
        row[PairSlot.HERTZ_SIZE] = hertz_size
        row[PairSlot.CONTACT_RECORDS] = region
        offset += tab.size
        region += CONTACT_REGION


def declare_pairs(
    spec: mujoco.MjSpec,
    pairs: Sequence[WheelPair],
    drives: Sequence[RollerDrive] = (),
    creep_law: object | None = None,
) -> mujoco.MjModel:
    """Compile ``spec`` with the contact block of ``pairs`` (and roller ``drives``) and the user
    data they need.

    ``creep_law``: a user-supplied creep law for every pair, a numba cfunc of
    ``user_law.USER_LAW_SIGNATURE`` (or the ``UserLaw`` of ``user_law.user_law``), in place
    of each pair's own law. The block is added as the numeric element ``BLOCK_NAME`` beside
    any numeric elements the spec already has; its userdata region is appended after the
    spec's own ``nuserdata`` numbers (``BlockHeader.USERDATA_START``), which stay the user's.
    """
    law = None if creep_law is None else user_law(creep_law)
    if any(n.name == BLOCK_NAME for n in spec.numerics):
        raise ContactInputError(
            f"contact pairs: the spec already has a numeric element '{BLOCK_NAME}' (declare "
            "the pairs once, on a spec without it)"
        )
    n_regions = sum(1 for p in pairs if p.profile is not None)
    start = int(spec.nuserdata)
    spec.nuserdata = start + userdata_size(len(pairs), len(drives), n_regions)
    probe = compile_quietly(spec)
    block = pack_block(probe, pairs, drives, law, userdata_start=start)
    spec.add_numeric(name=BLOCK_NAME, data=block.tolist(), size=block.size)
    model = compile_quietly(spec)
    found = find_block(model)
    if found is None or found.size != block.size or not np.array_equal(found, block):
        raise ContactInputError(f"contact pairs: '{BLOCK_NAME}' did not compile as packed")
    return model


def compile_quietly(spec: mujoco.MjSpec) -> mujoco.MjModel:
    """``spec.compile()`` with no Python passive callback set meanwhile: MuJoCo 4.2's compile
    fails ("Python exception raised") while a Python passive callback is set, since it runs the
    callback on a model the bindings have not wrapped yet; that callback is restored after. A C
    function pointer (the native kernel, a ctypes callback) stays set: clearing the process-global
    slot would take the contact away from a simulation stepping in another thread meanwhile."""
    previous = mujoco.get_mjcb_passive()
    if not is_python_callback(previous):
        return spec.compile()
    mujoco.set_mjcb_passive(None)
    try:
        return spec.compile()
    finally:
        mujoco.set_mjcb_passive(previous)


def is_python_callback(callback: object) -> bool:
    """A passive callback that is a Python callable, not a C function pointer."""
    return callback is not None and not hasattr(callback, "restype")  # ctypes pointers have it


def userdata_size(n_pairs: int, n_drives: int, n_contact_regions: int = 0) -> int:
    """Userdata numbers the block needs: per pair a warm start and a record, per drive its last
    torque, per profile pair its contact region, and the kernel's scratch."""
    return scratch_start(n_pairs, n_drives, n_contact_regions) + SCRATCH_SIZE


def scratch_start(n_pairs: int, n_drives: int, n_contact_regions: int = 0) -> int:
    """The address of the kernel's scratch (``Scratch``) in the block's userdata region."""
    return USERDATA_PER_PAIR * n_pairs + n_drives + CONTACT_REGION * n_contact_regions


def block_matches(header: np.ndarray) -> bool:
    """True if a block header is of this code's layout (version, strides)."""
    return bool(
        header.size >= HEADER_SIZE
        and header[BlockHeader.VERSION] == BLOCK_VERSION
        and header[BlockHeader.PAIR_STRIDE] == PAIR_STRIDE
        and header[BlockHeader.USERDATA_PER_PAIR] == USERDATA_PER_PAIR
        and header[BlockHeader.DRIVE_STRIDE] == DRIVE_STRIDE
    )


def find_block(model: mujoco.MjModel) -> np.ndarray | None:
    """The numeric element ``BLOCK_NAME`` of ``model`` (a live view, of whatever layout), or
    None if the model has none."""
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, BLOCK_NAME)
    if k < 0:
        return None
    adr, size = int(model.numeric_adr[k]), int(model.numeric_size[k])
    view: np.ndarray = model.numeric_data[adr : adr + size]
    return view


def pair_block(model: mujoco.MjModel) -> np.ndarray:
    """The live contact block of ``model`` (a view: writes reach the kernel), or an error."""
    block = find_block(model)
    if block is None or block.size < HEADER_SIZE or block[BlockHeader.MAGIC] != BLOCK_MAGIC:
        raise ContactInputError(
            f"the model declares no contact pairs (no numeric element '{BLOCK_NAME}' of this "
            "code); add them with contact_plugin.declare_pairs"
        )
    if not block_matches(block):
        raise ContactInputError(
            f"the model's '{BLOCK_NAME}' block has version "
            f"{block[BlockHeader.VERSION]:g} (pair stride "
            f"{block[BlockHeader.PAIR_STRIDE]:g}), this code reads version "
            f"{BLOCK_VERSION:g} (stride {PAIR_STRIDE}); declare the pairs again with "
            "contact_plugin.declare_pairs (the kernel leaves such a model untouched)"
        )
    n = int(block[BlockHeader.N_PAIRS])
    n_drives = int(block[BlockHeader.N_DRIVES])
    extra = int(block[BlockHeader.EXTRA_SIZE])
    return block[: HEADER_SIZE + n * PAIR_STRIDE + n_drives * DRIVE_STRIDE + extra]


def block_userdata(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """The live userdata region of ``model``'s block in ``data`` (its addresses start at 0)."""
    return _region(pair_block(model), data)


def _region(block: np.ndarray, data: mujoco.MjData) -> np.ndarray:
    start = int(block[BlockHeader.USERDATA_START])
    size = userdata_size(
        int(block[BlockHeader.N_PAIRS]),
        int(block[BlockHeader.N_DRIVES]),
        int(block[BlockHeader.N_CONTACT_REGIONS]),
    )
    region: np.ndarray = data.userdata[start : start + size]
    return region


def pair_contact(model: mujoco.MjModel, k: int) -> np.ndarray:
    """The live contact settings (``ContactParam`` layout) of pair ``k`` of ``model``."""
    start = HEADER_SIZE + k * PAIR_STRIDE
    return pair_block(model)[start + CONTACT_START : start + PAIR_STRIDE]


def _checked_count(block: np.ndarray, slot: BlockHeader, count: int | None, what: str) -> int:
    declared = int(block[slot])
    if count is None:
        return declared
    if not (isinstance(count, int | np.integer) and 0 <= count <= declared):
        raise ContactInputError(f"{what} = {count!r}: the model declares {declared}")
    return int(count)


def pair_records(
    first: mujoco.MjModel | mujoco.MjData,
    second: mujoco.MjData | int | None = None,
    n_pairs: int | None = None,
) -> np.ndarray:
    """(n_pairs, N_WHEEL_OUTPUTS) live view of each pair's last contact record in ``data``
    (``forces.WheelOut`` columns), every declared pair: ``pair_records(model, data)``.

    The older form ``pair_records(data, n_pairs)`` (the count checked against the declared
    one; ``n_pairs=None``: every pair) is still accepted."""
    if isinstance(first, mujoco.MjModel):
        if not isinstance(second, mujoco.MjData):
            raise ContactInputError(
                "pair_records(model, data): the second argument must be the model's MjData, "
                f"got {type(second).__name__}"
            )
        block, data = pair_block(first), second
    else:
        if isinstance(second, mujoco.MjData):
            raise ContactInputError(
                "pair_records: pass (model, data) or (data, n_pairs), not (data, data)"
            )
        block, data = pair_block(first.model), first
        n_pairs = second if second is not None else n_pairs
    n = _checked_count(block, BlockHeader.N_PAIRS, n_pairs, "n_pairs")
    ud = _region(block, data)[: n * USERDATA_PER_PAIR].reshape(n, USERDATA_PER_PAIR)
    return ud[:, RECORD_START:]


def pair_warm_starts(data: mujoco.MjData, n_pairs: int | None = None) -> np.ndarray:
    """(n_pairs, 2) live view of each pair's contact-search warm start in ``data``."""
    block = pair_block(data.model)
    n = _checked_count(block, BlockHeader.N_PAIRS, n_pairs, "n_pairs")
    ud = _region(block, data)[: n * USERDATA_PER_PAIR].reshape(n, USERDATA_PER_PAIR)
    return ud[:, :RECORD_START]


def drive_slots(model: mujoco.MjModel, k: int) -> np.ndarray:
    """The live slots (``DriveSlot``, then THETA_REF0 and T0) of drive ``k`` of ``model``."""
    block = pair_block(model)
    start = HEADER_SIZE + int(block[BlockHeader.N_PAIRS]) * PAIR_STRIDE + k * DRIVE_STRIDE
    return block[start : start + DRIVE_STRIDE]


def set_drive_speed(model: mujoco.MjModel, data: mujoco.MjData, k: int, speed: float) -> None:
    """Change drive ``k``'s set point to ``speed`` [rad/s] from ``data.time`` on, keeping the
    reference angle continuous (the loop's integral state)."""
    slots = drive_slots(model, k)
    now = float(data.time)
    slots[DRIVE_THETA_REF0] += slots[DriveSlot.SPEED_REF] * (now - slots[DRIVE_T0])
    slots[DRIVE_T0] = now
    slots[DriveSlot.SPEED_REF] = speed


def restart_clock(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Set ``data.time`` to 0 with every drive's reference angle kept continuous
    (``THETA_REF0 += w_ref (t - T0)``, ``T0 = 0``): without it a drive whose clock jumps back
    sees a reference angle ``w_ref t`` behind the roller's and saturates its motor. A model
    without the block (or without drives) only gets its time reset."""
    header = find_block(model)
    ours = (
        header is not None
        and header.size >= HEADER_SIZE
        and header[BlockHeader.MAGIC] == BLOCK_MAGIC
        and block_matches(header)
    )
    n_drives = int(header[BlockHeader.N_DRIVES]) if ours and header is not None else 0
    for k in range(n_drives):
        slots = drive_slots(model, k)
        slots[DRIVE_THETA_REF0] += slots[DriveSlot.SPEED_REF] * (data.time - slots[DRIVE_T0])
        slots[DRIVE_T0] = 0.0
    data.time = 0.0


def drive_torques(
    data: mujoco.MjData, n_pairs: int | None = None, n_drives: int | None = None
) -> np.ndarray:
    """(n_drives,) live view of each drive's last motor torque [N m] in ``data`` (every
    declared drive with ``n_drives=None``; ``n_pairs``, if given, must be the declared count)."""
    block = pair_block(data.model)
    n = int(block[BlockHeader.N_PAIRS])
    if n_pairs is not None and n_pairs != n:
        raise ContactInputError(f"n_pairs = {n_pairs!r}: the model declares {n}")
    count = _checked_count(block, BlockHeader.N_DRIVES, n_drives, "n_drives")
    start = n * USERDATA_PER_PAIR
    return _region(block, data)[start : start + count]


def pair_contact_records(
    model: mujoco.MjModel, data: mujoco.MjData, k: int
) -> tuple[int, np.ndarray]:
    """(count, (MAX_CONTACTS, N_CONTACT_OUTPUTS) view) of profile pair ``k``'s per-contact
    records in ``data`` (``profile_law.ContactOut`` columns; rows 0..count-1 valid)."""
    start = HEADER_SIZE + k * PAIR_STRIDE
    address = int(pair_block(model)[start + PairSlot.CONTACT_RECORDS])
    if address < 0:
        raise ContactInputError(
            f"contact pair {k} is not a profile pair: it keeps no per-contact records"
        )
    region = block_userdata(model, data)[address : address + CONTACT_REGION]
    return int(region[0]), region[1:].reshape(MAX_CONTACTS, N_CONTACT_OUTPUTS)
