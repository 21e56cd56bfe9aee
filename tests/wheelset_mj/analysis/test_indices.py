"""Railway indices (``wheelset_mj.analysis.indices``) against closed forms and hand computations.

- Nadal: hand values of (tan b - mu)/(1 + mu tan b) = tan(b - atan mu) at 3 flange angles x 2
  friction coefficients (computed by hand to 6 digits), and the textbook 1.20 at 70 deg, 0.36.
- Prud'homme and EN 14363 limits: 10 kN + P/3 and half of it.
- EN 14363 sliding rms: a synthetic sum Y of known rms and frequency plus out-of-band parts.
- Statics: Q = (m g + extra)/2, sum Y = 0, and Y per wheel equal to the lateral component of
  the normal force (sin gamma0) plus the spin creep force, on both supports.
- Flanging: Y/Q and sum Y equal the hand computation from the per-wheel records (1e-9).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from contact_plugin.component.forces import WheelOut
from wheelset_mj.analysis.indices import (
    EN14363_STEP,
    EN14363_WINDOW,
    en14363_criterion,
    en14363_limit,
    indices_from_record,
    nadal_limit,
    prudhomme_limit,
    sliding_rms,
    summary_indices,
)
from wheelset_mj.config.params import reference_params
from wheelset_mj.errors import ParameterError

NADAL_HAND = [  # (flange angle [deg], mu, (Y/Q)_lim by hand)
    (60.0, 0.3, 0.942377),
    (60.0, 0.5, 0.660254),
    (70.0, 0.3, 1.341640),
    (70.0, 0.5, 0.946809),
    (75.0, 0.3, 1.619186),
    (75.0, 0.5, 1.127712),
]


@pytest.mark.parametrize(("angle", "mu", "expected"), NADAL_HAND)
def test_nadal_against_hand_values(angle: float, mu: float, expected: float) -> None:
    assert nadal_limit(math.radians(angle), mu) == pytest.approx(expected, abs=1e-6)


def test_nadal_textbook_value_and_bad_input() -> None:
    """70 deg and mu = 0.36 give the familiar Y/Q limit 1.2; mu = 0 gives tan(beta)."""
    assert nadal_limit(math.radians(70.0), 0.36) == pytest.approx(1.2, abs=5e-4)
    assert nadal_limit(math.radians(70.0), 0.0) == pytest.approx(math.tan(math.radians(70.0)))
    with pytest.raises(ParameterError, match="flange_angle"):
        nadal_limit(2.0, 0.3)
    with pytest.raises(ParameterError, match="friction_coefficient"):
        nadal_limit(1.0, -0.1)


def test_prudhomme_and_en14363_limits() -> None:
    """P = 100 kN: 10 + 100/3 = 43.33 kN; the EN 14363 rms limit is half, 21.67 kN."""
    assert prudhomme_limit(100e3) == pytest.approx(10e3 + 100e3 / 3.0, rel=1e-15)
    assert en14363_limit(100e3) == pytest.approx(0.5 * (10e3 + 100e3 / 3.0), rel=1e-15)


def test_sliding_rms_windows_of_known_content() -> None:
    """A square wave of +-2 over whole periods has rms 2 in every window; windows start every
    10 m and fit within the run (340 m run: starts 0..240 m)."""
    s = np.arange(0.0, 340.0, 0.05)
    x = np.where(np.floor(s / 5.0) % 2 == 0, 2.0, -2.0)
    starts, rms = sliding_rms(x, s, 100.0, 10.0)
    np.testing.assert_allclose(starts, np.arange(0.0, 240.0 + 1e-9, 10.0))
    np.testing.assert_allclose(rms, 2.0, rtol=1e-12)


@pytest.mark.slow
def test_en14363_sliding_rms_of_a_synthetic_signal() -> None:
    """sum Y = A sin(2 pi 5 t) + 4 kN + 1.5 kN sin(2 pi 25 t) at V = 50 m/s for 8 s (400 m):
    the band 3-7 Hz keeps only the 5 Hz part, so every 100 m (2 s, 10 periods) window has
    rms A / sqrt(2). Butterworth gain at 5 Hz (band 3-7, order 4, both directions):
    1 - 2.6e-6; the 25 Hz part is attenuated by > 80 dB; tolerance 1e-3 for the edges."""
    v, f, amplitude = 50.0, 5.0, 6e3
    t = np.arange(0.0, 8.0 + 1e-9, 1e-3)
    sum_y = amplitude * np.sin(2 * np.pi * f * t) + 4e3 + 1.5e3 * np.sin(2 * np.pi * 25.0 * t)
    crit = en14363_criterion(t, sum_y, v, axle_load=100e3)
    assert crit.frequency == pytest.approx(f, rel=0.02)  # spectral peak of sum Y
    assert crit.band[0] == pytest.approx(crit.frequency - 2.0)
    assert crit.window_start.size == int((v * 8.0 - EN14363_WINDOW) / EN14363_STEP) + 1
    # Windows clear of the filter's start and end transients (about 1 s each side).
    inner = (crit.window_start >= 50.0) & (crit.window_start + EN14363_WINDOW <= 350.0)
    np.testing.assert_allclose(crit.sliding_rms[inner], amplitude / math.sqrt(2), rtol=1e-3)
    limit = 0.5 * (10e3 + 100e3 / 3.0)
    assert crit.limit == pytest.approx(limit)
    assert crit.passed is True and crit.margin == pytest.approx(limit - crit.rms_max)
    louder = en14363_criterion(t, 6.0 * sum_y, v, axle_load=100e3, frequency=f)
    assert louder.passed is False and louder.margin is not None and louder.margin < 0.0


def _run(support: str, duration: float, initial_lateral: float = 0.0, speed: float = 30.0):
    from wheelset_mj.sim.simulation import Simulation

    params = reference_params().with_support(support)
    sim = Simulation(params, speed=speed)
    result = sim.run(duration, initial_lateral=initial_lateral)
    n = result.time.size
    return params, result, sim.samples.wheels[:n].copy()


@pytest.mark.parametrize("support", ["track", "rollers"])
def test_statics_q_is_half_the_axle_load_and_sum_y_vanishes(support: str) -> None:
    """Centred rolling at 30 m/s for 0.3 s: Q per wheel = (m g + extra)/2 within 0.5 %; sum Y
    = 0 (the two wheels mirror each other); each wheel's Y is the lateral component of its
    contact force: N sin(gamma0) from the normal tilted by the cone angle, plus the lateral
    creep force from spin, Ty cos(gamma0) (Ty along t2 = n x t1, t1 = x). Y is not zero per
    wheel on coned wheels: about 0.7 % of Q here."""
    params, result, record = _run(support, 0.3)
    idx = indices_from_record(result.time, result.lateral, record, params, result.speed)
    q_static = 0.5 * (params.wheelset.mass * params.load.gravity + params.load.extra_axle_load)
    np.testing.assert_allclose(idx.vertical_force, q_static, rtol=5e-3)
    assert np.max(np.abs(idx.sum_y)) <= 1e-9 * q_static
    np.testing.assert_array_equal(idx.flange_force, 0.0)
    g0 = params.wheelset.cone_angle
    k = -1
    for j, toward_centre in ((0, 1.0), (1, -1.0)):  # right wheel: +y; left wheel: -y
        n_force, ty = record[k, j, WheelOut.N], record[k, j, WheelOut.TY]
        fy = toward_centre * n_force * math.sin(g0) + ty * math.cos(g0)
        assert idx.guiding_force[k, j] == pytest.approx(toward_centre * fy, rel=1e-6)
    assert abs(idx.guiding_force[k, 0]) < 0.01 * q_static


def test_flanging_run_y_over_q_and_sum_y_by_hand() -> None:
    """A run from v0 = 9 mm (2 mm beyond the 7 mm flange clearance) at 90 m/s on track: at
    several samples on the flange, Y/Q of the flanging (left) wheel and sum Y equal the hand
    computation from the per-wheel records and the flange spring k_f (|v| - c) (1e-9)."""
    params, result, record = _run("track", 0.1, initial_lateral=9e-3, speed=90.0)
    idx = indices_from_record(result.time, result.lateral, record, params, result.speed)
    c, kf = params.flange.clearance, params.flange.stiffness
    on_flange = np.flatnonzero(np.abs(result.lateral) > c)
    assert on_flange.size >= 5
    for k in on_flange[:: max(1, on_flange.size // 5)]:
        v = result.lateral[k]
        spring = -math.copysign(kf * (abs(v) - c), v)  # on the wheelset, towards the centre
        assert v > 0.0  # the left wheel flanges: the spring pushes towards -y
        fy_right = record[k, 0, WheelOut.FX + 1]
        fy_left = record[k, 1, WheelOut.FX + 1] + spring
        sum_y = fy_right + fy_left
        y_left, q_left = -fy_left, record[k, 1, WheelOut.FX + 2]
        y_right, q_right = fy_right, record[k, 0, WheelOut.FX + 2]
        assert idx.sum_y[k] == pytest.approx(sum_y, rel=1e-9)
        assert idx.y_over_q[k, 1] == pytest.approx(y_left / q_left, rel=1e-9)
        assert idx.y_over_q[k, 0] == pytest.approx(y_right / q_right, rel=1e-9)
    tg = -(
        record[:, :, WheelOut.TX] * record[:, :, WheelOut.VX]
        + record[:, :, WheelOut.TY] * record[:, :, WheelOut.VY]
    )
    np.testing.assert_allclose(idx.t_gamma, tg, rtol=1e-12)
    summary = summary_indices(result, params, record=record)
    assert summary["y_over_q_instantaneous_max"][1] == pytest.approx(
        np.nanmax(np.abs(idx.y_over_q[:, 1]))
    )
    assert summary["sum_y_instantaneous_max"] == pytest.approx(np.max(np.abs(idx.sum_y)))
    # the 2 m sliding means: [s, s + 2 m) holds ceil(2 m / (V dt_sample)) = 23 samples here
    per_window = math.ceil(2.0 / (result.speed * (result.time[1] - result.time[0])) - 1e-9)
    windows = [idx.sum_y[i : i + per_window].mean() for i in range(idx.sum_y.size - per_window + 1)]
    assert summary["sum_y_max"] == pytest.approx(np.max(np.abs(windows)), rel=1e-9)
    assert summary["sum_y_max"] <= summary["sum_y_instantaneous_max"]
    assert summary["en14363_pass"] is None  # 9 m of running: shorter than one 100 m window
    assert summary["prudhomme_limit"] == pytest.approx(10e3 + params.axle_load / 3.0)
