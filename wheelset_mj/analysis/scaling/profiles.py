"""Scaling a parameter set's real profiles (its ``[profiles]`` section) for a 1:phi rig.

Every scaling strategy scales lengths by phi**n_length (``models/scaling/strategies.toml``, row
``length``): a profile is a length in both coordinates, so the rig's wheel and rail profiles are
the full-scale ones with y and z divided by that factor (X_full / X_rig = phi**n). Slopes, and so
contact angles and the equivalent conicity at a scaled amplitude, are unchanged; the rolling
radius difference scales like a length. The section's lengths (nominal radius, gauge, flange-back
spacing and position, gauge height, spline knot spacing) are divided alike; the rail inclination
(a slope) and the canting flag are kept.

The profile files are full scale and the parameter set names them, so the scaled set needs
files of its own: ``scale_profiles`` writes them (plain two-column text in metres, profile
coordinates as ``contact_plugin.geometry.profiles.reader`` returns them: y to the field side,
z downward) into a folder and returns the ``[profiles]`` section naming them by absolute path.
The full profile is written (read with no slope trimming), so the reader trims the scaled file
exactly where it trims the original (trimming depends on slopes only).
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np

from contact_plugin import ProfileKind, ProfileParams, read_profile
from wheelset_mj.atomic import write_text
from wheelset_mj.errors import ParameterError
from wheelset_mj.sim.profile_contact import resolve_profile

__all__ = ["LENGTH_FIELDS", "scale_profiles", "scaled_profile_file"]

# the [profiles] keys that are lengths [m] (divided by the length factor on scaling)
LENGTH_FIELDS = (
    "nominal_radius",
    "gauge",
    "flange_back_spacing",
    "flange_back_position",
    "gauge_height",
    "knot_spacing",
)
NO_TRIM = 1e12  # max_slope for reading the whole profile (the rail's gauge face included)


def scaled_profile_file(
    source: str | Path, kind: ProfileKind, length_factor: float, out: str | Path, note: str = ""
) -> Path:
    """Write profile ``source`` with y and z divided by ``length_factor`` (X_full / X_rig) to
    ``out`` (plain text, metres, profile coordinates); returns the written path."""
    src = resolve_profile(str(source))
    data = read_profile(src, kind=kind, max_slope=NO_TRIM)
    path = Path(out)
    header = [
        f"# {kind.value} profile scaled from {src.name}: y, z divided by {length_factor!r}",
        "# profile coordinates (y [m] to the field side, z [m] downward); units: m",
    ]
    if note:
        header.append(f"# {note}")
    ys, zs = (np.asarray(c, dtype=np.float64) / length_factor for c in (data.y, data.z))
    rows = [f"{float(y)!r} {float(z)!r}" for y, z in zip(ys, zs, strict=True)]
    return write_text(path, "\n".join(header + rows) + "\n", "the scaled profile")


def scale_profiles(
    profiles: ProfileParams, length_factor: float, folder: str | Path, stem: str, note: str = ""
) -> ProfileParams:
    """The ``[profiles]`` section of the rig: its lengths divided by ``length_factor`` and its
    wheel and rail profiles written, scaled, to ``folder/<stem>_wheel.txt`` and
    ``<stem>_rail.txt`` (named by absolute path)."""
    if not (math.isfinite(length_factor) and length_factor > 0.0):
        raise ParameterError(f"length factor must be a finite number > 0, got {length_factor!r}")
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", stem) or "scaled"
    base = Path(folder).resolve()
    wheel = scaled_profile_file(
        profiles.wheel_profile, ProfileKind.WHEEL, length_factor, base / f"{safe}_wheel.txt", note
    )
    rail = scaled_profile_file(
        profiles.rail_profile, ProfileKind.RAIL, length_factor, base / f"{safe}_rail.txt", note
    )

    def scaled(value: float) -> float:
        return float(value) / length_factor

    return dataclasses.replace(
        profiles,
        wheel_profile=str(wheel),
        rail_profile=str(rail),
        nominal_radius=scaled(profiles.nominal_radius),
        gauge=scaled(profiles.gauge),
        flange_back_spacing=scaled(profiles.flange_back_spacing),
        flange_back_position=scaled(profiles.flange_back_position),
        gauge_height=scaled(profiles.gauge_height),
        knot_spacing=scaled(profiles.knot_spacing),
    )
