"""A pair's support (rail or roller) displaced from its nominal place: the support-frame channel.

The contact geometry (``geometry.contact``, ``geometry.profiles``) knows one support at its
nominal place in the pair's track frame T (origin: the wheelset's nominal centre, world axes;
x along the track, y to the left, z up). A support-motion table moves that support: the support
frame S, in which the geometry is evaluated, is T displaced by

- a translation ``d = (0, y, z)`` [m] of S's origin (lateral and vertical offset), and
- a rotation ``R_s = Rz(psi) Rx(phi)`` (T <- S) about S's origin: the support is first rolled by
  ``phi`` [rad] about its x (positive: its left side up), then yawed by ``psi`` [rad] about z
  (positive: its front to the left),

so that a point ``p_S`` of the support lies at ``d + R_s p_S`` in T. Its motion is a rigid
velocity field: S's origin moves at ``d' = (0, y', z')``, S turns at
``w = (phi' cos psi, phi' sin psi, psi')`` relative to T (T axes; the time derivative of
``R_s = Rz Rx`` is ``[w]x R_s``), and, on top, the frame may yaw at a rate ``Omega`` [rad/s]
about the vertical axis through ``(x_pivot, 0, 0)`` of T without the yaw accumulating in
``psi``: the rotating frame of a vehicle following a curve (``Omega = V / R``, the track
curvature times the speed), where the rails stand still in the rotating frame. A point at
``r`` of S then moves at ``d' + w x (r - d) + Omega e_z x (r - x_pivot e_x)`` relative to T.

The wheel state the geometry needs, in S (``to_support_nb``): centre ``R_s^T (c - d)``,
orientation ``R_s^T R``, velocity ``R_s^T (v - v_S(c))`` with ``v_S(c)`` the support's
velocity at the wheel centre above, angular velocity ``R_s^T (omega - w - Omega e_z)``. The
contact's point, force, moment and normal go back with ``p_T = d + R_s p_S`` and
``F_T = R_s F_S`` (``record_to_track_nb``).

Table (float64, ``pack_motion``): a header (``MotionHeader``: the number of samples n >= 2,
the first abscissa u0, the step du > 0, x_pivot, the periodic flag) and n rows of
``MotionColumn`` (each offset and angle with its derivative with respect to the abscissa u,
and the frame yaw per unit u).
The abscissa is ``u = phase + rate t`` with the pair's ``rate`` and ``phase``
(``pairs.PairSlot.MOTION_RATE``, ``MOTION_PHASE``): a table in distance along the track [m]
with ``rate = V`` [m/s] and ``phase`` the wheelset's distance at t = 0, or a table in time with
``rate = 1``. Between samples each channel is the cubic Hermite interpolant of its values and
derivatives (continuous with a continuous first derivative, exact for cubics), its time
derivative ``rate dq/du``; outside the table each channel keeps its end value, with zero
derivative, or, for a periodic table (``MotionHeader.PERIODIC``: a radius harmonic of a
roller or a wheel around its circumference, u the distance rolled), u wraps modulo the
table's span ``(n - 1) du`` (its first and last rows equal). ``Omega = rate * FRAME_YAW(u)``
(the frame yaw channel linear between samples): for a table in distance it is the track
curvature [1/m].

Evaluated inside the kernel at ``mjData.time``, so every stage of an RK4 step and every
perturbed state of a linearisation sees the support at the same instant as MuJoCo's state.
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

from contact_plugin.errors import ContactInputError
from contact_plugin.kernel_cache import njit


class MotionHeader(IntEnum):
    """Slots of a support-motion table's header."""

    N_SAMPLES = 0  # n >= 2 rows
    U0 = 1  # abscissa of the first row (distance [m] or time [s])
    DU = 2  # step of the abscissa, > 0
    PIVOT_X = 3  # x of the frame-yaw axis in the pair's track frame [m]
    PERIODIC = 4  # 1: u wraps modulo (n - 1) du (first and last rows equal), 0: ends held


MOTION_HEADER = len(MotionHeader)


class MotionColumn(IntEnum):
    """Columns of one row of a support-motion table (derivatives with respect to u)."""

    LATERAL = 0  # y [m], S's origin along T's y
    LATERAL_DU = 1  # dy/du
    VERTICAL = 2  # z [m], along T's z
    VERTICAL_DU = 3  # dz/du
    ROLL = 4  # phi [rad] about x, positive: the support's left side up
    ROLL_DU = 5  # dphi/du
    YAW = 6  # psi [rad] about z, positive: the support's front to the left
    YAW_DU = 7  # dpsi/du
    FRAME_YAW = 8  # frame yaw per unit u (track curvature [1/m]): Omega = rate * FRAME_YAW


N_MOTION_COLUMNS = len(MotionColumn)


class MotionFrame(IntEnum):
    """The support frame evaluated at one instant (kernel scratch, ``support_frame_nb``)."""

    D = 0  # 0:3 S's origin in T [m]
    R = 3  # 3:12 R_s (T <- S), row-major
    V = 12  # 12:15 d' [m/s]
    W = 15  # 15:18 w, the angular velocity of R_s, T axes [rad/s]
    OMEGA = 18  # frame yaw rate Omega [rad/s]
    PIVOT_X = 19  # x_pivot [m]


N_MOTION_FRAME = MotionFrame.PIVOT_X + 1

# (value, derivative) columns of the four Hermite channels
_CHANNELS = (
    (MotionColumn.LATERAL, MotionColumn.LATERAL_DU),
    (MotionColumn.VERTICAL, MotionColumn.VERTICAL_DU),
    (MotionColumn.ROLL, MotionColumn.ROLL_DU),
    (MotionColumn.YAW, MotionColumn.YAW_DU),
)


def pack_motion(
    u0: float,
    du: float,
    lateral: np.ndarray | None = None,
    vertical: np.ndarray | None = None,
    roll: np.ndarray | None = None,
    yaw: np.ndarray | None = None,
    *,
    derivatives: dict[str, np.ndarray] | None = None,
    frame_yaw: np.ndarray | None = None,
    pivot_x: float = 0.0,
    periodic: bool = False,
) -> np.ndarray:
    """The packed table of channels sampled at ``u0 + k du`` (module docstring; a channel left
    None is zero). ``derivatives`` maps a channel's name (``lateral``, ``vertical``, ``roll``,
    ``yaw``) to its dq/du at the samples; a channel without one gets the derivative of its
    not-a-knot cubic spline (scipy's ``CubicSpline``; periodic for ``periodic``, whose first
    and last samples must be equal), so the interpolant is that spline's."""
    from scipy.interpolate import CubicSpline

    given = {"lateral": lateral, "vertical": vertical, "roll": roll, "yaw": yaw}
    arrays = [np.asarray(v, dtype=float) for v in given.values() if v is not None]
    if frame_yaw is not None:
        arrays.append(np.asarray(frame_yaw, dtype=float))
    if not arrays:
        raise ContactInputError(
            "support motion: give at least one channel (lateral, vertical, ...)"
        )
    n = arrays[0].size
    if not (np.isfinite(u0) and np.isfinite(du) and du > 0.0):
        raise ContactInputError(
            f"support motion: the abscissa needs a finite u0 and a step du > 0, got u0={u0!r}, "
            f"du={du!r}"
        )
    if not np.isfinite(pivot_x):
        raise ContactInputError(f"support motion: pivot_x must be finite, got {pivot_x!r}")
    if n < 2 or any(a.shape != (n,) for a in arrays):
        raise ContactInputError(
            "support motion: every channel must be a 1-D array of the same length >= 2 (one "
            f"value per sample), got shapes {[a.shape for a in arrays]}"
        )
    if not all(np.all(np.isfinite(a)) for a in arrays):
        raise ContactInputError("support motion: every value and derivative must be finite")
    derivatives = derivatives or {}
    unknown = set(derivatives) - set(given)
    if unknown:
        raise ContactInputError(
            f"support motion: derivatives of unknown channels {sorted(unknown)} (known: "
            f"{', '.join(given)})"
        )
    table = np.zeros(MOTION_HEADER + n * N_MOTION_COLUMNS)
    table[MotionHeader.N_SAMPLES] = n
    table[MotionHeader.U0] = u0
    table[MotionHeader.DU] = du
    table[MotionHeader.PIVOT_X] = pivot_x
    table[MotionHeader.PERIODIC] = 1.0 if periodic else 0.0
    if periodic and not all(a[0] == a[-1] for a in arrays):
        raise ContactInputError(
            "support motion: a periodic table's first and last samples must be equal (sample "
            "one whole period, both ends included)"
        )
    rows = table[MOTION_HEADER:].reshape(n, N_MOTION_COLUMNS)
    u = u0 + du * np.arange(n)
    for (name, values), (col, dcol) in zip(given.items(), _CHANNELS, strict=True):
        if values is None:
            if name in derivatives:
                raise ContactInputError(
                    f"support motion: a derivative of '{name}' without its values"
                )
            continue
        q = np.asarray(values, dtype=float)
        if name in derivatives:
            dq = np.asarray(derivatives[name], dtype=float)
            if dq.shape != (n,):
                raise ContactInputError(
                    f"support motion: the derivative of '{name}' must have {n} values, got "
                    f"shape {dq.shape}"
                )
        else:
            kind = "periodic" if periodic else "not-a-knot" if n > 3 else "natural"
            dq = CubicSpline(u, q, bc_type=kind)(u, 1)
        rows[:, col] = q
        rows[:, dcol] = dq
    if frame_yaw is not None:
        rows[:, MotionColumn.FRAME_YAW] = np.asarray(frame_yaw, dtype=float)
    if not np.all(np.isfinite(table)):
        raise ContactInputError("support motion: every value and derivative must be finite")
    return table


@njit(cache=True, inline="always")
def _hermite(table, a, b, col, du, h00, h10, h01, h11, g00, g10, g11):
    """(value, d/dt-free derivative times du) of channel ``col`` between rows at ``a`` and
    ``b``: the cubic Hermite basis h.. and its t-derivatives g.. (g01 = -g00)."""
    q0 = table[a + col]
    m0 = table[a + col + 1] * du
    q1 = table[b + col]
    m1 = table[b + col + 1] * du
    return h00 * q0 + h10 * m0 + h01 * q1 + h11 * m1, g00 * (q0 - q1) + g10 * m0 + g11 * m1


@njit(cache=True, inline="always")
def _cos_sin(angle):
    """(cos, sin) of ``angle`` [rad]: exactly (1, 0) at zero; below 0.1 rad (every support
    angle of a track or a rig) their Taylor series to x^10 and x^9, whose remainders
    (x^12/12!, x^11/11! < 3e-18 relative) lie below the double's rounding; libm beyond."""
    if angle == 0.0:
        return 1.0, 0.0
    if abs(angle) < 0.1:
        x2 = angle * angle
        c = 1.0 - x2 / 2.0 * (
            1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0 * (1.0 - x2 / 90.0)))
        )
        s = angle * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0))))
        return c, s
    return math.cos(angle), math.sin(angle)


@njit(cache=True)
def support_frame_nb(table, u, rate, frame):
    """Fill ``frame`` (``MotionFrame``) with the support frame of ``table`` at abscissa ``u``,
    time derivatives ``rate d/du`` (module docstring)."""
    n = int(table[MotionHeader.N_SAMPLES])
    du = table[MotionHeader.DU]
    x = (u - table[MotionHeader.U0]) / du
    if table[MotionHeader.PERIODIC] != 0.0:
        x = x % (n - 1)
    inside = 1.0
    if x <= 0.0:
        k, t, inside = 0, 0.0, 0.0
    elif x >= n - 1:
        k, t, inside = n - 2, 1.0, 0.0
    else:
        k = min(int(math.floor(x)), n - 2)
        t = x - k
    a = MOTION_HEADER + k * N_MOTION_COLUMNS
    b = a + N_MOTION_COLUMNS
    t2 = t * t
    t3 = t2 * t
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = t3 - 2.0 * t2 + t
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = t3 - t2
    g00 = 6.0 * t2 - 6.0 * t
    g10 = 3.0 * t2 - 4.0 * t + 1.0
    g11 = 3.0 * t2 - 2.0 * t
    inv = rate * inside / du
    y, dy = _hermite(table, a, b, MotionColumn.LATERAL, du, h00, h10, h01, h11, g00, g10, g11)
    z, dz = _hermite(table, a, b, MotionColumn.VERTICAL, du, h00, h10, h01, h11, g00, g10, g11)
    phi, dphi = _hermite(table, a, b, MotionColumn.ROLL, du, h00, h10, h01, h11, g00, g10, g11)
    psi, dpsi = _hermite(table, a, b, MotionColumn.YAW, du, h00, h10, h01, h11, g00, g10, g11)
    dy *= inv
    dz *= inv
    dphi *= inv
    dpsi *= inv
    kappa = (1.0 - t) * table[a + MotionColumn.FRAME_YAW] + t * table[b + MotionColumn.FRAME_YAW]
    cf, sf = _cos_sin(phi)
    cp, sp = _cos_sin(psi)
    frame[MotionFrame.D] = 0.0
    frame[MotionFrame.D + 1] = y
    frame[MotionFrame.D + 2] = z
    r = MotionFrame.R
    frame[r + 0], frame[r + 1], frame[r + 2] = cp, -sp * cf, sp * sf
    frame[r + 3], frame[r + 4], frame[r + 5] = sp, cp * cf, -cp * sf
    frame[r + 6], frame[r + 7], frame[r + 8] = 0.0, sf, cf
    frame[MotionFrame.V] = 0.0
    frame[MotionFrame.V + 1] = dy
    frame[MotionFrame.V + 2] = dz
    frame[MotionFrame.W] = dphi * cp
    frame[MotionFrame.W + 1] = dphi * sp
    frame[MotionFrame.W + 2] = dpsi
    frame[MotionFrame.OMEGA] = rate * kappa
    frame[MotionFrame.PIVOT_X] = table[MotionHeader.PIVOT_X]


@njit(cache=True)
def to_support_nb(frame, centre, rot, linvel, angvel):
    """Express the wheel state (T: centre [m], rotation world <- body, velocity of the body
    origin [m/s], angular velocity [rad/s]) in the support frame, in place (module
    docstring)."""
    r = frame[MotionFrame.R : MotionFrame.R + 9]
    om = frame[MotionFrame.OMEGA]
    cx = centre[0] - frame[MotionFrame.D]
    cy = centre[1] - frame[MotionFrame.D + 1]
    cz = centre[2] - frame[MotionFrame.D + 2]
    wx = frame[MotionFrame.W]
    wy = frame[MotionFrame.W + 1]
    wz = frame[MotionFrame.W + 2]
    px = centre[0] - frame[MotionFrame.PIVOT_X]
    # the support's velocity at the wheel centre: d' + w x (c - d) + Omega e_z x (c - pivot)
    sx = frame[MotionFrame.V] + wy * cz - wz * cy - om * centre[1]
    sy = frame[MotionFrame.V + 1] + wz * cx - wx * cz + om * px
    sz = frame[MotionFrame.V + 2] + wx * cy - wy * cx
    vx, vy, vz = linvel[0] - sx, linvel[1] - sy, linvel[2] - sz
    ox, oy, oz = angvel[0] - wx, angvel[1] - wy, angvel[2] - wz - om
    for i in range(3):
        a, b, c = r[i], r[3 + i], r[6 + i]  # column i of R_s: row i of R_s^T
        centre[i] = a * cx + b * cy + c * cz
        linvel[i] = a * vx + b * vy + c * vz
        angvel[i] = a * ox + b * oy + c * oz
    for j in range(3):
        x0, x1, x2 = rot[0, j], rot[1, j], rot[2, j]
        for i in range(3):
            rot[i, j] = r[i] * x0 + r[3 + i] * x1 + r[6 + i] * x2


@njit(cache=True, _nrt=True)  # called by pairs_passive_nb, which has no NRT
def moved_support_nb(table, time, rate, phase, frame, centre, rot, linvel, angvel):
    """The kernel's entry: the support frame of ``table`` at ``u = phase + rate * time`` into
    ``frame`` and the wheel state moved into it (``support_frame_nb``, ``to_support_nb``)."""
    support_frame_nb(table, phase + rate * time, rate, frame)
    to_support_nb(frame, centre, rot, linvel, angvel)


@njit(cache=True, _nrt=True)  # called by pairs_passive_nb, which has no NRT
def vector_to_track_nb(frame, v, start):
    """``v[start:start+3] = R_s v[start:start+3]`` (a force, moment or normal back to T)."""
    r = frame[MotionFrame.R : MotionFrame.R + 9]
    x, y, z = v[start], v[start + 1], v[start + 2]
    for i in range(3):
        v[start + i] = r[3 * i] * x + r[3 * i + 1] * y + r[3 * i + 2] * z


@njit(cache=True, _nrt=True)  # called by pairs_passive_nb, which has no NRT
def record_to_track_nb(frame, record, px, fx, mx, nx):
    """A contact record's point (columns px:px+3, ``d + R_s p``), force, moment and normal
    (``R_s``) from S back to T, in place."""
    vector_to_track_nb(frame, record, px)
    for i in range(3):
        record[px + i] += frame[MotionFrame.D + i]
    vector_to_track_nb(frame, record, fx)
    vector_to_track_nb(frame, record, mx)
    vector_to_track_nb(frame, record, nx)


def support_frame_ref(table: np.ndarray, u: float, rate: float) -> np.ndarray:
    """Readable twin of ``support_frame_nb``: scipy's cubic Hermite spline of each channel and
    scipy's rotation ``Rz(psi) Rx(phi)`` ('ZX' intrinsic: yaw, then roll about the new x)."""
    from scipy.interpolate import CubicHermiteSpline
    from scipy.spatial.transform import Rotation

    n = int(table[MotionHeader.N_SAMPLES])
    u0, du = float(table[MotionHeader.U0]), float(table[MotionHeader.DU])
    rows = np.asarray(table[MOTION_HEADER:]).reshape(n, N_MOTION_COLUMNS)
    knots = u0 + du * np.arange(n)
    if table[MotionHeader.PERIODIC] != 0.0:
        u = u0 + float(np.mod(u - u0, knots[-1] - u0))
    uc = float(np.clip(u, knots[0], knots[-1]))
    moving = bool(knots[0] < u < knots[-1])
    values, rates = [], []
    for col, dcol in _CHANNELS:
        spline = CubicHermiteSpline(knots, rows[:, col], rows[:, dcol])
        values.append(float(spline(uc)))
        rates.append(float(spline(uc, 1)) * rate if moving else 0.0)
    y, z, phi, psi = values
    dy, dz, dphi, dpsi = rates
    frame = np.zeros(N_MOTION_FRAME)
    frame[MotionFrame.D : MotionFrame.D + 3] = (0.0, y, z)
    rot = Rotation.from_euler("ZX", [psi, phi]).as_matrix()
    frame[MotionFrame.R : MotionFrame.R + 9] = rot.ravel()
    frame[MotionFrame.V : MotionFrame.V + 3] = (0.0, dy, dz)
    # w from the definition [w]x = dR/dt R^T (dR/dt by the chain rule of R = Rz(psi) Rx(phi))
    rz = Rotation.from_euler("Z", psi).as_matrix()
    rx = Rotation.from_euler("X", phi).as_matrix()
    hz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    hx = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    dr = dpsi * hz @ rz @ rx + dphi * rz @ hx @ rx
    skew = dr @ rot.T
    frame[MotionFrame.W : MotionFrame.W + 3] = (skew[2, 1], skew[0, 2], skew[1, 0])
    kappa = float(np.interp(uc, knots, rows[:, MotionColumn.FRAME_YAW]))
    frame[MotionFrame.OMEGA] = rate * kappa
    frame[MotionFrame.PIVOT_X] = float(table[MotionHeader.PIVOT_X])
    return frame


__all__ = [
    "MOTION_HEADER",
    "N_MOTION_COLUMNS",
    "N_MOTION_FRAME",
    "MotionColumn",
    "MotionFrame",
    "MotionHeader",
    "pack_motion",
    "record_to_track_nb",
    "support_frame_nb",
    "support_frame_ref",
    "moved_support_nb",
    "to_support_nb",
    "vector_to_track_nb",
]
