"""Study (not a test): one wheelset over an irregular track and on roller rigs playing it back.

The reference dicone wheelset runs ``--duration`` s at ``--speed`` over a German low-level track
(seed ``--seed``, wavelengths 3-70 m; its gauge channel left out, since a rigid roller pair
cannot play it back), on
track and on ideal rollers of each radius in ``--radii`` whose pairs play the same track back
at x = V t (``wheelset_mj.track.support``). Per support it prints the rms of the lateral
displacement over 0.5-20 Hz (Welch PSD of the last ``duration - 2`` s) and its ratio to the
track's, and the largest deviation of the rig's PSD from the track's over the octave bands
below 20 Hz.

Usage: python scripts/irregular_rig_vs_track.py [--speed 30] [--duration 20] [--radii ...]
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np
from scipy import signal

from wheelset_mj.config.params import reference_params
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.track import spectrum_by_name, synthesize

BANDS = ((0.5, 1.0), (1.0, 2.0), (2.0, 4.0), (4.0, 8.0), (8.0, 16.0), (16.0, 20.0))


def _psd(result, settle: float) -> tuple[np.ndarray, np.ndarray]:
    keep = result.time > settle
    t = result.time[keep]
    fs = 1.0 / (t[1] - t[0])
    return signal.welch(result.lateral[keep], fs=fs, nperseg=int(4 * fs))


def _band(f: np.ndarray, p: np.ndarray, lo: float, hi: float) -> float:
    inside = (f >= lo) & (f < hi)
    return float(np.trapezoid(p[inside], f[inside]))


def main() -> None:
    """Print one table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speed", type=float, default=30.0)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--radii", type=float, nargs="*", default=[0.45, 0.6, 0.9, 3.0, 10.0])
    args = ap.parse_args()
    length = args.speed * args.duration + 100.0
    track = synthesize(spectrum_by_name("german:low"), length, 0.25, args.seed, band=(3.0, 70.0))
    track = dataclasses.replace(track, gauge=np.zeros_like(track.gauge))
    base = reference_params()
    runs = {"track": base.with_support("track")}
    for r in args.radii:
        rig = base.with_support("rollers").with_overrides([f"support.roller_radius={r}"])
        runs[f"rollers r_r = {r:g} m"] = rig
    psd = {}
    for name, params in runs.items():
        sim = Simulation(params, speed=args.speed, irregularity=track)
        result = sim.run(args.duration, sample_rate=200.0)
        psd[name] = _psd(result, 2.0)
    f, p_track = psd["track"]
    rms_track = _band(f, p_track, 0.5, 20.0) ** 0.5
    print(f"German low, seed {args.seed}, {args.speed:g} m/s, {args.duration:g} s, no gauge")
    print("| support | lateral rms 0.5-20 Hz [mm] | ratio to track | worst octave band |")
    print("|---|---|---|---|")
    for name, (_, p) in psd.items():
        rms = _band(f, p, 0.5, 20.0) ** 0.5
        worst = max(abs(_band(f, p, lo, hi) / _band(f, p_track, lo, hi) - 1.0) for lo, hi in BANDS)
        print(f"| {name} | {rms * 1e3:.4f} | {rms / rms_track:.4f} | {worst * 100:.1f} % |")


if __name__ == "__main__":
    main()
