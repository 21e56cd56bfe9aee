"""One run of a hunting sweep: a ``RunSpec`` in, its settled ``RunOutcome`` out.

A run starts from centred rolling plus an initial lateral displacement v0 [m] (y left) at a
constant speed V [m/s] and is classified by ``wheelset_mj.analysis.signals.classify_oscillation``
over its settled part (after ``settle_fraction`` x duration). A verdict that says the transient
has not settled (growing, converging, irregular) is read again on the run twice as long, up to
``max_duration`` (default 4 x duration). ``run_one`` does it in ONE run continued, not repeated
from the start: it runs the longest duration and reads the verdict of each shorter one on the
samples so far (the same steps from the same start give the same samples, so the verdict at
each duration is the one its own run gives, bit for bit), stopping at the first that settles;
a run that derails or diverges on the way gives the verdict of the shortest duration that
reaches the sample where it stopped (``continued_verdict``).

Any vehicle runs the same way (``RunSpec.vehicle``, ``wheelset_mj.vehicles``): the LEADING
wheelset (the first of the vehicle file) is displaced by v0, and the signal classified is its
ABSOLUTE lateral displacement in the track frame (``Result.pose["lateral"]``: the flange dead
band and the derailment limit act on it, as for the single wheelset), with the normal forces of
its two wheels; ``RunSpec.measure = "relative"`` classifies its displacement relative to its
parent instead (the bogie's wheelset against its frame, ``hunting.measure``).

Runs are deterministic (same spec -> same numbers) and picklable, so they can be mapped over
processes (``wheelset_mj.analysis.hunting.parallel``) and written to a results file
(``wheelset_mj.analysis.hunting.results``): ``outcome_to_record`` / ``outcome_from_record``
round-trip an outcome exactly (floats through their shortest repr, non-finite as strings).

The contact is a native, stateless MuJoCo component, so runs may share a process and run in
threads (dask workers with several threads, ``wheelset_mj.analysis.hunting.batch``).
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import NDArray

from wheelset_mj.analysis.hunting.measure import ABSOLUTE, hunting_signal
from wheelset_mj.analysis.signals import OscillationKind, classify_oscillation
from wheelset_mj.config.params import Params
from wheelset_mj.config.run import RunConfig
from wheelset_mj.errors import ScenarioError
from wheelset_mj.vehicles.data import VehicleData

if TYPE_CHECKING:
    from wheelset_mj.sim.result import Result
    from wheelset_mj.sim.simulation import RunObserver, Simulation

__all__ = [
    "Branch",
    "ClassifySpec",
    "FAILED",
    "RunInterrupted",
    "RunOutcome",
    "RunSpec",
    "classify_result",
    "classify_samples",
    "continued_verdict",
    "UNSETTLED",
    "failed_outcome",
    "outcome_from_record",
    "outcome_to_record",
    "repeat_unsettled",
    "run_from_start",
    "run_one",
    "spec_key",
    "sweep_run",
    "verdict_durations",
    "RUN_FIELDS",
]

SMALL_DISTURBANCE = 5.0e-4  # v0 [m] of the small branch
LARGE_DISTURBANCE_FACTOR = 1.5  # v0 of the large branch = this x flange clearance [-]
DEFAULT_DURATION = 8.0  # [s] per sweep run
DEFAULT_SETTLE_FRACTION = 0.5  # the first half of a sweep run is transient [-]
DEFAULT_SAMPLE_RATE = 200.0  # [Hz]; hunting is at a few Hz
FAILED = "failed"  # RunOutcome.status of a run whose process died or raised, after its retry


class Branch(Enum):
    """Which initial disturbance a sweep run starts from."""

    SMALL = "small"
    LARGE = "large"

    @property
    def order(self) -> int:
        return 0 if self is Branch.SMALL else 1


class RunInterrupted(KeyboardInterrupt):
    """A run was stopped by Ctrl-C (the simulation's status "interrupted")."""


RUN_FIELDS = frozenset(f.name for f in dataclasses.fields(RunConfig))  # the run's own settings


def sweep_run(speed: float, initial_lateral: float, **settings: Any) -> RunConfig:
    """A sweep run's settings: a ``RunConfig`` at V = ``speed`` [m/s] from v0 =
    ``initial_lateral`` [m] with the sweep's defaults (``DEFAULT_DURATION``, FASTSIM,
    ``DEFAULT_SAMPLE_RATE``) under ``settings`` (further ``RunConfig`` fields)."""
    base: dict[str, Any] = {
        "duration": DEFAULT_DURATION, "creep_model": "fastsim", "sample_rate": DEFAULT_SAMPLE_RATE,
    }  # fmt: skip
    return RunConfig(speed=float(speed), initial_lateral=float(initial_lateral), **base | settings)


@dataclass(frozen=True)
class RunSpec:
    """One independent run of a sweep (picklable; deterministic): the run configuration it
    holds (``run``: speed, duration, v0, creep law, kinematics, time step, sampling, flange),
    the branch and how its settled oscillation is classified."""

    params: Params
    run: RunConfig  # the run's settings (``sweep_run`` gives the sweep's defaults)
    branch: Branch
    settle_fraction: float = DEFAULT_SETTLE_FRACTION  # [-] of duration discarded as transient
    windows: int = 4  # envelope windows after settling (classify_oscillation)
    relative_tolerance: float = 0.02  # [-] steady-envelope tolerance
    floor: float = 1.0e-5  # [m] below this the run has returned to centre
    max_duration: float | None = None  # [s] longest repeat of an unsettled run (4 x duration)
    # the vehicle (wheelset_mj.vehicles); None: the single wheelset of ``params``. Not in the
    # repr: ``spec_key`` adds it only when given, so the single wheelset's keys are unchanged
    vehicle: VehicleData | None = field(default=None, repr=False)
    # the classified signal (``wheelset_mj.analysis.hunting.measure``): "absolute" (the
    # leading wheelset's track-frame lateral) or "relative" (to its parent); in the key only
    # when not the default
    measure: str = field(default=ABSOLUTE, repr=False)

    @property
    def speed(self) -> float:
        """V [m/s] (``run.speed``)."""
        return self.run.speed

    @property
    def initial_lateral(self) -> float:
        """v0 [m] (``run.initial_lateral``)."""
        return self.run.initial_lateral

    @property
    def duration(self) -> float:
        """[s] (``run.duration``)."""
        return self.run.duration


@dataclass(frozen=True)
class RunOutcome:
    """The settled behaviour of one run. ``wall_time`` is excluded from equality."""

    speed: float  # V [m/s]
    branch: Branch
    initial_lateral: float  # v0 [m]
    status: str  # RunStatus value (completed / derailed / diverged) or FAILED
    kind: OscillationKind | None  # None unless the run completed
    hunting: bool  # does not return to centre (limit cycle, growing, irregular, derailed)
    amplitude: float  # settled peak |v| [m]; 0 when back to centre; peak |v| if derailed
    frequency: float | None  # [Hz] of the settled oscillation
    envelope: tuple[float, ...]  # peak |v| per settled window [m]
    max_lateral: float  # max |v| over the run [m]
    max_lateral_speed: float  # max |v'| after the settling time (central differences) [m/s]
    max_normal_sum: float  # max (N_right + N_left) after the settling time [N]
    message: str
    steps: int
    duration: float  # simulated time of the run that gave the verdict [s]
    wall_time: float = field(default=0.0, compare=False)  # [s], every repeat included

    @property
    def sort_key(self) -> tuple[float, int]:
        return (self.speed, self.branch.order)

    @property
    def failed(self) -> bool:
        """The run gave no verdict: its process died or it raised, twice."""
        return self.status == FAILED


# verdicts that say the transient has not settled yet: the run is repeated, twice as long
UNSETTLED = (OscillationKind.GROWING, OscillationKind.CONVERGING, OscillationKind.IRREGULAR)


def run_one(spec: RunSpec) -> RunOutcome:
    """Simulate one spec and classify its settled oscillation (top-level: picklable).

    While the verdict is unsettled (growing, converging, irregular) it is read again on the
    run twice as long, up to ``spec.max_duration`` (default 4 x duration), continuing the
    same run (module docstring): the outcome ``repeat_unsettled`` gives with a run from the
    start per duration, but for ``wall_time``. The last verdict stands
    (``RunOutcome.duration`` says which). A run stopped by Ctrl-C raises ``RunInterrupted``."""
    return continued_verdict(spec, simulation_of(spec))


class ClassifySpec(Protocol):
    """What the settled classification reads of a run's spec (``RunSpec``)."""

    @property
    def speed(self) -> float: ...  # V [m/s]
    @property
    def branch(self) -> Branch: ...
    @property
    def initial_lateral(self) -> float: ...  # v0 [m]
    @property
    def duration(self) -> float: ...  # [s]
    @property
    def settle_fraction(self) -> float: ...  # [-]
    @property
    def windows(self) -> int: ...
    @property
    def relative_tolerance(self) -> float: ...  # [-]
    @property
    def floor(self) -> float: ...  # [m]
    @property
    def max_duration(self) -> float | None: ...  # [s]; None: 4 x duration


def verdict_durations(spec: ClassifySpec) -> tuple[float, ...]:
    """The durations [s] whose verdicts are read in turn while unsettled: ``spec.duration``
    doubled while within ``spec.max_duration`` (default 4 x duration)."""
    longest = spec.max_duration if spec.max_duration is not None else 4.0 * spec.duration
    out = [spec.duration]
    while 2.0 * out[-1] <= longest * (1.0 + 1e-12):
        out.append(2.0 * out[-1])
    return tuple(out)


def repeat_unsettled(spec: ClassifySpec, run_once: Callable[[float], RunOutcome]) -> RunOutcome:
    """``run_once(duration)`` for each of ``verdict_durations(spec)`` [s] in turn, each from
    the start, while the verdict is unsettled (``UNSETTLED``); the last verdict stands,
    ``wall_time`` sums every repeat (``continued_verdict`` reads the same verdicts on one
    continued run)."""
    durations = verdict_durations(spec)
    outcome = run_once(durations[0])
    wall = outcome.wall_time
    for duration in durations[1:]:
        if outcome.kind not in UNSETTLED:
            break
        outcome = run_once(duration)
        wall += outcome.wall_time
    return dataclasses.replace(outcome, wall_time=wall)


class _VerdictWatch:
    """A run's observer (``Simulation.RunObserver``) reading the verdict of each shorter
    duration of ``verdict_durations`` at its last sample, stopping the run at the first that
    settles. Sample index of a duration D: ``round(D / dt) // stride``, the last one a run of
    D keeps (``Simulation.run``: ``n_steps // stride + 1`` samples)."""

    def __init__(self, spec: RunSpec, durations: tuple[float, ...]) -> None:
        self.spec = spec
        self.durations = durations
        self.last_index: tuple[int, ...] = ()  # per duration
        self.stride = 1
        self.warnings: tuple[int, ...] = ()  # MuJoCo's instability counters at the start
        self.settled: RunOutcome | None = None

    def start(self, sim: Simulation) -> None:
        from wheelset_mj.sim.limits import warning_counts

        self.stride = max(1, round(1.0 / (self.spec.run.sample_rate * sim.dt)))
        self.last_index = tuple(round(d / sim.dt) // self.stride for d in self.durations)
        self.warnings = warning_counts(sim.data)

    def sample(self, sim: Simulation, index: int) -> None:
        for duration, last in zip(self.durations[:-1], self.last_index, strict=False):
            if index == last:
                partial = sim.kept_result(index + 1, index * self.stride)
                outcome = classify_result(self.spec, partial, duration)
                if outcome.kind not in UNSETTLED:
                    self.settled = outcome
                    sim.stop("settled")
                return

    def finish(self, sim: Simulation, result: Result) -> None:
        pass

    def duration_reaching(self, sim: Simulation, result: Result) -> float:
        """The shortest duration [s] whose run reaches the sample where ``result`` stopped:
        its last kept one, or the next after a MuJoCo instability (the state was reset before
        that sample was kept)."""
        from wheelset_mj.sim.limits import warning_counts

        kept = int(result.metadata["kept_samples"])
        stopped = kept if warning_counts(sim.data) != self.warnings else kept - 1
        for duration, last in zip(self.durations, self.last_index, strict=True):
            if stopped <= last:
                return duration
        return self.durations[-1]


def continued_verdict(
    spec: RunSpec, sim: Simulation, observers: tuple[RunObserver, ...] = ()
) -> RunOutcome:
    """``spec``'s outcome from ONE run of ``sim`` (built for ``spec``, ``simulation_of``) for
    the longest of ``verdict_durations``, the verdict of each shorter one read on its samples
    so far (module docstring): the outcome of ``repeat_unsettled`` with a run from the start
    per duration, but for ``wall_time`` (this run's). ``observers``: the run's further
    observers (after the verdict's own)."""
    from wheelset_mj.sim.result import RunStatus

    durations = verdict_durations(spec)
    watch = _VerdictWatch(spec, durations)
    config = dataclasses.replace(spec.run, duration=durations[-1])
    result = sim.run_config(config, observers=(watch, *observers))
    mine = result.status is RunStatus.INTERRUPTED and sim.stop_signal is None
    if watch.settled is not None and mine:
        return dataclasses.replace(watch.settled, wall_time=result.wall_time)
    return classify_result(spec, result, watch.duration_reaching(sim, result))


def classify_samples(
    spec: ClassifySpec,
    time: NDArray[np.float64],
    lateral: NDArray[np.float64],
    normal: NDArray[np.float64],
    status: str,
    message: str,
    steps: int,
    duration: float,
    wall_time: float,
) -> RunOutcome:
    """The outcome of one run of ``spec`` from its samples: ``time`` (n,) [s], the classified
    lateral displacement ``lateral`` (n,) [m] (y left) and the normal forces ``normal`` (n, 2)
    [N] of the two wheels whose sum is reported, after a run of ``duration`` [s] asked for
    that ended with ``status`` (a ``RunStatus`` value: completed / derailed / diverged).

    Completed runs are classified by ``classify_oscillation`` after ``settle_fraction`` x
    duration; a derailed run hunts with its peak |v| as amplitude, a diverged one hunts with
    amplitude NaN. The lateral speed is the central-difference max |v'| after settling (the
    whole run when fewer than 3 samples are settled)."""
    max_lateral = float(np.max(np.abs(lateral)))
    settled = time >= spec.settle_fraction * duration
    if np.count_nonzero(settled) < 3:
        settled = np.ones(lateral.size, dtype=bool)
    lateral_speed = (
        float(np.max(np.abs(np.gradient(lateral[settled], time[settled]))))
        if np.count_nonzero(settled) > 2
        else 0.0
    )
    normal_sum = float(np.max(np.sum(normal[settled], axis=1)))
    kind: OscillationKind | None = None
    envelope: tuple[float, ...] = ()
    frequency: float | None = None
    if status == "completed":
        osc = classify_oscillation(
            time,
            lateral,
            settle_time=spec.settle_fraction * duration,
            windows=spec.windows,
            relative_tolerance=spec.relative_tolerance,
            floor=spec.floor,
        )
        kind, envelope, frequency = osc.kind, osc.envelope, osc.frequency
        hunting, amplitude = osc.kind.hunting, osc.amplitude
    elif status == "derailed":
        hunting, amplitude = True, max_lateral
    else:
        hunting, amplitude = True, math.nan
    return RunOutcome(
        speed=spec.speed,
        branch=spec.branch,
        initial_lateral=spec.initial_lateral,
        status=status,
        kind=kind,
        hunting=hunting,
        amplitude=amplitude,
        frequency=frequency,
        envelope=envelope,
        max_lateral=max_lateral,
        max_lateral_speed=lateral_speed,
        max_normal_sum=normal_sum,
        message=message,
        steps=steps,
        duration=duration,
        wall_time=wall_time,
    )


def simulation_of(spec: RunSpec) -> Simulation:
    """The simulation a spec runs (not yet reset to the spec's initial pose)."""
    from wheelset_mj.sim.simulation import Simulation

    return Simulation.from_config(spec.params, spec.run, vehicle=spec.vehicle)


def run_from_start(spec: RunSpec, duration: float) -> RunOutcome:
    """``spec``'s outcome from a run of ``duration`` [s] from its start on a new simulation
    (``repeat_unsettled(spec, lambda d: run_from_start(spec, d))`` is the reference of
    ``run_one``)."""
    config = dataclasses.replace(spec.run, duration=duration)
    return classify_result(spec, simulation_of(spec).run_config(config), duration)


def classify_result(spec: RunSpec, result: Result, duration: float) -> RunOutcome:
    """The outcome of ``spec`` from its run's ``result`` (of ``duration`` [s] asked for):
    ``classify_samples`` of the (leading) wheelset's lateral v and its two wheels' normal
    forces. A run stopped by Ctrl-C raises ``RunInterrupted``."""
    from wheelset_mj.sim.result import RunStatus

    if result.status is RunStatus.INTERRUPTED:
        raise RunInterrupted(f"run at {spec.speed:g} m/s ({spec.branch.value}): {result.message}")
    known = (RunStatus.COMPLETED, RunStatus.DERAILED, RunStatus.DIVERGED)
    if result.status not in known:  # pragma: no cover - a status this module does not know yet
        raise ScenarioError(f"run at {spec.speed:g} m/s ({spec.branch.value}): {result.message}")
    return classify_samples(
        spec,
        result.time,
        hunting_signal(result, spec.vehicle, spec.measure),
        result.wheels["normal_force"][:, :2],
        result.status.value,
        result.message,
        result.steps,
        duration,
        result.wall_time,
    )


def failed_outcome(spec: RunSpec, message: str, wall_time: float = 0.0) -> RunOutcome:
    """The record of a run that gave no verdict (``status`` FAILED): not hunting, not back to
    centre either (amplitude NaN); ``message`` says why (one line)."""
    return RunOutcome(
        speed=spec.speed,
        branch=spec.branch,
        initial_lateral=spec.initial_lateral,
        status=FAILED,
        kind=None,
        hunting=False,
        amplitude=math.nan,
        frequency=None,
        envelope=(),
        max_lateral=math.nan,
        max_lateral_speed=math.nan,
        max_normal_sum=math.nan,
        message=" ".join(message.split()),
        steps=0,
        duration=0.0,
        wall_time=wall_time,
    )


def spec_key(spec: RunSpec) -> str:
    """A stable identity of a spec (sha256 of its fields; the parameter set's ``source`` label
    left out; the vehicle's ``source`` too): equal keys <=> the same run, in this process or
    the next."""
    text = _key_text(dataclasses.replace(spec.params, source=""), spec)
    if spec.vehicle is not None:
        text += repr(dataclasses.replace(spec.vehicle, source=""))
    if spec.measure != ABSOLUTE:
        text += f"measure={spec.measure!r}"
    return hashlib.sha256(text.encode()).hexdigest()[:32]


# parameter-set fields added after results files were first written: left out of the key at
# their defaults, so a set that does not use them keeps the key it had (its files resume)
LATER_PARAM_FIELDS: tuple[tuple[str, float], ...] = (
    ("creep_coefficient_longitudinal", 0.0),
    ("creep_coefficient_lateral", 0.0),
)


def _key_text(params: Params, spec: RunSpec) -> str:
    """The text ``spec_key`` hashes: the field-by-field repr a spec had when it listed the run's
    settings itself (so results files written then resume now), the run's settings added
    since (initial yaw, integrator) and the parameter set's ``LATER_PARAM_FIELDS`` only when
    not their defaults."""
    r = spec.run
    described = repr(params)
    for name, unused in LATER_PARAM_FIELDS:
        described = described.replace(f", {name}={unused!r}", "")
    text = (
        f"RunSpec(params={described}, speed={r.speed!r}, branch={spec.branch!r}, "
        f"initial_lateral={r.initial_lateral!r}, duration={r.duration!r}, "
        f"creep_model={r.creep_model!r}, kinematics={r.kinematics!r}, flange={r.flange!r}, "
        f"sample_rate={r.sample_rate!r}, settle_fraction={spec.settle_fraction!r}, "
        f"windows={spec.windows!r}, relative_tolerance={spec.relative_tolerance!r}, "
        f"floor={spec.floor!r}, fastsim_grid={r.fastsim_grid!r}, dt={r.dt!r}, "
        f"max_duration={spec.max_duration!r})"
    )
    default = RunConfig(speed=r.speed)
    for name in ("initial_yaw", "integrator"):
        if getattr(r, name) != getattr(default, name):
            text += f"{name}={getattr(r, name)!r}"
    return text


def _float_out(x: float) -> float | str:
    x = float(x)
    return x if math.isfinite(x) else repr(x)  # "nan", "inf", "-inf": strict JSON


def _float_in(x: float | str) -> float:
    return float(x)


def outcome_to_record(outcome: RunOutcome) -> dict[str, Any]:
    """A JSON-ready dict holding every field of ``outcome`` (exact round trip)."""
    o = outcome
    return {
        "speed": _float_out(o.speed),
        "branch": o.branch.value,
        "initial_lateral": _float_out(o.initial_lateral),
        "status": o.status,
        "kind": None if o.kind is None else o.kind.value,
        "hunting": bool(o.hunting),
        "amplitude": _float_out(o.amplitude),
        "frequency": None if o.frequency is None else _float_out(o.frequency),
        "envelope": [_float_out(e) for e in o.envelope],
        "max_lateral": _float_out(o.max_lateral),
        "max_lateral_speed": _float_out(o.max_lateral_speed),
        "max_normal_sum": _float_out(o.max_normal_sum),
        "message": o.message,
        "steps": int(o.steps),
        "duration": _float_out(o.duration),
        "wall_time": _float_out(o.wall_time),
    }


def outcome_from_record(record: dict[str, Any]) -> RunOutcome:
    """Inverse of ``outcome_to_record`` (KeyError / ValueError on a malformed record)."""
    r = record
    return RunOutcome(
        speed=_float_in(r["speed"]),
        branch=Branch(r["branch"]),
        initial_lateral=_float_in(r["initial_lateral"]),
        status=str(r["status"]),
        kind=None if r["kind"] is None else OscillationKind(r["kind"]),
        hunting=bool(r["hunting"]),
        amplitude=_float_in(r["amplitude"]),
        frequency=None if r["frequency"] is None else _float_in(r["frequency"]),
        envelope=tuple(_float_in(e) for e in r["envelope"]),
        max_lateral=_float_in(r["max_lateral"]),
        max_lateral_speed=_float_in(r["max_lateral_speed"]),
        max_normal_sum=_float_in(r["max_normal_sum"]),
        message=str(r["message"]),
        steps=int(r["steps"]),
        duration=_float_in(r["duration"]),
        wall_time=_float_in(r["wall_time"]),
    )
