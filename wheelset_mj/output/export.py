"""A recording's time series as a table: CSV with units and a metadata block, or Parquet.

``export_recording(rrd, out, fmt, entities)`` reads the recording
(``wheelset_mj.output.recorder.reader.read_recording``) and writes:

- CSV: a metadata block of ``#`` lines (the recording's status, the run's settings with the
  speed in m/s and km/h, the versions, then every parameter as ``# params.section.key =
  value``), then one header row whose names carry their units (``lateral [m]``,
  ``normal_force_right [N]``), then the rows; numbers with 17 significant digits, so that a
  float64 reads back bit for bit; NaN where a series was not logged at a row. Readers that
  skip ``#`` lines (``numpy.loadtxt``, ``pandas.read_csv(comment="#")``) read it directly.
- Parquet: one float64 column per series under its plain name (``lateral``), its unit in the
  field metadata (``unit``), and the whole metadata as JSON in the schema metadata under
  ``wheelset_mj``.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from enum import Enum
from pathlib import Path
from typing import Any

import numpy as np

from wheelset_mj.atomic import atomic_target, write_with
from wheelset_mj.config.units import format_speed
from wheelset_mj.errors import ScenarioError, parse_choice
from wheelset_mj.output.recorder.reader import RecordingTable, read_recording

PARQUET_METADATA_KEY = b"wheelset_mj"


class ExportFormat(Enum):
    """Table formats of ``wheelset-mj export``."""

    CSV = "csv"
    PARQUET = "parquet"


def header_name(name: str, unit: str) -> str:
    """A CSV column header with its unit: ``lateral [m]``."""
    return f"{name} [{unit}]"


def metadata_lines(table: RecordingTable, source: str) -> list[str]:
    """The CSV metadata block (without the leading ``# ``)."""
    meta = table.metadata
    lines = ["wheelset_mj recording export", f"source: {source}"]
    status = meta.get("status")
    if status:
        lines.append(
            f"status: {status.get('status')} ({status.get('message')}); {status.get('steps')} "
            f"steps, {status.get('duration')} s simulated"
        )
    else:
        lines.append("status: unknown (the recording has no end record: interrupted or killed)")
    run = dict(meta.get("run", {}))
    if "speed" in run:
        lines.append(f"speed: {format_speed(float(run.pop('speed')))}")
    for key in sorted(run):
        lines.append(f"run.{key}: {run[key]}")
    versions = meta.get("versions", {})
    if versions:
        lines.append("versions: " + ", ".join(f"{k} {v}" for k, v in sorted(versions.items())))
    if "params_source" in meta:
        lines.append(f"params.source: {meta['params_source']}")
    for section, values in sorted(meta.get("params", {}).items()):
        for key, value in sorted(values.items()):
            lines.append(f"params.{section}.{key} = {value}")
    return lines


def write_csv(table: RecordingTable, path: str | Path, source: str = "") -> Path:
    """Write ``table`` as CSV (module docstring); returns the path."""
    path = Path(path)
    names = table.names
    header = ",".join(header_name(n, table.units[n]) for n in names)
    data = np.column_stack([table.columns[n] for n in names])
    with atomic_target(path, "--out") as temp, temp.open("w", encoding="utf-8") as fh:
        for line in metadata_lines(table, source):
            fh.write(f"# {line}\n")
        fh.write(header + "\n")
        np.savetxt(fh, data, delimiter=",", fmt="%.17g")
    return path


def write_parquet(table: RecordingTable, path: str | Path) -> Path:
    """Write ``table`` as Parquet (module docstring); returns the path."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    fields = [
        pa.field(n, pa.float64(), metadata={b"unit": table.units[n].encode()}) for n in table.names
    ]
    schema = pa.schema(fields, metadata={PARQUET_METADATA_KEY: json.dumps(table.metadata).encode()})
    arrays = [pa.array(table.columns[n], type=pa.float64()) for n in table.names]
    arrow = pa.Table.from_arrays(arrays, schema=schema)
    return write_with(path, lambda temp: pq.write_table(arrow, str(temp)), "--out")


def format_from(value: str | ExportFormat | None, out: str | Path) -> ExportFormat:
    """The format given, else the one the output's suffix names (``.csv``, ``.parquet``)."""
    if value is not None:
        return parse_choice(ExportFormat, value, "--format", ScenarioError)
    suffix = Path(out).suffix.lower().lstrip(".")
    if suffix in ("csv", "parquet", "pq"):
        return ExportFormat.CSV if suffix == "csv" else ExportFormat.PARQUET
    raise ScenarioError(
        f"--format not given and the output {str(out)!r} has no .csv or .parquet suffix; "
        "add --format csv or --format parquet"
    )


def export_recording(
    rrd: str | Path,
    out: str | Path,
    fmt: str | ExportFormat | None = None,
    entities: Sequence[str] | None = None,
) -> tuple[Path, RecordingTable]:
    """Export the recording ``rrd`` to ``out`` as CSV or Parquet (``fmt``; default from the
    suffix), keeping ``entities`` (entity paths or prefixes; default every series). Returns
    the path written and the table."""
    kind = format_from(fmt, out)
    out_path = Path(out)
    parent = out_path.parent if str(out_path.parent) else Path(".")
    if not parent.is_dir():
        raise ScenarioError(f"--out: folder {str(parent)!r} does not exist; create it first")
    table = read_recording(rrd, entities)
    try:
        if kind is ExportFormat.CSV:
            write_csv(table, out_path, source=str(rrd))
        else:
            write_parquet(table, out_path)
    except OSError as exc:
        raise ScenarioError(f"--out: cannot write {str(out_path)!r} ({exc.strerror})") from exc
    return out_path, table


def summary(table: RecordingTable) -> dict[str, Any]:
    """What the command prints: rows, columns, status."""
    status = table.metadata.get("status", {})
    return {
        "rows": int(table.columns["time"].size),
        "columns": table.names,
        "status": status.get("status") if status else None,
    }


__all__ = [
    "ExportFormat",
    "export_recording",
    "format_from",
    "header_name",
    "metadata_lines",
    "summary",
    "write_csv",
    "write_parquet",
]
