"""Contact search between a wheel and its support (rail or roller) with arbitrary profiles:
every contact point of one wheel at a wheelset pose.

Geometry and frames: ``contact_plugin.geometry.profiles.setup``. Wheel point of side sigma in
the spin-free wheelset frame (as ``contact_plugin.geometry.exact``):
``P_b(u, theta) = (rho sin theta, sigma (a_w + u), -rho cos theta)``, ``rho = r0 + z_w(u)``;
world ``P = c + R P_b``. Support function (zero on the support surface, increasing away from
it, "radial gap"): ``G(X) = (rho_X - r_r) + z_r(v)``, ``v = sigma X_y - y_r``, with
``rho_X - r_r = (kappa x^2 + 2 h + kappa h^2) / (1 + g)``, ``h = z + r0``,
``g = sqrt((kappa x)^2 + (1 + kappa h)^2)`` (finite at kappa = 0, where G = z + r0 + z_r(v):
the vertical gap to the rail).

Method: contact points are the local minima of ``f(u, theta) = G(P(u, theta))`` over the wheel
surface. At a minimum, grad G is normal to the wheel, so the wheel touches the level set of G
through P; at zero gap that is the support surface itself (common normal, exact). (1) Scan: f at
the lowest point of each wheel circle ``theta0 = atan2(-kappa c_x, 1 + kappa (r0 + c_z))`` on a
uniform grid of u (``scan_step``, 1 mm); every sampled local minimum is a candidate (so tread
and flange contact are found together and jumps appear). (2) Newton on (u, theta) with the
analytic gradient and Hessian of f from each candidate (step limits 4 knot spacings of the
wheel spline, 2 mm, and 0.05 rad, tolerance
1e-12 m, a descent safeguard on clipped, non-convex and late steps: ``_newton``); a sampled
minimum next to a strip off the rail counts too (under yaw a flange contact leads the axle,
beyond the rail's edge at theta0). (3) Points whose normal gap ``f / |grad G|``
is below ``gap_limit`` are reported, in increasing u (from the flange toward the field side),
duplicates dropped.

Limit: a local minimum whose basin is narrower than about two scan steps (2 mm of wheel
profile) can be missed by the scan; the scipy twin scans at 0.1 mm and the tests hold both
equal at the 0.1 mm default gap limit (a far, shallow dip at 0.15 mm gap is the kind missed).

Per point (the row layout ``GeometryOut`` of the dicone search, so the creepage kernel and the
force kernels read it unchanged): P, the normal n = grad G / |grad G| (support into wheel), the
contact frame, the normal gap (first order: the distance of the two tangent planes), Q = P -
gap n, the wheel rolling radius rho, the support's rho_Q - r_r and 1 / rho_Q, the contact angle
``asin(-sigma n_y)`` (+ toward the track centre), the body-frame shift and |y| of P, the
support-frame x of Q, and the relative curvatures A, B (convex > 0; wheel: ``1 / (rho sqrt(1 +
z_w'^2))`` along its parallel (Meusnier) and ``-z_w'' / (1 + z_w'^2)^(3/2)`` along its meridian;
support: ``z_r'' / (1 + z_r'^2)^(3/2)`` along its meridian and ``(n . e_r) / rho_Q`` along its
parallel; the four projected on (t_x, t_y) and summed; A and B are half the eigenvalues, A the
one nearer t_x, as ``contact_plugin.mechanics.hertz``). Curvatures are taken at P.

Compiled entry point for a per-step kernel::

    n = profile_contacts_nb(centre, rot, side, tab, out)

``centre`` (3,) wheelset centre [m], ``rot`` (3, 3) world <- body (body y = axle; spin ignored),
``side`` 0 right / 1 left, ``tab`` = ``ProfileContactSetup.pack()``, ``out`` (MAX_CONTACTS,
N_OUT) float64, rows 0..n-1 filled; allocation-free. ``profile_contacts_ref`` is its reference
twin (the online mode: scipy splines and scipy's root finder, written independently).
"""

from __future__ import annotations

import math

import numpy as np

from contact_plugin.geometry.exact import (
    N_OUT,
    GeometryOut,
    spin_free_frame,
    write_contact_frame,
    write_record_ref,
)
from contact_plugin.geometry.profiles.setup import MAX_CONTACTS, ProfileContactSetup, ProfileSlot
from contact_plugin.geometry.profiles.smooth import bspline_eval_nb, bspline_value_nb
from contact_plugin.kernel_cache import njit

_MAX_CAND = 8
_MAX_ITER = 40
_TOL = 1e-12
_DU_MAX = 4.0  # [knot spacings of the wheel spline], u step limit (2 mm at 0.5 mm knots)
_DT_MAX = 0.05
_SAFE_AFTER = 6  # iterations before every step must decrease f
_HALVINGS = 30
_SAFE_STEP = 2e-4  # [knot spacings], shorter steps are taken as they are (1e-7 m at 0.5 mm)
_SAFE_SLACK = 1e-13  # [m], uphill allowance of the descent check (roundoff of f is ~1e-16 m)


@njit(cache=True)
def _rot(f, x, y, z):
    return (
        f[0] * x + f[1] * y + f[2] * z,
        f[3] * x + f[4] * y + f[5] * z,
        f[6] * x + f[7] * y + f[8] * z,
    )


@njit(cache=True)
def _wheel(tab, u):
    off = int(tab[ProfileSlot.W_OFF])
    n = int(tab[ProfileSlot.W_N])
    return bspline_eval_nb(tab[off : off + n], tab[ProfileSlot.W_Y0], tab[ProfileSlot.W_H], u)


@njit(cache=True)
def _rail(tab, v):
    off = int(tab[ProfileSlot.R_OFF])
    n = int(tab[ProfileSlot.R_N])
    return bspline_eval_nb(tab[off : off + n], tab[ProfileSlot.R_Y0], tab[ProfileSlot.R_H], v)


@njit(cache=True)
def _radial(x, z, tab):
    """rho_X - r_r, its gradient (q_x, q_z) and Hessian (q_xx, q_xz, q_zz) (0 on track)."""
    kappa = tab[ProfileSlot.KAPPA]
    h = z + tab[ProfileSlot.R0]
    one = 1.0 + kappa * h
    g = math.sqrt((kappa * x) ** 2 + one * one)
    q = (kappa * x * x + 2.0 * h + kappa * h * h) / (1.0 + g)
    ex = kappa * x / g
    ez = one / g
    return q, ex, ez, kappa * ez * ez / g, -kappa * ex * ez / g, kappa * ex * ex / g


@njit(cache=True)
def _objective(centre, f, sg, tab, u, th):
    """f(u, theta), its gradient and Hessian (6 floats)."""
    zw, zw1, zw2 = _wheel(tab, u)
    rho = tab[ProfileSlot.R0] + zw
    st = math.sin(th)
    ct = math.cos(th)
    bx, by, bz = _rot(f, rho * st, sg * (tab[ProfileSlot.A_W] + u), -rho * ct)
    px = centre[0] + bx
    py = centre[1] + by
    pz = centre[2] + bz
    v = sg * py - tab[ProfileSlot.Y_R]
    zr, zr1, zr2 = _rail(tab, v)
    q, qx, qz, qxx, qxz, qzz = _radial(px, pz, tab)
    gy = sg * zr1
    ux, uy, uz = _rot(f, zw1 * st, sg, -zw1 * ct)  # P_u
    tx, ty, tz = _rot(f, rho * ct, 0.0, rho * st)  # P_theta
    uux, uuy, uuz = _rot(f, zw2 * st, 0.0, -zw2 * ct)  # P_uu
    utx, uty, utz = _rot(f, zw1 * ct, 0.0, zw1 * st)  # P_u,theta
    ttx, tty, ttz = _rot(f, -rho * st, 0.0, rho * ct)  # P_theta,theta
    fu = qx * ux + gy * uy + qz * uz
    ft = qx * tx + gy * ty + qz * tz
    fuu = qxx * ux * ux + 2.0 * qxz * ux * uz + qzz * uz * uz + zr2 * uy * uy
    fuu += qx * uux + gy * uuy + qz * uuz
    fut = qxx * ux * tx + qxz * (ux * tz + uz * tx) + qzz * uz * tz + zr2 * uy * ty
    fut += qx * utx + gy * uty + qz * utz
    ftt = qxx * tx * tx + 2.0 * qxz * tx * tz + qzz * tz * tz + zr2 * ty * ty
    ftt += qx * ttx + gy * tty + qz * ttz
    return q + zr, fu, ft, fuu, fut, ftt


@njit(cache=True)
def _value(centre, f, sg, tab, u, th):
    """f(u, theta) only (the value of ``_objective``, for the descent safeguard)."""
    rho = tab[ProfileSlot.R0] + _wheel(tab, u)[0]
    bx, by, bz = _rot(f, rho * math.sin(th), sg * (tab[ProfileSlot.A_W] + u), -rho * math.cos(th))
    v = sg * (centre[1] + by) - tab[ProfileSlot.Y_R]
    return _radial(centre[0] + bx, centre[2] + bz, tab)[0] + _rail(tab, v)[0]


@njit(cache=True)
def _newton(centre, f, sg, tab, u, th):
    """Minimise f from (u, theta); returns (u, theta, iterations or -1).

    Newton steps where f is convex, damped gradient steps elsewhere, both clipped. A step that
    was clipped, taken where f is not convex, or taken after ``_SAFE_AFTER`` iterations must
    decrease f (halved up to ``_HALVINGS`` times): without it a clipped step next to an
    inflection can cycle between two points (seen between the two minima 0.75 mm apart at
    the S1002 flange root), and the contact is lost. Unclipped steps in the convex region,
    the quadratic phase, and steps below ``_SAFE_STEP`` are taken as they are.
    """
    r0 = tab[ProfileSlot.R0]
    du_max = _DU_MAX * tab[ProfileSlot.W_H]  # scales with a scaled profile pair
    for it in range(_MAX_ITER):
        g0, fu, ft, fuu, fut, ftt = _objective(centre, f, sg, tab, u, th)
        det = fuu * ftt - fut * fut
        convex = fuu > 0.0 and det > 0.0
        if convex:
            du = -(ftt * fu - fut * ft) / det
            dt = -(fuu * ft - fut * fu) / det
        else:  # not convex here: a damped gradient step per coordinate
            du = -fu / max(abs(fuu), 10.0)
            dt = -ft / max(abs(ftt), 0.1 * r0)
        if abs(du) < _TOL and abs(dt) * r0 < _TOL:
            return u + du, th + dt, it + 1
        clipped = abs(du) > du_max or abs(dt) > _DT_MAX
        du = min(max(du, -du_max), du_max)
        dt = min(max(dt, -_DT_MAX), _DT_MAX)
        safe = _SAFE_STEP * tab[ProfileSlot.W_H]
        large = abs(du) > safe or abs(dt) * r0 > safe  # f's change >> roundoff
        if large and (clipped or not convex or it >= _SAFE_AFTER):
            for _h in range(_HALVINGS):
                if _value(centre, f, sg, tab, u + du, th + dt) <= g0 + _SAFE_SLACK:
                    break
                du *= 0.5
                dt *= 0.5
        u += du
        th += dt
    return u, th, -1


@njit(cache=True)
def _fill(centre, f, sg, tab, u, th, row):
    """Write the contact outputs of the point (u, theta) into ``row`` (GeometryOut layout)."""
    kappa = tab[ProfileSlot.KAPPA]
    zw, zw1, zw2 = _wheel(tab, u)
    rho = tab[ProfileSlot.R0] + zw
    st = math.sin(th)
    ct = math.cos(th)
    bx, by, bz = _rot(f, rho * st, sg * (tab[ProfileSlot.A_W] + u), -rho * ct)
    px = centre[0] + bx
    py = centre[1] + by
    pz = centre[2] + bz
    v = sg * py - tab[ProfileSlot.Y_R]
    zr, zr1, zr2 = _rail(tab, v)
    q, qx, qz, _a, _b, _c = _radial(px, pz, tab)
    gy = sg * zr1
    norm = math.sqrt(qx * qx + gy * gy + qz * qz)
    nx = qx / norm
    ny = gy / norm
    nz = qz / norm
    gap = (q + zr) / norm
    txx, txy, txz, tyx, tyy, tyz = write_contact_frame(px, py, pz, nx, ny, nz, gap, row)
    qqx = px - gap * nx
    qqz = pz - gap * nz
    dr_q = _radial(qqx, qqz, tab)[0]
    inv_rho_q = kappa / (1.0 + kappa * dr_q)
    # principal directions and curvatures (convex > 0)
    sw = math.sqrt(1.0 + zw1 * zw1)
    pux, puy, puz = _rot(f, ct, 0.0, st)  # wheel parallel
    mwx, mwy, mwz = _rot(f, zw1 * st / sw, sg / sw, -zw1 * ct / sw)  # wheel meridian
    k_wp = 1.0 / (rho * sw)
    k_wm = -zw2 / (sw * sw * sw)
    sr = math.sqrt(1.0 + zr1 * zr1)
    mrx, mry, mrz = -zr1 * qx / sr, sg / sr, -zr1 * qz / sr  # support meridian (e_r = (qx, qz))
    etx, etz = qz, -qx  # support parallel
    k_rm = zr2 / (sr * sr * sr)
    k_rp = (nx * qx + nz * qz) * inv_rho_q
    a1 = pux * txx + puy * txy + puz * txz
    a2 = pux * tyx + puy * tyy + puz * tyz
    b1 = mwx * txx + mwy * txy + mwz * txz
    b2 = mwx * tyx + mwy * tyy + mwz * tyz
    c1 = mrx * txx + mry * txy + mrz * txz
    c2 = mrx * tyx + mry * tyy + mrz * tyz
    e1 = etx * txx + etz * txz
    e2 = etx * tyx + etz * tyz
    kxx = k_wp * a1 * a1 + k_wm * b1 * b1 + k_rm * c1 * c1 + k_rp * e1 * e1
    kyy = k_wp * a2 * a2 + k_wm * b2 * b2 + k_rm * c2 * c2 + k_rp * e2 * e2
    kxy = k_wp * a1 * a2 + k_wm * b1 * b2 + k_rm * c1 * c2 + k_rp * e1 * e2
    mean = 0.5 * (kxx + kyy)
    rad = math.sqrt(0.25 * (kxx - kyy) ** 2 + kxy * kxy)
    if kxx <= kyy:
        a_cap = 0.5 * (mean - rad)
        b_cap = 0.5 * (mean + rad)
    else:
        a_cap = 0.5 * (mean + rad)
        b_cap = 0.5 * (mean - rad)
    row[GeometryOut.RW] = rho
    row[GeometryOut.SUPPORT_DR] = dr_q
    row[GeometryOut.SUPPORT_CURV] = inv_rho_q
    row[GeometryOut.ANGLE] = math.asin(max(-1.0, min(1.0, -sg * ny)))
    row[GeometryOut.A] = a_cap
    row[GeometryOut.B] = b_cap
    row[GeometryOut.XI_STAR] = rho * st
    row[GeometryOut.XI] = qqx
    row[GeometryOut.LATPOS] = tab[ProfileSlot.A_W] + u


@njit(cache=True)
def profile_contacts_nb(centre, rot_in, side, tab, out):
    """Every contact point of wheel ``side`` (module docstring); returns their number."""
    sg = -1.0 if side == 0 else 1.0
    f = spin_free_frame(rot_in)
    kappa = tab[ProfileSlot.KAPPA]
    r0 = tab[ProfileSlot.R0]
    a_w = tab[ProfileSlot.A_W]
    y_r = tab[ProfileSlot.Y_R]
    v_min = tab[ProfileSlot.V_MIN]
    v_max = tab[ProfileSlot.V_MAX]
    th0 = math.atan2(-kappa * centre[0], 1.0 + kappa * (r0 + centre[2]))
    st0 = math.sin(th0)
    ct0 = math.cos(th0)
    n_scan = int(tab[ProfileSlot.S_N])
    s_off = int(tab[ProfileSlot.S_OFF])
    u0 = tab[ProfileSlot.U_MIN]
    step = tab[ProfileSlot.SCAN_STEP]
    r_off = int(tab[ProfileSlot.R_OFF])
    rail = tab[r_off : r_off + int(tab[ProfileSlot.R_N])]
    r_y0 = tab[ProfileSlot.R_Y0]
    r_h = tab[ProfileSlot.R_H]
    # the wheel circle's lowest point in world: P = c + rho * d_rho + (a_w + u) * d_u
    drx, dry, drz = _rot(f, st0, 0.0, -ct0)
    dux, duy, duz = _rot(f, 0.0, sg, 0.0)
    # scan only the strips whose point lies over the rail: v is linear in u along the scan
    # up to rho * dry (|dry| <= |roll| + |yaw|), so a margin of 5 mm covers it
    v_at_u0 = sg * (centre[1] + r0 * dry + (a_w + u0) * duy) - y_r
    dv_du = sg * duy
    i_lo = 0
    i_hi = n_scan
    if dv_du > 0.5:
        i_lo = max(0, int((v_min - 5e-3 - v_at_u0) / (dv_du * step)))
        i_hi = min(n_scan, int((v_max + 5e-3 - v_at_u0) / (dv_du * step)) + 2)
    limit = tab[ProfileSlot.GAP_LIMIT]
    cand_u = np.empty(_MAX_CAND)
    cand_g = np.empty(_MAX_CAND)
    n_cand = 0
    g_m2 = math.inf
    g_m1 = math.inf
    for i in range(i_lo, i_hi):
        u = u0 + step * i
        rho = tab[s_off + i]
        lat = a_w + u
        px = centre[0] + rho * drx + lat * dux
        pz = centre[2] + rho * drz + lat * duz
        v = sg * (centre[1] + rho * dry + lat * duy) - y_r
        if v < v_min or v > v_max:
            g = math.inf
        else:
            q = pz + r0 if kappa == 0.0 else _radial(px, pz, tab)[0]
            g = q + bspline_value_nb(rail, r_y0, r_h, v)
        if g_m1 < g_m2 and g_m1 <= g and i >= i_lo + 2:
            # parabola through the three samples: the start of Newton
            den = g_m2 - 2.0 * g_m1 + g
            # (a neighbour off the rail, g = inf: no parabola; such edge minima are kept: a
            # flange contact leading the axle under yaw lies beyond the rail at theta0)
            shift = 0.5 * (g_m2 - g) / den if 0.0 < den < math.inf else 0.0
            uc = u - step + step * min(max(shift, -1.0), 1.0)
            if n_cand < _MAX_CAND:
                cand_u[n_cand] = uc
                cand_g[n_cand] = g_m1
                n_cand += 1
            else:  # replace the worst candidate
                worst = 0
                for k in range(1, _MAX_CAND):
                    if cand_g[k] > cand_g[worst]:
                        worst = k
                if g_m1 < cand_g[worst]:
                    cand_u[worst] = uc
                    cand_g[worst] = g_m1
        g_m2 = g_m1
        g_m1 = g
    n_out = 0
    for k in range(n_cand):
        # a point with normal gap <= limit has a radial gap <= limit / cos(80 deg) (+ the
        # sampling error, < 50 um at 1 mm steps): farther candidates cannot qualify
        if cand_g[k] > 6.0 * limit + 5e-5:
            continue
        u, th, it = _newton(centre, f, sg, tab, cand_u[k], th0)
        if it < 0 or u < u0 or u > tab[ProfileSlot.U_MAX]:
            continue
        dup = False
        for j in range(n_out):
            if abs(out[j, GeometryOut.LATPOS] - (a_w + u)) < 1e-6:
                dup = True
        if dup or n_out >= MAX_CONTACTS:
            continue
        _fill(centre, f, sg, tab, u, th, out[n_out])
        vq = sg * out[n_out, GeometryOut.Q + 1] - y_r
        if out[n_out, GeometryOut.GAP] > limit or vq < v_min or vq > v_max:
            continue
        out[n_out, GeometryOut.ITER] = it
        n_out += 1
    # order by u (LATPOS) ascending: insertion sort of the few rows
    for i in range(1, n_out):
        j = i
        while j > 0 and out[j - 1, GeometryOut.LATPOS] > out[j, GeometryOut.LATPOS]:
            for c in range(N_OUT):
                tmp = out[j - 1, c]
                out[j - 1, c] = out[j, c]
                out[j, c] = tmp
            j -= 1
    return n_out


# ---------------------------------------------------------------------------------------------
# reference twin (the online mode): scipy splines, vector algebra, scipy's root finder
# ---------------------------------------------------------------------------------------------


def _frame_ref(rot: np.ndarray) -> np.ndarray:
    axle = np.asarray(rot, dtype=float)[:, 1]
    e_x = np.array([axle[1], -axle[0], 0.0]) / math.hypot(axle[0], axle[1])
    return np.column_stack([e_x, axle, np.cross(e_x, axle)])


def _support_ref(x: np.ndarray, sg: float, setup: ProfileContactSetup) -> tuple[float, np.ndarray]:
    """G(X) and grad G by the textbook distance to the roller axis (or the height on track)."""
    r0, kappa = setup.rolling_radius, setup.curvature
    v = sg * x[1] - setup.rail_offset
    zr, zr1 = float(setup.rail.height(v)), float(setup.rail.slope(v))
    if kappa == 0.0:
        return x[2] + r0 + zr, np.array([0.0, sg * zr1, 1.0])
    r_r = 1.0 / kappa
    radial = np.array([x[0], x[2] + r0 + r_r])
    rho_x = float(np.linalg.norm(radial))
    e_r = radial / rho_x
    return rho_x - r_r + zr, np.array([e_r[0], sg * zr1, e_r[1]])


def _wheel_ref(
    centre: np.ndarray, rot: np.ndarray, sg: float, setup: ProfileContactSetup, u: float, th: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    rho = setup.rolling_radius + float(setup.wheel.height(u))
    d_rho = float(setup.wheel.slope(u))
    s, c = math.sin(th), math.cos(th)
    p = centre + rot @ np.array([rho * s, sg * (setup.wheel_offset + u), -rho * c])
    return (
        p,
        rot @ np.array([d_rho * s, sg, -d_rho * c]),
        rot @ np.array([rho * c, 0.0, rho * s]),
        rho,
    )


def profile_contacts_ref(
    centre: np.ndarray, rot: np.ndarray, side: int, setup: ProfileContactSetup
) -> np.ndarray:
    """Reference twin of ``profile_contacts_nb``: a (n, N_OUT) array of the contact points.

    Scan: the radial gap at theta0 on a 0.1 mm grid (vectorised scipy spline evaluation); each
    sampled local minimum is polished by ``scipy.optimize.root`` on the stationarity condition
    ``(grad G . P_u, grad G . P_theta / r0) = 0`` with a finite-difference Jacobian.
    """
    sg = -1.0 if side == 0 else 1.0
    centre = np.asarray(centre, dtype=float)
    frame = _frame_ref(rot)
    r0, kappa = setup.rolling_radius, setup.curvature
    th0 = math.atan2(-kappa * centre[0], 1.0 + kappa * (r0 + centre[2]))
    u_grid = np.arange(setup.wheel.y_min, setup.wheel.y_max, 1e-4)
    gaps = np.full(u_grid.shape, np.inf)
    for i, u in enumerate(u_grid):
        p, _pu, _pt, _rho = _wheel_ref(centre, frame, sg, setup, float(u), th0)
        v = sg * p[1] - setup.rail_offset
        if setup.rail.y_min <= v <= setup.rail.y_max:
            gaps[i] = _support_ref(p, sg, setup)[0]
    interior = (gaps[1:-1] < gaps[:-2]) & (gaps[1:-1] <= gaps[2:])
    rows: list[np.ndarray] = []
    for i in (np.nonzero(interior)[0] + 1).tolist():

        def stationarity(x: np.ndarray) -> np.ndarray:
            p, p_u, p_t, _rho = _wheel_ref(centre, frame, sg, setup, float(x[0]), float(x[1]))
            grad = _support_ref(p, sg, setup)[1]
            return np.array([grad @ p_u, (grad @ p_t) / r0])

        from scipy.optimize import root  # deferred: a slow import

        sol = root(stationarity, np.array([u_grid[i], th0]), method="hybr", options={"xtol": 1e-14})
        if not sol.success and float(np.max(np.abs(stationarity(sol.x)))) > 1e-12:
            continue
        row = _fill_ref(centre, frame, sg, setup, float(sol.x[0]), float(sol.x[1]))
        v_q = sg * row[GeometryOut.Q + 1] - setup.rail_offset
        if row[GeometryOut.GAP] > setup.gap_limit or not (
            setup.rail.y_min <= v_q <= setup.rail.y_max
        ):
            continue
        if any(abs(r[GeometryOut.LATPOS] - row[GeometryOut.LATPOS]) < 1e-6 for r in rows):
            continue
        rows.append(row)
    rows.sort(key=lambda r: float(r[GeometryOut.LATPOS]))
    return np.array(rows[:MAX_CONTACTS]).reshape(-1, N_OUT)


def _fill_ref(
    centre: np.ndarray, rot: np.ndarray, sg: float, setup: ProfileContactSetup, u: float, th: float
) -> np.ndarray:
    p, p_u, p_t, rho = _wheel_ref(centre, rot, sg, setup, u, th)
    g, grad = _support_ref(p, sg, setup)
    n = grad / np.linalg.norm(grad)
    gap = g / float(np.linalg.norm(grad))
    q = p - gap * n
    t_x = np.array([1.0, 0.0, 0.0]) - n[0] * n
    t_x /= np.linalg.norm(t_x)
    t_y = np.cross(n, t_x)
    kappa = setup.curvature
    if kappa == 0.0:
        dr_q, inv_rho_q, e_r = q[2] + setup.rolling_radius, 0.0, np.array([0.0, 0.0, 1.0])
    else:
        radial = np.array([q[0], 0.0, q[2] + setup.rolling_radius + 1.0 / kappa])
        rho_q = float(np.linalg.norm(radial))
        dr_q, inv_rho_q = rho_q - 1.0 / kappa, 1.0 / rho_q
        e_r = np.array([p[0], 0.0, p[2] + setup.rolling_radius + 1.0 / kappa])
        e_r /= np.linalg.norm(e_r)
    zw1, zw2 = float(setup.wheel.slope(u)), float(setup.wheel.spline.derivative(2)(u))
    v = sg * p[1] - setup.rail_offset
    zr1, zr2 = float(setup.rail.slope(v)), float(setup.rail.spline.derivative(2)(v))
    e_t = np.cross(np.array([0.0, 1.0, 0.0]), e_r)
    merid_s = np.array([0.0, sg, 0.0]) - zr1 * e_r
    basis = np.vstack([t_x, t_y])
    parts = (
        (p_t / np.linalg.norm(p_t), 1.0 / (rho * math.sqrt(1.0 + zw1**2))),
        (p_u / np.linalg.norm(p_u), -zw2 / (1.0 + zw1**2) ** 1.5),
        (merid_s / np.linalg.norm(merid_s), zr2 / (1.0 + zr1**2) ** 1.5),
        (e_t, float(n @ e_r) * inv_rho_q),
    )
    k_tensor = np.asarray(sum(k * np.outer(basis @ d, basis @ d) for d, k in parts))
    out = np.zeros(N_OUT)
    write_record_ref(out, p, n, t_x, t_y, q, gap, rho, dr_q, inv_rho_q, k_tensor, sg, rot, centre)
    return out


def profile_contacts(centre: np.ndarray, rot: np.ndarray, side: int, tab: np.ndarray) -> np.ndarray:
    """(n, N_OUT) contact points of one wheel by the compiled (table) search."""
    out = np.zeros((MAX_CONTACTS, N_OUT))
    n = profile_contacts_nb(
        np.asarray(centre, dtype=float), np.ascontiguousarray(rot, dtype=float), side, tab, out
    )
    return out[:n].copy()
