"""Which creepage a creep curve sweeps (``CreepAxis``), apart from the curves themselves so that
the command line's choices import no creep law (``wheelset_mj.analysis.creep_laws`` re-exports
it)."""

from __future__ import annotations

from enum import Enum

__all__ = ["CreepAxis"]


class CreepAxis(Enum):
    """Which creepage a creep curve sweeps."""

    X = "x"  # vx [-]
    Y = "y"  # vy [-]
    SPIN = "spin"  # phi [1/m]
