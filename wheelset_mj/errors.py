"""Exception families a user can act on; the CLI turns each into one line and exit code 2."""

from enum import Enum
from typing import TypeVar

E = TypeVar("E", bound=Enum)


class WheelsetError(Exception):
    """Base class of every error wheelset_mj raises on purpose."""


class ParameterError(WheelsetError, ValueError):
    """A parameter set or override is invalid (names the field, the value and the fix)."""


class ScenarioError(WheelsetError, ValueError):
    """A scenario file or simulation setting is invalid."""


class NumericalError(WheelsetError, RuntimeError):
    """A numerical procedure failed (no convergence, unstable step, out of a table's range)."""


def parse_choice(
    cls: type[E], value: E | str, field: str, error: type[WheelsetError] = ParameterError
) -> E:
    """``value`` as a member of the Enum ``cls`` (by value), or ``error`` naming ``field`` and
    the valid choices."""
    if isinstance(value, cls):
        return value
    try:
        return cls(str(value))
    except ValueError:
        valid = ", ".join(str(m.value) for m in cls)
        raise error(f"{field} = {value!r} is not one of: {valid}") from None
