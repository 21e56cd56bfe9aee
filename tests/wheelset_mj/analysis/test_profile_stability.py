"""Linear stability of profile sets (``wheelset_mj.analysis.profile_dynamics``,
``wheelset-mj stability --params s1002_uic60``).

References: the paper's dicone written as profiles (``contact_plugin.geometry.profiles.dicone``)
run through the profile pairs must give the analytic dicone's critical speed: the closed-form
(v, psi) model with the exact kinematics (``stability.sweep.analyse``, model closed-form) and
the full-order elastic linearisation of the dicone's force model (model full-order), within
0.5 % (measured: 0.23 % from the closed form, 0.002 % from the full-order model, both supports).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from contact_plugin.geometry.profiles.dicone import dicone_profiles
from wheelset_mj.analysis.profile_dynamics import (
    LinearMethod,
    closed_form_critical_speed,
    linear_stability,
)
from wheelset_mj.analysis.profile_geometry import profile_setup
from wheelset_mj.analysis.stability.sweep import analyse, parse_speed_range
from wheelset_mj.config.params import load_params, reference_params

SUPPORTS = ("track", "rollers")


@pytest.mark.parametrize("support", SUPPORTS)
@pytest.mark.slow
def test_dicone_as_profiles_gives_the_analytic_critical_speed(support: str) -> None:
    params = reference_params().with_support(support)
    got = linear_stability(params, np.arange(40.0, 121.0, 10.0), profiles=dicone_profiles(params))
    assert got.method is LinearMethod.ANY_MODEL
    assert got.critical_speed is not None
    grid = parse_speed_range("1:150:0.5")
    for model in ("closed-form", "full-order"):
        ref = analyse(params, kinematics="exact", model=model, speeds=grid).critical.speed
        assert ref is not None
        assert got.critical_speed == pytest.approx(ref, rel=5e-3), model


@pytest.mark.slow
def test_cli_profile_set_any_model(run_cli) -> None:  # type: ignore[no-untyped-def]
    """The command's JSON is the library's record; the default method is any-model."""
    params = load_params("s1002_uic60")
    out = run_cli(["stability", "--params", "s1002_uic60", "--speeds", "10:40:1", "--json"])
    assert out.code == 0, out.err
    d = json.loads(out.out)
    ref = linear_stability(params, parse_speed_range("10:40:1"))
    assert d["method"] == "any-model" and d["kinematics"] == "profiles"
    assert d["critical_speed"] == pytest.approx(ref.critical_speed, rel=1e-12)
    assert d["critical_speed_kmh"] == pytest.approx(3.6 * d["critical_speed"])
    assert d["hunting_wavelength"] == pytest.approx(d["critical_speed"] / d["hunting_frequency"])
    assert d["reason"] == ""
    assert len(d["sweep"]["speeds"]) == len(d["sweep"]["real"])


def test_cli_profile_set_closed_form_at_equivalent_conicity(run_cli) -> None:  # type: ignore[no-untyped-def]
    """``--linear-model closed-form``: the closed form at the Klingel equivalent conicity (3 mm),
    equal to ``closed_form_critical_speed`` at that conicity."""
    params = load_params("s1002_uic60").with_support("rollers")
    out = run_cli(
        ["stability", "--params", "s1002_uic60", "--support", "rollers", "--linear-model",
         "closed-form", "--speeds", "1:150:1", "--json"]
    )  # fmt: skip
    assert out.code == 0, out.err
    d = json.loads(out.out)
    assert d["method"] == "closed-form-equivalent-conicity"
    ref = closed_form_critical_speed(params, d["equivalent_conicity"])
    assert d["critical_speed"] == pytest.approx(ref, rel=1e-9)
    # Klingel: 2 pi sqrt(r0 e0 / lambda_e), r0 = 0.46 m, e0 = the nominal contact's offset
    setup = profile_setup(params)
    assert setup.rolling_radius == 0.46
    assert d["kinematic_wavelength"] == pytest.approx(
        2 * np.pi * np.sqrt(0.46 * setup.wheel_offset / d["equivalent_conicity"]), rel=1e-12
    )


@pytest.mark.parametrize("option", [["--plot", "x.png"], ["--linear-model", "numerical"]])
def test_cli_profile_set_refuses_dicone_only_options(run_cli, option: list[str]) -> None:  # type: ignore[no-untyped-def]
    out = run_cli(["stability", "--params", "s1002_uic60", *option])
    assert out.code == 2
    assert option[0] in out.err and len(out.err.strip().splitlines()) == 1
