"""Report section: the full car on track against the eight-roller rig, beside the single wheelset
and the bogie.

One parameter set for all three vehicles (``VEHICLE_SET``, the Cooperrider wheelset), built from
the shipped vehicle files (``models/vehicles``): the wheelset alone on its primary suspension,
the Cooperrider bogie (car body fixed) and the Cooperrider car (car body on two bogies). Per
vehicle and kinematics the linear critical speed on track and on a rig with one ideal roller
pair per wheelset of radius ``RADII`` (``any_model.vehicle_factory``, the least-damped hunting
eigenvalue in ``BAND``), its rig/track ratio; the car's hunting mode at its track critical
speed; and the car's nonlinear bracket on track and on the 0.6 m rig: runs of ``RUN_DURATION``
from a small and a large lateral disturbance of the leading wheelset at fractions
``BRACKET_FRACTIONS`` of its linear critical speed, the settled amplitude of the leading
wheelset's lateral displacement over the last ``SETTLED`` of each run.

``compute`` returns the typed record; ``render`` formats it as markdown and computes nothing.
Speeds [m/s] (and km/h), radii [m], amplitudes [mm].
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from wheelset_mj.analysis.stability.any_model import (
    AnyCriticalSpeed,
    critical_speed,
    vehicle_factory,
)
from wheelset_mj.config.params import Params, load_params
from wheelset_mj.sim.simulation import Simulation

__all__ = [
    "FIGURE",
    "BracketRun",
    "LinearCase",
    "VehicleSectionRecord",
    "bracket_runs",
    "compute",
    "hunting_mode",
    "linear_critical",
    "render",
]

FIGURE = "vehicles"  # key of the section's figure in ``render``'s figure_names
VEHICLE_SET = "cooperrider_bogie"
VEHICLES = ("wheelset", "bogie", "car")
KINEMATICS = ("exact", "paper")
RADII = (0.45, 0.6, 0.9)  # roller radii r_r [m] of the rigs
SPEEDS = tuple(float(v) for v in np.arange(20.0, 300.1, 40.0))  # linear grid [m/s]
BAND = (0.5, 30.0)  # hunting frequencies [Hz] (above the car body's 0.07 Hz drift)
BRACKET_FRACTIONS = (0.9, 0.97, 1.03, 1.1)  # of the linear critical speed [-]
BRACKET_RADIUS = 0.6  # r_r [m] of the rig in the nonlinear bracket
RUN_DURATION = 3.0  # [s] per nonlinear run
SETTLED = 1.0 / 3.0  # the last third of a run is its settled part [-]
SMALL_DISTURBANCE = 5.0e-4  # [m]
LARGE_FACTOR = 1.5  # large disturbance = LARGE_FACTOR x the flange clearance
HUNTING_AMPLITUDE = 1.0e-3  # [m]: a settled amplitude above this is a limit cycle


@dataclass(frozen=True)
class LinearCase:
    """One vehicle's linear critical speed on one support."""

    vehicle: str
    kinematics: str
    radius: float  # r_r [m]; inf on track
    speed: float | None  # V_c [m/s]
    frequency: float | None  # hunting frequency at V_c [Hz]
    reason: str


@dataclass(frozen=True)
class BracketRun:
    """One nonlinear run of the car."""

    support: str  # "track" or "rollers"
    speed: float  # V [m/s]
    disturbance: float  # v0 [m]
    amplitude: float  # settled max |v| of the leading wheelset [m]
    status: str


@dataclass(frozen=True)
class VehicleSectionRecord:
    """The numbers of the section."""

    source: str
    cases: tuple[LinearCase, ...]
    mode: tuple[tuple[str, float, float], ...]  # (dof, |amplitude| [-], phase [deg]) at V_c
    bracket: tuple[BracketRun, ...]
    bracket_critical: float | None  # V_c of the car on track used for the bracket [m/s]

    def case(self, vehicle: str, kinematics: str, radius: float) -> LinearCase:
        """The case of ``vehicle`` with ``kinematics`` on ``radius`` (inf: the track)."""
        for c in self.cases:
            if c.vehicle == vehicle and c.kinematics == kinematics and c.radius == radius:
                return c
        raise KeyError((vehicle, kinematics, radius))

    def ratio(self, vehicle: str, kinematics: str, radius: float) -> float | None:
        """V_c(rig of radius ``radius``) / V_c(track) [-], None without both."""
        rig, track = (
            self.case(vehicle, kinematics, radius),
            self.case(vehicle, kinematics, math.inf),
        )
        if rig.speed is None or track.speed is None:
            return None
        return rig.speed / track.speed


def linear_critical(
    params: Params, vehicle: object, kinematics: str, radius: float
) -> AnyCriticalSpeed:
    """The linear critical speed of ``vehicle`` (a shipped name, a file or ``VehicleData``) on
    track (``radius`` inf) or on the rig of roller radius ``radius`` [m]."""
    if math.isinf(radius):
        support = params.with_support("track")
    else:
        support = params.with_support("rollers").with_overrides([f"support.roller_radius={radius}"])
    return critical_speed(vehicle_factory(support, vehicle, kinematics), SPEEDS, band=BAND)


def hunting_mode(
    params: Params, crit: AnyCriticalSpeed, vehicle: object = "car", lead: str = "bogie1/axle1"
) -> tuple[tuple[str, float, float], ...]:
    """The hunting mode of ``vehicle`` at its track V_c (``crit``, exact kinematics): lateral
    and yaw velocity amplitudes of every joint (relative to its parent body) against the
    lateral one of wheelset ``lead``."""
    if crit.speed is None or crit.at_critical is None:
        return ()
    state = vehicle_factory(params.with_support("track"), vehicle, "exact")(crit.speed)
    names = state.names
    mode = crit.at_critical.mode
    pivot = mode[names.index(f"{lead}/lateral")]
    rows = []
    for k, name in enumerate(names):
        if name.rsplit("/", 1)[-1] in ("lateral", "yaw"):
            z = mode[k] / pivot
            rows.append((name, float(abs(z)), float(np.degrees(np.angle(z)))))
    return tuple(rows)


def bracket_runs(
    params: Params, critical: float, vehicle: object = "car"
) -> tuple[BracketRun, ...]:
    """Runs of ``vehicle`` at ``BRACKET_FRACTIONS`` of ``critical`` [m/s] on track and on the
    ``BRACKET_RADIUS`` rig, from the small and the large disturbance (module docstring)."""
    runs = []
    large = LARGE_FACTOR * params.flange.clearance
    for support in ("track", "rollers"):
        p = params.with_support(support)
        if support == "rollers":
            p = p.with_overrides([f"support.roller_radius={BRACKET_RADIUS}"])
        for fraction in BRACKET_FRACTIONS:
            speed = round(fraction * critical, 1)
            sim = Simulation(p, speed, vehicle=vehicle)  # type: ignore[arg-type]
            for v0 in (SMALL_DISTURBANCE, large):
                result = sim.run(RUN_DURATION, initial_lateral=v0, sample_rate=200.0)
                tail = result.time >= (1.0 - SETTLED) * result.duration
                amplitude = float(np.max(np.abs(result.lateral[tail]))) if tail.any() else math.nan
                runs.append(BracketRun(support, speed, v0, amplitude, result.status.value))
    return tuple(runs)


def compute(
    params: Params | None = None, progress: Callable[[str], None] | None = None
) -> VehicleSectionRecord:
    """Every linear case, the car's mode and its nonlinear bracket (``VEHICLE_SET``; the
    report's own parameter set is not used: the three vehicles share the Cooperrider
    wheelset)."""
    vehicle_params = load_params(VEHICLE_SET)
    cases = []
    car_track: AnyCriticalSpeed | None = None
    for kinematics in KINEMATICS:
        for vehicle in VEHICLES:
            if progress is not None:
                progress(f"vehicles: {vehicle}, {kinematics} kinematics, track and rigs")
            for radius in (math.inf, *RADII):
                crit = linear_critical(vehicle_params, vehicle, kinematics, radius)
                if vehicle == "car" and kinematics == "exact" and math.isinf(radius):
                    car_track = crit
                freq = None if crit.at_critical is None else crit.at_critical.frequency
                cases.append(LinearCase(vehicle, kinematics, radius, crit.speed, freq, crit.reason))
    mode = () if car_track is None else hunting_mode(vehicle_params, car_track)
    bracket: tuple[BracketRun, ...] = ()
    critical = None if car_track is None else car_track.speed
    if critical is not None:
        if progress is not None:
            progress("vehicles: the car's nonlinear bracket on track and rig")
        bracket = bracket_runs(vehicle_params, critical)
    return VehicleSectionRecord(VEHICLE_SET, tuple(cases), mode, bracket, critical)


def _v(speed: float | None) -> str:
    return "none in range" if speed is None else f"{speed:.1f} ({3.6 * speed:.0f} km/h)"


def _ratio(value: float | None) -> str:
    return "-" if value is None else f"{value:.4f}"


def _linear_table(record: VehicleSectionRecord) -> str:
    head = "| vehicle | kinematics | track V_c [m/s] | f [Hz] | " + " | ".join(
        f"r_r = {r:g} m: V_c, rig/track" for r in RADII
    )
    lines = [head + " |", "|---|---|---|---|" + "---|" * len(RADII)]
    for kinematics in KINEMATICS:
        for vehicle in VEHICLES:
            track = record.case(vehicle, kinematics, math.inf)
            freq = "-" if track.frequency is None else f"{track.frequency:.2f}"
            cells = []
            for r in RADII:
                rig = record.case(vehicle, kinematics, r)
                speed = "-" if rig.speed is None else f"{rig.speed:.1f}"
                cells.append(f"{speed}, {_ratio(record.ratio(vehicle, kinematics, r))}")
            lines.append(
                f"| {vehicle} | {kinematics} | {_v(track.speed)} | {freq} | "
                + " | ".join(cells)
                + " |"
            )
    return "\n".join(lines)


def _bracket_table(record: VehicleSectionRecord) -> str:
    lines = [
        "| support | V [m/s] | v0 [mm] | settled amplitude [mm] | status |",
        "|---|---|---|---|---|",
    ]
    for run in record.bracket:
        support = "track" if run.support == "track" else f"rig, r_r = {BRACKET_RADIUS:g} m"
        lines.append(
            f"| {support} | {run.speed:.1f} | {run.disturbance * 1e3:.2f} | "
            f"{run.amplitude * 1e3:.3f} | {run.status} |"
        )
    return "\n".join(lines)


def nonlinear_critical(record: VehicleSectionRecord, support: str) -> float | None:
    """The lowest bracket speed at which a run of ``support`` settles on a limit cycle
    (amplitude above ``HUNTING_AMPLITUDE`` or a derailment) [m/s], None if none does."""
    speeds = [
        r.speed
        for r in record.bracket
        if r.support == support and (r.amplitude > HUNTING_AMPLITUDE or r.status == "derailed")
    ]
    return min(speeds) if speeds else None


def render(record: VehicleSectionRecord, figure_names: dict[str, str]) -> str:
    """The section's markdown; ``figure_names[FIGURE]``, when given, is the figure's file."""
    figure = (
        f"\n\n![rig/track critical-speed ratio against roller radius]({figure_names[FIGURE]})"
        if FIGURE in figure_names
        else ""
    )
    mode = "\n".join(f"| {name} | {amp:.3f} | {phase:+.0f} |" for name, amp, phase in record.mode)
    nl_track = nonlinear_critical(record, "track")
    nl_rig = nonlinear_critical(record, "rollers")
    growth = []
    for kinematics in KINEMATICS:
        biases = [(v, record.ratio(v, kinematics, RADII[0])) for v in VEHICLES]
        growth.append(f"{kinematics}: " + ", ".join(f"{v} {_ratio(r)}" for v, r in biases))
    return (
        "## The full car on track and on an eight-roller rig\n\n"
        f"Parameter set `{record.source}` for every vehicle (models/vehicles: the wheelset alone "
        "on its primary suspension, the Cooperrider bogie with its car body fixed, the "
        "Cooperrider car with its car body on two bogies, DYTSI's values); linear critical "
        "speeds from MuJoCo's linearisation of each vehicle with the contact "
        f"(`any_model.vehicle_factory`, least-damped hunting eigenvalue in {BAND[0]:g}-"
        f"{BAND[1]:g} Hz), on track and on a rig with one ideal roller pair per wheelset.\n\n"
        f"{_linear_table(record)}\n\n"
        "The rig's bias at the smallest rollers (rig/track at "
        f"r_r = {RADII[0]:g} m), by vehicle: " + "; ".join(growth) + "."
        f"{figure}\n\n"
        "The car's hunting mode at its track critical speed (exact kinematics): velocity "
        "amplitude and phase of every lateral and yaw joint, each relative to its parent body, "
        "against the leading wheelset's lateral velocity.\n\n"
        "| joint | amplitude [-] | phase [deg] |\n|---|---|---|\n"
        f"{mode}\n\n"
        f"The car's nonlinear bracket around its linear track critical speed "
        f"{_v(record.bracket_critical)}: runs of {RUN_DURATION:g} s from a small "
        f"({SMALL_DISTURBANCE * 1e3:g} mm) and a large ({LARGE_FACTOR:g} x flange clearance) "
        "disturbance of the leading wheelset; a settled amplitude above "
        f"{HUNTING_AMPLITUDE * 1e3:g} mm is a limit cycle. Lowest hunting speed: track "
        f"{_v(nl_track)}, rig {_v(nl_rig)}.\n\n"
        f"{_bracket_table(record)}"
    )
