"""Linear critical speed of the wheelset on a DRIVEN roller rig, with the roller and drive states.

The state is the any-model linearisation's (``wheelset_mj.analysis.stability.any_model``:
``mjd_transitionFD`` of the MuJoCo model with the native contact): x = (q, qdot) over the
wheelset's six dofs and the rig's roller hinges (``wheelset_mj.models.rig``): one hinge for a
``common_shaft`` rig, two for ``independent`` rollers. The ``ideal`` rig is today's prescribed
roller speed (the support is the world), the reference of every comparison.

The PI speed loop keeps no state of its own (``contact_plugin.component.pairs.DriveSlot``):
``tau = kp (w_ref - w) + ki (theta_ref(t) - theta)`` with the continuous reference angle
``theta_ref(t) = THETA_REF0 + w_ref (t - T0)``. The roller angle theta IS the loop's integrator
state, so the linearisation holds the loop in the roller rows,

    d(theta'')/d(theta) = -ki / J,    d(theta'')/d(theta') = -(kp + c_contact) / J,      (1)

J the shaft's inertia about its hinge (``RigParams.shaft_inertia``: rollers plus the motor's
armature), c_contact [N m s/rad] the creep damping the wheels put on the roller (the contact
depends on the roller's spin, not on its angle: a body of revolution). ``loop_rows`` reads (1)
off the Jacobian; the tests hold it equal to -ki/J and the kp part to -kp/J.

Settling. The rolling state is settled from the centred pose for ``settle_time`` [s] with the
model's own integrator, then the clock is restarted at t = 0 (``any_model.settle``, through
``contact_plugin.component.restart_clock``). A driven rig's loop references are
REBASED at that restart (``THETA_REF0 += w_ref (t - T0)``, ``T0 = 0``): without it the reference
angle would jump back by ``w_ref t`` and the motor would sit at its torque limit (no loop in the
linearisation, and a constant torque that is not the rolling equilibrium).

Expected physics (checked by the tests, numbers in ``critical_speeds``' records):

- ``common_shaft``: in the hunting mode the left and right longitudinal creep forces are
  antisymmetric, so their torques on ONE shaft cancel to first order: the shaft's spin decouples
  from the lateral motions and the critical speed equals the ideal rig's for any inertia;
- ``independent``: each roller takes its own wheel's longitudinal creep force, so the yaw of the
  wheelset drives the rollers' antisymmetric spin; the rollers give way to the creep force
  (lower effective longitudinal creep stiffness at hunting frequencies), which moves the
  critical speed; as J -> infinity the rollers turn at -V/r_r whatever the force and the result
  tends to the ideal rig's (the gap falls about as 1/J). Which way V_c moves depends on the
  speed loop's bandwidth against the hunting frequency (``loop_gain_speeds``): free-wheeling
  rollers raise it, a loop near the hunting frequency lowers it, a stiff loop tends to the ideal
  rig (the shipped rig: +1.25 %, -0.57 % at 4 Hz, -5e-5 at 64 Hz; hunting at 3.86 Hz).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wheelset_mj.analysis.stability.any_model import (
    AnyCriticalSpeed,
    RollingState,
    continuous_jacobian,
    critical_speed,
    reused_simulation,
    settle,
    wheelset_factory,
)
from wheelset_mj.config.params import Params, SupportKind
from wheelset_mj.config.rig import DriveKind, RigParams, parse_drive_kind
from wheelset_mj.dofs import Dof
from wheelset_mj.errors import ParameterError

__all__ = [
    "DEFAULT_DRIVES",
    "DEFAULT_INERTIA_FACTORS",
    "DrivenCritical",
    "DrivenCriticalTable",
    "LoopRows",
    "critical_speeds",
    "driven_factory",
    "loop_gain_speeds",
    "loop_rows",
    "rig_params",
]

DEFAULT_DRIVES = (DriveKind.IDEAL, DriveKind.COMMON_SHAFT, DriveKind.INDEPENDENT)
DEFAULT_INERTIA_FACTORS = (0.2, 1.0, 5.0)  # x the set's rig.roller_inertia [-]
DEFAULT_GAIN_FACTORS = (0.0, 0.25, 1.0, 4.0, 16.0)  # loop bandwidth x the set's [-]
GRID_FACTORS = (0.6, 0.85, 1.1, 1.4)  # speed grid, x the ideal rig's closed-form V_c [-]
SETTLE_TIME = 0.1  # [s], as any_model.wheelset_factory
LATERAL_DOFS = (int(Dof.LATERAL), int(Dof.YAW), int(Dof.ROLL))


@dataclass(frozen=True)
class DrivenCritical:
    """The linear critical speed of one drive at one roller inertia."""

    drive: DriveKind
    inertia_factor: float  # x the set's rig.roller_inertia [-] (1 for the ideal rig)
    roller_inertia: float  # J_r [kg m^2] per roller (inf for the ideal rig)
    shaft_inertia: float  # J about one hinge, rollers + motor [kg m^2] (inf for the ideal rig)
    loop_frequency: float  # sqrt(ki / J) / (2 pi) of the bare loop [Hz] (0 for the ideal rig)
    loop_damping: float  # kp / (2 sqrt(ki J)) of the bare loop [-] (0 for the ideal rig)
    speed: float | None  # V_c [m/s]
    frequency: float | None  # hunting frequency at V_c [Hz]
    reason: str  # why there is no V_c ("" when there is one)
    gain_factor: float = 1.0  # loop bandwidth x the set's (kp x g, ki x g^2; 0 free-wheeling)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (SI; inf written as None)."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, DriveKind):
                value = value.value
            elif isinstance(value, float) and not math.isfinite(value):
                value = None
            out[f.name] = value
        out["speed_kmh"] = None if self.speed is None else self.speed * 3.6
        return out


@dataclass(frozen=True)
class DrivenCriticalTable:
    """Critical speeds over drives x roller-inertia factors, beside the ideal rig's closed form."""

    kinematics: str
    closed_form_speed: float  # the ideal rig's closed-form V_c [m/s] (sweep.analyse)
    roller_inertia: float  # the set's J_r [kg m^2] (factor 1)
    rows: tuple[DrivenCritical, ...]

    def row(self, drive: DriveKind | str, factor: float = 1.0) -> DrivenCritical:
        """The row of ``drive`` at ``factor`` (the ideal rig has one row, any factor)."""
        kind = parse_drive_kind(drive, "drive")
        for r in self.rows:
            if r.drive is kind and (kind is DriveKind.IDEAL or r.inertia_factor == factor):
                return r
        raise ParameterError(f"drive table: no row for drive {kind.value!r} at factor {factor:g}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (SI)."""
        return {
            "kinematics": self.kinematics,
            "closed_form_speed": self.closed_form_speed,
            "roller_inertia": self.roller_inertia,
            "rows": [r.to_dict() for r in self.rows],
        }


@dataclass(frozen=True)
class LoopRows:
    """The roller rows of the continuous Jacobian, eq (1) of the module docstring."""

    stiffness: tuple[float, ...]  # d(theta'')/d(theta) per hinge [1/s^2]
    damping: tuple[float, ...]  # d(theta'')/d(theta') per hinge [1/s]


def rig_params(
    params: Params, drive: DriveKind | str, inertia_factor: float = 1.0, gain_factor: float = 1.0
) -> Params:
    """``params`` on rollers with ``rig.drive = drive``, ``rig.roller_inertia`` scaled by
    ``inertia_factor`` (> 0) and the speed loop's bandwidth by ``gain_factor`` g >= 0
    (``kp x g``, ``ki x g^2``: omega_n x g at the same damping ratio; g = 0 free-wheeling
    rollers); the motor inertia and torque limit kept."""
    kind = parse_drive_kind(drive, "drive")
    if not (math.isfinite(inertia_factor) and inertia_factor > 0.0):
        raise ParameterError(
            f"inertia factor must be a finite number > 0, got {inertia_factor!r} (e.g. 0.2, 1, 5)"
        )
    if not (math.isfinite(gain_factor) and gain_factor >= 0.0):
        raise ParameterError(
            f"gain factor must be a finite number >= 0, got {gain_factor!r} "
            "(0 free-wheeling, 1 the set's loop)"
        )
    rig = params.rig_or_ideal
    g = float(gain_factor)
    scaled = dataclasses.replace(
        rig,
        drive=kind,
        roller_inertia=rig.roller_inertia * float(inertia_factor),
        speed_kp=rig.speed_kp * g,
        speed_ki=rig.speed_ki * g * g,
    )
    p = params.with_support(SupportKind.ROLLERS)
    return dataclasses.replace(p, rig=scaled)


def driven_factory(
    params: Params, kinematics: str = "paper", settle_time: float = SETTLE_TIME, reuse: bool = True
) -> Callable[[float], RollingState]:
    """``V -> RollingState`` of ``params``' wheelset on its rig (driven or ideal, per
    ``params.rig``), settled for ``settle_time`` [s] from the centred rolling pose with the
    drive references rebased (module docstring); one compiled model for every speed unless
    ``reuse=False`` (``any_model.reused_simulation``)."""
    if params.support.kind is not SupportKind.ROLLERS or not params.rig_or_ideal.driven:
        return wheelset_factory(params, kinematics, settle_time, reuse)
    from wheelset_mj.sim.simulation import Simulation

    sims = reused_simulation(lambda v: Simulation(params, v, kinematics=kinematics), reuse)

    def build(speed: float) -> RollingState:
        sim = sims(speed)
        model, data = sim.model, sim.data
        settle(model, data, settle_time)
        return RollingState(model, data, float(speed), LATERAL_DOFS)

    return build


def loop_rows(params: Params, speed: float, kinematics: str = "paper") -> LoopRows:
    """Eq (1)'s entries of the continuous Jacobian at V = ``speed`` [m/s] on a driven rig."""
    if params.support.kind is not SupportKind.ROLLERS or not params.rig_or_ideal.driven:
        raise ParameterError("loop_rows: the set has no driven rig; use rig.drive=common_shaft")
    state = driven_factory(params, kinematics)(speed)
    jac = continuous_jacobian(state.model, state.data)
    nv = state.model.nv
    hinges = range(len(Dof), nv)
    return LoopRows(
        tuple(float(jac[nv + k, k]) for k in hinges),
        tuple(float(jac[nv + k, nv + k]) for k in hinges),
    )


def _grid(v_ideal: float, factors: Sequence[float]) -> NDArray[np.float64]:
    return np.array([f * v_ideal for f in factors], dtype=float)


def _row(
    drive: DriveKind, factor: float, rig: RigParams, crit: AnyCriticalSpeed, gain: float = 1.0
) -> DrivenCritical:
    at = crit.at_critical
    if drive is DriveKind.IDEAL:
        j_r = j = math.inf
        f_loop = zeta = 0.0
    else:
        j_r, j = rig.roller_inertia, rig.shaft_inertia
        omega_n, zeta = rig.loop_bandwidth() if rig.speed_ki > 0.0 else (0.0, 0.0)
        f_loop = omega_n / (2.0 * math.pi)
    return DrivenCritical(
        drive=drive,
        inertia_factor=float(factor),
        roller_inertia=j_r,
        shaft_inertia=j,
        loop_frequency=f_loop,
        loop_damping=zeta,
        speed=crit.speed,
        frequency=None if at is None else at.frequency,
        reason=crit.reason,
        gain_factor=float(gain),
    )


def critical_speeds(
    params: Params,
    drives: Sequence[DriveKind | str] = DEFAULT_DRIVES,
    inertia_factors: Sequence[float] = DEFAULT_INERTIA_FACTORS,
    kinematics: str = "paper",
    speeds: Sequence[float] | None = None,
    progress: Callable[[str], None] | None = None,
) -> DrivenCriticalTable:
    """The any-model linear critical speed of ``params``' wheelset on rollers for each drive
    and roller-inertia factor (one row for ``ideal``, which has no inertia).

    ``speeds`` [m/s]: the bracketing grid (default ``GRID_FACTORS`` x the ideal rig's
    closed-form V_c); each sign change is refined by ``brentq`` to 1e-4 m/s.
    """
    from wheelset_mj.analysis.stability.sweep import analyse

    kinds = [parse_drive_kind(d, "drive") for d in drives]
    if not kinds:
        raise ParameterError("drives: give at least one of ideal, common_shaft, independent")
    ideal = rig_params(params, DriveKind.IDEAL)
    closed = analyse(ideal, kinematics, "closed-form").critical.speed
    if closed is None:
        raise ParameterError(
            "drive table: the ideal rig has no closed-form critical speed; give speeds=[...]"
        )
    grid = _grid(closed, GRID_FACTORS) if speeds is None else np.asarray(speeds, dtype=float)
    rows: list[DrivenCritical] = []
    for kind in kinds:
        for factor in [1.0] if kind is DriveKind.IDEAL else list(inertia_factors):
            p = rig_params(params, kind, factor)
            if progress is not None:
                progress(f"drive {kind.value}, roller inertia x {factor:g}")
            crit = critical_speed(driven_factory(p, kinematics), grid)
            rows.append(_row(kind, factor, p.rig_or_ideal, crit))
    return DrivenCriticalTable(
        kinematics, float(closed), params.rig_or_ideal.roller_inertia, tuple(rows)
    )


def loop_gain_speeds(
    params: Params,
    drive: DriveKind | str = DriveKind.INDEPENDENT,
    gain_factors: Sequence[float] = DEFAULT_GAIN_FACTORS,
    kinematics: str = "paper",
    speeds: Sequence[float] | None = None,
) -> tuple[DrivenCritical, ...]:
    """V_c of ``drive`` at the set's roller inertia against the speed loop's bandwidth
    (``rig_params``' ``gain_factor``: 0 free-wheeling rollers .. large, a stiff loop that holds
    the rollers at -V/r_r like the ideal rig). Grid as ``critical_speeds``'."""
    from wheelset_mj.analysis.stability.sweep import analyse

    kind = parse_drive_kind(drive, "drive")
    if kind is DriveKind.IDEAL:
        raise ParameterError(
            "loop gains: the ideal rig has no loop; give common_shaft or independent"
        )
    if speeds is None:
        closed = analyse(rig_params(params, DriveKind.IDEAL), kinematics, "closed-form")
        if closed.critical.speed is None:
            raise ParameterError(
                "loop gains: the ideal rig has no closed-form critical speed; give speeds=[...]"
            )
        grid = _grid(closed.critical.speed, GRID_FACTORS)
    else:
        grid = np.asarray(speeds, dtype=float)
    rows = []
    for g in gain_factors:
        p = rig_params(params, kind, 1.0, g)
        crit = critical_speed(driven_factory(p, kinematics), grid)
        rows.append(_row(kind, 1.0, p.rig_or_ideal, crit, g))
    return tuple(rows)
