"""``wheelset-mj tables``: the paper's Tables 1-4 recomputed, as markdown."""

from __future__ import annotations

import argparse
from typing import Any

from wheelset_mj.analysis.paper_tables import paper_tables, tables_markdown
from wheelset_mj.atomic import write_text
from wheelset_mj.commands.common import add_force_argument, checked_output, params_from_args


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``tables`` sub-command."""
    p = sub.add_parser(
        "tables", parents=[parent], help="the paper's Tables 1-4 vs ours, as markdown"
    )
    p.add_argument(
        "--out",
        metavar="FILE.md",
        default=None,
        help="write the markdown to this file (default: stdout)",
    )
    add_force_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Print or write the tables (``--support`` is ignored: each table shows both)."""
    checked_output(args, "out", "--out", inputs=(args.params,))
    text = tables_markdown(paper_tables(params_from_args(args)))
    if args.out:
        write_text(args.out, text, "--out")
    else:
        print(text)
    return 0
