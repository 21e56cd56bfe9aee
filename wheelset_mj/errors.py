"""Exception families a user can act on; the CLI turns each into one line and exit code 2."""


class WheelsetError(Exception):
    """Base class of every error wheelset_mj raises on purpose."""


class ParameterError(WheelsetError, ValueError):
    """A parameter set or override is invalid (names the field, the value and the fix)."""


class ScenarioError(WheelsetError, ValueError):
    """A scenario file or simulation setting is invalid."""


class NumericalError(WheelsetError, RuntimeError):
    """A numerical procedure failed (no convergence, unstable step, out of a table's range)."""
