"""The single wheelset's own passive-force callback (the application's, bound to its joint chain).

The contact of any model is ``contact_plugin``'s native kernel (``contact_plugin.install``);
this callback is the application's path for the single suspended wheelset whose first six
joints are the chain of ``wheelset_mj.dofs``. Per step and wheel (``contact_plugin``'s
``wheel_forces_ref`` and ``wheel_forces_law_nb``): geometry from the body pose -> gap ->
elastic
Hertz normal force -> creepages -> creep law -> the contact force (normal + creep forces) and
the spin moment, in the track frame. They are ADDED to ``d.qfrc_passive`` (never overwritten:
MuJoCo has already put the suspension springs there), with the flange spring.

Two paths, held equal by the tests:

- compiled (default): one numba kernel computes the wheel forces and maps each wheel's
  force and moment at its contact point to generalized forces of the wheelset's joint chain
  (slides x, y, z; hinges yaw about z, roll about the yawed x, spin about the rolled y;
  all anchored at the body origin, ``wheelset_mj.models.builder``, ``wheelset_mj.dofs``);
- reference: the plain-Python twin of the same physics, applied with ``mujoco.mj_applyFT``
  at each contact point.

MuJoCo callbacks are process-global: ``installed(callback)`` sets it and always restores the
previous one, on any exit.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import mujoco
import numba
import numpy as np

from contact_plugin import (
    N_WHEEL_OUTPUTS,
    ContactSetup,
    WheelOut,
    flange_force,
    flange_force_nb,
    wheel_forces_law_nb,
    wheel_forces_ref,
)
from wheelset_mj.dofs import Dof


@numba.njit(cache=True)
def _add_generalized_forces_nb(qpos: np.ndarray, out: np.ndarray, qfrc: np.ndarray) -> None:
    """Add J^T (F, M) of each wheel's contact force F at its point p and moment M to ``qfrc``.

    The moment about the body origin c = (u, v, w) is M + (p - c) x F; the yaw axis is z, the
    roll axis Rz(psi) x, the spin axis Rz(psi) Rx(phi) y.
    """
    cx, cy, cz = qpos[0], qpos[1], qpos[2]
    spsi, cpsi = np.sin(qpos[3]), np.cos(qpos[3])
    sphi, cphi = np.sin(qpos[4]), np.cos(qpos[4])
    roll_axis_x, roll_axis_y = cpsi, spsi
    spin_axis_x, spin_axis_y, spin_axis_z = -spsi * cphi, cpsi * cphi, sphi
    for j in range(2):
        fx, fy, fz = out[j, WheelOut.FX], out[j, WheelOut.FX + 1], out[j, WheelOut.FX + 2]
        rx = out[j, WheelOut.PX] - cx
        ry = out[j, WheelOut.PX + 1] - cy
        rz = out[j, WheelOut.PX + 2] - cz
        mx = out[j, WheelOut.MX] + ry * fz - rz * fy
        my = out[j, WheelOut.MX + 1] + rz * fx - rx * fz
        mz = out[j, WheelOut.MX + 2] + rx * fy - ry * fx
        qfrc[0] += fx
        qfrc[1] += fy
        qfrc[2] += fz
        qfrc[3] += mz
        qfrc[4] += mx * roll_axis_x + my * roll_axis_y
        qfrc[5] += mx * spin_axis_x + my * spin_axis_y + mz * spin_axis_z


@numba.njit(cache=True)
def _compiled_step_nb(
    qpos: np.ndarray,
    qvel: np.ndarray,
    geometry: np.ndarray,
    contact: np.ndarray,
    law: np.ndarray,
    warm: np.ndarray,
    out: np.ndarray,
    qfrc: np.ndarray,
) -> None:
    wheel_forces_law_nb(qpos, qvel, geometry, contact, law, warm, out)
    _add_generalized_forces_nb(qpos, out, qfrc)
    qfrc[1] += flange_force_nb(qpos[1], contact)


class ContactCallback:
    """The passive callback for one simulation: ``callback(m, d)`` adds the contact forces.

    ``wheel_outputs`` holds, after each call, the per-wheel record of
    ``contact_plugin.component.forces``
    (rows: right, left wheel). ``compiled=False`` selects the plain-Python reference path.
    """

    def __init__(self, setup: ContactSetup, compiled: bool = True) -> None:
        self.setup = setup
        self.compiled = compiled
        self.wheel_outputs = np.zeros((2, N_WHEEL_OUTPUTS))
        self.warm = np.zeros_like(setup.warm_start)
        self._scratch_qfrc = np.zeros(6)
        self.reset()

    def reset(self) -> None:
        """Restore the warm start of the contact search to the nominal contact."""
        self.warm[:] = self.setup.warm_start

    def __call__(self, m: Any, d: Any) -> None:
        if self.compiled:
            _compiled_step_nb(
                d.qpos,
                d.qvel,
                self.setup.geometry,
                self.setup.contact,
                self.setup.law_data,
                self.warm,
                self.wheel_outputs,
                d.qfrc_passive,
            )
            return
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
        if self.compiled:
            self._scratch_qfrc[:] = 0.0
            _compiled_step_nb(
                d.qpos,
                d.qvel,
                self.setup.geometry,
                self.setup.contact,
                self.setup.law_data,
                self.warm,
                self.wheel_outputs,
                self._scratch_qfrc,
            )
        else:
            self.wheel_outputs[:] = wheel_forces_ref(
                d.qpos, d.qvel, self.setup.geometry, self.setup.contact, self.warm,
                self.setup.law_data,
            )  # fmt: skip


@contextmanager
def installed(callback: Callable[[Any, Any], None]) -> Iterator[Callable[[Any, Any], None]]:
    """Install ``callback`` as MuJoCo's passive callback; always restore the previous one."""
    previous = mujoco.get_mjcb_passive()
    mujoco.set_mjcb_passive(callback)
    try:
        yield callback
    finally:
        mujoco.set_mjcb_passive(previous)
