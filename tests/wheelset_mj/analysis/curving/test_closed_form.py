"""The linear quasi-static wheelset against the pure-rolling line and its own limits."""

from __future__ import annotations

import dataclasses
import math

import pytest

from contact_plugin import paper_coefficients
from wheelset_mj.analysis.curving.closed_form import pure_rolling_offset, quasi_static_wheelset
from wheelset_mj.config.params import Params, load_params
from wheelset_mj.track.steady_curve import SteadyCurve


def free(params: Params) -> Params:
    """The wheelset without its primary suspension."""
    sus = dataclasses.replace(params.suspension, lateral_stiffness=0.0, longitudinal_stiffness=0.0)
    return dataclasses.replace(params, suspension=sus)


@pytest.mark.parametrize("radius", [1600.0, 3000.0, 6000.0])
def test_free_wheelset_on_the_pure_rolling_line(radius: float) -> None:
    """No suspension, balanced cant: v = -a0 r0 / (lambda R) within 2 % (Wickens 2003 sec. 2.4);
    the remainder is the spin creep (f23, f33) and the load stiffness."""
    params = load_params("paper_dicone")
    cant = 0.1
    speed = math.sqrt(9.81 * radius * math.tan(math.asin(cant / 1.5)))
    curve = SteadyCurve(radius, cant, speed)
    q = quasi_static_wheelset(free(params), curve)
    expected = -pure_rolling_offset(params, radius)
    assert q.lateral == pytest.approx(expected, rel=0.02)
    # the paper's eq 13 conicity of the dicone on the rail crown, lambda = 0.03627
    paper = -0.75 * 0.46 / (paper_coefficients(params).lambda_ * radius)
    assert q.lateral == pytest.approx(paper, rel=0.02)


def test_right_hand_curve_mirrors_the_left() -> None:
    params = load_params("paper_dicone")
    left = quasi_static_wheelset(params, SteadyCurve(1000.0, 0.05, 30.0, hand="left"))
    right = quasi_static_wheelset(params, SteadyCurve(1000.0, 0.05, 30.0, hand="right"))
    assert right.lateral == pytest.approx(-left.lateral, rel=1e-12)
    assert right.yaw == pytest.approx(-left.yaw, rel=1e-12)


def test_yaw_stiffness_pulls_the_wheelset_off_the_pure_rolling_line() -> None:
    """With the primary yaw stiffness the wheelset cannot steer radially: short of the
    pure-rolling line, nose outwards, and ever further short as the stiffness grows."""
    params = load_params("paper_dicone")
    curve = SteadyCurve(3000.0, 0.1, 40.0)
    ratios = []
    for kx in (1e5, 2e5, 4e5):
        sus = dataclasses.replace(params.suspension, longitudinal_stiffness=kx)
        q = quasi_static_wheelset(dataclasses.replace(params, suspension=sus), curve)
        ratios.append(q.lateral / -pure_rolling_offset(params, 3000.0))
        assert q.yaw < 0.0
    assert 1.0 > ratios[0] > ratios[1] > ratios[2] > 0.0
