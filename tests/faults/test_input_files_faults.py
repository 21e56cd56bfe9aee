"""Input files that are not what they claim, and a closed stdout, on every command that reads
or prints them: a truncated, empty, random, bit-flipped, text or foreign (someone else's
rerun) ``.rrd`` to ``export`` and ``spectrum``, a binary or NUL-bearing CSV to ``spectrum`` and
``simulate --irregularity``: one line and exit 2, never a traceback, nothing written. A closed
stdout (``... | head -c 0``) under every command that prints a lot, and under ``--help`` and
``--version`` (argparse's own printing, and the help cache's): one line, exit 141."""

from __future__ import annotations

import os
import subprocess
import warnings
from pathlib import Path

import pytest

from tests.faults.helpers import CLI, one_line_error
from wheelset_mj.cli import main


@pytest.fixture(scope="module")
def recording(tmp_path_factory) -> Path:
    rrd = tmp_path_factory.mktemp("rec") / "run.rrd"
    assert main(["simulate", "--duration", "0.02", "--out", str(rrd)]) == 0
    return rrd


def _foreign(path: Path) -> None:
    """A valid rerun recording of another program: a scalar series and points."""
    import rerun as rr

    stream = rr.RecordingStream("someone_else")
    stream.save(str(path))
    for i in range(20):
        stream.set_time("t", duration=0.01 * i)
        stream.log("a/b", rr.Scalars(float(i)))
    stream.log("points", rr.Points3D([[0.0, 0.0, 0.0]]))
    stream.flush()
    stream.disconnect()


def _crafted(kind: str, good: bytes, path: Path) -> None:
    if kind == "foreign":
        _foreign(path)
        return
    flipped = bytearray(good)
    for i in range(200, len(flipped), 997):
        flipped[i] ^= 0xFF
    path.write_bytes(
        {
            "truncated": good[: len(good) // 2],
            "header_only": good[:20],
            "empty": b"",
            "random": os.urandom(5000),
            "text": b"time,lateral\n0,1\n",
            "bit_flipped": bytes(flipped),
        }[kind]
    )


KINDS = ["truncated", "header_only", "empty", "random", "text", "bit_flipped", "foreign"]


@pytest.mark.slow
@pytest.mark.parametrize("command", ["export", "spectrum"])
@pytest.mark.parametrize("kind", KINDS)
def test_a_crafted_recording_is_one_line(kind, command, recording, tmp_path, capsys):
    bad = tmp_path / f"{kind}.rrd"
    _crafted(kind, recording.read_bytes(), bad)
    out = tmp_path / "out.csv"
    argv = (
        ["export", str(bad), "--out", str(out)] if command == "export" else ["spectrum", str(bad)]
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning would be a second line on the CLI's stderr
        assert main(argv) == 2
    line = one_line_error(capsys.readouterr().err)
    assert str(bad.name) in line
    assert not out.exists()


@pytest.mark.parametrize("where", ["spectrum", "irregularity"])
@pytest.mark.parametrize("content", [os.urandom(3000), b"time [s],level [mm]\n0,\x001\n"])
def test_a_binary_csv_is_one_line(where, content, tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_bytes(content)
    argv = (
        ["spectrum", str(bad)]
        if where == "spectrum"
        else ["simulate", "--irregularity", str(bad), "--duration", "0.01"]
    )
    assert main(argv) == 2
    assert "bad.csv" in one_line_error(capsys.readouterr().err)


PRINTERS = [
    ["params"],
    ["params", "--list"],
    ["tables"],
    ["patch", "--json"],
    ["geometry", "--params", "s1002_uic60", "--json"],
    ["creep-curve", "--json"],
    ["stability", "--speeds", "10:100:1", "--json"],
    ["conicity", "--params", "s1002_uic60", "--json"],
    ["simulate", "--duration", "0.02", "--json"],
    ["rig-design", "--roller-radii", "0.3:3:0.1", "--json"],
]


@pytest.mark.slow
@pytest.mark.parametrize("argv", PRINTERS, ids=[" ".join(a[:2]) for a in PRINTERS])
def test_a_closed_stdout_is_141_on_every_printer(argv):
    proc = subprocess.Popen([*CLI, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # the reader went away before the first byte
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=300) == 141, err
    assert "broken pipe" in one_line_error(err)


HELP_REQUESTS = [["--help"], ["--version"], ["simulate", "--help"], ["params", "-h"]]


@pytest.mark.slow
@pytest.mark.parametrize("argv", HELP_REQUESTS, ids=[" ".join(a) for a in HELP_REQUESTS])
def test_a_closed_stdout_is_141_under_help_and_version(argv, tmp_path):
    """argparse drops an error on writing its help (it exited 0): help and version into a
    closed pipe end as every other output, without the help cache, on the call that fills it
    and on the one that reads it."""
    fresh = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}
    envs = {
        "no cache": {**fresh, "WHEELSET_MJ_NO_HELP_CACHE": "1"},
        "cache filled": fresh,
        "cache read": fresh,
    }
    for name, env in envs.items():
        proc = subprocess.Popen(
            [*CLI, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env
        )
        assert proc.stdout is not None and proc.stderr is not None
        proc.stdout.close()  # the reader went away before the first byte
        err = proc.stderr.read().decode()
        assert proc.wait(timeout=60) == 141, (name, err)
        assert "broken pipe" in one_line_error(err), name
    if len(argv) == 2 and argv[0] != "--help":  # the failed calls still kept the help
        assert list(tmp_path.joinpath("wheelset_mj", "help").glob(f"*/{argv[0]}.txt"))
