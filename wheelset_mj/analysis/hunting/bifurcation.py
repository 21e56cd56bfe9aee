"""Nonlinear hunting: limit cycles, bifurcation diagrams and the nonlinear critical speed
(this module gathers the public API of ``wheelset_mj.analysis.hunting``'s modules).

The linear critical speed (``wheelset_mj.analysis.stability.sweep``) is where centred running
loses stability. With creep saturation and flange contact hunting can persist below it when the
Hopf bifurcation is subcritical (a large limit cycle coexists with stable centred running).
The two methods used in the field, both built on ``wheelset_mj.sim.simulation``:

- **sweep** (``sweep``): at each speed of a grid, a run from a small and one from a large
  initial lateral disturbance, each classified over its settled part (``runs``); the nonlinear
  critical speed is the lowest grid speed at which a run hunts, bracketed from below by the
  highest grid speed under it at which both return to centre (``critical``);
- **ramp** (``ramp``): one run on the large limit cycle with the speed lowered within it;
  the critical speed is where hunting dies out.

Runs are independent and deterministic, mapped over local processes or a dask.distributed
cluster, surviving dead workers and Ctrl-C (``parallel``), and written as they finish to a
results file that a later sweep resumes from (``results``). ``analysis.analyse`` is the
whole analysis of one support. Frames and units as everywhere: SI, v lateral (y left) [m],
speeds V [m/s].
"""

from __future__ import annotations

from wheelset_mj.analysis.hunting.analysis import (
    BifurcationResult,
    Method,
    analyse,
    parse_method,
)
from wheelset_mj.analysis.hunting.critical import (
    LINEAR_SEARCH_TOP,
    NonlinearCritical,
    flange_amplitude_bound,
    linear_critical_speed,
    sweep_critical,
)
from wheelset_mj.analysis.hunting.parallel import (
    SweepInterrupted,
    default_jobs,
    map_runs,
    process_map,
)
from wheelset_mj.analysis.hunting.ramp import DEFAULT_RAMP_RATE, RampResult, ramp
from wheelset_mj.analysis.hunting.results import ResultsFile
from wheelset_mj.analysis.hunting.runs import (
    DEFAULT_DURATION,
    DEFAULT_SAMPLE_RATE,
    DEFAULT_SETTLE_FRACTION,
    FAILED,
    LARGE_DISTURBANCE_FACTOR,
    SMALL_DISTURBANCE,
    UNSETTLED,
    Branch,
    RunInterrupted,
    RunOutcome,
    RunSpec,
    run_one,
    sweep_run,
)
from wheelset_mj.analysis.hunting.sweep import (
    SweepPoint,
    points_from_outcomes,
    run_specs,
    sweep,
    sweep_specs,
)

__all__ = [
    "BifurcationResult",
    "Branch",
    "DEFAULT_DURATION",
    "DEFAULT_RAMP_RATE",
    "DEFAULT_SAMPLE_RATE",
    "DEFAULT_SETTLE_FRACTION",
    "FAILED",
    "LARGE_DISTURBANCE_FACTOR",
    "LINEAR_SEARCH_TOP",
    "Method",
    "NonlinearCritical",
    "RampResult",
    "ResultsFile",
    "RunInterrupted",
    "RunOutcome",
    "RunSpec",
    "sweep_run",
    "SMALL_DISTURBANCE",
    "SweepInterrupted",
    "SweepPoint",
    "UNSETTLED",
    "analyse",
    "default_jobs",
    "flange_amplitude_bound",
    "linear_critical_speed",
    "map_runs",
    "parse_method",
    "points_from_outcomes",
    "process_map",
    "ramp",
    "run_one",
    "run_specs",
    "sweep",
    "sweep_critical",
    "sweep_specs",
]
