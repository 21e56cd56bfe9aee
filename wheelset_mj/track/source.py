"""A run's irregularity from one text: a spectrum with a seed, or a measured file.

``SPECTRUM:LEVEL`` (``german:low``, ``german:high``, ``fra:1`` .. ``fra:6``;
``wheelset_mj.track.spectra.spectrum_by_name``) synthesises a track of the length the run needs
(``synthesize``: every channel over the wavelength band 3-150 m, sampled every 0.25 m, the
given seed); anything else is a measured CSV file (``read_irregularity_csv``), resampled to its
median step (the contact kernel's tables are evenly spaced; linear interpolation between the
measured samples).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wheelset_mj.track.irregularity import CHANNELS, TrackIrregularity
from wheelset_mj.track.measured import read_irregularity_csv
from wheelset_mj.track.spectra import spectrum_by_name
from wheelset_mj.track.synthesis import synthesize

SPECTRUM_KINDS = ("german", "fra")
STEP = 0.25  # [m] synthesis step
BAND = (3.0, 150.0)  # [m] synthesis wavelength band
MARGIN = 60.0  # [m] track beyond the run's reach (the vehicle's length and the fade-in)


def is_spectrum(text: str) -> bool:
    """``text`` names a spectrum (``KIND:LEVEL``), not a file."""
    kind, sep, _ = text.partition(":")
    return bool(sep) and kind in SPECTRUM_KINDS


def irregularity_from_text(
    text: str, seed: int, reach: float, base_dir: Path | None = None
) -> TrackIrregularity:
    """The track of ``text`` (module docstring) covering at least ``reach`` [m] from 0
    (a synthesised track is longer by ``MARGIN`` and at least the band's longest wavelength);
    a relative file path is taken from ``base_dir``."""
    if is_spectrum(text):
        length = max(reach + MARGIN, 2.0 * BAND[1])
        return synthesize(spectrum_by_name(text), length, STEP, int(seed), band=BAND)
    path = Path(text)
    if base_dir is not None and not path.is_absolute():
        path = base_dir / path
    return even(read_irregularity_csv(path))


def even(track: TrackIrregularity) -> TrackIrregularity:
    """``track`` on an evenly spaced grid at its median step (linear interpolation)."""
    d = track.distance
    steps = np.diff(d)
    step = float(np.median(steps))
    if np.allclose(steps, step, rtol=1e-9, atol=0.0):
        return track
    n = int(np.floor((d[-1] - d[0]) / step)) + 1
    grid = d[0] + step * np.arange(n)
    values = {name: np.interp(grid, d, track.channel(name)) for name in CHANNELS}
    return TrackIrregularity(grid, **values, source=f"{track.source} (resampled every {step:g} m)")


__all__ = ["MARGIN", "even", "irregularity_from_text", "is_spectrum"]
