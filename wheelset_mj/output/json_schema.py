"""The versioned JSON of ``simulate --json``: its schema name, the unit of every key, where the
parameters came from, and the shipped JSON Schema file that documents and checks it.

Every payload starts with ``"schema": SIMULATE_SCHEMA`` (``wheelset_mj.simulate/<version>``;
the version grows when a key changes meaning or goes away, not when one is added) and carries
``"units"``: the unit of every numeric key that has one, SI ("-" dimensionless). The blocks are
the same for every vehicle: the run's settings and statistics at the top, the leading
wheelset's railway indices beside them, ``wheelsets`` (per wheelset its indices) and ``wheels``
(per wheel, by its label: "right", "left" for the single wheelset, "<wheelset>/right", ...
for a vehicle). The JSON Schema (draft 2020-12) is ``models/schemas/simulate.schema.json``,
shipped as ``wheelset_mj.data`` (``schema_path``); ``docs/OUTPUTS.md`` shows an example.

Reproducibility: ``params`` names the parameter set (the shipped set's name, or the file's
name, never an absolute path), says whether ``--set`` overrides changed it, and gives the
SHA-256 of its content (the validated values, canonical JSON), so two runs with equal values
have equal hashes wherever their files live.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from wheelset_mj.config.files import data_path
from wheelset_mj.config.params import PARAMS_DIR, Params

SIMULATE_SCHEMA = "wheelset_mj.simulate/1"

SIMULATE_UNITS: dict[str, str] = {
    "speed": "m/s",
    "dt": "s",
    "duration": "s",
    "wall_time": "s",
    "steps_per_second": "1/s",
    "real_time_factor": "-",
    "normal_force_mean": "N",
    "lateral_amplitude": "m",
    "dominant_frequency": "Hz",
    "growth_rate": "1/s",
    "sliding_mean_length": "m",
    "y_over_q_max": "-",
    "sum_y_max": "N",
    "y_over_q_instantaneous_max": "-",
    "sum_y_instantaneous_max": "N",
    "nadal_limit": "-",
    "nadal_flange_angle_deg": "deg",
    "prudhomme_limit": "N",
    "en14363_sum_y_rms_max": "N",
    "en14363_limit": "N",
    "en14363_margin": "N",
    "en14363_frequency": "Hz",
    "en14363_peak_frequency": "Hz",
    "en14363_linear_frequency": "Hz",
    "en14363_linear_growth_rate": "1/s",
    "t_gamma_mean": "N",
    "roller_speed_min": "rad/s",
    "roller_speed_max": "rad/s",
    "roller_torque_rms": "N m",
    "vehicle_speed_start": "m/s",
    "vehicle_speed_end": "m/s",
    "vehicle_impulse": "N s",
    "discard": "s",
    "window": "s",
    "floor_height": "m",
    "offset": "m",
    "n_mv": "-",
    "a_p95": "m/s^2",
    "sperling_lateral": "-",
    "sperling_vertical": "-",
}
"""The unit of every numeric key of ``simulate --json`` (the same in ``wheelsets`` and
``wheels`` entries, and in ``comfort`` and its points)."""


def schema_path(command: str = "simulate") -> Path:
    """The shipped JSON Schema of ``command``'s JSON (``models/schemas/<command>.schema.json``)."""
    return data_path("schemas", f"{command}.schema.json")


def source_name(source: str) -> str:
    """A parameter set's ``source`` (``Params.source``: a file path, maybe marked " (with
    overrides)") as shown to a reader: the file's stem (the shipped set's name), never its
    folder, with the overrides mark kept."""
    mark = " (with overrides)"
    overridden = source.endswith(mark)
    while source.endswith(mark):
        source = source.removesuffix(mark)
    path = Path(source)
    name = path.stem if path.suffix == ".toml" else source
    return name + (mark if overridden else "")


def params_provenance(params: Params) -> dict[str, Any]:
    """``name`` (a shipped set's name, else the file's name), ``shipped`` (bool),
    ``overridden`` (``--set`` or a scenario's ``set`` changed it) and ``sha256`` (of the
    validated values as canonical JSON: equal values, equal hash, wherever the file lives)."""
    source = params.source
    overridden = source.endswith(" (with overrides)")
    while source.endswith(" (with overrides)"):
        source = source.removesuffix(" (with overrides)")
    path = Path(source)
    shipped = path.parent.resolve() == PARAMS_DIR.resolve() if path.suffix == ".toml" else False
    text = json.dumps(params.to_dict(), sort_keys=True, separators=(",", ":"), allow_nan=True)
    return {
        "name": path.stem if path.suffix == ".toml" else source,
        "shipped": shipped,
        "overridden": overridden,
        "sha256": hashlib.sha256(text.encode()).hexdigest(),
    }
