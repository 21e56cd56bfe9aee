"""Errors of the local contact problem. ``ContactInputError`` is a ``ValueError`` that names the
field; wheelset_mj's CLI reports it in one line with exit code 2."""


class ContactInputError(ValueError):
    """An input of the contact problem is out of its valid range (names the field)."""


def require_positive(name: str, value: float) -> float:
    """Return ``value`` if it is a finite number > 0, else raise ``ContactInputError``."""
    v = float(value)
    if not (v > 0.0) or v != v or v == float("inf"):
        raise ContactInputError(f"{name} must be a finite number > 0, got {value!r}")
    return v


def require_finite(name: str, value: float) -> float:
    """Return ``value`` if it is finite, else raise ``ContactInputError``."""
    v = float(value)
    if v != v or v in (float("inf"), float("-inf")):
        raise ContactInputError(f"{name} must be a finite number, got {value!r}")
    return v
