"""The ``wheelset-mj`` command: one sub-command per module in ``wheelset_mj.commands``.

Every sub-command takes ``--params FILE``, repeated ``--set section.key=value`` and
``--support track|rollers``; ``wheelset-mj --version`` prints the installed version. Errors a
user can fix (``WheelsetError``, ``ContactInputError``) print one line,
``wheelset-mj: error: ...``, and exit with code 2. ``simulate`` exits with a code per run
status (``wheelset_mj.commands.exit_codes.EXIT_CODES_HELP``, shown by ``wheelset-mj --help``).

Only the command that runs is imported: the others are listed from
``wheelset_mj.commands.COMMAND_SUMMARIES``, so ``--help`` and ``--version`` import neither
mujoco nor numba, and ``COMMAND --help`` is printed from a cache after its first call
(``wheelset_mj.cli_help``; ``scripts/bench_cli_startup.py`` measures the wall time).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence
from typing import Any

from wheelset_mj.cli_help import cached_help, help_request
from wheelset_mj.commands import COMMAND_MODULES, COMMAND_SUMMARIES
from wheelset_mj.sim import signals

EXIT_USAGE = 2
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE


class _Parser(argparse.ArgumentParser):
    """argparse's parser, except that its help and version text reaches stdout or fails
    loudly: argparse drops an ``OSError`` on writing it, so ``COMMAND --help`` into a closed
    pipe exited 0; here the ``BrokenPipeError`` reaches ``main`` (one line, exit 141, as every
    other output). Messages to stderr keep argparse's behaviour. Sub-command parsers are of
    this class too (argparse's ``add_subparsers`` uses the parent's class)."""

    def _print_message(self, message: str, file: Any = None) -> None:
        if not message or file is not sys.stdout:
            super()._print_message(message, file)
            return
        file.write(message)
        file.flush()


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

    parser = _Parser(
        prog="wheelset-mj",
        description="Railway wheelset on tangent track vs a roller rig (MuJoCo + Kalker).",
        epilog=EXIT_CODES_HELP + "\n  other commands: 0 done, 2 bad input, 130 interrupted",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {package_version()}")
    parser.set_defaults(build_parser=build_parser)  # for commands that walk every command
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
    """Entry point; returns the process exit code. A stop signal (SIGINT, SIGTERM, SIGHUP)
    wherever it lands ends the command with 128 + the signal and one line
    (``wheelset_mj.sim.signals``); a run it stops reports "interrupted" in its summary."""
    os.environ.setdefault("MPLBACKEND", "Agg")  # figures are files: no GUI backend (unless set)
    with signals.command_signals():
        try:
            code = _command(argv)
        except BrokenPipeError:
            return _broken_pipe()
        except KeyboardInterrupt as exc:
            signum = signals.consume()
            return _interrupted(signum if signum is not None else getattr(exc, "signum", None))
        except Exception:
            if signals.received() is None:
                raise
            return _interrupted(signals.consume())  # a stop signal broke an import or a compile
        if signals.pending():  # noted but lost on its way (a C callback ate the exception),
            signum = signals.consume()  # or reported by the command itself (code != 0)
            if code == 0:
                return _interrupted(signum)
    from wheelset_mj.sim.heap import freeze_before_exit

    freeze_before_exit()  # the process ends now: its last collection need not walk the imports
    return code


def _command(argv: Sequence[str] | None) -> int:
    """Parse ``argv`` (old option names rewritten, ``commands.common.rewrite_deprecated``) and
    run its sub-command; an error a user can fix is one line and exit 2 (unless a stop signal
    caused it)."""
    from contact_plugin import ContactInputError
    from wheelset_mj.errors import WheelsetError

    words = list(sys.argv[1:] if argv is None else argv)
    command = help_request(words)
    if command is not None and cached_help(command, package_version(), lambda: _help(command)):
        raise SystemExit(0)  # as argparse's own --help
    if any(not w.startswith("-") for w in words):  # a command: its old option names too
        from wheelset_mj.commands.common import rewrite_deprecated

        words = rewrite_deprecated(words)
    parser = build_parser(words)
    args = parser.parse_args(words)  # --help and --version exit here, before numba is imported
    try:
        from wheelset_mj.commands.common import check_physical_options, refuse_ineffective_options

        check_physical_options(args)
        refuse_ineffective_options(args, words)
        with signals.compiles_deferred():
            code: int = args.handler(args)
    except (WheelsetError, ContactInputError) as exc:
        if signals.received() is not None:
            raise
        print(f"wheelset-mj: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    return code


def _help(command: str) -> str | None:
    """The full ``--help`` text of ``command`` (None for a command that does not exist)."""
    parser = build_parser([command, "--help"])
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    chosen = sub.choices.get(command)
    return None if chosen is None else chosen.format_help()


def _broken_pipe() -> int:
    """stdout's reader went away (``wheelset-mj ... | head``): one line, exit 141 (128 +
    SIGPIPE, as a shell tool killed by it); stdout points at the null device so the
    interpreter's final flush does not fail again."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    print("wheelset-mj: error: the output's reader closed it (broken pipe)", file=sys.stderr)
    return EXIT_BROKEN_PIPE


def _interrupted(signum: int | None) -> int:
    """The one line and the exit code of a command a stop signal ended (130 without one)."""
    import signal

    signum = int(signal.SIGINT) if signum is None else int(signum)
    print(f"wheelset-mj: interrupted ({signal.Signals(signum).name})", file=sys.stderr)
    return 128 + signum


if __name__ == "__main__":
    raise SystemExit(main())
