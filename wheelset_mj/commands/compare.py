"""``wheelset-mj compare``: the whole track-vs-rollers report (markdown, PNG figures, .rrd).

``--vehicle wheelset`` (the default): the single wheelset's report, the paper's results and the
tool's (``output.report.report``). ``--vehicle bogie|car|FILE``: the report of that vehicle
(``output.report.vehicle_report``: the vehicle, its statics, its linear stability on track and
rigs, its nonlinear hunting), computed with its wheelsets' parameter set; it writes no
recordings.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from wheelset_mj.commands.common import (
    add_vehicle_arguments,
    is_general_vehicle,
    params_from_args,
    vehicle_params_from_args,
)

EXIT_FAILED_STUDY = 1  # the report is written, but a study gave no result (its section says)


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``compare`` sub-command."""
    p = sub.add_parser(
        "compare",
        parents=[parent],
        help="the track-vs-rollers report: tables, geometry, critical speeds, hunting, patches",
    )
    p.add_argument("--out", default="report", metavar="DIR", help="output folder (default: report)")
    p.add_argument("--no-recordings", action="store_true", help="skip the .rrd recordings")
    add_vehicle_arguments(p)
    p.add_argument(
        "--recompute",
        action="store_true",
        help="compute every study and draw every section again (default: reuse the studies kept "
        "in DIR/.studies for the same parameters, code and data, and the sections drawn in "
        "DIR/.sections from the same studies with the same drawing code; the single wheelset's "
        "report)",
    )
    p.add_argument(
        "--jobs",
        type=int,
        default=None,
        help="worker processes computing the studies side by side (default: every core; 1: "
        "one after another in this process; the numbers are the same); with --vehicle: the "
        "processes of its nonlinear sweeps",
    )
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Write DIR/report.md with its figures and recordings; print where. A file the disk
    refuses (full, gone) stops the report in one line naming it and the studies kept so far
    (``_kept_studies``)."""
    from wheelset_mj.atomic import OutputError

    try:
        return _run(args)
    except OutputError as exc:
        raise OutputError(f"compare --out {args.out}: {_kept_studies(exc, args.out)}") from None


def _kept_studies(exc: Exception, out: str) -> str:
    """The writer's message (its option dropped: the report's files are all ``--out``'s) and
    how many finished studies ``out``'s study cache keeps for the next run to reuse."""
    from pathlib import Path

    from wheelset_mj.output.report.study_cache import FOLDER

    text = str(exc).removeprefix("--plot ").removeprefix("--out ")
    kept = len(list((Path(out) / FOLDER).glob("*.pkl")))
    if kept:
        text += (
            f"; {kept} finished studies are kept in {Path(out) / FOLDER}: the same command "
            "reuses them"
        )
    return text


def _run(args: argparse.Namespace) -> int:
    """The report itself (``run`` without its disk-error wording)."""
    from wheelset_mj.errors import ScenarioError
    from wheelset_mj.output.report.report import make_report, stderr_progress

    if args.jobs is not None and args.jobs < 1:
        raise ScenarioError(f"--jobs must be >= 1, got {args.jobs}")

    if is_general_vehicle(args):
        from wheelset_mj.output.report.vehicle_report import make_vehicle_report

        vehicle, params = vehicle_params_from_args(args)
        report, _ = make_vehicle_report(
            params, vehicle, args.out, progress=stderr_progress, jobs=args.jobs
        )
        failed = []
    else:
        params = params_from_args(args)
        report = make_report(
            params,
            args.out,
            record=not args.no_recordings,
            progress=stderr_progress,
            reuse=not args.recompute,
            jobs=args.jobs,
        )
        failed = report.failed
    print(f"report: {report.out_dir / 'report.md'}")
    for path in report.figures + report.recordings:
        print(f"  {path}")
    for failure in failed:
        print(f"wheelset-mj: error: study '{failure.name}' not computed: {failure.message}",
              file=sys.stderr)  # fmt: skip
    return EXIT_FAILED_STUDY if failed else 0
