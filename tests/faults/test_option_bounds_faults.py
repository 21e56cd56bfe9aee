"""Bounds of the command-line options (``wheelset_mj.commands.option_bounds``): each value the
issue found accepted (``geometry --lateral 1``, ``patch --grid 100000 100000``, ``patch
--creepage 1e300 0 0``, ``patch --normal-load 1e300``) is one line of error naming the option
and its valid range, exit 2, computed nothing; values at the bound are accepted."""

from __future__ import annotations

import contextlib
import io
import json
import math
import time

import pytest

from wheelset_mj.cli import main
from wheelset_mj.commands import option_bounds
from wheelset_mj.config.params import reference_params
from wheelset_mj.config.scenario import MAX_INITIAL_YAW
from wheelset_mj.errors import ScenarioError

DERAIL = reference_params().flange.derailment_displacement  # 0.03 m in paper_dicone


def _main(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


@pytest.mark.parametrize(
    ("argv", "needles"),
    [
        (["geometry", "--lateral", "1"], ["--lateral = 1 m", "<= 0.03 m", "derailment"]),
        (["geometry", "--lateral", "-0.0301"], ["--lateral", "<= 0.03 m"]),
        (["geometry", "--longitudinal", "1e300"], ["--longitudinal", "<= 0.03 m"]),
        (["geometry", "--yaw", "0.2"], ["--yaw = 0.2 rad", "+-0.1 rad"]),
        (["geometry", "--params", "s1002_uic60", "--lateral", "1"], ["--lateral", "0.03 m"]),
        (["patch", "--grid", "100000", "100000"], ["--grid 100000 100000", "at most 1000000"]),
        (["patch", "--grid", "41", "40", "--creep-model", "exact"], ["at most 1600", "exact"]),
        (["creep-curve", "--grid", "50", "50", "--compare-exact"], ["--grid 50 50", "1600"]),
        (["patch", "--creepage", "1e300", "0", "0"], ["--creepage VX = 1e+300", "<= 1"]),
        (["patch", "--creepage", "0", "-1.5", "0"], ["--creepage VY = -1.5", "+-1"]),
        (["patch", "--creepage", "0", "0", "1e300", "--creep-model", "table"], ["SPIN", "+-1000"]),
        (["patch", "--normal-load", "1e300"], ["--normal-load = 1e+300 N", "1e+07 N"]),
        # Simulation: speed <= MAX_SPEED (1e6 m/s was a traceback in the indices), steps <=
        # MAX_STEPS (dt = 1e-300 s was a traceback in mj_step)
        (["simulate", "--speed", "1e6", "--duration", "0.01"], ["speed = 1e+06 m/s", "300"]),
        (["simulate", "--dt", "1e-300", "--duration", "0.01"], ["1e+298 steps", "raise dt"]),
    ],
)
def test_out_of_range_options_are_one_line_errors(argv, needles):
    start = time.monotonic()
    code, stdout, stderr = _main(*argv)
    assert code == 2 and stdout == ""
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("wheelset-mj: error: "), stderr
    for needle in needles:
        assert needle in lines[0]
    assert time.monotonic() - start < 20.0  # refused before the computation


@pytest.mark.parametrize(
    "argv",
    [
        ["geometry", "--lateral", str(DERAIL), "--json"],
        ["geometry", "--lateral", str(-DERAIL), "--yaw", str(MAX_INITIAL_YAW), "--json"],
        ["patch", "--creepage", "1", "-1", "1000", "--creep-model", "table", "--json"],
        ["patch", "--creepage", "-1", "1", "-1000", "--creep-model", "saturated", "--json"],
        ["patch", "--normal-load", "1e7", "--creepage", "1", "1", "0", "--json"],
        ["patch", "--grid", "1000", "1000", "--json"],
    ],
)
def test_values_at_the_bounds_give_finite_results(argv):
    code, stdout, stderr = _main(*argv)
    assert code == 0, stderr
    payload = json.loads(stdout)
    numbers = json.dumps(payload)
    assert "NaN" not in numbers and "Infinity" not in numbers


def test_patch_at_gross_sliding_is_mu_n_for_the_saturated_law():
    """At the creepage bound the Shen-Hedrick-Elkins law is saturated: |T| = mu N (1e-9)."""
    code, stdout, _ = _main(
        "patch", "--creepage", "1", "-1", "0", "--creep-model", "saturated", "--json"
    )
    assert code == 0
    p = json.loads(stdout)
    mu_n = p["friction_coefficient"] * p["normal_load"]
    assert math.hypot(p["forces"]["Tx"], p["forces"]["Ty"]) == pytest.approx(mu_n, rel=1e-9)


def test_grid_bounds_are_inclusive():
    assert option_bounds.check_grid("exact", (40, 40)) == (40, 40)
    assert option_bounds.check_grid("fastsim", (1000, 1000)) == (1000, 1000)
    with pytest.raises(ScenarioError, match="at most 1600"):
        option_bounds.check_grid("exact", (1600, 2))
    option_bounds.check_creepages(1.0, -1.0, -option_bounds.MAX_SPIN)
    option_bounds.check_normal_load(option_bounds.MAX_NORMAL_LOAD)
    option_bounds.check_normal_load(None)


def test_profile_pose_search_failure_names_the_options(monkeypatch):
    """A pose the profile pair's contact search cannot reach is one line naming the options."""
    import wheelset_mj.analysis.profile_geometry as profile_geometry
    from wheelset_mj.errors import NumericalError

    def no_pose(params, lateral, yaw):
        raise NumericalError(f"profile contact constraint: no pose at v={lateral:g} m")

    monkeypatch.setattr(profile_geometry, "pose_contacts", no_pose)  # the command's, at run
    code, stdout, stderr = _main("geometry", "--params", "s1002_uic60", "--lateral", "0.01")
    assert code == 2 and stdout == ""
    assert stderr.count("\n") == 1 and "--lateral 0.01 m --yaw 0 rad" in stderr


# -- every physical option of every command: finite and within OPTION_LIMITS -----------------

LIMIT_CASES = [
    (["simulate", "--axle-torque", "1e300", "--creep-model", "saturated"], "--axle-torque"),
    (
        ["bifurcation", "--speeds", "10:20:5", "--method", "ramp", "--ramp-rate", "1e300"],
        "--ramp-rate",
    ),
    (["bifurcation", "--speeds", "10:20:5", "--duration", "1e300"], "--duration"),
    (["geometry", "--speed", "1e300"], "--speed"),
    (["patch", "--speed", "1e300", "--creep-model", "polach"], "--speed"),
    (["creep-curve", "--speed", "1e300", "--creep-model", "polach"], "--speed"),
    (["curve", "--radius", "1e300", "--speed", "30"], "--radius"),
    (["curve", "--radius", "600", "--speed", "30", "--settle", "1e300"], "--settle"),
    (["traction", "--creepages", "0:0.01:0.005", "--settle", "inf"], "--settle"),
    (["simulate", "--initial-lateral", "inf"], "--initial-lateral"),
    (["view", "--no-window", "--speed", "1e300"], "--speed"),
    (
        [
            "curve",
            "--radius",
            "600",
            "--speed",
            "30",
            "--support",
            "rollers",
            "--speed-error",
            "1e300",
        ],
        "--speed-error",
    ),  # fmt: skip
    (["stability", "--creepage-factor", "1e300", "--speeds", "10:20:5"], "creepage_factor"),
    (["rig-design", "--roller-radii", "0.3:1:0.1", "--bias-percent", "1e300"], "--bias-percent"),
    (["rig-design", "--roller-radii", "0.3:1:0.1", "--scale", "1e300"], "--scale"),
    (["scale", "--factor", "1e300"], "--factor"),
]


@pytest.mark.parametrize(
    ("argv", "option"), LIMIT_CASES, ids=[" ".join(c[0][:3]) for c in LIMIT_CASES]
)
def test_absurd_physical_options_are_one_line_errors(argv, option, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, stdout, stderr = _main(*argv)
    assert code == 2 and stdout == ""
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("wheelset-mj: error: "), stderr
    assert option in lines[0]
    assert list(tmp_path.iterdir()) == []  # refused before anything was written


def test_every_physical_dimension_has_a_limit():
    from wheelset_mj.commands.common import OPTION_LIMITS, PHYSICAL_OPTIONS
    from wheelset_mj.config.scenario import MAX_DURATION
    from wheelset_mj.sim.simulation import MAX_SPEED

    assert set(PHYSICAL_OPTIONS.values()) <= set(OPTION_LIMITS)
    assert OPTION_LIMITS["speed"][0] == MAX_SPEED and OPTION_LIMITS["time"][0] == MAX_DURATION


def test_the_api_refuses_an_initial_pose_beyond_the_bounds():
    from wheelset_mj.sim.simulation import Simulation

    sim = Simulation(reference_params(), speed=30.0)
    for kwargs in ({"initial_lateral": 1e300}, {"initial_yaw": math.nan}):
        with pytest.raises(ScenarioError, match="must be finite with"):
            sim.reset(**kwargs)
