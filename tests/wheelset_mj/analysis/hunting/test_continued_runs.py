"""An unsettled sweep run continued instead of repeated from the start (``runs.run_one``,
``runs.continued_verdict``): its outcome equals the one of a run from the start per duration
(``runs.repeat_unsettled`` over ``runs.run_from_start``), every field but the wall time, for
runs that settle at once, after one or two doublings, never (growing at 4 x duration), and
that derail or diverge in a later window; the bogie and the car on track and rollers."""

import dataclasses

import pytest

from wheelset_mj.analysis.hunting.runs import (
    RunOutcome,
    RunSpec,
    classify_result,
    continued_verdict,
    repeat_unsettled,
    run_from_start,
    run_one,
    simulation_of,
    verdict_durations,
)
from wheelset_mj.analysis.hunting.sweep import sweep_specs
from wheelset_mj.config.params import load_params
from wheelset_mj.dofs import Dof
from wheelset_mj.sim.simulation import Simulation

DURATION = 0.5  # [s] per first run (the single wheelset, Kalker's linear law, paper kinematics)


def _spec(speed: float, branch: int, flange: bool = True) -> RunSpec:
    specs = sweep_specs(load_params(), [speed], "linear", "paper", flange=flange, duration=DURATION)
    return specs[branch]


def _reference(spec: RunSpec) -> RunOutcome:
    return repeat_unsettled(spec, lambda d: run_from_start(spec, d))


def test_verdict_durations_double_up_to_the_longest() -> None:
    spec = _spec(60.0, 0)
    assert verdict_durations(spec) == (0.5, 1.0, 2.0)
    assert verdict_durations(dataclasses.replace(spec, max_duration=1.9)) == (0.5, 1.0)
    assert verdict_durations(dataclasses.replace(spec, max_duration=0.5)) == (0.5,)


@pytest.mark.parametrize(
    ("speed", "branch", "flange", "duration", "status"),
    [
        (30.0, 0, True, 0.5, "completed"),  # decaying, settled at once
        (60.0, 0, True, 1.0, "completed"),  # decaying after one doubling
        (120.0, 0, True, 2.0, "completed"),  # limit cycle after two
        (85.0, 0, False, 2.0, "completed"),  # still growing at 4 x duration
        (100.0, 0, False, 2.0, "derailed"),  # derails in the last window
        (130.0, 0, False, 1.0, "derailed"),  # derails in the second
    ],
)
def test_continued_run_gives_the_outcome_of_runs_from_the_start(
    speed: float, branch: int, flange: bool, duration: float, status: str
) -> None:
    spec = _spec(speed, branch, flange)
    out = run_one(spec)
    assert out == _reference(spec)  # every field but wall_time
    assert (out.duration, out.status) == (duration, status)


class _Blow:
    """Applies a huge lateral force after sample ``index``: MuJoCo's instability warning
    resets the state in the next steps, and the run ends "diverged" before keeping that
    sample (``limits.check_warnings``)."""

    def __init__(self, index: int) -> None:
        self.index = index

    def start(self, sim: Simulation) -> None:
        pass

    def sample(self, sim: Simulation, index: int) -> None:
        if index == self.index:
            sim.data.qfrc_applied[Dof.LATERAL] = 1e300

    def finish(self, sim: Simulation, result: object) -> None:
        pass


@pytest.mark.parametrize("offset", [-3, 0, 1])
def test_a_divergence_after_a_window_end_is_the_next_windows_verdict(offset: int) -> None:
    """Diverging in the steps after the last sample of the first window (offset 0), the run
    of that window completed (unsettled) and the next one diverged: the continued run says
    the same; likewise a few samples before (the first window's verdict) and after."""
    spec = _spec(85.0, 0, flange=False)  # unsettled (growing) in every window
    sim = simulation_of(spec)
    stride = max(1, round(1.0 / (spec.run.sample_rate * sim.dt)))
    blow = _Blow(round(DURATION / sim.dt) // stride + offset)

    def from_start(duration: float) -> RunOutcome:
        config = dataclasses.replace(spec.run, duration=duration)
        fresh = simulation_of(spec)
        return classify_result(spec, fresh.run_config(config, observers=(blow,)), duration)

    reference = repeat_unsettled(spec, from_start)
    out = continued_verdict(spec, sim, observers=(blow,))
    assert out == reference and out.status == "diverged"
    assert out.duration == (DURATION if offset < 0 else 2.0 * DURATION)


@pytest.mark.parametrize("support", ["track", "rollers"])
@pytest.mark.parametrize("vehicle", ["bogie", "car"])
def test_a_vehicle_s_continued_run_gives_the_outcome_of_runs_from_the_start(
    vehicle: str, support: str
) -> None:
    """The bogie and the car (their leading wheelset classified) on track and on rollers at
    40 m/s: unsettled over 0.5 s and 1 s, settled at 2 s; continued, the same outcome."""
    params = load_params("cooperrider_bogie").with_support(support)
    spec = sweep_specs(params, [40.0], "linear", "exact", duration=DURATION, vehicle=vehicle)[0]
    out = run_one(spec)
    assert out == _reference(spec)  # every field but wall_time
    assert (out.duration, out.status) == (2.0, "completed")
