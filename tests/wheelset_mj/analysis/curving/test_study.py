"""A rig's emulation of a curve for the bogie: the roller pairs' yaw b/R is what makes it."""

from __future__ import annotations

import pytest

from wheelset_mj.analysis.curving.study import curve_study, emulation_error, rig_params
from wheelset_mj.config.params import load_params
from wheelset_mj.track.steady_curve import SteadyCurve
from wheelset_mj.vehicles.data import load_vehicle


@pytest.mark.slow
def test_bogie_rig_emulation_with_pair_yaw() -> None:
    """1600 m, 110 mm cant, 100 mm deficiency, 10 km rollers (r_r -> infinity): with the roller
    pairs yawed by x/R, speed difference and lateral force, the steady creepages and creep
    forces are within 5 % of the track's (the offsets within 1 %); without the yaw the
    longitudinal creepages are off by more than 50 %."""
    vehicle = load_vehicle("bogie")
    params = load_params("cooperrider_bogie")
    curve = SteadyCurve.from_cant_deficiency(1600.0, 0.11, 0.1)
    track = curve_study(params, curve, vehicle)
    rig = rig_params(params, 1e4)
    yawed = emulation_error(track, curve_study(rig, curve, vehicle, check_rollers=False))
    for name in ("creepage_x", "creepage_y", "spin", "tx", "ty", "q"):
        assert yawed[name] < 0.05, (name, yawed[name])
    assert yawed["lateral"] < 0.01
    plain = emulation_error(
        track, curve_study(rig, curve, vehicle, pair_yaw=False, check_rollers=False)
    )
    assert plain["creepage_x"] > 0.5
