"""Railway indices of runs with real profiles: the wheel record's force is the sum over the
wheel's contacts (the flange contact among them), so Q, Y and sum Y come straight from it."""

import json

import numpy as np
import pytest

from contact_plugin.component.forces import WheelOut
from wheelset_mj.analysis.indices import summary_indices
from wheelset_mj.config.params import load_params
from wheelset_mj.sim.simulation import Simulation


@pytest.fixture(scope="module")
def s1002():
    return load_params("s1002_uic60")


@pytest.mark.parametrize("support", ["track", "rollers"])
def test_statics_q_is_half_the_axle_load_and_sum_y_zero(s1002, support):
    params = s1002.with_support(support)
    sim = Simulation(params, 5.0)
    result = sim.run(duration=0.3)
    n = result.time.size
    record = np.asarray(sim.samples.wheels[:n])
    q = record[n // 2 :, :, WheelOut.FX + 2]
    assert np.max(np.abs(q / (params.axle_load / 2) - 1.0)) < 0.005
    out = summary_indices(result, params, record=record, flange=False)
    assert out["sum_y_instantaneous_max"] < 1e-6 * params.axle_load


def test_flanging_sum_y_equals_the_wheel_records_by_hand(s1002):
    params = s1002.with_support("track")
    sim = Simulation(params, 40.0)
    result = sim.run(duration=0.5, initial_lateral=0.006)
    n = result.time.size
    record = np.asarray(sim.samples.wheels[:n])
    out = summary_indices(result, params, record=record, flange=False)
    fy = record[:, :, WheelOut.FX + 1]
    q = record[:, :, WheelOut.FX + 2]
    assert out["sum_y_instantaneous_max"] == pytest.approx(np.max(np.abs(fy.sum(axis=1))), rel=1e-9)
    loaded = q > 0.0  # Y/Q of a lifted wheel is not defined
    y_over_q = np.where(loaded, np.abs(fy) / np.where(loaded, q, 1.0), 0.0)
    assert out["y_over_q_instantaneous_max"] == pytest.approx(
        list(np.max(y_over_q, axis=0)), rel=1e-9
    )
    assert max(out["y_over_q_instantaneous_max"]) > 0.1  # the flange is reached
    assert out["nadal_flange_angle_deg"] == pytest.approx(70.0, abs=0.01)  # S1002: 70 deg


def test_simulate_json_carries_the_indices_for_profile_sets(run_cli):
    run = run_cli(
        ["simulate", "--params", "s1002_uic60", "--speed", "30", "--duration", "0.2", "--json"]
    )
    assert run.code == 0, run.err
    payload = json.loads(run.out)
    assert len(payload["y_over_q_max"]) == 2 and payload["en14363_limit"] > 0
    assert "dominant contact" in payload["t_gamma_method"]
