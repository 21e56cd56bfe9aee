"""The native contact kernel: every declared pair of the model it is handed, no Python per step.

``pairs_passive_nb`` is the physics, a numba function over plain arrays; ``native_callback``
wraps it in a numba ``cfunc`` that MuJoCo calls as its passive callback with the raw ``mjModel``
and ``mjData`` pointers. The cfunc reads the arrays through the struct offsets measured in
``contact_plugin.component.mjstruct``, finds the contact block by its name (``pairs.BLOCK_NAME``,
among any numeric elements of the model's own), does nothing for a model without one (or with
a block of another layout version, ``pairs.block_matches``, or with any index, size, address or
user-law pointer the model cannot back, ``validate.block_problem_nb``), and keeps no state of
its own: everything lives in the model
(``contact_plugin.component.pairs``: the pairs and their parameters) and in the data (the
block's region of ``userdata``, from ``BlockHeader.USERDATA_START``: warm starts and
records). So one
installed cfunc serves any number of models and datas at once, from several threads, inside
``mujoco.batch.Batch`` and ``mujoco.rollout`` (MuJoCo runs a ctypes callback without the GIL).

Per pair k, with wheelset body b (its origin, orientation and twist from MuJoCo's kinematics):

1. the body pose in the pair's track frame: centre ``c = xpos[b] - origin``, rotation
   ``R = xmat[b]`` (world <- body), angular velocity ``omega = cvel[b, 0:3]`` and the velocity
   of the body origin ``v = cvel[b, 3:6] + omega x (xpos[b] - subtree_com[root])`` (MuJoCo's
   com-based twist), minus the frame speed along x;
   A pair with a support-motion table (``PairSlot.MOTION``) then has its state expressed in
   its displaced support frame S, evaluated at ``time`` (``geometry.support_motion``:
   ``moved_support_nb``); steps 2-5 run in S, and the record's point, force, moment and normal
   go back to the track frame before the forces are applied (a roller body takes the reaction
   in its own frame, the S values: its nominal body stands for the moved one). Without a table
   none of this runs;
2. the contact search and the contact law of ``contact_plugin.component.forces`` (geometry ->
   Hertz normal force -> creepages -> creep law) fill the pair's record;
3. the wheel's contact force F at its world point p and the spin moment M are ADDED to
   ``qfrc_passive`` as ``J_p^T F + J_r^T M`` along the body's dof chain (MuJoCo's ``mj_jac``:
   ``J_p = cdof_lin + cdof_rot x (p - subtree_com[root])``, ``J_r = cdof_rot``);
4. a roller support on its own hinge (``PairSlot.SUPPORT_DOF``): the geometry's support turns
   at the ideal ``-V / r_r``; the difference to the roller's real spin ``Omega`` (its joint
   velocity) is a rigid twist about the roller axis (x = 0, z = -r0 - r_r in the track frame),
   which is added to the wheel's twist, so every relative velocity (creepages, approach rate)
   is the real one. The roller gets the reaction -F at p and -M;
5. the pair that carries the flange adds the dicone's flange spring, a force along the track's
   y at the wheelset centre (``forces.flange_force_nb`` of the centre's lateral offset);
6. each roller drive adds its PI motor torque on its hinge (``pairs.DriveSlot``).

Speed: the dicone's steps 1-5 are one compiled function (the contact search, the contact
law's Hertz part and ``apply_ft_nb`` are inlined: ``inline="always"``), and
``pairs_passive_nb`` is compiled without numba's reference counting (``_nrt=False``): every
array it touches is a view on MuJoCo's memory owned by no one, and the counts cost a call
around each view (its callees that may allocate keep them: ``creep_law_nb``,
``profile_wheel_law_nb``, the support-motion kernels). Only the hot path is inlined: each
inlined copy is typed and lowered again inside ``pairs_passive_nb``, so the cold branches (a
profile pair's points, the flange spring) call ``apply_ft_nb`` compiled once, and the laws are
calls (``creep_law_nb``), which keeps the callback's first compilation near a minute of CPU.
``scripts/perf_callback.py`` profiles it.

A profile pair (``PairSlot.PROFILE`` >= 0) takes steps 2-3 from
``contact_plugin.component.profile_law``: up to ``MAX_CONTACTS`` contact points, each with its
own Hertz normal force, creep law and force, each force applied at its own point (and its
reaction on a roller body); the pair's record sums them, its contact region in ``userdata``
keeps them one by one. It has no flange spring.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numba import carray, types

from contact_plugin.component.forces import (
    N_CONTACT,
    N_WHEEL_OUTPUTS,
    ContactParam,
    WheelOut,
    contact_law_nb,
    flange_force_nb,
)
from contact_plugin.component.mjstruct import struct_offsets
from contact_plugin.component.pairs import (
    BLOCK_MAGIC,
    BLOCK_NAME,
    BLOCK_VERSION,
    CONTACT_START,
    DRIVE_STRIDE,
    DRIVE_T0,
    DRIVE_THETA_REF0,
    GEOMETRY_START,
    HEADER_SIZE,
    PAIR_STRIDE,
    RECORD_START,
    SCRATCH_SIZE,
    USERDATA_PER_PAIR,
    BlockHeader,
    DriveSlot,
    PairSlot,
    Scratch,
    block_matches,
    find_block,
)
from contact_plugin.component.profile_law import (
    CONTACT_REGION,
    N_CONTACT_OUTPUTS,
    ContactOut,
    profile_wheel_law_nb,
)
from contact_plugin.component.validate import block_problem_nb
from contact_plugin.component.views import _as_voidptr, _fits, _view2
from contact_plugin.geometry.contact import wheel_contact_frame
from contact_plugin.geometry.exact import N_OUT as N_GEOMETRY_OUT
from contact_plugin.geometry.exact import GeometryParam
from contact_plugin.geometry.profiles.setup import MAX_CONTACTS
from contact_plugin.geometry.support_motion import (
    N_MOTION_FRAME,
    moved_support_nb,
    record_to_track_nb,
    vector_to_track_nb,
)
from contact_plugin.kernel_cache import cached_cfunc, njit


@njit(cache=True, inline="always")
def apply_ft_nb(
    force,
    torque,
    point,
    body,
    cdof,
    subtree_com,
    body_parentid,
    body_rootid,
    body_dofnum,
    body_dofadr,
    dof_parentid,
    qfrc,
):
    """Add the generalized force of a world-frame ``force`` [N] at world ``point`` [m] and a
    ``torque`` [N m] on ``body`` to ``qfrc`` (MuJoCo's ``mj_applyFT``, through ``mj_jac``)."""
    root = body_rootid[body]
    ox = point[0] - subtree_com[root, 0]
    oy = point[1] - subtree_com[root, 1]
    oz = point[2] - subtree_com[root, 2]
    b = body
    while b > 0 and body_dofnum[b] == 0:
        b = body_parentid[b]
    if b == 0:
        return
    j = body_dofadr[b] + body_dofnum[b] - 1
    while j >= 0:
        wx, wy, wz = cdof[j, 0], cdof[j, 1], cdof[j, 2]
        jx = cdof[j, 3] + wy * oz - wz * oy
        jy = cdof[j, 4] + wz * ox - wx * oz
        jz = cdof[j, 5] + wx * oy - wy * ox
        qfrc[j] += (
            jx * force[0]
            + jy * force[1]
            + jz * force[2]
            + wx * torque[0]
            + wy * torque[1]
            + wz * torque[2]
        )
        j = dof_parentid[j]


@njit(cache=True, inline="always")
def _apply_with_reaction_nb(
    force,
    torque,
    point,
    wheel,
    support,
    cdof,
    subtree_com,
    body_parentid,
    body_rootid,
    body_dofnum,
    body_dofadr,
    dof_parentid,
    qfrc,
):
    """``apply_ft_nb`` of a contact's force and torque on the ``wheel`` body and, when the
    support is a body (``support >= 0``; the world takes none), the reaction -force, -torque at
    the same point on it. ``force`` and ``torque`` are left negated in that case."""
    apply_ft_nb(
        force, torque, point, wheel, cdof, subtree_com, body_parentid, body_rootid,
        body_dofnum, body_dofadr, dof_parentid, qfrc,
    )  # fmt: skip
    if support >= 0:
        for i in range(3):
            force[i] = -force[i]
            torque[i] = -torque[i]
        apply_ft_nb(
            force, torque, point, support, cdof, subtree_com, body_parentid, body_rootid,
            body_dofnum, body_dofadr, dof_parentid, qfrc,
        )  # fmt: skip


# the cold branches' copies (a profile pair's points, the flange spring) called, not inlined:
# each inlined copy is typed and lowered again in pairs_passive_nb
_apply_ft_call = njit(cache=True, _nrt=False)(apply_ft_nb.py_func)
_apply_with_reaction_call = njit(cache=True, _nrt=False)(_apply_with_reaction_nb.py_func)


@njit(cache=True)
def _apply_moved_nb(
    row,
    r0,
    origin,
    frame,
    reaction,
    wheel,
    support,
    cdof,
    subtree_com,
    body_parentid,
    body_rootid,
    body_dofnum,
    body_dofadr,
    dof_parentid,
    qfrc,
):
    """A contact of a moved support (record ``row`` from column ``r0``, ``WheelOut`` layout,
    support frame S): the record goes back to the track frame (``record_to_track_nb``), the
    wheel gets its force and moment at its point; a roller body gets the reaction in its own
    frame, the S values at the S point (the nominal roller body stands for the displaced one,
    so the torque about its hinge is the displaced roller's)."""
    for i in range(3):
        reaction[i] = row[r0 + WheelOut.PX + i] + origin[i]
        reaction[3 + i] = -row[r0 + WheelOut.FX + i]
        reaction[6 + i] = -row[r0 + WheelOut.MX + i]
    record_to_track_nb(
        frame, row, r0 + WheelOut.PX, r0 + WheelOut.FX, r0 + WheelOut.MX, r0 + WheelOut.NX
    )
    point = reaction[9:12]
    force = reaction[12:15]
    torque = reaction[15:18]
    for i in range(3):
        point[i] = row[r0 + WheelOut.PX + i] + origin[i]
        force[i] = row[r0 + WheelOut.FX + i]
        torque[i] = row[r0 + WheelOut.MX + i]
    apply_ft_nb(
        force, torque, point, wheel, cdof, subtree_com, body_parentid, body_rootid,
        body_dofnum, body_dofadr, dof_parentid, qfrc,
    )  # fmt: skip
    if support >= 0:
        apply_ft_nb(
            reaction[3:6], reaction[6:9], reaction[0:3], support, cdof, subtree_com,
            body_parentid, body_rootid, body_dofnum, body_dofadr, dof_parentid, qfrc,
        )  # fmt: skip


@njit(cache=True, _nrt=False)  # no reference counts: module docstring
def pairs_passive_nb(
    block,
    userdata,
    xpos,
    xmat,
    cvel,
    cdof,
    subtree_com,
    body_parentid,
    body_rootid,
    body_dofnum,
    body_dofadr,
    dof_parentid,
    qpos,
    qvel,
    time,
    qfrc,
):
    """Steps 1-6 of the module docstring for every pair and drive of ``block``; records and
    drive torques in ``userdata``. Allocation-free: the working arrays are views of the
    scratch at the end of ``userdata`` (``pairs.Scratch``), one per ``mjData``; the matrix
    views are ``views._view2`` (no reshape per call). A ``userdata`` too short for the
    scratch leaves everything untouched."""
    n_pairs = int(block[BlockHeader.N_PAIRS])
    s0 = (
        n_pairs * USERDATA_PER_PAIR
        + int(block[BlockHeader.N_DRIVES])
        + CONTACT_REGION * int(block[BlockHeader.N_CONTACT_REGIONS])
    )
    if not _fits(userdata, s0, SCRATCH_SIZE):
        return
    scratch = userdata[s0 : s0 + SCRATCH_SIZE]
    centre = scratch[Scratch.CENTRE : Scratch.CENTRE + 3]
    rot = _view2(scratch, Scratch.ROT, 3, 3)
    linvel = scratch[Scratch.LINVEL : Scratch.LINVEL + 3]
    angvel = scratch[Scratch.ANGVEL : Scratch.ANGVEL + 3]
    geo = scratch[Scratch.GEO : Scratch.GEO + N_GEOMETRY_OUT]
    point = scratch[Scratch.POINT : Scratch.POINT + 3]
    force = scratch[Scratch.FORCE : Scratch.FORCE + 3]
    torque = scratch[Scratch.TORQUE : Scratch.TORQUE + 3]
    rows = _view2(scratch, Scratch.ROWS, MAX_CONTACTS, N_GEOMETRY_OUT)
    local = scratch[Scratch.LOCAL : Scratch.LOCAL + N_CONTACT]
    frame = scratch[Scratch.MOTION : Scratch.MOTION + N_MOTION_FRAME]
    reaction = scratch[Scratch.REACTION : Scratch.REACTION + 18]
    for k in range(n_pairs):
        start = HEADER_SIZE + k * PAIR_STRIDE
        slots = block[start : start + PAIR_STRIDE]
        geometry = slots[GEOMETRY_START:CONTACT_START]
        contact = slots[CONTACT_START:PAIR_STRIDE]
        b = int(slots[PairSlot.WHEEL_BODY])
        side = int(slots[PairSlot.SIDE])
        root = body_rootid[b]
        for i in range(3):
            centre[i] = xpos[b, i] - slots[PairSlot.ORIGIN + i]
            angvel[i] = cvel[b, i]
            for c in range(3):
                rot[i, c] = xmat[b, 3 * i + c]
        rx = xpos[b, 0] - subtree_com[root, 0]
        ry = xpos[b, 1] - subtree_com[root, 1]
        rz = xpos[b, 2] - subtree_com[root, 2]
        linvel[0] = cvel[b, 3] + angvel[1] * rz - angvel[2] * ry - contact[ContactParam.FRAME_SPEED]
        linvel[1] = cvel[b, 4] + angvel[2] * rx - angvel[0] * rz
        linvel[2] = cvel[b, 5] + angvel[0] * ry - angvel[1] * rx
        origin = slots[PairSlot.ORIGIN : PairSlot.ORIGIN + 3]
        motion = int(slots[PairSlot.MOTION])
        if motion >= 0:
            moved_support_nb(
                block[motion : motion + int(slots[PairSlot.MOTION_SIZE])], time,
                slots[PairSlot.MOTION_RATE], slots[PairSlot.MOTION_PHASE], frame, centre, rot,
                linvel, angvel,
            )  # fmt: skip
        support_dof = int(slots[PairSlot.SUPPORT_DOF])
        if support_dof >= 0:
            kappa = geometry[GeometryParam.KAPPA]
            spin = -contact[ContactParam.SPEED] * kappa - qvel[support_dof]
            lever_z = centre[2] + geometry[GeometryParam.R0] + 1.0 / kappa
            angvel[1] += spin
            linvel[0] += spin * lever_z
            linvel[2] -= spin * centre[0]
        u0 = k * USERDATA_PER_PAIR
        warm = userdata[u0 : u0 + RECORD_START]
        record = userdata[u0 + RECORD_START : u0 + RECORD_START + N_WHEEL_OUTPUTS]
        support = int(slots[PairSlot.SUPPORT_BODY])
        law_start = max(0, int(slots[PairSlot.LAW]))
        law = block[law_start : law_start + int(slots[PairSlot.LAW_SIZE])]
        profile = int(slots[PairSlot.PROFILE])
        if profile >= 0:
            hz = int(slots[PairSlot.HERTZ])
            c0 = int(slots[PairSlot.CONTACT_RECORDS])
            region = userdata[c0 : c0 + CONTACT_REGION]
            n_points = profile_wheel_law_nb(
                centre, rot, linvel, angvel, side, geometry, contact, law,
                block[profile : profile + int(slots[PairSlot.PROFILE_SIZE])],
                block[hz : hz + int(slots[PairSlot.HERTZ_SIZE])], rows, local, region, record,
            )  # fmt: skip
            if motion >= 0:
                record_to_track_nb(
                    frame, record, WheelOut.PX, WheelOut.FX, WheelOut.MX, WheelOut.NX
                )
            for j in range(n_points):
                r0 = 1 + j * N_CONTACT_OUTPUTS
                if motion >= 0:
                    if region[r0 + ContactOut.N] > 0.0:
                        _apply_moved_nb(
                            region, r0, origin, frame, reaction, b, support, cdof, subtree_com,
                            body_parentid, body_rootid, body_dofnum, body_dofadr, dof_parentid,
                            qfrc,
                        )  # fmt: skip
                    else:
                        record_to_track_nb(
                            frame, region, r0 + WheelOut.PX, r0 + WheelOut.FX, r0 + WheelOut.MX,
                            r0 + WheelOut.NX,
                        )  # fmt: skip
                    continue
                if region[r0 + ContactOut.N] <= 0.0:
                    continue
                for i in range(3):
                    point[i] = region[r0 + ContactOut.PX + i] + slots[PairSlot.ORIGIN + i]
                    force[i] = region[r0 + ContactOut.FX + i]
                    torque[i] = region[r0 + ContactOut.MX + i]
                _apply_with_reaction_call(
                    force, torque, point, b, support, cdof, subtree_com, body_parentid,
                    body_rootid, body_dofnum, body_dofadr, dof_parentid, qfrc,
                )  # fmt: skip
            continue
        iters = wheel_contact_frame(
            centre,
            rot,
            linvel,
            angvel,
            side,
            geometry,
            contact[ContactParam.SPEED],
            int(contact[ContactParam.GEOMETRY_MODEL]),
            warm,
            geo,
        )
        contact_law_nb(geo, geometry, contact, law, centre, linvel, angvel, record)
        record[WheelOut.ITER] = iters
        if motion >= 0:
            _apply_moved_nb(
                record, 0, origin, frame, reaction, b, support, cdof, subtree_com,
                body_parentid, body_rootid, body_dofnum, body_dofadr, dof_parentid, qfrc,
            )  # fmt: skip
        else:
            for i in range(3):
                point[i] = record[WheelOut.PX + i] + slots[PairSlot.ORIGIN + i]
                force[i] = record[WheelOut.FX + i]
                torque[i] = record[WheelOut.MX + i]
            _apply_with_reaction_nb(
                force, torque, point, b, support, cdof, subtree_com, body_parentid,
                body_rootid, body_dofnum, body_dofadr, dof_parentid, qfrc,
            )  # fmt: skip
        if slots[PairSlot.FLANGE] != 0.0:
            fy = flange_force_nb(centre[1], contact)
            if fy != 0.0:
                force[0], force[1], force[2] = 0.0, fy, 0.0
                if motion >= 0:
                    vector_to_track_nb(frame, force, 0)
                torque[0] = torque[1] = torque[2] = 0.0
                for i in range(3):
                    point[i] = xpos[b, i]
                _apply_ft_call(
                    force, torque, point, b, cdof, subtree_com, body_parentid, body_rootid,
                    body_dofnum, body_dofadr, dof_parentid, qfrc,
                )  # fmt: skip
    drives_start = HEADER_SIZE + n_pairs * PAIR_STRIDE
    for k in range(int(block[BlockHeader.N_DRIVES])):
        drive = block[drives_start + k * DRIVE_STRIDE : drives_start + (k + 1) * DRIVE_STRIDE]
        dof = int(drive[DriveSlot.DOF])
        w_ref = drive[DriveSlot.SPEED_REF]
        theta_ref = drive[DRIVE_THETA_REF0] + w_ref * (time - drive[DRIVE_T0])
        tau = drive[DriveSlot.KP] * (w_ref - qvel[dof]) + drive[DriveSlot.KI] * (
            theta_ref - qpos[int(drive[DriveSlot.QPOS])]
        )
        limit = drive[DriveSlot.TORQUE_LIMIT]
        tau = min(limit, max(-limit, tau))
        qfrc[dof] += tau
        userdata[n_pairs * USERDATA_PER_PAIR + k] = tau


def pairs_passive_ref(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Readable twin of the native callback: ``pairs_passive_nb`` on the bindings' arrays."""
    block = find_block(model)
    if block is None or block.size < HEADER_SIZE or block[BlockHeader.MAGIC] != BLOCK_MAGIC:
        return
    if not block_matches(block):
        return
    start = int(block[BlockHeader.USERDATA_START])
    pairs_passive_nb(
        block, data.userdata[start:], data.xpos, data.xmat, data.cvel, data.cdof,
        data.subtree_com, model.body_parentid, model.body_rootid, model.body_dofnum,
        model.body_dofadr, model.dof_parentid, data.qpos, data.qvel, data.time,
        data.qfrc_passive,
    )  # fmt: skip


# BLOCK_NAME as the NUL-terminated bytes the cfunc compares a numeric element's name with
_NAME = tuple(BLOCK_NAME.encode("ascii")) + (0,)
_NAME_LEN = len(_NAME)


@njit(inline="always")
def _read_int(address):
    return carray(_as_voidptr(address), (1,), np.int32)[0]


@njit(inline="always")
def _read_ptr(address):
    return carray(_as_voidptr(address), (1,), np.int64)[0]


@njit(inline="always")
def _block_index(names, name_adr, n_numeric):
    """Index of the numeric element named ``BLOCK_NAME``, -1 if none. The names are
    NUL-terminated: the comparison stops at the first differing byte, never past a name's end."""
    for k in range(n_numeric):
        chars = carray(_as_voidptr(names + name_adr[k]), (_NAME_LEN,), np.uint8)
        same = True
        for j in range(_NAME_LEN):
            if chars[j] != _NAME[j]:
                same = False
                break
        if same:
            return k
    return -1


_NATIVE: list[object] = []


def native_callback() -> object:
    """The compiled cfunc, built once per process from the measured struct offsets (captured
    by the closure, so they are part of its cache key: ``kernel_cache.cached_cfunc`` loads it
    from disk when a former process compiled it for the same offsets and layouts)."""
    if _NATIVE:
        return _NATIVE[0]
    off = struct_offsets()
    d_qfrc, d_xpos, d_xmat = off.data["qfrc_passive"], off.data["xpos"], off.data["xmat"]
    d_cvel, d_cdof, d_com = off.data["cvel"], off.data["cdof"], off.data["subtree_com"]
    d_user, d_qpos, d_qvel = off.data["userdata"], off.data["qpos"], off.data["qvel"]
    d_time = off.time
    m_parent, m_root = off.model["body_parentid"], off.model["body_rootid"]
    m_dofnum, m_dofadr = off.model["body_dofnum"], off.model["body_dofadr"]
    m_dofparent, m_numeric = off.model["dof_parentid"], off.model["numeric_data"]
    m_numadr, m_numsize = off.model["numeric_adr"], off.model["numeric_size"]
    m_names, m_name_adr = off.model["names"], off.model["name_numericadr"]
    s_nbody, s_nv = off.sizes["nbody"], off.sizes["nv"]
    s_nnumeric, s_nuser = off.sizes["nnumeric"], off.sizes["nuserdata"]
    s_nq = off.sizes["nq"]
    magic = BLOCK_MAGIC
    version = BLOCK_VERSION
    per_pair = USERDATA_PER_PAIR
    region = CONTACT_REGION
    scratch_size = SCRATCH_SIZE

    @cached_cfunc(types.void(types.intp, types.intp))
    def passive(m, d):
        n_numeric = _read_int(m + s_nnumeric)
        if n_numeric <= 0:
            return
        name_adr = carray(_as_voidptr(_read_ptr(m + m_name_adr)), (n_numeric,), np.int32)
        k = _block_index(_read_ptr(m + m_names), name_adr, n_numeric)
        if k < 0:
            return
        adr = carray(_as_voidptr(_read_ptr(m + m_numadr)), (n_numeric,), np.int32)[k]
        available = carray(_as_voidptr(_read_ptr(m + m_numsize)), (n_numeric,), np.int32)[k]
        if available < HEADER_SIZE:
            return
        numeric = _read_ptr(m + m_numeric) + 8 * adr
        header = carray(_as_voidptr(numeric), (HEADER_SIZE,), np.float64)
        if header[BlockHeader.MAGIC] != magic or header[BlockHeader.VERSION] != version:
            return
        if header[BlockHeader.PAIR_STRIDE] != PAIR_STRIDE:
            return
        if header[BlockHeader.USERDATA_PER_PAIR] != per_pair:
            return
        if header[BlockHeader.DRIVE_STRIDE] != DRIVE_STRIDE:
            return
        nbody, nv, nq = _read_int(m + s_nbody), _read_int(m + s_nv), _read_int(m + s_nq)
        whole = carray(_as_voidptr(numeric), (available,), np.float64)
        if block_problem_nb(whole, nbody, nv, nq, _read_int(m + s_nuser)) != 0:
            return
        n_pairs = int(header[BlockHeader.N_PAIRS])
        n_drives = int(header[BlockHeader.N_DRIVES])
        n_user = n_pairs * per_pair + n_drives + region * int(header[BlockHeader.N_CONTACT_REGIONS])
        n_user += scratch_size
        u0 = int(header[BlockHeader.USERDATA_START])
        size = HEADER_SIZE + n_pairs * PAIR_STRIDE + n_drives * DRIVE_STRIDE
        size += int(header[BlockHeader.EXTRA_SIZE])
        pairs_passive_nb(
            carray(_as_voidptr(numeric), (size,), np.float64),
            carray(_as_voidptr(_read_ptr(d + d_user) + 8 * u0), (n_user,), np.float64),
            carray(_as_voidptr(_read_ptr(d + d_xpos)), (nbody, 3), np.float64),
            carray(_as_voidptr(_read_ptr(d + d_xmat)), (nbody, 9), np.float64),
            carray(_as_voidptr(_read_ptr(d + d_cvel)), (nbody, 6), np.float64),
            carray(_as_voidptr(_read_ptr(d + d_cdof)), (nv, 6), np.float64),
            carray(_as_voidptr(_read_ptr(d + d_com)), (nbody, 3), np.float64),
            carray(_as_voidptr(_read_ptr(m + m_parent)), (nbody,), np.int32),
            carray(_as_voidptr(_read_ptr(m + m_root)), (nbody,), np.int32),
            carray(_as_voidptr(_read_ptr(m + m_dofnum)), (nbody,), np.int32),
            carray(_as_voidptr(_read_ptr(m + m_dofadr)), (nbody,), np.int32),
            carray(_as_voidptr(_read_ptr(m + m_dofparent)), (nv,), np.int32),
            carray(_as_voidptr(_read_ptr(d + d_qpos)), (nq,), np.float64),
            carray(_as_voidptr(_read_ptr(d + d_qvel)), (nv,), np.float64),
            carray(_as_voidptr(d + d_time), (1,), np.float64)[0],
            carray(_as_voidptr(_read_ptr(d + d_qfrc)), (nv,), np.float64),
        )

    _NATIVE.append(passive)
    return passive


def install_native() -> None:
    """Make the native kernel MuJoCo's passive callback (idempotent; models without a contact
    block are untouched by it). It replaces any other passive callback of the process."""
    callback = native_callback()
    pointer = callback.ctypes  # type: ignore[attr-defined]
    current = mujoco.get_mjcb_passive()
    if current is not pointer:
        mujoco.set_mjcb_passive(pointer)
