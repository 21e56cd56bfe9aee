"""``wheelset-mj stability`` in-process through ``main(argv)``: JSON fields (SI), the null
critical speed with its reason, the figure, one-line errors with exit code 2."""

from __future__ import annotations

import json

import pytest


def stability(run_cli, *args: str):
    """``wheelset-mj stability ARGS`` in this process: ``(code, out, err)``."""
    return run_cli(["stability", *args])


def test_json_payload_with_bogie_load_has_a_critical_speed(run_cli):
    out = stability(
        run_cli,
        "--support",
        "rollers",
        "--kinematics",
        "exact",
        "--linear-model",
        "numerical",
        "--set",
        "load.extra_axle_load=107910",
        "--speeds",
        "20:400:10",
        "--json",
    )
    assert out.code == 0, out.err
    d = json.loads(out.out)
    assert d["support"] == "rollers" and d["kinematics"] == "exact" and d["model"] == "numerical"
    vc = d["critical_speed"]
    assert vc is not None and 20.0 < vc < 400.0
    assert d["critical_speed_kmh"] == pytest.approx(vc * 3.6)
    assert d["reason"] == ""
    assert d["hunting_frequency"] > 0.0
    assert d["hunting_wavelength"] == pytest.approx(vc / d["hunting_frequency"])
    assert d["kinematic_wavelength"] > 0.0
    sweep = d["sweep"]
    assert len(sweep["speeds"]) == len(sweep["real"]) == len(sweep["imag"]) == 39
    assert sweep["speeds"][0] == 20.0 and sweep["speeds"][-1] == 400.0


def test_free_wheelset_on_rollers_reports_no_stable_speed(run_cli):
    out = stability(
        run_cli,
        "--support",
        "rollers",
        "--set",
        "suspension.lateral_stiffness=0",
        "--set",
        "suspension.longitudinal_stiffness=0",
        "--speeds",
        "0.5:100:0.5",
        "--json",
    )
    assert out.code == 0, out.err
    d = json.loads(out.out)
    assert d["critical_speed"] is None
    assert d["hunting_frequency"] is None
    assert d["reason"] == "unstable at every speed in range"


def test_summary_line_and_plot(run_cli, tmp_path):
    png = tmp_path / "stability.png"
    out = stability(run_cli, "--speeds", "1:60:1", "--plot", str(png))
    assert out.code == 0, out.err
    assert "stable at every speed in range" in out.out
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("speeds", "needle"),
    [("10:5:1", "HI must be >= LO"), ("1:5:0", "STEP must be > 0"), ("1:nan:1", "finite")],
)
def test_bad_speed_range_is_one_line_exit_2(run_cli, speeds, needle):
    out = stability(run_cli, "--speeds", speeds)
    assert out.code == 2
    lines = out.err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in out.err
