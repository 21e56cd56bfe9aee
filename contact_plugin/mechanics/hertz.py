"""Hertz's elliptical contact: relative curvatures, semi-axes, pressure, approach, N(delta).

Geometry (contact frame: x rolling direction, y lateral, z the common normal). Near the contact
the gap between the undeformed surfaces is ``h = A x^2 + B y^2`` with

    A = (k_wheel_x + k_support_x) / 2,     B = (k_wheel_y + k_support_y) / 2,

the k's being the principal normal curvatures of the two surfaces [1/m], positive when convex.
At the paper's nominal contact (dicone on a crowned rail or roller, section 8.3):

- wheel, rolling direction: ``k_wheel_x = cos(gamma0) / r0`` (Meusnier's theorem: the circle
  of radius r0 through the contact point has curvature 1/r0 and its principal normal, towards
  the axle, makes the angle gamma0 with the surface normal, so the normal curvature is
  cos(gamma0)/r0; ``meusnier=False`` gives the paper's plain 1/r0, 0.06 % larger for
  gamma0 = 0.035);
- wheel, lateral: ``k_wheel_y = 0`` (a cone has a straight generatrix);
- support, rolling direction: ``k_support_x = 1 / r_r`` (0 on track: a rail is a roller of
  infinite radius);
- support, lateral: ``k_support_y = 1 / R_R`` (rail head / roller crown radius).

Hertz's solution (K. L. Johnson, *Contact Mechanics*, CUP 1985, section 4.2, eqs 4.37-4.40 and
3.67-3.70; checked here again: the circle limit gives eq 4.22, sphere on plane). Let ``major``
be the semi-axis along the direction of the smaller relative curvature and ``k = minor/major``,
``e^2 = 1 - k^2``, K(e), E(e) the complete elliptic integrals (parameter ``m = e^2``; computed
by ``contact_plugin.mechanics.elliptic`` from k itself, without scipy):

    (larger curvature)/(smaller curvature) = [(major/minor)^2 E(e) - K(e)] / [K(e) - E(e)]
    A + B = p0 E(e) / (E* minor)
    p0 = 3 N / (2 pi a b)
    delta = p0 minor K(e) / E*
    1/E* = (1 - nu^2)/E_wheel + (1 - nu^2)/E_support = 2 (1 - nu^2)/E   (same material)

Eliminating p0: ``minor^3 = 3 N k E(e) / (2 pi E* (A + B))``; the shape (k, e) depends on A/B
only, so a, b scale as N^(1/3), delta as N^(2/3) and ``N = K_H delta^(3/2)``.

Hot path (numba): the callback computes ``HertzShape`` once per curvature set (fixed at the
nominal contact of a dicone on a crowned support), then per step calls
``hertz_normal_force_nb(delta, shape.hertz_constant)`` -> (N, dN/ddelta) and
``hertz_semi_axes_nb(N, shape.a_per_cbrt_load, shape.b_per_cbrt_load)`` -> (a, b);
``c = sqrt(a b)`` and ``a/b = shape.a_over_b`` follow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from contact_plugin.errors import ContactInputError, require_positive
from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.elliptic import complete_elliptic

__all__ = [
    "HertzPatch",
    "HertzShape",
    "effective_modulus",
    "hertz_normal_force",
    "hertz_normal_force_nb",
    "hertz_patch",
    "hertz_semi_axes_nb",
    "hertz_shape",
    "nominal_curvatures",
    "relative_curvatures",
]

_K_MIN = 1.0e-9  # smallest minor/major ratio solved for (A/B ~ 2e-17)
_START_EXPONENT = 2.0 / math.pi  # Newton's start k = q^(2/pi) (``_solve_k``)
_K_START_MAX = 1.0 - 1.0e-3  # a start strictly inside the bracket's upper end
_STEP_TOL = 1.0e-14  # |Newton step in ln k| at which the root is taken (quadratic: error ~eps)
_MAX_ITERATIONS = 100  # bisection alone would need about 60 from the bracket [1e-9, 1]


@dataclass(frozen=True)
class HertzShape:
    """The load-independent part of a Hertz contact (depends on A, B, E, nu only)."""

    curvature_x: float  # A [1/m], relative curvature along x (rolling direction)
    curvature_y: float  # B [1/m], relative curvature along y (lateral)
    effective_modulus: float  # E* [Pa]
    a_over_b: float  # a/b [-]
    eccentricity: float  # e = sqrt(1 - (minor/major)^2) [-]
    a_per_cbrt_load: float  # a / N^(1/3) [m N^(-1/3)]
    b_per_cbrt_load: float  # b / N^(1/3) [m N^(-1/3)]
    hertz_constant: float  # K_H [N m^(-3/2)], N = K_H delta^(3/2)


@dataclass(frozen=True)
class HertzPatch:
    """Hertz's solution at one normal load (all SI)."""

    a: float  # semi-axis along x (rolling direction) [m]
    b: float  # semi-axis along y (lateral) [m]
    a_over_b: float  # a/b [-]
    c: float  # sqrt(a b) [m]
    peak_pressure: float  # p0 = 3 N / (2 pi a b) [Pa]
    approach: float  # delta [m], mutual approach of distant points (> 0 in compression)
    normal_load: float  # N [N]
    eccentricity: float  # e [-]
    hertz_constant: float  # K_H [N m^(-3/2)], N = K_H delta^(3/2)
    normal_stiffness: float  # dN/ddelta = 1.5 K_H delta^(1/2) [N/m] at this load


def effective_modulus(youngs_modulus: float, poisson_ratio: float) -> float:
    """E* [Pa] for two bodies of the same material: 1/E* = 2 (1 - nu^2) / E (Johnson eq 4.23)."""
    e = require_positive("youngs_modulus", youngs_modulus)
    nu = float(poisson_ratio)
    if not (0.0 <= nu < 0.5):
        raise ContactInputError(f"poisson_ratio must lie in [0, 0.5), got {poisson_ratio!r}")
    return e / (2.0 * (1.0 - nu * nu))


def relative_curvatures(
    wheel_curvature_x: float,
    wheel_curvature_y: float,
    support_curvature_x: float,
    support_curvature_y: float,
) -> tuple[float, float]:
    """(A, B) [1/m] from the principal normal curvatures of the two surfaces [1/m, convex > 0].

    Principal directions are assumed aligned with x (rolling) and y (lateral), true at the
    centred contact of a dicone on a body of revolution. A, B must both be > 0.
    """
    a_cap = 0.5 * (float(wheel_curvature_x) + float(support_curvature_x))
    b_cap = 0.5 * (float(wheel_curvature_y) + float(support_curvature_y))
    require_positive("relative curvature A (rolling direction)", a_cap)
    require_positive("relative curvature B (lateral)", b_cap)
    return a_cap, b_cap


def nominal_curvatures(
    rolling_radius: float,
    cone_angle: float,
    support_radius: float,
    profile_radius: float,
    meusnier: bool = True,
) -> tuple[float, float]:
    """(A, B) [1/m] at the nominal centred contact of a dicone on a crowned rail or roller.

    rolling_radius   r0 [m], > 0
    cone_angle       gamma0 [rad], wheel cone angle, |gamma0| < pi/2
    support_radius   r_r [m], > 0, ``math.inf`` on track (a rail is a roller of infinite radius)
    profile_radius   R_R [m], > 0, transverse crown radius of rail head or roller
    meusnier         True: wheel curvature cos(gamma0)/r0 (exact normal curvature of the cone);
                     False: 1/r0 as the paper (section 8.3)
    """
    r0 = require_positive("rolling_radius", rolling_radius)
    rr = float(support_radius)
    if not (rr > 0.0):
        raise ContactInputError(
            f"support_radius must be > 0 (inf on track), got {support_radius!r}"
        )
    rrr = require_positive("profile_radius", profile_radius)
    g = float(cone_angle)
    if not (abs(g) < 0.5 * math.pi):
        raise ContactInputError(f"cone_angle must lie in (-pi/2, pi/2) rad, got {cone_angle!r}")
    kw_x = (math.cos(g) if meusnier else 1.0) / r0
    return relative_curvatures(kw_x, 0.0, 1.0 / rr, 1.0 / rrr)


def _ratio_small_over_large(k: float) -> float:
    """(smaller curvature)/(larger curvature) = (K - E) / (E/k^2 - K) as a function of k."""
    if k >= 1.0:
        return 1.0
    ell = complete_elliptic(k)
    return ell.k_minus_e * k * k / ell.e_minus_kc2_k


def _ratio_and_slope(k: float) -> tuple[float, float]:
    """(g, d ln g / d ln k) for g(k) = (K - E) / (E/k^2 - K), k in (0, 1).

    With D1 = K - E and D2 = E - k^2 K (so g = k^2 D1 / D2), the derivatives in m = 1 - k^2,
    dD1/dm = E / (2 k^2) and d(D2/k^2)/dm = (2E - k^2 K) / (2 k^4) (from dK/dm =
    (E - k^2 K) / (2 m k^2) and dE/dm = (E - K) / (2 m), Abramowitz & Stegun section 17.3),
    with dm/dln k = -2 k^2 give
    ``d ln g / d ln k = 1 + E (D1 - D2) / (D1 D2)``: 2 as k -> 0, 3/2 as k -> 1.
    """
    ell = complete_elliptic(k)
    d1, d2 = ell.k_minus_e, ell.e_minus_kc2_k
    return k * k * d1 / d2, 1.0 + ell.big_e * (d1 - d2) / (d1 * d2)


def _solve_k(q: float) -> float:
    """minor/major ratio k in (0, 1] for q = (smaller curvature)/(larger curvature) in (0, 1].

    Newton's method on ln g(k) = ln q in ln k, where the function is close to a straight line
    (slope 2 for small k, 3/2 near 1), kept inside a bracket [lo, hi] that every evaluation
    narrows (a step leaving it bisects in ln k instead). Start: Hamrock and Brewe's fit
    ``k = q^(2/pi)`` (B. J. Hamrock, D. E. Brewe, J. Lubrication Technol. 105 (1983) 171-177:
    major/minor = (ratio of curvatures)^(2/pi)). Typically 4-6 evaluations of K and E.
    """
    if q >= 1.0:
        return 1.0
    lo, hi = _K_MIN, 1.0  # g(lo) < q < g(hi) = 1
    if q <= _ratio_and_slope(lo)[0]:
        raise ContactInputError(
            f"curvature ratio {q:g} is too extreme for an elliptical contact (minor/major < 1e-9)"
        )
    k = max(lo, min(q**_START_EXPONENT, _K_START_MAX))
    for _ in range(_MAX_ITERATIONS):
        g, slope = _ratio_and_slope(k)
        residual = math.log(g / q)  # ln g - ln q without the rounding of ln q (up to 39)
        if residual == 0.0:
            return k
        if residual < 0.0:
            lo = k
        else:
            hi = k
        step = residual / slope  # in ln k
        if abs(step) <= _STEP_TOL:
            return k * math.exp(-step)
        k_next = k * math.exp(-step)
        if not (lo < k_next < hi):
            k_next = math.sqrt(lo * hi)  # bisection in ln k
        if k_next == k:  # the bracket is two neighbouring floats
            return k
        k = k_next
    return k


def hertz_shape(
    curvature_x: float, curvature_y: float, youngs_modulus: float, poisson_ratio: float
) -> HertzShape:
    """The load-independent Hertz solution for relative curvatures A (x), B (y) [1/m].

    curvature_x    A [1/m], > 0 (see module docstring); finite
    curvature_y    B [1/m], > 0
    youngs_modulus E [Pa], > 0, both bodies
    poisson_ratio  nu [-], in [0, 0.5)
    """
    a_cap = require_positive("curvature_x (A)", curvature_x)
    b_cap = require_positive("curvature_y (B)", curvature_y)
    e_star = effective_modulus(youngs_modulus, poisson_ratio)
    # Major axis along the direction of the smaller curvature.
    q = min(a_cap, b_cap) / max(a_cap, b_cap)
    k = _solve_k(q)
    ell = complete_elliptic(k)
    kk, ee = ell.big_k, ell.big_e
    # minor^3 = 3 N k E(e) / (2 pi E* (A + B)) at N = 1
    minor1 = (3.0 * k * ee / (2.0 * math.pi * e_star * (a_cap + b_cap))) ** (1.0 / 3.0)
    major1 = minor1 / k
    if a_cap <= b_cap:  # smaller curvature along x: a is the major semi-axis
        a1, b1 = major1, minor1
    else:
        a1, b1 = minor1, major1
    # delta = p0 minor K / E* with p0 = 3 N / (2 pi a b), at N = 1
    delta1 = 3.0 * kk / (2.0 * math.pi * major1 * e_star)
    return HertzShape(
        curvature_x=a_cap,
        curvature_y=b_cap,
        effective_modulus=e_star,
        a_over_b=a1 / b1,
        eccentricity=math.sqrt(max(0.0, 1.0 - k * k)),
        a_per_cbrt_load=a1,
        b_per_cbrt_load=b1,
        hertz_constant=1.0 / delta1**1.5,
    )


def hertz_patch(
    curvature_x: float,
    curvature_y: float,
    normal_load: float,
    youngs_modulus: float,
    poisson_ratio: float,
) -> HertzPatch:
    """Hertz's contact ellipse at normal load N [N] > 0 (see ``hertz_shape`` for the rest)."""
    n = require_positive("normal_load", normal_load)
    s = hertz_shape(curvature_x, curvature_y, youngs_modulus, poisson_ratio)
    cbrt = n ** (1.0 / 3.0)
    a = s.a_per_cbrt_load * cbrt
    b = s.b_per_cbrt_load * cbrt
    delta = (n / s.hertz_constant) ** (2.0 / 3.0)
    return HertzPatch(
        a=a,
        b=b,
        a_over_b=a / b,
        c=math.sqrt(a * b),
        peak_pressure=3.0 * n / (2.0 * math.pi * a * b),
        approach=delta,
        normal_load=n,
        eccentricity=s.eccentricity,
        hertz_constant=s.hertz_constant,
        normal_stiffness=1.5 * s.hertz_constant * math.sqrt(delta),
    )


def hertz_normal_force(approach: float, hertz_constant: float) -> tuple[float, float]:
    """(N [N], dN/ddelta [N/m]) for approach delta [m] (> 0 in compression); 0 for delta <= 0.

    N = K_H delta^(3/2), dN/ddelta = 1.5 K_H delta^(1/2). Never NaN for finite inputs.
    """
    return hertz_normal_force_nb(float(approach), float(hertz_constant))


@njit(cache=True, fastmath=False)
def hertz_normal_force_nb(approach: float, hertz_constant: float) -> tuple[float, float]:
    """Numba twin of ``hertz_normal_force``: (N, dN/ddelta); (0, 0) for approach <= 0 or NaN."""
    if not (approach > 0.0):
        return 0.0, 0.0
    root = math.sqrt(approach)
    return hertz_constant * approach * root, 1.5 * hertz_constant * root


@njit(cache=True, fastmath=False)
def hertz_semi_axes_nb(
    normal_load: float, a_per_cbrt_load: float, b_per_cbrt_load: float
) -> tuple[float, float]:
    """(a, b) [m] at normal load N [N] from the shape constants: a, b scale as N^(1/3).

    Returns (0, 0) for N <= 0 (no contact).
    """
    if not (normal_load > 0.0):
        return 0.0, 0.0
    cbrt = normal_load ** (1.0 / 3.0)
    return a_per_cbrt_load * cbrt, b_per_cbrt_load * cbrt
