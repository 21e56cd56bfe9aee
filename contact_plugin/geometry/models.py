"""The contact geometry's model names and kernel codes, without the geometry:
``GeometryModel`` and the integer flags ``MODEL_*`` the numba entry point takes.

Kept apart from ``contact_plugin.geometry.contact`` so that what only needs a model's name
(the command line's choices, a scenario's validation) imports neither numba nor numpy;
``contact_plugin.geometry.contact`` re-exports every name here.
"""

from __future__ import annotations

from enum import Enum

__all__ = ["MODEL_EXACT", "MODEL_KNIFE_EDGE", "MODEL_PAPER", "GeometryModel"]

MODEL_EXACT = 0
MODEL_PAPER = 1
MODEL_KNIFE_EDGE = 2  # conical wheels on knife-edge rails (knife_edge_contact_kernel)


class GeometryModel(Enum):
    """Which contact geometry and kinematics to use."""

    EXACT = "exact"
    PAPER = "paper"
    KNIFE_EDGE = "knife-edge"

    @property
    def code(self) -> int:
        """The integer flag the numba entry point takes."""
        return {
            GeometryModel.EXACT: MODEL_EXACT,
            GeometryModel.PAPER: MODEL_PAPER,
            GeometryModel.KNIFE_EDGE: MODEL_KNIFE_EDGE,
        }[self]
