"""Y/Q and sum Y as the standard judges them: 2 m sliding means (EN 14363 7.5), checked on
synthetic signals against a hand computation (math.fsum over each window); the reasons the
summary gives when a run is too short or the wheel has no flange angle."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wheelset_mj import load_params
from wheelset_mj.analysis.indices import (
    SLIDING_MEAN_LENGTH,
    WheelIndices,
    indices_summary,
    nadal_limit,
    sliding_mean,
)


def _signal(n: int, dt: float) -> np.ndarray:
    t = np.arange(n) * dt
    x = 0.3 + 0.2 * np.sin(2 * np.pi * 3.0 * t) + 0.05 * np.sin(2 * np.pi * 17.0 * t)
    x[n // 3] += 2.0  # a one-sample spike: the instantaneous maximum, diluted in the mean
    return x


@pytest.mark.parametrize("speed, dt", [(25.0, 1e-3), (30.0, 1e-3), (83.0, 4e-4)])
def test_sliding_mean_equals_the_hand_computation(speed: float, dt: float) -> None:
    """ds = V dt; a window [s_i, s_i + 2 m) holds ceil(2 m / ds) samples (80 at 25 m/s, 67 at
    30 m/s where 2 / 0.03 is not whole, 61 at 83 m/s and 2.5 kHz); one mean per start i
    with a whole window in the run (n - m + 1 of them)."""
    n = 1500
    x = _signal(n, dt)
    distance = speed * dt * np.arange(n)
    m = math.ceil(SLIDING_MEAN_LENGTH / (speed * dt) - 1e-9)
    hand = [math.fsum(x[i : i + m]) / m for i in range(n - m + 1)]
    got = sliding_mean(x, distance, SLIDING_MEAN_LENGTH)
    assert got.size == len(hand)
    np.testing.assert_allclose(got, hand, rtol=0.0, atol=1e-9)


def _indices(n: int, dt: float, speed: float) -> WheelIndices:
    x = _signal(n, dt)
    sum_y = 1.0e4 * x
    y_over_q = np.column_stack([x, -0.5 * x])
    zeros = np.zeros((n, 2))
    return WheelIndices(
        time=dt * np.arange(n), lateral_force=zeros, flange_force=np.zeros(n),
        guiding_force=zeros, vertical_force=zeros, sum_y=sum_y, y_over_q=y_over_q,
        t_gamma=zeros, speed=speed, lateral=1e-3 * np.sin(2 * np.pi * 3.0 * dt * np.arange(n)),
    )  # fmt: skip


def test_summary_gives_the_2m_means_and_the_instantaneous_maxima_by_name() -> None:
    speed, dt, n = 25.0, 1e-3, 1500  # 37.5 m: 2 m windows, but no 100 m EN 14363 window
    idx = _indices(n, dt, speed)
    out = indices_summary(idx, load_params())
    m = 80
    hand_q = max(abs(math.fsum(idx.y_over_q[i : i + m, 0]) / m) for i in range(n - m + 1))
    hand_sum = max(abs(math.fsum(idx.sum_y[i : i + m]) / m) for i in range(n - m + 1))
    assert out["sliding_mean_length"] == 2.0
    assert out["y_over_q_max"][0] == pytest.approx(hand_q, abs=1e-9)
    assert out["y_over_q_max"][1] == pytest.approx(0.5 * hand_q, abs=1e-9)
    assert out["sum_y_max"] == pytest.approx(hand_sum, rel=1e-12)
    assert out["y_over_q_instantaneous_max"][0] == pytest.approx(np.max(np.abs(idx.y_over_q[:, 0])))
    assert out["y_over_q_instantaneous_max"][0] > out["y_over_q_max"][0] + 1.0  # the spike
    assert out["en14363_pass"] is None
    assert "covers 37.5 m" in out["en14363_reason"] and "at least 4 s" in out["en14363_reason"]
    assert out["nadal_limit"] is None and "no flange angle" in out["nadal_reason"]


def test_a_run_shorter_than_2m_says_so() -> None:
    out = indices_summary(_indices(40, 1e-3, 25.0), load_params())  # 1 m of running
    assert out["y_over_q_max"] == [None, None] and out["sum_y_max"] is None
    assert "less than the 2 m" in out["sliding_mean_reason"]


def test_nadal_is_given_for_a_flange_angle_passed_or_of_the_wheel_profile() -> None:
    params = load_params()
    out = indices_summary(_indices(200, 1e-3, 25.0), params, flange_angle=math.radians(70.0))
    mu = params.material.friction_coefficient
    assert out["nadal_limit"] == pytest.approx(nadal_limit(math.radians(70.0), mu))
    assert out["nadal_reason"] is None
    profiles = indices_summary(_indices(200, 1e-3, 25.0), load_params("s1002_uic60"))
    assert profiles["nadal_flange_angle_deg"] == pytest.approx(70.0, abs=0.01)
