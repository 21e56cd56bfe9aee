"""The bogie's linear steady curving against the MuJoCo bogie on a rig emulating the curve."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from wheelset_mj.analysis.curving.bogie_closed_form import BogieCurving, quasi_static_bogie
from wheelset_mj.analysis.curving.steady_state import steady_state
from wheelset_mj.analysis.curving.study import rig_params
from wheelset_mj.config.params import load_params
from wheelset_mj.dofs import Dof
from wheelset_mj.errors import ParameterError
from wheelset_mj.sim.curve import CurveObserver
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.track.steady_curve import SteadyCurve
from wheelset_mj.vehicles.data import load_vehicle

# The Cooperrider bogie as it was before the benchmark's set: a frame on two wheelsets with the
# parameter set's primary springs, the structure Boocock's closed form has (the benchmark
# bogie adds primary roll elements between frame and wheelsets, which it has not)
DATA = Path(__file__).resolve().parents[3] / "data"
BEFORE_PARAMS = DATA / "cooperrider_bogie_before_benchmark.toml"
BEFORE_BOGIE = DATA / "bogie_before_benchmark.toml"


def _assert_steady_state_is(sim: Simulation, reference: BogieCurving, radius: float) -> None:
    """Newton's steady state of ``sim`` against the closed form: the frame's and wheelsets'
    lateral offsets within 2 % of the largest, their yaws within 2 % of b / R, the frame's roll
    within 2 %."""
    state = steady_state(sim)
    joint = {
        n: int(sim.model.jnt_qposadr[mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_JOINT, n)])
        for n in ("frame/lateral", "frame/yaw", "frame/roll")
    }
    wheelsets = sim.fleet.built.wheelsets  # type: ignore[union-attr]
    lateral = np.array(
        [state.qpos[joint["frame/lateral"]]] + [state.qpos[w.qpos[Dof.LATERAL]] for w in wheelsets]
    )
    expected = np.concatenate([[reference.frame[0]], reference.lateral])
    assert np.max(np.abs(lateral - expected)) < 0.02 * np.max(np.abs(expected))
    radial = 1.074 / radius
    yaws = np.array(
        [state.qpos[joint["frame/yaw"]]] + [state.qpos[w.qpos[Dof.YAW]] for w in wheelsets]
    )
    assert (
        np.max(np.abs(yaws - np.concatenate([[reference.frame[1]], reference.yaw]))) < 0.02 * radial
    )
    assert state.qpos[joint["frame/roll"]] == pytest.approx(reference.frame[2], rel=0.02)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("radius", "deficiency", "roller"), [(1600.0, 0.1, 1e4), (3000.0, 0.0, 0.6)]
)
def test_bogie_on_the_rig_against_the_closed_form(
    radius: float, deficiency: float, roller: float
) -> None:
    """The Cooperrider bogie on a rig (roller pairs not yawed) emulating a curve with 110 mm
    cant: frame and wheelset offsets within 2 % of the largest, yaws within 2 % of b / R."""
    vehicle = load_vehicle(BEFORE_BOGIE)
    params = rig_params(load_params(BEFORE_PARAMS), roller)
    curve = SteadyCurve.from_cant_deficiency(radius, 0.11, deficiency)
    reference = quasi_static_bogie(
        params, vehicle, curve, support_yaw=False, spin=False, normal_gravity=9.81
    )
    sim = Simulation(params, curve.speed, vehicle=vehicle, check_rollers=False)
    sim.run(3.0, observers=(CurveObserver(curve, "rig"),))
    _assert_steady_state_is(sim, reference, radius)


@pytest.mark.slow
@pytest.mark.parametrize(("radius", "deficiency"), [(1600.0, 0.1), (3000.0, 0.0)])
def test_bogie_on_curved_track_against_the_closed_form(radius: float, deficiency: float) -> None:
    """The Cooperrider bogie on a curved track (the local track under each wheelset yawed by
    x/R and shifted by x^2/(2R), the rails turning at -V/R: the kernel's support-frame
    channel): frame and wheelset offsets within 2 % of the largest, yaws and angles of attack
    within 2 % of b / R, frame roll within 2 %."""
    from wheelset_mj.analysis.curving.quantities import curving_quantities
    from wheelset_mj.sim.curve import curve_motion

    vehicle = load_vehicle(BEFORE_BOGIE)
    params = load_params(BEFORE_PARAMS)
    curve = SteadyCurve.from_cant_deficiency(radius, 0.11, deficiency)
    reference = quasi_static_bogie(params, vehicle, curve)
    sim = Simulation(params, curve.speed, vehicle=vehicle, support_motion=curve_motion(curve))
    sim.run(3.0, observers=(CurveObserver(curve),))
    _assert_steady_state_is(sim, reference, radius)
    radial = 1.074 / radius
    aoa = np.array([w.angle_of_attack for w in curving_quantities(sim, curve)])
    assert np.max(np.abs(aoa - reference.angle_of_attack)) < 0.02 * radial


def test_bogie_on_track_steers_towards_radial() -> None:
    """On track the closed form's angles of attack lie between the rigid bogie's -+b/R and
    radial (0): the leading wheelset's nose outwards, the trailing one's inwards."""
    vehicle = load_vehicle(BEFORE_BOGIE)
    params = load_params(BEFORE_PARAMS)
    curve = SteadyCurve.from_cant_deficiency(1600.0, 0.11, 0.0)
    q = quasi_static_bogie(params, vehicle, curve)
    radial = 1.074 / 1600.0
    assert -radial < q.angle_of_attack[0] < 0.0 < q.angle_of_attack[1] < radial


def test_bogie_closed_form_refuses_other_vehicles() -> None:
    with pytest.raises(ParameterError) as info:
        quasi_static_bogie(
            load_params(BEFORE_PARAMS), load_vehicle("car"), SteadyCurve(1600.0, 0.1, 30.0)
        )
    assert "\n" not in str(info.value)


def test_bogie_closed_form_refuses_elements_it_does_not_model() -> None:
    """The benchmark bogie's primary roll elements (frame to wheelset) are refused in one
    line, not left out without a word."""
    with pytest.raises(ParameterError, match="primary/roll/axle1") as info:
        quasi_static_bogie(
            load_params("cooperrider_bogie"), load_vehicle("bogie"), SteadyCurve(1600.0, 0.1, 30.0)
        )
    assert "\n" not in str(info.value)
