"""The ``wheelset-mj`` command: one sub-command per module in ``wheelset_mj.commands``.

Every sub-command takes ``--params FILE``, repeated ``--set section.key=value`` and
``--support track|rollers``; ``wheelset-mj --version`` prints the installed version. Errors a
user can fix (``WheelsetError``, ``ContactInputError``) print one line,
``wheelset-mj: error: ...``, and exit with code 2. ``simulate`` exits with a code per run
status (``wheelset_mj.commands.exit_codes.EXIT_CODES_HELP``, shown by ``wheelset-mj --help``).

Only the command that runs is imported: the others are listed from
``wheelset_mj.commands.COMMAND_SUMMARIES``, so ``--help`` and ``--version`` import neither
mujoco nor numba (``scripts/bench_cli_startup.py`` measures the wall time).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from contact_plugin import ContactInputError
from wheelset_mj.commands import COMMAND_MODULES, COMMAND_SUMMARIES
from wheelset_mj.errors import WheelsetError

EXIT_USAGE = 2


def package_version() -> str:
    """The package's version, ``wheelset_mj.__version__``: the one place it is written
    (pyproject.toml reads it at build time, ``[tool.setuptools.dynamic]``)."""
    from wheelset_mj import __version__

    return __version__


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser: every registered sub-command, the one ``argv`` names (its first
    token that is not an option; all of them with ``argv=None``) with its full options, the
    others listed by name and help (``COMMAND_SUMMARIES``) without importing them."""
    from wheelset_mj.commands.exit_codes import EXIT_CODES_HELP

    parser = argparse.ArgumentParser(
        prog="wheelset-mj",
        description="Railway wheelset on tangent track vs a roller rig (MuJoCo + Kalker).",
        epilog=EXIT_CODES_HELP + "\n  other commands: 0 done, 2 bad input, 130 interrupted",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {package_version()}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    parent: argparse.ArgumentParser | None = None  # built on first use (it loads config)
    chosen = None if argv is None else next((a for a in argv if not a.startswith("-")), "")
    for name in COMMAND_MODULES:
        listed = COMMAND_SUMMARIES.get(name)
        if listed is not None and chosen is not None and listed[0] != chosen:
            sub.add_parser(listed[0], help=listed[1], add_help=False)
            continue
        module = importlib.import_module(f"wheelset_mj.commands.{name}")
        from wheelset_mj.commands.common import apply_conventions, common_parent_parser

        if parent is None:
            parent = common_parent_parser()
        before = set(sub.choices)
        module.register(sub, parent)
        for command in set(sub.choices) - before:
            apply_conventions(sub.choices[command], command)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the process exit code."""
    os.environ.setdefault("MPLBACKEND", "Agg")  # figures are files: no GUI backend (unless set)
    words = list(sys.argv[1:] if argv is None else argv)
    if any(not w.startswith("-") for w in words):  # a command: its old option names too
        from wheelset_mj.commands.common import rewrite_deprecated

        words = rewrite_deprecated(words)
    parser = build_parser(words)
    args = parser.parse_args(words)
    try:
        code: int = args.handler(args)
    except (WheelsetError, ContactInputError) as exc:
        print(f"wheelset-mj: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("wheelset-mj: interrupted", file=sys.stderr)
        return 130
    return code


if __name__ == "__main__":
    raise SystemExit(main())
