"""Wheel-support contact geometry behind one interface: the paper's closed forms
(``geometry_paper``) and the exact contact search (``geometry_exact``), plus the simulation's
per-wheel entry point, the rigid-contact constraint manifold and the effective coefficients.

Frames: project frame (x forward, y left, z up), origin at the nominal wheelset centre; the
paper's frame (y right, z down) is converted once in ``geometry_paper`` (see its docstring).
Pose: the axle centre ``c`` (3, world [m]) and the rotation ``rot`` (3x3, world <- body, body
y = axle), e.g. MuJoCo's ``xpos`` / ``xmat.reshape(3, 3)``; spin about the axle is ignored.
The convenience pose (u, v, w, phi, psi) means ``c = (u, v, w)``, ``rot = Rz(psi) Rx(phi)``
(roll phi about x first, then yaw psi about z: the paper's A1.1 to first order).

Sign conventions of the coefficients (project frame; the paper's positive values): ``A0 =
dphi/dv``, ``C0 = d2w/dv2``, ``D0 = -d2w/dpsi2``, ``lambda = (r_left - r_right) / (2 v)``.
(In the paper's frame, z down and y right, these are the issue's ``-dphi/dv``, ``-d2w/dv2``,
``d2w/dpsi2``.)

Simulation entry point (numba, allocation-free)::

    gp = pack_geometry(params)           # float64 array, layout G_* in geometry_exact
    out = np.zeros(N_OUT); warm = np.zeros(2)
    wheel_contact(centre, rot, linvel, angvel, side, gp, speed, model, warm, out)

``model``: MODEL_EXACT (0), MODEL_PAPER (1) or MODEL_KNIFE_EDGE (2)
(``GeometryModel.code``). ``out`` layout: OUT_*
constants (contact point, normal, tangents, support point, gap, radii, contact angle, A, B,
shifts, creepages vx, vy, spin). ``warm`` holds the Newton start (s, theta) per wheel, in/out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from contact_plugin.errors import NumericalError, ParameterError
from contact_plugin.geometry.creepage import creepage_kernel, creepage_ref
from contact_plugin.geometry.exact import (
    N_GEOM,
    N_OUT,
    GeometryOut,
    GeometryParam,
    exact_contact_frame,
    exact_search,
    exact_search_ref,
    spin_free_frame,
    write_contact_frame,
)
from contact_plugin.geometry.models import MODEL_EXACT, MODEL_KNIFE_EDGE, MODEL_PAPER, GeometryModel
from contact_plugin.geometry.paper import PaperCoefficients, paper_coefficients
from contact_plugin.kernel_cache import njit
from contact_plugin.records import ContactParams

__all__ = [
    "N_GEOM",
    "N_OUT",
    "MODEL_EXACT",
    "MODEL_PAPER",
    "MODEL_KNIFE_EDGE",
    "GeometryModel",
    "PaperCoefficients",
    "paper_coefficients",
    "pack_geometry",
    "rotation_from_angles",
    "angles_from_rotation",
    "wheel_contact",
    "wheel_contact_ref",
    "wheel_contact_frame",
    "pose_contacts",
    "constrained_pose",
    "EffectiveCoefficients",
    "effective_coefficients",
    "WheelState",
    "SteadyRolling",
    "steady_rolling",
]


def pack_geometry(params: ContactParams) -> np.ndarray:
    """Geometry parameters as a float64 array for the numba kernels (layout G_*).

    r0, a0, tan(gamma0), gamma0, R_R, kappa (0 on track), sin/cos(gamma0), and the paper's
    A0, lambda, b0 (eqs 9, 13, 26; R_F = R_R).
    """
    ws = params.wheelset
    coef = paper_coefficients(params)
    gp = np.zeros(N_GEOM)
    gp[GeometryParam.R0] = ws.rolling_radius
    gp[GeometryParam.A0] = ws.contact_half_distance
    gp[GeometryParam.TAN] = math.tan(ws.cone_angle)
    gp[GeometryParam.GAMMA] = ws.cone_angle
    gp[GeometryParam.CROWN] = params.support.profile_radius
    gp[GeometryParam.KAPPA] = params.support_curvature
    gp[GeometryParam.SIN] = math.sin(ws.cone_angle)
    gp[GeometryParam.COS] = math.cos(ws.cone_angle)
    gp[GeometryParam.A0C] = coef.A0
    gp[GeometryParam.LAMBDA] = coef.lambda_
    gp[GeometryParam.B0] = coef.b0
    gp[GeometryParam.C0] = coef.C0
    gp[GeometryParam.D0] = coef.D0
    return gp


def rotation_from_angles(roll: float, yaw: float) -> np.ndarray:
    """``Rz(psi) Rx(phi)`` (world <- body): roll phi [rad] about x, then yaw psi [rad] about z."""
    cr, sr, cy, sy = math.cos(roll), math.sin(roll), math.cos(yaw), math.sin(yaw)
    return np.array([[cy, -sy * cr, sy * sr], [sy, cy * cr, -cy * sr], [0.0, sr, cr]], dtype=float)


def angles_from_rotation(rot: np.ndarray) -> tuple[float, float]:
    """(phi, psi) [rad] of ``Rz(psi) Rx(phi)`` from the axle direction ``rot[:, 1]`` (spin-free)."""
    a = np.asarray(rot, dtype=float)[:, 1]
    return math.asin(max(-1.0, min(1.0, a[2]))), math.atan2(-a[0], a[1])


@njit(cache=True, inline="always")
def _closed_form_outputs(
    f, linvel, angvel, sg, gp, r0, kappa, speed, px, py, pz, nx, ny, nz, gap, r_j, lateral,
    xi_star, xi, angle, nominal_patch, out,
):  # fmt: skip
    """What the two closed-form kernels (``paper_contact_kernel``, ``knife_edge_contact_kernel``)
    write alike: the contact frame at P (``write_contact_frame``), the support outputs and the
    longitudinal creepage from the Euler rates; the caller writes VY and SPIN.

    ``f`` the spin-free frame (``spin_free_frame``), ``sg`` the side sign, ``r0`` and ``kappa``
    the caller's reads of ``gp`` (read before ``out`` is written: the compiler cannot know that
    the two arrays do not overlap, so reads after a write would be repeated), P = (px, py, pz) and
    the unit normal n [m, -], the gap [m], the wheel's rolling radius ``r_j`` [m] and lateral
    arm ``lateral`` (a_j) [m], the shifts xi*, xi [m], the contact angle [rad]. The support's
    rolling radius is ``r_r + r0 - r_j`` (curvature ``kappa / (1 + kappa (r0 - r_j))``); the
    Hertz A is that of the contact (``0.5 (1/r_j + curvature)``), or with ``nominal_patch``
    that of the nominal contact (``0.5 (1/r0 + kappa)``); B = 1 / (2 R_R).

    Euler rates of Rz(psi) Rx(phi) Ry(theta): ``omega = psi' e_z + phi' e_x' + theta' a`` (a
    the axle), so ``theta' = (-omega_x f_10 + omega_y f_00) / cos(phi)`` and ``psi' = omega_z -
    theta' sin(phi)``; the spin perturbation ``chi' = V / r0 - theta'``, and
    ``vx = (r0 - r_j)(1/r0 + kappa) + u'/V + r_j chi'/V - sigma a_j psi'/V``.
    """
    write_contact_frame(px, py, pz, nx, ny, nz, gap, out)
    out[GeometryOut.RW] = r_j
    out[GeometryOut.SUPPORT_DR] = r0 - r_j
    curv = kappa / (1.0 + kappa * (r0 - r_j))
    out[GeometryOut.SUPPORT_CURV] = curv
    out[GeometryOut.ANGLE] = angle
    if nominal_patch:
        out[GeometryOut.A] = 0.5 * (1.0 / r0 + kappa)
    else:
        out[GeometryOut.A] = 0.5 * (1.0 / r_j + curv)
    out[GeometryOut.B] = 0.5 / gp[GeometryParam.CROWN]
    out[GeometryOut.XI_STAR] = xi_star
    out[GeometryOut.XI] = xi
    out[GeometryOut.LATPOS] = lateral
    cphi = math.sqrt(f[1] * f[1] + f[4] * f[4])
    theta_dot = (-angvel[0] * f[3] + angvel[1] * f[0]) / cphi
    psi_dot = angvel[2] - theta_dot * f[7]
    chi_dot = speed / r0 - theta_dot
    out[GeometryOut.VX] = (
        (r0 - r_j) * (1.0 / r0 + kappa)
        + linvel[0] / speed
        + r_j * chi_dot / speed
        - sg * lateral * psi_dot / speed
    )
    out[GeometryOut.ITER] = 0.0


@njit(cache=True)
def paper_contact_kernel(centre, rot, linvel, angvel, side, gp, speed, out):
    """The paper model for one wheel: closed-form location (eqs 10, 11, 15, 21-25 with
    docs/ERRATA.md), a gap linearised about the nominal pose and the paper's creepages (eqs 48-49).

    Gap: the exact gap's first-order expansion in small angles, with the paper's eq (8) as its
    second-order part. The exact first-order gap is the normal component of the displacement of
    the wheel's nominal contact point ``p_j = (0, sigma a0, -r0)``,
    ``n0 . ((u, v, w) + (phi, 0, psi) x p_j)`` with ``n0 = (0, -sigma sin g0, cos g0)``, i.e.
    ``cos(g0) (-sigma tan(g0) (v + r0 phi) + w + sigma a0 phi)``; the paper model takes
    ``tan g0 -> g0`` (relative difference g0^2/3 = 4e-4) and subtracts eq (8):
    ``gap = cos(g0) (-sigma g0 (v + r0 phi) + w + sigma a0 phi - C0 v^2/2 + D0 psi^2/2)``,
    whose zero set is exactly eqs (7)-(8): ``phi = A0 v``, ``w = C0 v^2/2 - D0 psi^2/2``.
    Support rolling radius: ``r_r + r0 - r_j`` (A3.24, suspect per docs/ERRATA.md);
    A = (1/r_j + 1/(r_r + r0 - r_j)) / 2, B = 1/(2 R_R) (straight generatrix).
    """
    sg = -1.0 if side == 0 else 1.0
    f = spin_free_frame(rot)
    r0 = gp[GeometryParam.R0]
    a0 = gp[GeometryParam.A0]
    g0 = gp[GeometryParam.GAMMA]
    kappa = gp[GeometryParam.KAPPA]
    lam = gp[GeometryParam.LAMBDA]
    u = centre[0]
    v = centre[1]
    w = centre[2]
    phi = math.asin(f[7])
    psi = math.atan2(f[3], f[0])
    r_j = r0 + sg * lam * v
    a_j = a0 - sg * lam * v / g0
    den = 1.0 + r0 * kappa
    xi_star = r0 * (-u * kappa + sg * (a0 * kappa + g0) * psi) / den
    xi = (u - sg * gp[GeometryParam.B0] * psi) / den
    delta = g0 + sg * phi
    nx = kappa * xi
    ny = -sg * delta
    nz = 1.0
    nn = math.sqrt(nx * nx + ny * ny + nz * nz)
    nx /= nn
    ny /= nn
    nz /= nn
    bx = xi_star
    by = sg * a_j
    bz = -r_j
    px = centre[0] + f[0] * bx + f[1] * by + f[2] * bz
    py = centre[1] + f[3] * bx + f[4] * by + f[5] * bz
    pz = centre[2] + f[6] * bx + f[7] * by + f[8] * bz
    gap = gp[GeometryParam.COS] * (
        -sg * g0 * (v + r0 * phi)
        + w
        + sg * a0 * phi
        - 0.5 * gp[GeometryParam.C0] * v * v
        + 0.5 * gp[GeometryParam.D0] * psi * psi
    )
    # creepages, eqs (48)-(49) with docs/ERRATA.md (see kinematics.paper_creepage)
    _closed_form_outputs(
        f, linvel, angvel, sg, gp, r0, kappa, speed, px, py, pz, nx, ny, nz, gap, r_j, a_j,
        xi_star, xi, delta, False, out,
    )  # fmt: skip
    out[GeometryOut.VY] = (
        -psi + (1.0 + gp[GeometryParam.A0C] * (r_j + g0 * a_j)) * linvel[1] / speed
    )
    out[GeometryOut.SPIN] = -sg * g0 * (1.0 / r0 + kappa)


@njit(cache=True)
def knife_edge_contact_kernel(centre, rot, linvel, angvel, side, gp, speed, out):
    """Conical wheels on knife-edge rails, the kinematics of the Cooperrider benchmark
    (Cooperrider 1972; Kaas-Petersen 1986): constant conicity lambda = tan(gamma0), the
    contact on the wheel at the fixed lateral arm a0, the normal vertical (a fixed contact
    angle of zero: no gravitational stiffness), no spin creepage, the patch of the nominal
    contact. Per wheel (sigma = -1 right, +1 left; v the lateral displacement):

        r_j = r0 + sigma lambda v                 rolling radius (for the creepage only)
        gap = z_P + r0,  P = c + R (xi*, sigma a0, -r0)   the wheel's point above the rail
        vx = (r0 - r_j)(1/r0 + kappa) + u'/V + r_j chi'/V - sigma a0 psi'/V
        vy = v'/V - psi,   spin = 0

    (on track, vx = -sigma (a0 psi'/V + lambda v / r0) + the spin perturbation: the benchmark's
    creepages). The rolling-radius change does not move the wheel vertically, so the wheelset
    keeps its roll (no kinematic roll, as in the benchmark's equations). On rollers
    (kappa = 1/r_r > 0) the contact moves along the roller with the wheelset's longitudinal
    position and yaw as in the paper model with gamma0 -> 0 in the contact location
    (``paper_contact_kernel``), and the normal tilts with it."""
    sg = -1.0 if side == 0 else 1.0
    f = spin_free_frame(rot)
    r0 = gp[GeometryParam.R0]
    a0 = gp[GeometryParam.A0]
    kappa = gp[GeometryParam.KAPPA]
    lam = gp[GeometryParam.TAN]
    u = centre[0]
    v = centre[1]
    psi = math.atan2(f[3], f[0])
    r_j = r0 + sg * lam * v
    den = 1.0 + r0 * kappa
    xi_star = r0 * kappa * (-u + sg * a0 * psi) / den
    xi = (u - sg * a0 * psi) / den
    nx = kappa * xi
    nz = 1.0
    nn = math.sqrt(nx * nx + nz * nz)
    nx /= nn
    nz /= nn
    px = centre[0] + f[0] * xi_star + f[1] * sg * a0 - f[2] * r0
    py = centre[1] + f[3] * xi_star + f[4] * sg * a0 - f[5] * r0
    pz = centre[2] + f[6] * xi_star + f[7] * sg * a0 - f[8] * r0
    gap = pz + r0
    _closed_form_outputs(
        f, linvel, angvel, sg, gp, r0, kappa, speed, px, py, pz, nx, 0.0, nz, gap, r_j, a0,
        xi_star, xi, 0.0, True, out,
    )  # fmt: skip
    out[GeometryOut.VY] = linvel[1] / speed - psi
    out[GeometryOut.SPIN] = 0.0


@njit(cache=True, inline="always")
def wheel_contact(centre, rot, linvel, angvel, side, gp, speed, model, warm, out):
    """One wheel's contact geometry and creepages (the simulation's per-step call).

    Arguments (world = track frame, SI): ``centre`` (3,) wheelset centre [m]; ``rot`` (3, 3)
    world <- body (body y = axle); ``linvel`` (3,) centre velocity [m/s]; ``angvel`` (3,)
    angular velocity [rad/s] (world axes); ``side`` 0 right / 1 left; ``gp`` from
    ``pack_geometry``; ``speed`` V [m/s] > 0; ``model`` MODEL_EXACT / MODEL_PAPER /
    MODEL_KNIFE_EDGE; ``warm`` (2,)
    Newton start (s [m], theta [rad]), updated (exact model only); ``out`` (N_OUT,) filled.
    Returns the Newton iteration count (negative: not converged; 0 for the paper model).
    """
    return _wheel_contact(centre, rot, linvel, angvel, side, gp, speed, model, warm, out, True)


@njit(cache=True, inline="always")
def wheel_contact_frame(centre, rot, linvel, angvel, side, gp, speed, model, warm, out):
    """``wheel_contact`` for the contact force alone (the native kernel's per-step call): the
    same outputs bit for bit, except that the exact model leaves the slots the force does not
    need (rolling radii to lateral position, ``exact.exact_contact_frame``) as they were."""
    return _wheel_contact(centre, rot, linvel, angvel, side, gp, speed, model, warm, out, False)


@njit(cache=True, inline="always")
def _wheel_contact(centre, rot, linvel, angvel, side, gp, speed, model, warm, out, full):
    if model == MODEL_PAPER:
        paper_contact_kernel(centre, rot, linvel, angvel, side, gp, speed, out)
        return 0
    if model == MODEL_KNIFE_EDGE:
        knife_edge_contact_kernel(centre, rot, linvel, angvel, side, gp, speed, out)
        return 0
    if full:
        iters = exact_search(centre, rot, side, gp, warm, out)
    else:
        iters = exact_contact_frame(centre, rot, side, gp, warm, out)
    creepage_kernel(centre, linvel, angvel, gp, speed, out)
    return iters


def wheel_contact_ref(
    centre: np.ndarray,
    rot: np.ndarray,
    linvel: np.ndarray,
    angvel: np.ndarray,
    side: int,
    gp: np.ndarray,
    speed: float,
    model: int,
    warm: np.ndarray,
) -> np.ndarray:
    """Reference twin of ``wheel_contact`` (numpy/scipy, not compiled); returns ``out``.

    Exact model: ``geometry_exact.exact_search_ref`` + ``kinematics.creepage_ref``.
    Paper model: the same closed forms as ``paper_contact_kernel`` in vector form.
    """
    centre = np.asarray(centre, dtype=float)
    linvel = np.asarray(linvel, dtype=float)
    angvel = np.asarray(angvel, dtype=float)
    if model == MODEL_EXACT:
        out = exact_search_ref(centre, rot, side, gp, warm)
        vx, vy, spin = creepage_ref(
            centre,
            linvel,
            angvel,
            out[GeometryOut.P : GeometryOut.P + 3],
            out[GeometryOut.Q : GeometryOut.Q + 3],
            out[GeometryOut.N : GeometryOut.N + 3],
            out[GeometryOut.TX : GeometryOut.TX + 3],
            float(gp[GeometryParam.KAPPA]),
            float(gp[GeometryParam.R0]),
            speed,
        )
        out[GeometryOut.VX], out[GeometryOut.VY], out[GeometryOut.SPIN] = vx, vy, spin
        return out
    if model == MODEL_KNIFE_EDGE:
        return _knife_edge_ref(centre, rot, linvel, angvel, side, gp, speed)
    sg = -1.0 if side == 0 else 1.0
    r0, a0, g0, kappa, lam = (
        gp[GeometryParam.R0],
        gp[GeometryParam.A0],
        gp[GeometryParam.GAMMA],
        gp[GeometryParam.KAPPA],
        gp[GeometryParam.LAMBDA],
    )
    phi, psi = angles_from_rotation(rot)
    frame = rotation_from_angles(phi, psi)
    u, v, w = centre
    r_j = r0 + sg * lam * v
    a_j = a0 - sg * lam * v / g0
    xi_star = r0 * (-u * kappa + sg * (a0 * kappa + g0) * psi) / (1.0 + r0 * kappa)
    xi = (u - sg * gp[GeometryParam.B0] * psi) / (1.0 + r0 * kappa)
    delta = g0 + sg * phi
    n = np.array([kappa * xi, -sg * delta, 1.0])
    n /= np.linalg.norm(n)
    p = centre + frame @ np.array([xi_star, sg * a_j, -r_j])
    n0 = np.array([0.0, -sg * g0, 1.0])  # small-angle nominal normal (unnormalised)
    p_nom = np.array([0.0, sg * a0, -r0])
    w_paper = (
        0.5 * gp[GeometryParam.C0] * v**2 - 0.5 * gp[GeometryParam.D0] * psi**2
    )  # eq (8), project frame
    disp = centre + np.cross(np.array([phi, 0.0, psi]), p_nom)
    gap = math.cos(g0) * (float(n0 @ disp) - w_paper)
    t_x = np.array([1.0, 0.0, 0.0]) - n[0] * n
    t_x /= np.linalg.norm(t_x)
    curv = kappa / (1.0 + kappa * (r0 - r_j))
    out = np.zeros(N_OUT)
    out[GeometryOut.P : GeometryOut.P + 3] = p
    out[GeometryOut.N : GeometryOut.N + 3] = n
    out[GeometryOut.TX : GeometryOut.TX + 3] = t_x
    out[GeometryOut.TY : GeometryOut.TY + 3] = np.cross(n, t_x)
    out[GeometryOut.Q : GeometryOut.Q + 3] = p - gap * n
    out[GeometryOut.GAP] = gap
    out[GeometryOut.RW] = r_j
    out[GeometryOut.SUPPORT_DR] = r0 - r_j
    out[GeometryOut.SUPPORT_CURV] = curv
    out[GeometryOut.ANGLE] = delta
    out[GeometryOut.A] = 0.5 * (1.0 / r_j + curv)
    out[GeometryOut.B] = 0.5 / gp[GeometryParam.CROWN]
    out[GeometryOut.XI_STAR] = xi_star
    out[GeometryOut.XI] = xi
    out[GeometryOut.LATPOS] = a_j
    # Euler rates: solve omega = psi_dot e_z + phi_dot e_x' + theta_dot a (a = frame[:, 1])
    basis = np.column_stack([np.array([0.0, 0.0, 1.0]), frame[:, 0], frame[:, 1]])
    psi_dot, _phi_dot, theta_dot = np.linalg.solve(basis, angvel)
    chi_dot = speed / r0 - theta_dot
    out[GeometryOut.VX] = (
        (r0 - r_j) * (1.0 / r0 + kappa)
        + linvel[0] / speed
        + r_j * chi_dot / speed
        - sg * a_j * psi_dot / speed
    )
    out[GeometryOut.VY] = (
        -psi + (1.0 + gp[GeometryParam.A0C] * (r_j + g0 * a_j)) * linvel[1] / speed
    )
    out[GeometryOut.SPIN] = -sg * g0 * (1.0 / r0 + kappa)
    return out


def _knife_edge_ref(
    centre: np.ndarray,
    rot: np.ndarray,
    linvel: np.ndarray,
    angvel: np.ndarray,
    side: int,
    gp: np.ndarray,
    speed: float,
) -> np.ndarray:
    """Vector form of ``knife_edge_contact_kernel`` (the twin ``wheel_contact_ref`` calls)."""
    sg = -1.0 if side == 0 else 1.0
    r0, a0 = float(gp[GeometryParam.R0]), float(gp[GeometryParam.A0])
    kappa, lam = float(gp[GeometryParam.KAPPA]), float(gp[GeometryParam.TAN])
    phi, psi = angles_from_rotation(rot)
    frame = rotation_from_angles(phi, psi)
    u, v = float(centre[0]), float(centre[1])
    r_j = r0 + sg * lam * v
    xi_star = r0 * kappa * (-u + sg * a0 * psi) / (1.0 + r0 * kappa)
    xi = (u - sg * a0 * psi) / (1.0 + r0 * kappa)
    n = np.array([kappa * xi, 0.0, 1.0])
    n /= np.linalg.norm(n)
    p = centre + frame @ np.array([xi_star, sg * a0, -r0])
    gap = float(p[2] + r0)
    t_x = np.array([1.0, 0.0, 0.0]) - n[0] * n
    t_x /= np.linalg.norm(t_x)
    out = np.zeros(N_OUT)
    out[GeometryOut.P : GeometryOut.P + 3] = p
    out[GeometryOut.N : GeometryOut.N + 3] = n
    out[GeometryOut.TX : GeometryOut.TX + 3] = t_x
    out[GeometryOut.TY : GeometryOut.TY + 3] = np.cross(n, t_x)
    out[GeometryOut.Q : GeometryOut.Q + 3] = p - gap * n
    out[GeometryOut.GAP] = gap
    out[GeometryOut.RW] = r_j
    out[GeometryOut.SUPPORT_DR] = r0 - r_j
    out[GeometryOut.SUPPORT_CURV] = kappa / (1.0 + kappa * (r0 - r_j))
    out[GeometryOut.A] = 0.5 * (1.0 / r0 + kappa)
    out[GeometryOut.B] = 0.5 / gp[GeometryParam.CROWN]
    out[GeometryOut.XI_STAR] = xi_star
    out[GeometryOut.XI] = xi
    out[GeometryOut.LATPOS] = a0
    basis = np.column_stack([np.array([0.0, 0.0, 1.0]), frame[:, 0], frame[:, 1]])
    psi_dot, _phi_dot, theta_dot = np.linalg.solve(basis, angvel)
    chi_dot = speed / r0 - theta_dot
    out[GeometryOut.VX] = (
        (r0 - r_j) * (1.0 / r0 + kappa)
        + linvel[0] / speed
        + r_j * chi_dot / speed
        - sg * a0 * psi_dot / speed
    )
    out[GeometryOut.VY] = linvel[1] / speed - psi
    return out


# ---------------------------------------------------------------------------------------------
# poses, the constraint manifold, effective coefficients
# ---------------------------------------------------------------------------------------------


def pose_contacts(
    gp: np.ndarray,
    lateral: float,
    yaw: float,
    longitudinal: float = 0.0,
    vertical: float = 0.0,
    roll: float = 0.0,
    speed: float = 1.0,
    model: int = MODEL_EXACT,
    linvel: np.ndarray | None = None,
    angvel: np.ndarray | None = None,
) -> np.ndarray:
    """(2, N_OUT) contact outputs (right, left) at the pose (u, v, w, phi, psi) [m, rad].

    Default velocities: steady rolling with zero pose rates, i.e. linvel = 0 and the wheelset
    spinning at V / r0 about its axle (angvel = (V / r0) rot[:, 1]).
    """
    rot = rotation_from_angles(roll, yaw)
    centre = np.array([longitudinal, lateral, vertical], dtype=float)
    lv = np.zeros(3) if linvel is None else np.asarray(linvel, dtype=float)
    av = (
        (speed / gp[GeometryParam.R0]) * rot[:, 1]
        if angvel is None
        else np.asarray(angvel, dtype=float)
    )
    out = np.zeros((2, N_OUT))
    for side in (0, 1):
        warm = np.zeros(2)
        it = wheel_contact(centre, rot, lv, av, side, gp, speed, model, warm, out[side])
        if it < 0:
            raise NumericalError(
                f"exact contact search did not converge for side {side} at v={lateral:g} m, "
                f"psi={yaw:g} rad, u={longitudinal:g} m (pose outside the search's range?)"
            )
    return out


def constrained_pose(
    gp: np.ndarray,
    lateral: float,
    yaw: float,
    longitudinal: float = 0.0,
    model: int = MODEL_EXACT,
) -> tuple[float, float]:
    """(w [m], phi [rad]) with both gaps zero: the rigid-contact constraint manifold.

    Newton on the two gaps in (w, phi) with a central-difference Jacobian (steps 1e-7 m and
    1e-7 rad; the gaps are smooth). ``lateral`` v [m] (+ left), ``yaw`` psi [rad] (+ about z),
    ``longitudinal`` u [m] (+ forward; it matters on rollers). For MODEL_PAPER the paper gap
    gives phi = tan(g0) v / (a0 - r0 tan g0) (eq 7 to first order), w = eq (8).
    """
    for name, val in (("lateral", lateral), ("yaw", yaw), ("longitudinal", longitudinal)):
        if not math.isfinite(val):
            raise ParameterError(f"{name} displacement must be a finite number, got {val!r}")
    x = np.array([0.0, gp[GeometryParam.A0C] * lateral])
    h = 1e-7
    for _ in range(30):
        gaps = _gaps(gp, lateral, yaw, longitudinal, x[0], x[1], model)
        jac = np.empty((2, 2))
        for k in range(2):
            dx = np.zeros(2)
            dx[k] = h
            xp, xm = x + dx, x - dx
            jac[:, k] = (
                _gaps(gp, lateral, yaw, longitudinal, xp[0], xp[1], model)
                - _gaps(gp, lateral, yaw, longitudinal, xm[0], xm[1], model)
            ) / (2.0 * h)
        step = np.linalg.solve(jac, -gaps)
        x += step
        if abs(step[0]) < 1e-16 and abs(step[1]) < 1e-16 or np.max(np.abs(gaps)) < 1e-17:
            return float(x[0]), float(x[1])
    if np.max(np.abs(_gaps(gp, lateral, yaw, longitudinal, x[0], x[1], model))) < 1e-14:
        return float(x[0]), float(x[1])
    raise NumericalError(
        f"constraint manifold: no zero-gap pose found at v={lateral:g} m, psi={yaw:g} rad, "
        f"u={longitudinal:g} m"
    )


def _gaps(
    gp: np.ndarray, v: float, psi: float, u: float, w: float, phi: float, model: int
) -> np.ndarray:
    out = pose_contacts(gp, v, psi, u, w, phi, 1.0, model)
    return np.array([out[0, GeometryOut.GAP], out[1, GeometryOut.GAP]])


@dataclass(frozen=True)
class EffectiveCoefficients:
    """Effective geometric coefficients of the constraint manifold (project sign convention)."""

    A0: float  # dphi/dv at the centred pose [1/m]
    C0: float  # d2w/dv2 [1/m]
    D0: float  # -d2w/dpsi2 [m]
    lambda_: float  # d r_left / dv = (r_left - r_right) / (2 v) as v -> 0 [-]
    shift_per_yaw: float  # d xi*_right / dpsi [m/rad] (wheelset frame)
    support_shift_per_yaw: float  # d xi_right / dpsi [m/rad] (support frame)
    shift_per_u: float  # d xi*_right / du [-]
    support_shift_per_u: float  # d xi_right / du [-]
    vertical_per_u2: float  # d2w/du2 [1/m] (rollers: the wheelset sinks as it moves along x)
    longitudinal_creepage_per_v: float  # d vx_right / dv at steady rolling [1/m]


def effective_coefficients(
    gp: np.ndarray,
    model: int = MODEL_EXACT,
    step_v: float = 1e-3,
    step_psi: float = 1e-3,
    step_u: float = 1e-3,
) -> EffectiveCoefficients:
    """Central differences on the constraint manifold at the centred pose.

    Steps ``step_v`` [m], ``step_psi`` [rad], ``step_u`` [m]: truncation error O(step^2 / l^2)
    with l ~ R_R, a0 (about 1e-5 relative at 1 mm), rounding ~ 1e-16 m / step^2 (negligible).
    """

    def pose(v: float = 0.0, psi: float = 0.0, u: float = 0.0) -> tuple[float, float]:
        return constrained_pose(gp, v, psi, u, model)

    w_p, phi_p = pose(v=step_v)
    w_m, phi_m = pose(v=-step_v)
    w_0, _ = pose()
    a0c = (phi_p - phi_m) / (2.0 * step_v)
    c0 = (w_p - 2.0 * w_0 + w_m) / step_v**2
    wy_p, _ = pose(psi=step_psi)
    wy_m, _ = pose(psi=-step_psi)
    d0 = -(wy_p - 2.0 * w_0 + wy_m) / step_psi**2

    def contacts(v: float = 0.0, psi: float = 0.0, u: float = 0.0) -> np.ndarray:
        w, phi = pose(v, psi, u)
        return pose_contacts(gp, v, psi, u, w, phi, 1.0, model)

    cv_p = contacts(v=step_v)
    cv_m = contacts(v=-step_v)
    lam = (cv_p[1, GeometryOut.RW] - cv_m[1, GeometryOut.RW]) / (2.0 * step_v)
    dvx = (cv_p[0, GeometryOut.VX] - cv_m[0, GeometryOut.VX]) / (2.0 * step_v)
    cy_p = contacts(psi=step_psi)
    cy_m = contacts(psi=-step_psi)
    cu_p = contacts(u=step_u)
    cu_m = contacts(u=-step_u)
    wu_p, _ = pose(u=step_u)
    wu_m, _ = pose(u=-step_u)
    return EffectiveCoefficients(
        A0=a0c,
        C0=c0,
        D0=d0,
        lambda_=lam,
        shift_per_yaw=(cy_p[0, GeometryOut.XI_STAR] - cy_m[0, GeometryOut.XI_STAR])
        / (2.0 * step_psi),
        support_shift_per_yaw=(cy_p[0, GeometryOut.XI] - cy_m[0, GeometryOut.XI])
        / (2.0 * step_psi),
        shift_per_u=(cu_p[0, GeometryOut.XI_STAR] - cu_m[0, GeometryOut.XI_STAR]) / (2.0 * step_u),
        support_shift_per_u=(cu_p[0, GeometryOut.XI] - cu_m[0, GeometryOut.XI]) / (2.0 * step_u),
        vertical_per_u2=(wu_p - 2.0 * w_0 + wu_m) / step_u**2,
        longitudinal_creepage_per_v=dvx,
    )


# ---------------------------------------------------------------------------------------------
# steady rolling in the constrained pose (the ``geometry`` sub-command)
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class WheelState:
    """One wheel in steady rolling (project frame, SI)."""

    side: str  # "right" (y = -a0) or "left"
    rolling_radius: float  # r_j [m], distance of the wheel's contact point from the axle
    support_rolling_radius: float  # [m], support contact point to its axis (inf on track)
    support_curvature: float  # 1 / support_rolling_radius [1/m] (0 on track)
    contact_angle: float  # [rad], normal's tilt toward the track centre
    lateral_position: float  # a_j [m], body-frame |y| of the contact point
    shift: float  # xi*_j [m], body-frame x of the contact point
    support_shift: float  # xi_j [m], support-frame x of the contact point
    gap: float  # [m], signed, negative in penetration
    creep_longitudinal: float  # v_x [-]
    creep_lateral: float  # v_y [-]
    creep_spin: float  # phi_s [1/m]
    curvature_a: float  # Hertz A [1/m]
    curvature_b: float  # Hertz B [1/m]


@dataclass(frozen=True)
class SteadyRolling:
    """Steady rolling at speed V in the constrained pose with zero pose rates."""

    model: GeometryModel
    speed: float  # V [m/s]
    lateral: float  # v [m]
    yaw: float  # psi [rad]
    longitudinal: float  # u [m]
    roll: float  # phi [rad]
    vertical: float  # w [m]
    wheels: tuple[WheelState, WheelState]
    A0: float  # [1/m], effective (exact) or the paper's
    C0: float  # [1/m]
    D0: float  # [m]
    lambda_: float  # [-]
    longitudinal_creepage_factor: float  # (d vx/dv on this support) / (d vx/dv on track)


def steady_rolling(
    params: ContactParams,
    model: GeometryModel,
    lateral: float = 0.0,
    yaw: float = 0.0,
    longitudinal: float = 0.0,
    speed: float = 30.0,
) -> SteadyRolling:
    """The wheelset rolling steadily at ``speed`` V [m/s] in its constrained pose.

    Pose: exact model, both gaps zero (``constrained_pose``); paper model, eqs (7)-(8)
    (``phi = A0 v``, ``w = C0 v^2/2 - D0 psi^2/2``). Zero pose rates, wheel spin V / r0 about
    the axle. Coefficients: effective (constraint manifold) for the exact model, the closed
    forms (eq 9, 13) for the paper. ``longitudinal_creepage_factor``: the right wheel's
    d v_x / d v on this support over the same on track (paper: (r0 + r_r)/r_r).
    """
    for name, val in (("lateral", lateral), ("yaw", yaw), ("longitudinal", longitudinal)):
        if not math.isfinite(val):
            raise ParameterError(f"--{name} must be a finite number, got {val!r}")
    if not (math.isfinite(speed) and speed > 0.0):
        raise ParameterError(f"--speed must be a finite number > 0 m/s, got {speed!r}")
    gp = pack_geometry(params)
    flag = model.code
    if model is GeometryModel.PAPER:
        coef = paper_coefficients(params)
        phi = coef.A0 * lateral
        w = 0.5 * coef.C0 * lateral**2 - 0.5 * coef.D0 * yaw**2
        a0c, c0, d0, lam = coef.A0, coef.C0, coef.D0, coef.lambda_
    else:
        w, phi = constrained_pose(gp, lateral, yaw, longitudinal, flag)
        eff = effective_coefficients(gp, flag)
        a0c, c0, d0, lam = eff.A0, eff.C0, eff.D0, eff.lambda_
    out = pose_contacts(gp, lateral, yaw, longitudinal, w, phi, speed, flag)
    on_track = pack_geometry(params.with_support("track"))
    here = effective_coefficients(gp, flag).longitudinal_creepage_per_v
    track = effective_coefficients(on_track, flag).longitudinal_creepage_per_v
    kappa = params.support_curvature
    wheels = []
    for side, name in ((0, "right"), (1, "left")):
        o = out[side]
        curv = float(o[GeometryOut.SUPPORT_CURV])
        rr = math.inf if kappa == 0.0 else 1.0 / kappa + float(o[GeometryOut.SUPPORT_DR])
        wheels.append(
            WheelState(
                side=name,
                rolling_radius=float(o[GeometryOut.RW]),
                support_rolling_radius=rr,
                support_curvature=curv,
                contact_angle=float(o[GeometryOut.ANGLE]),
                lateral_position=float(o[GeometryOut.LATPOS]),
                shift=float(o[GeometryOut.XI_STAR]),
                support_shift=float(o[GeometryOut.XI]),
                gap=float(o[GeometryOut.GAP]),
                creep_longitudinal=float(o[GeometryOut.VX]),
                creep_lateral=float(o[GeometryOut.VY]),
                creep_spin=float(o[GeometryOut.SPIN]),
                curvature_a=float(o[GeometryOut.A]),
                curvature_b=float(o[GeometryOut.B]),
            )
        )
    return SteadyRolling(
        model=model,
        speed=speed,
        lateral=lateral,
        yaw=yaw,
        longitudinal=longitudinal,
        roll=phi,
        vertical=w,
        wheels=(wheels[0], wheels[1]),
        A0=a0c,
        C0=c0,
        D0=d0,
        lambda_=lam,
        longitudinal_creepage_factor=here / track,
    )
