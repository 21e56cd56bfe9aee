"""``wheelset-mj stability --drive ...`` (and a set with a driven [rig]): the driven-rig table as
JSON equal to the library's, the summary lines, one-line errors with exit code 2."""

from __future__ import annotations

import json

import pytest

from wheelset_mj.analysis.stability.driven import critical_speeds
from wheelset_mj.config.params import load_params


def test_json_table_equals_the_library(run_cli):
    out = run_cli(["stability", "--drive", "ideal,independent", "--inertia-factors", "1", "--json"])
    assert out.code == 0, out.err
    d = json.loads(out.out)
    assert d["model"] == "any-model" and d["support"] == "rollers"
    assert [r["drive"] for r in d["rows"]] == ["ideal", "independent"]
    lib = critical_speeds(load_params(None), ["ideal", "independent"], [1.0], kinematics="exact")
    for row, ref in zip(d["rows"], lib.rows, strict=True):
        assert row["speed"] == pytest.approx(ref.speed, rel=1e-12)
        assert row["speed_kmh"] == pytest.approx(ref.speed * 3.6, rel=1e-12)
        assert row["frequency"] == pytest.approx(ref.frequency, rel=1e-12)
    assert d["closed_form_speed"] == pytest.approx(lib.closed_form_speed, rel=1e-12)


def test_driven_set_selects_ideal_and_its_own_drive(run_cli):
    out = run_cli(["stability", "--params", "paper_dicone_driven", "--inertia-factors", "1"])
    assert out.code == 0, out.err
    lines = out.out.strip().splitlines()
    assert "any-model with roller and drive states" in lines[0]
    assert lines[1].strip().startswith("ideal: critical speed")
    assert lines[2].strip().startswith("common_shaft x1 (J_r 1600 kg m^2): critical speed")


@pytest.mark.parametrize(
    ("args", "field"),
    [
        (["--drive", "belt"], "--drive"),
        (["--drive", "independent", "--inertia-factors", "a,b"], "--inertia-factors"),
        (["--drive", "independent", "--inertia-factors", "-1"], "inertia factor"),
    ],
)
def test_bad_input_is_one_line_error(run_cli, args, field):
    out = run_cli(["stability", *args])
    assert out.code == 2
    assert field in out.err and len(out.err.strip().splitlines()) == 1


def test_profile_set_on_a_driven_rig_is_refused_in_one_line(run_cli):
    """The driven table compares with the dicone's closed form: a [profiles] set has none."""
    out = run_cli(
        ["stability", "--params", "s1002_uic60", "--support", "rollers", "--set",
         "rig.drive=common_shaft"]
    )  # fmt: skip
    assert out.code == 2
    assert "[profiles]" in out.err and len(out.err.strip().splitlines()) == 1


def test_loop_gains_json_equals_the_library(run_cli):
    from wheelset_mj.analysis.stability.driven import loop_gain_speeds

    out = run_cli(
        [
            "stability",
            "--drive",
            "independent",
            "--inertia-factors",
            "1",
            "--loop-gains",
            "0,64",
            "--json",
        ]
    )
    assert out.code == 0, out.err
    rows = json.loads(out.out)["loop_gains"]
    lib = loop_gain_speeds(load_params(None), "independent", [0.0, 64.0], "exact")
    assert [r["gain_factor"] for r in rows] == [0.0, 64.0]
    for row, ref in zip(rows, lib, strict=True):
        assert row["speed"] == pytest.approx(ref.speed, rel=1e-12)
    bad = run_cli(["stability", "--drive", "independent", "--loop-gains", "x"])
    assert bad.code == 2 and "--loop-gains" in bad.err
