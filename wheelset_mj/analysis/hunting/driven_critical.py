"""Nonlinear critical speed of the wheelset on a driven roller rig, bracketed finely.

The nonlinear runs are the simulation's (``wheelset_mj.sim.simulation``: exact kinematics, the
contact search of the full model), with the roller and drive states of the rig
(``wheelset_mj.models.rig``; ``ideal`` prescribes the roller speed). A run starts from centred
rolling plus a small lateral disturbance v0 (``DISTURBANCE`` = 0.5 mm) and its growth rate is

    sigma = d ln(A) / dt  [1/s],                                                          (1)

A the local maxima of |v(t)| (``signals.peak_envelope``, one per half period of the hunting
oscillation) after the transient of the other modes (``SETTLE`` s), fitted by least squares
over the rest of the run. sigma > 0: the disturbance grows (the rig hunts at that speed);
sigma < 0: it decays. With the linear creep law the only nonlinearity near the centre is the
exact contact geometry, so at this amplitude sigma(V) crosses zero at the critical speed of
the small-amplitude motion, which the linearisation (``analysis.stability.driven``) predicts;
the two differ by the kinematics' amplitude dependence and the finite disturbance.

Time step. The simulation integrates with MuJoCo's ``implicitfast`` (semi-implicit Euler for
the explicit contact forces), whose error in sigma is first order in the time step h: on the
ideal rig at 76.3 m/s, sigma = -0.0523, -0.0271, -0.0145 1/s at h = 5e-4, 2.5e-4, 1.25e-4 s
(halving h halves the error; amplitude 0.5 mm and 0.05 mm agree to 1e-6 1/s). With
dsigma/dV = 0.151 1/s per m/s that is +0.33 m/s on V_c at the default h. Two runs remove it:
the Richardson extrapolation of the first-order error,

    sigma_0(V) = 2 sigma(V, h / 2) - sigma(V, h)            (error O(h^2)),               (2)

(``extrapolated_growth_rate``: -0.0019 and -0.0020 1/s at 76.3 m/s from the two pairs above;
three times one run's cost), or one run with MuJoCo's RK4 at the same h (``rk4_growth_rate``,
whose error is of fourth order; about 1.6 times one implicitfast run), the brackets' default.
``run_at=growth_rate`` gives the bracket of the simulation as implicitfast runs it at its
default h. ``bracket_on`` brackets on the track or on the set's own rig.

Bracketing (``bracket_critical``): start from a speed bracket [lo, hi] with sigma(lo) < 0 <
sigma(hi) (expanded outward by ``EXPAND`` m/s steps if needed), then repeatedly estimate the
root by linear interpolation of sigma between the bracket ends and run the two speeds
``root -+ tolerance / 2`` (clipped to the bracket): each run's sign moves one end. It stops
when hi - lo <= ``tolerance`` (default 0.05 m/s) or after ``max_rounds``. The bracket is
what the runs' signs prove; the interpolated root is only a best estimate inside it.

Results on the reference set (``scripts/driven_critical_table.py``, tolerance 0.01 m/s; the
linear V_c of ``driven.critical_speeds`` with the same exact kinematics in brackets): ideal
[76.308, 76.318] (76.313); common shaft at 0.2, 1, 5 x J_r the same bracket as ideal (its
sigma differs from the ideal rig's by 2e-8 1/s: decoupled, as the linearisation says);
independent at 0.2 x [76.390, 76.400] (76.396), 1 x [76.682, 76.692] (76.688), 5 x [76.415,
76.425] (76.422). At the default time step (eq 1 as simulated) every bracket lies 0.33-0.39
m/s higher (ideal [76.641, 76.651], independent 1 x [77.074, 77.084]).

SI units: speeds V [m/s], v lateral (y left) [m], sigma [1/s].
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from wheelset_mj.analysis.signals import peak_envelope
from wheelset_mj.analysis.stability.driven import critical_speeds, rig_params
from wheelset_mj.config.params import Params
from wheelset_mj.config.rig import DriveKind, parse_drive_kind
from wheelset_mj.errors import ParameterError

__all__ = [
    "DEFAULT_FACTORS",
    "DISTURBANCE",
    "DURATION",
    "DrivenBracket",
    "GrowthRun",
    "NonlinearRow",
    "NonlinearTable",
    "bracket_critical",
    "bracket_on",
    "brackets",
    "extrapolated_growth_rate",
    "growth_rate",
    "growth_rate_of",
    "nonlinear_table",
    "rk4_growth_rate",
]

DISTURBANCE = 5.0e-4  # v0 [m]: small against the flange clearance, large against round-off
DURATION = 6.0  # [s] per run: ~23 hunting periods at 3.9 Hz
SETTLE = 1.0  # [s] discarded: the other modes' transient (roller loops, vertical, yaw)
SAMPLE_RATE = 400.0  # [Hz]: ~100 samples per hunting period
EXPAND = 1.0  # [m/s] outward step when the start bracket does not bracket
MIN_PEAKS = 8  # envelope peaks needed for a growth rate
DEFAULT_FACTORS = (0.2, 1.0, 5.0)  # x the set's rig.roller_inertia [-]
DEFAULT_DT_SHIFT = 0.6  # [m/s] start bracket above the linear V_c for eq (1) at the default h


@dataclass(frozen=True)
class GrowthRun:
    """One run's growth rate (1) at one speed."""

    speed: float  # V [m/s]
    growth_rate: float  # sigma [1/s] (NaN when the run gave too few peaks)
    peaks: int  # envelope peaks fitted
    status: str  # the run's RunStatus value
    wall_time: float  # [s]

    @property
    def grows(self) -> bool:
        """True when the disturbance grows (sigma > 0) or the run ended unstable."""
        return self.status in ("diverged", "derailed") or self.growth_rate > 0.0


@dataclass(frozen=True)
class DrivenBracket:
    """The nonlinear critical speed of one drive at one roller-inertia factor."""

    drive: DriveKind
    inertia_factor: float  # x the set's rig.roller_inertia [-]
    low: float  # highest speed at which the disturbance decayed [m/s]
    high: float  # lowest speed at which it grew [m/s]
    estimate: float  # sigma's linear-interpolation root inside [low, high] [m/s]
    runs: tuple[GrowthRun, ...]  # every run, in the order made

    @property
    def width(self) -> float:
        """high - low [m/s]."""
        return self.high - self.low

    def contains(self, speed: float, margin: float = 0.0) -> bool:
        """low - margin <= speed <= high + margin."""
        return self.low - margin <= speed <= self.high + margin


def growth_rate_of(
    time: np.ndarray, lateral: np.ndarray, settle: float = SETTLE
) -> tuple[float, int]:
    """(sigma [1/s] of eq (1), peaks fitted) from a lateral series after ``settle`` [s];
    sigma is NaN with fewer than ``MIN_PEAKS`` peaks."""
    t, a = peak_envelope(time, lateral)
    keep = (t >= float(time[0]) + settle) & (a > 0.0)
    count = int(np.count_nonzero(keep))
    if count < MIN_PEAKS:
        return math.nan, count
    slope = np.polyfit(t[keep], np.log(a[keep]), 1)[0]
    return float(slope), count


def growth_rate(
    params: Params,
    speed: float,
    duration: float = DURATION,
    initial_lateral: float = DISTURBANCE,
    creep_model: str = "linear",
    kinematics: str = "exact",
    dt: float | None = None,
    integrator: str = "implicitfast",
) -> GrowthRun:
    """One run of ``params`` (its support and rig as given) at ``speed`` [m/s] with time step
    ``dt`` [s] (None: the simulation's default) and MuJoCo's ``integrator``, and its sigma (1)."""
    from wheelset_mj.sim.simulation import Simulation

    sim = Simulation(
        params, speed, creep_model=creep_model, kinematics=kinematics, dt=dt, integrator=integrator
    )
    result = sim.run(duration, initial_lateral=initial_lateral, sample_rate=SAMPLE_RATE)
    sigma, peaks = growth_rate_of(result.time, result.lateral)
    return GrowthRun(float(speed), sigma, peaks, result.status.value, result.wall_time)


def rk4_growth_rate(params: Params, speed: float, **options: Any) -> GrowthRun:
    """sigma (1) of one run with MuJoCo's RK4 at the default time step: no O(h) bias (module
    docstring, "Time step"), at about 1.6 x the cost of one implicitfast run per simulated
    second against 3 x for the extrapolation (2). The default of ``bracket_critical`` and
    ``bracket_on``; ``options`` are ``growth_rate``'s (duration, initial_lateral, ...)."""
    return growth_rate(params, speed, integrator="rk4", **options)


def extrapolated_growth_rate(
    params: Params,
    speed: float,
    duration: float = DURATION,
    initial_lateral: float = DISTURBANCE,
    creep_model: str = "linear",
    kinematics: str = "exact",
) -> GrowthRun:
    """sigma (1) extrapolated to dt -> 0 (eq 2 of the module docstring): runs at the default
    time step h and at h / 2, ``sigma_0 = 2 sigma(h / 2) - sigma(h)``."""
    from wheelset_mj.sim.simulation import Simulation

    h = Simulation(params, speed, creep_model=creep_model, kinematics=kinematics).dt
    full = growth_rate(params, speed, duration, initial_lateral, creep_model, kinematics, h)
    half = growth_rate(params, speed, duration, initial_lateral, creep_model, kinematics, h / 2)
    unstable = [r.status for r in (full, half) if r.status != "completed"]
    return GrowthRun(
        float(speed),
        2.0 * half.growth_rate - full.growth_rate,
        min(full.peaks, half.peaks),
        unstable[0] if unstable else "completed",
        full.wall_time + half.wall_time,
    )


def _interpolate(lo: GrowthRun, hi: GrowthRun) -> float:
    """Root of sigma's chord between the two ends (the midpoint if a rate is not finite)."""
    s0, s1 = lo.growth_rate, hi.growth_rate
    if not (math.isfinite(s0) and math.isfinite(s1)) or s1 <= s0:
        return 0.5 * (lo.speed + hi.speed)
    return lo.speed + (hi.speed - lo.speed) * (-s0) / (s1 - s0)


def bracket_critical(
    params: Params,
    drive: DriveKind | str,
    inertia_factor: float,
    start: tuple[float, float],
    tolerance: float = 0.05,
    **options: Any,
) -> DrivenBracket:
    """The bracket [low, high] of the nonlinear critical speed of ``params``' wheelset on the
    rig with ``drive`` at ``inertia_factor`` x the roller inertia (``driven.rig_params``), from
    the speed bracket ``start`` = (lo, hi) [m/s] to ``tolerance`` [m/s] (module docstring);
    ``options`` are ``bracket_on``'s (``max_rounds``, ``run_at``, ``progress``)."""
    kind = parse_drive_kind(drive, "drive")
    _check_start(start, tolerance)
    p = rig_params(params, kind, inertia_factor)
    label = f"{kind.value} x{inertia_factor:g}"
    found = bracket_on(p, start, tolerance, label=label, **options)
    return dataclasses.replace(found, drive=kind, inertia_factor=float(inertia_factor))


def bracket_on(
    params: Params,
    start: tuple[float, float],
    tolerance: float = 0.05,
    max_rounds: int = 6,
    run_at: Callable[[Params, float], GrowthRun] | None = None,
    progress: Callable[[str], None] | None = None,
    label: str | None = None,
) -> DrivenBracket:
    """The bracket of the module docstring on ``params``' own support as given: the track, or
    its rollers with its rig (the ideal rig when it has none); the bracket's ``drive`` is the
    rig's drive on rollers and IDEAL on track (where it means nothing). ``run_at(params, V)``:
    the run (default ``rk4_growth_rate``; ``extrapolated_growth_rate`` for eq (2),
    ``growth_rate`` for implicitfast at its own time step, eq (1) as simulated); ``label``
    starts the progress lines (default: the support)."""
    _check_start(start, tolerance)
    low, high, estimate, runs = _bracket(
        params, start, tolerance, max_rounds, run_at, label or params.support.kind.value, progress
    )
    on_rollers = params.support.kind.value == "rollers"
    kind = params.rig_or_ideal.drive if on_rollers else DriveKind.IDEAL
    return DrivenBracket(kind, 1.0, low, high, estimate, runs)


def _check_start(start: tuple[float, float], tolerance: float) -> None:
    lo_v, hi_v = (float(v) for v in start)
    if not (math.isfinite(lo_v) and math.isfinite(hi_v) and 0.0 < lo_v < hi_v):
        raise ParameterError(f"start bracket must be 0 < lo < hi [m/s], got {start!r}")
    if not (math.isfinite(tolerance) and tolerance > 0.0):
        raise ParameterError(f"tolerance must be > 0 [m/s], got {tolerance!r} (e.g. 0.05)")


def _bracket(
    p: Params,
    start: tuple[float, float],
    tolerance: float,
    max_rounds: int,
    run_at: Callable[[Params, float], GrowthRun] | None,
    label: str,
    progress: Callable[[str], None] | None,
) -> tuple[float, float, float, tuple[GrowthRun, ...]]:
    """(low, high, estimate, runs) of the bracketing of the module docstring on ``p``."""
    runner = run_at if run_at is not None else rk4_growth_rate
    runs: list[GrowthRun] = []

    def at(speed: float) -> GrowthRun:
        run = runner(p, speed)
        runs.append(run)
        if progress is not None:
            progress(
                f"{label}: V = {speed:.4f} m/s, sigma = {run.growth_rate:+.5f} 1/s ({run.status})"
            )
        return run

    lo, hi = at(float(start[0])), at(float(start[1]))
    for _ in range(8):  # expand until the ends bracket the sign change
        if lo.grows:
            hi, lo = lo, at(lo.speed - EXPAND)
        elif not hi.grows:
            lo, hi = hi, at(hi.speed + EXPAND)
        else:
            break
    if lo.grows or not hi.grows:
        raise ParameterError(
            f"{label}: no sign change of the growth rate between {lo.speed:g} and "
            f"{hi.speed:g} m/s; give another start bracket"
        )
    for _ in range(max_rounds):
        if hi.speed - lo.speed <= tolerance:
            break
        root = _interpolate(lo, hi)
        half = 0.5 * tolerance
        probes = sorted({min(max(root - half, lo.speed), hi.speed), min(root + half, hi.speed)})
        for v in probes:
            if not lo.speed < v < hi.speed:
                continue
            run = at(v)
            if run.grows:
                hi = run
            else:
                lo = run
    return lo.speed, hi.speed, _interpolate(lo, hi), tuple(runs)


def brackets(
    params: Params,
    cases: Sequence[tuple[DriveKind | str, float]],
    start: tuple[float, float],
    tolerance: float = 0.05,
    run_at: Callable[[Params, float], GrowthRun] | None = None,
    progress: Callable[[str], None] | None = None,
) -> tuple[DrivenBracket, ...]:
    """``bracket_critical`` for each (drive, inertia factor) of ``cases``; each later case starts
    from the previous case's bracket widened by 0.3 m/s each side (the drives move V_c by well
    under 1 %)."""
    out: list[DrivenBracket] = []
    lo, hi = start
    for drive, factor in cases:
        b = bracket_critical(
            params, drive, factor, (lo, hi), tolerance, run_at=run_at, progress=progress
        )
        out.append(b)
        lo, hi = b.low - 0.3, b.high + 0.3
    return tuple(out)


@dataclass(frozen=True)
class NonlinearRow:
    """One drive at one inertia factor: the linear V_c and the two nonlinear brackets."""

    drive: DriveKind
    inertia_factor: float  # x the set's rig.roller_inertia [-] (1 for the ideal rig)
    linear: float  # V_c of ``driven.critical_speeds`` (exact kinematics) [m/s]
    extrapolated: DrivenBracket  # sigma extrapolated to dt -> 0 (eq 2)
    default_dt: DrivenBracket  # sigma as simulated at the default time step (eq 1)


@dataclass(frozen=True)
class NonlinearTable:
    """``nonlinear_table``'s rows (the ideal rig once, then each driven kind x factor)."""

    tolerance: float  # bracket width asked for [m/s]
    roller_inertia: float  # the set's J_r [kg m^2] (factor 1)
    rows: tuple[NonlinearRow, ...]

    def row(self, drive: DriveKind | str, factor: float = 1.0) -> NonlinearRow:
        """The row of ``drive`` at ``factor`` (the ideal rig has one row, any factor)."""
        kind = parse_drive_kind(drive, "drive")
        for r in self.rows:
            if r.drive is kind and (kind is DriveKind.IDEAL or r.inertia_factor == factor):
                return r
        raise ParameterError(f"nonlinear table: no row for {kind.value!r} at factor {factor:g}")


def nonlinear_table(
    params: Params,
    factors: Sequence[float] = DEFAULT_FACTORS,
    tolerance: float = 0.05,
    progress: Callable[[str], None] | None = None,
) -> NonlinearTable:
    """The ideal rig, the common shaft and independent rollers at ``factors`` x the roller
    inertia: per case the linear V_c (``driven.critical_speeds``, exact kinematics) and the
    nonlinear brackets to ``tolerance`` [m/s] on eq (2) (started at V_c -+ 0.3 m/s) and on
    eq (1) at the default time step (started at [V_c, V_c + 0.6 m/s]). ~25-35 s."""
    linear = critical_speeds(params, inertia_factors=factors, kinematics="exact")
    cases = [(DriveKind.IDEAL, 1.0)] + [
        (kind, float(f))
        for kind in (DriveKind.COMMON_SHAFT, DriveKind.INDEPENDENT)
        for f in factors
    ]
    rows = []
    for kind, factor in cases:
        v_lin = linear.row(kind, factor).speed
        if v_lin is None:
            raise ParameterError(
                f"nonlinear table: {kind.value} x{factor:g} has no linear critical speed to "
                "start from; check the set's rig"
            )
        zero = bracket_critical(
            params,
            kind,
            factor,
            (v_lin - 0.3, v_lin + 0.3),
            tolerance,
            run_at=extrapolated_growth_rate,
            progress=progress,
        )
        as_run = bracket_critical(
            params,
            kind,
            factor,
            (v_lin, v_lin + DEFAULT_DT_SHIFT),
            tolerance,
            run_at=growth_rate,
            progress=progress,
        )
        rows.append(NonlinearRow(kind, factor, float(v_lin), zero, as_run))
    return NonlinearTable(float(tolerance), params.rig_or_ideal.roller_inertia, tuple(rows))
