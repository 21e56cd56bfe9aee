"""The MuJoCo model in a constant curve: Newton's steady state against the closed form, the time
simulation settling on it, the lateral force balance, and a rig's emulation of the curve."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from contact_plugin import WheelOut, pair_records
from wheelset_mj.analysis.curving.closed_form import pure_rolling_offset, quasi_static_wheelset
from wheelset_mj.analysis.curving.quantities import curving_quantities
from wheelset_mj.analysis.curving.steady_state import steady_state
from wheelset_mj.config.params import Params, load_params
from wheelset_mj.dofs import Dof
from wheelset_mj.errors import ScenarioError
from wheelset_mj.sim.curve import CurveObserver, apply_curve, clear_curve, curve_motion
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.track.steady_curve import SteadyCurve

pytestmark = pytest.mark.slow


def curved(
    params: Params, curve: SteadyCurve, mode: str = "track", run: float = 0.0, channel: bool = False
) -> Simulation:
    """The curve on the per-pair frame-speed path, or (``channel``) through the kernel's
    support-frame channel."""
    sim = Simulation(params, curve.speed, support_motion=curve_motion(curve) if channel else None)
    apply_curve(sim, curve, mode)
    if run > 0.0:
        sim.run(duration=run)
    return sim


@pytest.mark.parametrize("channel", [False, True])
def test_suspended_wheelset_against_the_linear_steady_state(channel: bool) -> None:
    """3000 m, 50 mm cant, 50 mm cant deficiency (no flange contact): lateral offset and angle
    of attack of the MuJoCo model's steady state within 2 % of the closed form; a 6 s run from
    the centred wheelset settles on it within 1 %."""
    params = load_params("paper_dicone")
    curve = SteadyCurve.from_cant_deficiency(3000.0, 0.05, 0.05)
    reference = quasi_static_wheelset(params, curve, spin=channel)
    sim = curved(params, curve, run=6.0, channel=channel)
    settled = sim.data.qpos.copy()
    state = steady_state(sim)
    assert state.residual < 1e-6
    assert state.qpos[Dof.LATERAL] == pytest.approx(reference.lateral, rel=0.02)
    assert state.qpos[Dof.YAW] == pytest.approx(reference.yaw, rel=0.02)
    assert settled[Dof.LATERAL] == pytest.approx(state.qpos[Dof.LATERAL], rel=0.01)
    assert settled[Dof.YAW] == pytest.approx(state.qpos[Dof.YAW], rel=0.01)


def test_free_wheelset_on_the_pure_rolling_line() -> None:
    """No lateral or yaw suspension (the longitudinal springs kept, at b = 0: they carry the
    curving resistance), balanced cant, 3000 m: the MuJoCo steady state's offset is
    a0 r0 / (lambda R) outwards within 2 %, its angle of attack below 1e-5 rad."""
    params = load_params("paper_dicone")
    sus = dataclasses.replace(params.suspension, lateral_stiffness=0.0, spring_half_spacing=0.0)
    free = dataclasses.replace(params, suspension=sus)
    cant = 0.1
    radius = 3000.0
    speed = math.sqrt(9.81 * radius * math.tan(math.asin(cant / 1.5)))
    curve = SteadyCurve(radius, cant, speed)
    state = steady_state(curved(free, curve))
    assert state.qpos[Dof.LATERAL] == pytest.approx(-pure_rolling_offset(params, radius), rel=0.02)
    assert abs(state.qpos[Dof.YAW]) < 1e-5


@pytest.mark.parametrize("channel", [False, True])
@pytest.mark.parametrize("deficiency", [0.0, 0.1])
def test_lateral_force_balance(deficiency: float, channel: bool) -> None:
    """sum Y (wheel on rail, outwards) = m a_nc - F_suspension: with no cant deficiency the
    suspension's force alone, within 1e-6 relative."""
    params = load_params("paper_dicone")
    curve = SteadyCurve.from_cant_deficiency(3000.0, 0.1, deficiency)
    sim = curved(params, curve, run=1.0, channel=channel)
    steady_state(sim)
    q = curving_quantities(sim, curve)[0]
    suspension = -params.suspension.lateral_stiffness * q.lateral  # on the wheelset, +y
    body = params.wheelset.mass * curve.uncompensated_acceleration
    expected = body - suspension  # outwards (-y) in a left-hand curve
    assert q.sum_y == pytest.approx(expected, rel=1e-6)
    if deficiency == 0.0:
        assert q.sum_y == pytest.approx(-suspension, rel=1e-6)


@pytest.mark.parametrize("radius", [600.0, 3000.0])
def test_rig_emulation_in_the_large_roller_limit(radius: float) -> None:
    """Rollers of 10 km (r_r -> infinity) emulating the curve (surface speeds V (1 -+ a0/R),
    a lateral m a_nc): steady creepages and creep forces within 5 % of the track's; what is
    left is the rig's vertical g against the track's g_n (normal loads within 1 %)."""
    params = load_params("paper_dicone")
    rig = params.with_support("rollers")
    rig = dataclasses.replace(rig, support=dataclasses.replace(rig.support, roller_radius=1e4))
    curve = SteadyCurve.from_cant_deficiency(radius, 0.1, 0.1)
    out = []
    for p, mode in ((params, "track"), (rig, "rig")):
        sim = curved(p, curve, mode, run=3.0)
        steady_state(sim)
        out.append(pair_records(sim.data).copy())
    track, emulated = out
    for col in (WheelOut.VX, WheelOut.VY, WheelOut.TX, WheelOut.TY):
        scale = np.max(np.abs(track[:, col]))
        assert np.max(np.abs(emulated[:, col] - track[:, col])) < 0.05 * scale, col.name
    n = track[:, WheelOut.N]
    assert np.max(np.abs(emulated[:, WheelOut.N] - n)) < 0.01 * np.max(n)


def test_straight_track_unchanged_after_a_curve_is_cleared() -> None:
    """A curve written and cleared leaves the straight run bit for bit as a fresh one."""
    params = load_params("paper_dicone")
    fresh = Simulation(params, 30.0)
    fresh.reset(initial_lateral=1e-3)
    a = fresh.run(duration=0.2)
    other = Simulation(params, 30.0)
    apply_curve(other, SteadyCurve(600.0, 0.1, 30.0))
    clear_curve(other, params.load.gravity)
    other.reset(initial_lateral=1e-3)
    b = other.run(duration=0.2)
    assert np.array_equal(a.lateral, b.lateral) and np.array_equal(a.yaw, b.yaw)


def test_driven_rig_carries_the_speed_difference_through_its_loops() -> None:
    """Independent drives (PI speed loops, no steady speed error) reach the ideal rig's
    steady state: offset and creepages within 1e-4 relative; a common shaft is refused."""
    curve = SteadyCurve.from_cant_deficiency(1600.0, 0.1, 0.1)
    ideal = load_params("paper_dicone").with_support("rollers")
    driven = load_params("paper_dicone_driven").with_overrides(['rig.drive="independent"'])
    out = []
    for p in (ideal, driven):
        sim = Simulation(p, curve.speed)
        sim.run(duration=3.0, observers=(CurveObserver(curve, "rig"),))
        state = steady_state(sim)
        out.append((state.qpos[Dof.LATERAL], pair_records(sim.data)[:, WheelOut.VX].copy()))
    assert out[1][0] == pytest.approx(out[0][0], rel=1e-4)
    assert np.allclose(out[1][1], out[0][1], rtol=1e-4, atol=0)
    shaft = Simulation(load_params("paper_dicone_driven"), curve.speed)
    with pytest.raises(ScenarioError, match="rig.drive"):
        apply_curve(shaft, curve, "rig")
