"""One vehicle over an irregular track and on a roller rig playing the same track back.

The rig's roller pairs move as a hydraulic rig plays the track back at x = V t (alignment,
level and cross level of each wheelset's place; no gauge: a rigid roller pair has none,
``wheelset_mj.track.support``), so the vehicle gets the same excitation on both supports; what
differs is the support itself (the rollers' curvature 1/r_r, their surfaces' motion). The
track's gauge channel is left out on both, so that the comparison holds the excitation equal.

Per run (``PlaybackRun``), after the first ``SETTLE`` s (the 10 m fade-in and the transient):

- response spectra (``analysis.spectrum.welch_spectrum``, ``SEGMENT`` s segments, kept up to
  ``F_MAX``) of the leading wheelset's lateral displacement [m] and of one point's lateral and
  vertical acceleration [m/s^2] (``point``: the car's floor centre, a bogie's frame centre, the
  single wheelset's axle centre);
- ride comfort at that point (``ride_comfort.point_comfort``: EN 12299's N_MV, Sperling's Wz);
- EN 14363's sliding rms of sum Y (``indices``, 100 m windows) of every wheelset, and its
  limit; the band f0 +- 2 Hz about the linear model's least-damped hunting mode at the run's
  speed on its own support, track or rollers of r_r (``en14363_band``: the runs are excited,
  so the lateral displacement's spectral peak is the track's long wavelengths), or the
  spectral peak where that mode grows;
- the point's acceleration itself (``time``, ``acceleration``), for checks by hand.

``band_ratios(rig, track, channel)``: per band of ``BANDS`` (octaves below 20 Hz) the rig's
band rms over the track's, sqrt(integral P_rig / integral P_track) [-] (1: the rig gives the
track's response in that band).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from wheelset_mj.analysis.ride_comfort import floor_points, point_comfort
from wheelset_mj.analysis.spectrum import sample_rate, welch_spectrum
from wheelset_mj.config.params import Params
from wheelset_mj.errors import WheelsetError
from wheelset_mj.models.builder import WHEELSET_BODY
from wheelset_mj.track import TrackIrregularity, spectrum_by_name, synthesize

SETTLE = 3.0  # [s] left out of every series
SEGMENT = 8.0  # [s] Welch segments (0.125 Hz resolution)
F_MAX = 30.0  # [Hz] spectra kept up to
SAMPLE_RATE = 400.0  # [Hz]
BANDS: tuple[tuple[float, float], ...] = (
    (0.5, 1.0),
    (1.0, 2.0),
    (2.0, 4.0),
    (4.0, 8.0),
    (8.0, 16.0),
    (16.0, 20.0),
)
CHANNELS = ("lateral", "point_y", "point_z")
UNITS = {"lateral": "m", "point_y": "m/s^2", "point_z": "m/s^2"}
START = 20.0  # [m] track distance of the vehicle's centre at t = 0 (its rear wheels on it)


@dataclass(frozen=True)
class PlaybackTrack:
    """The irregular track of a study: ``spectrum`` (``KIND:LEVEL``), ``seed``, wavelength
    ``band`` [m], sampling ``step`` [m]."""

    spectrum: str = "german:low"
    seed: int = 1
    band: tuple[float, float] = (3.0, 70.0)
    step: float = 0.25

    def synthesize(self, length: float) -> TrackIrregularity:
        """The track over ``length`` [m], its gauge channel zeroed (module docstring)."""
        track = synthesize(
            spectrum_by_name(self.spectrum), length, self.step, self.seed, band=self.band
        )
        return dataclasses.replace(track, gauge=np.zeros_like(track.gauge))


@dataclass(frozen=True)
class PlaybackRun:
    """One run (module docstring); ``roller_radius`` inf on track; ``reason`` when it did not
    complete (then the spectra are empty)."""

    label: str
    roller_radius: float  # [m]
    status: str
    reason: str
    point: str  # what the point is, in words
    frequency: np.ndarray  # [Hz]
    spectra: dict[str, np.ndarray]  # channel -> PSD [unit^2/Hz]
    comfort: dict[str, Any]  # ``ride_comfort.point_comfort``
    sum_y_rms: dict[str, float | None]  # wheelset -> EN 14363 sliding rms max [N]
    sum_y_limit: float  # [N]
    en14363_frequency: float | None  # [Hz], the leading wheelset's band centre
    time: np.ndarray  # [s], after SETTLE
    acceleration: np.ndarray  # (n, 3) [m/s^2] at the point
    en14363_source: str = ""  # ``en14363_band.CentreSource`` value of the leading wheelset
    en14363_note: str = ""  # where its band centre came from, one line


def band_power(frequency: np.ndarray, psd: np.ndarray, lo: float, hi: float) -> float:
    """The integral of ``psd`` over [lo, hi) Hz (trapezoids on the lines inside)."""
    inside = (frequency >= lo) & (frequency < hi)
    return float(np.trapezoid(psd[inside], frequency[inside]))


def band_ratios(rig: PlaybackRun, track: PlaybackRun, channel: str) -> list[float | None]:
    """Per band of ``BANDS``: the rig's band rms over the track's [-] (None without runs)."""
    if channel not in rig.spectra or channel not in track.spectra:
        return [None] * len(BANDS)
    out: list[float | None] = []
    for lo, hi in BANDS:
        p_track = band_power(track.frequency, track.spectra[channel], lo, hi)
        p_rig = band_power(rig.frequency, rig.spectra[channel], lo, hi)
        out.append(math.sqrt(p_rig / p_track) if p_track > 0.0 else None)
    return out


def rms_ratio(rig: PlaybackRun, track: PlaybackRun, channel: str, lo: float, hi: float) -> float:
    """The rig's rms over the track's of ``channel`` over [lo, hi) Hz [-]."""
    p_track = band_power(track.frequency, track.spectra[channel], lo, hi)
    return math.sqrt(band_power(rig.frequency, rig.spectra[channel], lo, hi) / p_track)


def _sum_y(
    sim: Any, result: Any, params: Params, check_rollers: bool
) -> tuple[dict[str, float | None], float, dict[str, Any]]:
    """EN 14363's sliding rms max of sum Y per wheelset, its limit and the leading wheelset's
    indices (``analysis.indices``; the band centre by ``en14363_band.simulation_rule``)."""
    from wheelset_mj.analysis.en14363_band import simulation_rule
    from wheelset_mj.analysis.indices import summary_indices, wheelset_indices

    n = result.time.size
    record = np.asarray(sim.samples.wheels[:n])
    rule = simulation_rule(sim, check_rollers=check_rollers)
    if sim.fleet is None:
        entries = {"wheelset": summary_indices(result, params, record=record, rule=rule)}
    else:
        per_ws = {w.name: w.params for w in sim.fleet.built.wheelsets}
        entries = wheelset_indices(result, record, per_ws, rule=rule)
    lead = entries[next(iter(entries))]
    rms = {name: e["en14363_sum_y_rms_max"] for name, e in entries.items()}
    return rms, float(lead["en14363_limit"]), lead


def playback_run(
    label: str,
    params: Params,
    vehicle: str | None,
    track: TrackIrregularity,
    speed: float,
    duration: float,
    roller_radius: float = math.inf,
) -> PlaybackRun:
    """One run of ``vehicle`` (None: the single wheelset of ``params``) on track
    (``roller_radius`` inf) or on ideal rollers of ``roller_radius`` [m] playing ``track``
    back."""
    from wheelset_mj.sim.accelerations import PointAccelerations
    from wheelset_mj.sim.simulation import Simulation
    from wheelset_mj.vehicles.data import load_vehicle

    data = None if vehicle is None else load_vehicle(vehicle)
    if math.isinf(roller_radius):
        run_params = params.with_support("track")
    else:
        run_params = params.with_support("rollers").with_overrides(
            [f"support.roller_radius={roller_radius!r}"]
        )
    floor = floor_points(data, params.wheelset.rolling_radius)
    if floor:
        point = "the car-body floor centre"
        points = {"point": floor["floor_centre"]}
    elif data is None:
        point = "the wheelset's axle centre"
        points = {"point": (WHEELSET_BODY, (0.0, 0.0, 0.0))}
    else:
        top = next(b for b in data.bodies if b.parent == "world")
        point = f"the centre of '{top.name}'"
        points = {"point": (top.name, (0.0, 0.0, 0.0))}
    acc = PointAccelerations(points)
    empty = np.zeros(0)
    try:
        sim = Simulation(
            run_params, speed=speed, vehicle=data, irregularity=track,
            irregularity_start=START, check_rollers=roller_radius < 2.0,
        )  # fmt: skip
        result = sim.run(duration, sample_rate=SAMPLE_RATE, observers=(acc,))
    except WheelsetError as exc:
        return PlaybackRun(
            label, roller_radius, "failed", str(exc), point, empty, {}, {}, {}, 0.0, None,
            empty, np.zeros((0, 3)),
        )  # fmt: skip
    keep = acc.time > SETTLE
    t, a = acc.time[keep], acc.series["point"][keep]
    if result.status.value != "completed":
        return PlaybackRun(
            label, roller_radius, result.status.value, result.message, point, empty, {}, {}, {},
            0.0, None, t, a,
        )  # fmt: skip
    series = {
        "lateral": result.lateral[result.time > SETTLE],
        "point_y": a[:, 1],
        "point_z": a[:, 2],
    }
    spectra = {}
    frequency = empty
    fs = sample_rate(t)
    for name, values in series.items():
        s = welch_spectrum(name, values, fs, UNITS[name], SEGMENT)
        inside = s.frequency <= F_MAX
        frequency = s.frequency[inside]
        spectra[name] = s.psd[inside]
    rms, limit, lead = _sum_y(sim, result, run_params, roller_radius < 2.0)
    comfort = point_comfort(acc.time, acc.series["point"], discard=SETTLE)
    return PlaybackRun(
        label, roller_radius, "completed", "", point, frequency, spectra, comfort, rms, limit,
        lead["en14363_frequency"], t, a, lead["en14363_frequency_source"] or "",
        lead["en14363_frequency_note"] or "",
    )  # fmt: skip


@dataclass(frozen=True)
class VehiclePlayback:
    """One vehicle on track and on the rigs (``rigs`` in ``radii`` order)."""

    vehicle: str
    params_name: str
    track: PlaybackRun
    rigs: tuple[PlaybackRun, ...]


def vehicle_playback(
    vehicle: str | None,
    params: Params,
    radii: Sequence[float],
    track: TrackIrregularity,
    speed: float,
    duration: float,
    progress: Callable[[str], None] | None = None,
) -> VehiclePlayback:
    """``vehicle`` (None: the single wheelset) on track and on each rig of ``radii`` [m]."""
    name = vehicle or "wheelset"

    def say(text: str) -> None:
        if progress is not None:
            progress(f"{name}: {text}")

    say("on track")
    on_track = playback_run("track", params, vehicle, track, speed, duration)
    rigs = []
    for r in radii:
        say(f"on rollers of {r:g} m")
        rigs.append(playback_run(f"r_r {r:g} m", params, vehicle, track, speed, duration, r))
    params_name = params.source.rsplit("/", 1)[-1].removesuffix(".toml")
    return VehiclePlayback(name, params_name, on_track, tuple(rigs))


__all__ = [
    "BANDS",
    "CHANNELS",
    "PlaybackRun",
    "PlaybackTrack",
    "VehiclePlayback",
    "band_power",
    "band_ratios",
    "playback_run",
    "rms_ratio",
    "vehicle_playback",
]
