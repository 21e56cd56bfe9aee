"""The quasi-static curving solution of a MuJoCo model, found directly: Newton on qacc = 0.

A vehicle in a constant curve (or on a rig emulating one) settles into a steady state in the
track-following frame: every body at rest except the wheelsets' spins, which turn at a
constant rate. The unknowns are the positions of every non-spin joint and the rate of every
spin joint (their angles do not matter: the wheels are bodies of revolution); the residual is
MuJoCo's forward acceleration ``qacc`` of every dof (``mj_forward`` with the contact kernel
installed). Newton's method with a forward-difference Jacobian (steps 1e-7 m or rad, 1e-6
rad/s; a singular direction takes the least-squares step), each step capped at 1 mm (or mrad)
and halved until |qacc| falls, from the simulation's current state; it stops when the step is
below ``tol`` and fails when the largest |qacc| left is then above ``accel_tol`` [m/s^2 or
rad/s^2] (a stalled search, not a steady state). The state found is left in ``sim.data``
with the contact records evaluated at it. A free wheelset has no longitudinal steady state
(its curving resistance decelerates it): keep a longitudinal restraint.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from wheelset_mj.errors import NumericalError
from wheelset_mj.sim.curve import roller_rates

if TYPE_CHECKING:
    from wheelset_mj.sim.simulation import Simulation

__all__ = ["SteadyState", "steady_state"]

_MAX_STEP = 1e-3  # [m or rad]: the largest Newton step in a position


@dataclass(frozen=True)
class SteadyState:
    """The solution: ``qpos`` and ``qvel`` of the model, the largest |qacc| left
    [m/s^2 or rad/s^2] and the Newton iterations taken."""

    qpos: np.ndarray
    qvel: np.ndarray
    residual: float
    iterations: int


def spin_dofs(model: mujoco.MjModel) -> list[int]:
    """The dofs of the joints named ``spin`` (a wheelset's, with any prefix)."""
    out = []
    for j in range(model.njnt):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or ""
        if name == "spin" or name.endswith("/spin"):
            out.append(int(model.jnt_dofadr[j]))
    return out


def steady_state(
    sim: Simulation,
    tol: float = 1e-11,
    max_iterations: int = 40,
    rate_dofs: list[int] | None = None,
    accel_tol: float = 1e-6,
    fixed_rates: dict[int, float] | None = None,
) -> SteadyState:
    """Newton's steady state of ``sim`` (a ``Simulation``) from its current state (module
    docstring); ``rate_dofs``: dofs whose rate (not position) is unknown, default every joint
    named ``spin``; ``fixed_rates``: dofs held at a given rate with their position unknown
    (a driven roller at its speed loop's set point, ``sim.curve.roller_rates``, the default).
    Raises ``NumericalError`` when it does not converge."""
    model: mujoco.MjModel = sim.model
    data: mujoco.MjData = sim.data
    rates = spin_dofs(model) if rate_dofs is None else list(rate_dofs)
    held = roller_rates(sim) if fixed_rates is None else dict(fixed_rates)
    if model.nq != model.nv:
        raise NumericalError("steady_state: a model with ball or free joints is not supported")
    positions = [i for i in range(model.nv) if i not in rates]
    n_pos = len(positions)
    qpos0 = data.qpos.copy()
    x = np.concatenate([qpos0[positions], data.qvel[rates]])
    steps = np.concatenate([np.full(n_pos, 1e-7), np.full(len(rates), 1e-6)])

    def residual(z: np.ndarray) -> np.ndarray:
        data.qpos[:] = qpos0
        data.qvel[:] = 0.0
        for dof, rate in held.items():
            data.qvel[dof] = rate
        data.qpos[positions] = z[:n_pos]
        data.qvel[rates] = z[n_pos:]
        mujoco.mj_forward(model, data)
        return np.array(data.qacc)

    dx = np.zeros_like(x)
    with sim._contact_active():
        r = residual(x)
        for it in range(1, max_iterations + 1):
            jac = np.empty((model.nv, x.size))
            for i in range(x.size):
                z = x.copy()
                z[i] += steps[i]
                jac[:, i] = (residual(z) - r) / steps[i]
            dx = np.linalg.lstsq(jac, -r, rcond=None)[0]
            largest = float(np.max(np.abs(dx[:n_pos]))) if n_pos else 0.0
            if largest > _MAX_STEP:
                dx *= _MAX_STEP / largest
            norm0 = float(np.linalg.norm(r))
            r_new = residual(x + dx)
            for _ in range(40):  # backtracking: the step must lower |qacc|
                if float(np.linalg.norm(r_new)) < norm0 or np.max(np.abs(dx)) < tol:
                    break
                dx *= 0.5
                r_new = residual(x + dx)
            x = x + dx
            r = r_new
            if np.max(np.abs(dx)) < tol:
                r = residual(x)
                left = float(np.max(np.abs(r)))
                if left > accel_tol:
                    raise NumericalError(
                        f"steady_state: Newton stalled with |qacc| = {left:.3g} (> {accel_tol:g}); "
                        "start it from a settled run"
                    )
                return SteadyState(data.qpos.copy(), data.qvel.copy(), left, it)
    raise NumericalError(
        f"steady_state: Newton did not converge in {max_iterations} iterations "
        f"(last step {np.max(np.abs(dx)):.3g}); start it from a settled run"
    )
