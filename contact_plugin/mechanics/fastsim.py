"""FASTSIM: Kalker's simplified theory of rolling contact (strip algorithm on the Hertz ellipse).

Reference: J. J. Kalker, "A fast algorithm for the simplified theory of rolling contact",
Vehicle System Dynamics 11 (1982) 1-13. Frames and signs as in ``contact_plugin.mechanics.kalker``:
contact frame x rolling direction, y lateral, z normal (out of the support into the wheel);
tractions and forces act ON THE WHEEL; creepages vx, vy [-] and spin phi [1/m] are (wheel -
support material-point velocity)/V.

Simplified theory. The relative elastic displacement u of the wheel surface with respect to
the support surface is ``u = L p`` (p the traction on the wheel, L a flexibility [m/Pa]).
Material enters the ellipse at the leading edge x = +a(y), a(y) = a sqrt(1 - y^2/b^2), and
leaves at -a(y) (material moves at -V through the contact). The slip velocity of the wheel
over the support divided by V is

    s_x = vx - phi y - du_x/dx,     s_y = vy + phi x - du_y/dx

so in adhesion (s = 0) the traction grows from 0 at the leading edge with

    dp_x/dx = (vx - phi y) / L_(1|3),     dp_y/dx = (vy + phi x) / L_(2|3)

(vx over L1, vy over L2, the spin terms over L3: the three-flexibility variant the paper uses).
Where |p| would exceed the traction bound mu p_n it is scaled back onto it (slip). Integrating
the adhesion solution over the ellipse gives back Kalker's linear law with
L1 = 8a/(3 G C11), L2 = 8a/(3 G C22), L3 = pi a sqrt(a/b)/(4 G C23):
Tx = -8 a^2 b vx/(3 L1) = -f11 vx and Ty = -pi a^3 b phi/(4 L3) = -f23 phi. The moment of the
simplified theory is Mz = pi a^3 b vy/(4 L2) - 8 a^2 b^3 phi/(15 L3), which is *not* Kalker's
f23 vy - f33 phi (FASTSIM is fitted on the forces, not on the moment).

Option (``Flexibility.WEIGHTED``): one flexibility
L = (|vx| L1 + |vy| L2 + c |phi| L3) / sqrt(vx^2 + vy^2 + c^2 phi^2) for all three terms.

Option (``TractionBound``, the pressure whose mu-multiple bounds the traction): PARABOLIC,
p_n = p_s (1 - x^2/a^2 - y^2/b^2), the simplified theory's own (Kalker 1982; the default and
the simulation's); ELLIPTIC, p_n = p_s sqrt(1 - x^2/a^2 - y^2/b^2), Hertz's (the exact
theory's; ``contact_plugin.mechanics.fastsim_variants`` says what it is and is not).

Discretisation: ny strips of equal width 2b/ny; each strip is cut into nx elements of equal
length 2a(y_j)/nx; tractions live at element centres and each step integrates the slope over
the interval between two centres with the midpoint value, which is exact for the linear slope
(the adhesion solution is exact at the centres). The pressure is scaled so that its discrete
sum over the grid equals N exactly (parabolic: p_s = 2N/(pi a b) in the limit of a fine grid,
the strip sums in closed form; elliptic: p_s = 3N/(2 pi a b) in the limit, the sum element by
element); full slip then gives |T| = mu N on every grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from contact_plugin.errors import ContactInputError, require_finite, require_positive
from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.fastsim_scratch import SCRATCH, stack_empty_2d, stack_vector
from contact_plugin.mechanics.kalker import kalker_coefficients

LANE_GROUP = 8  # the march's lanes per vectorised iteration (two AVX2 vectors): blocks pad to it

__all__ = [
    "FastsimResult",
    "Flexibility",
    "TractionBound",
    "fastsim",
    "fastsim_forces_nb",
    "fastsim_full_nb",
    "fastsim_ref",
    "flexibilities",
    "strip_march_nb",
]


class Flexibility(Enum):
    """Which flexibilities FASTSIM uses."""

    THREE = "three"  # L1 (vx), L2 (vy), L3 (spin): Kalker 1982, the paper's variant
    WEIGHTED = "weighted"  # one L, weighted by the creepages


class TractionBound(Enum):
    """The normal pressure whose mu-multiple bounds the traction."""

    PARABOLIC = "parabolic"  # p_s (1 - x^2/a^2 - y^2/b^2): Kalker 1982, the default
    ELLIPTIC = "elliptic"  # p_s sqrt(1 - x^2/a^2 - y^2/b^2): Hertz


@dataclass(frozen=True)
class FastsimResult:
    """FASTSIM's output. Forces on the wheel, contact frame; arrays are (ny, nx), row j = strip."""

    tx: float  # Tx [N]
    ty: float  # Ty [N]
    mz: float  # Mz [N m], about the patch centre, about the contact normal
    adhesion_fraction: float  # area fraction of the ellipse in adhesion [-]
    x: np.ndarray | None = None  # element centres x [m]
    y: np.ndarray | None = None  # element centres y [m]
    px: np.ndarray | None = None  # traction p_x on the wheel [Pa]
    py: np.ndarray | None = None  # traction p_y on the wheel [Pa]
    pressure: np.ndarray | None = None  # normal pressure p_n [Pa]
    adhesion: np.ndarray | None = None  # True where the element adheres


@njit(cache=True)
def _flex(
    a: float,
    b: float,
    g: float,
    c11: float,
    c22: float,
    c23: float,
    vx: float,
    vy: float,
    spin: float,
    weighted: bool,
) -> tuple[float, float, float]:
    l1 = 8.0 * a / (3.0 * g * c11)
    l2 = 8.0 * a / (3.0 * g * c22)
    l3 = math.pi * a * math.sqrt(a / b) / (4.0 * g * c23)
    if weighted:
        c = math.sqrt(a * b)
        den = math.sqrt(vx * vx + vy * vy + c * c * spin * spin)
        if den > 0.0:
            lw = (abs(vx) * l1 + abs(vy) * l2 + c * abs(spin) * l3) / den
            return lw, lw, lw
    return l1, l2, l3


@njit(cache=True)
def _pressure(scale: float, h: float, x: float, a: float, inv_a2: float, elliptic: bool) -> float:
    """scale times the pressure shape at (x, y), h = h(y) [m], inv_a2 = 1/a^2 [1/m^2]:
    scale sqrt(h^2 - x^2)/a (elliptic) or scale (h^2 - x^2)/a^2 (parabolic). With scale = p_s
    it is p_n [Pa], with mu p_s the traction bound (products in this order, as the march had
    them)."""
    if elliptic:
        return scale * (math.sqrt(max(0.0, h * h - x * x)) / a)
    return scale * (h * h - x * x) * inv_a2


@njit(cache=True, inline="always")
def _strip_shape(j0: int, m: int, ny: int, q: np.ndarray, eta: np.ndarray) -> None:
    """Strips j0 .. j0 + m - 1 of ny: q[k] = (h_j / a)^2 = (1 - u_j)(1 + u_j) and
    eta[k] = h_j / a [-], u_j = y_j / b = (2j + 1)/ny - 1 (vectorised over the strips)."""
    inv_ny = 1.0 / ny
    for k in range(m):
        u = (2 * (j0 + k) + 1) * inv_ny - 1.0
        qk = max(0.0, (1.0 - u) * (1.0 + u))
        q[k] = qk
        eta[k] = math.sqrt(qk)


@njit(cache=True, inline="always")
def _pressure_scale_nb(
    a: float,
    normal_load: float,
    nx: int,
    ny: int,
    dy: float,
    elliptic: bool,
    q: np.ndarray,
    eta: np.ndarray,
) -> float:
    """p_s [Pa] such that the sum over the grid of p_s shape(x, y) dx dy = N (module docstring);
    leaves the first block's strip shape (``_strip_shape``) in q and eta.

    With x = h_j t_i, t_i = 1 - (2i + 1)/nx, both shapes separate into a strip factor and a
    column factor, so the grid sum is a product of one sum over the strips and one over the
    columns: elliptic, sum_j (2 h_j^2 / (a nx)) sum_i sqrt(1 - t_i^2); parabolic,
    sum_j 4 h_j^3 / (3 a^2) (1 + 1/(2 nx^2)) (the midpoint rule on h^2 - x^2, nx panels)."""
    s = 0.0
    for j0 in range(ny - ((ny - 1) % SCRATCH) - 1, -1, -SCRATCH):  # the first block last
        m = min(SCRATCH, ny - j0)
        _strip_shape(j0, m, ny, q, eta)
        for k in range(m):
            s += q[k] if elliptic else q[k] * eta[k]
    if elliptic:
        w = 0.0
        for i in range(nx):
            t = 1.0 - (2 * i + 1) / nx
            w += math.sqrt(max(0.0, (1.0 - t) * (1.0 + t)))
        return normal_load / (s * (2.0 * a / nx) * w * dy)
    return normal_load / (s * (4.0 * a / 3.0) * (1.0 + 0.5 / (nx * nx)) * dy)


@njit(cache=True, inline="always")
def strip_geometry(a: float, b: float, dy: float, j: int, nx: int) -> tuple[float, float, float]:
    """Strip j of ny = 2b/dy: (centre y_j [m], half-length h_j = a sqrt(1 - y_j^2/b^2) [m],
    element length 2 h_j / nx [m])."""
    y = -b + (j + 0.5) * dy
    h = a * math.sqrt(max(0.0, 1.0 - (y / b) ** 2))
    return y, h, 2.0 * h / nx


@njit(cache=True, inline="always")
def trial_step(
    px: float, py: float, slope_x: float, ky: float, ks: float, xprev: float, x: float
) -> tuple[float, float]:
    """The traction (px, py) [Pa] at xprev plus the adhesion increments to x [m]
    (dp_x/dx = slope_x, dp_y/dx = ky + ks x [Pa/m], integrated exactly)."""
    step = xprev - x
    return px - slope_x * step, py - (ky + ks * 0.5 * (xprev + x)) * step


@njit(cache=True)
def fastsim_forces_nb(
    a: float,
    b: float,
    normal_load: float,
    mu: float,
    shear_modulus: float,
    c11: float,
    c22: float,
    c23: float,
    vx: float,
    vy: float,
    spin: float,
    nx: int,
    ny: int,
    weighted: bool,
) -> tuple[float, float, float, float]:
    """FASTSIM forces only: (Tx [N], Ty [N], Mz [N m], adhesion fraction).

    a, b [m] semi-axes (x, y); normal_load N [N]; mu [-]; shear_modulus G [Pa]; c11, c22, c23
    Kalker's coefficients at a/b; vx, vy [-], spin [1/m]; nx, ny grid; weighted: single
    flexibility. Inputs are not validated here (the caller's job); N <= 0 gives zeros.
    The strip march is ``strip_march_nb``'s (parabolic bound), with no element output.
    Allocation-free.
    """
    none = stack_empty_2d()
    return strip_march_nb(
        a, b, normal_load, mu, shear_modulus, c11, c22, c23, vx, vy, spin, nx, ny, weighted,
        False, none, none, none, none, none, none,
    )  # fmt: skip


@njit(cache=True)
def fastsim_full_nb(
    a: float,
    b: float,
    normal_load: float,
    mu: float,
    shear_modulus: float,
    c11: float,
    c22: float,
    c23: float,
    vx: float,
    vy: float,
    spin: float,
    nx: int,
    ny: int,
    weighted: bool,
    x_out: np.ndarray,
    y_out: np.ndarray,
    px_out: np.ndarray,
    py_out: np.ndarray,
    pn_out: np.ndarray,
    adh_out: np.ndarray,
) -> tuple[float, float, float, float]:
    """``strip_march_nb`` with the parabolic bound (Kalker 1982): the forces of
    ``fastsim_forces_nb`` and, when the output arrays are (ny, nx), every element's position
    x, y [m], traction px, py and pressure pn [Pa], and adhesion flag (1 adhesion, 0 slip).
    Pass (0, 0) arrays for forces only."""
    return strip_march_nb(
        a, b, normal_load, mu, shear_modulus, c11, c22, c23, vx, vy, spin, nx, ny, weighted,
        False, x_out, y_out, px_out, py_out, pn_out, adh_out,
    )  # fmt: skip


@njit(cache=True, error_model="numpy")
def strip_march_nb(
    a: float,
    b: float,
    normal_load: float,
    mu: float,
    shear_modulus: float,
    c11: float,
    c22: float,
    c23: float,
    vx: float,
    vy: float,
    spin: float,
    nx: int,
    ny: int,
    weighted: bool,
    elliptic: bool,
    x_out: np.ndarray,
    y_out: np.ndarray,
    px_out: np.ndarray,
    py_out: np.ndarray,
    pn_out: np.ndarray,
    adh_out: np.ndarray,
) -> tuple[float, float, float, float]:
    """The one FASTSIM strip march (module docstring) behind every FASTSIM kernel: (Tx [N],
    Ty [N], Mz [N m], adhesion fraction [-]); arguments as ``fastsim_forces_nb``, plus
    elliptic (the Hertz traction bound, else parabolic) and the element outputs of
    ``fastsim_full_nb`` (filled when (ny, nx), pass (0, 0) arrays for forces only).

    Strips j (centre y_j) are marched from the leading edge x = h_j backwards; the traction of
    each element is the previous one plus the rigid slip over the step, scaled back onto the
    traction bound mu pn where it exceeds it (slip). Forces sum per strip, then over strips.
    N <= 0 gives zeros. Not validated (the caller's job); allocation-free.

    Layout: the strips are independent, so they are marched side by side in blocks of
    ``SCRATCH`` (the march along x outside, the strips of the block inside, their state in
    stack vectors, the block padded with inert lanes to a multiple of ``LANE_GROUP``), which
    numba's loop vectoriser turns into SIMD over the strips. With x = h_j t (t = x / h_j the
    same in every strip of a column), the adhesion trial of an element is two products per
    component: p_x - (incx_j) dt, p_y - (ay_j + by_j t_mid) dt, with incx_j = (vx/L1 -
    phi y_j/L3) h_j, ay_j = vy h_j / L2, by_j = phi h_j^2 / L3, dt and t_mid the column's step
    and midpoint in t; the bound is the strip factor times the column factor ((1 - t^2) or
    sqrt(1 - t^2)). A column after one where every lane adhered runs the trial in every
    lane, adds it to the strip sums and counts the lanes whose |p|^2 exceeds the bound squared
    (no sqrt, no division); only if one does, a second pass scales those lanes back onto the
    bound (bound / sqrt(|p|^2), a select per lane) and adds (scale - 1) times the trial to
    the sums. A column after one where some lane slipped (and the leading column) runs trial,
    scaling and sums in one pass. In the simulation most columns adhere in every strip, so
    most of the patch costs no sqrt and no division; the cut's cancellation happens only in
    the first slipping column after adhesion, where the trial is near the bound. Per patch:
    the flexibilities, the strip shape (1 - u_j^2 and its sqrt, vectorised) and p_s from it;
    a strip's moment is h_j times its sum of t p_y less y_j times its sum of p_x; the
    adhesion fraction is one less the slipping elements' area over the grid's. The element
    outputs are written with the twin's formulas for the positions (``strip_geometry``).
    """
    store = x_out.shape[0] == ny and x_out.shape[1] == nx
    loaded = normal_load > 0.0
    if not (loaded or store):
        return 0.0, 0.0, 0.0, 0.0
    l1, l2, l3 = _flex(a, b, shear_modulus, c11, c22, c23, vx, vy, spin, weighted)
    dy = 2.0 * b / ny
    inv_nx = 1.0 / nx
    inv_ny = 1.0 / ny
    ky = vy / l2
    ks = spin / l3
    q = stack_vector()  # (h_j / a)^2 = 1 - u_j^2, u_j = y_j / b
    eta = stack_vector()  # h_j / a
    if loaded:
        ps = _pressure_scale_nb(a, normal_load, nx, ny, dy, elliptic, q, eta)
    else:
        ps = 0.0
        _strip_shape(0, min(SCRATCH, ny), ny, q, eta)
    mu_ps = mu * ps
    ys = stack_vector()  # strip centre y_j [m]
    hs = stack_vector()  # half-length h_j [m]
    incx = stack_vector()  # p_x's adhesion increment over a unit step of t = x / h_j [Pa]
    ay = stack_vector()  # p_y's: ay + by t_mid [Pa]
    by = stack_vector()
    strip_bound = stack_vector()  # the bound's strip factor [Pa]
    px = stack_vector()  # the march's traction at the current element [Pa]
    py = stack_vector()
    slipped = stack_vector()  # 1 where the current element slips
    sx = stack_vector()  # per-strip sums of p_x, p_y, t p_y (Mz's, times h_j), slip count
    sy = stack_vector()
    st = stack_vector()
    ns = stack_vector()
    fx = 0.0
    fy = 0.0
    mz = 0.0
    area = 0.0
    area_slip = 0.0
    for j0 in range(0, ny, SCRATCH):
        m = min(SCRATCH, ny - j0)
        if j0 > 0:  # the first block's shape is in q, eta already
            _strip_shape(j0, m, ny, q, eta)
        lanes = min(SCRATCH, (m + LANE_GROUP - 1) // LANE_GROUP * LANE_GROUP)
        for k in range(lanes):  # lanes past m are inert (no traction, no bound, no slip)
            live = k < m
            h = a * eta[k] if live else 0.0
            y = b * ((2 * (j0 + k) + 1) * inv_ny - 1.0)
            ys[k] = y
            hs[k] = h
            incx[k] = (vx / l1 - ks * y) * h
            ay[k] = ky * h
            by[k] = ks * h * h
            strip_bound[k] = mu_ps * (eta[k] if elliptic else q[k]) if live else 0.0
            px[k] = 0.0
            py[k] = 0.0
            sx[k] = 0.0
            sy[k] = 0.0
            st[k] = 0.0
            ns[k] = 0.0
        t_prev = 1.0  # the leading edge: the march starts there
        fused = False  # the leading column in one pass (no cut of a large first trial)
        for i in range(nx):
            t = 1.0 - (2 * i + 1) * inv_nx  # x / h_j at the element centres of column i
            dt = t_prev - t
            mid = 0.5 * (t_prev + t)
            t_prev = t
            column = (1.0 - t) * (1.0 + t)
            if elliptic:
                column = math.sqrt(max(0.0, column))
            slips = 0
            if fused:  # the previous column adhered: the trial and the sums in one pass
                for k in range(lanes):
                    qx = px[k] - incx[k] * dt
                    qy = py[k] - (ay[k] + by[k] * mid) * dt
                    px[k] = qx
                    py[k] = qy
                    sx[k] += qx
                    sy[k] += qy
                    st[k] += t * qy
                    bound = strip_bound[k] * column
                    slips += 1 if qx * qx + qy * qy > bound * bound else 0
                if slips:  # some lane slips after all: onto the bound, the sums get the cut
                    for k in range(lanes):
                        qx = px[k]
                        qy = py[k]
                        bound = strip_bound[k] * column
                        t2 = qx * qx + qy * qy
                        adhesive = t2 <= bound * bound
                        sc = 1.0 if adhesive else bound / math.sqrt(t2)
                        cut = sc - 1.0
                        px[k] = qx * sc
                        py[k] = qy * sc
                        sx[k] += cut * qx
                        sy[k] += cut * qy
                        st[k] += cut * (t * qy)
                        slip = 0.0 if adhesive else 1.0
                        slipped[k] = slip
                        ns[k] += slip
            else:  # the previous column slipped somewhere: trial and scaling in one pass
                for k in range(lanes):
                    qx = px[k] - incx[k] * dt
                    qy = py[k] - (ay[k] + by[k] * mid) * dt
                    bound = strip_bound[k] * column
                    t2 = qx * qx + qy * qy
                    adhesive = t2 <= bound * bound
                    sc = 1.0 if adhesive else bound / math.sqrt(t2)
                    qx *= sc
                    qy *= sc
                    px[k] = qx
                    py[k] = qy
                    sx[k] += qx
                    sy[k] += qy
                    st[k] += t * qy
                    slip = 0.0 if adhesive else 1.0
                    slipped[k] = slip
                    ns[k] += slip
                    slips += 0 if adhesive else 1
            fused = slips == 0
            if store:
                for k in range(m):
                    j = j0 + k
                    y, h, dx = strip_geometry(a, b, dy, j, nx)  # the twin's positions
                    x = h - (i + 0.5) * dx
                    x_out[j, i] = x
                    y_out[j, i] = y
                    px_out[j, i] = px[k]
                    py_out[j, i] = py[k]
                    pn_out[j, i] = _pressure(ps, h, x, a, 1.0 / (a * a), elliptic)
                    adh_out[j, i] = 1.0 - slipped[k] if slips else 1.0
        for k in range(m):
            da = hs[k] * (2.0 * inv_nx) * dy
            area += nx * da
            fx += sx[k] * da
            fy += sy[k] * da
            mz += (hs[k] * st[k] - ys[k] * sx[k]) * da
            area_slip += ns[k] * da
    if not loaded:
        return 0.0, 0.0, 0.0, 0.0
    return fx, fy, mz, (area - area_slip) / area


def flexibilities(
    a: float, b: float, shear_modulus: float, c11: float, c22: float, c23: float
) -> tuple[float, float, float]:
    """(L1, L2, L3) [m/Pa]: 8a/(3 G C11), 8a/(3 G C22), pi a sqrt(a/b)/(4 G C23)."""
    return (
        8.0 * a / (3.0 * shear_modulus * c11),
        8.0 * a / (3.0 * shear_modulus * c22),
        math.pi * a * math.sqrt(a / b) / (4.0 * shear_modulus * c23),
    )


def fastsim_ref(
    a: float,
    b: float,
    normal_load: float,
    mu: float,
    shear_modulus: float,
    c11: float,
    c22: float,
    c23: float,
    vx: float,
    vy: float,
    spin: float,
    nx: int,
    ny: int,
    weighted: bool = False,
    elliptic: bool = False,
) -> FastsimResult:
    """Plain-numpy twin of the kernels (``strip_march_nb``; vectorised over strips, marching
    along x); elliptic: the Hertz traction bound (else parabolic)."""
    l1, l2, l3 = flexibilities(a, b, shear_modulus, c11, c22, c23)
    if weighted:
        c = math.sqrt(a * b)
        den = math.sqrt(vx * vx + vy * vy + c * c * spin * spin)
        if den > 0.0:
            l1 = l2 = l3 = (abs(vx) * l1 + abs(vy) * l2 + c * abs(spin) * l3) / den
    dy = 2.0 * b / ny
    y = -b + (np.arange(ny) + 0.5) * dy
    h = a * np.sqrt(np.maximum(0.0, 1.0 - (y / b) ** 2))
    dx = 2.0 * h / nx
    xs = h[:, None] - (np.arange(nx)[None, :] + 0.5) * dx[:, None]
    if elliptic:  # the discrete sum of sqrt(h^2 - x^2)/a over the grid, element by element
        shape = np.sqrt(np.maximum(0.0, h[:, None] ** 2 - xs**2)) / a
        pn = shape * normal_load / float((shape * (dx * dy)[:, None]).sum())
    else:  # the strip sums of (h^2 - x^2)/a^2 in closed form (midpoint rule, nx panels)
        strip_pressure = 4.0 * h**3 / (3.0 * a * a) * (1.0 + 0.5 / nx**2)
        ps = normal_load / (strip_pressure.sum() * dy)
        pn = ps * (h[:, None] ** 2 - xs**2) / (a * a)
    px = np.zeros((ny, nx))
    py = np.zeros((ny, nx))
    adh = np.zeros((ny, nx), dtype=bool)
    cur_x = np.zeros(ny)
    cur_y = np.zeros(ny)
    xprev = h.copy()
    for i in range(nx):
        x = xs[:, i]
        step = xprev - x
        cur_x = cur_x - (vx / l1 - spin * y / l3) * step
        cur_y = cur_y - (vy / l2 + spin * 0.5 * (xprev + x) / l3) * step
        bound = mu * pn[:, i]
        t = np.hypot(cur_x, cur_y)
        slip = t > bound
        scale = np.where(slip, bound / np.where(slip, t, 1.0), 1.0)
        cur_x = cur_x * scale
        cur_y = cur_y * scale
        px[:, i] = cur_x
        py[:, i] = cur_y
        adh[:, i] = ~slip
        xprev = x
    da = (dx * dy)[:, None]
    ys = np.broadcast_to(y[:, None], (ny, nx)).copy()
    tx = float((px * da).sum())
    ty = float((py * da).sum())
    mz = float(((xs * py - ys * px) * da).sum())
    adhesion_fraction = float((adh * da).sum() / (2.0 * h * dy).sum())
    return FastsimResult(tx, ty, mz, adhesion_fraction, xs, ys, px, py, pn, adh)


def fastsim(
    semi_axis_a: float,
    semi_axis_b: float,
    normal_load: float,
    friction_coefficient: float,
    youngs_modulus: float,
    poisson_ratio: float,
    creepage_x: float,
    creepage_y: float,
    spin: float,
    grid: tuple[int, int] = (20, 20),
    flexibility: Flexibility = Flexibility.THREE,
    full: bool = False,
) -> FastsimResult:
    """FASTSIM on the Hertz ellipse, validated inputs, numba kernels.

    semi_axis_a, semi_axis_b  a (rolling direction), b (lateral) [m] > 0, a/b in [0.1, 10]
    normal_load               N [N] > 0
    friction_coefficient      mu [-] > 0
    youngs_modulus            E [Pa] > 0; poisson_ratio nu [-] in [0, 0.5)
    creepage_x, creepage_y    vx, vy [-]: (wheel - support material velocity) / V
    spin                      phi [1/m]: (wheel - support angular velocity about the normal)/V
    grid                      (nx elements per strip, ny strips), each >= 1
    full                      also return the grid, tractions, pressure and adhesion map
    """
    a = require_positive("semi_axis_a", semi_axis_a)
    b = require_positive("semi_axis_b", semi_axis_b)
    n = require_positive("normal_load", normal_load)
    mu = require_positive("friction_coefficient", friction_coefficient)
    e = require_positive("youngs_modulus", youngs_modulus)
    nu = require_finite("poisson_ratio", poisson_ratio)
    if not (0.0 <= nu < 0.5):
        raise ContactInputError(f"poisson_ratio must lie in [0, 0.5), got {poisson_ratio!r}")
    vx = require_finite("creepage_x", creepage_x)
    vy = require_finite("creepage_y", creepage_y)
    sp = require_finite("spin", spin)
    nx, ny = (int(grid[0]), int(grid[1]))
    if nx < 1 or ny < 1:
        raise ContactInputError(f"grid must be two integers >= 1, got {grid!r}")
    flex = Flexibility(flexibility)
    c11, c22, c23, _ = kalker_coefficients(a / b, nu)
    g = e / (2.0 * (1.0 + nu))
    weighted = flex is Flexibility.WEIGHTED
    if not full:
        tx, ty, mz, adh = fastsim_forces_nb(
            a, b, n, mu, g, c11, c22, c23, vx, vy, sp, nx, ny, weighted
        )
        return FastsimResult(float(tx), float(ty), float(mz), float(adh))
    shape = (ny, nx)
    xs, ys, px, py, pn = (np.empty(shape) for _ in range(5))
    adh_map = np.empty(shape, dtype=np.bool_)
    tx, ty, mz, adh = fastsim_full_nb(
        a, b, n, mu, g, c11, c22, c23, vx, vy, sp, nx, ny, weighted, xs, ys, px, py, pn, adh_map
    )
    return FastsimResult(float(tx), float(ty), float(mz), float(adh), xs, ys, px, py, pn, adh_map)
