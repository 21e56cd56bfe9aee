"""Report section: the two-axle bogie on track and on the four-roller rig.

The linear numbers are the any-model linearisation of the bogie's MuJoCo model
(``wheelset_mj.analysis.stability.any_model``: ``mjd_transitionFD`` with the native contact,
critical speed by ``brentq`` on the least-damped hunting eigenvalue), through
``wheelset_mj.analysis.stability.rig_vs_track`` on the shipped vehicle ``bogie``
(``models/vehicles/bogie.toml``):

- ``rig_vs_track``: the bogie's linear critical speed V_c [m/s], hunting frequency f [Hz],
  wavelength V_c / f [m] and mode on track and on its rig (one ideal roller pair of radius r_r
  per wheelset, at the wheelbase) with the paper's and the exact kinematics, for the
  benchmark's creep law (``CREEP_MODEL``, Vermeulen-Johnson without spin) and for Kalker's
  linear law (``OTHER_CREEP_MODEL``);
- the single wheelset of the same set on its primary suspension (the bogie with the frame
  welded to the car body and one wheelset, ``rig_vs_track.fixed_frame(bogie, 1)``, held equal
  to ``any_model.wheelset_factory`` in ``tests/wheelset_mj/analysis/test_bogie.py``) on the
  same supports: its rollers/track ratio beside the bogie's;
- ``roller_radius_limit`` at ``LIMIT_RADII`` (r_r = 0.6 m x 4^k): the rig tends to the track as
  r_r -> infinity, the gap |V_c(r_r) - V_c(track)| shrinking about as 1/r_r (ratio -> 4 per
  step);
- the benchmark (``BenchmarkRecord``): the published Hopf point ``HASSARD_HOPF`` beside our
  track V_c with each kinematics (``BENCHMARK_KINEMATICS``: the benchmark's knife edge, the
  paper's dicone, the exact contact; ``analysis.stability.benchmark``) and the independent
  seven-freedom model's (``analysis.stability.cooperrider_reference``), the hunting mode at the
  Hopf point in the benchmark's absolute freedoms (amplitude and phase relative to the front
  wheelset's lateral motion), and its bifurcation diagram on track (knife edge): the sweep of
  both disturbances at ``BENCHMARK_SWEEP`` (the lower branch; 220 and 260 km/h among them)
  and the flange limit cycle followed down from ``BRANCH_START`` to each of ``BRANCH_SPEEDS``
  (``analysis.hunting.fold``: the upper branch and its fold, below the Hopf speed: the hard
  loss of stability);
- the nonlinear side (``NonlinearCase``): for each of the four ``CREEP_MODEL`` rows, the
  sweep of ``bifurcation --vehicle bogie`` (``hunting.sweep.sweep_cases``: both initial
  disturbances of the front wheelset, 0.5 mm and 1.5 x the flange clearance, its lateral
  displacement RELATIVE to the frame (``NONLINEAR_MEASURE``, ``hunting.measure``) classified
  by ``analysis.signals.classify_oscillation``) at
  ``NONLINEAR_FACTORS`` x that row's V_c, rounded to ``NONLINEAR_ROUNDING`` m/s; the
  nonlinear critical speed is the lowest grid speed at which a run hunts, with its bracket
  (``critical.sweep_critical``); the large disturbance hunting below V_c is the hard
  (subcritical) loss of stability (the small one hunting there would contradict the
  linearisation; both are listed); the limit cycle's amplitude and frequency at the top grid
  speed (~1.1 V_c). The runs last ``NONLINEAR_DURATION`` = 6 s at dt = ``LINEAR_TIMESTEP``
  (hunting at ~3 Hz: 9 periods settled), repeated twice as long up to 24 s while the verdict
  is unsettled, which near V_c it is; the grid has 5 speeds per case, its step ~5 % of V_c
  being the resolution of the nonlinear critical speed.

The wheelsets use the report's parameter set when it is the bogie's own (``cooperrider_bogie``,
overrides kept), else the bogie's own set. ``compute`` runs the linear part and the benchmark
block (three linearisations, 12 sweep runs, 8 runs of the upper branch) on one core and the 40
nonlinear runs on ``NONLINEAR_JOBS`` = 2 processes (one after another inside the worker
process when the report computes its studies side by side, ``study_pool``; its record keeps
their wall time, ``nonlinear_seconds``); ``render`` formats the record (its ratios and
percentages are quotients of the record's numbers) and computes nothing else. SI units; km/h
beside m/s.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from contact_plugin import ParameterError, SupportKind
from wheelset_mj.analysis.hunting.critical import NonlinearCritical
from wheelset_mj.analysis.hunting.fold import BranchPoint, Fold, flange_branch, fold_of
from wheelset_mj.analysis.hunting.parallel import default_jobs
from wheelset_mj.analysis.hunting.runs import (
    LARGE_DISTURBANCE_FACTOR,
    SMALL_DISTURBANCE,
    RunOutcome,
    RunSpec,
)
from wheelset_mj.analysis.hunting.sweep import (
    SweepPoint,
    subcritical_speeds,
    sweep_cases,
    sweep_specs,
)
from wheelset_mj.analysis.stability import cooperrider_reference
from wheelset_mj.analysis.stability.any_model import critical_speed
from wheelset_mj.analysis.stability.benchmark import (
    BENCHMARK_FREEDOMS,
    BenchmarkPoint,
    benchmark_point,
)
from wheelset_mj.analysis.stability.rig_vs_track import (
    DEFAULT_SPEEDS,
    LINEAR_TIMESTEP,
    VehicleRow,
    fixed_frame,
    linear_factory,
    rig_vs_track,
    roller_radius_limit,
)
from wheelset_mj.config.params import Params, load_params, resolve_params_path
from wheelset_mj.output.json_schema import source_name
from wheelset_mj.vehicles.data import VehicleData, load_vehicle

__all__ = [
    "CREEP_MODEL",
    "DEFAULT_BOGIE",
    "FIGURE",
    "HASSARD_HOPF",
    "KINEMATICS",
    "LIMIT_RADII",
    "NONLINEAR_FACTORS",
    "NONLINEAR_JOBS",
    "NONLINEAR_ROUNDING",
    "OTHER_CREEP_MODEL",
    "SPEEDS",
    "BENCHMARK_KINEMATICS",
    "BenchmarkRecord",
    "BogieSectionRecord",
    "NonlinearCase",
    "RadiusLimit",
    "SingleCase",
    "vehicle_set_for",
    "compute",
    "nonlinear_grid",
    "nonlinear_cases",
    "nonlinear_specs",
    "render",
    "single_wheelset_case",
]

# The published Hopf point of the Cooperrider bogie (Kaas-Petersen's form), medium axle
# distance b = 1.074 m: B. Hassard, Maple worksheet "Differential equations for a railway
# wheelset (bogie)", Uni-Ulm 1999, http://bifurcation.de/brian/whset1.html.
HASSARD_HOPF = 68.66  # [m/s]
BENCHMARK_TOLERANCE = 0.01  # the acceptance: within 1 % of the published Hopf point [-]
DEFAULT_BOGIE = "bogie"  # the shipped vehicle (models/vehicles/bogie.toml)
CREEP_MODEL = "vermeulen-johnson"  # the benchmark's creep law (no spin terms)
OTHER_CREEP_MODEL = "linear"  # Kalker's linear law with spin, for comparison
KINEMATICS = ("paper", "exact")
LIMIT_RADII = tuple(0.6 * 4.0**k for k in range(5))  # r_r [m] of the r_r -> infinity study
SPEEDS = DEFAULT_SPEEDS  # speed grid bracketing each V_c [m/s] (10..200 step 10)
OVERRIDES_SUFFIX = " (with overrides)"  # Params.with_overrides' mark on the source
FIGURE = "bogie"  # key of the section's figure in ``render``'s figure_names
NONLINEAR_FACTORS = (0.90, 0.95, 1.00, 1.05, 1.10)  # sweep speeds / the case's linear V_c [-]
NONLINEAR_ROUNDING = 0.5  # the sweep speeds are rounded to multiples of this [m/s]
NONLINEAR_JOBS = 2  # local processes for the sweeps (at most; fewer if fewer cores)
NONLINEAR_DURATION = 6.0  # [s] per sweep run (hunting at ~3 Hz: 9 periods settled)
NONLINEAR_MEASURE = "relative"  # the front wheelset against the frame (the CLI's: absolute)
BENCHMARK_KINEMATICS = ("knife-edge", "paper", "exact")  # knife-edge: the benchmark's own
BENCHMARK_SWEEP = (220.0 / 3.6, 64.0, 66.0, 68.0, 70.0, 260.0 / 3.6)  # [m/s], lower branch
BRANCH_START = 72.0  # [m/s]: on the flange limit cycle (above the Hopf speed)
BRANCH_SPEEDS = (65.5, 66.5, 67.0, 67.25, 67.5, 68.0, 69.0, 70.0)  # upper branch [m/s]
BRANCH_HOLD = 30.0  # [s] at each speed of the upper branch


@dataclass(frozen=True)
class BenchmarkRecord:
    """The Cooperrider benchmark on track: published, ours, independent; mode; bifurcation."""

    published: float  # HASSARD_HOPF [m/s]
    points: tuple[BenchmarkPoint, ...]  # ours, per BENCHMARK_KINEMATICS
    independent_speed: float  # the seven-freedom model's Hopf speed [m/s]
    independent_frequency: float  # [Hz]
    independent_mode: dict[str, tuple[float, float]]  # freedom -> (|amplitude|, phase [deg])
    sweep: tuple[SweepPoint, ...]  # the lower branch (knife edge, absolute lateral)
    branch: tuple[BranchPoint, ...]  # the upper branch, followed down from BRANCH_START
    fold: Fold

    def point(self, kinematics: str) -> BenchmarkPoint:
        return next(p for p in self.points if p.kinematics == kinematics)


@dataclass(frozen=True)
class SingleCase:
    """The single wheelset on its primary suspension (frame fixed, one wheelset)."""

    support: str  # "track" or "rollers"
    kinematics: str  # "paper" or "exact"
    roller_radius: float  # r_r [m], inf on track
    critical_speed: float | None  # V_c [m/s]
    frequency: float | None  # hunting frequency at V_c [Hz]
    reason: str  # why there is no V_c, else ""


@dataclass(frozen=True)
class RadiusLimit:
    """The rig's V_c at growing roller radii and the track's, for one kinematics."""

    kinematics: str
    rows: tuple[VehicleRow, ...]  # ascending r_r
    track: VehicleRow

    @property
    def radii(self) -> tuple[float, ...]:
        """r_r [m]."""
        return tuple(r.roller_radius for r in self.rows)

    @property
    def gaps(self) -> tuple[float, ...]:
        """|V_c(r_r) - V_c(track)| [m/s] (nan where either is missing)."""
        vt = self.track.critical_speed
        return tuple(
            math.nan
            if vt is None or r.critical_speed is None
            else abs(float(r.critical_speed) - float(vt))
            for r in self.rows
        )

    @property
    def gap_ratios(self) -> tuple[float, ...]:
        """gap(r_k) / gap(r_k+1) [-]: r_(k+1) / r_k (= 4) if the gap falls like 1/r_r."""
        g = self.gaps
        return tuple(g[k] / g[k + 1] if g[k + 1] > 0.0 else math.nan for k in range(len(g) - 1))


@dataclass(frozen=True)
class NonlinearCase:
    """The nonlinear sweep of one support and kinematics around its linear V_c."""

    support: str  # "track" or "rollers"
    kinematics: str  # "paper" or "exact"
    linear_critical: float | None  # the linear V_c of the record's row [m/s]
    points: tuple[SweepPoint, ...]  # both branches per grid speed, ascending (empty: no V_c)
    nonlinear: NonlinearCritical  # lowest hunting grid speed and its bracket [m/s]

    @property
    def speeds(self) -> tuple[float, ...]:
        """The grid [m/s]."""
        return tuple(p.speed for p in self.points)

    def _below(self) -> tuple[SweepPoint, ...]:
        vc = self.linear_critical
        return () if vc is None else tuple(p for p in self.points if p.speed < vc)

    @property
    def hunting_below(self) -> tuple[float, ...]:
        """Grid speeds [m/s] below V_c at which a run of either branch hunts."""
        return tuple(p.speed for p in self._below() if p.hunting)

    @property
    def hard_loss(self) -> tuple[float, ...]:
        """Grid speeds [m/s] below V_c at which the LARGE disturbance hunts: the hard
        (subcritical) loss of stability."""
        return tuple(p.speed for p in self._below() if p.large is not None and p.large.hunting)

    @property
    def subcritical_speeds(self) -> tuple[float, ...]:
        """The CLI's ``subcritical_speeds`` (a large-branch limit cycle, the small branch
        decayed, below V_c)."""
        return subcritical_speeds(self.points, self.linear_critical)

    @property
    def top(self) -> SweepPoint | None:
        """The point at the highest grid speed (~1.1 V_c)."""
        return self.points[-1] if self.points else None


@dataclass(frozen=True)
class BogieSectionRecord:
    """The numbers of the section."""

    source: str  # the wheelsets' parameter file
    from_report_set: bool  # False: the report's set is not the bogie's; the bogie's own used
    roller_radius: float  # r_r of the set's rig [m]
    wheelbase: float  # 2 b [m]
    creep_model: str  # CREEP_MODEL
    bogie: tuple[VehicleRow, ...]  # rig_vs_track, CREEP_MODEL: track paper, exact; rollers ...
    single: tuple[SingleCase, ...]  # the single wheelset, CREEP_MODEL, same order
    other_creep_model: str  # OTHER_CREEP_MODEL
    bogie_other: tuple[VehicleRow, ...]  # rig_vs_track, OTHER_CREEP_MODEL
    limits: tuple[RadiusLimit, ...]  # per kinematics
    published_hopf: float  # HASSARD_HOPF [m/s]
    computed_hopf: float | None  # the bogie's V_c on track, knife edge, CREEP_MODEL [m/s]
    nonlinear: tuple[NonlinearCase, ...] = ()  # the rows of ``bogie``, in their order
    clearance: float = math.nan  # the flange clearance delta [m]
    disturbances: tuple[float, float] = (math.nan, math.nan)  # small, large front v0 [m]
    nonlinear_seconds: float = math.nan  # wall time of the sweeps [s]
    benchmark: BenchmarkRecord | None = None  # the benchmark block (None: not computed)

    @property
    def benchmark_error(self) -> float | None:
        """computed / published - 1 [-]."""
        if self.computed_hopf is None:
            return None
        return self.computed_hopf / self.published_hopf - 1.0


def _row(rows: Sequence[VehicleRow], support: str, kinematics: str) -> VehicleRow:
    for r in rows:
        if r.support == support and r.kinematics == kinematics:
            return r
    raise KeyError(f"no bogie row for {support}, {kinematics}")


def _single(rows: Sequence[SingleCase], support: str, kinematics: str) -> SingleCase:
    for r in rows:
        if r.support == support and r.kinematics == kinematics:
            return r
    raise KeyError(f"no single-wheelset case for {support}, {kinematics}")


def vehicle_set_for(params: Params) -> tuple[Params, VehicleData, bool]:
    """The wheelsets' parameter set, the bogie (``DEFAULT_BOGIE``) and True when the report's
    ``params`` is the bogie's own set (``params`` as given, overrides kept), else the bogie's
    own set and False."""
    bogie = load_vehicle(DEFAULT_BOGIE)
    path = params.source.removesuffix(OVERRIDES_SUFFIX)  # overrides stay in ``params``
    try:
        own = resolve_params_path(path) == resolve_params_path(bogie.params)
    except (ParameterError, OSError):
        own = False
    return (params if own else load_params(bogie.params)), bogie, own


def single_wheelset_case(
    params: Params,
    vehicle: VehicleData,
    support: SupportKind,
    kinematics: str,
    creep_model: str = CREEP_MODEL,
    speeds: Sequence[float] = SPEEDS,
) -> SingleCase:
    """The single wheelset of ``vehicle`` (frames fixed, the leading wheelset alone) on its
    primary suspension on ``support``."""
    p = params.with_support(support)
    factory = linear_factory(p, fixed_frame(vehicle, 1), kinematics, creep_model)
    crit = critical_speed(factory, speeds)
    return SingleCase(
        support=p.support.kind.value,
        kinematics=kinematics,
        roller_radius=p.support_radius,
        critical_speed=crit.speed,
        frequency=None if crit.at_critical is None else crit.at_critical.frequency,
        reason=crit.reason,
    )


def nonlinear_grid(linear_critical: float) -> tuple[float, ...]:
    """``NONLINEAR_FACTORS`` x ``linear_critical`` [m/s], rounded to ``NONLINEAR_ROUNDING``,
    distinct, ascending."""
    step = NONLINEAR_ROUNDING
    return tuple(sorted({round(f * linear_critical / step) * step for f in NONLINEAR_FACTORS}))


def nonlinear_specs(
    params: Params, vehicle: VehicleData, row: VehicleRow, creep_model: str = CREEP_MODEL
) -> list[RunSpec]:
    """The sweep runs of ``row`` (its support and kinematics) on ``nonlinear_grid`` of its
    V_c, both disturbances (none without a V_c)."""
    if row.critical_speed is None:
        return []
    kind = SupportKind.TRACK if row.support == "track" else SupportKind.ROLLERS
    return sweep_specs(
        params.with_support(kind), nonlinear_grid(float(row.critical_speed)), creep_model,
        row.kinematics, vehicle=vehicle, duration=NONLINEAR_DURATION, dt=LINEAR_TIMESTEP,
        measure=NONLINEAR_MEASURE,
    )  # fmt: skip


def nonlinear_cases(
    params: Params,
    vehicle: VehicleData,
    rows: Sequence[VehicleRow],
    creep_model: str = CREEP_MODEL,
    jobs: int = NONLINEAR_JOBS,
) -> tuple[tuple[NonlinearCase, ...], float]:
    """The sweep of each row on ``nonlinear_grid`` of its V_c, all in one process map on
    ``jobs`` processes (at most the cores), and the map's wall time [s]. A row without V_c
    gets no runs (its reason in ``nonlinear``)."""
    cases = [nonlinear_specs(params, vehicle, r, creep_model) for r in rows]
    sweeps, seconds = sweep_cases(cases, max(1, min(jobs, default_jobs())))
    out = []
    for r, (points, crit) in zip(rows, sweeps, strict=True):
        if r.critical_speed is None:
            none = NonlinearCritical(None, None, f"no linear V_c ({r.reason})")
            out.append(NonlinearCase(r.support, r.kinematics, None, (), none))
        else:
            out.append(NonlinearCase(r.support, r.kinematics, r.critical_speed, points, crit))
    return tuple(out), seconds


def compute(params: Params, progress: Callable[[str], None] | None = None) -> BogieSectionRecord:
    """The bogie's critical speeds on track and rig, the single wheelset's, the r_r -> infinity
    study, the benchmark status and the nonlinear sweeps (on 2 processes)."""

    def say(text: str) -> None:
        if progress is not None:
            progress(f"bogie: {text}")

    params, bogie, own = vehicle_set_for(params)
    say(f"rig vs track, {CREEP_MODEL} and {OTHER_CREEP_MODEL} laws")
    rows = rig_vs_track(params, bogie, CREEP_MODEL, SPEEDS, KINEMATICS)
    other = rig_vs_track(params, bogie, OTHER_CREEP_MODEL, SPEEDS, KINEMATICS)
    say("the single wheelset on its primary suspension")
    single = tuple(
        single_wheelset_case(params, bogie, kind, kin)
        for kind in (SupportKind.TRACK, SupportKind.ROLLERS)
        for kin in KINEMATICS
    )
    limits = []
    for kin in KINEMATICS:
        say(f"roller radius -> infinity, {kin} kinematics")
        lim = roller_radius_limit(params, bogie, LIMIT_RADII, kin, CREEP_MODEL, SPEEDS)
        limits.append(RadiusLimit(kin, tuple(lim[:-1]), lim[-1]))
    say("the benchmark: Hopf point per kinematics, mode, bifurcation diagram and fold")
    bench = compute_benchmark(params, bogie)
    say(f"nonlinear sweeps around each V_c ({len(rows)} cases, both disturbances)")
    nonlinear, seconds = nonlinear_cases(params, bogie, rows)
    rig = params.with_support(SupportKind.ROLLERS)
    clearance = params.flange.clearance
    xs = [w.pos[0] for w in bogie.wheelsets]
    return BogieSectionRecord(
        source=str(params.source),
        from_report_set=own,
        roller_radius=rig.support.roller_radius,
        wheelbase=max(xs) - min(xs),
        creep_model=CREEP_MODEL,
        bogie=tuple(rows),
        single=single,
        other_creep_model=OTHER_CREEP_MODEL,
        bogie_other=tuple(other),
        limits=tuple(limits),
        published_hopf=HASSARD_HOPF,
        computed_hopf=bench.point("knife-edge").speed,
        nonlinear=nonlinear,
        clearance=clearance,
        disturbances=(SMALL_DISTURBANCE, LARGE_DISTURBANCE_FACTOR * clearance),
        nonlinear_seconds=seconds,
        benchmark=bench,
    )


def compute_benchmark(params: Params, bogie: VehicleData) -> BenchmarkRecord:
    """The benchmark block on track (module docstring)."""
    track = params.with_support(SupportKind.TRACK)
    points = tuple(
        benchmark_point(linear_factory(track, bogie, kin, CREEP_MODEL), bogie, kin)
        for kin in BENCHMARK_KINEMATICS
    )
    speed, frequency, shape = cooperrider_reference.hopf()
    mode = {
        name: (float(abs(z)), float(math.degrees(math.atan2(z.imag, z.real))))
        for name, z in zip(BENCHMARK_FREEDOMS, shape, strict=True)
    }
    specs = sweep_specs(
        track, list(BENCHMARK_SWEEP), CREEP_MODEL, "knife-edge", vehicle=bogie,
        duration=NONLINEAR_DURATION, dt=LINEAR_TIMESTEP,
    )  # fmt: skip
    [(sweep, _)], _ = sweep_cases([specs], max(1, min(NONLINEAR_JOBS, default_jobs())))
    branch = flange_branch(
        track, bogie, BRANCH_SPEEDS, "knife-edge", CREEP_MODEL, BRANCH_START, hold=BRANCH_HOLD
    )
    return BenchmarkRecord(
        published=HASSARD_HOPF, points=points, independent_speed=speed,
        independent_frequency=frequency, independent_mode=mode, sweep=tuple(sweep),
        branch=branch, fold=fold_of(branch),
    )  # fmt: skip


def _speed(value: float | None) -> str:
    return "none in range" if value is None else f"{value:.2f} ({3.6 * value:.1f} km/h)"


def _num(value: float | None, fmt: str) -> str:
    return "-" if value is None or not math.isfinite(value) else format(value, fmt)


def _ratio(rig: float | None, track: float | None) -> float | None:
    return None if rig is None or track is None else rig / track


def _bogie_table(rows: Sequence[VehicleRow]) -> str:
    lines = [
        "| support | kinematics | r_r [m] | V_c [m/s] | f at V_c [Hz] | wavelength [m] |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        radius = "inf" if math.isinf(r.roller_radius) else f"{r.roller_radius:g}"
        lines.append(
            f"| {r.support} | {r.kinematics} | {radius} | {_speed(r.critical_speed)} | "
            f"{_num(r.frequency, '.3f')} | {_num(r.wavelength, '.2f')} |"
        )
    return "\n".join(lines)


def _ratio_table(rec: BogieSectionRecord) -> str:
    lines = [
        "| kinematics | bogie V_c rig / track | bogie f rig / track | single wheelset V_c track "
        "[m/s] | single wheelset V_c rig [m/s] | single wheelset V_c rig / track |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for kin in KINEMATICS:
        bt, br = _row(rec.bogie, "track", kin), _row(rec.bogie, "rollers", kin)
        st, sr = _single(rec.single, "track", kin), _single(rec.single, "rollers", kin)
        lines.append(
            f"| {kin} | {_num(_ratio(br.critical_speed, bt.critical_speed), '.4f')} | "
            f"{_num(_ratio(br.frequency, bt.frequency), '.4f')} | "
            f"{_speed(st.critical_speed)} | {_speed(sr.critical_speed)} | "
            f"{_num(_ratio(sr.critical_speed, st.critical_speed), '.4f')} |"
        )
    return "\n".join(lines)


def _mode_table(rows: Sequence[VehicleRow]) -> str:
    names = ("frame/lateral", "frame/yaw", "axle1/yaw", "axle2/lateral", "axle2/yaw")
    head = " | ".join(f"{n} [{'rad/m' if n.endswith('yaw') else '-'}]" for n in names)
    lines = [f"| support | kinematics | {head} |", "|---|---|" + "---:|" * len(names)]
    for r in rows:
        cells = []
        for n in names:
            amp_phase = r.mode.get(n)
            cells.append(
                "-" if amp_phase is None else f"{amp_phase[0]:.3f} at {amp_phase[1]:+.0f} deg"
            )
        lines.append(f"| {r.support} | {r.kinematics} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _limit_table(limits: Sequence[RadiusLimit]) -> str:
    head = " | ".join(f"V_c {lim.kinematics} [m/s] | gap {lim.kinematics} [m/s]" for lim in limits)
    lines = [
        f"| r_r [m] | {head} | gap x r_r ({', '.join(lim.kinematics for lim in limits)}) [m^2/s] |",
        "|---:|" + "---:|---:|" * len(limits) + "---:|",
    ]
    for k, radius in enumerate(limits[0].radii):
        cells = []
        for lim in limits:
            cells += [_num(lim.rows[k].critical_speed, ".3f"), _num(lim.gaps[k], ".4f")]
        scaled = ", ".join(_num(lim.gaps[k] * radius, ".2f") for lim in limits)
        lines.append(f"| {radius:g} | " + " | ".join(cells) + f" | {scaled} |")
    cells = []
    for lim in limits:
        cells += [_num(lim.track.critical_speed, ".3f"), "0"]
    lines.append("| track (inf) | " + " | ".join(cells) + " | - |")
    return "\n".join(lines)


def _frame_note(rows: Sequence[VehicleRow]) -> str:
    amps = [r.mode["frame/lateral"][0] for r in rows if "frame/lateral" in r.mode]
    if amps and min(amps) > 1.0:
        return (
            f" (the frame's lateral velocity is {min(amps):.1f} to {max(amps):.1f} x the front "
            "wheelset's relative one: the wheelsets move mostly with the frame)"
        )
    return ""


def _trend(limits: Sequence[RadiusLimit]) -> str:
    def monotone(lim: RadiusLimit) -> bool:
        g = lim.gaps
        return all(b < a for a, b in zip(g, g[1:], strict=False))

    if all(monotone(lim) for lim in limits):
        return "shrinks monotonically with r_r for both kinematics"
    bad = ", ".join(lim.kinematics for lim in limits if not monotone(lim))
    return f"does NOT shrink monotonically ({bad} kinematics)"


def _step(limits: Sequence[RadiusLimit]) -> str:
    r = limits[0].radii
    return f"{r[1] / r[0]:g}" if len(r) > 1 else "-"


def _grid(case: NonlinearCase) -> str:
    return ", ".join(f"{v:g}" for v in case.speeds) if case.points else "-"


def _bracket(case: NonlinearCase) -> str:
    n = case.nonlinear
    if n.speed is None or n.bracket is None:
        return n.reason or "-"
    return f"{n.speed:g} ({n.bracket[0]:g}, {n.bracket[1]:g}]"


def _speeds_at(speeds: Sequence[float]) -> str:
    return "no" if not speeds else "YES at " + ", ".join(f"{v:g}" for v in speeds)


def _mm(outcome: RunOutcome | None) -> str:
    if outcome is None or not outcome.hunting:
        return "0"
    return _num(1e3 * outcome.amplitude, ".2f")


def _same_cycle(point: SweepPoint) -> bool:
    """Both branches hunt, amplitudes within the classification's 2 % [-]."""
    s, la = point.small, point.large
    if s is None or la is None or not (s.hunting and la.hunting):
        return False
    a, b = s.amplitude, la.amplitude
    return math.isfinite(a) and math.isfinite(b) and abs(a - b) <= 0.02 * max(a, b)


def _top_cells(case: NonlinearCase) -> str:
    top = case.top
    if top is None:
        return "- | - | -"
    both = _same_cycle(top)
    amp = f"{_mm(top.large)} (both)" if both else f"{_mm(top.small)} / {_mm(top.large)}"
    vc = case.linear_critical
    ratio = "-" if vc is None else f"{top.speed / vc:.3f}"
    return f"{top.speed:g} ({ratio}) | {amp} | {_num(top.frequency, '.3f')}"


def _nonlinear_table(rec: BogieSectionRecord) -> str:
    lines = [
        "| support | kinematics | linear V_c [m/s] | grid [m/s] | nonlinear critical speed "
        "(bracket) [m/s] | hard loss of stability (large v0 hunts below V_c) | hunting below "
        "V_c, either v0 | top speed [m/s] (/ V_c) | amplitude there, small / large v0 [mm] | "
        "f there [Hz] |",
        "|---|---|---:|---|---|---|---|---:|---:|---:|",
    ]
    for c in rec.nonlinear:
        lines.append(
            f"| {c.support} | {c.kinematics} | {_num(c.linear_critical, '.2f')} | {_grid(c)} | "
            f"{_bracket(c)} | {_speeds_at(c.hard_loss)} | {_speeds_at(c.hunting_below)} | "
            f"{_top_cells(c)} |"
        )
    return "\n".join(lines)


def _case(rec: BogieSectionRecord, support: str, kinematics: str) -> NonlinearCase | None:
    for c in rec.nonlinear:
        if c.support == support and c.kinematics == kinematics:
            return c
    return None


def _nonlinear_ratios(rec: BogieSectionRecord) -> str:
    """Rig / track of the nonlinear critical speeds beside the linear V_c's, per kinematics,
    and the range of the ratio the two brackets allow."""
    parts = []
    for kin in KINEMATICS:
        t, r = _case(rec, "track", kin), _case(rec, "rollers", kin)
        if t is None or r is None or t.nonlinear.bracket is None or r.nonlinear.bracket is None:
            parts.append(f"{kin}: not bracketed")
            continue
        q_nl = _ratio(r.nonlinear.speed, t.nonlinear.speed)
        q_lin = _ratio(r.linear_critical, t.linear_critical)
        (t_lo, t_hi), (r_lo, r_hi) = t.nonlinear.bracket, r.nonlinear.bracket
        lo, hi = r_lo / t_hi, r_hi / t_lo
        inside = q_lin is not None and lo <= q_lin <= hi
        parts.append(
            f"{kin}: {_num(q_nl, '.4f')} against the linear V_c's {_num(q_lin, '.4f')} "
            f"(the brackets allow {lo:.3f} to {hi:.3f}, "
            f"{'which holds' if inside else 'which does NOT hold'} the linear ratio)"
        )
    return "; ".join(parts)


def _hopf_note(rec: BogieSectionRecord) -> str:
    swept = [c for c in rec.nonlinear if c.points]
    small, large = (1e3 * v for v in rec.disturbances)
    below = [c for c in swept if c.hunting_below]
    holds = [
        c
        for c in swept
        if c.nonlinear.bracket is not None
        and c.linear_critical is not None
        and c.nonlinear.bracket[0] < c.linear_critical <= c.nonlinear.bracket[1]
    ]
    benchmark = (
        "These sweeps start from the front wheelset displaced alone; the flange limit cycle "
        "below the Hopf speed (the benchmark's hard loss of stability, above) is reached only "
        "from the cycle itself (docs/ERRATA.md section 4)."
    )
    if not swept:
        return "No case has a linear V_c to sweep around. " + benchmark
    if below:
        where = "; ".join(
            f"{c.support}, {c.kinematics} at {', '.join(f'{v:g}' for v in c.hunting_below)} m/s"
            for c in below
        )
        return f"Runs hunt BELOW the linear V_c ({where}): not a supercritical Hopf point. " + (
            benchmark
        )
    tops = [c.top for c in swept if c.top is not None]
    same = all(_same_cycle(p) for p in tops)
    inside = all(
        p.large is not None and p.large.amplitude < rec.clearance for p in tops if _same_cycle(p)
    )
    cycle = ""
    if same:
        cycle = "; at the top speed both disturbances reach one limit cycle" + (
            f", inside the flange clearance ({1e3 * rec.clearance:g} mm)" if inside else ""
        )
    return (
        "In no case does a run of these sweeps hunt below the "
        f"linear V_c from either disturbance (v0 = {small:g} mm and {large:g} mm = "
        f"{LARGE_DISTURBANCE_FACTOR:g} x the flange clearance){cycle}; "
        f"{len(holds)} of {len(swept)} brackets hold the linear V_c. " + benchmark
    )


def _benchmark_table(b: BenchmarkRecord) -> str:
    lines = [
        "| source | kinematics | Hopf speed [m/s] | from the published | f [Hz] |",
        "|---|---|---:|---:|---:|",
        f"| published (Hassard, medium axle distance) | knife edge | {b.published:.2f} | - | - |",
    ]
    for p in b.points:
        dev = "-" if p.deviation is None else f"{100.0 * p.deviation:+.2f} %"
        lines.append(
            f"| ours (MuJoCo bogie, any-model) | {p.kinematics} | {_num(p.speed, '.2f')} | "
            f"{dev} | {_num(p.frequency, '.3f')} |"
        )
    own = 100.0 * (b.independent_speed / b.published - 1.0)
    lines.append(
        f"| independent seven-freedom model (numpy) | knife edge | {b.independent_speed:.2f} | "
        f"{own:+.2f} % | {b.independent_frequency:.3f} |"
    )
    return "\n".join(lines)


def _benchmark_mode(b: BenchmarkRecord) -> str:
    ours = b.point("knife-edge").mode
    lines = [
        "| freedom | ours: amplitude | ours: phase [deg] | independent: amplitude | "
        "independent: phase [deg] |",
        "|---|---:|---:|---:|---:|",
    ]
    for name in BENCHMARK_FREEDOMS:
        a, ph = ours.get(name, (math.nan, math.nan))
        ia, iph = b.independent_mode[name]
        unit = " [rad/m]" if name.endswith(("yaw", "roll")) else ""
        lines.append(f"| {name}{unit} | {a:.3f} | {ph:+.1f} | {ia:.3f} | {iph:+.1f} |")
    return "\n".join(lines)


def _benchmark_bifurcation(b: BenchmarkRecord, clearance: float) -> str:
    lines = [
        "| V [m/s] | V [km/h] | lower branch: 0.5 mm start [mm] | lower branch: "
        f"{1e3 * LARGE_DISTURBANCE_FACTOR * clearance:g} mm start [mm] |",
        "|---:|---:|---:|---:|",
    ]
    for p in b.sweep:
        lines.append(f"| {p.speed:.2f} | {3.6 * p.speed:.0f} | {_mm(p.small)} | {_mm(p.large)} |")
    lines += [
        "",
        f"| V [m/s] | upper branch from {BRANCH_START:g} m/s: settled amplitude [mm] | on the "
        "flange cycle |",
        "|---:|---:|---|",
    ]
    for q in b.branch:
        lines.append(
            f"| {q.speed:g} | {1e3 * q.amplitude:.2f} | {'yes' if q.on_branch else 'no'} |"
        )
    return "\n".join(lines)


def _benchmark_text(b: BenchmarkRecord, rec: BogieSectionRecord) -> list[str]:
    knife = b.point("knife-edge")
    fold = b.fold
    hopf = knife.speed
    if fold.speed is None or fold.bracket is None or hopf is None:
        loss = "the upper branch was not held at any grid speed"
    else:
        hard = fold.speed < hopf
        loss = (
            f"the flange cycle, once reached, persists down to the fold in "
            f"({fold.bracket[0]:g}, {fold.bracket[1]:g}] m/s, "
            + (
                f"below the Hopf speed {hopf:.2f} m/s: between them a small disturbance decays "
                "while the flange cycle is stable, the hard loss of stability"
                if hard
                else f"not below the Hopf speed {hopf:.2f} m/s: no hard loss of stability"
            )
        )
    low = [p for p in b.sweep if abs(p.speed - 220.0 / 3.6) < 1e-9]
    high = [p for p in b.sweep if abs(p.speed - 260.0 / 3.6) < 1e-9]
    demo = ""
    if low and high:
        survives = not any(o is not None and o.hunting for o in (low[0].small, low[0].large))
        hunts = all(o is not None and o.hunting for o in (high[0].small, high[0].large))
        takes = "takes over" if hunts else "does NOT take over"
        demo = (
            f"At 220 km/h the straight run {'survives' if survives else 'does NOT survive'} "
            f"both disturbances; at 260 km/h hunting {takes}"
            f" ({_mm(high[0].large)} mm, the flange dead band being {1e3 * rec.clearance:g} mm), "
            "as published. "
        )
    return [
        "### The Cooperrider benchmark",
        "Cooperrider's bogie in Kaas-Petersen's form, with a RECONSTRUCTED parameter set (the "
        "printed table was not at hand; every value's source and status in "
        "`models/params/cooperrider_bogie.toml` and `models/vehicles/bogie.toml`, the "
        "sensitivity of the Hopf point to each uncertain value in docs/ERRATA.md section 4). "
        "Track, creep law `vermeulen-johnson` with the benchmark's prescribed coefficients "
        "f = G pi a_e b_e / c (linear at the centred state); `knife-edge` is the benchmark's "
        "kinematics (conical wheels on knife-edge rails, no gravitational stiffness, no spin), "
        "`paper` and `exact` the dicone on the crowned rail:",
        _benchmark_table(b),
        "The hunting mode at the Hopf point (knife edge), the benchmark's absolute freedoms "
        "(the wheelsets' relative joints plus the frame's motion at their axles): velocity "
        "amplitude and phase relative to the front wheelset's lateral motion (phase > 0 leads):",
        _benchmark_mode(b),
        "The bifurcation diagram on track (knife edge): the lower branch from the sweep (front "
        "wheelset displaced; settled amplitude of its absolute lateral displacement, 0: back to "
        "the centre), and the upper branch, the flange limit cycle reached at "
        f"{BRANCH_START:g} m/s, slowed to V and held {BRANCH_HOLD:g} s (`analysis.hunting."
        f"fold`). {demo}Going down, {loss}.",
        _benchmark_bifurcation(b, rec.clearance),
    ]


def render(rec: BogieSectionRecord, figure_names: dict[str, str]) -> str:
    """The section's markdown (``figure_names[FIGURE]``: the figure's file name, if drawn)."""
    origin = (
        "the shipped vehicle `bogie` on the report's parameter set"
        if rec.from_report_set
        else f"the shipped vehicle `{DEFAULT_BOGIE}` on its own set (the report's set is not "
        "the bogie's)"
    )
    ratios = "; ".join(
        f"{lim.kinematics}: " + ", ".join(_num(q, ".2f") for q in lim.gap_ratios)
        for lim in rec.limits
    )
    smallest = "; ".join(
        f"{lim.kinematics} {_num(lim.gaps[-1], '.4f')} m/s at r_r = {lim.radii[-1]:g} m"
        for lim in rec.limits
    )
    error = rec.benchmark_error
    if error is None:
        status = f"the computed track V_c is missing ({_row(rec.bogie, 'track', 'paper').reason})"
    else:
        verdict = "REPRODUCED" if abs(error) <= BENCHMARK_TOLERANCE else "NOT reproduced"
        # computed_hopf: the knife-edge Hopf point of the benchmark block
        status = (
            f"{verdict}: computed {rec.computed_hopf:.2f} m/s against the published "
            f"{rec.published_hopf:.2f} m/s ({100.0 * error:+.1f} %, acceptance "
            f"{100.0 * BENCHMARK_TOLERANCE:g} %)"
        )
    parts = [
        "## The bogie on track and on the four-roller rig",
        f"Two wheelsets under a frame (lateral, yaw, roll), secondary suspension to a fixed car "
        f"body: {origin}, `{source_name(rec.source)}`; wheelbase {rec.wheelbase:g} m; on the "
        "rig each "
        f"wheelset has its own ideal roller pair of radius r_r = {rec.roller_radius:g} m. "
        "Linear critical speeds from the bogie's MuJoCo model itself "
        "(`wheelset_mj.analysis.stability.any_model`: `mjd_transitionFD` with the native "
        "contact, least-damped hunting eigenvalue, brentq), creep law "
        f"`{rec.creep_model}` (the benchmark's; no spin terms):",
        _bogie_table(rec.bogie),
        "Rollers against track, the bogie beside the single wheelset of the same set on its "
        "primary suspension (frame welded to the car body, one wheelset), same law and r_r:",
        _ratio_table(rec),
        "The hunting mode at V_c: velocity amplitudes relative to the front wheelset's lateral "
        "velocity, and phases. The wheelsets' dofs are their joints RELATIVE to the frame "
        "(`models/vehicles/bogie.toml`), the frame's are absolute" + _frame_note(rec.bogie) + ":",
        _mode_table(rec.bogie),
        f"With `{rec.other_creep_model}` (Kalker's linear law, spin included):",
        _bogie_table(rec.bogie_other),
        "Roller radius -> infinity (`roller_radius_limit`, ideal rollers; radii of "
        f"{0.5 * rec.wheelbase:g} m and more would overlap on a real rig, here they are a "
        f"limit study): the gap to the track {_trend(rec.limits)}, the smallest being "
        f"{smallest}; successive gap ratios per x{_step(rec.limits)} in r_r ({ratios}), against "
        f"{_step(rec.limits)} for a gap of first order in 1/r_r.",
        _limit_table(rec.limits),
        "Benchmark (Cooperrider's bogie as in Kaas-Petersen, Hassard's published Hopf point "
        f"for the medium axle distance; track, knife-edge kinematics, `{rec.creep_model}`): "
        f"{status}. The parameter set is a reconstruction "
        "(`models/params/cooperrider_bogie.toml`, docs/ERRATA.md section 4).",
    ]
    if rec.benchmark is not None:
        parts += _benchmark_text(rec.benchmark, rec)
    if rec.nonlinear:
        parts += [
            "Nonlinear: the sweep of `bifurcation --vehicle bogie` (`sweep.sweep_cases`, "
            f"`{rec.creep_model}`, flange dead band and spring; the front wheelset's lateral "
            "displacement relative to the frame classified) at "
            f"{', '.join(f'{f:g}' for f in NONLINEAR_FACTORS)} x each case's linear V_c "
            f"(rounded to {NONLINEAR_ROUNDING:g} m/s), the front wheelset started at "
            f"v0 = {1e3 * rec.disturbances[0]:g} mm and {1e3 * rec.disturbances[1]:g} mm; the "
            "nonlinear critical speed is the lowest grid speed at which a run hunts, its "
            "bracket's lower end the highest grid speed below it at which both decay:",
            _nonlinear_table(rec),
            f"Rig / track, the nonlinear critical speeds: {_nonlinear_ratios(rec)}. "
            + _hopf_note(rec),
        ]
    figure = figure_names.get(FIGURE)
    if figure:
        parts.append(
            f"![the bogie's critical speeds on track and rig; the gap against r_r]({figure})"
        )
    return "\n\n".join(parts)
