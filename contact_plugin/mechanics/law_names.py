"""The creep laws' names and kernel codes, without the laws: ``CreepModel`` (the laws the
time-stepping kernel runs), ``CreepLaw`` (every law selectable by name), the integer codes
``MODEL_*`` the numba kernels take, and the names of FASTSIM's variants and of Polach's
parameter sets (``FASTSIM_VARIANT_NAMES``, ``POLACH_SET_NAMES``: the keys of
``fastsim_variants.FASTSIM_VARIANTS`` and ``polach.POLACH_SETS``, held equal by a test).

Kept apart from ``contact_plugin.mechanics.creep`` so that what only needs a law's name (the
command line's choices, a scenario's validation) imports neither numba nor numpy;
``contact_plugin.mechanics.creep`` re-exports every name here.
"""

from __future__ import annotations

from enum import Enum

__all__ = [
    "MODEL_FASTRIP",
    "MODEL_FASTSIM",
    "MODEL_LINEAR",
    "MODEL_POLACH",
    "MODEL_SATURATED",
    "MODEL_TABLE",
    "MODEL_USER",
    "MODEL_VERMEULEN_JOHNSON",
    "FASTSIM_VARIANT_NAMES",
    "POLACH_SET_NAMES",
    "CreepLaw",
    "CreepModel",
]

FASTSIM_VARIANT_NAMES = ("fastsim-weighted", "fastsim-elliptic", "fastsim-weighted-elliptic")
POLACH_SET_NAMES = ("dry", "wet")

MODEL_LINEAR = 0
MODEL_FASTSIM = 1
MODEL_SATURATED = 2
MODEL_VERMEULEN_JOHNSON = 3  # contact_plugin.mechanics.vermeulen_johnson (no spin)
MODEL_POLACH = 4  # contact_plugin.mechanics.polach, parameters in the pair's settings
MODEL_TABLE = 5  # contact_plugin.mechanics.table_law, the table in the pair's law data
MODEL_USER = 6  # a user-supplied numba cfunc (contact_plugin.component.user_law)
MODEL_FASTRIP = 7  # contact_plugin.mechanics.fastrip

_CODES = {
    "linear": MODEL_LINEAR,
    "fastsim": MODEL_FASTSIM,
    "saturated": MODEL_SATURATED,
    "vermeulen-johnson": MODEL_VERMEULEN_JOHNSON,
    "polach": MODEL_POLACH,
    "table": MODEL_TABLE,
    "fastrip": MODEL_FASTRIP,
}


class CreepModel(Enum):
    """The creep-force laws available to the simulation."""

    LINEAR = "linear"
    FASTSIM = "fastsim"
    SATURATED = "saturated"
    VERMEULEN_JOHNSON = "vermeulen-johnson"
    POLACH = "polach"
    TABLE = "table"
    FASTRIP = "fastrip"

    @property
    def code(self) -> int:
        """Integer code for the kernels (numba cannot take string enums)."""
        return _CODES[self.value]

    @property
    def scalar(self) -> bool:
        """True if ``creep_forces_nb`` runs the law from its plain-float arguments alone;
        Polach and the table law need the data of ``component.forces.creep_law_nb``."""
        return self.value not in ("polach", "table")


class CreepLaw(Enum):
    """Every creep-force law selectable by name (patches, creep curves, tables, the report);
    all but ``EXACT`` are ``CreepModel``, the laws the time-stepping kernel runs."""

    LINEAR = "linear"
    FASTSIM = "fastsim"
    SATURATED = "saturated"
    EXACT = "exact"
    POLACH = "polach"
    TABLE = "table"
    VERMEULEN_JOHNSON = "vermeulen-johnson"
    FASTRIP = "fastrip"

    @property
    def steppable(self) -> bool:
        """True if ``CreepModel`` (the simulation's kernel) has this law (all but exact)."""
        return self.value in {m.value for m in CreepModel}
