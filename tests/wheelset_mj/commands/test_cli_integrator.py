"""MuJoCo's integrator chosen by name: the scenario key and ``--integrator`` of ``simulate``
and ``bifurcation`` reach the run configuration the simulation is built from."""

from __future__ import annotations

import pytest

from tests.conftest import run_cli_in_process
from wheelset_mj.analysis.hunting.runs import spec_key
from wheelset_mj.analysis.hunting.sweep import sweep_specs
from wheelset_mj.config.params import load_params
from wheelset_mj.config.scenario import VALID_INTEGRATORS, scenario_from_dict
from wheelset_mj.errors import ScenarioError
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.sim.timestep import Integrator


def test_the_scenario_names_are_the_integrators():
    assert tuple(i.value for i in Integrator) == VALID_INTEGRATORS


def test_a_scenario_integrator_builds_that_integrator():
    scenario = scenario_from_dict({"speed": 40.0, "integrator": "rk4"})
    assert scenario.run.integrator == "rk4"
    sim = Simulation.from_config(load_params(None), scenario.run)
    assert sim.model.opt.integrator == Integrator.RK4.mujoco
    with pytest.raises(ScenarioError, match="integrator") as err:
        scenario_from_dict({"integrator": "rk5"})
    assert "\n" not in str(err.value) and "rk4" in str(err.value)


def test_sweep_runs_carry_the_integrator_into_their_keys():
    params = load_params(None)
    default = sweep_specs(params, [60.0])
    rk4 = sweep_specs(params, [60.0], integrator="rk4")
    assert all(s.run.integrator == "rk4" for s in rk4)
    assert all(s.run.integrator == "implicitfast" for s in default)
    assert {spec_key(s) for s in rk4}.isdisjoint(spec_key(s) for s in default)


def test_simulate_integrator_flag_and_a_bad_name():
    ok = run_cli_in_process(
        ["simulate", "--integrator", "rk4", "--speed", "30", "--duration", "0.02", "--json"]
    )
    assert ok.code == 0, ok.err
    bad = run_cli_in_process(["simulate", "--integrator", "rk5", "--duration", "0.02"])
    assert bad.code == 2 and "--integrator" in bad.err


def test_bifurcation_integrator_reaches_the_sweep(monkeypatch):
    """``bifurcation --integrator rk4``: the sweep is asked for RK4 runs (the sweep itself
    stubbed: what it receives is the point)."""
    from wheelset_mj.analysis.hunting import analysis

    seen: dict[str, object] = {}

    def fake_sweep(*args, **options):
        seen.update(options)
        raise ScenarioError("stop here")

    monkeypatch.setattr(analysis, "sweep", fake_sweep)
    out = run_cli_in_process(
        ["bifurcation", "--speeds", "60:70:10", "--integrator", "rk4", "--jobs", "1"]
    )
    assert out.code == 2 and "stop here" in out.err
    assert seen.get("integrator") == "rk4"
