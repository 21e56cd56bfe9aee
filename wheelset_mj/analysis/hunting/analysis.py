"""The whole bifurcation analysis of one support: a sweep or a ramp over a speed grid, with
the linear critical speed for reference (what ``wheelset-mj bifurcation`` reports).

SI units: speeds V [m/s], amplitudes [m], frequencies [Hz].
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import Enum
from typing import Any

from wheelset_mj.analysis.hunting.critical import NonlinearCritical, linear_critical_speed
from wheelset_mj.analysis.hunting.ramp import DEFAULT_RAMP_RATE, RampResult, ramp
from wheelset_mj.analysis.hunting.results import ResultsFile
from wheelset_mj.analysis.hunting.runs import DEFAULT_DURATION
from wheelset_mj.analysis.hunting.sweep import SweepPoint, subcritical_speeds, sweep
from wheelset_mj.config.params import Params
from wheelset_mj.errors import ScenarioError
from wheelset_mj.vehicles.data import VehicleData

__all__ = [
    "BifurcationResult",
    "Method",
    "analyse",
    "parse_method",
    "speed_grid",
]


class Method(Enum):
    """How the nonlinear critical speed is found."""

    SWEEP = "sweep"
    RAMP = "ramp"


@dataclass(frozen=True)
class BifurcationResult:
    """Everything ``wheelset-mj bifurcation`` reports for one support."""

    support: str
    kinematics: str
    creep_model: str
    method: Method
    flange: bool
    speeds: tuple[float, ...]  # the grid [m/s]
    points: tuple[SweepPoint, ...]  # sweep: both branches; ramp: large branch from the ramp
    nonlinear: NonlinearCritical
    linear_critical_speed: float | None  # [m/s]
    linear_reason: str
    flange_clearance: float  # [m]
    ramp: RampResult | None = None
    ramp_points: tuple[tuple[float, float, float | None], ...] = ()  # (V, amplitude, f)
    vehicle: str = "wheelset"  # the vehicle's name

    @property
    def subcritical_speeds(self) -> tuple[float, ...]:
        """Grid speeds [m/s] below the linear critical speed with a large-branch limit cycle
        and a decayed small branch: the hard loss of stability (``sweep.subcritical_speeds``)."""
        return subcritical_speeds(self.points, self.linear_critical_speed)

    @property
    def hunts_above_linear(self) -> bool | None:
        """Every run above the linear critical speed hunts (None: no such run; failed runs
        are left out)."""
        if self.linear_critical_speed is None:
            return None
        runs = [
            o
            for p in self.points
            if p.speed > self.linear_critical_speed
            for o in (p.small, p.large)
            if o is not None and not o.failed
        ]
        return all(o.hunting for o in runs) if runs else None

    @property
    def failed_runs(self) -> int:
        """Runs that gave no verdict (their process died or they raised, twice)."""
        return sum(1 for p in self.points for o in (p.small, p.large) if o is not None and o.failed)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready, SI units."""
        if self.method is Method.RAMP:
            points = [
                {"speed": v, "amplitude_small": None, "amplitude_large": a, "frequency": f}
                for v, a, f in self.ramp_points
            ]
        else:
            points = [p.to_dict() for p in self.points]
        out: dict[str, Any] = {
            "vehicle": self.vehicle,
            "support": self.support,
            "kinematics": self.kinematics,
            "creep_model": self.creep_model,
            "method": self.method.value,
            "flange": self.flange,
            "nonlinear_critical_speed": self.nonlinear.speed,
            "nonlinear_critical_bracket": (
                None if self.nonlinear.bracket is None else list(self.nonlinear.bracket)
            ),
            "nonlinear_critical_estimate": (
                None
                if self.nonlinear.bracket is None
                else 0.5 * (self.nonlinear.bracket[0] + self.nonlinear.bracket[1])
            ),
            "nonlinear_critical_grid_step": (
                None
                if self.nonlinear.bracket is None
                else self.nonlinear.bracket[1] - self.nonlinear.bracket[0]
            ),
            "nonlinear_reason": self.nonlinear.reason,
            "linear_critical_speed": self.linear_critical_speed,
            "linear_reason": self.linear_reason,
            "hunts_above_linear": self.hunts_above_linear,
            "subcritical_speeds": list(self.subcritical_speeds),
            "hard_loss_of_stability": bool(self.subcritical_speeds),
            "flange_clearance": self.flange_clearance,
            "points": points,
        }
        if self.ramp is not None:
            r = self.ramp
            out["ramp"] = {
                "start_speed": r.start_speed,
                "end_speed": r.end_speed,
                "rate": r.rate,
                "hold": r.hold,
                "status": r.status,
                "start_amplitude": r.start_amplitude,
                "threshold": r.threshold,
            }
        return out


def analyse(
    params: Params,
    speeds: Sequence[float],
    method: Method | str = Method.SWEEP,
    creep_model: str = "fastsim",
    kinematics: str = "exact",
    flange: bool = True,
    jobs: int | None = None,
    scheduler: str | None = None,
    duration: float = DEFAULT_DURATION,
    rate: float = DEFAULT_RAMP_RATE,
    progress: Callable[[int, int], None] | None = None,
    results: ResultsFile | None = None,
    threads: int | None = None,
    *,
    large: float | None = None,
    linear: tuple[float | None, str] | None = None,
    vehicle: VehicleData | None = None,
    dt: float | None = None,
    integrator: str = "implicitfast",
) -> BifurcationResult:
    """Sweep or ramp over ``speeds`` [m/s] on ``params.support.kind``, with the linear critical
    speed for reference. The ramp runs from max(speeds) down to min(speeds). ``results``: the
    sweep's results file (``wheelset_mj.analysis.hunting.results``; unused by the ramp).
    ``large``: v0 [m] of the large branch and of the ramp (None: 1.5 x the flange clearance);
    ``linear``: the linear critical speed [m/s] (None if none) and its reason, found otherwise
    (None: ``critical.linear_critical_speed`` of ``kinematics``, the single wheelset's).
    ``vehicle``: the vehicle swept or ramped (``RunSpec.vehicle``; None: the single wheelset;
    with ``linear`` given); ``dt``: the runs' time step [s] (None: the default);
    ``integrator``: MuJoCo's integrator of the sweep's runs (``rk4``: no O(dt) bias of the
    growth near the critical speed, ``wheelset_mj.analysis.hunting.driven_critical``)."""
    meth = method if isinstance(method, Method) else parse_method(method)
    grid = speed_grid(speeds)
    if vehicle is not None and linear is None:
        raise ScenarioError(
            f"vehicle '{vehicle.name}': the bifurcation of a vehicle of several bodies needs "
            "its linear critical speed given (linear=, the any-model linearisation)"
        )
    v_lin, lin_reason = linear_critical_speed(params, kinematics) if linear is None else linear
    options: dict[str, Any] = {} if vehicle is None else {"vehicle": vehicle}
    if dt is not None:
        options["dt"] = dt
    if integrator != "implicitfast":  # the default stays out of the runs' keys
        options["integrator"] = integrator
    ramp_result = None
    ramp_points: tuple[tuple[float, float, float | None], ...] = ()
    if meth is Method.SWEEP:
        points, crit = sweep(
            params,
            grid,
            creep_model,
            kinematics,
            flange,
            large=large,
            jobs=jobs,
            scheduler=scheduler,
            progress=progress,
            results=results,
            threads=threads,
            duration=duration,
            **options,
        )
    else:
        if len(grid) < 2:
            raise ScenarioError("the ramp method needs LO < HI in --speeds")
        ramp_result = ramp(
            params, grid[-1], grid[0], creep_model, kinematics, flange, rate=rate,
            initial_lateral=large, vehicle=vehicle,
        )  # fmt: skip
        half = 0.5 * (grid[1] - grid[0])
        ramp_points = tuple((v, *ramp_result.amplitude_at(v, half)) for v in grid)
        points, crit = (), ramp_result.critical
    return BifurcationResult(
        support=params.support.kind.value,
        kinematics=kinematics,
        creep_model=creep_model,
        method=meth,
        flange=flange,
        speeds=grid,
        points=points,
        nonlinear=crit,
        linear_critical_speed=v_lin,
        linear_reason=lin_reason,
        flange_clearance=params.flange.clearance,
        ramp=ramp_result,
        ramp_points=ramp_points,
        vehicle="wheelset" if vehicle is None else vehicle.name,
    )


def speed_grid(speeds: Sequence[float]) -> tuple[float, ...]:
    """``speeds`` [m/s] sorted ascending; ``ScenarioError`` when there is none."""
    grid = tuple(sorted(float(v) for v in speeds))
    if not grid:
        raise ScenarioError("speeds must hold at least one speed [m/s]")
    return grid


def parse_method(value: str) -> Method:
    """``Method`` from its name; ``ScenarioError`` naming the choices otherwise."""
    try:
        return Method(value)
    except ValueError:
        valid = ", ".join(m.value for m in Method)
        raise ScenarioError(f"method = {value!r} is not one of: {valid}") from None
