"""The single wheelset's own passive-force callback (the application's, bound to its joint chain).

The contact of any model is ``contact_plugin``'s native kernel (``contact_plugin.install``);
this callback is the application's path for the single suspended wheelset whose first six
joints are the chain of ``wheelset_mj.dofs``. Per step and wheel (``contact_plugin``'s
``wheel_forces_ref`` and ``wheel_forces_law_nb``): geometry from the body pose -> gap ->
elastic
Hertz normal force -> creepages -> creep law -> the contact force (normal + creep forces) and
the spin moment, in the track frame. They are ADDED to ``d.qfrc_passive`` (never overwritten:
MuJoCo has already put the suspension springs there), with the flange spring.

It is the plain-Python reference of the physics (``Simulation(compiled=False)``): each wheel's
force and moment applied with ``mujoco.mj_applyFT`` at its contact point. The compiled path of
every simulation is the native kernel, held equal to this one by the tests.

MuJoCo callbacks are process-global: ``installed(callback)`` sets it and always restores the
previous one, on any exit.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import mujoco
import numpy as np

from contact_plugin import (
    N_WHEEL_OUTPUTS,
    ContactSetup,
    WheelOut,
    flange_force,
    wheel_forces_ref,
)
from wheelset_mj.dofs import Dof


class ContactCallback:
    """The passive callback for one simulation: ``callback(m, d)`` adds the contact forces.

    ``wheel_outputs`` holds, after each call, the per-wheel record of
    ``contact_plugin.component.forces``
    (rows: right, left wheel).
    """

    def __init__(self, setup: ContactSetup) -> None:
        self.setup = setup
        self.wheel_outputs = np.zeros((2, N_WHEEL_OUTPUTS))
        self.warm = np.zeros_like(setup.warm_start)
        self.reset()

    def reset(self) -> None:
        """Restore the warm start of the contact search to the nominal contact."""
        self.warm[:] = self.setup.warm_start

    def __call__(self, m: Any, d: Any) -> None:
        out = wheel_forces_ref(
            d.qpos, d.qvel, self.setup.geometry, self.setup.contact, self.warm, self.setup.law_data
        )
        self.wheel_outputs[:] = out
        body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "wheelset")
        for j in range(2):
            force = np.array(out[j, WheelOut.FX : WheelOut.FX + 3])
            torque = np.array(out[j, WheelOut.MX : WheelOut.MX + 3])
            point = np.array(out[j, WheelOut.PX : WheelOut.PX + 3])
            mujoco.mj_applyFT(m, d, force, torque, point, body, d.qfrc_passive)
        d.qfrc_passive[Dof.LATERAL] += flange_force(float(d.qpos[Dof.LATERAL]), self.setup.contact)

    def evaluate(self, d: Any) -> None:
        """Recompute ``wheel_outputs`` at the current state without applying any force."""
        self.wheel_outputs[:] = wheel_forces_ref(
            d.qpos, d.qvel, self.setup.geometry, self.setup.contact, self.warm, self.setup.law_data
        )


@contextmanager
def installed(callback: Callable[[Any, Any], None]) -> Iterator[Callable[[Any, Any], None]]:
    """Install ``callback`` as MuJoCo's passive callback; always restore the previous one."""
    previous = mujoco.get_mjcb_passive()
    mujoco.set_mjcb_passive(callback)
    try:
        yield callback
    finally:
        mujoco.set_mjcb_passive(previous)
