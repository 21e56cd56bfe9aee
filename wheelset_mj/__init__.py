"""wheelset_mj: a railway wheelset on tangent track and on a roller rig.

Contact mechanics (``contact_plugin``), contact geometry and kinematics, MuJoCo dynamics and
linear stability, built on one idea: in the inertial track frame a rail is a roller of
infinite radius.

The names load lazily (PEP 562), so ``wheelset-mj`` installs its signal handlers before numpy,
numba or MuJoCo load (``wheelset_mj.sim.signals``).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from wheelset_mj.config.params import Params as Params
    from wheelset_mj.config.params import SupportKind as SupportKind
    from wheelset_mj.config.params import load_params as load_params
    from wheelset_mj.errors import NumericalError as NumericalError
    from wheelset_mj.errors import ParameterError as ParameterError
    from wheelset_mj.errors import ScenarioError as ScenarioError
    from wheelset_mj.errors import WheelsetError as WheelsetError

_FACE = {
    "Params": "wheelset_mj.config.params",
    "SupportKind": "wheelset_mj.config.params",
    "load_params": "wheelset_mj.config.params",
    "NumericalError": "wheelset_mj.errors",
    "ParameterError": "wheelset_mj.errors",
    "ScenarioError": "wheelset_mj.errors",
    "WheelsetError": "wheelset_mj.errors",
}

__all__ = sorted(_FACE)
__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    try:
        module = _FACE[name]
    except KeyError:
        raise AttributeError(f"module 'wheelset_mj' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_FACE))
