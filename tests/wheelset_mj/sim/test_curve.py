"""A curve written into a Simulation: what reaches the model, and the one-line errors."""

from __future__ import annotations

import numpy as np
import pytest

from contact_plugin import ContactParam, pair_contact
from wheelset_mj.config.params import load_params
from wheelset_mj.errors import ScenarioError
from wheelset_mj.sim.curve import apply_curve
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.track.steady_curve import SteadyCurve


def test_gravity_and_pair_frame_speeds() -> None:
    """opt.gravity is the curve's effective gravity (the rig's keeps g vertical); each pair's
    frame speed is sigma Omega a0: the outer (right) rail of a left-hand curve runs faster."""
    params = load_params("paper_dicone")
    curve = SteadyCurve(600.0, 0.1, 30.0)
    sim = Simulation(params, 30.0)
    apply_curve(sim, curve)
    assert np.array_equal(sim.model.opt.gravity, curve.effective_gravity)
    right = pair_contact(sim.model, 0)[ContactParam.FRAME_SPEED]
    left = pair_contact(sim.model, 1)[ContactParam.FRAME_SPEED]
    assert right == pytest.approx(-30.0 * 0.75 / 600.0, rel=1e-15)
    assert left == pytest.approx(-right, rel=1e-15)
    apply_curve(sim, curve, "rig")
    assert sim.model.opt.gravity[2] == -9.81


def test_bad_curve_settings_are_one_line() -> None:
    params = load_params("paper_dicone")
    sim = Simulation(params, 30.0)
    for call in (
        lambda: apply_curve(sim, SteadyCurve(600.0, 0.1, 31.0)),
        lambda: apply_curve(sim, SteadyCurve(600.0, 0.1, 30.0), "track", speed_error=0.01),
    ):
        with pytest.raises(ScenarioError) as info:
            call()
        assert "\n" not in str(info.value)
