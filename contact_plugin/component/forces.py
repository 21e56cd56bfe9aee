"""The wheelset's contact force model: pose and twist -> per-wheel normal and creep forces.

This is the per-step physics of the native kernel (``contact_plugin.component.native``, through
``contact_law_nb``) and of the six-coordinate functions below (``wheel_forces_*``: a pose
``q = (x, y, z, psi, phi, theta)`` with ``R = Rz(psi) Rx(phi) Ry(theta)`` and its rate), and the
force model that ``wheelset_mj.analysis.stability.sweep`` linearises; it imports no MuJoCo. Per
wheel j:

1. geometry and creepages from the pose: ``contact_plugin.geometry.contact.wheel_contact`` (exact
contact
   search, or the paper's closed forms) gives the contact point P, normal n (support -> wheel),
   tangents t_x, t_y = n x t_x, the signed gap g and the creepages (vx, vy, spin);
2. elastic normal force, Hertz: ``N_e = K delta^(3/2)`` with the approach ``delta = -g`` and
   ``K`` of the nominal contact (the curvatures change by < 0.1 % over the flange clearance:
   the wheel radius changes by lambda v), plus a contact damping ``c(delta) d(delta)/dt`` with
   ``c = 2 zeta sqrt(m/2 dN/ddelta)`` (``zeta = NORMAL_DAMPING_RATIO`` of the bounce mode at the
   current approach); ``N = max(0, N_e + damping)``, exactly 0 when the wheel lifts
   (``delta <= 0``: no force, no NaN). The approach rate is the normal velocity of the support's
   material point relative to the wheel's, ``-(v_P - v_Q) . n``;
3. contact patch: semi-axes ``a, b = a1, b1 N^(1/3)`` (Hertz, shape of the nominal contact);
4. creep law (``creep_law_nb``: every ``CreepModel`` and a user-supplied law; the scalar laws
   through ``contact_plugin.mechanics.creep.creep_forces_nb``, Polach with the parameter set of
   the settings (``ContactParam.POLACH_*``), the table law with the table of the law data
   (``contact_plugin.component.law_data``), a user law through its function pointer
   (``contact_plugin.component.user_law``)) -> Tx, Ty (contact frame) and the spin moment Mz,
   forces ON THE WHEEL;
5. the wheel's contact force ``F = N n + Tx t_x + Ty t_y`` at P and moment ``M = Mz n``,
   track frame.

The track frame translates at V with the vehicle; the support moves under it (rails at -V,
rollers turning at -V/r_r). ``ContactParam.FRAME_SPEED`` lets a test run the same physics in a
frame where the rails stand still and the wheelset moves at +V (Galilean check): velocities
are taken relative to the track frame by subtracting it.

Per-wheel record (row j of ``out``, columns ``OUT_*``) - see ``WHEEL_OUTPUT_NAMES``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum
from typing import TYPE_CHECKING

import numpy as np

from contact_plugin.component.law_data import (
    pack_table,
    table_creep_nb,
    table_creep_ref,
    unpack_table,
)
from contact_plugin.component.user_law import UserLaw, call_user_law_nb, call_user_law_ref
from contact_plugin.errors import ContactInputError
from contact_plugin.geometry.contact import (
    GeometryModel,
    pack_geometry,
    wheel_contact,
    wheel_contact_ref,
)
from contact_plugin.geometry.creepage import relative_velocity_nb, relative_velocity_ref
from contact_plugin.geometry.exact import (
    N_OUT as N_GEOMETRY_OUT,
)
from contact_plugin.geometry.exact import (
    GeometryOut,
    GeometryParam,
)
from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.creep import (
    MODEL_FASTRIP,
    MODEL_FASTSIM,
    MODEL_LINEAR,
    MODEL_POLACH,
    MODEL_TABLE,
    MODEL_USER,
    MODEL_VERMEULEN_JOHNSON,
    CreepModel,
    creep_forces_nb,
)
from contact_plugin.mechanics.fastrip import fastrip_forces_nb, fastrip_ref
from contact_plugin.mechanics.fastsim import fastsim_forces_nb
from contact_plugin.mechanics.hertz import (
    hertz_normal_force,
    hertz_normal_force_nb,
    hertz_shape,
    nominal_curvatures,
)
from contact_plugin.mechanics.kalker import kalker_coefficients_nb
from contact_plugin.mechanics.polach import (
    POLACH_DRY,
    PolachParameters,
    polach_forces_nb,
    polach_forces_ref,
)
from contact_plugin.mechanics.vermeulen_johnson import vermeulen_johnson_forces_nb
from contact_plugin.records import ContactParams

if TYPE_CHECKING:
    from contact_plugin.mechanics.table_law import CreepTable

NORMAL_DAMPING_RATIO = 0.1  # zeta of the vertical bounce mode on the Hertz springs [-]


class ContactParam(IntEnum):
    """Slots of the packed contact-settings array (float64, length ``N_CONTACT``)."""

    SPEED = 0  # V [m/s], normalises the creepages and drives the support
    MU = 1  # mu [-]
    E = 2  # Young's modulus E [Pa]
    NU = 3  # Poisson's ratio nu [-]
    K = 4  # Hertz constant K [N m^-1.5], N = K delta^1.5
    A1 = 5  # a / N^(1/3) [m N^-1/3]
    B1 = 6  # b / N^(1/3) [m N^-1/3]
    MODEL = 7  # CreepModel.code, or creep.MODEL_USER (a user law at USER_LAW)
    NX = 8  # FASTSIM elements along x
    NY = 9  # FASTSIM strips along y
    DAMPING = 10  # 2 zeta sqrt(m / 2) [kg^0.5]: c = ContactParam.DAMPING sqrt(dN/ddelta)
    GEOMETRY_MODEL = 11  # GeometryModel.code
    FLANGE_ON = 12  # 1: flange spring on, 0: off
    FLANGE_CLEARANCE = 13  # [m]
    FLANGE_STIFFNESS = 14  # [N/m]
    FRAME_SPEED = 15  # speed of the simulation frame relative to the track frame [m/s]
    POLACH_KA = 16  # Polach's k_A [-] (Polach 2005, Table 2), the law's mu0 is MU
    POLACH_KS = 17  # Polach's k_S [-]
    POLACH_A = 18  # Polach's A = mu_inf / mu0 [-]
    POLACH_B = 19  # Polach's B [s/m]; the slip velocity is w = SPEED * s_C
    USER_LAW = 20  # address of a user law's cfunc (MODEL = creep.MODEL_USER), 0: none
    # prescribed linear creep coefficients per wheel [N] (MaterialParams), 0: Kalker's at the
    # patch; used by the linear and the Vermeulen-Johnson laws (_prescribed_creep_nb)
    CREEP_F11 = 21  # f11 [N], longitudinal
    CREEP_F22 = 22  # f22 [N], lateral


N_CONTACT = 23


class WheelOut(IntEnum):
    """Columns of the per-wheel contact record (float64, length ``N_WHEEL_OUTPUTS``); a vector
    occupies three columns from its member's index."""

    N = 0  # normal force N [N] (>= 0)
    TX = 1  # longitudinal creep force Tx [N], on the wheel, along t_x
    TY = 2  # lateral creep force Ty [N], on the wheel, along t_y
    MZ = 3  # spin moment Mz [N m], on the wheel, about n
    VX = 4  # longitudinal creepage vx [-]
    VY = 5  # lateral creepage vy [-]
    SPIN = 6  # spin creepage [1/m]
    PX = 7  # 7:10 contact point P on the wheel [m], frame of the simulation
    FX = 10  # 10:13 contact force on the wheel F [N], world
    MX = 13  # 13:16 spin moment vector M = Mz n [N m], world
    NX = 16  # 16:19 contact normal n (support -> wheel), world
    GAP = 19  # signed gap [m] (negative: approach)
    A = 20  # patch semi-axis a (rolling direction) [m]
    B = 21  # patch semi-axis b (lateral) [m]
    ADHESION = 22  # adhesion area fraction [-] (1 for the linear law, 0 without contact)
    ITER = 23  # contact-search Newton iterations (negative: not converged)


N_WHEEL_OUTPUTS = 24

WHEEL_OUTPUT_NAMES = (
    "normal_force",
    "creep_force_x",
    "creep_force_y",
    "spin_moment",
    "creepage_x",
    "creepage_y",
    "spin_creepage",
    "contact_x",
    "contact_y",
    "contact_z",
    "force_x",
    "force_y",
    "force_z",
    "moment_x",
    "moment_y",
    "moment_z",
    "normal_x",
    "normal_y",
    "normal_z",
    "gap",
    "semi_axis_a",
    "semi_axis_b",
    "adhesion_fraction",
    "search_iterations",
)


@dataclass(frozen=True)
class ContactSetup:
    """Everything the per-step kernel needs, packed for numba."""

    geometry: np.ndarray  # contact_plugin.geometry.contact.pack_geometry
    contact: np.ndarray  # CONTACT_* layout
    warm_start: np.ndarray  # (2, 2): per wheel Newton start (s [m], theta [rad])
    static_vertical: float  # w [m] at which the static load is carried (Hertz approach)
    creep_model: CreepModel
    geometry_model: GeometryModel
    # the law's data: the packed creep table of the table law (law_data.pack_table), else empty
    law_data: np.ndarray = field(default_factory=lambda: np.zeros(0))
    user_law: UserLaw | None = None  # a user-supplied law in place of creep_model


def build_contact_setup(
    params: ContactParams,
    speed: float,
    creep_model: CreepModel = CreepModel.LINEAR,
    geometry_model: GeometryModel = GeometryModel.EXACT,
    flange: bool = True,
    fastsim_grid: tuple[int, int] = (20, 20),
    frame_speed: float = 0.0,
    polach: PolachParameters = POLACH_DRY,
    table: CreepTable | None = None,
    user_law: UserLaw | None = None,
) -> ContactSetup:
    """Pack the contact-law parameters for ``params`` at speed ``speed`` [m/s].

    ``polach``: Polach's parameter set (its k_A, k_S, A, B; mu0 is the material's friction
    coefficient), packed whatever the law; ``table``: the table law's table
    (``table_law.load_creep_table``), needed with ``CreepModel.TABLE``, its nu equal to the
    material's and the nominal a/b inside it; ``user_law``: a user law
    (``user_law.user_law``) that replaces ``creep_model`` in the kernel.
    """
    mat = params.material
    w = params.wheelset
    curvature_x, curvature_y = nominal_curvatures(
        w.rolling_radius, w.cone_angle, params.support_radius, params.support.profile_radius
    )
    shape = hertz_shape(curvature_x, curvature_y, mat.youngs_modulus, mat.poisson_ratio)
    c = np.zeros(N_CONTACT)
    c[ContactParam.SPEED] = speed
    c[ContactParam.MU] = mat.friction_coefficient
    c[ContactParam.E] = mat.youngs_modulus
    c[ContactParam.NU] = mat.poisson_ratio
    c[ContactParam.K] = shape.hertz_constant
    c[ContactParam.A1] = shape.a_per_cbrt_load
    c[ContactParam.B1] = shape.b_per_cbrt_load
    c[ContactParam.MODEL] = creep_model.code
    c[ContactParam.NX], c[ContactParam.NY] = fastsim_grid
    c[ContactParam.DAMPING] = 2.0 * NORMAL_DAMPING_RATIO * math.sqrt(0.5 * params.wheelset.mass)
    c[ContactParam.GEOMETRY_MODEL] = geometry_model.code
    c[ContactParam.FLANGE_ON] = 1.0 if flange else 0.0
    c[ContactParam.FLANGE_CLEARANCE] = params.flange.clearance
    c[ContactParam.FLANGE_STIFFNESS] = params.flange.stiffness
    c[ContactParam.FRAME_SPEED] = frame_speed
    _check_polach(polach)
    c[ContactParam.POLACH_KA] = polach.k_a
    c[ContactParam.POLACH_KS] = polach.k_s
    c[ContactParam.POLACH_A] = polach.a_ratio
    c[ContactParam.POLACH_B] = polach.b_decay
    if mat.prescribed_creep:
        c[ContactParam.CREEP_F11] = mat.creep_coefficient_longitudinal
        c[ContactParam.CREEP_F22] = mat.creep_coefficient_lateral
    if user_law is not None:
        c[ContactParam.MODEL] = MODEL_USER
        c[ContactParam.USER_LAW] = float(user_law.address)
    law_data = np.zeros(0)
    if creep_model is CreepModel.TABLE and user_law is None:
        law_data = _checked_table(table, mat.poisson_ratio, shape.a_per_cbrt_load
                                  / shape.b_per_cbrt_load)  # fmt: skip
    approach = (params.normal_load_per_wheel / shape.hertz_constant) ** (2.0 / 3.0)
    return ContactSetup(
        geometry=pack_geometry(params),
        contact=c,
        warm_start=np.zeros((2, 2)),
        static_vertical=-approach / math.cos(params.wheelset.cone_angle),
        creep_model=creep_model,
        geometry_model=geometry_model,
        law_data=law_data,
        user_law=user_law,
    )


def _check_polach(pp: PolachParameters) -> None:
    if not (0.0 < pp.k_s <= pp.k_a <= 1.0) or not (0.0 < pp.a_ratio <= 1.0) or pp.b_decay < 0:
        raise ContactInputError(
            f"polach: the parameter set needs 0 < k_S <= k_A <= 1, 0 < A <= 1 and B >= 0, got "
            f"{pp!r} (use polach.POLACH_DRY or POLACH_WET)"
        )


def _checked_table(table: CreepTable | None, nu: float, a_over_b: float) -> np.ndarray:
    if table is None:
        raise ContactInputError(
            "creep_model 'table' needs its table: pass table=load_creep_table(...) "
            "(the shipped models/tables/creep_table.npz)"
        )
    if abs(nu - table.poisson_ratio) > 1e-9:
        raise ContactInputError(
            f"creep_model 'table': poisson_ratio = {nu:g} but the table was built for "
            f"{table.poisson_ratio:g}; rebuild it with scripts/build_creep_table.py --nu"
        )
    if not (table.a_over_b[0] <= a_over_b <= table.a_over_b[-1]):
        raise ContactInputError(
            f"creep_model 'table': the nominal a/b = {a_over_b:.4g} is outside the table "
            f"[{table.a_over_b[0]:g}, {table.a_over_b[-1]:g}]; use 'fastsim'"
        )
    return pack_table(table, a_over_b)  # the pair's fixed a/b: 64 nodes per lookup


@njit(cache=True)
def body_state_nb(qpos, qvel, frame_speed, centre, rot, linvel, angvel):
    """Centre, rotation Rz(psi) Rx(phi) Ry(theta), velocity (relative to the track frame) and
    angular velocity (world) of the wheelset from its six pose coordinates ``qpos`` (x, y, z
    [m], psi, phi, theta [rad]) and their rates ``qvel``."""
    centre[0] = qpos[0]
    centre[1] = qpos[1]
    centre[2] = qpos[2]
    spsi, cpsi = math.sin(qpos[3]), math.cos(qpos[3])
    sphi, cphi = math.sin(qpos[4]), math.cos(qpos[4])
    sth, cth = math.sin(qpos[5]), math.cos(qpos[5])
    # Rz Rx
    r00, r01, r02 = cpsi, -spsi * cphi, spsi * sphi
    r10, r11, r12 = spsi, cpsi * cphi, -cpsi * sphi
    r20, r21, r22 = 0.0, sphi, cphi
    # (Rz Rx) Ry
    rot[0, 0] = r00 * cth - r02 * sth
    rot[0, 1] = r01
    rot[0, 2] = r00 * sth + r02 * cth
    rot[1, 0] = r10 * cth - r12 * sth
    rot[1, 1] = r11
    rot[1, 2] = r10 * sth + r12 * cth
    rot[2, 0] = r20 * cth - r22 * sth
    rot[2, 1] = r21
    rot[2, 2] = r20 * sth + r22 * cth
    linvel[0] = qvel[0] - frame_speed
    linvel[1] = qvel[1]
    linvel[2] = qvel[2]
    # omega = psi' e_z + phi' (Rz e_x) + theta' (Rz Rx e_y)
    angvel[0] = qvel[4] * cpsi + qvel[5] * r01
    angvel[1] = qvel[4] * spsi + qvel[5] * r11
    angvel[2] = qvel[3] + qvel[5] * r21


@njit(cache=True, _nrt=True)  # its laws may allocate; pairs_passive_nb has no NRT
def creep_law_nb(contact, law, a, b, normal, vx, vy, spin):
    """Step 4 of the module docstring: (Tx [N], Ty [N], Mz [N m], adhesion) of the law of the
    settings ``contact`` (``ContactParam``) with its data ``law`` (the packed table, or empty)
    for semi-axes a, b [m], N [N] and creepages vx, vy [-], spin [1/m]; zeros for N <= 0."""
    if not (normal > 0.0):
        return 0.0, 0.0, 0.0, 0.0
    model = int(contact[ContactParam.MODEL])
    mu = contact[ContactParam.MU]
    nu = contact[ContactParam.NU]
    g = contact[ContactParam.E] / (2.0 * (1.0 + nu))
    if model == MODEL_POLACH:
        c11, c22, c23, c33 = kalker_coefficients_nb(a / b, nu)
        return polach_forces_nb(
            a, b, normal, mu, g, c11, c22, c23, c33, vx, vy, spin, contact[ContactParam.SPEED],
            contact[ContactParam.POLACH_KA], contact[ContactParam.POLACH_KS],
            contact[ContactParam.POLACH_A], contact[ContactParam.POLACH_B],
        )  # fmt: skip
    if model == MODEL_TABLE:
        return table_creep_nb(
            law, a, b, normal, mu, g, nu, vx, vy, spin, int(contact[ContactParam.NX]),
            int(contact[ContactParam.NY]),
        )  # fmt: skip
    if model == MODEL_FASTSIM:  # creep_forces_nb's FASTSIM through its forces-only entry
        c11, c22, c23, _ = kalker_coefficients_nb(a / b, nu)
        return fastsim_forces_nb(
            a, b, normal, mu, g, c11, c22, c23, vx, vy, spin, int(contact[ContactParam.NX]),
            int(contact[ContactParam.NY]), False,
        )  # fmt: skip
    if model == MODEL_FASTRIP:  # creep_forces_nb's FaStrip through its forces-only entry
        c11, c22, c23, _ = kalker_coefficients_nb(a / b, nu)
        return fastrip_forces_nb(
            a, b, normal, mu, g, c11, c22, c23, vx, vy, spin, int(contact[ContactParam.NX]),
            int(contact[ContactParam.NY]),
        )  # fmt: skip
    prescribed_law = model == MODEL_LINEAR or model == MODEL_VERMEULEN_JOHNSON  # noqa: SIM109
    if contact[ContactParam.CREEP_F11] > 0.0 and prescribed_law:
        return _prescribed_creep_nb(
            model, contact[ContactParam.CREEP_F11], contact[ContactParam.CREEP_F22], mu, normal,
            vx, vy,
        )  # fmt: skip
    if model == MODEL_USER:
        return call_user_law_nb(
            int(contact[ContactParam.USER_LAW]), vx, vy, spin, a, b, normal, mu, g, nu,
            contact[ContactParam.SPEED],
        )  # fmt: skip
    return creep_forces_nb(
        model, a, b, normal, mu, contact[ContactParam.E], nu, vx, vy, spin,
        int(contact[ContactParam.NX]), int(contact[ContactParam.NY]), False,
    )  # fmt: skip


@njit(cache=True)
def _prescribed_creep_nb(model, f11, f22, mu, normal, vx, vy):
    """The linear (``MODEL_LINEAR``) or the Vermeulen-Johnson law with the prescribed
    coefficients f11, f22 [N] of the settings (``ContactParam.CREEP_F11``/``CREEP_F22``): (Tx
    [N], Ty [N], Mz = 0, adhesion); the spin creepage takes no part (no f23, f33), as in the
    Cooperrider benchmark (Kaas-Petersen 1986)."""
    if model == MODEL_VERMEULEN_JOHNSON:
        return vermeulen_johnson_forces_nb(f11, f22, mu, normal, vx, vy)
    return -f11 * vx, -f22 * vy, 0.0, 1.0


@njit(cache=True, inline="always")
def contact_law_nb(geo, geometry, contact, law, centre, linvel, angvel, row):
    """Steps 2-5 of the module docstring for one wheel: fill the per-wheel record ``row``
    (``law``: the settings' law data, ``ContactSetup.law_data``)."""
    gap = geo[GeometryOut.GAP]
    approach = -gap
    n_el, stiffness = hertz_normal_force_nb(approach, contact[ContactParam.K])
    nx, ny, nz = geo[GeometryOut.N], geo[GeometryOut.N + 1], geo[GeometryOut.N + 2]
    normal = 0.0
    if n_el > 0.0:
        dvx, dvy, dvz = relative_velocity_nb(
            centre, linvel, angvel, geometry, contact[ContactParam.SPEED], geo
        )
        approach_rate = -(dvx * nx + dvy * ny + dvz * nz)
        damping = contact[ContactParam.DAMPING] * math.sqrt(stiffness)
        normal = max(0.0, n_el + damping * approach_rate)
    tx = ty = mz = adhesion = a = b = 0.0
    if normal > 0.0:
        cbrt = np.cbrt(normal)  # libm's cbrt: faster than pow(N, 1/3), and exact to 1 ulp
        a = contact[ContactParam.A1] * cbrt
        b = contact[ContactParam.B1] * cbrt
        tx, ty, mz, adhesion = creep_law_nb(
            contact, law, a, b, normal, geo[GeometryOut.VX], geo[GeometryOut.VY],
            geo[GeometryOut.SPIN],
        )  # fmt: skip
    row[WheelOut.N] = normal
    row[WheelOut.TX] = tx
    row[WheelOut.TY] = ty
    row[WheelOut.MZ] = mz
    row[WheelOut.VX] = geo[GeometryOut.VX]
    row[WheelOut.VY] = geo[GeometryOut.VY]
    row[WheelOut.SPIN] = geo[GeometryOut.SPIN]
    for k in range(3):
        row[WheelOut.PX + k] = geo[GeometryOut.P + k]
        row[WheelOut.FX + k] = (
            normal * geo[GeometryOut.N + k]
            + tx * geo[GeometryOut.TX + k]
            + ty * geo[GeometryOut.TY + k]
        )
        row[WheelOut.MX + k] = mz * geo[GeometryOut.N + k]
        row[WheelOut.NX + k] = geo[GeometryOut.N + k]
    row[WheelOut.GAP] = gap
    row[WheelOut.A] = a
    row[WheelOut.B] = b
    row[WheelOut.ADHESION] = adhesion


@njit(cache=True)
def wheel_forces_nb(qpos, qvel, geometry, contact, warm, out):
    """Fill ``out`` (2, N_WHEEL_OUTPUTS) with both wheels' records for the state (qpos, qvel).

    ``warm`` (2, 2) is the contact search's warm start, updated in place. No law data: the
    table law gives NaN forces here (use ``wheel_forces_law_nb``).
    """
    wheel_forces_law_nb(qpos, qvel, geometry, contact, np.zeros(0), warm, out)


@njit(cache=True)
def wheel_forces_law_nb(qpos, qvel, geometry, contact, law, warm, out):
    """``wheel_forces_nb`` with the law data ``law`` (``ContactSetup.law_data``)."""
    centre = np.empty(3)
    rot = np.empty((3, 3))
    linvel = np.empty(3)
    angvel = np.empty(3)
    geo = np.empty(N_GEOMETRY_OUT)
    body_state_nb(qpos, qvel, contact[ContactParam.FRAME_SPEED], centre, rot, linvel, angvel)
    model = int(contact[ContactParam.GEOMETRY_MODEL])
    for side in range(2):
        iters = wheel_contact(
            centre,
            rot,
            linvel,
            angvel,
            side,
            geometry,
            contact[ContactParam.SPEED],
            model,
            warm[side],
            geo,
        )
        contact_law_nb(geo, geometry, contact, law, centre, linvel, angvel, out[side])
        out[side, WheelOut.ITER] = iters


@njit(cache=True)
def flange_force_nb(lateral, contact):
    """Lateral flange force [N] on the wheelset at lateral displacement ``lateral`` [m]:
    ``-k_f (|v| - clearance) sign(v)`` beyond the clearance, 0 inside it or when switched off."""
    if contact[ContactParam.FLANGE_ON] == 0.0:
        return 0.0
    excess = abs(lateral) - contact[ContactParam.FLANGE_CLEARANCE]
    if excess <= 0.0:
        return 0.0
    return -math.copysign(contact[ContactParam.FLANGE_STIFFNESS] * excess, lateral)


def flange_force(lateral: float, contact: np.ndarray) -> float:
    """Plain-Python twin of ``flange_force_nb``."""
    if contact[ContactParam.FLANGE_ON] == 0.0:
        return 0.0
    excess = abs(lateral) - float(contact[ContactParam.FLANGE_CLEARANCE])
    return (
        0.0
        if excess <= 0.0
        else -math.copysign(float(contact[ContactParam.FLANGE_STIFFNESS]) * excess, lateral)
    )


# ---- plain-Python reference twin --------------------------------------------------------------


def body_state_ref(
    qpos: np.ndarray, qvel: np.ndarray, frame_speed: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Twin of ``body_state_nb`` with explicit rotation matrices: (centre, R, v, omega)."""

    def rz(t: float) -> np.ndarray:
        return np.array([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]])

    def rx(t: float) -> np.ndarray:
        return np.array([[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]])

    def ry(t: float) -> np.ndarray:
        return np.array([[math.cos(t), 0, math.sin(t)], [0, 1, 0], [-math.sin(t), 0, math.cos(t)]])

    yaw_rot, roll_rot = rz(float(qpos[3])), rx(float(qpos[4]))
    rot = yaw_rot @ roll_rot @ ry(float(qpos[5]))
    linvel = np.array([qvel[0] - frame_speed, qvel[1], qvel[2]], dtype=float)
    angvel = (
        qvel[3] * np.array([0.0, 0.0, 1.0])
        + qvel[4] * yaw_rot[:, 0]
        + qvel[5] * (yaw_rot @ roll_rot)[:, 1]
    )
    return np.array(qpos[:3], dtype=float), rot, linvel, angvel


def creep_law_ref(
    contact: np.ndarray,
    law: np.ndarray,
    a: float,
    b: float,
    normal: float,
    vx: float,
    vy: float,
    spin: float,
) -> tuple[float, float, float, float]:
    """Readable twin of ``creep_law_nb`` (each law's own reference: Polach's, the table's,
    FASTSIM's numpy twin, the closed forms; a user law through ctypes)."""
    from contact_plugin.mechanics.creep import saturated_creep_forces_nb
    from contact_plugin.mechanics.fastsim import fastsim_ref
    from contact_plugin.mechanics.kalker import creep_coefficients, linear_creep_forces
    from contact_plugin.mechanics.vermeulen_johnson import vermeulen_johnson_forces_ref

    e, nu, mu = (
        float(contact[ContactParam.E]),
        float(contact[ContactParam.NU]),
        float(contact[ContactParam.MU]),
    )
    if not normal > 0.0:
        return 0.0, 0.0, 0.0, 0.0
    coeffs = creep_coefficients(a, b, e, nu)
    model = int(contact[ContactParam.MODEL])
    g, speed = coeffs.shear_modulus, float(contact[ContactParam.SPEED])
    if model == MODEL_POLACH:
        pp = PolachParameters(
            k_a=float(contact[ContactParam.POLACH_KA]), k_s=float(contact[ContactParam.POLACH_KS]),
            a_ratio=float(contact[ContactParam.POLACH_A]),
            b_decay=float(contact[ContactParam.POLACH_B]), mu0=mu,
        )  # fmt: skip
        return polach_forces_ref(
            a, b, normal, mu, g, coeffs.c11, coeffs.c22, coeffs.c23, coeffs.c33, vx, vy, spin,
            speed, pp,
        )  # fmt: skip
    if model == MODEL_TABLE:
        if len(law) == 0:
            return math.nan, math.nan, math.nan, math.nan
        return table_creep_ref(
            unpack_table(law), a, b, normal, mu, g, nu, vx, vy, spin,
            int(contact[ContactParam.NX]), int(contact[ContactParam.NY]),
        )  # fmt: skip
    f11, f22 = float(contact[ContactParam.CREEP_F11]), float(contact[ContactParam.CREEP_F22])
    if f11 > 0.0 and model == CreepModel.VERMEULEN_JOHNSON.code:
        return vermeulen_johnson_forces_ref(f11, f22, mu, normal, vx, vy)
    if f11 > 0.0 and model == CreepModel.LINEAR.code:
        return -f11 * vx, -f22 * vy, 0.0, 1.0
    if model == MODEL_USER:
        return call_user_law_ref(
            int(contact[ContactParam.USER_LAW]), vx, vy, spin, a, b, normal, mu, g, nu, speed
        )
    if model == CreepModel.FASTSIM.code:
        res = fastsim_ref(
            a,
            b,
            normal,
            mu,
            coeffs.shear_modulus,
            coeffs.c11,
            coeffs.c22,
            coeffs.c23,
            vx,
            vy,
            spin,
            int(contact[ContactParam.NX]),
            int(contact[ContactParam.NY]),
        )
        return res.tx, res.ty, res.mz, res.adhesion_fraction
    if model == CreepModel.FASTRIP.code:
        r = fastrip_ref(
            a, b, normal, mu, g, coeffs.c11, coeffs.c22, coeffs.c23, vx, vy, spin,
            int(contact[ContactParam.NX]), int(contact[ContactParam.NY]),
        )  # fmt: skip
        return r.tx, r.ty, r.mz, r.adhesion_fraction
    if model == CreepModel.SATURATED.code:
        return saturated_creep_forces_nb.py_func(
            coeffs.f11, coeffs.f22, coeffs.f23, coeffs.f33, mu, normal, vx, vy, spin
        )
    if model == CreepModel.VERMEULEN_JOHNSON.code:
        return vermeulen_johnson_forces_ref(coeffs.f11, coeffs.f22, mu, normal, vx, vy)
    tx, ty, mz = linear_creep_forces(coeffs, vx, vy, spin)
    return tx, ty, mz, 1.0


def wheel_forces_ref(
    qpos: np.ndarray,
    qvel: np.ndarray,
    geometry: np.ndarray,
    contact: np.ndarray,
    warm: np.ndarray,
    law: np.ndarray | None = None,
) -> np.ndarray:
    """Plain-Python twin of ``wheel_forces_nb`` (and of ``wheel_forces_law_nb`` with the law
    data ``law``); returns the (2, N_WHEEL_OUTPUTS) record."""
    law_data = np.zeros(0) if law is None else np.asarray(law, dtype=float)
    centre, rot, linvel, angvel = body_state_ref(
        np.asarray(qpos), np.asarray(qvel), float(contact[ContactParam.FRAME_SPEED])
    )
    speed = float(contact[ContactParam.SPEED])
    out = np.zeros((2, N_WHEEL_OUTPUTS))
    for side in range(2):
        geo = wheel_contact_ref(
            centre,
            rot,
            linvel,
            angvel,
            side,
            geometry,
            speed,
            int(contact[ContactParam.GEOMETRY_MODEL]),
            warm[side],
        )
        p, q, n = (
            geo[GeometryOut.P : GeometryOut.P + 3],
            geo[GeometryOut.Q : GeometryOut.Q + 3],
            geo[GeometryOut.N : GeometryOut.N + 3],
        )
        n_el, stiffness = hertz_normal_force(
            -float(geo[GeometryOut.GAP]), float(contact[ContactParam.K])
        )
        normal = 0.0
        if n_el > 0.0:
            dv = relative_velocity_ref(
                centre,
                linvel,
                angvel,
                p,
                q,
                float(geometry[GeometryParam.KAPPA]),
                float(geometry[GeometryParam.R0]),
                speed,
            )
            approach_rate = -float(np.dot(dv, n))
            damping = float(contact[ContactParam.DAMPING]) * math.sqrt(stiffness)
            normal = max(0.0, n_el + damping * approach_rate)
        tx = ty = mz = adhesion = a = b = 0.0
        vx, vy, spin = (
            float(geo[GeometryOut.VX]),
            float(geo[GeometryOut.VY]),
            float(geo[GeometryOut.SPIN]),
        )
        if normal > 0.0:
            a = float(contact[ContactParam.A1]) * normal ** (1.0 / 3.0)
            b = float(contact[ContactParam.B1]) * normal ** (1.0 / 3.0)
            tx, ty, mz, adhesion = creep_law_ref(contact, law_data, a, b, normal, vx, vy, spin)
        row = out[side]
        row[WheelOut.N], row[WheelOut.TX], row[WheelOut.TY], row[WheelOut.MZ] = normal, tx, ty, mz
        row[WheelOut.VX], row[WheelOut.VY], row[WheelOut.SPIN] = vx, vy, spin
        row[WheelOut.PX : WheelOut.PX + 3] = p
        row[WheelOut.FX : WheelOut.FX + 3] = (
            normal * n
            + tx * geo[GeometryOut.TX : GeometryOut.TX + 3]
            + ty * geo[GeometryOut.TY : GeometryOut.TY + 3]
        )
        row[WheelOut.MX : WheelOut.MX + 3] = mz * n
        row[WheelOut.NX : WheelOut.NX + 3] = n
        row[WheelOut.GAP], row[WheelOut.A], row[WheelOut.B], row[WheelOut.ADHESION] = (
            geo[GeometryOut.GAP],
            a,
            b,
            adhesion,
        )
        row[WheelOut.ITER] = geo[GeometryOut.ITER]
    return out


_LAW_SLOTS = (
    ContactParam.MODEL,
    ContactParam.POLACH_KA,
    ContactParam.POLACH_KS,
    ContactParam.POLACH_A,
    ContactParam.POLACH_B,
    ContactParam.USER_LAW,
)


def with_law(setup: ContactSetup, source: ContactSetup) -> ContactSetup:
    """``setup`` with the creep law of ``source``: its law slots of the settings (MODEL, the
    Polach set, USER_LAW), its law data, user law and ``creep_model`` (a profile contact's
    setup takes the law of the dicone setup built for the same parameters)."""
    contact = setup.contact.copy()
    for slot in _LAW_SLOTS:
        contact[slot] = source.contact[slot]
    return ContactSetup(
        geometry=setup.geometry,
        contact=contact,
        warm_start=setup.warm_start,
        static_vertical=setup.static_vertical,
        creep_model=source.creep_model,
        geometry_model=setup.geometry_model,
        law_data=source.law_data,
        user_law=source.user_law,
    )
