"""One run configuration: scenarios and sweep runs HOLD a ``RunConfig`` that reaches
Simulation unchanged, and a sweep run's results-file key did not change when it did."""

import dataclasses
from pathlib import Path

import numpy as np

from wheelset_mj.analysis.hunting.runs import Branch, RunSpec, spec_key, sweep_run
from wheelset_mj.config.params import load_params, reference_params
from wheelset_mj.config.run import RunConfig
from wheelset_mj.config.scenario import Scenario, load_scenario
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.vehicles.data import load_vehicle


def test_scenario_and_sweep_run_hold_the_record_and_give_the_trajectory() -> None:
    params = reference_params()
    config = RunConfig(speed=40.0, duration=0.2, initial_lateral=1e-3, sample_rate=200.0)
    scenario = Scenario(run=config)
    spec = RunSpec(params, sweep_run(40.0, 1e-3, duration=0.2, sample_rate=200.0), Branch.SMALL)
    assert scenario.run is config
    assert dataclasses.replace(config, creep_model="fastsim") == spec.run
    assert (spec.speed, spec.initial_lateral, spec.duration) == (40.0, 1e-3, 0.2)
    a = Simulation.from_config(params, scenario.run).run_config(scenario.run)
    b = Simulation(params, 40.0).run(0.2, initial_lateral=1e-3, sample_rate=200.0)
    np.testing.assert_array_equal(a.lateral, b.lateral)
    assert a.time.size == 41 and a.speed == 40.0


def test_a_scenario_file_and_its_flags_change_one_run_configuration(tmp_path: Path) -> None:
    """The file's run keys and the command line's flags (``with_updates``) land in the one
    ``RunConfig``; the other keys stay the scenario's own."""
    path = tmp_path / "run.toml"
    path.write_text('vehicle = "car"\nspeed = 45.0\nduration = 0.5\nflange = false\n')
    scenario = load_scenario(path)
    assert scenario.vehicle == "car"
    assert scenario.run == RunConfig(speed=45.0, duration=0.5, flange=False)
    updated = scenario.with_updates(speed=50.0, kinematics="paper", support="rollers")
    assert updated.run == RunConfig(speed=50.0, duration=0.5, flange=False, kinematics="paper")
    assert updated.support == "rollers" and updated.vehicle == "car"


def test_sweep_keys_are_those_of_results_files_written_before() -> None:
    """``spec_key`` of three runs equals the key that the previous layout of ``RunSpec`` (its
    own speed, duration, law... fields) gave them, computed with that code: results files
    written then still resume."""
    p = load_params(None)
    small = RunSpec(p, sweep_run(60.0, 5e-4), Branch.SMALL)
    varied = RunSpec(
        p,
        sweep_run(
            75.0, 9e-3, duration=1.0, creep_model="saturated", kinematics="paper", dt=2.5e-4,
            fastsim_grid=(10, 12), flange=False, sample_rate=400.0,
        ),
        Branch.LARGE,
        max_duration=2.0,
    )  # fmt: skip
    bogie = RunSpec(
        load_params("cooperrider_bogie"), sweep_run(50.0, 5e-4), Branch.SMALL,
        vehicle=load_vehicle("bogie"), measure="relative",
    )  # fmt: skip
    assert spec_key(small) == "e23dce30bce5bbae03e9a7702f5ea2b1"
    assert spec_key(varied) == "8782e41fea6dc400b16966e623e2662d"
    # the Cooperrider set and bogie are the benchmark's now (docs/ERRATA.md): runs of the former
    # values must not resume as if they were these
    assert spec_key(bogie) != "8946fb34e3225631ef99ff90e4abcc89"
    yawed = dataclasses.replace(small, run=dataclasses.replace(small.run, initial_yaw=1e-3))
    assert spec_key(yawed) != spec_key(small)
