"""Arrow columns of a recording: one record batch per chunk carries every entity's columns.

The fields (types and rerun's tags) are taken from rerun's own ``Chunk.from_columns``, each
tagged with its entity path, so that ONE ``rr.send_record_batch`` call sends a chunk's scene, series
and patch images (one ``rr.send_columns`` call per entity instead costs a call per entity and chunk;
``scripts/bench_recorder.py`` measures the recorder). A row where an entity has no value holds a
null (rerun reads it as "not logged at this row"). Times are durations in nanoseconds.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import pyarrow as pa
import rerun as rr
from rerun.chunk import Chunk

from wheelset_mj.config.params import SupportKind
from wheelset_mj.output.recorder.entities import (
    INDEX_SERIES,
    POSE_SERIES,
    ROLLER_SERIES,
    SPIN_RATE_SERIES,
    TIMELINE,
    WHEEL_SERIES,
    roller_series_of,
)

Columns = list[tuple[pa.Field, pa.Array]]


def entity_fields(entity: str, columns: Any) -> dict[str, pa.Field]:
    """The Arrow fields (with rerun's metadata) of ``columns`` logged on ``entity``, taken from
    rerun's own ``Chunk.from_columns`` so that the types and tags are exactly rerun's; each is
    tagged with its entity path so that one record batch can carry many entities."""
    chunk = Chunk.from_columns(entity, [rr.TimeColumn(TIMELINE, duration=[0.0])], columns)
    out = {}
    for f in chunk.to_record_batch().schema:
        if f.metadata and f.metadata.get(b"rerun:kind") == b"data":
            meta = dict(f.metadata)
            meta[b"rerun:entity_path"] = ("/" + entity.lstrip("/")).encode()
            component = f.name
            out[component] = pa.field(f"{entity}|{component}", f.type, metadata=meta)
    return out


TIME_FIELD = pa.field(
    TIMELINE,
    pa.duration("ns"),
    metadata={
        b"rerun:kind": b"index",
        b"rerun:index_name": TIMELINE.encode(),
        b"rerun:is_sorted": b"true",
    },
)


def time_array(t: np.ndarray) -> pa.Array:
    """Times [s] -> duration[ns] (rounded to the nanosecond, as rerun stores them)."""
    return pa.array(
        np.round(np.asarray(t, dtype=np.float64) * 1e9).astype(np.int64), type=pa.duration("ns")
    )


def scalar_lists(
    values: np.ndarray, field: pa.Field, cache: dict[tuple[int, int], pa.Array] | None = None
) -> pa.Array:
    """(n,) or (n, k) float64 -> one list of k scalars per row (``cache``: offsets by (n, k))."""
    v = np.asarray(values, dtype=np.float64)
    n, k = (v.shape[0], 1) if v.ndim == 1 else v.shape
    offsets = None if cache is None else cache.get((n, k))
    if offsets is None:
        offsets = pa.array(np.arange(0, n * k + 1, k, dtype=np.int32))
        if cache is not None:
            cache[(n, k)] = offsets
    return pa.ListArray.from_arrays(offsets, pa.array(v.ravel()), type=field.type)


def sparse_offsets(rows: np.ndarray, n: int, per_row: int) -> tuple[pa.Array, pa.Array | None]:
    """Offsets and null mask of a list column of ``n`` rows holding ``per_row`` items at
    ``rows`` (sorted) and nulls elsewhere (rerun reads a null as "not logged at this row")."""
    if rows.size == n:
        return pa.array(np.arange(0, n * per_row + 1, per_row, dtype=np.int32)), None
    present = np.zeros(n, dtype=np.int32)
    present[rows] = per_row
    offsets = np.concatenate([[0], np.cumsum(present)]).astype(np.int32)
    return pa.array(offsets), pa.array(present == 0)


def vector_lists(
    values: np.ndarray,
    field: pa.Field,
    rows: np.ndarray | None = None,
    n: int | None = None,
    layout: tuple[pa.Array, pa.Array | None] | None = None,
) -> pa.Array:
    """(k, m, d) -> a list of m float32 d-vectors at each of the rows ``rows`` of ``n`` (all
    rows by default), null elsewhere; ``layout``: those offsets and mask, precomputed."""
    k, m, _d = values.shape
    if layout is None:
        rows = np.arange(k) if rows is None else rows
        layout = sparse_offsets(rows, k if n is None else n, m)
    offsets, mask = layout
    inner = pa.FixedSizeListArray.from_arrays(
        pa.array(np.ascontiguousarray(values, dtype=np.float32).ravel()), type=field.type.value_type
    )
    return pa.ListArray.from_arrays(offsets, inner, type=field.type, mask=mask)


def image_lists(images: list[np.ndarray], field: pa.Field, rows: np.ndarray, n: int) -> pa.Array:
    """Flat uint8 image buffers, one at each of the rows ``rows`` of ``n``, null elsewhere."""
    sizes = np.array([im.size for im in images], dtype=np.int64)
    inner_offsets = pa.array(np.concatenate([[0], np.cumsum(sizes)]).astype(np.int32))
    inner = pa.ListArray.from_arrays(
        inner_offsets, pa.array(np.concatenate(images)), type=field.type.value_type
    )
    offsets, mask = sparse_offsets(rows, n, 1)
    return pa.ListArray.from_arrays(offsets, inner, type=field.type, mask=mask)


@functools.cache
def sample_fields(kind: SupportKind) -> dict[str, pa.Field]:
    """The Arrow fields of every per-sample column, scene and series (once per support kind)."""
    zeros1, zeros2 = np.zeros((1, 3)), np.zeros((2, 3))
    quat1, quat2 = np.zeros((1, 4)), np.zeros((2, 4))
    f: dict[str, pa.Field] = {}
    for name, field in entity_fields(
        "scene/wheelset", rr.Transform3D.columns(translation=zeros1, quaternion=quat1)
    ).items():
        f[f"wheelset.{name}"] = field
    if kind is SupportKind.ROLLERS:
        f["support"] = entity_fields(
            "scene/rollers/rotor", rr.Transform3D.columns(quaternion=quat1)
        )["Transform3D:quaternion"]
    else:
        f["support"] = entity_fields(
            "scene/track/sleepers", rr.Transform3D.columns(translation=zeros1)
        )["Transform3D:translation"]
    f["points"] = entity_fields(
        "scene/contacts/points", rr.Points3D.columns(positions=zeros2).partition([2])
    )["Points3D:positions"]
    for name, field in entity_fields(
        "scene/contacts/forces", rr.Arrows3D.columns(origins=zeros2, vectors=zeros2).partition([2])
    ).items():
        f[f"forces.{name}"] = field
    for name, field in entity_fields(
        "scene/contacts/ellipses",
        rr.Ellipsoids3D.columns(centers=zeros2, half_sizes=zeros2, quaternions=quat2).partition(
            [2]
        ),
    ).items():
        f[f"ellipses.{name}"] = field
    for pose in POSE_SERIES:
        f[pose.entity] = entity_fields(pose.entity, rr.Scalars.columns(scalars=[0.0]))[
            "Scalars:scalars"
        ]
    for wheel in WHEEL_SERIES:
        f[wheel.entity] = entity_fields(wheel.entity, rr.Scalars.columns(scalars=np.zeros((1, 2))))[
            "Scalars:scalars"
        ]
    entity = SPIN_RATE_SERIES[0]
    f[entity] = entity_fields(entity, rr.Scalars.columns(scalars=[0.0]))["Scalars:scalars"]
    for roller in ROLLER_SERIES:
        width = np.zeros((1, len(roller.columns)))
        f[roller.entity] = entity_fields(roller.entity, rr.Scalars.columns(scalars=width))[
            "Scalars:scalars"
        ]
    for index in INDEX_SERIES:
        zeros = np.zeros((1, 2)) if index.per_wheel else [0.0]
        f[index.entity] = entity_fields(index.entity, rr.Scalars.columns(scalars=zeros))[
            "Scalars:scalars"
        ]
    return f


def series_columns(
    cols: Columns,
    f: dict[str, pa.Field],
    q: np.ndarray,
    w: np.ndarray,
    spin: np.ndarray,
) -> None:
    """Append the time-series columns of a chunk's logged rows: the pose ``q`` (n, 6) in
    ``Dof`` order, the per-wheel records ``w`` (n, 2, K) (a series whose values are all NaN,
    i.e. absent from a Result, is left out) and the spin rate ``spin`` (n,) [rad/s]."""
    offsets: dict[tuple[int, int], pa.Array] = {}
    for pose in POSE_SERIES:
        cols.append((f[pose.entity], scalar_lists(q[:, pose.dof], f[pose.entity], offsets)))
    for wheel in WHEEL_SERIES:
        values = w[:, :, wheel.column]
        if not np.all(np.isnan(values)):
            cols.append((f[wheel.entity], scalar_lists(values, f[wheel.entity], offsets)))
    entity = SPIN_RATE_SERIES[0]
    cols.append((f[entity], scalar_lists(spin, f[entity], offsets)))


def index_columns(
    cols: Columns,
    f: dict[str, pa.Field],
    indices: Any,
) -> None:
    """Append the railway-index columns of a chunk's logged rows from ``indices`` (a
    ``wheelset_mj.analysis.indices.WheelIndices`` of those rows)."""
    offsets: dict[tuple[int, int], pa.Array] = {}
    for index in INDEX_SERIES:
        values = np.asarray(getattr(indices, index.name), dtype=np.float64)
        cols.append((f[index.entity], scalar_lists(values, f[index.entity], offsets)))


def roller_columns(
    cols: Columns, f: dict[str, pa.Field], rollers: dict[str, np.ndarray], keep: np.ndarray
) -> None:
    """Append a driven rig's roller columns of a chunk's logged rows ``keep``: ``rollers``
    holds the chunk's ``roller_speed`` (n, 2) [rad/s] and ``roller_torque`` (n, n_drives)
    [N m] (``wheelset_mj.models.rig.DrivenRig.series``); no torque column without drives."""
    offsets: dict[tuple[int, int], pa.Array] = {}
    for key in ("roller_speed", "roller_torque"):
        values = np.asarray(rollers.get(key, np.zeros((0, 0))), dtype=np.float64)
        if values.ndim != 2 or values.shape[0] == 0:
            continue
        series = roller_series_of(key, values.shape[1])
        if series is not None:
            field = f[series.entity]
            cols.append((field, scalar_lists(values[keep], field, offsets)))
