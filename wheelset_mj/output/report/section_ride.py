"""Report section: one irregular track, on track and on rigs that play it back.

The same vehicle at ``SPEED`` over the same irregular track (``TRACK``: German low, a fixed
seed, wavelengths 3-70 m, its gauge channel left out on both supports since a rigid roller pair
cannot play it back) and on ideal roller rigs whose roller pairs play the track back at x = V t
(``wheelset_mj.analysis.rig_playback``): the single wheelset of the report's parameter set on
``RADII`` (the rigs of 0.45, 0.6 and 0.9 m, then 3, 10 and 100 m to see the limit
r_r -> infinity), and the Cooperrider car and bogie (their own set) on ``VEHICLE_RADII``. Runs
of ``DURATION`` s (kept short for the report's time: N_MV is the 95th percentile of only
``(DURATION - SETTLE) / 5`` windows where the standard takes 60), after ``SETTLE`` s.

Shown: response spectra (figure), ride comfort at one point per vehicle (EN 12299's N_MV,
Sperling's Wz), EN 14363's sliding rms of sum Y per wheelset with its band centre f0 per run
(``analysis.en14363_band``: the linear model's least-damped hunting mode on the run's
support), and the rig's band rms over the track's per octave below 20 Hz (where the rig's
response departs from the track's).

``compute`` returns the typed record; ``render`` formats it and computes nothing.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from wheelset_mj.analysis.ride_comfort import FLOOR_HEIGHT
from wheelset_mj.analysis.rig_playback import (
    BANDS,
    SETTLE,
    PlaybackRun,
    PlaybackTrack,
    VehiclePlayback,
    band_ratios,
    rms_ratio,
    vehicle_playback,
)
from wheelset_mj.config.params import Params, load_params

__all__ = ["FIGURE", "RideSectionRecord", "compute", "render"]

FIGURE = "ride"  # key of the section's figure in ``render``'s figure_names
SPEED = 30.0  # [m/s]
DURATION = 30.0  # [s] per run
TRACK = PlaybackTrack("german:low", seed=1, band=(3.0, 70.0))
RADII = (0.45, 0.6, 0.9, 3.0, 10.0, 100.0)  # the wheelset's rigs [m]
REPORTED = (0.45, 0.6, 0.9)  # the rigs of the side-by-side tables [m]
VEHICLE_SET = "cooperrider_bogie"
VEHICLES = ("car", "bogie")
VEHICLE_RADII = (0.45, 0.6, 0.9)
MARGIN = 150.0  # [m] of track beyond the run (the vehicle's length, the start, the fade-in)


@dataclass(frozen=True)
class RideSectionRecord:
    """Everything the section shows (module docstring)."""

    params_name: str
    speed: float  # [m/s]
    duration: float  # [s]
    track: PlaybackTrack
    vehicles: tuple[VehiclePlayback, ...]  # the wheelset first


def compute(params: Params, progress: Callable[[str], None] | None = None) -> RideSectionRecord:
    """The section's runs (module docstring); ``progress`` gets one line per run."""

    def say(text: str) -> None:
        if progress is not None:
            progress(f"irregular track: {text}")

    track = TRACK.synthesize(SPEED * DURATION + MARGIN)
    runs = [vehicle_playback(None, params, RADII, track, SPEED, DURATION, say)]
    vehicle_params = load_params(VEHICLE_SET)
    for vehicle in VEHICLES:
        runs.append(
            vehicle_playback(vehicle, vehicle_params, VEHICLE_RADII, track, SPEED, DURATION, say)
        )
    name = params.source.rsplit("/", 1)[-1].removesuffix(".toml")
    return RideSectionRecord(name, SPEED, DURATION, TRACK, tuple(runs))


def _num(value: float | None, fmt: str) -> str:
    return "-" if value is None or not math.isfinite(value) else format(value, fmt)


def _side_by_side(v: VehiclePlayback) -> str:
    lines = [
        "| support | N_MV | Wz lateral | Wz vertical | a_P95 y [m/s^2] | "
        "sum Y rms max, leading wheelset [kN] | sum Y rms max, all wheelsets [kN] | "
        "lateral rms 0.5-20 Hz, rig / track |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for run in (v.track, *v.rigs):
        if run.roller_radius not in REPORTED and not math.isinf(run.roller_radius):
            continue
        support = "track" if math.isinf(run.roller_radius) else f"rollers {run.roller_radius:g} m"
        if run.status != "completed":
            reason = run.reason.replace("|", "\\|")
            lines.append(f"| {support} | {run.status}: {reason} |" + " |" * 6)
            continue
        c = run.comfort
        p95 = c["a_p95"]["y"] if c.get("a_p95") else None
        sums = [s for s in run.sum_y_rms.values() if s is not None]
        lead = next(iter(run.sum_y_rms.values()), None)
        ratio = "1" if run is v.track else f"{rms_ratio(run, v.track, 'lateral', 0.5, 20.0):.3f}"
        lines.append(
            f"| {support} | {_num(c.get('n_mv'), '.3f')} | "
            f"{_num(c.get('sperling_lateral'), '.3f')} | "
            f"{_num(c.get('sperling_vertical'), '.3f')} | {_num(p95, '.4f')} | "
            f"{_num(None if lead is None else lead / 1e3, '.3f')} | "
            f"{_num(max(sums) / 1e3 if sums else None, '.3f')} | {ratio} |"
        )
    return "\n".join(lines)


def _bands(v: VehiclePlayback, channel: str, radii: tuple[float, ...]) -> str:
    head = " | ".join(f"{lo:g}-{hi:g} Hz" for lo, hi in BANDS)
    lines = [f"| rig | {head} | worst |", "|---|" + "---|" * (len(BANDS) + 1)]
    for run in v.rigs:
        if run.roller_radius not in radii or run.status != "completed":
            continue
        ratios = band_ratios(run, v.track, channel)
        worst = max((abs(r - 1.0) for r in ratios if r is not None), default=None)
        cells = " | ".join(_num(r, ".3f") for r in ratios)
        percent = _num(None if worst is None else 100 * worst, ".1f")
        lines.append(f"| {run.roller_radius:g} m | {cells} | {percent} % |")
    return "\n".join(lines)


def _band_centres(v: VehiclePlayback) -> str:
    """EN 14363's band centre f0 of each shown run and where it came from."""
    sources = {"linear_mode": "linear hunting mode", "spectral_peak": "spectral peak"}
    cells = []
    for run in (v.track, *v.rigs):
        if run.status != "completed" or run.en14363_frequency is None:
            continue
        if run.roller_radius not in REPORTED and not math.isinf(run.roller_radius):
            continue
        support = "track" if math.isinf(run.roller_radius) else f"{run.roller_radius:g} m"
        source = sources.get(run.en14363_source, run.en14363_source)
        cells.append(f"{support} {run.en14363_frequency:.3f} Hz ({source})")
    return "EN 14363 band centre f0: " + ", ".join(cells) + "." if cells else ""


def deficit_at(v: VehiclePlayback, radius: float) -> PlaybackRun | None:
    """The rig run of ``radius`` [m], if it completed."""
    for run in v.rigs:
        if run.roller_radius == radius and run.status == "completed":
            return run
    return None


def render(record: RideSectionRecord, figure_names: dict[str, str]) -> str:
    """The section's markdown (from ``record`` only)."""
    t = record.track
    wheelset = record.vehicles[0]
    parts = [
        "## One irregular track, on track and on a rig playing it back",
        f"The same vehicle at {record.speed:g} m/s over {t.spectrum} track (seed {t.seed}, "
        f"wavelengths {t.band[0]:g}-{t.band[1]:g} m, so excited at "
        f"{record.speed / t.band[1]:.2f}-{record.speed / t.band[0]:.0f} Hz) and on ideal roller "
        "rigs whose roller pairs play that track back at x = V t (each pair's alignment, level "
        "and cross level at its wheelset's place). The gauge channel is left out on both, since "
        "a rigid roller pair cannot play it back: the excitation is the same, only the support "
        f"differs. Runs of {record.duration:g} s, the first {SETTLE:g} s left out: short for the "
        "report's time, so N_MV is the 95th percentile of "
        f"{int((record.duration - SETTLE) // 5)} windows of 5 s where EN 12299 takes 60.",
        f"Ride comfort is taken at one point per vehicle: the car's floor centre ({FLOOR_HEIGHT:g} "
        "m above the rail head, assumed; Wd on x and y, Wb on z), the bogie frame's centre and the "
        "single wheelset's axle centre. On the bogie and the wheelset the indices are not a "
        "passenger's comfort (EN 12299 rates the car-body floor): they weight the two "
        "supports' responses alike. The car body and the bogie frame have no vertical freedom "
        "in their files, so their vertical indices are near zero. Above "
        f"{record.speed / t.band[0]:.0f} Hz the track holds no excitation and the response is "
        "orders of magnitude down: the band ratios there compare residues. EN 14363's sliding "
        "rms of sum Y: 100 m windows of the sum of a wheelset's lateral forces, band-passed "
        "over f0 +- 2 Hz (from 0.1 Hz), f0 the least-damped hunting mode of the linear model "
        "at the run's speed on its own support (track, or rollers of that radius): the runs "
        "are excited by the track, so the lateral displacement's spectral peak is the "
        "track's long wavelengths, not a hunting frequency (where the linear mode grows, the "
        "run hunts and its spectral peak within half to twice the mode's frequency is taken; "
        "docs/TRACK_IRREGULARITIES.md).",
    ]
    for v in record.vehicles:
        title = "the single wheelset" if v.vehicle == "wheelset" else f"the {v.vehicle}"
        parts += [
            f"**{title[0].upper() + title[1:]}** (`{v.params_name}`), at {v.track.point}:",
            _side_by_side(v),
            _band_centres(v),
            "Rig band rms over the track's, leading wheelset's lateral displacement:",
            _bands(v, "lateral", REPORTED),
        ]
    radii = tuple(r.roller_radius for r in wheelset.rigs)
    parts += [
        "The single wheelset's convergence as the rollers grow (lateral displacement, band "
        "rms rig / track):",
        _bands(wheelset, "lateral", radii),
    ]
    parts.append(_summary(record))
    if FIGURE in figure_names:
        parts.append(f"![response spectra on track and rigs]({figure_names[FIGURE]})")
    return "\n\n".join(parts)


def worst_band(run: PlaybackRun, track: PlaybackRun, channel: str = "lateral") -> float:
    """The largest |band rms ratio - 1| over ``BANDS`` [-]."""
    return max(abs(r - 1.0) for r in band_ratios(run, track, channel) if r is not None)


def _summary(record: RideSectionRecord) -> str:
    """Where the rig departs from the track, in numbers of the record."""
    wheelset = record.vehicles[0]
    small = deficit_at(wheelset, 0.45)
    if small is None:
        return "The wheelset's 0.45 m rig run did not complete: no comparison."
    scaled = ", ".join(
        f"{run.roller_radius:g} m: {100 * worst_band(run, wheelset.track):.1f} % "
        f"(x r_r = {worst_band(run, wheelset.track) * run.roller_radius:.3f} m)"
        for run in wheelset.rigs
        if run.status == "completed"
    )
    within = [
        run.roller_radius
        for run in wheelset.rigs
        if run.status == "completed" and worst_band(run, wheelset.track) <= 0.02
    ]
    reach = (
        f"within 2 % in every octave from {min(within):g} m on"
        if within
        else "not within 2 % at any radius studied"
    )
    others = "; ".join(
        f"the {v.vehicle} {100 * worst_band(run, v.track):.1f} %"
        for v in record.vehicles[1:]
        if (run := deficit_at(v, 0.45)) is not None
    )
    return (
        f"At 0.45 m the single wheelset's lateral response departs from the track's by up to "
        f"{100 * worst_band(small, wheelset.track):.1f} % in an octave below 20 Hz (its rms over "
        f"0.5-20 Hz is {rms_ratio(small, wheelset.track, 'lateral', 0.5, 20.0):.3f} of the "
        f"track's). The largest band deviation against the roller radius, and times r_r (a "
        f"constant where it falls as 1/r_r): {scaled}; the rig is {reach}. At 0.45 m, the "
        f"Cooperrider vehicles' leading wheelset: {others}."
    )
