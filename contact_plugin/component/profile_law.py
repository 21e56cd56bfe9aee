"""One wheel's contact law with real profiles: every contact point, each with its own force.

The profile pair of the contact component (``contact_plugin.component.pairs``,
``PairSlot.PROFILE``) replaces the dicone's single contact by the multi-point search of
``contact_plugin.geometry.profiles.search`` (tread and flange together, up to
``MAX_CONTACTS`` points). Per contact point k (a row of the search, ``GeometryOut`` layout):

1. creepages: ``contact_plugin.geometry.creepage.creepage_kernel`` on the row (the packed
   geometry of the pair holds r0 and kappa, ``profiles.kinematics.creep_params``), the same
   kernel as the dicone's exact path;
2. Hertz from the point's own relative curvatures A, B (``GeometryOut.A/B``) through the
   precomputed shape table (``contact_plugin.mechanics.hertz_table``): K_H, a1 = a / N^(1/3),
   b1 = b / N^(1/3); the approach is ``delta = -GAP`` (first-order normal gap);
3. the dicone's contact law ``forces.contact_law_nb`` with those three constants in place of
   the nominal ones: ``N = max(0, K_H delta^1.5 + c sqrt(dN/ddelta) d(delta)/dt)``, patch
   ``a, b = a1, b1 N^(1/3)``, creep law, force ``F_k = N n + Tx t_x + Ty t_y`` at P_k and spin
   moment ``M_k = Mz n`` (world, on the wheel). The caller applies each F_k at its own P_k.
   Kalker's coefficients are tabulated for a/b in [A_OVER_B_MIN, A_OVER_B_MAX] = [0.1, 10]; a
   more elongated Hertz ellipse (near-conformal points at the flange root) is replaced by the
   ellipse of the same area sqrt(a b) at the nearest tabulated ratio (``patch_constants``),
   for the creep law and in the records.

The flange force comes out of the geometry (a flange contact is one of the points); the
dicone's flange spring stays off for profile pairs.

Records. The per-contact record (``ContactOut``: the ``forces.WheelOut`` columns of that one
contact, then its contact angle, rolling radius and lateral position on the axle) lives in
``userdata``, one region per profile pair: ``CONTACT_REGION`` numbers, ``[count, then
MAX_CONTACTS rows of N_CONTACT_OUTPUTS]``, rows 0..count-1 valid (in increasing wheel-profile
coordinate, flange first), the others zero. The pair's wheel record (``WheelOut``) sums them:
N, TX, TY, MZ are the sums of the contacts' scalars (TY and MZ each in its own contact frame),
FX:FX+3 the total force vector and MX:MX+3 the sum of the spin moments (world; the moment of
the forces about a point is not folded in: the forces are applied at their own points); the
point PX, normal NX, creepages, GAP, semi-axes, ADHESION and ITER are those of the DOMINANT
contact, the one with the largest normal force (the smallest gap when none is loaded). A
wheel with no point within the search's gap limit (lifted) records zero forces and GAP = the
gap limit (a lower bound of its gap).
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

from contact_plugin.component.forces import (
    N_CONTACT,
    N_WHEEL_OUTPUTS,
    ContactParam,
    WheelOut,
    contact_law_nb,
)
from contact_plugin.geometry.creepage import creepage_kernel
from contact_plugin.geometry.exact import N_OUT as N_GEOMETRY_OUT
from contact_plugin.geometry.exact import GeometryOut
from contact_plugin.geometry.profiles.search import profile_contacts_nb
from contact_plugin.geometry.profiles.setup import MAX_CONTACTS, ProfileSlot
from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.hertz_table import hertz_table_nb
from contact_plugin.mechanics.kalker import A_OVER_B_MAX, A_OVER_B_MIN


class ContactOut(IntEnum):
    """Columns of one contact's record: ``WheelOut``'s, then three of the point's own."""

    N = WheelOut.N
    TX = WheelOut.TX
    TY = WheelOut.TY
    MZ = WheelOut.MZ
    VX = WheelOut.VX
    VY = WheelOut.VY
    SPIN = WheelOut.SPIN
    PX = WheelOut.PX  # PX:PX+3 contact point P on the wheel [m], pair's track frame
    FX = WheelOut.FX
    MX = WheelOut.MX
    NX = WheelOut.NX
    GAP = WheelOut.GAP
    A = WheelOut.A
    B = WheelOut.B
    ADHESION = WheelOut.ADHESION
    ITER = WheelOut.ITER  # Newton iterations of this point's search
    ANGLE = N_WHEEL_OUTPUTS  # contact angle asin(-sigma n_y) [rad], + toward the track centre
    RADIUS = N_WHEEL_OUTPUTS + 1  # wheel rolling radius at P [m]
    LATPOS = N_WHEEL_OUTPUTS + 2  # body-frame |y| of P [m]


N_CONTACT_OUTPUTS = N_WHEEL_OUTPUTS + 3
CONTACT_COUNT = 0  # slot of the region holding the number of contact points
CONTACT_REGION = 1 + MAX_CONTACTS * N_CONTACT_OUTPUTS


@njit(cache=True)
def patch_constants(a1, b1):
    """(a1, b1) with a1 / b1 clamped to [A_OVER_B_MIN, A_OVER_B_MAX] at the same a1 b1."""
    ratio = a1 / b1
    if A_OVER_B_MIN <= ratio <= A_OVER_B_MAX:
        return a1, b1
    # just inside the table, so that the rounding of a / b cannot step out of it
    target = min(max(ratio, A_OVER_B_MIN * (1.0 + 1e-9)), A_OVER_B_MAX * (1.0 - 1e-9))
    area = a1 * b1
    return math.sqrt(area * target), math.sqrt(area / target)


@njit(cache=True)
def _write_contact(geo, geometry, local, law, centre, linvel, angvel, htab, row):
    """Steps 1-3 of the module docstring for one contact row ``geo``: fills ``row``."""
    creepage_kernel(centre, linvel, angvel, geometry, local[ContactParam.SPEED], geo)
    k_h, a1, b1 = hertz_table_nb(
        htab, geo[GeometryOut.A], geo[GeometryOut.B], local[ContactParam.E], local[ContactParam.NU]
    )
    a1, b1 = patch_constants(a1, b1)
    local[ContactParam.K] = k_h
    local[ContactParam.A1] = a1
    local[ContactParam.B1] = b1
    contact_law_nb(geo, geometry, local, law, centre, linvel, angvel, row[:N_WHEEL_OUTPUTS])
    row[ContactOut.ITER] = geo[GeometryOut.ITER]
    row[ContactOut.ANGLE] = geo[GeometryOut.ANGLE]
    row[ContactOut.RADIUS] = geo[GeometryOut.RW]
    row[ContactOut.LATPOS] = geo[GeometryOut.LATPOS]


@njit(cache=True)
def _summarise(region, n, gap_limit, record):
    """The wheel record from the ``n`` contact rows of ``region`` (module docstring)."""
    for c in range(N_WHEEL_OUTPUTS):
        record[c] = 0.0
    if n == 0:
        record[WheelOut.GAP] = gap_limit
        return
    dom = 0
    for k in range(1, n):
        rk = region[1 + k * N_CONTACT_OUTPUTS : 1 + (k + 1) * N_CONTACT_OUTPUTS]
        rd = region[1 + dom * N_CONTACT_OUTPUTS : 1 + (dom + 1) * N_CONTACT_OUTPUTS]
        if rk[ContactOut.N] > rd[ContactOut.N] or (
            rk[ContactOut.N] == rd[ContactOut.N] and rk[ContactOut.GAP] < rd[ContactOut.GAP]
        ):
            dom = k
    d0 = 1 + dom * N_CONTACT_OUTPUTS
    for c in range(N_WHEEL_OUTPUTS):
        record[c] = region[d0 + c]
    for c in (WheelOut.N, WheelOut.TX, WheelOut.TY, WheelOut.MZ):
        total = 0.0
        for k in range(n):
            total += region[1 + k * N_CONTACT_OUTPUTS + c]
        record[c] = total
    for i in range(3):
        fsum = 0.0
        msum = 0.0
        for k in range(n):
            fsum += region[1 + k * N_CONTACT_OUTPUTS + ContactOut.FX + i]
            msum += region[1 + k * N_CONTACT_OUTPUTS + ContactOut.MX + i]
        record[WheelOut.FX + i] = fsum
        record[WheelOut.MX + i] = msum


@njit(cache=True)
def profile_wheel_nb(
    centre, rot, linvel, angvel, side, geometry, contact, tab, htab, rows, local, region, record
):
    """``profile_wheel_law_nb`` without law data (the table law gives NaN forces here)."""
    return profile_wheel_law_nb(
        centre, rot, linvel, angvel, side, geometry, contact, np.zeros(0), tab, htab, rows,
        local, region, record,
    )  # fmt: skip


@njit(cache=True, _nrt=True)  # its callees may allocate; pairs_passive_nb has no NRT
def profile_wheel_law_nb(
    centre, rot, linvel, angvel, side, geometry, contact, law, tab, htab, rows, local, region,
    record,
):  # fmt: skip
    """Every contact of one wheel (module docstring); returns their number n.

    ``centre`` (3,) [m], ``rot`` (3, 3) world <- body, ``linvel`` (3,) [m/s] and ``angvel``
    (3,) [rad/s] of the wheelset in the pair's track frame; ``side`` 0 right, 1 left;
    ``geometry`` the pair's packed geometry (r0, kappa); ``contact`` its ``ContactParam``
    settings and ``law`` its law data (``ContactSetup.law_data``); ``tab`` the packed profile
    table (``ProfileContactSetup.pack``); ``htab`` the Hertz table
    (``hertz_table.build_hertz_table``). Scratch: ``rows`` (MAX_CONTACTS, N_OUT),
    ``local`` (N_CONTACT,). Output: ``region`` (CONTACT_REGION,) the contact records and
    ``record`` (N_WHEEL_OUTPUTS,) the wheel record.
    """
    n = profile_contacts_nb(centre, rot, side, tab, rows)
    for c in range(N_CONTACT):
        local[c] = contact[c]
    region[CONTACT_COUNT] = n
    for k in range(MAX_CONTACTS):
        row = region[1 + k * N_CONTACT_OUTPUTS : 1 + (k + 1) * N_CONTACT_OUTPUTS]
        if k < n:
            _write_contact(rows[k], geometry, local, law, centre, linvel, angvel, htab, row)
        else:
            for c in range(N_CONTACT_OUTPUTS):
                row[c] = 0.0
    _summarise(region, n, tab[ProfileSlot.GAP_LIMIT], record)
    return n


def profile_wheel_ref(
    centre: np.ndarray,
    rot: np.ndarray,
    linvel: np.ndarray,
    angvel: np.ndarray,
    side: int,
    geometry: np.ndarray,
    contact: np.ndarray,
    tab: np.ndarray,
    law: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Readable twin of ``profile_wheel_nb``: (contact records (n, N_CONTACT_OUTPUTS), wheel
    record (N_WHEEL_OUTPUTS,)), with vector algebra, ``hertz_shape`` (through
    ``hertz_table_ref``) and the plain-Python creepages and relative velocity. The contact
    rows come from the compiled search (its own twin is ``profile_contacts_ref``)."""
    from contact_plugin.component.forces import creep_law_ref
    from contact_plugin.geometry.creepage import creepage_ref, relative_velocity_ref
    from contact_plugin.geometry.exact import GeometryParam
    from contact_plugin.geometry.profiles.search import profile_contacts
    from contact_plugin.mechanics.hertz_table import hertz_table_ref

    law_data = np.zeros(0) if law is None else np.asarray(law, dtype=float)

    c = np.asarray(centre, dtype=float)
    v, w = np.asarray(linvel, dtype=float), np.asarray(angvel, dtype=float)
    kappa, r0 = float(geometry[GeometryParam.KAPPA]), float(geometry[GeometryParam.R0])
    speed = float(contact[ContactParam.SPEED])
    e, nu = float(contact[ContactParam.E]), float(contact[ContactParam.NU])
    out = []
    for geo in profile_contacts(c, rot, side, tab):
        p, q = geo[GeometryOut.P : GeometryOut.P + 3], geo[GeometryOut.Q : GeometryOut.Q + 3]
        n_vec = geo[GeometryOut.N : GeometryOut.N + 3]
        t_x, t_y = (
            geo[GeometryOut.TX : GeometryOut.TX + 3],
            geo[GeometryOut.TY : GeometryOut.TY + 3],
        )
        vx, vy, spin = creepage_ref(c, v, w, p, q, n_vec, t_x, kappa, r0, speed)
        k_h, a1, b1 = hertz_table_ref(float(geo[GeometryOut.A]), float(geo[GeometryOut.B]), e, nu)
        ratio = a1 / b1  # same area at the nearest tabulated ratio (patch_constants)
        if not (A_OVER_B_MIN <= ratio <= A_OVER_B_MAX):
            ratio = min(max(ratio, A_OVER_B_MIN * (1.0 + 1e-9)), A_OVER_B_MAX * (1.0 - 1e-9))
            a1, b1 = math.sqrt(a1 * b1 * ratio), math.sqrt(a1 * b1 / ratio)
        delta = -float(geo[GeometryOut.GAP])
        normal = 0.0
        if delta > 0.0:
            rate = -float(relative_velocity_ref(c, v, w, p, q, kappa, r0, speed) @ n_vec)
            damping = float(contact[ContactParam.DAMPING]) * math.sqrt(1.5 * k_h * math.sqrt(delta))
            normal = max(0.0, k_h * delta**1.5 + damping * rate)
        a = b = tx = ty = mz = adhesion = 0.0
        if normal > 0.0:
            a, b = a1 * normal ** (1.0 / 3.0), b1 * normal ** (1.0 / 3.0)
            tx, ty, mz, adhesion = creep_law_ref(contact, law_data, a, b, normal, vx, vy, spin)
        row = np.zeros(N_CONTACT_OUTPUTS)
        row[ContactOut.N], row[ContactOut.TX], row[ContactOut.TY] = normal, tx, ty
        row[ContactOut.MZ], row[ContactOut.VX], row[ContactOut.VY] = mz, vx, vy
        row[ContactOut.SPIN] = spin
        row[ContactOut.PX : ContactOut.PX + 3] = p
        row[ContactOut.FX : ContactOut.FX + 3] = normal * n_vec + tx * t_x + ty * t_y
        row[ContactOut.MX : ContactOut.MX + 3] = mz * n_vec
        row[ContactOut.NX : ContactOut.NX + 3] = n_vec
        row[ContactOut.GAP], row[ContactOut.A], row[ContactOut.B] = -delta, a, b
        row[ContactOut.ADHESION], row[ContactOut.ITER] = adhesion, geo[GeometryOut.ITER]
        row[ContactOut.ANGLE] = geo[GeometryOut.ANGLE]
        row[ContactOut.RADIUS] = geo[GeometryOut.RW]
        row[ContactOut.LATPOS] = geo[GeometryOut.LATPOS]
        out.append(row)
    rows = np.array(out).reshape(-1, N_CONTACT_OUTPUTS)
    record = np.zeros(N_WHEEL_OUTPUTS)
    if not len(rows):
        record[WheelOut.GAP] = tab[ProfileSlot.GAP_LIMIT]
        return rows, record
    order = sorted(
        range(len(rows)), key=lambda k: (-rows[k, ContactOut.N], rows[k, ContactOut.GAP])
    )
    record[:] = rows[order[0], :N_WHEEL_OUTPUTS]
    for col in (WheelOut.N, WheelOut.TX, WheelOut.TY, WheelOut.MZ):
        record[col] = rows[:, col].sum()
    record[WheelOut.FX : WheelOut.FX + 3] = rows[:, ContactOut.FX : ContactOut.FX + 3].sum(axis=0)
    record[WheelOut.MX : WheelOut.MX + 3] = rows[:, ContactOut.MX : ContactOut.MX + 3].sum(axis=0)
    return rows, record


__all__ = [
    "CONTACT_COUNT",
    "CONTACT_REGION",
    "N_CONTACT_OUTPUTS",
    "N_GEOMETRY_OUT",
    "ContactOut",
    "profile_wheel_law_nb",
    "profile_wheel_nb",
    "profile_wheel_ref",
]
