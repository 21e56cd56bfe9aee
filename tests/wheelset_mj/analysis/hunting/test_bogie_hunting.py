"""Nonlinear runs of the Cooperrider bogie through the general path (``RunSpec.vehicle``,
``Simulation(vehicle="bogie")``) and ``bifurcation --vehicle bogie``: small runs follow the
linear eigenvalue of the same MuJoCo model; the benchmark's demonstration (the straight run
survives a perturbation at 220 km/h, hunting takes over at 260 km/h); the hard loss of
stability below the Hopf speed (a small disturbance decays while the flange limit cycle, once
reached, persists); bad input is a one-line error."""

import json
from pathlib import Path

import numpy as np
import pytest

from wheelset_mj.analysis.hunting.runs import Branch, RunSpec, run_one, sweep_run
from wheelset_mj.analysis.hunting.sweep import sweep_cases, sweep_specs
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


@pytest.mark.parametrize("speed", [62.0, 75.0])
@pytest.mark.slow
def test_small_run_follows_the_linear_hunting_eigenvalue(cooperrider, speed):
    """From v0 = 0.1 mm (creepages ~1e-4, the creep law linear) the front wheelset's lateral
    motion is the least-damped hunting mode of the any-model linearisation of the same model:
    a damped-sine fit over 1..3 s has its frequency within 1 % and its growth rate within 10 %
    (the other modes' remainder and the integrator's damping, ~0.06 1/s at 4 Hz and this dt),
    decaying at 62 m/s and growing at 75 m/s (V_c = 68.5 m/s)."""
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
    assert np.sign(fit.growth_rate) == (1.0 if speed > 68.5 else -1.0)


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
def test_straight_run_survives_220_kmh_and_hunts_at_260_kmh(cooperrider):
    """The benchmark's demonstration (knife-edge kinematics): at 220 km/h both disturbances
    (0.5 mm and 1.5 x the flange clearance) return to the centre; at 260 km/h both settle on
    one flange limit cycle (amplitude beyond the 9.1 mm dead band, into the flange)."""
    params, bogie = cooperrider
    speeds = [220.0 / 3.6, 260.0 / 3.6]
    specs = _specs(params, bogie, speeds, kinematics="knife-edge", measure="absolute")
    [(points, nonlinear)], _ = sweep_cases([specs], jobs=1)
    low, high = points
    assert not low.small.hunting and not low.large.hunting
    for outcome in (high.small, high.large):
        assert outcome.kind is OscillationKind.LIMIT_CYCLE
        assert outcome.amplitude > params.flange.clearance
    assert high.large.amplitude == pytest.approx(high.small.amplitude, rel=2e-2)
    assert nonlinear.bracket == pytest.approx(tuple(speeds))


@pytest.mark.slow
def test_hard_loss_of_stability_below_the_hopf_speed(cooperrider):
    """At 67.5 m/s, below the linear Hopf speed 68.66 m/s (knife-edge): a small disturbance
    decays, while the flange limit cycle reached at 72 m/s and slowed to 67.5 m/s persists
    (``hunting.fold``); at 65.5 m/s, below the fold, that cycle collapses too."""
    from wheelset_mj.analysis.hunting.fold import branch_run

    params, bogie = cooperrider
    vc = critical_speed(linear_factory(params, bogie, "knife-edge", LAW), [60.0, 70.0]).speed
    assert vc == pytest.approx(68.66, rel=3e-3)
    [(points, _)], _ = sweep_cases(
        [_specs(params, bogie, [67.5], kinematics="knife-edge", measure="absolute")], jobs=1
    )
    assert not points[0].small.hunting
    held = branch_run(params, bogie, 67.5, "knife-edge", LAW, start_speed=72.0)
    assert held.on_branch and held.amplitude > params.flange.clearance
    lost = branch_run(params, bogie, 65.5, "knife-edge", LAW, start_speed=72.0)
    assert not lost.on_branch


@pytest.mark.slow
def test_bifurcation_command_vehicle_bogie_json(capsys, cooperrider, tmp_path):
    """The JSON's points are the library's runs (deterministic: equal numbers); ``--out``
    writes the diagram."""
    from wheelset_mj.cli import main

    params, bogie = cooperrider
    argv = ["bifurcation", "--vehicle", "bogie", "--speeds", "60:70:10", "--jobs", "1"]
    argv += ["--creep-model", LAW]
    assert main([*argv, "--json", "--out", str(tmp_path)]) == 0
    payload = json.loads(capsys.readouterr().out)
    plot = tmp_path / "bifurcation_bogie_track_exact_vermeulen-johnson_sweep.png"
    assert payload["plot"] == str(plot)
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert payload["vehicle"] == "bogie" and payload["creep_model"] == "vermeulen-johnson"
    assert payload["kinematics"] == "exact" and payload["linear_method"] == "any-model"
    top = payload["points"][-1]
    run = sweep_run(70.0, 5.0e-4, duration=8.0, creep_model=LAW, kinematics="exact")
    spec = RunSpec(params, run, Branch.SMALL, vehicle=bogie)
    direct = run_one(spec)  # --duration defaults to 8 s
    assert top["small"]["amplitude"] == direct.amplitude
    assert top["small"]["frequency"] == direct.frequency
    assert payload["linear_critical_speed"] == pytest.approx(68.35, abs=0.05)
    assert payload["hard_loss_of_stability"] is False


@pytest.mark.slow
def test_ramp_critical_speed_agrees_with_the_sweep(capsys, tmp_path, monkeypatch):
    """``bifurcation --vehicle FILE --params FILE`` on the Cooperrider bogie as it was before
    the benchmark's set (``tests/data/*_before_benchmark.toml``: a supercritical Hopf point,
    where the ramp has a limit cycle to lose; the benchmark's bogie loses stability hard, its
    flange cycle reaching below the Hopf speed): the sweep (``--threads 2``, the Batch
    stepper) brackets the nonlinear critical speed in (55, 56] m/s; the ramp (``--method
    ramp``, 60 -> 40 m/s) loses the limit cycle below it, later the faster it ramps (the slow
    passage through the Hopf point delays the decay; measured 43.25 m/s at 5 km/h per s,
    46.61 at 2.5). The delay scales as the square root of the rate (the decay exponent
    integrates a growth rate linear in V - V_c over a time (V_c - V) / rate: ln(threshold) ~
    (V_c - V)^2 / rate), so the two ramps extrapolate to rate 0 as V* = (sqrt 2 V_2.5 - V_5)
    / (sqrt 2 - 1), within 2 % of the sweep's bracket (measured 54.73 m/s, -0.5 % of its lower
    end)."""
    from wheelset_mj.analysis.hunting.ramp import ramp
    from wheelset_mj.cli import main
    from wheelset_mj.vehicles.data import load_vehicle as load_vehicle_file

    data = Path(__file__).resolve().parents[3] / "data"
    before_params = data / "cooperrider_bogie_before_benchmark.toml"
    before_bogie = data / "bogie_before_benchmark.toml"
    monkeypatch.chdir(tmp_path)  # the sweep's results file
    params, bogie = load_params(before_params), load_vehicle_file(before_bogie)
    base = [
        "bifurcation", "--vehicle", str(before_bogie), "--params", str(before_params),
        "--creep-model", LAW, "--json",
    ]  # fmt: skip
    assert main([*base, "--speeds", "55:56:1", "--threads", "2"]) == 0
    sweep = json.loads(capsys.readouterr().out)
    low, high = sweep["nonlinear_critical_bracket"]
    assert (low, high) == (55.0, 56.0)
    assert main([*base, "--speeds", "40:60:5", "--method", "ramp"]) == 0
    fast = json.loads(capsys.readouterr().out)
    assert fast["method"] == "ramp" and fast["vehicle"] == "bogie"  # the file's vehicle name
    v_fast = fast["nonlinear_critical_speed"]
    slow = ramp(params, 60.0, 40.0, LAW, "exact", rate=2.5 / 3.6, vehicle=bogie)
    v_slow = slow.critical.speed
    assert v_slow is not None, (slow.critical, slow.status)
    assert v_fast < v_slow < low
    extrapolated = (np.sqrt(2.0) * v_slow - v_fast) / (np.sqrt(2.0) - 1.0)
    assert extrapolated == pytest.approx(low, rel=0.02)


@pytest.mark.slow
def test_sweep_cases_run_several_cases_in_one_map(cooperrider):
    """Two cases at the same speed in one map (2 processes): each sweep holds exactly its own
    case's runs, equal to ``run_one`` of the same specs in this process (deterministic), and
    58 m/s lies between the rig's linear V_c (49.6 m/s, paper kinematics, r_r = 0.6 m) and the
    track's (68.5 m/s): the small disturbance decays on track and grows on the rig."""
    params, bogie = cooperrider
    options = {"duration": 3.0, "max_duration": 3.0}
    cases = [
        _specs(params, bogie, [58.0], **options),
        _specs(params.with_support("rollers"), bogie, [58.0], **options),
    ]
    (track, _), (rollers, _) = sweep_cases(cases, jobs=2)[0]
    for points, specs in zip((track, rollers), cases, strict=True):
        direct = [run_one(s) for s in specs]
        (point,) = points
        assert (point.small, point.large) == tuple(direct)
    assert not track[0].small.hunting
    assert rollers[0].small.hunting
    assert rollers[0].small.kind is OscillationKind.GROWING
