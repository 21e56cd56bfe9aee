"""Nonlinear hunting with real profiles (a parameter set with ``[profiles]``): the bifurcation
analysis of ``wheelset_mj.analysis.hunting`` run on the profile simulation, with the two
things that the dicone's analysis takes from its flange spring and its closed forms replaced
by the profile set's own:

- the **flange clearance** c [m]: the smallest lateral displacement v >= 0 on the constraint
  manifold (yaw 0, ``profile_geometry.geometry_table``, every ``FLANGE_STEP``) at which the
  primary contact of the leading (left, for v > 0) wheel has a contact angle above
  ``FLANGE_CONTACT_ANGLE`` (the S1002 flange flank is at 70 deg = 1.22 rad, its tread and
  root below 0.45 rad on UIC60 1:40: tests/wheelset_mj/analysis/test_profile_hunting.py). The large
  branch of the sweep and the ramp start on the flange, at the first grid lateral >= c whose
  rigid pose the simulation's start (``constrained_pose`` from the centred guess) finds
  (``flange_start_lateral``; right at the jump that Newton start can fail). The dicone's
  start, 1.5 c, lies beyond the flange, where the profiles have no rigid pose;
- the **linear critical speed** for reference: the any-model linearisation about the centred
  pose with the profile pairs and linear creep (``profile_dynamics.any_model_critical``) on
  ``LINEAR_SPEEDS``, named in ``linear_method``.

The flange contact comes from the profiles (no flange spring), so it cannot be switched off.
SI units: speeds V [m/s], lateral v (y left) [m].
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

import numpy as np

from contact_plugin import profile_constrained_pose as constrained_pose
from wheelset_mj.analysis.hunting.analysis import (
    BifurcationResult,
    Method,
    analyse,
    parse_method,
    speed_grid,
)
from wheelset_mj.analysis.hunting.ramp import DEFAULT_RAMP_RATE
from wheelset_mj.analysis.hunting.results import ResultsFile
from wheelset_mj.analysis.hunting.runs import DEFAULT_DURATION
from wheelset_mj.analysis.profile_dynamics import any_model_critical
from wheelset_mj.analysis.profile_geometry import geometry_table, profile_setup
from wheelset_mj.config.params import Params
from wheelset_mj.errors import NumericalError, ScenarioError

__all__ = [
    "FLANGE_CONTACT_ANGLE",
    "LINEAR_METHOD",
    "LINEAR_SPEEDS",
    "analyse_profiles",
    "flange_contact_lateral",
    "flange_start_lateral",
]

FLANGE_CONTACT_ANGLE = 0.7  # [rad], a primary contact steeper than this is on the flange
FLANGE_STEP = 2.5e-4  # [m], lateral step of the flange search (its resolution)
FLANGE_SEARCH = 0.012  # [m], the flange search ends here
LINEAR_SPEEDS = np.arange(5.0, 150.1, 5.0)  # [m/s], grid of the linear critical speed
LINEAR_METHOD = "any-model (profile pairs, linear creep, centred pose)"


def _flange_grid(params: Params) -> tuple[np.ndarray, int]:
    """The search grid [m] and the index of its first flange contact (module docstring)."""
    lateral = np.arange(0.0, FLANGE_SEARCH + 0.5 * FLANGE_STEP, FLANGE_STEP)
    table = geometry_table(profile_setup(params), lateral)
    on_flange = np.flatnonzero(table.angle_left > FLANGE_CONTACT_ANGLE)
    if on_flange.size == 0:
        raise NumericalError(
            f"{params.source}: no flange contact (contact angle > {FLANGE_CONTACT_ANGLE:g} rad) "
            f"within {FLANGE_SEARCH * 1e3:g} mm of the centre; check the profiles and gauge"
        )
    return lateral, int(on_flange[0])


def flange_contact_lateral(params: Params) -> float:
    """The flange clearance c [m] of the profile set on its support, to ``FLANGE_STEP``
    (module docstring); ``NumericalError`` if no flange contact lies within ``FLANGE_SEARCH``."""
    lateral, first = _flange_grid(params)
    return float(lateral[first])


def flange_start_lateral(params: Params) -> float:
    """The large branch's initial lateral v0 [m]: the first grid lateral >= c whose rigid pose
    ``constrained_pose`` finds from the centred guess, as the simulation's start does."""
    lateral, first = _flange_grid(params)
    setup = profile_setup(params)
    tab = setup.pack()
    for v in lateral[first:]:
        try:
            constrained_pose(setup, float(v), 0.0, tab=tab)
        except NumericalError:
            continue
        return float(v)
    raise NumericalError(
        f"{params.source}: no rigid pose on the flange within {FLANGE_SEARCH * 1e3:g} mm"
    )


def analyse_profiles(
    params: Params,
    speeds: Sequence[float],
    method: Method | str = Method.SWEEP,
    creep_model: str = "fastsim",
    jobs: int | None = None,
    scheduler: str | None = None,
    duration: float = DEFAULT_DURATION,
    rate: float = DEFAULT_RAMP_RATE,
    progress: Callable[[int, int], None] | None = None,
    results: ResultsFile | None = None,
    threads: int | None = None,
    integrator: str = "implicitfast",
) -> BifurcationResult:
    """``hunting.analyse`` for a profile set on ``params.support.kind`` (module docstring):
    the sweep over ``speeds`` [m/s] (small branch and the large one from the flange) or the
    ramp from max(speeds) down to min(speeds), and the any-model linear critical speed.
    ``kinematics`` of the result is ``"profiles"``; ``flange`` is True (geometric)."""
    if params.profiles is None:
        raise ScenarioError(f"{params.source}: no [profiles] section; use hunting.analyse")
    meth = method if isinstance(method, Method) else parse_method(method)
    grid = speed_grid(speeds)  # the input checked before the flange search and linear model
    clearance = flange_contact_lateral(params)
    start = flange_start_lateral(params)
    linear = any_model_critical(params, LINEAR_SPEEDS)
    result = analyse(
        params,
        grid,
        meth,
        creep_model,
        "exact",
        True,
        jobs=jobs,
        scheduler=scheduler,
        duration=duration,
        rate=rate,
        progress=progress,
        results=results,
        threads=threads,
        large=start,
        linear=(linear.speed, linear.reason),
        integrator=integrator,
    )
    return dataclasses.replace(result, kinematics="profiles", flange_clearance=clearance)
