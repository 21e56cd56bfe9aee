"""The CLI: one-line errors with exit code 2 for bad input, through a real subprocess."""

import json
import subprocess
import sys


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "wheelset_mj.cli", *args], capture_output=True, text=True
    )


def test_params_command_applies_support_and_overrides():
    out = run_cli("params", "--support", "rollers", "--set", "wheelset.mass=1500")
    assert out.returncode == 0, out.stderr
    payload = json.loads(out.stdout)
    assert payload["support"]["kind"] == "rollers"
    assert payload["derived"]["normal_load_per_wheel"] == 0.5 * 1500 * 9.81


def test_unknown_key_is_one_line_exit_2():
    out = run_cli("params", "--set", "wheelset.mas=3")
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "wheelset.mas" in lines[0] and "Traceback" not in out.stderr


def test_missing_params_file_is_one_line_exit_2(tmp_path):
    out = run_cli("params", "--params", str(tmp_path / "missing.toml"))
    assert out.returncode == 2 and "parameter file not found" in out.stderr
