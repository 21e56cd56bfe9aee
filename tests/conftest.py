"""Shared fixtures: the reference parameter set on each support, an output folder, and an
in-process runner of the ``wheelset-mj`` command.

``run_cli(argv)`` calls ``wheelset_mj.cli.main(argv)`` in this process with stdout and stderr
redirected, and returns ``(exit_code, stdout, stderr)``. argparse's own exits (bad flags,
``--help``, ``--version``) raise ``SystemExit``; the runner turns them into the exit code as the
shell would see it. Tests that need a real process (signals, environment variables, a separate
interpreter) keep using ``subprocess``.
"""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
from collections.abc import Callable, Sequence
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path
from typing import NamedTuple

import pytest

from wheelset_mj.cli import main
from wheelset_mj.config.params import Params, SupportKind, reference_params

os.environ.setdefault("MPLBACKEND", "Agg")  # as the CLI selects it: the figures are files


# the first Simulation(): the native callback and the kernels of a first run, compiled into
# numba's cache by one process while the workers start (kernel_cache's lock: a worker that
# needs one of them meanwhile waits for it, then loads it, instead of compiling it again)
WARMUP = "from wheelset_mj import Simulation, load_params; Simulation(load_params(), 30.0)"
_warmup: list[subprocess.Popen[bytes]] = []


def pytest_configure(config: pytest.Config) -> None:
    """Under pytest-xdist, Python's SIGINT handler again: xdist's workers ignore SIGINT, and a
    process they spawn would inherit the ignored signal (the Ctrl-C tests' children then never
    stop). On xdist's controller, ``WARMUP`` in a process of its own (a cold cache after a
    clone otherwise has every worker compile the callback, about a minute each)."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        signal.signal(signal.SIGINT, signal.default_int_handler)
    elif getattr(config.option, "numprocesses", None):
        _warmup.append(
            subprocess.Popen(
                [sys.executable, "-c", WARMUP],
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )


# tests of kernels called on their own, without MuJoCo's callback: run first, so that on a cold
# cache the workers compile these while WARMUP compiles the callback the other tests wait for
CALLBACK_FREE = ("tests/contact_plugin/mechanics/", "tests/contact_plugin/geometry/")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """``CALLBACK_FREE`` tests first, the order otherwise kept (the sort is stable)."""
    items.sort(key=lambda item: not item.nodeid.startswith(CALLBACK_FREE))


def pytest_unconfigure(config: pytest.Config) -> None:
    """The warm-up process stopped if it still runs (a short selection of tests)."""
    for process in _warmup:
        if process.poll() is None:
            process.terminate()
        process.wait()


class CliRun(NamedTuple):
    """One in-process run of ``wheelset-mj``: exit code and the captured text streams."""

    code: int
    out: str
    err: str


def run_cli_in_process(argv: Sequence[str]) -> CliRun:
    """``wheelset_mj.cli.main(argv)`` with stdout/stderr captured; argparse exits become codes."""
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:  # argparse: usage errors (2), --help and --version (0)
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    return CliRun(code, out.getvalue(), err.getvalue())


@pytest.fixture
def run_cli() -> Callable[[Sequence[str]], CliRun]:
    """The in-process runner ``run_cli(argv) -> (exit_code, stdout, stderr)``."""
    return run_cli_in_process


@pytest.fixture(scope="session")
def reference() -> Params:
    """The reference parameter set (``paper_dicone.toml``) as shipped: on track."""
    return reference_params()


@pytest.fixture(scope="session")
def track_params(reference: Params) -> Params:
    """The reference set on tangent track (r_r -> infinity)."""
    return reference.with_support(SupportKind.TRACK)


@pytest.fixture(scope="session")
def roller_params(reference: Params) -> Params:
    """The reference set on the roller rig (r_r = 0.9 m in the shipped file)."""
    return reference.with_support(SupportKind.ROLLERS)


@pytest.fixture(params=list(SupportKind), ids=[k.value for k in SupportKind])
def support_params(request: pytest.FixtureRequest, reference: Params) -> Params:
    """The reference set on each support in turn (track, then rollers)."""
    return reference.with_support(request.param)


@pytest.fixture
def out_dir(tmp_path: Path) -> Path:
    """An empty output folder of its own for each test."""
    path = tmp_path / "out"
    path.mkdir()
    return path
