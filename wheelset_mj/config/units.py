"""Physical quantities with units: one parser for every place a speed, length, time, force,
mass, angle, torque or acceleration is given (``parse_speed``, ``parse_quantity``), one
formatter for every place a speed is shown.

A quantity is a number with an optional unit; no unit is the SI unit (``QUANTITY_UNITS``: the
units of each dimension, case-sensitive as written there except for speeds; spaces inside a
unit are ignored, so ``20 kN``, ``20kN``, ``2 kN m`` and ``2kNm`` all read).

A speed is a number with an optional unit: ``250km/h``, ``250 km/h``, ``69.4m/s``, ``69.4``
(no unit: m/s, the project's SI default). Units: ``m/s`` (also ``mps``), ``km/h`` (also ``kmh``,
``kph``); case-insensitive. 1 km/h = 1/3.6 m/s exactly. A speed range ``LO:HI:STEP`` takes one
unit for the whole range at its end (``180:300:10km/h``) or the same unit on every part.
"""

from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING

from wheelset_mj.errors import ScenarioError

if TYPE_CHECKING:  # numpy only where a range is built: parsing one value imports it not
    import numpy as np
    from numpy.typing import NDArray

KMH = 1.0 / 3.6  # 1 km/h in m/s
UNITS = {"m/s": 1.0, "mps": 1.0, "km/h": KMH, "kmh": KMH, "kph": KMH}
_NOT_FINITE = frozenset({"nan", "inf", "infinity"})  # spellings float() takes
_SPEED = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Z/]*)\s*$")


def _unit_factor(unit: str, text: str, field: str) -> float:
    factor = UNITS.get(unit.lower()) if unit else 1.0
    if factor is None:
        raise ScenarioError(
            f"{field}: unknown speed unit {unit!r} in {text!r}; use m/s (the default) or km/h, "
            "for example 250km/h"
        )
    return factor


QUANTITY_UNITS: dict[str, dict[str, float]] = {
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "km": 1e3},
    "time": {"s": 1.0, "ms": 1e-3, "us": 1e-6, "min": 60.0, "h": 3600.0},
    "force": {"N": 1.0, "kN": 1e3, "MN": 1e6},
    "mass": {"kg": 1.0, "t": 1e3, "g": 1e-3},
    "angle": {"rad": 1.0, "mrad": 1e-3, "urad": 1e-6, "deg": math.pi / 180.0},
    "torque": {"Nm": 1.0, "kNm": 1e3},
    "acceleration": {"m/s^2": 1.0, "m/s2": 1.0, "km/h/s": KMH},
    "frequency": {"Hz": 1.0, "kHz": 1e3},
}
"""Units per dimension and their factor to the SI unit (the first of each)."""

_EXAMPLES = {
    "length": "5mm",
    "time": "500ms",
    "force": "20kN",
    "mass": "3t",
    "angle": "2mrad",
    "torque": "2kNm",
    "acceleration": "1m/s^2",
    "frequency": "5Hz",
}

_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Z/^0-9 ]*?)\s*$")


def parse_quantity(
    value: str | float | int, dimension: str, field: str, positive: bool = False
) -> float:
    """A quantity of ``dimension`` (a key of ``QUANTITY_UNITS``, or "speed": ``parse_speed``)
    in its SI unit, from a number (SI) or a string with an optional unit (``5mm``, ``20kN``,
    ``0.5 s``, ``2deg``). ``positive``: refuse values <= 0. Raises ``ScenarioError`` in one
    line naming ``field``, the units known and an example."""
    if dimension == "speed":
        return parse_speed(value, field, positive=positive)
    units = QUANTITY_UNITS[dimension]
    si = next(iter(units))
    example = f"for example {_EXAMPLES[dimension]} or a plain number in {si}"
    if isinstance(value, bool):
        raise ScenarioError(f"{field} must be a {dimension}, {example}; got {value!r}")
    if isinstance(value, int | float):
        number, text = float(value), repr(value)
    else:
        text = str(value)
        match = _QUANTITY.match(text)
        if match is None:
            raise ScenarioError(f"{field} must be a {dimension}, {example}; got {text!r}")
        unit = match.group(2).replace(" ", "")
        factor = units.get(unit) if unit else 1.0
        if factor is None:
            raise ScenarioError(
                f"{field}: unknown {dimension} unit {unit!r} in {text!r}; use "
                f"{', '.join(units)} (no unit: {si})"
            )
        number = float(match.group(1)) * factor
    if not math.isfinite(number):
        raise ScenarioError(f"{field} must be finite, got {text}")
    if positive and number <= 0.0:
        raise ScenarioError(f"{field} must be > 0, got {text}")
    return number


def parse_speed(value: str | float | int, field: str = "speed", positive: bool = True) -> float:
    """A speed [m/s] from ``value``: a number (m/s) or a string with an optional unit.

    ``field`` names the setting in the error; ``positive``: refuse speeds <= 0. Raises
    ``ScenarioError`` (one line, with the fix) for anything else.
    """
    if isinstance(value, bool):
        raise ScenarioError(f"{field} must be a speed such as 30, 30m/s or 250km/h, got {value!r}")
    if isinstance(value, int | float):
        speed, text = float(value), repr(value)
    else:
        text = str(value)
        match = _SPEED.match(text)
        if match is None and text.strip().lower().lstrip("+-") in _NOT_FINITE:
            raise ScenarioError(f"{field} must be finite, got {text}")
        if match is None:
            raise ScenarioError(
                f"{field} must be a speed such as 30, 30m/s or 250km/h, got {text!r}"
            )
        speed = float(match.group(1)) * _unit_factor(match.group(2), text, field)
    if not math.isfinite(speed):
        raise ScenarioError(f"{field} must be finite, got {text}")
    if positive and speed <= 0.0:
        raise ScenarioError(f"{field} must be > 0, got {text}")
    return speed


MAX_RANGE_POINTS = 100000  # most speeds a LO:HI:STEP grid may hold


def parse_speed_range(text: str, field: str = "--speeds") -> NDArray[np.float64]:
    """Speeds [m/s] from ``"LO:HI:STEP"``: the grid LO, LO + STEP, ..., and HI itself (appended
    when the steps do not land on it within 1e-9 of a step).

    Each part is a speed as ``parse_speed`` reads it; a unit at the end of STEP alone applies
    to all three (``180:300:10km/h``), or every part carries its own
    (``100km/h:300km/h:10km/h``, ``36km/h:20m/s:5m/s``); no unit at all is m/s (``1:150:0.5``).
    Raises ``ScenarioError`` (one line naming ``field`` and the fix) unless 0 < LO <= HI,
    STEP > 0, all finite, the units known, and the grid holds at most ``MAX_RANGE_POINTS``.
    """
    parts = str(text).split(":")
    if len(parts) != 3:
        raise ScenarioError(
            f"{field} must be LO:HI:STEP, for example 50:110:5 (m/s) or 180:300:10km/h, "
            f"got {text!r}"
        )
    match = _SPEED.match(parts[-1])
    shared = match.group(2) if match is not None else ""
    values = []
    for label, part in zip(("LO", "HI", "STEP"), parts, strict=True):
        own = part if not shared or not _is_bare_number(part) else part + shared
        values.append(parse_speed(own, f"{field} {label}"))
    lo, hi, step = values
    if hi < lo:
        raise ScenarioError(
            f"{field}: HI must be >= LO, got LO = {format_speed(lo)}, HI = {format_speed(hi)}"
        )
    count = range_count(lo, hi, step)
    if count > MAX_RANGE_POINTS:
        raise ScenarioError(
            f"{field} gives {count} speeds; at most {MAX_RANGE_POINTS} (raise STEP)"
        )
    return inclusive_range(lo, hi, step)


def range_count(lo: float, hi: float, step: float) -> int:
    """How many grid points ``lo + k step`` lie in [lo, hi] (HI - LO within 1e-9 steps of a
    whole number of steps counts as one more); ``lo <= hi``, ``step > 0``."""
    return int(math.floor((hi - lo) / step + 1e-9)) + 1


def inclusive_range(lo: float, hi: float, step: float) -> NDArray[np.float64]:
    """The grid ``lo, lo + step, ...`` of ``range_count`` points, with ``hi`` appended when
    the last point falls short of it by more than 1e-9 steps: HI is always included."""
    import numpy as np

    grid = lo + step * np.arange(range_count(lo, hi, step), dtype=np.float64)
    if grid[-1] < hi - 1e-9 * step:
        grid = np.append(grid, hi)
    return np.asarray(grid, dtype=np.float64)


def _is_bare_number(part: str) -> bool:
    """``part`` is a plain number (``nan``/``inf`` included, so they fail as speeds)."""
    try:
        float(part)
    except ValueError:
        return False
    return True


def to_kmh(speed: float) -> float:
    """A speed [m/s] in km/h."""
    return float(speed) * 3.6


def format_speed(speed: float, digits: int = 4) -> str:
    """A speed [m/s] shown in both units: ``"69.44 m/s (250 km/h)"`` (``digits`` significant)."""
    return f"{speed:.{digits}g} m/s ({to_kmh(speed):.{digits}g} km/h)"


__all__ = [
    "KMH",
    "MAX_RANGE_POINTS",
    "QUANTITY_UNITS",
    "format_speed",
    "inclusive_range",
    "parse_quantity",
    "parse_speed",
    "parse_speed_range",
    "range_count",
    "to_kmh",
]
