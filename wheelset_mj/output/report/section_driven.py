"""Report section: driven rollers: how the drive and the roller inertia move the
linear critical speed, and the traction test's slope against Kalker's f11 on track and rig.

- Critical speeds: ``wheelset_mj.analysis.stability.driven.critical_speeds`` (the any-model
  linearisation of the MuJoCo rig with the roller and drive states) for the ideal rig, the
  common shaft and independent rollers at ``INERTIA_FACTORS`` x the set's roller inertia (the
  set's ``[rig]``, or ``RigParams``' defaults when it has none), beside the ideal rig's closed
  form (``sweep.analyse``).
- Loop bandwidth: ``loop_gain_speeds`` for independent rollers at ``GAIN_FACTORS`` (kp x g,
  ki x g^2: the loop's natural frequency x g at the same damping; 0 free-wheeling).
- Traction: ``wheelset_mj.analysis.traction.traction_curve`` with the linear law at the small
  creepages ``CREEPAGES`` on track, on the ideal rig and on both driven rigs: the measured slope
  -dTx/dvx [N] against f11 [N] of that support's nominal patch (Kalker, linear theory: equal),
  and on a driven rig the steady motor torque against the wheels' reaction r_r sum Tx [N m].
- Hunting: a nonlinear run on each driven rig at ``HUNTING_FACTOR`` x the ideal rig's V_c
  (exact kinematics, the simulation's): the largest roller speed fluctuation and motor torque
  in the limit cycle.

``compute`` returns the typed record; ``render`` formats it (the percentages it quotes are
differences of the record's numbers) and computes nothing else. SI units; km/h beside m/s.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from wheelset_mj.analysis.stability.driven import (
    DrivenCritical,
    DrivenCriticalTable,
    critical_speeds,
    loop_gain_speeds,
    rig_params,
)
from wheelset_mj.analysis.traction import traction_curve
from wheelset_mj.config.params import Params, SupportKind
from wheelset_mj.config.rig import DriveKind

__all__ = [
    "CREEPAGES",
    "FIGURE",
    "INERTIA_FACTORS",
    "DrivenSectionRecord",
    "HuntingCase",
    "TractionCase",
    "compute",
    "render",
]

INERTIA_FACTORS = (0.2, 1.0, 5.0, 25.0)  # x the set's rig.roller_inertia [-]
GAIN_FACTORS = (0.0, 0.25, 1.0, 4.0, 16.0, 64.0)  # loop bandwidth x the set's [-]
CREEPAGES = (-2e-4, -1e-4, 0.0, 1e-4, 2e-4)  # traction set points vx [-] (linear range)
TRACTION_SPEED = 30.0  # V [m/s] of the traction steps (traction_curve's default)
FIGURE = "driven"  # key of the section's figure in ``render``'s figure_names
HUNTING_FACTOR = 1.1  # hunting runs at this x the ideal rig's V_c (exact kinematics) [-]
HUNTING_DURATION = 30.0  # [s]; the amplitudes are taken over the last half
HUNTING_LATERAL = 0.003  # initial lateral displacement [m]


@dataclass(frozen=True)
class TractionCase:
    """One traction test: the right wheel's measured curve and its slope against f11."""

    name: str  # "track", "rollers, ideal", "rollers, common_shaft", ...
    support: str
    drive: str
    creepage: tuple[float, ...]  # vx reached, right wheel [-]
    creep_force: tuple[float, ...]  # Tx on the right wheel [N], forward positive
    slope: float  # -dTx/dvx over both wheels [N]
    f11: float  # Kalker f11 of the support's nominal patch [N]
    torque_ratio: float | None  # motor torque / (r_r sum Tx), worst step (driven rig only) [-]

    @property
    def slope_error(self) -> float:
        """slope / f11 - 1 [-]."""
        return self.slope / self.f11 - 1.0


@dataclass(frozen=True)
class HuntingCase:
    """A nonlinear run above the critical speed on a driven rig (simulation's own kinematics,
    linear creep law, flange on), measured over the run's last half."""

    drive: str
    speed: float  # V [m/s]
    status: str  # the run's status
    lateral_amplitude: float  # half the peak-to-peak lateral displacement [m]
    roller_speed_fluctuation: float  # max |w - (-V/r_r)| over both rollers [rad/s]
    roller_speed: float  # |-V/r_r| [rad/s]
    motor_torque_max: float  # max |motor torque| over the motors [N m]


@dataclass(frozen=True)
class DrivenSectionRecord:
    """The numbers of the section."""

    source: str  # the parameter set's file
    rig_from_set: bool  # False: the set has no [rig], RigParams' defaults were used
    table: DrivenCriticalTable
    loop_gains: tuple[DrivenCritical, ...]  # independent rollers against the loop bandwidth
    traction: tuple[TractionCase, ...]
    traction_speed: float  # V [m/s]
    hunting_critical: float | None  # the ideal rig's any-model V_c, exact kinematics [m/s]
    hunting: tuple[HuntingCase, ...]


def _traction_case(name: str, params: Params) -> TractionCase:
    curve = traction_curve(params, CREEPAGES, speed=TRACTION_SPEED, creep_model="linear")
    ratio: float | None = None
    if curve.roller_torque.size:
        reaction = params.support.roller_radius * curve.creep_force.sum(axis=1)
        loaded = np.abs(reaction) >= 0.01 * np.abs(reaction).max()  # not the vx = 0 step
        ratios = curve.roller_torque.sum(axis=1)[loaded] / reaction[loaded]
        ratio = float(ratios[np.argmax(np.abs(ratios - 1.0))]) if ratios.size else None
    return TractionCase(
        name=name,
        support=curve.support,
        drive=curve.drive,
        creepage=tuple(float(v) for v in curve.creepage[:, 0]),
        creep_force=tuple(float(v) for v in curve.creep_force[:, 0]),
        slope=curve.small_creepage_slope(),
        f11=curve.f11,
        torque_ratio=ratio,
    )


def hunting_case(params: Params, speed: float) -> HuntingCase:
    """One ``HUNTING_DURATION`` run of ``params`` (a driven rig) at ``speed`` [m/s] from
    ``HUNTING_LATERAL`` (``Simulation``'s defaults: exact kinematics; linear law)."""
    from wheelset_mj.models.rig import roller_speed_ref
    from wheelset_mj.sim.simulation import Simulation

    result = Simulation(params, speed, creep_model="linear").run(
        HUNTING_DURATION, initial_lateral=HUNTING_LATERAL, sample_rate=500.0
    )
    half = result.time.size // 2
    w = np.asarray(result.metadata["roller_speed"])[half:]
    torque = np.asarray(result.metadata["roller_torque"])[half:]
    w_ref = roller_speed_ref(params, speed)
    lateral = np.asarray(result.pose["lateral"])[half:]
    return HuntingCase(
        drive=params.rig_or_ideal.drive.value,
        speed=float(speed),
        status=result.status.value,
        lateral_amplitude=float(0.5 * np.ptp(lateral)) if lateral.size else 0.0,
        roller_speed_fluctuation=float(np.abs(w - w_ref).max()) if w.size else 0.0,
        roller_speed=abs(w_ref),
        motor_torque_max=float(np.abs(torque).max()) if torque.size else 0.0,
    )


def compute(params: Params, progress: Callable[[str], None] | None = None) -> DrivenSectionRecord:
    """The drive x inertia critical speeds and the four traction tests of ``params``."""
    table = critical_speeds(params, inertia_factors=INERTIA_FACTORS, progress=progress)
    if progress is not None:
        progress("driven rollers: independent rollers against the loop bandwidth")
    gains = loop_gain_speeds(params, DriveKind.INDEPENDENT, GAIN_FACTORS)
    cases = [("track", params.with_support(SupportKind.TRACK))]
    cases += [
        (f"rollers, {kind.value}", rig_params(params, kind))
        for kind in (DriveKind.IDEAL, DriveKind.COMMON_SHAFT, DriveKind.INDEPENDENT)
    ]
    traction = []
    for name, p in cases:
        if progress is not None:
            progress(f"driven rollers: traction test on {name}")
        traction.append(_traction_case(name, p))
    exact = critical_speeds(params, drives=[DriveKind.IDEAL], kinematics="exact")
    v_exact = exact.row(DriveKind.IDEAL).speed
    hunting = []
    if v_exact is not None:
        for kind in (DriveKind.COMMON_SHAFT, DriveKind.INDEPENDENT):
            if progress is not None:
                progress(f"driven rollers: hunting run on {kind.value}")
            hunting.append(hunting_case(rig_params(params, kind), HUNTING_FACTOR * v_exact))
    return DrivenSectionRecord(
        source=str(params.source),
        rig_from_set=params.rig is not None,
        table=table,
        loop_gains=gains,
        traction=tuple(traction),
        traction_speed=TRACTION_SPEED,
        hunting_critical=v_exact,
        hunting=tuple(hunting),
    )


def _speed(value: float | None) -> str:
    return "none in range" if value is None else f"{value:.3f} ({3.6 * value:.1f} km/h)"


def _gap(row: DrivenCritical, ideal: float | None) -> str:
    if row.speed is None or ideal is None:
        return "-"
    return f"{100.0 * (row.speed / ideal - 1.0):+.3f} %"


def _critical_table(table: DrivenCriticalTable) -> str:
    ideal = table.row(DriveKind.IDEAL).speed
    lines = [
        "| drive | J_r factor | J_r [kg m^2] | J shaft [kg m^2] | loop f_n [Hz] | loop zeta [-] "
        "| V_c [m/s] | vs ideal | f at V_c [Hz] |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in table.rows:
        freq = "-" if r.frequency is None else f"{r.frequency:.3f}"
        if r.drive is DriveKind.IDEAL:
            cells = ["ideal", "-", "inf", "inf", "-", "-", _speed(r.speed), "0", freq]
        else:
            cells = [
                r.drive.value,
                f"{r.inertia_factor:g}",
                f"{r.roller_inertia:.0f}",
                f"{r.shaft_inertia:.0f}",
                f"{r.loop_frequency:.3f}",
                f"{r.loop_damping:.3f}",
                _speed(r.speed),
                _gap(r, ideal),
                freq,
            ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _largest_gap(table: DrivenCriticalTable, kind: DriveKind) -> tuple[float, float]:
    """(factor, |V_c / V_ideal - 1|) of the row of ``kind`` farthest from the ideal rig."""
    ideal = table.row(DriveKind.IDEAL).speed
    best = (math.nan, 0.0)
    for r in table.rows:
        if r.drive is kind and r.speed is not None and ideal is not None:
            gap = abs(r.speed / ideal - 1.0)
            if gap >= best[1]:
                best = (r.inertia_factor, gap)
    return best


def _gain_table(rows: tuple[DrivenCritical, ...], ideal: float | None) -> str:
    lines = [
        "| loop bandwidth factor g | loop f_n [Hz] | V_c [m/s] | vs ideal | f at V_c [Hz] |",
        "|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        label = "free-wheeling" if r.loop_frequency == 0.0 else f"{r.loop_frequency:.3f}"
        freq = "-" if r.frequency is None else f"{r.frequency:.3f}"
        lines.append(
            f"| {r.gain_factor:g} | {label} | {_speed(r.speed)} | {_gap(r, ideal)} | {freq} |"
        )
    return "\n".join(lines)


def _hunting_table(cases: tuple[HuntingCase, ...]) -> str:
    lines = [
        "| drive | V [m/s] | status | lateral amplitude [mm] | max roller speed fluctuation "
        "[rad/s] | relative to V/r_r | max motor torque [N m] |",
        "|---|---:|---|---:|---:|---:|---:|",
    ]
    for c in cases:
        lines.append(
            f"| {c.drive} | {c.speed:.2f} | {c.status} | {1e3 * c.lateral_amplitude:.2f} | "
            f"{c.roller_speed_fluctuation:.3g} | {c.roller_speed_fluctuation / c.roller_speed:.2g}"
            f" | {c.motor_torque_max:.3g} |"
        )
    return "\n".join(lines)


def _traction_table(cases: tuple[TractionCase, ...]) -> str:
    lines = [
        "| case | -dTx/dvx [kN] | f11 [kN] | slope / f11 - 1 | motor torque / (r_r sum Tx) |",
        "|---|---:|---:|---:|---:|",
    ]
    for c in cases:
        ratio = "-" if c.torque_ratio is None else f"{c.torque_ratio:.5f}"
        lines.append(
            f"| {c.name} | {c.slope * 1e-3:.1f} | {c.f11 * 1e-3:.1f} | "
            f"{100.0 * c.slope_error:+.3f} % | {ratio} |"
        )
    return "\n".join(lines)


def render(rec: DrivenSectionRecord, figure_names: dict[str, str]) -> str:
    """The section's markdown (``figure_names[FIGURE]``: the figure's file name, if drawn)."""
    table = rec.table
    ideal = table.row(DriveKind.IDEAL)
    shaft_factor, shaft_gap = _largest_gap(table, DriveKind.COMMON_SHAFT)
    ind_factor, ind_gap = _largest_gap(table, DriveKind.INDEPENDENT)
    factors = sorted({r.inertia_factor for r in table.rows if r.drive is DriveKind.INDEPENDENT})
    trend = ", ".join(
        f"x{f:g}: {_gap(table.row(DriveKind.INDEPENDENT, f), ideal.speed)}" for f in factors
    )
    rig_note = (
        "the set's `[rig]` section"
        if rec.rig_from_set
        else "`RigParams`' defaults (the set has no `[rig]` section)"
    )
    ideal_gap = (
        "-"
        if ideal.speed is None
        else f"{100.0 * (ideal.speed / table.closed_form_speed - 1.0):+.3f} %"
    )
    by_name = {c.name: c for c in rec.traction}
    track, rig = by_name.get("track"), by_name.get("rollers, ideal")
    ratio_text = ""
    if track is not None and rig is not None:
        ratio_text = (
            f" The rig's slope is {rig.slope / track.slope:.4f} of the track's, as its f11 "
            f"is {rig.f11 / track.f11:.4f} of the track's (the rig's shorter patch, Table 1)."
        )
    figure = figure_names.get(FIGURE)
    parts = [
        "## Driven rollers: roller inertia, drive and the traction test",
        "Linear critical speed of the wheelset on rollers from the MuJoCo rig itself "
        "(`wheelset_mj.analysis.stability.driven`: `mjd_transitionFD` with the native contact; "
        "the state holds the rollers' hinges, and each PI speed loop's integrator is its "
        f"roller's angle). Rig values from {rig_note}; motor inertia, gains and torque limit "
        "kept while the roller inertia J_r is scaled. Paper kinematics, linear creep law.",
        _critical_table(table),
        f"The ideal rig's any-model V_c is {ideal_gap} from its closed form "
        f"({table.closed_form_speed:.3f} m/s). A common shaft leaves V_c where the ideal rig "
        f"has it (largest gap {100.0 * shaft_gap:.1e} % at x{shaft_factor:g}): the left and "
        "right creep forces of the hunting mode are antisymmetric and their torques cancel on "
        "one shaft. Independent rollers each take their own wheel's creep force, so the yaw "
        f"drives their antisymmetric spin and V_c moves (largest gap {100.0 * ind_gap:.2f} % "
        f"at x{ind_factor:g}; {trend}); from the set's inertia up the gap shrinks about as "
        "1/J_r toward the ideal rig.",
        "Independent rollers at the set's inertia against the speed loop's bandwidth (kp x g, "
        "ki x g^2): which way V_c moves depends on where the loop sits against the hunting "
        "frequency; a stiff loop holds the rollers at -V/r_r like the ideal rig.",
        _gain_table(rec.loop_gains, ideal.speed),
        f"Traction test at V = {rec.traction_speed:g} m/s (`wheelset_mj.analysis.traction`, "
        "linear law, creepage steps "
        + ", ".join(f"{v:g}" for v in CREEPAGES)
        + "): the measured slope against f11 of each support's nominal patch; on a driven rig "
        "the motor carries the wheels' creep forces in steady state.",
        _traction_table(rec.traction),
    ]
    if ratio_text:
        parts.append(ratio_text.strip())
    if rec.hunting and rec.hunting_critical is not None:
        parts.append(
            f"Hunting on the driven rigs at {HUNTING_FACTOR:g} x the ideal rig's V_c (with the "
            f"simulation's exact kinematics, {rec.hunting_critical:.3f} m/s), linear law, "
            f"flange on, {HUNTING_DURATION:g} s from {1e3 * HUNTING_LATERAL:g} mm; amplitudes "
            "over the last half:"
        )
        parts.append(_hunting_table(rec.hunting))
    if figure:
        parts.append(f"![critical speed against roller inertia; traction curves]({figure})")
    return "\n\n".join(parts)
