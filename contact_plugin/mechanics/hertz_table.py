"""Hertz's contact shape from a precomputed table: K_H, a/N^(1/3) and b/N^(1/3) per step.

``contact_plugin.mechanics.hertz.hertz_shape`` solves the ellipse's aspect equation (elliptic
integrals and a root search), too slow for every contact of every step. The shape depends on
the ratio of the two relative curvatures only (Johnson, *Contact Mechanics*, CUP 1985, eqs
4.37-4.40; the scalings are those of ``hertz``'s docstring): with ``q = min(A, B) / max(A, B)``
in (0, 1], ``S = 1 / (E* (A + B))`` [m N^-1] and ``E*`` the effective modulus (Johnson eq 4.23),

    major / N^(1/3) = mu(q) S^(1/3),   minor / N^(1/3) = nu(q) S^(1/3),
    K_H = kappa(q) E* / sqrt(A + B)    (N = K_H delta^(3/2)),

the major semi-axis lying along the direction of the smaller curvature (A <= B: a is the major
one). The table holds ln kappa, ln mu and ln nu on a uniform grid of ``t = ln q`` over
``[ln Q_MIN, 0]`` (``N_NODES`` nodes), built from ``hertz_shape`` itself; the lookup is a
four-point Lagrange (cubic) interpolation in t, relative error below 1e-8 (test), clamped at
``Q_MIN`` (a ratio that extreme is a line contact, outside Hertz anyway).

Curvatures below ``FLOOR`` [1/m] (a conformal or concave point: Hertz's ellipse is undefined)
are raised to it before the lookup, as ``contact_plugin.geometry.profiles.kinematics.
static_contacts`` does, so such contacts are approximate.

``hertz_table_nb(table, A, B, E, nu) -> (K_H, a1, b1)`` is allocation-free; its readable twin
``hertz_table_ref`` is ``hertz_shape`` after the same floor.
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.hertz import effective_modulus, hertz_shape

Q_MIN = 1.0e-8  # smallest curvature ratio tabulated [-]
N_NODES = 1024  # grid nodes in t = ln q
FLOOR = 1.0e-2  # [1/m], smallest relative curvature used (conformal / concave points)


class HertzSlot(IntEnum):
    """Header of the packed table (float64); then ``N`` rows of (ln kappa, ln mu, ln nu)."""

    N = 0  # number of nodes
    T0 = 1  # ln Q_MIN (first node)
    H = 2  # node spacing in t
    FLOOR = 3  # [1/m], curvature floor


N_HEADER = len(HertzSlot)
N_COLUMNS = 3


def build_hertz_table(n_nodes: int = N_NODES, q_min: float = Q_MIN) -> np.ndarray:
    """The packed table (module docstring), from ``hertz_shape`` at each node."""
    t0 = math.log(q_min)
    h = -t0 / (n_nodes - 1)
    table = np.zeros(N_HEADER + N_COLUMNS * n_nodes)
    table[HertzSlot.N] = n_nodes
    table[HertzSlot.T0] = t0
    table[HertzSlot.H] = h
    table[HertzSlot.FLOOR] = FLOOR
    e_star = 1.0  # E* = 1 Pa: the dimensionless factors do not depend on it
    young, nu = 2.0 * (1.0 - 0.09), 0.3  # E = 2 (1 - nu^2) E*
    for i in range(n_nodes):
        q = math.exp(min(0.0, t0 + i * h))
        shape = hertz_shape(q, 1.0, young, nu)  # A = q <= B = 1: a is the major semi-axis
        s_cbrt = (1.0 / (e_star * (1.0 + q))) ** (1.0 / 3.0)
        kappa = shape.hertz_constant * math.sqrt(1.0 + q) / e_star
        row = table[N_HEADER + N_COLUMNS * i : N_HEADER + N_COLUMNS * (i + 1)]
        row[0] = math.log(kappa)
        row[1] = math.log(shape.a_per_cbrt_load / s_cbrt)
        row[2] = math.log(shape.b_per_cbrt_load / s_cbrt)
    return table


_TABLE: list[np.ndarray] = []


def hertz_table() -> np.ndarray:
    """The default table (built once per process)."""
    if not _TABLE:
        _TABLE.append(build_hertz_table())
    return _TABLE[0]


@njit(cache=True)
def _lagrange(table, k, w0, w1, w2, w3):
    """Cubic Lagrange combination of column entry ``k`` and the next three rows."""
    return (
        w0 * table[k]
        + w1 * table[k + N_COLUMNS]
        + w2 * table[k + 2 * N_COLUMNS]
        + w3 * table[k + 3 * N_COLUMNS]
    )


@njit(cache=True)
def hertz_table_nb(table, curvature_a, curvature_b, youngs_modulus, poisson_ratio):
    """(K_H [N m^-1.5], a / N^(1/3), b / N^(1/3) [m N^-1/3]) for relative curvatures A (along
    the rolling direction t_x) and B (lateral) [1/m, convex > 0], E [Pa] and nu [-]."""
    floor = table[HertzSlot.FLOOR]
    a_cap = max(curvature_a, floor)
    b_cap = max(curvature_b, floor)
    e_star = youngs_modulus / (2.0 * (1.0 - poisson_ratio * poisson_ratio))
    total = a_cap + b_cap
    small = min(a_cap, b_cap)
    q = small / (total - small)
    n = int(table[HertzSlot.N])
    t0 = table[HertzSlot.T0]
    h = table[HertzSlot.H]
    x = (math.log(q) - t0) / h if q > math.exp(t0) else 0.0
    i = int(math.floor(x)) - 1  # first of the four nodes i .. i + 3 around x
    i = min(max(i, 0), n - 4)
    s = x - i  # position in node units from node i, about 1 <= s < 2 inside
    w0 = -(s - 1.0) * (s - 2.0) * (s - 3.0) / 6.0
    w1 = s * (s - 2.0) * (s - 3.0) / 2.0
    w2 = -s * (s - 1.0) * (s - 3.0) / 2.0
    w3 = s * (s - 1.0) * (s - 2.0) / 6.0
    base = N_HEADER + N_COLUMNS * i
    ln_kappa = _lagrange(table, base, w0, w1, w2, w3)
    ln_mu = _lagrange(table, base + 1, w0, w1, w2, w3)
    ln_nu = _lagrange(table, base + 2, w0, w1, w2, w3)
    s_cbrt = (1.0 / (e_star * total)) ** (1.0 / 3.0)
    k_h = math.exp(ln_kappa) * e_star / math.sqrt(total)
    major = math.exp(ln_mu) * s_cbrt
    minor = math.exp(ln_nu) * s_cbrt
    if a_cap <= b_cap:
        return k_h, major, minor
    return k_h, minor, major


def hertz_table_ref(
    curvature_a: float, curvature_b: float, youngs_modulus: float, poisson_ratio: float
) -> tuple[float, float, float]:
    """Readable twin of ``hertz_table_nb``: ``hertz_shape`` after the curvature floor."""
    effective_modulus(youngs_modulus, poisson_ratio)  # validates E and nu
    shape = hertz_shape(
        max(float(curvature_a), FLOOR),
        max(float(curvature_b), FLOOR),
        youngs_modulus,
        poisson_ratio,
    )
    return shape.hertz_constant, shape.a_per_cbrt_load, shape.b_per_cbrt_load
