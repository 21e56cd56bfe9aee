"""The objects a command's process leaves behind at its exit, kept out of the garbage collector.

A simulating command imports MuJoCo, numba, numpy and about a hundred modules of this package
and of ``contact_plugin``: about 9e4 container objects the collector tracks (module
dictionaries, classes, functions, numba's types and dispatchers). At the interpreter's shutdown
a last full collection walks them all. ``freeze_before_exit()`` moves everything alive into the
collector's permanent generation (``gc.freeze``), so that last walk skips them and the
operating system reclaims the memory: measured on a first ``Simulation`` process (load 9), the
exit took 0.28 s instead of 0.95 s.

Only the ``wheelset-mj`` command calls it, as it returns: the command owns its process. The
library never freezes its caller's heap on import (objects a user made before would stay
uncollectable until ``gc.unfreeze()``).
"""

from __future__ import annotations

import gc

__all__ = ["freeze_before_exit"]


def freeze_before_exit() -> None:
    """``gc.freeze()``: every object alive now is skipped by later collections, including the
    interpreter's last one at exit (module docstring). Call it only when the process ends."""
    gc.freeze()
