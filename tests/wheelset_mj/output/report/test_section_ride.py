"""The report's irregular-track section (``output.report.section_ride``) held against the
physics it reports.

- Rig against track (the acceptance): the single wheelset on rollers playing the track back
  gives the track's response spectrum in every octave band below 20 Hz within 2 % once the
  rollers are large (measured: 1.1 % at 10 m, 0.1 % at 100 m); the band deviation falls
  monotonically with r_r, and as 1/r_r (its product with r_r constant within 15 % from 3 m on);
  at 0.45 m the difference (18.9 % measured) is in the text.
- EN 14363's sliding rms of sum Y converges to the track's as r_r grows (within 1 % at 100 m).
- EN 14363's band centre f0 of every run is the linear model's least-damped hunting mode on
  its own support (``analysis.en14363_band``): the wheelset's on track equals ``linear_mode``
  computed here; on the rigs it falls towards the track's as r_r grows (1.810 Hz at 0.45 m,
  1.650 Hz at 100 m, 1.649 Hz on track); the text shows each.
- Comfort: N_MV and Sperling's Wz equal a hand computation from the stored accelerations
  (weighting in the frequency domain with ISO 8041's transfer functions written out in
  ``tests/wheelset_mj/test_comfort.py``; 5 s windows, the 95th percentile; Wz from numpy's FFT),
  within 1 % and 1e-4.
- The text shows the record's numbers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.wheelset_mj.test_comfort import STANDARD, iso8041
from wheelset_mj.analysis.comfort import sperling_weighting
from wheelset_mj.analysis.rig_playback import band_ratios, rms_ratio
from wheelset_mj.output.report import section_ride as sr
from wheelset_mj.output.report.section_ride import RideSectionRecord


@pytest.fixture(scope="module")
def record(ride_study) -> RideSectionRecord:
    return ride_study.record


def _completed(record: RideSectionRecord):
    wheelset = record.vehicles[0]
    rigs = [r for r in wheelset.rigs if r.status == "completed"]
    assert [r.roller_radius for r in rigs] == list(sr.RADII), [r.reason for r in wheelset.rigs]
    return wheelset, rigs


def test_the_rig_gives_the_track_s_spectrum_within_2_percent_as_the_rollers_grow(
    record: RideSectionRecord,
) -> None:
    wheelset, rigs = _completed(record)
    worst = [sr.worst_band(r, wheelset.track) for r in rigs]
    assert all(a > b for a, b in zip(worst, worst[1:], strict=False)), worst  # monotonic
    by_radius = dict(zip(sr.RADII, worst, strict=True))
    assert by_radius[10.0] < 0.02 and by_radius[100.0] < 0.005
    assert by_radius[0.45] > 0.05  # a real difference at 0.45 m, reported
    scaled = [w * r for w, r in zip(worst, sr.RADII, strict=True) if r >= 3.0]
    assert max(scaled) / min(scaled) < 1.15  # the deficit falls as 1/r_r
    # every band below 20 Hz, not only the worst: each ratio approaches 1
    for band in range(len(sr.BANDS)):
        deviations = [abs(band_ratios(r, wheelset.track, "lateral")[band] - 1.0) for r in rigs]
        assert deviations[-1] < deviations[0]
    text = sr.render(record, {})
    assert f"{100 * by_radius[0.45]:.1f} %" in text


def test_sum_y_rms_converges_to_the_track_s(record: RideSectionRecord) -> None:
    wheelset, rigs = _completed(record)
    track = wheelset.track.sum_y_rms["wheelset"]
    assert track is not None and track > 0.0
    errors = [abs(r.sum_y_rms["wheelset"] / track - 1.0) for r in rigs]
    assert all(a > b for a, b in zip(errors, errors[1:], strict=False)), errors
    assert errors[-1] < 0.01
    for v in record.vehicles:  # every wheelset of every run judged, below the limit
        for run in (v.track, *v.rigs):
            assert run.status == "completed", run.reason
            assert all(s is not None and 0.0 < s < run.sum_y_limit for s in run.sum_y_rms.values())


def _weighted(x: np.ndarray, fs: float, name: str) -> np.ndarray:
    spectrum = np.fft.rfft(x)
    f = np.fft.rfftfreq(x.size, 1.0 / fs)
    h = np.zeros_like(f, dtype=complex)
    h[1:] = iso8041(f[1:], *STANDARD[name])
    return np.fft.irfft(spectrum * h, x.size)


def test_comfort_equals_a_hand_computation_from_the_stored_accelerations(
    record: RideSectionRecord,
) -> None:
    for v in record.vehicles:
        for run in (v.track, *v.rigs):
            t, a = run.time, run.acceleration
            fs = 1.0 / float(np.mean(np.diff(t)))
            n = int(round(5.0 * fs))
            p95 = []
            for axis, name in enumerate(("Wd", "Wd", "Wb")):
                w = _weighted(a[:, axis], fs, name)
                m = w.size // n
                rms = np.sqrt(np.mean(w[: m * n].reshape(m, n) ** 2, axis=1))
                p95.append(float(np.percentile(rms, 95.0)))
            n_mv = 6.0 * math.sqrt(sum(p * p for p in p95))
            assert run.comfort["n_mv"] == pytest.approx(n_mv, rel=0.01), (v.vehicle, run.label)
            x = 100.0 * (a[:, 1] - a[:, 1].mean())  # cm/s^2
            g = 2.0 * np.abs(np.fft.rfft(x)) ** 2 / (fs * x.size)
            f = np.fft.rfftfreq(x.size, 1.0 / fs)
            inside = (f >= 0.5) & (f <= 30.0)
            wz = (2.0 * np.sum(sperling_weighting(f[inside], "lateral") ** 2 * g[inside])
                  * (f[1] - f[0])) ** 0.15  # fmt: skip
            assert run.comfort["sperling_lateral"] == pytest.approx(wz, rel=1e-4)


def test_render_shows_the_record(record: RideSectionRecord) -> None:
    text = sr.render(record, {sr.FIGURE: "ride.png"})
    assert text.startswith("## One irregular track, on track and on a rig playing it back")
    for v in record.vehicles:
        assert f"{v.track.comfort['n_mv']:.3f}" in text
        for run in v.rigs:
            if run.roller_radius in sr.REPORTED:
                ratio = rms_ratio(run, v.track, "lateral", 0.5, 20.0)
                assert f"| rollers {run.roller_radius:g} m | {run.comfort['n_mv']:.3f} |" in text
                assert f"{ratio:.3f} |" in text
    assert "![response spectra on track and rigs](ride.png)" in text


def test_en14363_band_centre_is_each_run_s_linear_hunting_mode(
    record: RideSectionRecord, study_params
) -> None:
    from wheelset_mj.analysis.en14363_band import linear_mode

    wheelset, rigs = _completed(record)
    mode = linear_mode(study_params.with_support("track"), None, record.speed)
    assert mode.growth_rate < 0.0
    assert wheelset.track.en14363_frequency == pytest.approx(mode.frequency, rel=1e-9)
    centres = [r.en14363_frequency for r in rigs]
    assert all(a > b for a, b in zip(centres, centres[1:], strict=False)), centres
    assert centres[-1] == pytest.approx(mode.frequency, rel=1e-3)  # 100 m rollers
    text = sr.render(record, {})
    for v in record.vehicles:
        for run in (v.track, *v.rigs):
            assert run.en14363_source == "linear_mode", (v.vehicle, run.label, run.en14363_note)
            assert run.en14363_note.startswith(f"f0 = {run.en14363_frequency:.4g} Hz")
        assert f"track {v.track.en14363_frequency:.3f} Hz (linear hunting mode)" in text
