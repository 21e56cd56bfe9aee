"""Nonlinear runs of the Cooperrider bogie through the general path (``RunSpec.vehicle``,
``Simulation(vehicle="bogie")``) and ``bifurcation --vehicle bogie``: small runs follow the
linear eigenvalue of the same MuJoCo model, the Hopf point of this parameter set is
supercritical (limit-cycle amplitude squared linear in V - V_c), the sweep's nonlinear bracket
holds the linear critical speed, bad input is a one-line error."""

import json

import numpy as np
import pytest

from wheelset_mj.analysis.hunting.runs import Branch, RunSpec, run_one, sweep_run
from wheelset_mj.analysis.hunting.sweep import subcritical_speeds, sweep_cases, sweep_specs
from wheelset_mj.analysis.signals import OscillationKind, fit_damped_sine
from wheelset_mj.analysis.stability.any_model import critical_speed, hunting_eigen
from wheelset_mj.analysis.stability.rig_vs_track import LINEAR_TIMESTEP, linear_factory
from wheelset_mj.config.params import load_params
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.vehicles.data import load_vehicle

LAW = "vermeulen-johnson"  # the Cooperrider benchmark's creep law


@pytest.fixture(scope="module")
def cooperrider():
    return load_params("cooperrider_bogie"), load_vehicle("bogie")


@pytest.mark.parametrize("speed", [50.0, 60.0])
@pytest.mark.slow
def test_small_run_follows_the_linear_hunting_eigenvalue(cooperrider, speed):
    """From v0 = 0.1 mm (creepages ~1e-4, the creep law linear) the front wheelset's lateral
    motion is the least-damped hunting mode of the any-model linearisation of the same model:
    a damped-sine fit over 1..3 s has its frequency within 1 % and its growth rate within 10 %
    (the other modes' remainder), decaying at 50 m/s and growing at 60 m/s (V_c = 54.7 m/s)."""
    params, bogie = cooperrider
    linear = hunting_eigen(linear_factory(params, bogie, "paper", LAW)(speed))
    sim = Simulation(
        params, speed, creep_model=LAW, kinematics="paper", dt=LINEAR_TIMESTEP, vehicle=bogie
    )
    result = sim.run(3.0, initial_lateral=1e-4, sample_rate=200.0)
    late = result.time >= 1.0
    fit = fit_damped_sine(result.time[late], result.lateral[late])
    assert fit.frequency == pytest.approx(linear.frequency, rel=1e-2)
    assert fit.growth_rate == pytest.approx(linear.growth_rate, rel=0.1)
    assert np.sign(fit.growth_rate) == (1.0 if speed > 54.7 else -1.0)


def test_specs_disturb_the_front_wheelset_by_the_wheelset_rules(cooperrider):
    params, bogie = cooperrider
    specs = sweep_specs(params, [40.0, 50.0], vehicle=bogie)
    assert [(s.speed, s.branch) for s in specs] == [
        (40.0, Branch.SMALL),
        (40.0, Branch.LARGE),
        (50.0, Branch.SMALL),
        (50.0, Branch.LARGE),
    ]
    assert specs[0].initial_lateral == 5.0e-4
    assert specs[1].initial_lateral == pytest.approx(1.5 * params.flange.clearance)
    assert all(s.vehicle == bogie for s in specs)


def _specs(params, bogie, speeds, **options):
    options = {"duration": 6.0, "dt": LINEAR_TIMESTEP, "measure": "relative", **options}
    return sweep_specs(params, speeds, LAW, options.pop("kinematics", "paper"), vehicle=bogie,
                       **options)  # fmt: skip


@pytest.mark.slow
def test_sweep_brackets_the_linear_critical_speed_and_the_hopf_is_supercritical(cooperrider):
    """Sweep at 50, 60, 65 m/s (the front wheelset's lateral relative to the frame classified,
    as the report's section): both branches decay at 50 m/s (also from 1.5 x the flange
    clearance: no coexisting flange limit cycle, so no hard loss of stability for this set),
    both reach the same limit cycle above V_c, inside the flange clearance; the nonlinear
    bracket (50, 60] holds the linear V_c, and A^2 grows like V - V_c (the normal form of a
    supercritical Hopf point): A(65)^2 / A(60)^2 = (65 - V_c) / (60 - V_c) within 10 %."""
    params, bogie = cooperrider
    speeds = [50.0, 60.0, 65.0]
    [(points, nonlinear)], _ = sweep_cases([_specs(params, bogie, speeds)], jobs=1)
    vc = critical_speed(linear_factory(params, bogie, "paper", LAW), speeds).speed
    assert vc == pytest.approx(54.72, abs=0.05)  # test_bogie.py's xfail documents the gap
    assert nonlinear.bracket == (50.0, 60.0)
    assert nonlinear.bracket[0] < vc <= nonlinear.bracket[1]
    low, p60, p65 = points
    assert low.small.kind is OscillationKind.DECAYED and not low.large.hunting
    assert subcritical_speeds(points, vc) == ()
    for p in (p60, p65):
        assert p.small.kind is OscillationKind.LIMIT_CYCLE
        assert p.large.kind is OscillationKind.LIMIT_CYCLE
        assert p.large.amplitude == pytest.approx(p.small.amplitude, rel=2e-2)
        assert p.small.amplitude < params.flange.clearance
    ratio = (p65.small.amplitude / p60.small.amplitude) ** 2
    assert ratio == pytest.approx((65.0 - vc) / (60.0 - vc), rel=0.1)


@pytest.mark.slow
def test_bifurcation_command_vehicle_bogie_json(capsys, cooperrider, tmp_path):
    """The JSON's points are the library's runs (deterministic: equal numbers); ``--out``
    writes the diagram."""
    from wheelset_mj.cli import main

    params, bogie = cooperrider
    argv = ["bifurcation", "--vehicle", "bogie", "--speeds", "50:60:10", "--jobs", "1"]
    argv += ["--creep-model", LAW]
    assert main([*argv, "--json", "--out", str(tmp_path)]) == 0
    payload = json.loads(capsys.readouterr().out)
    plot = tmp_path / "bifurcation_bogie_track_exact_vermeulen-johnson_sweep.png"
    assert payload["plot"] == str(plot)
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert payload["vehicle"] == "bogie" and payload["creep_model"] == "vermeulen-johnson"
    assert payload["kinematics"] == "exact" and payload["linear_method"] == "any-model"
    top = payload["points"][-1]
    run = sweep_run(60.0, 5.0e-4, duration=8.0, creep_model=LAW, kinematics="exact")
    spec = RunSpec(params, run, Branch.SMALL, vehicle=bogie)
    direct = run_one(spec)  # --duration defaults to 8 s
    assert top["small"]["amplitude"] == direct.amplitude
    assert top["small"]["frequency"] == direct.frequency
    assert payload["linear_critical_speed"] == pytest.approx(54.60, abs=0.05)
    assert payload["hard_loss_of_stability"] is False


@pytest.mark.slow
def test_ramp_critical_speed_agrees_with_the_sweep(capsys, cooperrider, tmp_path, monkeypatch):
    """``bifurcation --vehicle bogie``: the sweep (``--threads 2``, the Batch stepper) brackets
    the nonlinear critical speed in (55, 56] m/s; the ramp (``--method ramp``, 60 -> 40 m/s)
    loses the limit cycle below it, later the faster it ramps (the slow passage through the
    Hopf point delays the decay; measured 43.25 m/s at 5 km/h per s, 46.61 at 2.5). The
    delay scales as the square root of the rate (the decay exponent integrates a growth rate
    linear in V - V_c over a time (V_c - V) / rate: ln(threshold) ~ (V_c - V)^2 / rate), so
    the two ramps extrapolate to rate 0 as V* = (sqrt 2 V_2.5 - V_5) / (sqrt 2 - 1), within
    2 % of the sweep's bracket (measured 54.73 m/s, -0.5 % of its lower end)."""
    from wheelset_mj.analysis.hunting.ramp import ramp
    from wheelset_mj.cli import main

    monkeypatch.chdir(tmp_path)  # the sweep's results file
    params, bogie = cooperrider
    base = ["bifurcation", "--vehicle", "bogie", "--creep-model", LAW, "--json"]
    assert main([*base, "--speeds", "55:56:1", "--threads", "2"]) == 0
    sweep = json.loads(capsys.readouterr().out)
    low, high = sweep["nonlinear_critical_bracket"]
    assert (low, high) == (55.0, 56.0)
    assert main([*base, "--speeds", "40:60:5", "--method", "ramp"]) == 0
    fast = json.loads(capsys.readouterr().out)
    assert fast["method"] == "ramp" and fast["vehicle"] == "bogie"
    v_fast = fast["nonlinear_critical_speed"]
    v_slow = ramp(params, 60.0, 40.0, LAW, "exact", rate=2.5 / 3.6, vehicle=bogie).critical.speed
    assert v_slow is not None
    assert v_fast < v_slow < low
    extrapolated = (np.sqrt(2.0) * v_slow - v_fast) / (np.sqrt(2.0) - 1.0)
    assert extrapolated == pytest.approx(low, rel=0.02)


@pytest.mark.slow
def test_sweep_cases_run_several_cases_in_one_map(cooperrider):
    """Two cases at the same speed in one map (2 processes): each sweep holds exactly its own
    case's runs, equal to ``run_one`` of the same specs in this process (deterministic), and
    45 m/s lies between the rig's linear V_c (39.2 m/s, paper kinematics, r_r = 0.6 m) and the
    track's (54.7 m/s): the small disturbance decays on track and grows on the rig."""
    params, bogie = cooperrider
    options = {"duration": 3.0, "max_duration": 3.0}
    cases = [
        _specs(params, bogie, [45.0], **options),
        _specs(params.with_support("rollers"), bogie, [45.0], **options),
    ]
    (track, _), (rollers, _) = sweep_cases(cases, jobs=2)[0]
    for points, specs in zip((track, rollers), cases, strict=True):
        direct = [run_one(s) for s in specs]
        (point,) = points
        assert (point.small, point.large) == tuple(direct)
    assert not track[0].small.hunting
    assert rollers[0].small.hunting
    assert rollers[0].small.kind is OscillationKind.GROWING
