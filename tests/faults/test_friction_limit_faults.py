"""Friction always limits: a traction test or an axle torque never carries more than mu N per
wheel, whatever the creep law. The linear law has no friction limit, so a traction curve with
it stops as "sliding" at the first step where it would ask more than mu N (Coulomb), and an
axle torque beyond the adhesion limit 2 mu N r0 with it is refused in one line; a saturating
law slides (status "sliding", exit 6), braking as well as traction, not "derailed"."""

from __future__ import annotations

import pytest

from tests.faults.helpers import one_line_error
from wheelset_mj.analysis.traction import traction_curve
from wheelset_mj.cli import main
from wheelset_mj.config.params import reference_params


def _mu_n_r0() -> tuple[float, float]:
    p = reference_params()
    mu_n = p.material.friction_coefficient * p.normal_load_per_wheel
    return mu_n, mu_n * p.wheelset.rolling_radius


@pytest.mark.slow
def test_the_linear_law_stops_as_sliding_where_it_would_pass_mu_n():
    params = reference_params()
    mu_n, _ = _mu_n_r0()
    curve = traction_curve(params, [-0.004, -1e-4, 0.0, 1e-4, 0.004], creep_model="linear")
    assert curve.status == "sliding"
    assert "linear law" in curve.message and "no friction limit" in curve.message
    # the steps kept are within Coulomb's bound (|Tx| <= mu N per wheel); f11 * 4e-3 is 4.5x it
    assert curve.adhesion_limit.max() <= mu_n
    assert (
        curve.adhesion_limit
        <= params.material.friction_coefficient * curve.normal_force.min(axis=0)
    ).all()
    assert curve.f11 * 4e-3 > 4.0 * mu_n
    assert sorted(curve.targets.tolist()) == [-1e-4, 0.0, 1e-4]


def test_traction_cli_defaults_to_a_saturating_law(capsys):
    import numpy as np

    mu = reference_params().material.friction_coefficient
    code = main(["traction", "--creepages=-0.01:0.01:0.005", "--json"])
    out = capsys.readouterr().out
    import json

    payload = json.loads(out)
    assert payload["creep_model"] == "saturated"
    for wheel in payload["wheels"].values():  # Coulomb's bound at each step's own N
        tx, n = np.array(wheel["creep_force"]), np.array(wheel["normal_force"])
        assert np.all(np.abs(tx) <= mu * n * (1.0 + 1e-9))
    assert code == (6 if payload["status"] == "sliding" else 0)


@pytest.mark.parametrize("torque", [3000.0, -3000.0])
def test_an_axle_torque_beyond_adhesion_with_the_linear_law_is_refused(capsys, torque):
    _, mu_n_r0 = _mu_n_r0()
    assert abs(torque) > 2.0 * mu_n_r0
    code = main(["simulate", "--duration", "0.1", "--axle-torque", str(torque)])
    line = one_line_error(capsys.readouterr().err)
    assert code == 2
    assert "--axle-torque" in line and "no friction limit" in line
    assert f"{2.0 * mu_n_r0:.4g} N m" in line


@pytest.mark.parametrize("torque", [3000.0, -3000.0], ids=["traction", "braking"])
def test_an_axle_torque_beyond_adhesion_slides_with_a_saturating_law(capsys, torque):
    code = main(
        ["simulate", "--duration", "2", "--axle-torque", str(torque),
         "--creep-model", "saturated", "--json"]
    )  # fmt: skip
    import json

    s = json.loads(capsys.readouterr().out)
    assert s["status"] == "sliding" and code == 6, s["message"]
