"""``wheelset-mj tables``: the paper's Tables 1-4 recomputed, as markdown."""

from __future__ import annotations

import argparse
from typing import Any

from wheelset_mj.atomic import write_text
from wheelset_mj.commands.common import (
    add_force_argument,
    add_out_argument,
    checked_output,
    params_from_args,
    resolve_out,
)

TABLES_FILES = {"--md": "tables.md"}


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``tables`` sub-command."""
    p = sub.add_parser(
        "tables", parents=[parent], help="the paper's Tables 1-4 vs ours, as markdown"
    )
    add_out_argument(p, TABLES_FILES)
    p.add_argument(
        "--md",
        metavar="FILE.md",
        default=None,
        help="write the markdown to this file (default: stdout)",
    )
    add_force_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Print or write the tables (``--support`` is ignored: each table shows both)."""
    from wheelset_mj.analysis.paper_tables import paper_tables, tables_markdown

    resolve_out(args, "tables", TABLES_FILES, legacy={".md": "--md"})
    checked_output(args, "md", "--md", inputs=(args.params,))
    text = tables_markdown(paper_tables(params_from_args(args)))
    if args.md:
        write_text(args.md, text, "--md")
    else:
        print(text)
    return 0
