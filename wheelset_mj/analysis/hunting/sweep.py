"""The speed sweep: two runs per grid speed, grouped into points, with the nonlinear critical
speed.

At each speed V [m/s] of a grid, two runs (``wheelset_mj.analysis.hunting.runs``): a small
initial lateral disturbance (``SMALL_DISTURBANCE``, 0.5 mm: probes the stability of centred
running) and a large one (1.5 x the flange clearance by default: lands on a large limit cycle
if one exists). The critical speed and its bracket: ``critical.sweep_critical``.

With a ``ResultsFile`` every run is written as it finishes and the runs already in the file
are not run again (``--resume``); a run that failed twice is kept as a failed point and the
sweep goes on (``wheelset_mj.analysis.hunting.parallel``).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from wheelset_mj.analysis.hunting.critical import NonlinearCritical, sweep_critical
from wheelset_mj.analysis.hunting.parallel import SweepInterrupted, map_runs
from wheelset_mj.analysis.hunting.results import ResultsFile
from wheelset_mj.analysis.hunting.runs import (
    LARGE_DISTURBANCE_FACTOR,
    RUN_FIELDS,
    SMALL_DISTURBANCE,
    Branch,
    RunOutcome,
    RunSpec,
    spec_key,
    sweep_run,
)
from wheelset_mj.analysis.signals import OscillationKind
from wheelset_mj.config.params import Params

__all__ = [
    "SweepPoint",
    "points_from_outcomes",
    "run_specs",
    "subcritical_speeds",
    "sweep",
    "sweep_cases",
    "sweep_specs",
]


@dataclass(frozen=True)
class SweepPoint:
    """Both branches at one speed."""

    speed: float  # V [m/s]
    small: RunOutcome | None
    large: RunOutcome | None

    @property
    def hunting(self) -> bool:
        return any(o is not None and o.hunting for o in (self.small, self.large))

    @property
    def failed(self) -> bool:
        """A run of this point gave no verdict (its process died or it raised, twice)."""
        return any(o is not None and o.failed for o in (self.small, self.large))

    @property
    def frequency(self) -> float | None:
        """Of the hunting branch (the large one first), else None [Hz]."""
        for o in (self.large, self.small):
            if o is not None and o.hunting and o.frequency is not None:
                return o.frequency
        return None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready, SI; a failed run also carries its ``message``."""

        def amp(o: RunOutcome | None) -> float | None:
            return None if o is None else o.amplitude

        def run(o: RunOutcome | None) -> dict[str, Any] | None:
            if o is None:
                return None
            out = {
                "initial_lateral": o.initial_lateral,
                "status": o.status,
                "kind": None if o.kind is None else o.kind.value,
                "hunting": o.hunting,
                "amplitude": o.amplitude,
                "frequency": o.frequency,
                "envelope": list(o.envelope),
                "max_lateral": o.max_lateral,
                "max_lateral_speed": o.max_lateral_speed,
                "max_normal_sum": o.max_normal_sum,
                "duration": o.duration,
            }
            if o.failed:
                out["message"] = o.message
            return out

        return {
            "speed": self.speed,
            "amplitude_small": amp(self.small),
            "amplitude_large": amp(self.large),
            "frequency": self.frequency,
            "hunting": self.hunting,
            "small": run(self.small),
            "large": run(self.large),
        }


def sweep_specs(
    params: Params,
    speeds: Sequence[float],
    creep_model: str = "fastsim",
    kinematics: str = "exact",
    flange: bool = True,
    small: float = SMALL_DISTURBANCE,
    large: float | None = None,
    **spec_options: Any,
) -> list[RunSpec]:
    """Two specs (small, large initial lateral v0 [m]) per speed [m/s]; ``large`` defaults to
    1.5 x the flange clearance. ``spec_options``: further fields of the run configuration
    (``RunConfig``: duration, dt, ...) or of the ``RunSpec`` (vehicle, max_duration, ...)."""
    v_large = LARGE_DISTURBANCE_FACTOR * params.flange.clearance if large is None else large
    settings = {k: v for k, v in spec_options.items() if k in RUN_FIELDS}
    options = {k: v for k, v in spec_options.items() if k not in RUN_FIELDS}
    specs = []
    for v in speeds:
        for branch, v0 in ((Branch.SMALL, small), (Branch.LARGE, v_large)):
            run = sweep_run(
                v, v0, creep_model=creep_model, kinematics=kinematics, flange=flange, **settings
            )
            specs.append(RunSpec(params=params, run=run, branch=branch, **options))
    return specs


def points_from_outcomes(outcomes: Sequence[RunOutcome]) -> tuple[SweepPoint, ...]:
    """Group outcomes by speed into ``SweepPoint``s, sorted by speed."""
    by_speed: dict[float, dict[Branch, RunOutcome]] = {}
    for o in outcomes:
        by_speed.setdefault(o.speed, {})[o.branch] = o
    return tuple(
        SweepPoint(v, runs.get(Branch.SMALL), runs.get(Branch.LARGE))
        for v, runs in sorted(by_speed.items())
    )


def run_specs(
    specs: Sequence[RunSpec],
    jobs: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    results: ResultsFile | None = None,
    threads: int | None = None,
) -> list[RunOutcome]:
    """``map_runs`` with a results file: the runs finished in it are taken as they are, the
    others are run and written as they finish. Sorted by (speed, branch). Ctrl-C raises
    ``SweepInterrupted`` counting every finished run of ``specs`` (the file's included)."""
    specs = list(specs)
    known = [results.finished(s) for s in specs] if results is not None else [None] * len(specs)
    kept = [o for o in known if o is not None]
    todo = [s for s, o in zip(specs, known, strict=True) if o is None]
    total = len(specs)

    def shifted(done: int, _: int) -> None:
        if progress is not None:
            progress(len(kept) + done, total)

    if kept and progress is not None:
        progress(len(kept), total)
    try:
        new = map_runs(
            todo,
            jobs=jobs,
            scheduler=scheduler,
            progress=shifted,
            on_outcome=None if results is None else results.write,
            threads=threads,
        )
    except SweepInterrupted as exc:
        raise SweepInterrupted(len(kept) + exc.finished, total) from None
    return sorted([*kept, *new], key=lambda o: o.sort_key)


def sweep(
    params: Params,
    speeds: Sequence[float],
    creep_model: str = "fastsim",
    kinematics: str = "exact",
    flange: bool = True,
    small: float = SMALL_DISTURBANCE,
    large: float | None = None,
    jobs: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    results: ResultsFile | None = None,
    threads: int | None = None,
    **spec_options: Any,
) -> tuple[tuple[SweepPoint, ...], NonlinearCritical]:
    """The speed sweep with both branches; returns the points and the nonlinear critical speed.
    ``results``: write each run there as it finishes and skip the runs already in it."""
    specs = sweep_specs(
        params, speeds, creep_model, kinematics, flange, small, large, **spec_options
    )
    outcomes = run_specs(specs, jobs, scheduler, progress, results, threads)
    points = points_from_outcomes(outcomes)
    return points, sweep_critical(points)


def subcritical_speeds(
    points: Sequence[SweepPoint], linear_critical: float | None
) -> tuple[float, ...]:
    """Grid speeds [m/s] below ``linear_critical`` (all of them if None) with a large-branch
    limit cycle and a decayed small branch: a stable flange limit cycle coexisting with the
    stable centred state, the hard (subcritical) loss of stability."""
    top = math.inf if linear_critical is None else linear_critical
    return tuple(
        p.speed
        for p in points
        if p.speed < top
        and p.large is not None
        and p.large.kind is OscillationKind.LIMIT_CYCLE
        and p.small is not None
        and p.small.kind is OscillationKind.DECAYED
    )


def sweep_cases(
    cases: Sequence[Sequence[RunSpec]],
    jobs: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[list[tuple[tuple[SweepPoint, ...], NonlinearCritical]], float]:
    """Several sweeps (each a list of specs, e.g. several supports or kinematics of one
    vehicle) in ONE map over ``jobs`` local processes (the workers are spawned once for all):
    per case its points and nonlinear critical speed, in order, and the map's wall time [s].
    ``progress(done, total)`` counts the runs of all cases."""
    owner: dict[str, int] = {}
    for k, specs in enumerate(cases):
        for s in specs:
            owner[spec_key(s)] = k
    outcomes: list[list[RunOutcome]] = [[] for _ in cases]

    def keep(spec: RunSpec, outcome: RunOutcome) -> None:
        outcomes[owner[spec_key(spec)]].append(outcome)

    start = time.perf_counter()
    every = [s for specs in cases for s in specs]
    if every:
        map_runs(every, jobs=jobs, progress=progress, on_outcome=keep)
    seconds = time.perf_counter() - start
    out = []
    for runs in outcomes:
        points = points_from_outcomes(runs)
        out.append((points, sweep_critical(points)))
    return out, seconds
