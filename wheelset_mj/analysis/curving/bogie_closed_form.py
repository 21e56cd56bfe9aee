"""The quasi-static curving of a bogie: the linear steady state of a frame on its wheelsets.

A vehicle of one frame (a body under the world with lateral, yaw and roll joints, the car
body fixed as the world, as ``models/vehicles/bogie.toml``) on n wheelsets (under the frame at
``(x_i, 0, -h_i)``, primary springs on their lateral and yaw joints). Coordinates
``q = (y_f, psi_f, phi_f, v_1, psi_1, ..., v_n, psi_n)``: the frame's lateral position, yaw and
roll, each wheelset's lateral and yaw joint relative to the frame. The wheelset's absolute
lateral position and yaw are linear in q (small angles):

    v_abs,i = y_f + x_i psi_f + h_i phi_f + v_i,        psi_abs,i = psi_f + psi_i,

and the creep and load forces on it are those of the single wheelset's closed form
(``closed_form``: its stiffness K_c without suspension, its curve forcing f_i) in the local
track coordinates ``(v_abs,i - x_i^2 k / 2, psi_abs,i - x_i k)`` on track, or in the absolute
ones on a rig whose roller pairs do not yaw (``support_yaw=False``). With the frame's own
springs (joint stiffnesses and the vehicle file's world-frame springs, linear in q) ``K_s``,
the primary springs, and the effective gravity's lateral force on the frame (at its origin, the
roll axis) and the wheelsets, the steady state solves

    (sum_i A_i^T K_c A_i + K_s) q = sum_i A_i^T (K_c d_i + f_i) + F_frame

(A_i the rows above, d_i the local track's offset and yaw). This is Boocock's (1969) linear
steady curving of a two-axle bogie in the project's coordinates, built from the same closed
form as the single wheelset, not from the MuJoCo model.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from wheelset_mj.analysis.curving.closed_form import creep_in_use
from wheelset_mj.analysis.stability.closed_form import (
    Kinematics,
    closed_form_model,
    linear_coefficients,
)
from wheelset_mj.config.params import Params
from wheelset_mj.errors import ParameterError
from wheelset_mj.track.steady_curve import SteadyCurve
from wheelset_mj.vehicles.data import VehicleData

__all__ = ["BogieCurving", "quasi_static_bogie"]


@dataclass(frozen=True)
class BogieCurving:
    """The frame's lateral position [m], yaw and roll [rad]; per wheelset its lateral and yaw
    joint relative to the frame [m, rad] and its angle of attack (yaw relative to the local
    support) [rad]."""

    frame: np.ndarray
    lateral: np.ndarray
    yaw: np.ndarray
    angle_of_attack: np.ndarray


def _frame_stiffness(vehicle: VehicleData, frame: str) -> np.ndarray:
    """3 x 3 stiffness of (y_f, psi_f, phi_f) from the frame's joint springs and the springs
    between the world and the frame (their stretch linear in q at the attachment point); an
    element between the frame and a wheelset (the benchmark bogie's primary roll elements) is
    refused in one line."""
    k = np.zeros((3, 3))
    body = next(b for b in vehicle.bodies if b.name == frame)
    index = {"lateral": 0, "yaw": 1, "roll": 2}
    for joint in body.joints:
        if joint.name not in index:
            raise ParameterError(
                f"quasi_static_bogie: frame joint '{joint.name}'; the frame may have lateral, "
                "yaw and roll joints only"
            )
        k[index[joint.name], index[joint.name]] += joint.stiffness
    for spring in vehicle.springs:
        if "world" not in spring.bodies:
            raise ParameterError(
                f"quasi_static_bogie: element '{spring.name}' between "
                f"{' and '.join(spring.bodies)} is not in this closed form (it has the primary "
                "springs of the parameter set and the frame's springs to the world only)"
            )
        if set(spring.bodies) != {"world", frame}:
            continue
        xa, ya, za = spring.at
        if spring.rotational:
            rows = {"x": [0.0, 0.0, 1.0], "y": [0.0, 0.0, 0.0], "z": [0.0, 1.0, 0.0]}
        else:
            rows = {"x": [0.0, -ya, 0.0], "y": [1.0, xa, -za], "z": [0.0, 0.0, ya]}
        j = np.array(rows[spring.axis])
        k += spring.stiffness * np.outer(j, j)
    return k


def quasi_static_bogie(
    params: Params,
    vehicle: VehicleData,
    curve: SteadyCurve,
    support_yaw: bool = True,
    spin: bool = True,
    normal_gravity: float | None = None,
) -> BogieCurving:
    """The module docstring's steady state for ``vehicle`` (one frame under the world, its
    wheelsets under the frame, all with ``params``'s wheel data) in ``curve``;
    ``support_yaw=False``: the supports do not yaw or shift with x_i (a rig's un-yawed roller
    pairs); ``spin=False``: no frame rotation in the spin creepage (a rig); ``normal_gravity``
    [m/s^2]: the normal load's acceleration (default the curve's g_n; a rig's is g)."""
    frames = [b for b in vehicle.bodies if b.parent == "world"]
    if len(vehicle.bodies) != 1 or len(frames) != 1:
        raise ParameterError(
            f"quasi_static_bogie: vehicle '{vehicle.name}' has bodies "
            f"{[b.name for b in vehicle.bodies]}; give one frame under the world"
        )
    frame = frames[0]
    if any(w.parent != frame.name for w in vehicle.wheelsets):
        raise ParameterError("quasi_static_bogie: every wheelset must hang under the frame")
    g_n = curve.normal_acceleration if normal_gravity is None else float(normal_gravity)
    scale = g_n / params.load.gravity
    free = dataclasses.replace(
        params,
        load=dataclasses.replace(
            params.load, gravity=g_n, extra_axle_load=params.load.extra_axle_load * scale
        ),
        suspension=dataclasses.replace(
            params.suspension, lateral_stiffness=0.0, longitudinal_stiffness=0.0
        ),
    )
    coeffs = linear_coefficients(free, Kinematics.EXACT)
    creep = creep_in_use(free)
    model = closed_form_model(free, coeffs, creep)
    k_c = model.stiffness
    k = curve.curvature
    if spin:
        c_yaw = model.creep_damping[:, 1]
    else:
        c_yaw = np.array([0.0, 2.0 * creep.f11 * coeffs.contact_half_distance**2])
    a_nc = -curve.sign * curve.uncompensated_acceleration  # lateral effective gravity
    n = len(vehicle.wheelsets)
    size = 3 + 2 * n
    lhs = np.zeros((size, size))
    rhs = np.zeros(size)
    lhs[:3, :3] += _frame_stiffness(vehicle, frame.name)
    rhs[0] += frame.mass * a_nc
    sus = params.suspension
    xs = []
    for i, ws in enumerate(vehicle.wheelsets):
        x, _, z = ws.pos
        xs.append(x)
        a = np.zeros((2, size))
        a[0, 0], a[0, 1], a[0, 2], a[0, 3 + 2 * i] = 1.0, x, -z, 1.0
        a[1, 1], a[1, 4 + 2 * i] = 1.0, 1.0
        d = np.array([0.5 * x * x * k, x * k]) if support_yaw else np.zeros(2)
        f = -c_yaw * k + np.array([params.wheelset.mass * a_nc, 0.0])
        lhs += a.T @ k_c @ a
        rhs += a.T @ (k_c @ d + f)
        lhs[3 + 2 * i, 3 + 2 * i] += sus.lateral_stiffness
        lhs[4 + 2 * i, 4 + 2 * i] += sus.yaw_stiffness
    q = np.linalg.solve(lhs, rhs)
    yaw = q[4::2]
    local = np.array(xs) * k if support_yaw else np.zeros(n)
    return BogieCurving(q[:3], q[3::2], yaw, q[1] + yaw - local)
