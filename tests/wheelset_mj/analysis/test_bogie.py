"""The bogie (two wheelsets under a frame, secondary suspension to a fixed car body) on track and
on a four-roller rig: reductions to the single wheelset, the rig's r_r -> infinity limit, the
Cooperrider benchmark, bad input."""

import numpy as np
import pytest

from contact_plugin.errors import ParameterError
from wheelset_mj.analysis.stability import any_model as am
from wheelset_mj.analysis.stability.rig_vs_track import (
    fixed_frame,
    linear_factory,
    rig_vs_track,
    roller_radius_limit,
)
from wheelset_mj.analysis.stability.sweep import analyse
from wheelset_mj.config.params import load_params, reference_params
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.vehicles.data import load_vehicle, vehicle_from_dict

HASSARD_HOPF = 68.66  # [m/s], Hassard's worksheet, medium axle distance (b = 1.074 m)

# A test bogie: wheelbase 2.5 m, frame 2000 kg (I_x 1500, I_z 2500 kg m^2) at h1 = 0.1 m above
# the axle line, secondary lateral 2e5 N/m, 2e4 N s/m at h2 = 0.5 m, vertical 4e5 N/m,
# 3e4 N s/m per side at d2 = 1 m (roll 2 k_sz d2^2 = 8e5 N m/rad, 2 c_sz d2^2 = 6e4 N m s/rad),
# secondary yaw 1e6 N m/rad.
WHEELBASE = 2.5
H2 = 0.5
K_SY = 2e5


def bogie_vehicle(wheelbase: float = WHEELBASE) -> dict:
    return {
        "vehicle": {"name": "test-bogie", "params": "paper_dicone"},
        "body": [
            {
                "name": "frame",
                "parent": "world",
                "mass": 2000.0,
                "inertia": [1500.0, 2500.0, 2500.0],
                "pos": [0.0, 0.0, 0.1],
                "joints": [
                    "lateral",
                    {"name": "yaw", "stiffness": 1e6, "damping": 0.0},
                    {"name": "roll", "stiffness": 8e5, "damping": 6e4},
                ],
            }
        ],
        "wheelset": [
            {"name": "axle1", "parent": "frame", "pos": [0.5 * wheelbase, 0.0, -0.1]},
            {"name": "axle2", "parent": "frame", "pos": [-0.5 * wheelbase, 0.0, -0.1]},
        ],
        "spring": [
            {
                "name": "secondary/lateral",
                "bodies": ["world", "frame"],
                "axis": "y",
                "at": [0.0, 0.0, H2],
                "stiffness": K_SY,
                "damping": 2e4,
            }
        ],
    }


@pytest.fixture(scope="module")
def bogie_set():
    return reference_params(), vehicle_from_dict(bogie_vehicle(), "test-bogie")


@pytest.mark.parametrize("support", ["track", "rollers"])
@pytest.mark.slow
def test_fixed_frame_reduces_to_the_suspended_single_wheelset(bogie_set, support):
    """Frame welded to the car body: each wheelset is the single wheelset on its primary
    suspension; with the rear wheelset removed too. Both equal the single wheelset's
    any-model critical speed (1e-6) and its closed form (sweep.analyse) within 0.5 %."""
    params, vehicle = bogie_set
    params = params.with_support(support)
    cf = analyse(params, "exact", "closed-form").critical.speed
    single = am.critical_speed(am.wheelset_factory(params, "exact"), [0.9 * cf, 1.1 * cf])
    for wheelsets in (2, 1):
        fixed = am.critical_speed(
            linear_factory(params, fixed_frame(vehicle, wheelsets), "exact"),
            [0.9 * cf, 1.1 * cf],
        )
        assert fixed.speed == pytest.approx(single.speed, rel=1e-6)
        assert fixed.speed == pytest.approx(cf, rel=5e-3)
        assert fixed.at_critical.frequency == pytest.approx(single.at_critical.frequency, rel=1e-6)


@pytest.mark.slow
def test_free_frame_couples_the_axles(bogie_set):
    """With the frame free, the hunting mode involves the frame and both wheelsets and the
    critical speed differs from the single wheelset's."""
    row = rig_vs_track(*bogie_set, kinematics=("exact",))[0]
    assert row.critical_speed is not None
    single = analyse(bogie_set[0], "exact", "closed-form").critical.speed
    assert abs(row.critical_speed / single - 1.0) > 0.05
    assert row.mode["frame/lateral"][0] > 0.1
    assert row.mode["axle2/lateral"][0] > 0.1


@pytest.mark.slow
def test_rig_tends_to_track_as_roller_radius_grows():
    """Cooperrider bogie: r_r = 0.6 m x 4^k against the track; the difference falls like
    1/r_r (ratio ~ 4 per step) and is below 0.1 % at r_r = 153.6 m."""
    params, bogie = load_params("cooperrider_bogie"), load_vehicle("bogie")
    radii = [0.6 * 4.0**k for k in range(5)]
    rows = roller_radius_limit(
        params, bogie, radii, "exact", "vermeulen-johnson", speeds=[40.0, 70.0]
    )
    track = rows[-1].critical_speed
    errors = np.array([abs(r.critical_speed - track) for r in rows[:-1]])
    assert np.all(np.diff(errors) < 0.0)
    assert errors[-1] / track < 1e-3
    ratios = errors[:-1] / errors[1:]
    assert np.all(ratios[1:] > 2.5)  # O(1/r_r); the first step is still pre-asymptotic


@pytest.mark.slow
def test_cooperrider_linear_critical_speed_is_hassards_hopf_point():
    """The shipped bogie (the reconstructed benchmark set) with the default ``stability
    --vehicle bogie`` kinematics (the paper's dicone on a crowned rail, not the benchmark's
    knife edge) is within 1 % of the published Hopf point (measured -0.26 %); the benchmark's
    own kinematics within 0.3 % (``tests/validation/test_cooperrider_independent.py``)."""
    params, bogie = load_params("cooperrider_bogie"), load_vehicle("bogie")
    crit = am.critical_speed(
        linear_factory(params, bogie, "paper", "vermeulen-johnson"), [40.0, 60.0, 80.0, 100.0]
    )
    assert crit.speed == pytest.approx(HASSARD_HOPF, rel=1e-2)


def test_wheelbase_on_one_roller_pair_is_a_one_line_error(bogie_set):
    p = bogie_set[0].with_support("rollers")  # r_r = 0.9 m
    short = vehicle_from_dict(bogie_vehicle(wheelbase=1.5), "test-bogie")
    with pytest.raises(ParameterError, match="would overlap") as err:
        Simulation(p, 30.0, vehicle=short)
    assert "\n" not in str(err.value)
    assert "'axle1' and 'axle2'" in str(err.value)


def test_secondary_lateral_spring_is_a_tendon_with_the_roll_lever(bogie_set):
    """The secondary lateral spring's length is y_f - h2 phi_f: its generalised stiffness on
    (y_f, phi_f) is k_sy [[1, -h2], [-h2, h2^2]] (plus the roll springs 2 k_sz d2^2)."""
    import mujoco

    params, vehicle = bogie_set
    m = Simulation(params, 30.0, vehicle=vehicle).model
    d = mujoco.MjData(m)
    tendon = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_TENDON, "spring/secondary/lateral")
    assert m.tendon_stiffness[tendon] == K_SY
    for joint, expected in (("frame/lateral", 1e-3), ("frame/roll", -H2 * 1e-3)):
        d.qpos[:] = m.qpos0
        j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, joint)
        d.qpos[m.jnt_qposadr[j]] = 1e-3
        mujoco.mj_fwdPosition(m, d)
        assert d.ten_length[tendon] == pytest.approx(expected, rel=1e-9)


@pytest.mark.slow
def test_stability_command_vehicle_bogie(capsys):
    """``stability --vehicle bogie --json``: the JSON's critical_speed is the any-model one
    with the command's default kinematics (exact), within 1 % of the benchmark's Hopf point."""
    import json

    from wheelset_mj.cli import main

    assert main(["stability", "--vehicle", "bogie", "--speeds", "60:80:10", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    params, bogie = load_params("cooperrider_bogie"), load_vehicle("bogie")
    crit = am.critical_speed(linear_factory(params, bogie, "exact"), [60.0, 70.0, 80.0])
    assert payload["vehicle"] == "bogie"
    assert payload["critical_speed"] == pytest.approx(crit.speed, rel=1e-6)
    assert payload["critical_speed"] == pytest.approx(HASSARD_HOPF, rel=1e-2)
    assert main(["stability", "--vehicle", "no_such_vehicle"]) == 2
    err = capsys.readouterr().err.strip()
    assert "no_such_vehicle" in err and "\n" not in err
