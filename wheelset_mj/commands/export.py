"""``wheelset-mj export RUN.rrd --format csv|parquet --out FILE [--entities ...]``: a
recording's time series as a table (``wheelset_mj.output.export``)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from wheelset_mj.commands.common import add_force_argument, checked_output, dump_json


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``export`` sub-command."""
    p = sub.add_parser(
        "export",
        parents=[parent],
        help="a recording's time series as CSV (units in the headers, a metadata block) or Parquet",
    )
    p.add_argument("recording", metavar="RUN.rrd", help="a recording of simulate --out")
    p.add_argument(
        "--format",
        choices=["csv", "parquet"],
        default=None,
        help="table format (default: from the suffix of --out)",
    )
    p.add_argument("--out", required=True, metavar="FILE", help="the table to write")
    p.add_argument(
        "--entities",
        nargs="+",
        default=None,
        metavar="ENTITY",
        help="entity paths or prefixes to keep, e.g. series/pose series/normal_force "
        "(default: every time series)",
    )
    p.add_argument("--json", action="store_true", help="print rows, columns and status as JSON")
    add_force_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Write the table; print where, with its size."""
    from wheelset_mj.output.export import export_recording, summary

    if Path(args.recording).exists():  # else the reader's own one line names it
        checked_output(args, "out", "--out", inputs=(args.recording,), create_folder=False)
    path, table = export_recording(args.recording, args.out, args.format, args.entities)
    info = summary(table)
    if args.json:
        print(dump_json({"out": str(path), **info}))
    else:
        print(
            f"export: {path} ({info['rows']} rows, {len(info['columns'])} columns, "
            f"status {info['status']})"
        )
    return 0
