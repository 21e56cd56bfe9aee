"""``Simulation.restart_at``: the same compiled model at another speed runs as a new
``Simulation`` at that speed, bit for bit; speed-bound set-ups and bad speeds are refused in
one line."""

import numpy as np
import pytest

from wheelset_mj.config.params import load_params
from wheelset_mj.errors import ScenarioError
from wheelset_mj.sim.simulation import Simulation


def test_a_run_after_restart_at_equals_a_fresh_run() -> None:
    """From 60 m/s moved to 2 m/s (a smaller default time step there), a disturbed run's
    samples, steps and time step equal those of a Simulation built at 2 m/s."""
    params = load_params()
    moved = Simulation(params, 60.0)
    moved.run(0.05, initial_lateral=1e-3, sample_rate=200.0)
    moved.restart_at(2.0)
    fresh = Simulation(params, 2.0)
    assert moved.dt == fresh.dt and moved.model.opt.timestep == fresh.dt
    a = moved.run(0.05, initial_lateral=1e-3, sample_rate=200.0)
    b = fresh.run(0.05, initial_lateral=1e-3, sample_rate=200.0)
    assert a.steps == b.steps and a.speed == b.speed == 2.0
    assert np.array_equal(a.lateral, b.lateral)
    assert np.array_equal(a.wheels["normal_force"], b.wheels["normal_force"])


def test_speed_bound_setups_and_bad_speeds_are_refused() -> None:
    params = load_params()
    with pytest.raises(ScenarioError, match="vehicle_mass is built for its speed"):
        Simulation(params, 30.0, flange=False, axle_motor=True, vehicle_mass=15000.0).restart_at(
            20.0
        )
    sim = Simulation(params, 30.0)
    for bad in (0.0, -1.0, float("nan"), 400.0):
        with pytest.raises(ScenarioError, match="restart_at: speed must be in"):
            sim.restart_at(bad)
