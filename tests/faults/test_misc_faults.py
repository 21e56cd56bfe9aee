"""The remaining paths to tracebacks and silent wrong answers: a TOML file that is not UTF-8, a
closed stdout (broken pipe), the free-wheeling rig (no drive), sweeps whose runs all fail,
refused sweeps that left a results file behind, scheduler addresses that are not ones."""

from __future__ import annotations

import json
import subprocess

import pytest

from tests.faults.helpers import CLI, one_line_error
from wheelset_mj.cli import main


@pytest.mark.parametrize("kind", ["params", "scenario"])
def test_a_toml_file_that_is_not_utf8_is_one_line(tmp_path, capsys, kind):
    bad = tmp_path / "bad.toml"
    bad.write_bytes(b'speed = 30.0\nname = "\xff\xfe"\n')
    argv = ["params", "--params", str(bad)] if kind == "params" else ["simulate", str(bad)]
    assert main(argv) == 2
    line = one_line_error(capsys.readouterr().err)
    assert str(bad) in line and "not UTF-8" in line


@pytest.mark.slow
def test_a_closed_stdout_is_one_line_and_141():
    proc = subprocess.Popen([*CLI, "params"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # the reader went away (wheelset-mj params | head -c 0)
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 141
    assert "broken pipe" in one_line_error(err)


@pytest.mark.slow
def test_the_free_wheeling_rig_runs(capsys):
    """``speed_kp = speed_ki = 0``: the rig without a drive (documented) runs to its end; its
    rollers carry no motor torque."""
    code = main(
        ["simulate", "--params", "paper_dicone_driven", "--set", "rig.speed_kp=0",
         "--set", "rig.speed_ki=0", "--duration", "0.1", "--json"]
    )  # fmt: skip
    s = json.loads(capsys.readouterr().out)
    assert code == 0 and s["status"] == "completed"
    assert s["roller_torque_rms"] == 0.0


@pytest.mark.parametrize("address", ["bogus", "tcp://127.0.0.1", "tcp://host:99999", "ftp://h:1"])
def test_a_scheduler_that_is_no_address_is_one_line_and_leaves_nothing(tmp_path, capsys, address):
    results = tmp_path / "runs.jsonl"
    code = main(
        ["bifurcation", "--speeds", "60:70:10", "--results", str(results), "--scheduler", address]
    )
    assert code == 2 and "--scheduler" in one_line_error(capsys.readouterr().err)
    assert not results.exists()


def test_a_refused_sweep_leaves_no_results_file(tmp_path):
    from wheelset_mj.analysis.hunting.results import ResultsFile
    from wheelset_mj.errors import ScenarioError

    path = tmp_path / "runs.jsonl"
    with pytest.raises(ScenarioError), ResultsFile.open(path):
        raise ScenarioError("refused before any run")
    assert not path.exists()
    with pytest.raises(KeyboardInterrupt), ResultsFile.open(path):  # Ctrl-C: kept to resume
        raise KeyboardInterrupt
    assert path.exists()
    path.unlink()
    path.write_text("")  # not created by this opening: left alone
    with pytest.raises(ScenarioError), ResultsFile.open(path, resume=True):
        raise ScenarioError("refused")
    assert path.exists()


@pytest.mark.slow
def test_a_sweep_whose_runs_all_fail_exits_5_with_the_count(tmp_path, capsys):
    code = main(
        ["bifurcation", "--speeds", "60:60:10", "--duration", "0.05", "--jobs", "1",
         "--results", str(tmp_path / "runs.jsonl"), "--json"]
    )  # fmt: skip
    err = capsys.readouterr().err
    assert code == 5
    line = one_line_error(err)
    assert "2 of 2 runs failed" in line
