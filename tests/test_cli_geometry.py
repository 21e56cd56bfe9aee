"""``wheelset-mj geometry``: JSON keys of issue 3 item 4, mirrored poses, pure rolling, errors."""

import json
import subprocess
import sys

import pytest

from wheelset_mj.cli import main


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "wheelset_mj.cli", *args], capture_output=True, text=True
    )


def payload(capsys, *args):
    assert main(["geometry", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


WHEEL_KEYS = {
    "side",
    "rolling_radius",
    "support_rolling_radius",
    "contact_angle",
    "lateral_position",
    "shift",
    "support_shift",
    "gap",
    "creepage",
}


@pytest.mark.parametrize("support", ["track", "rollers"])
@pytest.mark.parametrize("kin", ["paper", "exact"])
def test_json_keys_and_mirror(capsys, support, kin):
    a = payload(
        capsys, "--support", support, "--kinematics", kin, "--lateral", "0.002", "--yaw", "0.001"
    )
    b = payload(
        capsys, "--support", support, "--kinematics", kin, "--lateral", "-0.002", "--yaw", "-0.001"
    )
    assert {"roll", "vertical", "wheels", "coefficients", "longitudinal_creepage_factor"} <= set(a)
    assert set(a["coefficients"]) == {"A0", "C0", "D0", "lambda"}
    assert [w["side"] for w in a["wheels"]] == ["right", "left"]
    for w in a["wheels"]:
        assert set(w) == WHEEL_KEYS
        assert set(w["creepage"]) == {"longitudinal", "lateral", "spin"}
    assert a["roll"] == pytest.approx(-b["roll"], rel=1e-9)
    assert a["vertical"] == pytest.approx(b["vertical"], rel=1e-9)
    for wa, wb in zip(a["wheels"], reversed(b["wheels"]), strict=True):
        assert wa["rolling_radius"] == pytest.approx(wb["rolling_radius"], rel=1e-12)
        assert wa["creepage"]["longitudinal"] == pytest.approx(
            wb["creepage"]["longitudinal"], rel=1e-6
        )
        assert wa["creepage"]["lateral"] == pytest.approx(-wb["creepage"]["lateral"], rel=1e-6)
    if support == "track":
        assert a["wheels"][0]["support_rolling_radius"] is None  # inf -> null
        assert a["longitudinal_creepage_factor"] == pytest.approx(1.0, rel=1e-12)


def test_centred_is_pure_rolling_and_factor_on_rollers(capsys):
    """Centred: zero longitudinal/lateral creepage. Rollers: paper factor (r0 + r_r)/r_r."""
    for kin in ("paper", "exact"):
        p = payload(capsys, "--support", "rollers", "--kinematics", kin)
        for w in p["wheels"]:
            assert abs(w["creepage"]["longitudinal"]) < 1e-14
            assert abs(w["creepage"]["lateral"]) < 1e-14
            assert abs(w["gap"]) < 1e-15
    paper = payload(capsys, "--support", "rollers", "--kinematics", "paper")
    assert paper["longitudinal_creepage_factor"] == pytest.approx((0.46 + 0.9) / 0.9, rel=1e-6)


def test_human_table(capsys):
    assert main(["geometry", "--support", "rollers", "--lateral", "0.001"]) == 0
    text = capsys.readouterr().out
    assert "longitudinal creepage factor" in text and "rolling radius" in text


@pytest.mark.parametrize("bad", [["--speed", "0"], ["--speed", "nan"], ["--lateral", "nan"]])
def test_bad_input_is_one_line_exit_2(bad):
    out = run_cli("geometry", *bad)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr and "must be" in lines[0]
