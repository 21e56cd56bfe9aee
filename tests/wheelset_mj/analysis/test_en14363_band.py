"""The centre f0 of EN 14363's sum Y band (``analysis.en14363_band``) held against traceable
numbers.

- The rule (module docstring of ``en14363_band``), branch by branch, on a synthetic v of the
  track's 0.4 Hz (3 mm) and a hunting line at 4.1 Hz (0.2 mm).
- A stable wheelset over a lateral alignment of three harmonics (0.3 Hz, the linear mode's
  frequency f_lin, and f_lin + 2 Hz, the band's upper edge): f0 is the linear model's hunting
  mode, equal to the independent full-order linear model's (``sweep.least_damped`` of
  ``FullOrderModel``: the force model linearised by hand, not MuJoCo's finite differences)
  within 1e-4; the lateral displacement's spectral peak is the 0.3 Hz harmonic (where the
  former rule put the band); and every 100 m window's rms of the band-passed sum Y equals the
  hand computation within 3e-3: sum Y's three sinusoids (least-squares fit of the steady part),
  each times the forward-backward Butterworth gain |H(f)|^2 from its closed form
  (bilinear-prewarped band-pass of order 4: |H|^2 = 1 / (1 + ((W^2 - Wl Wh) / (W (Wh - Wl)))^8),
  W = tan(pi f / fs)), 1/2 at the band's edge), rms over the window.
- A hunting run (1.02 V_c on irregular track, the linear mode growing): f0 is the measured
  spectral peak, which lies within 3 % of the linear mode (measured 0.35 % without the flange,
  1.9 % over 4 s with it; longer on the flange spring the cycle stiffens: 5.7 % at 6 s).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wheelset_mj.analysis.en14363_band import (
    BandRule,
    CentreSource,
    LinearMode,
    band_centre,
    check_user_frequency,
    linear_mode,
    simulation_rule,
)
from wheelset_mj.analysis.indices import (
    EN14363_WINDOW,
    en14363_criterion,
    indices_from_record,
    summary_indices,
)
from wheelset_mj.config.params import reference_params
from wheelset_mj.errors import ScenarioError

STABLE = LinearMode(4.95, -0.81, 50.0, "track")
GROWING = LinearMode(4.0, 0.3, 80.0, "track")


T = np.arange(0.0, 20.0, 1e-3)  # [s]: 20 s at 1 kHz, lines every 0.0125 Hz (4x padding)
TRACK_AND_HUNT = 3e-3 * np.sin(2 * np.pi * 0.4 * T) + 0.2e-3 * np.sin(2 * np.pi * 4.1 * T)


def test_the_user_s_f0_wins_whatever_the_run() -> None:
    for rule in (BandRule(3.0), BandRule(3.0, True, STABLE), BandRule(3.0, True, GROWING)):
        centre = band_centre(rule, T, TRACK_AND_HUNT)
        assert (centre.frequency, centre.source) == (3.0, CentreSource.USER)


def test_without_excitation_the_spectral_peak_is_the_centre() -> None:
    centre = band_centre(BandRule(), T, 1e-3 * np.sin(2 * np.pi * 4.2 * T))
    assert centre.source is CentreSource.SPECTRAL_PEAK
    assert centre.frequency == centre.peak_frequency == pytest.approx(4.2, abs=0.0125)
    assert centre.linear_frequency is None and "no excitation" in centre.note


def test_an_excited_stable_run_is_centred_on_the_linear_mode() -> None:
    centre = band_centre(BandRule(None, True, STABLE), T, TRACK_AND_HUNT)
    assert (centre.frequency, centre.source) == (4.95, CentreSource.LINEAR_MODE)
    assert centre.peak_frequency == pytest.approx(0.4, abs=0.0125)  # the track's
    assert centre.linear_growth_rate == -0.81
    assert centre.note.startswith("f0 = 4.95 Hz, least-damped hunting mode of the linear model")


def test_a_growing_linear_mode_centres_the_band_on_the_hunting_peak_not_the_track_s() -> None:
    """v's largest line is the track's 0.4 Hz (3 mm); the hunting at 4.1 Hz (0.2 mm) is the
    largest within half to twice the growing linear mode's 4.0 Hz."""
    centre = band_centre(BandRule(None, True, GROWING), T, TRACK_AND_HUNT)
    assert centre.source is CentreSource.SPECTRAL_PEAK
    assert centre.frequency == pytest.approx(4.1, abs=0.0125)
    assert centre.peak_frequency == pytest.approx(0.4, abs=0.0125)
    assert centre.linear_frequency == 4.0
    assert "within 2-8 Hz" in centre.note and "the run hunts" in centre.note


def test_without_a_linear_mode_the_peak_is_taken_and_the_note_says_why() -> None:
    centre = band_centre(BandRule(None, True, None, "no eigenvalue in the band"), T, TRACK_AND_HUNT)
    assert centre.source is CentreSource.SPECTRAL_PEAK
    assert centre.frequency == pytest.approx(0.4, abs=0.0125)
    assert "no eigenvalue in the band" in centre.note


@pytest.mark.parametrize(
    ("value", "needle"),
    [
        (0.0, "must be a finite frequency > 0 Hz"),
        (-1.0, "must be a finite frequency > 0 Hz"),
        (math.nan, "got nan"),
        (math.inf, "got inf"),
        (499.0, "beyond the Nyquist frequency 500 Hz"),
    ],
)
def test_a_bad_user_f0_is_a_one_line_error_naming_the_option(value: float, needle: str) -> None:
    with pytest.raises(ScenarioError, match="--en14363-frequency") as err:
        check_user_frequency(value, 1000.0)
    assert needle in str(err.value) and "\n" not in str(err.value)
    assert check_user_frequency(497.9, 1000.0) == 497.9


def _butterworth_gain(f: float, band: tuple[float, float], rate: float) -> float:
    """Forward-backward gain |H(f)|^2 of the order-4 Butterworth band-pass (closed form)."""
    w, lo, hi = (math.tan(math.pi * x / rate) for x in (f, *band))
    return 1.0 / (1.0 + ((w * w - lo * hi) / (w * (hi - lo))) ** 8)


@pytest.mark.slow
def test_stable_wheelset_on_harmonic_alignment_band_rms_by_hand() -> None:
    from wheelset_mj.analysis.stability.sweep import build_model, least_damped
    from wheelset_mj.sim.simulation import Simulation
    from wheelset_mj.track import TrackIrregularity

    params, speed, duration, rate = reference_params(), 60.0, 8.0, 1000.0
    f_lin = linear_mode(params, None, speed).frequency
    full_order = least_damped(build_model(params, "exact", "full-order")[0], speed)
    assert f_lin == pytest.approx(abs(full_order.eigenvalue.imag) / (2 * math.pi), rel=1e-4)
    freqs, amplitudes = (0.3, f_lin, f_lin + 2.0), (3e-3, 0.5e-3, 1e-3)
    s = np.arange(0.0, speed * duration + 100.0, 0.05)
    alignment = sum(
        a * np.sin(2 * np.pi * s * f / speed) for a, f in zip(amplitudes, freqs, strict=True)
    )
    zero = np.zeros_like(s)
    sim = Simulation(params, speed, irregularity=TrackIrregularity(s, alignment, zero, zero, zero))
    result = sim.run(duration, sample_rate=rate)
    n = result.time.size
    record = np.asarray(sim.samples.wheels[:n])
    out = summary_indices(result, params, record=record, rule=simulation_rule(sim))
    assert out["en14363_frequency_source"] == "linear_mode"
    assert out["en14363_frequency"] == f_lin == out["en14363_linear_frequency"]
    assert out["en14363_linear_growth_rate"] < 0.0
    assert out["en14363_peak_frequency"] == pytest.approx(0.3, abs=0.02)  # the former centre

    idx = indices_from_record(result.time, result.lateral, record, params, speed)
    crit = en14363_criterion(result.time, idx.sum_y, speed, params.axle_load, f_lin)
    assert crit.band == pytest.approx((f_lin - 2.0, f_lin + 2.0))
    assert out["en14363_sum_y_rms_max"] == pytest.approx(crit.rms_max, rel=1e-12)
    t = result.time
    columns = [g(2 * np.pi * f * t) for f in freqs for g in (np.sin, np.cos)]
    basis = np.column_stack([*columns, np.ones_like(t)])
    steady = t > 3.0  # the linear mode (Re s = -2.7 1/s) has decayed
    coef = np.linalg.lstsq(basis[steady], idx.sum_y[steady], rcond=None)[0]
    residual = idx.sum_y[steady] - basis[steady] @ coef
    assert np.std(residual) < 1e-3 * np.std(idx.sum_y[steady])  # sum Y: the three sinusoids
    gains = [_butterworth_gain(f, crit.band, rate) for f in freqs]
    assert gains[0] < 1e-5 and gains[2] == pytest.approx(0.5, rel=1e-9)
    hand = sum(
        g * (coef[2 * k] * basis[:, 2 * k] + coef[2 * k + 1] * basis[:, 2 * k + 1])
        for k, g in enumerate(gains)
    )
    distance = speed * (t - t[0])
    inner = (crit.window_start >= 60.0) & (
        crit.window_start + EN14363_WINDOW <= distance[-1] - 40.0
    )  # clear of the run's start and the filter's end transients
    assert inner.sum() >= 25
    for start, rms in zip(crit.window_start[inner], crit.sliding_rms[inner], strict=True):
        window = (distance >= start) & (distance < start + EN14363_WINDOW)
        assert rms == pytest.approx(math.sqrt(np.mean(hand[window] ** 2)), rel=3e-3), start


@pytest.mark.slow
@pytest.mark.parametrize("flange", [False, True])
def test_a_hunting_run_near_the_critical_speed_is_centred_on_its_peak(flange: bool) -> None:
    from wheelset_mj.analysis.rig_playback import PlaybackTrack
    from wheelset_mj.analysis.stability import any_model as am
    from wheelset_mj.sim.simulation import Simulation

    params, duration = reference_params(), 4.0
    critical = am.critical_speed(am.wheelset_factory(params, "exact"), [70.0, 85.0]).speed
    assert critical is not None
    speed = 1.02 * critical
    track = PlaybackTrack().synthesize(20.0 + speed * duration + 50.0)
    sim = Simulation(params, speed, irregularity=track, flange=flange)
    result = sim.run(duration)
    n = result.time.size
    record = np.asarray(sim.samples.wheels[:n])
    rule = simulation_rule(sim)
    out = summary_indices(result, params, record=record, flange=flange, rule=rule)
    assert rule.linear is not None and rule.linear.growth_rate > 0.0
    assert out["en14363_frequency_source"] == "spectral_peak"
    assert out["en14363_frequency"] == out["en14363_peak_frequency"]
    assert out["en14363_frequency"] == pytest.approx(rule.linear.frequency, rel=0.03)


@pytest.mark.slow
def test_an_s1002_wheelset_hunting_on_irregular_track_is_centred_on_its_cycle() -> None:
    """S1002 on UIC60 at 30 m/s, above its linear critical speed (22.7 m/s): on irregular
    track (German low, seed 2, as ``simulate --irregularity german:low --seed 2``) v's largest
    line is the track's (0.3 Hz), the linear mode (5.10 Hz) grows, and f0 is
    v's peak within 2.55-10.2 Hz, the limit cycle's frequency: that of the same wheelset's
    cycle on perfect track from a 3 mm offset (3.96 Hz, 1.8 mm) within 5 % (measured 3.0 %
    over the 4 s record)."""
    from wheelset_mj.analysis.signals import dominant_frequency
    from wheelset_mj.config.params import load_params
    from wheelset_mj.sim.simulation import Simulation
    from wheelset_mj.track.source import irregularity_from_text

    params, speed, duration = load_params("s1002_uic60").with_support("track"), 30.0, 4.0
    free = Simulation(params, speed).run(duration, initial_lateral=3e-3)
    tail = free.time > 1.0
    cycle = dominant_frequency(free.time[tail], free.lateral[tail])
    track = irregularity_from_text("german:low", 2, speed * duration)  # simulate's track
    sim = Simulation(params, speed, irregularity=track)
    result = sim.run(duration)
    n = result.time.size
    rule = simulation_rule(sim)
    out = summary_indices(
        result, params, record=np.asarray(sim.samples.wheels[:n]), flange=False, rule=rule
    )
    assert rule.linear is not None and rule.linear.growth_rate > 0.0
    assert out["en14363_frequency_source"] == "spectral_peak"
    assert out["en14363_peak_frequency"] < 1.0  # the track's long wavelengths
    assert cycle is not None and out["en14363_frequency"] == pytest.approx(cycle, rel=0.05)
