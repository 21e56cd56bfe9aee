"""``wheelset-mj --help`` and ``--version`` import only the parser: every command is listed
from ``COMMAND_SUMMARIES`` with the help its own ``register`` gives, and the command that runs
is the only one imported (its options complete)."""

from __future__ import annotations

import argparse
import importlib
import subprocess
import sys

import pytest

from wheelset_mj.cli import build_parser
from wheelset_mj.commands import COMMAND_MODULES, COMMAND_SUMMARIES
from wheelset_mj.commands.common import common_parent_parser


def _helps(parser: argparse.ArgumentParser) -> dict[str, str]:
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return {a.dest: str(a.help) for a in sub._choices_actions}


def test_every_command_is_summarised_with_the_help_its_register_gives():
    full = argparse.ArgumentParser()
    sub = full.add_subparsers(dest="command")
    parent = common_parent_parser()
    for name in COMMAND_MODULES:
        importlib.import_module(f"wheelset_mj.commands.{name}").register(sub, parent)
    registered = _helps(full)
    listed = {command: text for command, text in COMMAND_SUMMARIES.values()}
    assert set(COMMAND_SUMMARIES) == set(COMMAND_MODULES)
    assert listed == registered
    assert _helps(build_parser(["--help"])) == registered


def test_the_chosen_command_has_its_full_options():
    parser = build_parser(["simulate", "--speed", "30"])
    args = parser.parse_args(["simulate", "--speed", "250km/h"])
    assert abs(args.speed - 250 / 3.6) < 1e-12 and args.handler is not None


def test_version_and_help_import_neither_mujoco_nor_numba():
    probe = (
        "import sys, runpy\n"
        "sys.argv = ['wheelset-mj', '{flag}']\n"
        "try:\n"
        "    runpy.run_module('wheelset_mj.cli', run_name='__main__')\n"
        "except SystemExit:\n"
        "    pass\n"
        "print(sorted(m for m in ('mujoco', 'numba', 'scipy') if m in sys.modules))\n"
    )
    for flag in ("--version", "--help"):
        out = subprocess.run(
            [sys.executable, "-c", probe.format(flag=flag)], capture_output=True, text=True
        )
        assert out.stdout.strip().splitlines()[-1] == "[]", (flag, out.stdout, out.stderr)


def test_building_any_command_parser_imports_neither_mujoco_nor_numba():
    """Every command's full parser (its options, choices from the Enums) is built without the
    model stack, so a first ``COMMAND --help`` (no help cache yet) is as quick as ``--help``:
    in one fresh process, each command's parser in turn, the heavy modules checked after each
    (the first command that pulls one in is named)."""
    probe = (
        "import sys\n"
        "from wheelset_mj.cli import _help\n"
        "from wheelset_mj.commands import COMMAND_SUMMARIES\n"
        "for command, _ in COMMAND_SUMMARIES.values():\n"
        "    text = _help(command)\n"
        "    heavy = sorted(m for m in ('mujoco', 'numba', 'scipy') if m in sys.modules)\n"
        "    print(command, str(text).startswith('usage: wheelset-mj ' + command), heavy)\n"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    rows = out.stdout.strip().splitlines()
    assert len(rows) == len(COMMAND_SUMMARIES), out.stderr
    for row in rows:
        assert row.endswith(" True []"), row


@pytest.mark.slow
def test_every_command_help_is_quick_after_its_first_call(tmp_path):
    """``COMMAND --help`` is printed from the help cache after its first call: the same text
    as the full parser's, with neither mujoco, numba nor scipy imported."""
    import os

    probe = (
        "import sys, runpy\n"
        "sys.argv = ['wheelset-mj', '{command}', '--help']\n"
        "try:\n"
        "    runpy.run_module('wheelset_mj.cli', run_name='__main__')\n"
        "except SystemExit:\n"
        "    pass\n"
        "print(sorted(m for m in ('mujoco', 'numba', 'scipy') if m in sys.modules))\n"
    )
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path), "COLUMNS": "100"}
    for command in ("simulate", "params"):
        runs = [
            subprocess.run(
                [sys.executable, "-c", probe.format(command=command)],
                capture_output=True,
                text=True,
                env=env,
            )
            for _ in range(2)
        ]
        first, second = (r.stdout.strip().splitlines() for r in runs)
        assert second[-1] == "[]", (command, runs[1].stderr)
        assert first[:-1] == second[:-1] and any("--params" in line for line in second)
