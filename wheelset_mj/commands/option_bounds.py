"""Physical ranges of the command-line options of ``patch``, ``creep-curve`` and ``geometry``:
a value outside is a one-line ``ScenarioError`` naming the option, the
valid range and the reason, raised before anything is computed.

Ranges and why:

- ``--grid NX NY`` (FASTSIM and its variants): NX x NY <= ``MAX_FASTSIM_CELLS`` = 1e6 cells.
  FASTSIM is O(NX NY) per call (measured: 0.04 ms at 20 x 20, 36 ms at 1000 x 1000) and its
  error falls as 1/NX (measured at the paper's Table 3 creepages: 20 x 20 is within 0.13 % of
  mu N of the 1000 x 1000 forces, 100 x 100 within 0.03 %); 1e5 x 1e5 ran for minutes.
- ``--grid`` with ``--creep-model exact``: NX x NY <= ``MAX_EXACT_CELLS`` = 1600 (40 x 40). Kalker's
  exact solver is a dense solve over 2 NX NY unknowns, O((NX NY)^3): measured 0.26 s at
  20 x 20, 1.25 s at 30 x 30, 4.2 s at 40 x 40 per call (more than 25 s at 60 x 60), and
  ``creep-curve`` calls it once per point.
- ``--creepage VX VY SPIN``: |VX|, |VY| <= ``MAX_CREEPAGE`` = 1 (the creepages are slip velocity
  over rolling speed: 1 is a locked wheel, beyond is gross sliding where every law is mu N and
  the linear law meaningless), |SPIN| <= ``MAX_SPIN`` = 1000 1/m (a 1 mm wheel at a 90 degree
  contact angle; the dimensionless spin SPIN sqrt(ab) is then about 5, full sliding).
  ``1e300`` printed NaN forces (table law), a traceback (exact) or 1e306 N (linear).
- ``--normal-load N``: N <= ``MAX_NORMAL_LOAD`` = 1e7 N (1000 t on one wheel; the heaviest
  axle loads, about 40 t, are 0.2 MN per wheel); 1e300 overflowed in Hertz's formulas.
- ``geometry --lateral V`` and ``--longitudinal U``: |V|, |U| <= ``flange.derailment_displacement``
  (0.03 m in the shipped sets): the flange's range, beyond which a run stops as "derailed"
  (``wheelset_mj.sim.limits``); at 1 m the dicone geometry printed a rolling radius of a wheel
  that is off the rail.
- ``geometry --yaw PSI``: |PSI| <= ``MAX_INITIAL_YAW`` = 0.1 rad, the simulation's bound on the
  initial yaw (``wheelset_mj.config.scenario``; service angles of attack are below 0.02 rad,
  and the contact search stops converging near 2 rad).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from wheelset_mj.config.scenario import MAX_INITIAL_YAW
from wheelset_mj.errors import ScenarioError

MAX_FASTSIM_CELLS = 1_000_000  # NX x NY of FASTSIM: 36 ms per call at 1000 x 1000
MAX_EXACT_CELLS = 1600  # NX x NY of Kalker's exact solver: 4.2 s per call at 40 x 40
MAX_CREEPAGE = 1.0  # |vx|, |vy| [-]: a locked wheel; gross sliding beyond
MAX_SPIN = 1000.0  # |spin| [1/m]: phi sqrt(ab) ~ 5 at a 5 mm patch, full sliding
MAX_NORMAL_LOAD = 1.0e7  # [N]: 1000 t on one wheel (40 t axles: 0.2 MN per wheel)


def check_grid(model: str, grid: Sequence[int]) -> tuple[int, int]:
    """``--grid NX NY`` within the cell budget of ``model`` (module docstring)."""
    nx, ny = int(grid[0]), int(grid[1])
    exact = model == "exact"
    limit = MAX_EXACT_CELLS if exact else MAX_FASTSIM_CELLS
    if nx >= 1 and ny >= 1 and nx * ny > limit:
        reason = (
            "the exact solver's dense solve grows as (NX NY)^3: 4.2 s per call at 40 x 40"
            if exact
            else "FASTSIM's time and memory grow as NX NY: 36 ms per call at 1000 x 1000, and it "
            "converges as 1/NX (20 x 20 is within 0.13 % of mu N of 1000 x 1000)"
        )
        raise ScenarioError(
            f"--grid {nx} {ny} asks for {nx * ny} cells; at most {limit} with --creep-model "
            f"{model} ({reason}); lower NX NY"
        )
    return nx, ny


def check_creepages(vx: float, vy: float, spin: float) -> None:
    """``--creepage VX VY SPIN`` (finite, checked before) within the physical range."""
    for name, value in (("VX", vx), ("VY", vy)):
        if abs(value) > MAX_CREEPAGE:
            raise ScenarioError(
                f"--creepage {name} = {value:g} is beyond +-{MAX_CREEPAGE:g}: a creepage is slip "
                "velocity over rolling speed (1: a locked wheel; beyond, gross sliding at mu N "
                "for every saturating law); use |VX|, |VY| <= 1"
            )
    if abs(spin) > MAX_SPIN:
        raise ScenarioError(
            f"--creepage SPIN = {spin:g} 1/m is beyond +-{MAX_SPIN:g} 1/m (spin times the patch "
            "size ~5: full sliding; the reference wheel's nominal spin is 0.076 1/m); lower SPIN"
        )


def check_normal_load(normal_load: float | None) -> None:
    """``--normal-load N`` (None: the parameter set's static load) at most ``MAX_NORMAL_LOAD``."""
    if normal_load is not None and math.isfinite(normal_load) and normal_load > MAX_NORMAL_LOAD:
        raise ScenarioError(
            f"--normal-load = {normal_load:g} N is above {MAX_NORMAL_LOAD:g} N (1000 t on one "
            "wheel; the heaviest axles, ~40 t, put 0.2 MN on a wheel); lower it"
        )


def check_pose(params: Any, lateral: float, yaw: float, longitudinal: float) -> None:
    """``geometry --lateral/--longitudinal/--yaw`` within the flange's range and the yaw bound
    (non-finite values are left to the geometry's own one-line check)."""
    limit = float(params.flange.derailment_displacement)
    for option, value in (("--lateral", lateral), ("--longitudinal", longitudinal)):
        if math.isfinite(value) and abs(value) > limit:
            raise ScenarioError(
                f"{option} = {value:g} m is beyond flange.derailment_displacement = {limit:g} m "
                "(the flange's range: a run stops as derailed there, the wheel is off the "
                f"rail); use |{option}| <= {limit:g} m"
            )
    if math.isfinite(yaw) and abs(yaw) > MAX_INITIAL_YAW:
        raise ScenarioError(
            f"--yaw = {yaw:g} rad is beyond +-{MAX_INITIAL_YAW:g} rad (the simulation's initial "
            "yaw bound; service angles of attack are below 0.02 rad); lower --yaw"
        )


__all__ = [
    "MAX_CREEPAGE",
    "MAX_EXACT_CELLS",
    "MAX_FASTSIM_CELLS",
    "MAX_NORMAL_LOAD",
    "MAX_SPIN",
    "check_creepages",
    "check_grid",
    "check_normal_load",
    "check_pose",
]
