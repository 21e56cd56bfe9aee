"""FaStrip: strip theory in each strip's adhesion zone, FASTSIM in its slip zone.

Sources. M. Sh. Sichani, R. Enblom, M. Berg, "An alternative to FASTSIM for tangential solution
of the wheel-rail contact", Vehicle System Dynamics 54 (2016) 748-764 (the idea: Kalker's strip
theory amended with Kalker's linear coefficients for any ellipse, and a numerical part for
spin); J. J. Kalker, "A strip theory for rolling with slip and spin", Proc. KNAW B70 (1967)
(the strip solution). The paper's own equations were not at hand; the method as written here
follows the published description and E. A. H. Vollebregt's open CONTACT ("Modified FaStrip",
its user guide and solver, read for the method, not copied), with this module's own choices
marked below. How far it lands from Kalker's exact theory is measured, not assumed
(``wheelset_mj.analysis.creep_laws``, the report, the tests).

Frames and signs as ``contact_plugin.mechanics.fastsim``: contact frame x rolling direction
(material enters at the leading edge x = +h), y lateral, z normal; forces ON THE WHEEL;
creepages vx, vy [-] and spin phi [1/m] are (wheel - support material velocity) / V, so the
rigid slip at (x, y) is (vx - phi y, vy + phi x).

The strip solution. Strip j at y_j has half-length h_j = a sqrt(1 - y_j^2/b^2) and the Hertz
pressure p(x) = p0 sqrt(h_j^2 - x^2) / a, p0 = 3N / (2 pi a b): the same p0/a in every strip,
so the 2-D (Carter) solution has the same slip length 2d in every strip (Haines-Ollerton).
With the normalised rigid slip of the strip (hats; signs such that tractions follow them)

    xi_j = kx (vx - phi y_j),   eta = ky vy,   phi^ = ks phi  (the coefficient of x/a),
    kx = -2 G C11 / (pi^2 mu p0),   ky = -2 G C22 / (pi^2 mu p0),
    ks = -3 G c C23 / (2 pi mu p0),   c = sqrt(a b),

the traction in the adhesion zone x > 2d - h_j (leading edge) is the Hertz term minus a
shifted, shrunk one (centre d, half-length h_j - d):

    q_x = mu p0 / a (kappa S_h(x) - kappa S_d(x)),
    q_y = mu p0 / a (lambda S_h(x) - (lambda - phi^) S_d(x)),
    S_h = sqrt(h_j^2 - x^2),   S_d = sqrt((h_j - d)^2 - (x - d)^2),

whose x-gradients of displacement are constant in x and linear in x (rigid slip vx - phi y_j
and vy + phi x) when kappa d = a xi_j and (lambda - phi^) d = a eta; with (kappa, lambda) a
unit vector (full slip at the trailing end) this gives delta = d / a from

    delta^2 = xi_j^2 + (eta + phi^ delta)^2
    delta = (eta phi^ + sqrt(eta^2 + (1 - phi^2) xi_j^2)) / (1 - phi^2),

valid for |phi^| < 1; for |phi^| >= 1 or d >= h_j the strip has no adhesion zone. The
coefficients kx, ky, ks are the amendment "for any ellipse": with them the strip tractions
integrate, at small creepage, to Kalker's linear theory: Tx = -G a b C11 vx exactly, and
Ty = -G a b C22 vy - G c^3 C23 phi exactly (proof: integrate S_h - S_d over x to first order in
d, then over y). This module's own choices: (i) the longitudinal part of the spin slip, -phi y,
is normalised with C11 like vx (CONTACT uses the C23 factor for it); with C11 the small-spin
moment is Mz = -G C11 a b^3 phi / 4, 0.87 x Kalker's -G c^4 C33 phi at a = b, nu = 0.25
(with C23, 0.73);
(ii) strip tractions are cell averages over each element (closed-form integrals of S_h and S_d),
so the strip part has no midpoint-rule error in x (the trailing end of S_d is a square-root
edge where midpoint sums converge like nx^(-1/2)); (iii) they are capped at the cell's
traction bound mu p.

The numerical part. FASTSIM's march (Kalker 1982's three flexibilities' slopes, the Hertz
pressure as traction bound) with one change of this module, (v): where the trial traction t
exceeds the bound it is not scaled radially but projected along the slip of maximum
dissipation (``dissipative_step``: p_i = t_i m L_i / (1 + m L_i), |p| = g, p opposite to the
slip L (p - t)), which equals FASTSIM's radial scaling when L1 = L2 and tends to the rigid
slip's direction in gross sliding, where FASTSIM's stays along (vx/L1, vy/L2) (measured: combined
vx, vy at twice the saturation creepage, a/b = 0.5, the error against the exact theory fell from
10.4 % to 0.7 % of mu N; in pure spin it rose from 3.1 to 4.1 %). The march marches every strip
from the leading edge and gives the direction of the traction in the
strip's slip zone x < 2d - h_j (all of a strip with d >= h_j), where the traction is put on
the bound mu p (cell average): the strip theory says where the strip slips, FASTSIM which way
under spin (this module's choice (iv); CONTACT keeps FASTSIM's tractions there, which near
the trailing edge lie below the bound: that lost 2.3 % of mu N on a pure creep case). In the
adhesion zone the strip solution replaces FASTSIM's tractions. Where |phi^| >= 1 the strip
theory has no solution and FASTSIM's tractions are kept. FASTSIM's own march state is never
changed by the replacement.

Discretisation as FASTSIM: ny strips of width 2b/ny, nx elements of length 2h_j/nx per strip.
Pressure and traction bound are cell averages of the Hertz pressure everywhere (FASTSIM's march
included), with p0 divided by 1 + 1/(2 ny^2) (``peak_pressure``: the midpoint rule over the
strips overestimates their total load by that factor), so the discrete load is exactly N and
full slip gives exactly mu N; the creepages are normalised with the same p0, which leaves the
small-creepage limit unchanged (it does not depend on p0). A cell's integral of an ellipse
sqrt(R^2 - u^2) is (u r at its ends, r = sqrt(R^2 - u^2), plus R^2 times the angle between its
ends' directions (u, r)) / 2, the angle as one arc-tangent of the two directions' cross and dot
products (``ellipse_cell``, ``upper_angle``: branch-free, so the cells of a column vectorise
over the strips), each boundary's u and r computed once and shared by its two cells; the Hertz
cell averages are S_h = h_j w_i with w_i the cell averages of sqrt(1 - t^2) over the same cells
of [-1, 1] (the strip's ellipse is h_j^2 times the unit one, the cell length h_j times), one
w_i per element column i for all strips. ``fastrip_nb`` is the kernel (optional
element output), ``fastrip_forces_nb`` the forces-only entry the creep-law dispatch calls,
``fastrip_ref`` the readable twin.
"""

from __future__ import annotations

import math

import numpy as np

from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.fastsim import (
    FastsimResult,
    _flex,
    flexibilities,
    strip_geometry,
    trial_step,
)
from contact_plugin.mechanics.fastsim_scratch import SCRATCH, stack_empty_2d, stack_vector

PROJECTION_STEPS = 2  # Newton steps of dissipative_step's projection (module docstring)

__all__ = [
    "ATAN_TERMS",
    "PROJECTION_STEPS",
    "dissipative_step",
    "ellipse_cell",
    "fastrip_forces_nb",
    "fastrip_nb",
    "fastrip_ref",
    "peak_pressure",
    "strip_slip_length",
    "upper_angle",
]


ATAN_TERMS = 11  # terms of atan's Taylor series on |r| <= tan(pi/16) (``upper_angle``)
_TAN_PI_16 = math.tan(math.pi / 16.0)  # the fold's thresholds and centre
_TAN_PI_8 = math.tan(math.pi / 8.0)
_TAN_3PI_16 = math.tan(3.0 * math.pi / 16.0)
_ATAN_TAN_PI_8 = math.atan(_TAN_PI_8)  # pi/8 to rounding: the fold's own centre
# (-1)^k / (2k + 1), k = 0 .. ATAN_TERMS - 1: atan r = r sum_k A_k (r^2)^k
_A0, _A1, _A2, _A3, _A4, _A5, _A6, _A7, _A8, _A9, _A10 = (
    (-1.0) ** k / (2 * k + 1) for k in range(ATAN_TERMS)
)


@njit(cache=True, inline="always", error_model="numpy")
def upper_angle(s: float, c: float) -> float:
    """The angle [rad] in [0, pi] of the direction (c, s) with s >= 0 (math.atan2(s, c) in the
    upper half plane; 0 for (0, 0)), without branches or a call to libm, so that a loop over
    the strips vectorises (libm's atan2 was most of FaStrip's time per adhesive cell).
    t = min(s, |c|) / max(s, |c|) in [0, 1] is moved to the nearest of the centres
    t_k = tan(k pi/8), k = 0, 1, 2, by atan t = atan t_k + atan r, r = (t - t_k)/(1 + t t_k),
    |r| <= tan(pi/16); atan r is the ``ATAN_TERMS`` terms of sum_k (-1)^k r^(2k+1) / (2k+1)
    (truncation below 1e-17 r; by Estrin's scheme, a shorter chain than Horner's); then
    pi/2 - atan t where s > |c| and pi minus the angle where c < 0. Within a few units in the
    last place of math.atan2 (tested)."""
    ac = abs(c)
    big = max(s, ac)
    small = min(s, ac)
    upper = small > _TAN_3PI_16 * big  # t = small / big above tan(3 pi/16)
    middle = small > _TAN_PI_16 * big
    centre = 1.0 if upper else (_TAN_PI_8 if middle else 0.0)
    base = 0.25 * math.pi if upper else (_ATAN_TAN_PI_8 if middle else 0.0)
    # r = (t - t_k) / (1 + t t_k) with one division (1 for (0, 0): r = 0)
    r = (small - centre * big) / (big + centre * small if big > 0.0 else 1.0)
    z = r * r  # the series in z by Estrin's scheme (pairs, then powers z^2, z^4, z^8)
    z2 = z * z
    z4 = z2 * z2
    p = (_A0 + _A1 * z) + z2 * (_A2 + _A3 * z) + z4 * ((_A4 + _A5 * z) + z2 * (_A6 + _A7 * z))
    p += z4 * z4 * ((_A8 + _A9 * z) + z2 * _A10)
    angle = base + r * p
    angle = 0.5 * math.pi - angle if s > ac else angle
    return math.pi - angle if c < 0.0 else angle


@njit(cache=True, inline="always", error_model="numpy")
def ellipse_cell(u_a: float, r_a: float, u_b: float, r_b: float, radius: float) -> float:
    """The integral [m^2] of sqrt(R^2 - u^2) du from u_b to u_a (-R <= u_b <= u_a <= R,
    r = sqrt((R - u)(R + u)) given at both ends): (u_a r_a - u_b r_b + R^2 (theta_a -
    theta_b)) / 2 with theta = atan2(u, r), the difference of angles as one angle,
    atan2(u_a r_b - u_b r_a, r_a r_b + u_a u_b) (``upper_angle``): no cancellation of two
    large angles, one arc-tangent per cell boundary pair, no branch."""
    dtheta = upper_angle(max(0.0, u_a * r_b - u_b * r_a), r_a * r_b + u_a * u_b)
    return 0.5 * ((u_a * r_a - u_b * r_b) + radius * radius * dtheta)


@njit(cache=True)
def dissipative_step(
    px: float,
    py: float,
    slope_x: float,
    ky: float,
    ks: float,
    xprev: float,
    x: float,
    bound: float,
    l1: float,
    l2: float,
) -> tuple[float, float, bool]:
    """One step of FASTSIM's march (``fastsim.strip_march_nb``) with the slip direction of maximum
    dissipation: where the trial traction t exceeds the bound g, the traction is
    p_i = t_i m L_i / (1 + m L_i) with m > 0 such that |p| = g, so that p is opposite to the
    slip L (p - t) (elastic law u_i = L_i p_i, L1 along x, L2 along y; the spin's share of the
    rigid slip is what FASTSIM's slopes already carry). With L1 = L2 this is FASTSIM's radial
    scaling; in gross sliding p tends to the rigid slip's direction, where FASTSIM's stays
    along (vx / L1, vy / L2). m: ``PROJECTION_STEPS`` Newton steps on |p(m)| = g from the
    isotropic answer m L = g / (t - g), then |p| = g set exactly (the direction is within
    5e-6 rad of the converged one for L2/L1 in [0.7, 1.4]; tested)."""
    tx, ty = trial_step(px, py, slope_x, ky, ks, xprev, x)
    t2 = tx * tx + ty * ty
    if t2 <= bound * bound:
        return tx, ty, True
    if not (bound > 0.0):
        return 0.0, 0.0, False
    # Written so that no division waits for a square root (the march is a chain of these).
    # The isotropic answer m L = g / (t - g) = g (t + g) / (t^2 - g^2), L = sqrt(L1 L2):
    m = (math.sqrt(t2) + bound) * (bound / ((t2 - bound * bound) * math.sqrt(l1 * l2)))
    for _ in range(PROJECTION_STEPS):  # Newton on |p(m)| = g
        # with ax = 1 + m L1, ay = 1 + m L2: (qx, qy) = p(m) ax ay, q = |p| ax ay, and
        # (|p| - g) / (d|p|/dm) = (q - g ax ay) q ax ay m / (qx^2 ay + qy^2 ax)
        ml1 = m * l1
        ml2 = m * l2
        ax = 1.0 + ml1
        ay = 1.0 + ml2
        axy = ax * ay
        qx = tx * ml1 * ay
        qy = ty * ml2 * ax
        c = axy * m / (qx * qx * ay + qy * qy * ax)
        q = math.sqrt(qx * qx + qy * qy)
        m_new = m - (q - bound * axy) * (q * c)
        m = m_new if m_new > 0.0 else 0.5 * m
    qx = tx * l1 * (1.0 + m * l2)  # along p(m)
    qy = ty * l2 * (1.0 + m * l1)
    q2 = qx * qx + qy * qy
    s = math.sqrt(q2) * (bound / q2)  # g / |q|
    return qx * s, qy * s, False


@njit(cache=True, inline="always", error_model="numpy")
def _dissipative_lane(
    tx: float, ty: float, bound: float, l1: float, l2: float, sqrt_l1l2: float
) -> tuple[float, float, float]:
    """``dissipative_step`` after its trial step, without branches (for SIMD over the strips):
    the trial traction (tx, ty) [Pa] where it adheres, else its projection onto |p| = bound
    (0 where bound <= 0); (px, py, 1 if adhesive else 0). Every lane computes the projection,
    the select keeps the trial where it adheres; the arithmetic is dissipative_step's, in its
    order."""
    t2 = tx * tx + ty * ty
    g2 = bound * bound
    m = (math.sqrt(t2) + bound) * (bound / ((t2 - g2) * sqrt_l1l2))
    for _ in range(PROJECTION_STEPS):
        ml1 = m * l1
        ml2 = m * l2
        ax = 1.0 + ml1
        ay = 1.0 + ml2
        axy = ax * ay
        qx = tx * ml1 * ay
        qy = ty * ml2 * ax
        c = axy * m / (qx * qx * ay + qy * qy * ax)
        q = math.sqrt(qx * qx + qy * qy)
        m_new = m - (q - bound * axy) * (q * c)
        m = m_new if m_new > 0.0 else 0.5 * m
    qx = tx * l1 * (1.0 + m * l2)
    qy = ty * l2 * (1.0 + m * l1)
    q2 = qx * qx + qy * qy
    sc = math.sqrt(q2) * (bound / q2)
    adhesive = t2 <= g2
    positive = bound > 0.0
    px = tx if adhesive else (qx * sc if positive else 0.0)
    py = ty if adhesive else (qy * sc if positive else 0.0)
    return px, py, 1.0 if adhesive else 0.0


@njit(cache=True)
def peak_pressure(a: float, b: float, normal_load: float, ny: int) -> float:
    """p0 [Pa] of the discrete Hertz pressure: 3N / (2 pi a b) divided by 1 + 1/(2 ny^2), the
    midpoint rule's excess on the strips' loads (the integral of h(y)^2 over y is quadratic),
    so that the cell averages sum to exactly N and full slip to exactly mu N."""
    return 1.5 * normal_load / (math.pi * a * b) / (1.0 + 0.5 / (ny * ny))


@njit(cache=True, inline="always", error_model="numpy")
def _on_bound(px: float, py: float, kappa: float, lam: float, cap: float) -> tuple[float, float]:
    """The traction of magnitude cap [Pa] along (px, py) (FASTSIM's), or along the strip
    solution's slip direction (kappa, lambda) where FASTSIM's traction is zero (zero where
    both are); without branches, for SIMD over the strips."""
    t = math.sqrt(px * px + py * py)
    u = math.sqrt(kappa * kappa + lam * lam)
    along = t > 0.0
    norm = t if along else (u if u > 0.0 else math.inf)
    return cap * (px if along else kappa) / norm, cap * (py if along else lam) / norm


@njit(cache=True)
def strip_slip_length(xi_j: float, eta: float, phi_hat: float) -> float:
    """delta = d / a [-] of the strip solution (module docstring) from the strip's normalised
    creepages; inf where the strip theory has no adhesion zone (|phi^| >= 1)."""
    one_minus = 1.0 - phi_hat * phi_hat
    if one_minus <= 1e-12:
        return math.inf
    return (eta * phi_hat + math.sqrt(eta * eta + one_minus * xi_j * xi_j)) / one_minus


@njit(cache=True, inline="always")
def _strip(
    a: float,
    b: float,
    dy: float,
    j: int,
    nx: int,
    kx: float,
    vx: float,
    spin: float,
    eta: float,
    phi_hat: float,
) -> tuple[float, float, float, bool, float, float, float, float, float]:
    """Strip j's constants: (y_j [m], h_j [m], element length [m], whether the strip theory
    holds, start of the adhesion zone [m] (inf: none), d [m], kappa, lambda [-], the radius
    h_j - d of S_d [m] (0 where the strip has no adhesion zone))."""
    y, h, dx = strip_geometry(a, b, dy, j, nx)
    xi_j = kx * (vx - spin * y)
    delta = strip_slip_length(xi_j, eta, phi_hat)
    d = delta * a
    has_stick = d < h
    kappa = 0.0
    lam = 0.0
    if has_stick and delta > 0.0:
        kappa = xi_j / delta
        lam = (eta + phi_hat * delta) / delta
    stick_from = 2.0 * d - h if has_stick else math.inf  # the adhesion zone is x > stick_from
    return y, h, dx, delta < math.inf, stick_from, d, kappa, lam, h - d if has_stick else 0.0


@njit(cache=True, error_model="numpy")
def fastrip_nb(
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
    x_out: np.ndarray,
    y_out: np.ndarray,
    px_out: np.ndarray,
    py_out: np.ndarray,
    pn_out: np.ndarray,
    adh_out: np.ndarray,
) -> tuple[float, float, float, float]:
    """FaStrip (module docstring): (Tx [N], Ty [N], Mz [N m], adhesion fraction [-]).

    a, b [m] semi-axes (x, y); normal_load N [N]; mu [-]; shear_modulus G [Pa]; c11, c22, c23
    Kalker's coefficients at a/b; vx, vy [-], spin [1/m]; nx elements per strip, ny strips.
    When the output arrays are (ny, nx) they receive every element's centre x, y [m],
    traction px, py and pressure pn [Pa] and adhesion flag (1 adhesion); pass (0, 0) arrays
    for forces only. Not validated (the caller's job); N <= 0 gives zeros. Allocation-free.

    Layout (as ``fastsim.strip_march_nb``): the strips are marched side by side in blocks of
    ``SCRATCH``, the march along x outside, their state in stack vectors. Per column: the
    Hertz weight w_i once for all strips (S_h = h_j w_i, module docstring); FASTSIM's trial
    step over the strips of the block (vectorised), and only where one of them exceeds its
    bound, the projection (``_dissipative_lane``, branch-free, vectorised); S_d's cell
    averages over the strips (``ellipse_cell``, branch-free, vectorised: zero where a strip
    has no adhesion zone); then the strip solution strip by strip.
    """
    if not (normal_load > 0.0):
        return 0.0, 0.0, 0.0, 0.0
    store = x_out.shape[0] == ny and x_out.shape[1] == nx
    p0 = peak_pressure(a, b, normal_load, ny)
    c = math.sqrt(a * b)
    mu_p0 = mu * p0
    mu_p0_a = mu_p0 / a
    kx = -2.0 * shear_modulus * c11 / (math.pi * math.pi * mu_p0)
    eta = -2.0 * shear_modulus * c22 * vy / (math.pi * math.pi * mu_p0)
    phi_hat = -3.0 * shear_modulus * c * c23 * spin / (2.0 * math.pi * mu_p0)
    l1, l2, l3 = _flex(a, b, shear_modulus, c11, c22, c23, vx, vy, spin, False)
    sqrt_l1l2 = math.sqrt(l1 * l2)
    kx_fs, ky, ks = vx / l1, vy / l2, spin / l3  # FASTSIM's slopes
    dy = 2.0 * b / ny
    inv_nx = 1.0 / nx
    half_nx = 0.5 * nx  # 1 / the element length of the unit half-length
    ys = stack_vector()  # strip constants (``_strip``)
    hs = stack_vector()
    dxs = stack_vector()
    inv_dxs = stack_vector()  # 1 / the element length [1/m]
    valid = stack_vector()  # 1 where the strip theory holds
    stick_from = stack_vector()
    ds = stack_vector()
    kappas = stack_vector()
    lams = stack_vector()
    radii = stack_vector()  # S_d's radius h_j - d, 0 without an adhesion zone
    u_d = stack_vector()  # S_d's u = x - d and sqrt(R^2 - u^2) at the cell's leading boundary
    r_d = stack_vector()
    s_d = stack_vector()  # S_d's cell average at the current element [m]
    slope = stack_vector()  # FASTSIM's x-slope of the strip [Pa/m]
    pn = stack_vector()  # p0 h_j / a: times w_i, the cell-averaged pressure [Pa]
    bounds = stack_vector()  # mu pn w_i at the current element [Pa]
    px = stack_vector()  # FASTSIM's march state [Pa]
    py = stack_vector()
    xs = stack_vector()  # the current element's centre x [m]
    adh_fs = stack_vector()  # 1 where FASTSIM's march adheres at the current element
    fr_x = stack_vector()  # FaStrip's traction at the current element [Pa]
    fr_y = stack_vector()
    adh = stack_vector()  # 1 where FaStrip adheres at the current element
    flags = stack_vector()  # 1: the strip solution is clipped, 2: turned onto the bound
    sum_x = stack_vector()  # per-strip sums of qx, qy, x qy - y qx [Pa, Pa m], adhesive cells
    sum_y = stack_vector()
    sum_m = stack_vector()
    sum_a = stack_vector()
    fx = 0.0
    fy = 0.0
    mz = 0.0
    area = 0.0
    area_adh = 0.0
    for j0 in range(0, ny, SCRATCH):
        m = min(SCRATCH, ny - j0)
        for k in range(m):
            y, h, dx, ok, start, d, kappa, lam, radius = _strip(
                a, b, dy, j0 + k, nx, kx, vx, spin, eta, phi_hat
            )
            ys[k] = y
            hs[k] = h
            dxs[k] = dx
            inv_dxs[k] = 1.0 / dx
            valid[k] = 1.0 if ok else 0.0
            stick_from[k] = start
            ds[k] = d
            kappas[k] = kappa
            lams[k] = lam
            radii[k] = radius
            u_d[k] = radius  # the leading edge x = h_j: u = h_j - d = R, sqrt(R^2 - u^2) = 0
            r_d[k] = 0.0
            s_d[k] = 0.0
            slope[k] = kx_fs - ks * y
            pn[k] = p0 * h / a
            px[k] = 0.0
            py[k] = 0.0
            xs[k] = h
            sum_x[k] = 0.0
            sum_y[k] = 0.0
            sum_m[k] = 0.0
            sum_a[k] = 0.0
            area += 2.0 * h * dy
        u_w = 1.0  # the unit ellipse's u and sqrt(1 - u^2) at the cell's leading boundary
        r_w = 0.0
        for i in range(nx):
            # t = x / h at the trailing boundary, exactly odd in i about nx / 2 (so are w_i)
            u = (nx - 2 * (i + 1)) * inv_nx
            r = math.sqrt((1.0 - u) * (1.0 + u))
            w = ellipse_cell(u_w, r_w, u, r, 1.0) * half_nx  # the cell average of sqrt(1 - t^2)
            u_w = u
            r_w = r
            off = i + 0.5
            slipping = 0
            sticking = 0
            for k in range(m):  # FASTSIM's trial step, vectorised over the strips
                x = hs[k] - off * dxs[k]
                tx, ty = trial_step(px[k], py[k], slope[k], ky, ks, xs[k], x)
                bound = mu * (pn[k] * w)
                adhesive = tx * tx + ty * ty <= bound * bound
                px[k] = tx
                py[k] = ty
                xs[k] = x
                bounds[k] = bound
                adh_fs[k] = 1.0 if adhesive else 0.0
                slipping += 0 if adhesive else 1
                sticking += 1 if x > stick_from[k] else 0
            if slipping > 0:
                for k in range(m):  # the projection where the trial slips, vectorised
                    qx, qy, _ = _dissipative_lane(px[k], py[k], bounds[k], l1, l2, sqrt_l1l2)
                    px[k] = qx
                    py[k] = qy
            # S_d's cell averages, vectorised; a strip's adhesion zone x > stick_from is its
            # leading part, so once no strip of the block is in it, none is further on
            for k in range(m if sticking > 0 else 0):
                radius = radii[k]
                u = min(max(hs[k] - (i + 1) * dxs[k] - ds[k], -radius), radius)
                r = math.sqrt((radius - u) * (radius + u))
                s_d[k] = ellipse_cell(u_d[k], r_d[k], u, r, radius) * inv_dxs[k]
                u_d[k] = u
                r_d[k] = r
            clipped = 0
            turned = 0
            for k in range(m):  # the strip solution, vectorised over the strips
                # x > stick_from only where the strip theory holds and the strip has an
                # adhesion zone (stick_from is inf elsewhere): there the strip solution
                s_h = hs[k] * w
                lam = lams[k]
                zone = xs[k] > stick_from[k]
                sx = mu_p0_a * kappas[k] * (s_h - s_d[k])
                sy = mu_p0_a * (lam * s_h - (lam - phi_hat) * s_d[k])
                bound = bounds[k]
                clip = zone & (sx * sx + sy * sy > bound * bound)
                # the strip's slip zone: on the bound in FASTSIM's direction, where the march
                # adhered (a slipping march step is on the bound already)
                turn = (valid[k] > 0.0) & (not zone) & (adh_fs[k] > 0.0)
                fr_x[k] = sx if zone else px[k]
                fr_y[k] = sy if zone else py[k]
                adh[k] = 1.0 if zone else (0.0 if valid[k] > 0.0 else adh_fs[k])
                flags[k] = 1.0 if clip else (2.0 if turn else 0.0)
                clipped += 1 if clip else 0
                turned += 1 if turn else 0
            if clipped > 0:
                for k in range(m):  # the strip solution onto the bound where above it
                    sx = fr_x[k]
                    sy = fr_y[k]
                    sc = bounds[k] / math.sqrt(sx * sx + sy * sy)
                    fr_x[k] = sx * sc if flags[k] == 1.0 else sx
                    fr_y[k] = sy * sc if flags[k] == 1.0 else sy
            if turned > 0:
                for k in range(m):
                    ox, oy = _on_bound(fr_x[k], fr_y[k], kappas[k], lams[k], bounds[k])
                    fr_x[k] = ox if flags[k] == 2.0 else fr_x[k]
                    fr_y[k] = oy if flags[k] == 2.0 else fr_y[k]
            for k in range(m):  # the strips' sums, vectorised
                x = xs[k]
                sum_x[k] += fr_x[k]
                sum_y[k] += fr_y[k]
                sum_m[k] += x * fr_y[k] - ys[k] * fr_x[k]
                sum_a[k] += adh[k]
            if store:
                for k in range(m):
                    j = j0 + k
                    x_out[j, i] = xs[k]
                    y_out[j, i] = ys[k]
                    px_out[j, i] = fr_x[k]
                    py_out[j, i] = fr_y[k]
                    pn_out[j, i] = pn[k] * w
                    adh_out[j, i] = adh[k]
        for k in range(m):
            da = dxs[k] * dy
            fx += sum_x[k] * da
            fy += sum_y[k] * da
            mz += sum_m[k] * da
            area_adh += sum_a[k] * da
    return fx, fy, mz, area_adh / area


@njit(cache=True)
def fastrip_forces_nb(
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
) -> tuple[float, float, float, float]:
    """``fastrip_nb``'s forces only (no element output): (Tx [N], Ty [N], Mz [N m], adhesion
    fraction [-])."""
    none = stack_empty_2d()
    return fastrip_nb(
        a, b, normal_load, mu, shear_modulus, c11, c22, c23, vx, vy, spin, nx, ny,
        none, none, none, none, none, none,
    )  # fmt: skip


def _cell_average_ellipse(
    xl: np.ndarray, xr: np.ndarray, radius: float, centre: float
) -> np.ndarray:
    """Mean of sqrt(max(0, R^2 - (x - centre)^2)) over each cell [xl, xr] (closed form)."""
    if radius <= 0.0:
        return np.zeros_like(xl)

    def primitive(x: np.ndarray) -> np.ndarray:
        u = np.clip(x - centre, -radius, radius)
        root = np.sqrt((radius - u) * (radius + u))
        return 0.5 * (u * root + radius**2 * np.arctan2(u, root))

    return (primitive(xr) - primitive(xl)) / (xr - xl)


def _dissipative_projection(
    tx: float, ty: float, bound: float, l1: float, l2: float
) -> tuple[float, float]:
    """``dissipative_step``'s projection of the trial traction (tx, ty) [Pa] onto |p| = bound:
    p_i = t_i m L_i / (1 + m L_i), m from ``PROJECTION_STEPS`` Newton steps on |p(m)| = g."""
    if not bound > 0.0:
        return 0.0, 0.0

    def shrunk(m: float) -> tuple[float, float]:
        return tx * m * l1 / (1 + m * l1), ty * m * l2 / (1 + m * l2)

    m = bound / (math.hypot(tx, ty) - bound) / math.sqrt(l1 * l2)
    for _ in range(PROJECTION_STEPS):
        qx, qy = shrunk(m)
        q = math.hypot(qx, qy)
        slope = (qx**2 / (1 + m * l1) + qy**2 / (1 + m * l2)) / (q * m)  # d|p|/dm
        m = max(m - (q - bound) / slope, 0.0) or 0.5 * m
    qx, qy = shrunk(m)
    q = math.hypot(qx, qy)
    return qx * bound / q, qy * bound / q


def fastrip_ref(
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
) -> FastsimResult:
    """Readable twin of ``fastrip_nb``: numpy arrays (ny, nx); FASTSIM's march along x
    vectorised over the strips, then each strip's adhesion and slip zones from the strip
    solution; the forces and the element maps."""
    l1, l2, l3 = flexibilities(a, b, shear_modulus, c11, c22, c23)
    p0 = peak_pressure(a, b, normal_load, ny)
    c = math.sqrt(a * b)
    dy = 2.0 * b / ny
    y = -b + (np.arange(ny) + 0.5) * dy
    h = a * np.sqrt(np.maximum(0.0, 1.0 - (y / b) ** 2))
    dx = 2.0 * h / nx
    edges = h[:, None] - np.arange(nx + 1)[None, :] * dx[:, None]  # leading edge first
    xs = 0.5 * (edges[:, :-1] + edges[:, 1:])
    ys = np.broadcast_to(y[:, None], (ny, nx)).copy()
    s_h = np.vstack(
        [_cell_average_ellipse(edges[j, 1:], edges[j, :-1], h[j], 0.0) for j in range(ny)]
    )
    pn = p0 * s_h / a
    bound = mu * pn
    # FASTSIM's march (three flexibilities' slopes) on this bound, the slip direction of
    # maximum dissipation (``dissipative_step``): its tractions and slip directions
    fs_x, fs_y, fs_adh = np.zeros((ny, nx)), np.zeros((ny, nx)), np.zeros((ny, nx), dtype=bool)
    cur_x, cur_y, xprev = np.zeros(ny), np.zeros(ny), h.copy()
    for i in range(nx):
        step = xprev - xs[:, i]
        trial_x = cur_x - (vx / l1 - spin * y / l3) * step
        trial_y = cur_y - (vy / l2 + spin * 0.5 * (xprev + xs[:, i]) / l3) * step
        slip = np.hypot(trial_x, trial_y) > bound[:, i]
        cur_x, cur_y = trial_x.copy(), trial_y.copy()
        for k in np.flatnonzero(slip):
            cur_x[k], cur_y[k] = _dissipative_projection(
                trial_x[k], trial_y[k], bound[k, i], l1, l2
            )
        fs_x[:, i], fs_y[:, i], fs_adh[:, i] = cur_x, cur_y, ~slip
        xprev = xs[:, i]
    px, py, adh = fs_x.copy(), fs_y.copy(), fs_adh.copy()
    mu_p0 = mu * p0
    eta = -2.0 * shear_modulus * c22 * vy / (math.pi**2 * mu_p0)
    phi_hat = -3.0 * shear_modulus * c * c23 * spin / (2.0 * math.pi * mu_p0)
    for j in range(ny):
        xi_j = -2.0 * shear_modulus * c11 * (vx - spin * y[j]) / (math.pi**2 * mu_p0)
        if 1.0 - phi_hat**2 <= 1e-12:
            continue  # no strip solution: FASTSIM's tractions stay
        delta = (eta * phi_hat + math.sqrt(eta**2 + (1.0 - phi_hat**2) * xi_j**2)) / (
            1.0 - phi_hat**2
        )
        d = delta * a
        has_stick = d < h[j]
        kappa, lam = (xi_j / delta, (eta + phi_hat * delta) / delta) if delta > 0 else (0.0, 0.0)
        stick = (xs[j] > 2.0 * d - h[j]) & has_stick
        if has_stick:
            s_d = _cell_average_ellipse(edges[j, 1:], edges[j, :-1], h[j] - d, d)
            qx = mu_p0 / a * kappa * (s_h[j] - s_d)
            qy = mu_p0 / a * (lam * s_h[j] - (lam - phi_hat) * s_d)
            q = np.hypot(qx, qy)
            over = q > bound[j]
            shrink = np.where(over, bound[j] / np.where(over, q, 1.0), 1.0)
            qx, qy = qx * shrink, qy * shrink
        else:
            qx = qy = np.zeros(nx)
        # the slip zone: on the bound along FASTSIM's traction, else along (kappa, lambda)
        t = np.hypot(fs_x[j], fs_y[j])
        u = math.hypot(kappa, lam)
        ux = np.where(t > 0, fs_x[j] / np.where(t > 0, t, 1.0), kappa / u if u > 0 else 0.0)
        uy = np.where(t > 0, fs_y[j] / np.where(t > 0, t, 1.0), lam / u if u > 0 else 0.0)
        px[j] = np.where(stick, qx, bound[j] * ux)
        py[j] = np.where(stick, qy, bound[j] * uy)
        adh[j] = stick
    da = (dx * dy)[:, None]
    tx = float((px * da).sum())
    ty = float((py * da).sum())
    mz = float(((xs * py - ys * px) * da).sum())
    adhesion_fraction = float((adh * da).sum() / (2.0 * h * dy).sum())
    return FastsimResult(tx, ty, mz, adhesion_fraction, xs, ys, px, py, pn, adh)
