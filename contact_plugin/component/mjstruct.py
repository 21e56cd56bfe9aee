"""Byte offsets of the few ``mjModel`` / ``mjData`` fields the native contact kernel reads.

A numba ``cfunc`` installed as MuJoCo's passive callback receives only the two struct pointers.
It reads the arrays it needs through pointers stored inside the structs, at offsets that are
fixed for one build of MuJoCo but not published to Python. They are measured here, once per
process, on small probe models:

- a pointer field is found by scanning the struct (in small chunks, never far past the
  fields found) for the address of the array the Python
  bindings expose for it (``d.xpos.ctypes.data``). Arrays of size zero share the address of the
  next array in MuJoCo's arena and their pointers precede it, so the field is the last hit of
  the first cluster;
- ``mjModel.names`` (exposed only as a copy, ``bytes``) is the last slot of the first cluster
  of slots pointing inside the model's arrays at memory that holds those bytes;
- ``mjData.time`` is the slot that holds a sentinel time written through the bindings;
- an ``int`` size field is the one slot whose value equals the size in two probe models that
  differ in it.

``tests/contact_plugin/component/test_component.py`` holds every measured offset to the
bindings' own arrays on models other than the probes.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass
from functools import cache

import mujoco
import numpy as np

DATA_POINTERS = (
    "qfrc_passive",
    "xpos",
    "xmat",
    "cvel",
    "cdof",
    "subtree_com",
    "userdata",
    "qpos",
    "qvel",
)
MODEL_POINTERS = (
    "body_parentid",
    "body_rootid",
    "body_dofnum",
    "body_dofadr",
    "dof_parentid",
    "numeric_data",
    "numeric_adr",
    "numeric_size",
    "name_numericadr",
)
MODEL_SIZES = ("nq", "nbody", "nv", "nnumeric", "nuserdata")
_SCAN_LIMIT = 600_000  # [B]; mjData keeps large solver statistics before its pointers
_CHUNK_BYTES = 256
_CLUSTER_BYTES = 8192
_SIZES_BYTES = 1024  # mjModel's int sizes come first, before any pointer


@dataclass(frozen=True)
class StructOffsets:
    """Byte offsets [B] of the kernel's fields in ``mjData`` (pointers, and ``time``) and
    ``mjModel`` (pointers and ``int`` sizes)."""

    data: dict[str, int]
    time: int
    model: dict[str, int]
    sizes: dict[str, int]


def _probe_model(bodies: int, numerics: int, userdata: int) -> mujoco.MjModel:
    spec = mujoco.MjSpec()
    spec.nuserdata = userdata
    parent = spec.worldbody
    for k in range(bodies):
        body = parent.add_body(name=f"probe{k}", pos=[0.0, 0.0, 1.0])
        body.add_joint(type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 1.0, 0.0])
        body.add_geom(size=[0.1, 0.0, 0.0])
        parent = body
    free = spec.worldbody.add_body(name="free")
    free.add_freejoint()
    free.add_geom(size=[0.1, 0.0, 0.0])
    for k in range(numerics):
        spec.add_numeric(name=f"probe{k}", data=[float(k), 1.0], size=2)
    return spec.compile()


def _pointer_offsets(
    struct_address: int, arrays: dict[str, np.ndarray], limit: int
) -> dict[str, int]:
    """Offsets of the pointers to ``arrays`` in the struct at ``struct_address``.

    The struct is read in small chunks and no further than one chunk past the last field
    found, so the scan never runs far beyond the struct's end."""
    names = list(arrays)
    targets = np.array([arrays[name].ctypes.data for name in names], dtype=np.uint64)
    hits: dict[str, list[int]] = {name: [] for name in names}
    offset, extra = 0, 1
    while offset < limit and extra >= 0:
        chunk = np.frombuffer(ctypes.string_at(struct_address + offset, _CHUNK_BYTES), np.uint64)
        slots, which = np.nonzero(chunk[:, None] == targets)  # every target in one comparison
        for slot, j in zip(slots.tolist(), which.tolist(), strict=True):
            hits[names[j]].append(offset + 8 * slot)
        offset += _CHUNK_BYTES
        if all(hits.values()):
            extra -= 1
    found = {}
    for name, offsets in hits.items():
        if not offsets:
            raise RuntimeError(f"could not locate the pointer of {name} in MuJoCo's structs")
        found[name] = max(o for o in offsets if o < offsets[0] + _CLUSTER_BYTES)
    return found


def _names_offset(model: mujoco.MjModel) -> int:
    """Offset of the ``char* names`` pointer of ``mjModel``.

    Only slots whose value lies inside the model's arrays (the bounds of every array the
    bindings expose) are dereferenced, so nothing outside MuJoCo's buffer is ever read."""
    arrays = [getattr(model, n) for n in dir(model) if not n.startswith("_")]
    live = [a for a in arrays if isinstance(a, np.ndarray) and a.size]
    low = min(a.ctypes.data for a in live)
    high = max(a.ctypes.data + a.nbytes for a in live)
    names = model.names
    hits: list[int] = []
    offset = 0
    while offset < _SCAN_LIMIT and not (hits and offset > hits[-1] + _CLUSTER_BYTES):
        chunk = np.frombuffer(ctypes.string_at(model._address + offset, _CHUNK_BYTES), np.uint64)
        inside = np.nonzero((chunk >= low) & (chunk <= high - len(names)))[0]
        for i in inside.tolist():
            if ctypes.string_at(int(chunk[i]), len(names)) == names:
                hits.append(offset + 8 * i)
        offset += _CHUNK_BYTES
    if not hits:
        raise RuntimeError("could not locate the pointer of names in MuJoCo's structs")
    return max(h for h in hits if h < hits[0] + _CLUSTER_BYTES)


def _time_offset(data: mujoco.MjData) -> int:
    """Offset of the ``mjtNum time`` field: the one slot holding a sentinel time."""
    sentinel = 1234.56789012345
    pattern = np.float64(sentinel).tobytes()
    data.time = sentinel
    offset = 0
    while offset < _SCAN_LIMIT:
        chunk = ctypes.string_at(data._address + offset, _CHUNK_BYTES)
        at = chunk.find(pattern)
        while at >= 0 and at % 8:  # an 8-byte slot only
            at = chunk.find(pattern, at + 1)
        if at >= 0:
            data.time = 0.0
            return offset + at
        offset += _CHUNK_BYTES
    raise RuntimeError("could not locate mjData.time")


def _size_offset(first: mujoco.MjModel, second: mujoco.MjModel, name: str) -> int:
    a = np.frombuffer(ctypes.string_at(first._address, _SIZES_BYTES), dtype=np.int32)
    b = np.frombuffer(ctypes.string_at(second._address, _SIZES_BYTES), dtype=np.int32)
    hits = np.nonzero((a == getattr(first, name)) & (b == getattr(second, name)))[0] * 4
    if hits.size != 1:
        raise RuntimeError(f"could not locate mjModel.{name} ({hits.size} candidates)")
    return int(hits[0])


@cache
def struct_offsets() -> StructOffsets:
    """The offsets for the MuJoCo build in use (measured once per process)."""
    previous = mujoco.get_mjcb_passive()  # compiling fails with a Python callback set
    python = previous is not None and not hasattr(previous, "restype")  # not a C pointer
    if python:  # a C function pointer (the native kernel) stays: other threads may be stepping
        mujoco.set_mjcb_passive(None)
    try:
        first, second = _probe_model(1, 3, 5), _probe_model(3, 7, 17)
    finally:
        if python:
            mujoco.set_mjcb_passive(previous)
    data = mujoco.MjData(first)
    model = _pointer_offsets(
        first._address, {name: getattr(first, name) for name in MODEL_POINTERS}, _SCAN_LIMIT
    )
    model["names"] = _names_offset(first)
    return StructOffsets(
        data=_pointer_offsets(
            data._address, {name: getattr(data, name) for name in DATA_POINTERS}, _SCAN_LIMIT
        ),
        time=_time_offset(data),
        model=model,
        sizes={name: _size_offset(first, second, name) for name in MODEL_SIZES},
    )
