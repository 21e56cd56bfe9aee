"""The one settled classification of a hunting run (``runs.classify_samples``) that the
wheelset's runs and the bogie's runs share, and the one repeat of unsettled runs
(``runs.repeat_unsettled``), on synthetic samples with closed-form answers.

References: a steady sine v = A sin(2 pi f t) sampled at 1/h has peaks |v| = A on the samples
at the quarter periods, and np.gradient's central difference at its zero crossings is
A sin(omega h) / h (omega = 2 pi f), the largest |v'| it reports; the spectral peak lies within
one bin (1 / (h n_fft), ``signals.dominant_frequency``) of f."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from wheelset_mj.analysis.hunting.runs import (
    UNSETTLED,
    Branch,
    RunOutcome,
    RunSpec,
    classify_samples,
    repeat_unsettled,
    sweep_run,
)
from wheelset_mj.analysis.signals import OscillationKind
from wheelset_mj.config.params import reference_params

RATE = 200.0  # [Hz] samples
DURATION = 8.0  # [s]
A = 3.0e-3  # [m]
F = 2.5  # [Hz]: 80 samples a period, peaks and zero crossings on samples


def _samples() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.arange(int(DURATION * RATE) + 1) / RATE
    v = A * np.sin(2.0 * math.pi * F * t)
    normal = np.column_stack([60e3 + 1e3 * np.cos(t), 60e3 - 2e3 * np.sin(t)])  # [N]
    return t, v, normal


def _spec() -> RunSpec:
    return RunSpec(reference_params(), sweep_run(50.0, 5e-3, duration=DURATION), Branch.LARGE)


def test_a_steady_sine_is_a_limit_cycle_with_its_amplitude_frequency_and_speed() -> None:
    t, v, normal = _samples()
    o = classify_samples(_spec(), t, v, normal, "completed", "", 1600, DURATION, 1.0)
    assert o.kind is OscillationKind.LIMIT_CYCLE and o.hunting
    assert o.amplitude == pytest.approx(A, rel=1e-12)
    assert o.max_lateral == pytest.approx(A, rel=1e-12)
    h = 1.0 / RATE
    n_fft = 1 << (4 * int(np.count_nonzero(t >= 0.5 * DURATION)) - 1).bit_length()
    assert o.frequency is not None and abs(o.frequency - F) <= 1.0 / (h * n_fft)
    omega = 2.0 * math.pi * F
    assert o.max_lateral_speed == pytest.approx(A * math.sin(omega * h) / h, rel=1e-9)
    settled = t >= 0.5 * DURATION
    assert o.max_normal_sum == float(np.max(normal[settled, 0] + normal[settled, 1]))
    assert len(o.envelope) == 4 and o.duration == DURATION and o.wall_time == 1.0


def test_derailed_and_diverged_runs_hunt_without_classification() -> None:
    t, v, normal = _samples()
    derailed = classify_samples(_spec(), t, v, normal, "derailed", "m", 9, DURATION, 0.0)
    assert derailed.hunting and derailed.kind is None and derailed.amplitude == np.max(np.abs(v))
    diverged = classify_samples(_spec(), t, v, normal, "diverged", "m", 9, DURATION, 0.0)
    assert diverged.hunting and diverged.kind is None and math.isnan(diverged.amplitude)
    assert diverged.frequency is None and diverged.envelope == ()


def test_a_vehicle_is_classified_by_its_leading_wheelset_as_a_wheelset_run() -> None:
    """classify_result reads the Result's lateral (the leading wheelset's) and the first two
    normal forces (its two wheels) of a vehicle's run."""
    from types import SimpleNamespace

    from wheelset_mj.analysis.hunting.runs import classify_result
    from wheelset_mj.sim.result import RunStatus
    from wheelset_mj.vehicles.data import load_vehicle

    t, v, normal = _samples()
    spec = dataclasses.replace(_spec(), vehicle=load_vehicle("bogie"))
    result = SimpleNamespace(
        time=t,
        lateral=v,
        wheels={"normal_force": np.column_stack([normal, 3.0 * normal])},
        status=RunStatus.COMPLETED,
        message="",
        steps=1600,
        wall_time=2.0,
    )
    bogie = classify_result(spec, result, DURATION)  # type: ignore[arg-type]
    wheelset = classify_samples(_spec(), t, v, normal, "completed", "", 1600, DURATION, 2.0)
    assert bogie == wheelset  # the specs share speed, branch, v0 and classification settings
    assert bogie.wall_time == wheelset.wall_time


def test_unsettled_verdicts_are_repeated_twice_as_long_up_to_the_longest() -> None:
    base = _spec()
    spec = dataclasses.replace(
        base, run=dataclasses.replace(base.run, duration=1.0), max_duration=4.0
    )
    asked: list[float] = []

    def run_once(duration: float) -> RunOutcome:
        asked.append(duration)
        t, v, normal = _samples()
        o = classify_samples(spec, t, v, normal, "completed", "", 1, duration, 0.5)
        return dataclasses.replace(o, kind=UNSETTLED[0])  # never settles

    out = repeat_unsettled(spec, run_once)
    assert asked == [1.0, 2.0, 4.0]  # 8 s would exceed max_duration
    assert out.duration == 4.0 and out.wall_time == 1.5
