"""The report's studies computed side by side on worker processes, each kept as it finishes.

A study (``Study``: one section's record) is a deterministic function of its inputs
(``study_cache``), computed whole in one process, so where it is computed changes none of its
numbers. ``compute_studies`` maps the studies over ``jobs`` local worker processes with the
sweeps' own pool (``wheelset_mj.analysis.hunting.parallel.process_map``: forked from a parent
with one thread, else spawned; each worker fed one study at a time, a dead one replaced), the
most expensive first (the former run's wall time of each study, else its ``cost``), so that the
last one to finish is a short one. A study that maps runs over processes of its own (the bogie's
and the bifurcation sweeps) runs them one after another inside its worker: the workers already
occupy the cores, and a worker cannot start processes of its own. ``jobs=1`` computes every
study in this process, one after another, as the report did before (the sweeps then use their
own processes).

Each finished study is kept at once (``StudyCache.keep``) by this process, so a report that is
stopped keeps every study finished before the stop. Faults:

- a study that raised, or whose worker died, is a ``StudyFailure`` (its name and the error in
  one line), not retried (a deterministic study raises again; the next report computes it
  again); the other studies go on;
- an input error (``ContactInputError``, ``ParameterError``, ``ScenarioError``: every study would
  refuse the same parameter set) stops the map and is raised;
- a stop signal (Ctrl-C, SIGTERM, SIGHUP) kills the workers at once, logs how many studies were
  finished and kept, and raises the ``KeyboardInterrupt`` (``wheelset_mj.cli``: exit 128 +
  the signal). A study computed in this process that a stop signal cut short (a simulation
  ends "interrupted") is not kept.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from wheelset_mj.output.report.study_cache import StudyCache
from wheelset_mj.sim import signals

Progress = Callable[[str], None] | None

__all__ = ["Study", "StudyFailure", "compute_studies", "default_workers"]


@dataclass(frozen=True)
class Study:
    """One study: ``compute(*args)`` (``compute(*args, progress)`` when ``progress``) returns
    its record; ``key``: everything the record depends on besides the code (the cache key,
    ``StudyCache``); ``cost``: its wall time on a quiet machine [s], the order in which the
    pool starts the studies when no former run timed them. ``compute`` must be a module-level
    function (and ``args`` picklable) when the workers are spawned rather than forked."""

    name: str
    key: Any
    compute: Callable[..., Any]
    args: tuple[Any, ...] = ()
    progress: bool = False
    cost: float = 0.0

    def run(self, progress: Progress) -> Any:
        """The record."""
        if self.progress:
            return self.compute(*self.args, progress)
        return self.compute(*self.args)


@dataclass(frozen=True)
class StudyFailure:
    """A study that gave no record: its worker died or it raised (``message``, one line)."""

    name: str
    message: str


def default_workers() -> int:
    """The worker processes of a report: one per core available to this process."""
    from wheelset_mj.analysis.hunting.parallel import default_jobs  # imports scipy: only

    return default_jobs()  # when a study is computed


def _timed(studies: Sequence[Study], progress: Progress, index: int) -> tuple[Any, float]:
    """Study ``index``'s record and its wall time [s] (in a worker, or in this process)."""
    start = time.perf_counter()
    record = studies[index].run(progress)
    stopped = signals.received()
    if stopped is not None:  # a run it made stopped as "interrupted": not a record to keep
        raise signals.Interrupted(stopped)
    return record, time.perf_counter() - start


def compute_studies(
    studies: Sequence[Study],
    cache: StudyCache,
    jobs: int = 1,
    progress: Progress = None,
    estimates: dict[str, float] | None = None,
    on_record: Callable[[str, Any], None] | None = None,
) -> dict[str, Any]:
    """{study name: record, or ``StudyFailure``} of every study, computed on ``jobs`` worker
    processes (1: in this process), each kept in ``cache`` as it finishes (module docstring)
    and handed to ``on_record(name, record or StudyFailure)`` then (while the workers go on
    with the next studies). ``estimates``: {name: wall time [s]} of a former run, the order
    and the time left."""
    if not studies:
        return {}
    from wheelset_mj.analysis.hunting.parallel import TaskFailure, process_map  # scipy: only

    known = estimates or {}

    def cost(s: Study) -> float:
        return known.get(s.name, s.cost)

    order = sorted(studies, key=cost, reverse=True)  # stable: equal costs keep the report's order
    total = len(order)
    out: dict[str, Any] = {}
    workers = max(1, min(jobs, total))

    def done(index: int, result: tuple[Any, float] | TaskFailure) -> None:
        study = order[index]
        if isinstance(result, TaskFailure):
            out[study.name] = StudyFailure(study.name, result.message)
            said = f"FAILED ({result.message})"
        else:
            record, seconds = result
            cache.keep(study.name, study.key, record, seconds)
            out[study.name] = record
            said = f"computed in {seconds:.1f} s"
        left = sum(cost(s) for s in order if s.name not in out) / workers
        estimate = f", about {left:.0f} s left" if left > 0.5 and len(out) < total else ""
        _log(f"compare: [{len(out)}/{total}] {study.name}: {said}{estimate}", progress)
        if on_record is not None:
            on_record(study.name, out[study.name])

    if total:
        _log(
            f"compare: computing {total} stud{'ies' if total > 1 else 'y'} on {workers} "
            f"process{'es' if workers > 1 else ''}, the longest first",
            progress,
        )
    run = functools.partial(_timed, order, progress)
    try:
        process_map(run, range(total), workers, done, retries=0)
    except KeyboardInterrupt:
        _log(
            f"compare: stopped: {len(out)} of {total} studies finished and kept in "
            f"{cache.folder}; the next report reuses them",
            progress,
        )
        raise
    return out


def _log(message: str, progress: Progress) -> None:
    if progress is not None:
        progress(message)
