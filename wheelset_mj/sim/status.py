"""How a run ended (``RunStatus``), apart from the ``Result`` so that what only names a status
(the command line's exit codes) imports no model stack (``wheelset_mj.sim.result`` re-exports
it)."""

from __future__ import annotations

from enum import Enum

__all__ = ["RunStatus"]


class RunStatus(Enum):
    """How a run ended."""

    COMPLETED = "completed"
    DIVERGED = "diverged"
    DERAILED = "derailed"
    INTERRUPTED = "interrupted"
    FAILED = "failed"  # an output could not be written (disk full, ...): the run was stopped
    SLIDING = "sliding"  # a wheel in gross sliding under axle/roller torque (sim.sliding)
