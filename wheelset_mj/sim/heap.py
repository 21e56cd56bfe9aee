"""The objects the simulation layer's import leaves behind, kept out of the garbage collector.

Importing ``wheelset_mj.sim.simulation`` loads MuJoCo, numba, numpy and about a hundred modules of
this package and of ``contact_plugin``: about 9e4 container objects the collector tracks
(module dictionaries, classes, functions, numba's types and dispatchers). They live as long as
the process, yet every full collection walks them, and the interpreter's shutdown collects and
frees them one by one. ``freeze_imports()`` moves what is alive at the end of that import into
the collector's permanent generation (``gc.freeze``), once per process: the later collections
skip them, and at exit they are left to the operating system. Measured on the user's first
line (``Simulation(load_params(), 30.0)`` in a fresh process, load 7): 0.2 s less CPU, 1.38 s
against 1.61 s (medians of 6).

Nothing collectable is kept: a full collection at that moment finds no unreachable object
(measured after ``from wheelset_mj import Simulation``). Objects the caller made before the
import are frozen too, and become collectable again after ``gc.unfreeze()``.
"""

from __future__ import annotations

import gc

__all__ = ["freeze_imports"]

_frozen: list[bool] = []


def freeze_imports() -> None:
    """``gc.freeze()`` once per process (module docstring); later calls do nothing."""
    if not _frozen:
        _frozen.append(True)
        gc.freeze()
