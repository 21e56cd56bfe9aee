"""Exact contact search between a conical wheel and a crowned support (rail or roller), for
the full wheelset pose, without small-angle assumptions.

Frames and bodies (project frame: x forward, y left, z up, origin at the nominal wheelset
centre; see ``contact_plugin.geometry.support``):

- Wheel of side ``sigma`` (-1 right / side 0, +1 left / side 1). In the wheelset body frame
  (body y = axle) a point of the cone is ``P_b(s, theta) = (rho sin theta, sigma (a0 + s),
  -rho cos theta)`` with ``rho = r0 - s tan(gamma0)``: s [m] is the axial distance of the point
  outward (away from the track centre) from the nominal contact circle, theta [rad] the angle
  around the axle from the body's -z, positive toward body +x. The generatrix is straight at
  gamma0 to the axle and the radius grows toward the flange (track centre). The surface does
  not depend on the spin angle, so the pose is the axle centre ``c`` (world, 3) and the rotation
  ``R`` (world <- body, 3x3); world point ``P = c + R P_b``.
- Support of side sigma: a body of revolution about the line parallel to y through
  ``(0, ., -r0 - r_r)`` whose meridian is the crown circle of radius R_R with centre
  ``(y_c, rho_c) = (sigma (a0 + R_R sin gamma0), r_r - R_R cos gamma0)`` (a torus; the rail is the
  limit r_r -> inf, a cylinder along x). The nominal contact point ``(0, sigma a0, -r0)`` lies on
  both surfaces with the common normal tilted by gamma0 toward the track centre, zero gap.
- Signed distance of a world point X to the support: ``d = sqrt(D^2 + E^2) - R_R`` with
  ``E = y - y_c`` and ``D = (rho_X - r_r) + R_R cos gamma0``, where ``rho_X - r_r`` is written as
  ``(kappa x^2 + 2 h + kappa h^2) / (1 + g)``, ``g = sqrt((kappa x)^2 + (1 + kappa h)^2)``,
  ``h = z + r0``: no ``r_r - something`` cancellation, exact at kappa = 0 (track).

Method: minimise ``f(s, theta) = d(P(s, theta))`` by Newton's method with the analytic gradient
``(n . P_s, n . P_theta)`` (n = grad d, the support normal) and the analytic Hessian
``P_a^T H_d P_b + n . P_ab``, where the distance Hessian is ``H_d = b b^T / L + (D / L)(kappa / g)
e_t e_t^T`` (b: meridian tangent, e_t: parallel tangent). At the minimiser ``n`` is normal to
both surfaces (common normal), ``f`` is the signed gap (negative in penetration: the depth of
the deepest wheel point) and the support point is ``Q = P - f n``.

Curvatures for Hertz (convex > 0), at the actual contact:
- cone: 0 along the generatrix, ``cos(gamma0) / rho`` along its parallel circle (Meusnier: the
  circle's principal normal, toward the axle, makes the angle gamma0 with the surface normal);
- support: ``1 / R_R`` along the meridian (crown), ``(D / L) / rho_Q`` along its parallel
  (Meusnier again; ``D / L = n . e_r`` is the cosine of the angle between the normal and the
  roller's radial direction; 0 on track).
Both curvature tensors are projected on the contact frame (t_x, t_y) and summed; A and B are
half the eigenvalues (A: the one whose direction is nearer t_x), as in
contact_plugin.mechanics.hertz.
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

from contact_plugin.kernel_cache import njit


class GeometryParam(IntEnum):
    """Slots of the packed geometry parameter array ``gp`` (float64, length ``N_GEOM``)."""

    R0 = 0  # r0 [m], nominal wheel rolling radius
    A0 = 1  # a0 [m], half distance of the nominal contacts
    TAN = 2  # tan(gamma0) [-]
    GAMMA = 3  # gamma0 [rad]
    CROWN = 4  # R_R [m], support crown radius
    KAPPA = 5  # kappa = 1 / r_r [1/m] (0 on track)
    SIN = 6  # sin(gamma0)
    COS = 7  # cos(gamma0)
    A0C = 8  # A0 [1/m], paper eq 9
    LAMBDA = 9  # lambda [-], paper eq 13
    B0 = 10  # b0 = a0 - r0 gamma0 [m], paper eq 26
    C0 = 11  # C0 [1/m], paper eq 9 (used by the paper model's gap)
    D0 = 12  # D0 [m], paper eq 9 (used by the paper model's gap)


N_GEOM = 13


class GeometryOut(IntEnum):
    """Slots of the per-wheel geometry output ``out`` (float64, length ``N_OUT``); a vector occupies
    three slots from its member's index (world frame)."""

    P = 0  # 0:3 wheel contact point P, world [m]
    N = 3  # 3:6 contact normal n, world, unit, from the support into the wheel
    TX = 6  # 6:9 longitudinal tangent t_x (world x projected on the tangent plane), unit
    TY = 9  # 9:12 lateral tangent t_y = n x t_x, unit (about +y)
    Q = 12  # 12:15 support contact point Q = P - gap n, world [m]
    GAP = 15  # signed gap [m], negative in penetration
    RW = 16  # wheel rolling radius: distance of P from the axle [m]
    SUPPORT_DR = 17  # support rolling radius minus r_r: rho_Q - r_r [m] (finite on track)
    SUPPORT_CURV = 18  # 1 / rho_Q [1/m], longitudinal curvature of the support at Q (0 on track)
    ANGLE = 19  # contact angle asin(-sigma n_y) [rad], + tilted toward the track centre
    A = 20  # Hertz relative curvature A [1/m] (rolling direction), half-sum convention
    B = 21  # Hertz relative curvature B [1/m] (lateral)
    XI_STAR = 22  # xi* [m]: body-frame x of P (shift from the axle's vertical plane)
    XI = 23  # xi [m]: support/track-frame x of Q
    LATPOS = 24  # a_j [m]: body-frame |y| of P (lateral position of the contact on the axle)
    VX = 25  # longitudinal creepage [-] (wheel minus support velocity along t_x, over V)
    VY = 26  # lateral creepage [-] (along t_y, over V)
    SPIN = 27  # spin creepage [1/m] ((omega_wheel - omega_support) . n / V)
    ITER = 28  # Newton iterations used (negative: not converged); 0 for the paper model


N_OUT = 29

_MAX_ITER = 40
_TOL = 1e-13


@njit(cache=True, inline="always")
def _support_field(x, y, z, sg, gp):
    """Signed distance d, normal n, meridian tangent b, parallel tangent e_t and the two
    Hessian coefficients of the support of side sg at world point (x, y, z).

    On track (kappa = 0) ``1 + kappa h`` and ``g`` are exactly 1 in float64, so the rail's
    branch passes them as constants: the same numbers, bit for bit, without the square root
    and the divisions by g."""
    kappa = gp[GeometryParam.KAPPA]
    h = z + gp[GeometryParam.R0]
    if kappa == 0.0:
        return _support_field_g(x, y, h, sg, gp, kappa, 1.0, 1.0)
    one_kh = 1.0 + kappa * h
    g = math.sqrt((kappa * x) ** 2 + one_kh * one_kh)
    return _support_field_g(x, y, h, sg, gp, kappa, one_kh, g)


@njit(cache=True, inline="always")
def _support_field_g(x, y, h, sg, gp, kappa, one_kh, g):
    """``_support_field`` given h = z + r0, ``one_kh`` = 1 + kappa h and ``g`` (module
    docstring)."""
    crown = gp[GeometryParam.CROWN]
    q = (kappa * x * x + 2.0 * h + kappa * h * h) / (1.0 + g)  # rho_X - r_r
    dd = q + crown * gp[GeometryParam.COS]
    ee = y - sg * (gp[GeometryParam.A0] + crown * gp[GeometryParam.SIN])
    ll = math.sqrt(dd * dd + ee * ee)
    erx = kappa * x / g
    erz = one_kh / g
    nx = dd * erx / ll
    ny = ee / ll
    nz = dd * erz / ll
    bx = -ee * erx / ll
    by = dd / ll
    bz = -ee * erz / ll
    etx = erz
    etz = -erx
    hb = 1.0 / ll
    ht = (dd / ll) * kappa / g
    return ll - crown, nx, ny, nz, bx, by, bz, etx, etz, hb, ht, q, kappa / g


@njit(cache=True)
def spin_free_frame(rot):
    """The spin-free wheelset frame (9 floats, row-major world <- frame) from ``rot[:, 1]``.

    Its y axis is the axle ``a``; its x axis the horizontal ``(a_y, -a_x, 0) / |.|`` (normal to
    the axle's vertical plane); z = x cross y. Equals Rz(psi) Rx(phi) for any spin about the axle.
    """
    ax = rot[0, 1]
    ay = rot[1, 1]
    az = rot[2, 1]
    hn = math.sqrt(ax * ax + ay * ay)
    xx = ay / hn
    xy = -ax / hn
    zx = xy * az
    zy = -xx * az
    zz = xx * ay - xy * ax
    return (xx, ax, zx, xy, ay, zy, 0.0, az, zz)


@njit(cache=True)
def _rotate(f, x, y, z):
    return (
        f[0] * x + f[1] * y + f[2] * z,
        f[3] * x + f[4] * y + f[5] * z,
        f[6] * x + f[7] * y + f[8] * z,
    )


@njit(cache=True)
def _wheel_point(centre, rot, sg, gp, s, th):
    """World point P(s, theta) of the cone of side sg (module docstring), with its radius rho
    = r0 - s tan(gamma0) and sin, cos of theta."""
    st = math.sin(th)
    ct = math.cos(th)
    px, py, pz, rho = _wheel_point_sc(centre, rot, sg, gp, s, st, ct)
    return px, py, pz, rho, st, ct


@njit(cache=True)
def _wheel_point_sc(centre, rot, sg, gp, s, st, ct):
    """``_wheel_point`` from sin and cos of theta: world P(s, theta) and rho."""
    rho = gp[GeometryParam.R0] - gp[GeometryParam.TAN] * s
    px, py, pz = _rotate(rot, rho * st, sg * (gp[GeometryParam.A0] + s), -rho * ct)
    return px + centre[0], py + centre[1], pz + centre[2], rho


@njit(cache=True, inline="always")
def exact_search(centre, rot_in, side, gp, warm, out):
    """Exact contact of wheel ``side`` (0 right, 1 left); fills ``out[0:25]`` and GeometryOut.ITER.

    ``centre`` (3,) world axle centre [m]; ``rot_in`` (3, 3) world <- body rotation (body y =
    axle; any spin about the axle is ignored: the spin-free frame is rebuilt from ``rot_in[:, 1]``);
    ``gp`` packed geometry (``pack_geometry``); ``warm`` (2,) = (s [m], theta [rad]) start,
    overwritten with the solution. Allocation-free. Returns the iteration count (negative if
    Newton did not converge within 40 iterations).
    """
    return _exact_search(centre, rot_in, side, gp, warm, out, True)


@njit(cache=True, inline="always")
def exact_contact_frame(centre, rot_in, side, gp, warm, out):
    """``exact_search`` for the contact force alone: the same contact point, normal, tangents,
    support point and gap (``out[0:16]``) and GeometryOut.ITER, bit for bit; the rolling radii,
    contact angle, Hertz curvatures, shifts and lateral position (``out[16:25]``) are left as
    they were (the native kernel's force needs none of them)."""
    return _exact_search(centre, rot_in, side, gp, warm, out, False)


@njit(cache=True, inline="always")
def _exact_search(centre, rot_in, side, gp, warm, out, full):
    """``exact_search`` (``full``) or ``exact_contact_frame`` (their docstrings)."""
    sg = -1.0 if side == 0 else 1.0
    rot = spin_free_frame(rot_in)
    r0 = gp[GeometryParam.R0]
    t = gp[GeometryParam.TAN]
    s = warm[0]
    th = warm[1]
    iters = -_MAX_ITER
    st = ct = 0.0
    for it in range(_MAX_ITER):
        px, py, pz, rho, st, ct = _wheel_point(centre, rot, sg, gp, s, th)
        _d, nx, ny, nz, bx, by, bz, etx, etz, hb, ht, _q, _ir = _support_field(px, py, pz, sg, gp)
        sx, sy, sz = _rotate(rot, -t * st, sg, t * ct)  # P_s
        tx, ty, tz = _rotate(rot, rho * ct, 0.0, rho * st)  # P_theta
        stx, sty, stz = _rotate(rot, -t * ct, 0.0, -t * st)  # P_s,theta
        ttx, tty, ttz = _rotate(rot, -rho * st, 0.0, rho * ct)  # P_theta,theta
        fs = nx * sx + ny * sy + nz * sz
        ft = nx * tx + ny * ty + nz * tz
        bs = bx * sx + by * sy + bz * sz
        bt = bx * tx + by * ty + bz * tz
        es = etx * sx + etz * sz
        et = etx * tx + etz * tz
        fss = hb * bs * bs + ht * es * es
        fst = hb * bs * bt + ht * es * et + nx * stx + ny * sty + nz * stz
        ftt = hb * bt * bt + ht * et * et + nx * ttx + ny * tty + nz * ttz
        det = fss * ftt - fst * fst
        ds = -(ftt * fs - fst * ft) / det
        dt = -(fss * ft - fst * fs) / det
        if ds > 0.05:
            ds = 0.05
        elif ds < -0.05:
            ds = -0.05
        if dt > 0.2:
            dt = 0.2
        elif dt < -0.2:
            dt = -0.2
        s += ds
        th += dt
        if abs(ds) < _TOL and abs(dt) * r0 < _TOL:
            iters = it + 1
            # sin, cos of the new theta from this iteration's: |dt| < 1e-13 / r0, so
            # cos(dt) = 1 and sin(dt) = dt in float64, and the rotation by dt is exact to
            # round-off (one sin/cos evaluation saved per call)
            st, ct = st + ct * dt, ct - st * dt
            break
    warm[0] = s
    warm[1] = th
    if iters < 0:
        st = math.sin(th)
        ct = math.cos(th)
    _fill_geometry(centre, rot, sg, gp, s, st, ct, out, full)
    out[GeometryOut.ITER] = iters
    return iters


@njit(cache=True)
def write_contact_frame(px, py, pz, nx, ny, nz, gap, out):
    """Write the wheel point P, the unit normal n, the contact frame and the support point
    ``Q = P - gap n`` and the gap into ``out``; return (t_x, t_y) as six floats.

    ``t_x`` is the world x axis projected on the tangent plane, ``t_y = n x t_x``.
    """
    txx = 1.0 - nx * nx
    txy = -nx * ny
    txz = -nx * nz
    nt = math.sqrt(txx * txx + txy * txy + txz * txz)
    txx /= nt
    txy /= nt
    txz /= nt
    tyx = ny * txz - nz * txy
    tyy = nz * txx - nx * txz
    tyz = nx * txy - ny * txx
    out[GeometryOut.P] = px
    out[GeometryOut.P + 1] = py
    out[GeometryOut.P + 2] = pz
    out[GeometryOut.N] = nx
    out[GeometryOut.N + 1] = ny
    out[GeometryOut.N + 2] = nz
    out[GeometryOut.TX] = txx
    out[GeometryOut.TX + 1] = txy
    out[GeometryOut.TX + 2] = txz
    out[GeometryOut.TY] = tyx
    out[GeometryOut.TY + 1] = tyy
    out[GeometryOut.TY + 2] = tyz
    out[GeometryOut.Q] = px - gap * nx
    out[GeometryOut.Q + 1] = py - gap * ny
    out[GeometryOut.Q + 2] = pz - gap * nz
    out[GeometryOut.GAP] = gap
    return txx, txy, txz, tyx, tyy, tyz


@njit(cache=True, inline="always")
def _fill_geometry(centre, rot, sg, gp, s, st, ct, out, full):
    """The outputs of the contact at (s, theta) given by s [m] and sin, cos of theta: P, n,
    the tangents, Q and the gap, and with ``full`` the rest of ``out[0:25]``."""
    a0 = gp[GeometryParam.A0]
    px, py, pz, rho = _wheel_point_sc(centre, rot, sg, gp, s, st, ct)
    d, nx, ny, nz, bx, by, bz, etx, etz, _hb, _ht, _q, _ir = _support_field(px, py, pz, sg, gp)
    txx, txy, txz, tyx, tyy, tyz = write_contact_frame(px, py, pz, nx, ny, nz, d, out)
    if not full:
        return
    qx = px - d * nx
    qy = py - d * ny
    qz = pz - d * nz
    _d2, _a, _b, _c, _e, _f, _g, _h, _i, _j, _k, dr_q, inv_rho_q = _support_field(
        qx, qy, qz, sg, gp
    )
    # curvature tensors on (t_x, t_y)
    ux, uy, uz = _rotate(rot, ct, 0.0, st)  # wheel parallel direction (unit)
    kw = gp[GeometryParam.COS] / rho
    kb = 1.0 / gp[GeometryParam.CROWN]
    # D / L = n . e_r, with e_r = (-e_t.z, 0, e_t.x)
    n_er = nx * (-etz) + nz * etx
    kp = n_er * inv_rho_q
    u1 = ux * txx + uy * txy + uz * txz
    u2 = ux * tyx + uy * tyy + uz * tyz
    b1 = bx * txx + by * txy + bz * txz
    b2 = bx * tyx + by * tyy + bz * tyz
    e1 = etx * txx + etz * txz
    e2 = etx * tyx + etz * tyz
    kxx = kw * u1 * u1 + kb * b1 * b1 + kp * e1 * e1
    kyy = kw * u2 * u2 + kb * b2 * b2 + kp * e2 * e2
    kxy = kw * u1 * u2 + kb * b1 * b2 + kp * e1 * e2
    mean = 0.5 * (kxx + kyy)
    rad = math.sqrt(0.25 * (kxx - kyy) ** 2 + kxy * kxy)
    if kxx <= kyy:
        a_cap = 0.5 * (mean - rad)
        b_cap = 0.5 * (mean + rad)
    else:
        a_cap = 0.5 * (mean + rad)
        b_cap = 0.5 * (mean - rad)
    out[GeometryOut.RW] = rho
    out[GeometryOut.SUPPORT_DR] = dr_q
    out[GeometryOut.SUPPORT_CURV] = inv_rho_q
    out[GeometryOut.ANGLE] = math.asin(-sg * ny)
    out[GeometryOut.A] = a_cap
    out[GeometryOut.B] = b_cap
    out[GeometryOut.XI_STAR] = rho * st
    out[GeometryOut.XI] = qx
    out[GeometryOut.LATPOS] = a0 + s


# ---------------------------------------------------------------------------------------------
# numpy/scipy reference twin (written independently: vector algebra, scipy root finder with a
# finite-difference Jacobian, the textbook torus / cylinder distance)
# ---------------------------------------------------------------------------------------------


def _support_distance_ref(x: np.ndarray, sg: float, gp: np.ndarray) -> tuple[float, np.ndarray]:
    """Signed distance [m] and unit normal of the support at world point x (reference)."""
    r0, a0, crown, kappa = (
        gp[GeometryParam.R0],
        gp[GeometryParam.A0],
        gp[GeometryParam.CROWN],
        gp[GeometryParam.KAPPA],
    )
    gamma0 = gp[GeometryParam.GAMMA]
    y_c = sg * (a0 + crown * math.sin(gamma0))
    if kappa == 0.0:
        # cylinder along x: crown circle centre at (y_c, z_c)
        z_c = -r0 - crown * math.cos(gamma0)
        m = np.array([0.0, x[1] - y_c, x[2] - z_c])
    else:
        r_r = 1.0 / kappa
        axis_z = -r0 - r_r
        radial = np.array([x[0], 0.0, x[2] - axis_z])
        rho_x = float(np.linalg.norm(radial))
        rho_c = r_r - crown * math.cos(gamma0)
        m = (rho_x - rho_c) * radial / rho_x + np.array([0.0, x[1] - y_c, 0.0])
    length = float(np.linalg.norm(m))
    return length - crown, m / length


def _wheel_point_ref(
    centre: np.ndarray, rot: np.ndarray, sg: float, gp: np.ndarray, s: float, th: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World point of the cone and its derivatives (d/ds, d/dtheta)."""
    r0, a0, t = gp[GeometryParam.R0], gp[GeometryParam.A0], gp[GeometryParam.TAN]
    rho = r0 - t * s
    body = np.array([rho * math.sin(th), sg * (a0 + s), -rho * math.cos(th)])
    d_s = np.array([-t * math.sin(th), sg, t * math.cos(th)])
    d_t = np.array([rho * math.cos(th), 0.0, rho * math.sin(th)])
    return centre + rot @ body, rot @ d_s, rot @ d_t


def exact_search_ref(
    centre: np.ndarray, rot: np.ndarray, side: int, gp: np.ndarray, warm: np.ndarray
) -> np.ndarray:
    """Reference twin of ``exact_search``: same outputs (``out[0:25]``), by scipy's ``root``
    on the stationarity condition ``(n . P_s, n . P_theta) = 0`` with a finite-difference
    Jacobian. Updates ``warm`` in place. Returns a new array of length N_OUT."""
    sg = -1.0 if side == 0 else 1.0
    centre = np.asarray(centre, dtype=float)
    axle = np.asarray(rot, dtype=float)[:, 1]
    e_x = np.array([axle[1], -axle[0], 0.0]) / math.hypot(axle[0], axle[1])
    rot = np.column_stack([e_x, axle, np.cross(e_x, axle)])

    def stationarity(z: np.ndarray) -> np.ndarray:
        p, d_s, d_t = _wheel_point_ref(centre, rot, sg, gp, float(z[0]), float(z[1]))
        _d, n = _support_distance_ref(p, sg, gp)
        return np.array([n @ d_s, (n @ d_t) / gp[GeometryParam.R0]])

    from scipy.optimize import root  # deferred: a slow import

    sol = root(stationarity, np.array(warm, dtype=float), method="hybr", options={"xtol": 1e-14})
    s, th = float(sol.x[0]), float(sol.x[1])
    warm[0], warm[1] = s, th
    p, _d_s, d_t = _wheel_point_ref(centre, rot, sg, gp, s, th)
    gap, n = _support_distance_ref(p, sg, gp)
    q = p - gap * n
    t_x = np.array([1.0, 0.0, 0.0]) - n[0] * n
    t_x /= np.linalg.norm(t_x)
    t_y = np.cross(n, t_x)
    rho = gp[GeometryParam.R0] - gp[GeometryParam.TAN] * s
    out = np.zeros(N_OUT)
    kappa = gp[GeometryParam.KAPPA]
    if kappa == 0.0:
        dr_q, inv_rho_q, e_t = q[2] + gp[GeometryParam.R0], 0.0, np.array([1.0, 0.0, 0.0])
        e_r = np.array([0.0, 0.0, 1.0])
    else:
        radial = np.array([q[0], 0.0, q[2] + gp[GeometryParam.R0] + 1.0 / kappa])
        rho_q = float(np.linalg.norm(radial))
        dr_q, inv_rho_q = rho_q - 1.0 / kappa, 1.0 / rho_q
        e_r = radial / rho_q
        e_t = np.cross(np.array([0.0, 1.0, 0.0]), e_r)
    b = np.cross(e_t, n)  # meridian tangent (sign irrelevant in b b^T)
    u_w = d_t / np.linalg.norm(d_t)
    basis = np.vstack([t_x, t_y])
    k_tensor = (
        gp[GeometryParam.COS] / rho * np.outer(basis @ u_w, basis @ u_w)
        + np.outer(basis @ b, basis @ b) / gp[GeometryParam.CROWN]
        + float(n @ e_r) * inv_rho_q * np.outer(basis @ e_t, basis @ e_t)
    )
    write_record_ref(out, p, n, t_x, t_y, q, gap, rho, dr_q, inv_rho_q, k_tensor, sg, rot, centre)
    out[GeometryOut.ITER] = float(sol.nfev) if sol.success else -float(sol.nfev)
    return out


def write_record_ref(
    out: np.ndarray,
    p: np.ndarray,
    n: np.ndarray,
    t_x: np.ndarray,
    t_y: np.ndarray,
    q: np.ndarray,
    gap: float,
    rho: float,
    dr_q: float,
    inv_rho_q: float,
    k_tensor: np.ndarray,
    sg: float,
    rot: np.ndarray,
    centre: np.ndarray,
) -> None:
    """Fill one contact's ``GeometryOut`` record (all but ITER and the creepages) in the
    reference twins: points P and Q, normal and tangents (world), gap, rolling radius [m],
    support radius change and curvature, contact angle, and the Hertz relative curvatures A, B
    [1/m] (half the eigenvalues of the 2x2 curvature tensor ``k_tensor`` in (t_x, t_y); A the
    one whose direction is nearer t_x); ``sg`` -1 right wheel, +1 left."""
    vals, vecs = np.linalg.eigh(k_tensor)
    i_x = int(np.argmax(np.abs(vecs[0, :])))
    out[GeometryOut.P : GeometryOut.P + 3] = p
    out[GeometryOut.N : GeometryOut.N + 3] = n
    out[GeometryOut.TX : GeometryOut.TX + 3] = t_x
    out[GeometryOut.TY : GeometryOut.TY + 3] = t_y
    out[GeometryOut.Q : GeometryOut.Q + 3] = q
    out[GeometryOut.GAP] = gap
    out[GeometryOut.RW] = rho
    out[GeometryOut.SUPPORT_DR] = dr_q
    out[GeometryOut.SUPPORT_CURV] = inv_rho_q
    out[GeometryOut.ANGLE] = math.asin(-sg * n[1])
    out[GeometryOut.A] = 0.5 * vals[i_x]
    out[GeometryOut.B] = 0.5 * vals[1 - i_x]
    body_p = rot.T @ (p - centre)
    out[GeometryOut.XI_STAR] = body_p[0]
    out[GeometryOut.XI] = q[0]
    out[GeometryOut.LATPOS] = abs(body_p[1])
