"""The contact block checked before the kernel trusts it: a model file can hold any numbers.

``block_problem_nb(block, nbody, nv, nq, nuserdata)`` returns 0 if every number the kernel uses
as an index, a size or an address is inside what it indexes, else the code of the first
problem (``PROBLEMS``): the header's counts are whole numbers >= 0 whose pairs, drives and
extra part fit the numeric element, and whose userdata region fits ``nuserdata``; per pair the
wheel and support bodies are bodies of the model (not the world), the side and flange flags 0
or 1, the roller's hinge a dof, the origin finite, the profile, Hertz and law tables inside
the block's extra part, the contact region inside the block's userdata, a support-motion table
inside the extra part with a header matching its size (finite u0 and pivot, du > 0) and a finite
rate and phase, the geometry and creep law codes known, the FASTSIM grid within 1..1000 per
side, and a user law's address one registered in this process (``law_registry``); per drive
the hinge's qpos and dof addresses inside ``nq`` and ``nv`` and finite gains with a limit > 0.

The native callback runs it on every call before the kernel (a few comparisons per pair) and
leaves a model with a problem untouched; ``check_block(model)`` raises the problem as one line.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from contact_plugin.component.forces import ContactParam
from contact_plugin.component.law_registry import registered_nb
from contact_plugin.component.pairs import (
    BLOCK_NAME,
    CONTACT_START,
    DRIVE_STRIDE,
    GEOMETRY_START,
    HEADER_SIZE,
    PAIR_STRIDE,
    SCRATCH_SIZE,
    USERDATA_PER_PAIR,
    BlockHeader,
    DriveSlot,
    PairSlot,
    pair_block,
)
from contact_plugin.component.profile_law import CONTACT_REGION
from contact_plugin.errors import ContactInputError
from contact_plugin.geometry.contact import MODEL_EXACT, MODEL_KNIFE_EDGE, MODEL_PAPER
from contact_plugin.geometry.support_motion import MOTION_HEADER, N_MOTION_COLUMNS, MotionHeader
from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.creep import MODEL_FASTRIP, MODEL_USER

MAX_GRID = 1000  # FASTSIM elements per side

PROBLEMS = (
    "",
    "the header's counts must be whole numbers >= 0",
    "its pairs, drives and extra part do not fit the numeric element",
    "its userdata region does not fit the model's nuserdata",
    "a pair's wheel body is not a body of the model",
    "a pair's support body is not a body of the model",
    "a pair's side or flange flag is not 0 or 1",
    "a pair's roller hinge is not a dof of the model",
    "a pair's origin is not finite",
    "a pair's profile or Hertz table lies outside the block's extra part",
    "a pair's contact region lies outside the block's userdata",
    "a pair's law table lies outside the block's extra part",
    "a pair's geometry or creep-law code is unknown",
    "a pair's FASTSIM grid is outside 1..1000 per side",
    "a pair's user-law address was not registered in this process",
    "a drive's hinge is not a joint of the model",
    "a drive's gains are not finite or its torque limit not > 0",
    "a pair's support-motion table lies outside the block's extra part or its header does not "
    "match its size",
    "a pair's support-motion rate or phase is not finite",
)


@njit(cache=True, inline="always")
def _whole(x):
    return x == x and abs(x) < 2.0**31 and math.floor(x) == x


@njit(cache=True, inline="always")
def _inside(start, size, low, high):
    """``[start, start + size)`` within ``[low, high)``, both whole."""
    return _whole(start) and _whole(size) and size > 0 and start >= low and start + size <= high


@njit(cache=True, inline="always")
def _motion_fits(block, start, size, low, high):
    """A support-motion table at ``start`` of ``size`` numbers inside ``[low, high)`` whose
    header declares n >= 2 samples of exactly that size, a finite u0 and pivot and du > 0 (its
    values are checked finite when packed)."""
    if not _inside(start, size, low, high) or size < MOTION_HEADER:
        return False
    s = int(start)
    n = block[s + MotionHeader.N_SAMPLES]
    if not (_whole(n) and n >= 2 and MOTION_HEADER + n * N_MOTION_COLUMNS == size):
        return False
    du = block[s + MotionHeader.DU]
    return (
        math.isfinite(block[s + MotionHeader.U0])
        and math.isfinite(du)
        and du > 0.0
        and math.isfinite(block[s + MotionHeader.PIVOT_X])
        and (block[s + MotionHeader.PERIODIC] == 0.0 or block[s + MotionHeader.PERIODIC] == 1.0)
    )


@njit(cache=True, _nrt=False)  # no reference counts around its row views, as the kernel
def block_problem_nb(block, nbody, nv, nq, nuserdata):
    """0, or the index in ``PROBLEMS`` of the first problem of ``block`` (the whole numeric
    element, the header's layout already matched) in a model of these sizes."""
    counts = (BlockHeader.N_PAIRS, BlockHeader.N_DRIVES, BlockHeader.EXTRA_SIZE,
              BlockHeader.N_CONTACT_REGIONS, BlockHeader.USERDATA_START)  # fmt: skip
    for slot in counts:
        if not (_whole(block[slot]) and block[slot] >= 0):
            return 1
    n_pairs, n_drives = int(block[BlockHeader.N_PAIRS]), int(block[BlockHeader.N_DRIVES])
    base = HEADER_SIZE + n_pairs * PAIR_STRIDE + n_drives * DRIVE_STRIDE
    size = base + int(block[BlockHeader.EXTRA_SIZE])
    if size > block.size:
        return 2
    scratch = n_pairs * USERDATA_PER_PAIR + n_drives
    scratch += CONTACT_REGION * int(block[BlockHeader.N_CONTACT_REGIONS])
    if int(block[BlockHeader.USERDATA_START]) + scratch + SCRATCH_SIZE > nuserdata:
        return 3
    for k in range(n_pairs):
        row = block[HEADER_SIZE + k * PAIR_STRIDE : HEADER_SIZE + (k + 1) * PAIR_STRIDE]
        contact = row[CONTACT_START:PAIR_STRIDE]
        wheel, support = row[PairSlot.WHEEL_BODY], row[PairSlot.SUPPORT_BODY]
        if not (_whole(wheel) and 1 <= wheel < nbody):
            return 4
        if not (support == -1.0 or (_whole(support) and 1 <= support < nbody)):
            return 5
        if row[PairSlot.SIDE] not in (0.0, 1.0) or row[PairSlot.FLANGE] not in (0.0, 1.0):
            return 6
        dof = row[PairSlot.SUPPORT_DOF]
        if not (dof == -1.0 or (_whole(dof) and 0 <= dof < nv)):
            return 7
        for i in range(3):
            if not math.isfinite(row[PairSlot.ORIGIN + i]):
                return 8
        if row[PairSlot.PROFILE] != -1.0:
            if not _inside(row[PairSlot.PROFILE], row[PairSlot.PROFILE_SIZE], base, size):
                return 9
            if not _inside(row[PairSlot.HERTZ], row[PairSlot.HERTZ_SIZE], base, size):
                return 9
            if not _inside(row[PairSlot.CONTACT_RECORDS], CONTACT_REGION, 0, scratch):
                return 10
        elif row[PairSlot.CONTACT_RECORDS] != -1.0:
            return 10
        if row[PairSlot.LAW] != -1.0:
            if not _inside(row[PairSlot.LAW], row[PairSlot.LAW_SIZE], base, size):
                return 11
        elif row[PairSlot.LAW_SIZE] != 0.0:
            return 11
        if row[PairSlot.MOTION] != -1.0:
            if not _motion_fits(block, row[PairSlot.MOTION], row[PairSlot.MOTION_SIZE], base, size):
                return 17
        elif row[PairSlot.MOTION_SIZE] != 0.0:
            return 17
        if not (
            math.isfinite(row[PairSlot.MOTION_RATE]) and math.isfinite(row[PairSlot.MOTION_PHASE])
        ):
            return 18
        model, geometry = contact[ContactParam.MODEL], contact[ContactParam.GEOMETRY_MODEL]
        if not (_whole(model) and 0 <= model <= MODEL_FASTRIP):
            return 12
        if geometry != MODEL_EXACT and geometry != MODEL_PAPER and geometry != MODEL_KNIFE_EDGE:
            return 12
        for grid in (ContactParam.NX, ContactParam.NY):
            if not (_whole(contact[grid]) and 1 <= contact[grid] <= MAX_GRID):
                return 13
        if model == MODEL_USER and not registered_nb(contact[ContactParam.USER_LAW]):
            return 14
        for i in range(GEOMETRY_START, PAIR_STRIDE):
            if not math.isfinite(row[i]):
                return 8
    for k in range(n_drives):
        start = HEADER_SIZE + n_pairs * PAIR_STRIDE + k * DRIVE_STRIDE
        drive = block[start : start + DRIVE_STRIDE]
        q, d = drive[DriveSlot.QPOS], drive[DriveSlot.DOF]
        if not (_whole(q) and 0 <= q < nq and _whole(d) and 0 <= d < nv):
            return 15
        for i in range(DRIVE_STRIDE):
            if not math.isfinite(drive[i]):
                return 16
        if not drive[DriveSlot.TORQUE_LIMIT] > 0.0:
            return 16
    return 0


def check_block(model: mujoco.MjModel) -> None:
    """Raise ``ContactInputError`` (one line) if ``model``'s block has a problem the kernel
    would refuse it for (module docstring)."""
    pair_block(model)  # a model without a block of this layout: its own one-line error
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, BLOCK_NAME)
    whole = model.numeric_data[model.numeric_adr[k] : model.numeric_adr[k] + model.numeric_size[k]]
    code = int(block_problem_nb(np.asarray(whole), model.nbody, model.nv, model.nq,
                                model.nuserdata))  # fmt: skip
    if code:
        raise ContactInputError(
            f"the model's contact block '{BLOCK_NAME}' is refused: {PROBLEMS[code]} (the kernel "
            "leaves such a model untouched; declare the pairs again with "
            "contact_plugin.declare_pairs)"
        )


__all__ = ["PROBLEMS", "block_problem_nb", "check_block"]
