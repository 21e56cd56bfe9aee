"""The table law: creep forces interpolated in tabulated results of the exact solver.

Normalisation (Kalker's similarity for the Hertz ellipse: with c = sqrt(a b), G the shear
modulus, the normalised forces depend on a/b, nu and three normalised creepages only):

    xi' = G c^2 vx / (mu N),   eta' = G c^2 vy / (mu N),   phi' = G c^3 phi / (mu N)
    Tx / (mu N),  Ty / (mu N),  Mz / (mu N c)

The table (``CreepTable``, a compressed .npz built once by ``scripts/build_creep_table.py``
from ``contact_plugin.mechanics.exact`` at one nu and one strip grid) holds the three outputs
on a tensor grid of nodes in (a/b, xi' >= 0, eta', phi' >= 0); the other signs follow from the
two symmetries of the problem: reversing all creepages reverses all outputs, and (xi', eta',
phi') -> (-xi', eta', phi') reverses Tx only. The interpolated (Tx, Ty)/(mu N) is scaled back
onto the unit circle where it leaves it (|T| <= mu N: near full slip the cubic overshot the
Coulomb bound by up to 0.4 % of mu N on the first shipped table). Interpolation is local cubic
Lagrange in each of the four coordinates (the 4 nodes around the point, shifted inwards at the
ends; fewer when an axis has fewer nodes), a tensor product over 4^4 nodes
(``table_forces_nb``, compiled; ``table_forces_ref``, its numpy twin), contracted as four
4 x 4 x 4 blocks, each axis by axis (phi', eta', xi') with the four outputs of a node (four
contiguous numbers) in the four lanes of one vector (``lanes.contract_4x4x4``). Where a contact's
a/b cannot change (a = A1 N^(1/3), b = B1 N^(1/3): a/b = A1/B1 for the whole run) the a/b
axis is contracted once, with the same weights (``table_at``), and each lookup reads 64
nodes (``table_law_at_nb``); the same numbers within a few 1e-15 of mu N. Multilinear
interpolation on the same nodes was 5 to 8 times less accurate against the exact solver (the
report's numbers).

Domain: a/b and nu must lie in the table (a/b within 1e-12 of an end node counts as on it;
else ``ContactInputError``; the kernel falls back to FASTSIM, Kalker 1982, three
flexibilities, outside the a/b range). The shipped table spans a/b 0.2 to 5, |xi'|, |eta'| <= 1
and |phi'| <= 3.8: past full slip for pure and combined creepage (from about 0.75) and for
spin-dominated creepage up to phi' = 3.8 (pure spin slips fully from phi' 0.75 on a circle, 5
at a/b = 5). Beyond the largest creepage nodes the law follows the ray from the origin
through the creepages (FASTSIM there was 4.5-6.2 % of mu N off the exact law at the paper's
Table 3 contacts with mu = 0.1, and up to 14 % at large spin). Along a ray
l (xi', eta', phi') in full slip the exact theory tends to the rigid-slip limit F_rigid
(every element slips against its rigid slip, ``rigid_slip_limit_nb``) as 1/l: the traction
is -mu p_n (w + B p)/|w + B p| and B p / |w| ~ 1/l. With l = 1 where the ray leaves the table
(t = 1/l the fraction inside), each output F (Tx/(mu N), Ty/(mu N), Mz/(mu N c)) is

    l (F(l) - F_rigid) = A + B / l,   A + B = F_edge - F_rigid,
    A + B / 0.9 = 0.9 (F(0.9) - F_rigid)   (the table at 0.9 of the edge point),

then (Tx, Ty) bounded by the Coulomb circle; the adhesion fraction is the edge's times t.
Measured against the exact solver (20 x 20) on the first shipped table (edges at 1): within
0.4 % of mu N where the spin is small beside the creepages (45 random rays at 1 to 12 times
the edge), up to 2.6 % where the spin is comparable or dominates (the rigid limit is
approached more slowly there, the spin's pole lying in the patch; the first model, F_edge's
1/l alone, was 8.5 % off). Built to phi' = 3.8, the table itself covers that: at random points
with phi' from 1 to 3.8 the law is 0.037 / 0.16 / 0.51 % of mu N off (median / p90 / max,
40 points, a/b 0.25-4), where the ray from phi' = 1 was 0.91 / 2.26 / 2.67 %
(``scripts/build_creep_table.py``).

The law from the normalisation to the forces, beyond-table branches included, is
``table_law_nb`` (its twin ``table_law_ref``): ``TableLaw`` calls it after validating, and the
simulation's kernel (``contact_plugin.component.law_data.table_creep_nb``) after unpacking a
model's table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from contact_plugin.errors import ContactInputError, require_positive
from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.creep import CreepForces, validated_inputs
from contact_plugin.mechanics.exact.grid import strip_grid
from contact_plugin.mechanics.fastsim import fastsim_forces_nb, fastsim_ref
from contact_plugin.mechanics.kalker import kalker_coefficients, kalker_coefficients_nb
from contact_plugin.mechanics.lanes import contract_4x4x4

__all__ = [
    "CreepTable",
    "TableLaw",
    "load_creep_table",
    "rigid_slip_limit_nb",
    "rigid_slip_limit_ref",
    "save_creep_table",
    "table_forces_nb",
    "table_forces_ref",
    "table_at",
    "table_law_at_nb",
    "table_law_nb",
    "table_law_ref",
]


@dataclass(frozen=True)
class CreepTable:
    """Normalised exact-solver forces on a tensor grid (see the module docstring)."""

    a_over_b: np.ndarray  # (na,) increasing nodes of a/b [-]
    xi: np.ndarray  # (nx,) increasing nodes of xi' >= 0, from 0
    eta: np.ndarray  # (ne,) increasing nodes of eta' (both signs)
    phi: np.ndarray  # (np,) increasing nodes of phi' >= 0, from 0
    values: np.ndarray  # (na, nx, ne, np, 4): Tx/(mu N), Ty/(mu N), Mz/(mu N c), adhesion
    poisson_ratio: float  # nu [-] of the table
    grid: tuple[int, int]  # exact solver's strip grid used to build it


def save_creep_table(table: CreepTable, path: Path) -> None:
    """Write the table as a compressed .npz."""
    np.savez_compressed(
        path, a_over_b=table.a_over_b, xi=table.xi, eta=table.eta, phi=table.phi,
        values=table.values, poisson_ratio=table.poisson_ratio, grid=np.array(table.grid),
    )  # fmt: skip


def load_creep_table(path: Path | str) -> CreepTable:
    """Read a table written by ``save_creep_table``; ContactInputError if missing or bad."""
    p = Path(path)
    if not p.is_file():
        raise ContactInputError(
            f"creep table {p} not found; build it with scripts/build_creep_table.py"
        )
    with np.load(p) as z:
        t = CreepTable(
            np.asarray(z["a_over_b"], float), np.asarray(z["xi"], float),
            np.asarray(z["eta"], float), np.asarray(z["phi"], float),
            np.ascontiguousarray(z["values"], dtype=float), float(z["poisson_ratio"]),
            (int(z["grid"][0]), int(z["grid"][1])),
        )  # fmt: skip
    shape = (t.a_over_b.size, t.xi.size, t.eta.size, t.phi.size, 4)
    if t.values.shape != shape:
        raise ContactInputError(f"creep table {p}: values have shape {t.values.shape}, not {shape}")
    return t


@njit(cache=True)
def _direct_weight(nodes: np.ndarray, n: int, a: int, v: float) -> float:
    """Lagrange weight of node a among the first n nodes at v (0 for a >= n)."""
    if a >= n:
        return 0.0
    wa = 1.0
    for b in range(n):
        if b != a:
            wa *= (v - nodes[b]) / (nodes[a] - nodes[b])
    return wa


@njit(cache=True, inline="always")
def _stencil(nodes: np.ndarray, v: float) -> tuple[int, int, float, float, float, float]:
    """(start, k, w0, w1, w2, w3): the first index of the k = min(4, n) nodes around v and their
    Lagrange weights (zero past k); start = -1 if v is outside [nodes[0], nodes[-1]].

    For four nodes x_j the weights are w_j = prod_{m != j} (v - x_m) / D_j with
    D_j = prod_{m != j} (x_j - x_m); the four 1 / D_j come from one division,
    1 / D_j = (prod_{m != j} D_m) / (D_0 D_1 D_2 D_3), which is what makes the lookup cheap
    (divisions were a third of its time). No allocation: the weights are returned."""
    n = nodes.shape[0]
    if not (nodes[0] <= v <= nodes[n - 1]):
        return -1, 0, 0.0, 0.0, 0.0, 0.0
    i = int(np.searchsorted(nodes, v)) - 1  # nodes[i] <= v < nodes[i + 1] (roughly)
    if n < 4:  # an axis of one to three nodes: the direct products
        return (
            0,
            n,
            _direct_weight(nodes, n, 0, v),
            _direct_weight(nodes, n, 1, v),
            _direct_weight(nodes, n, 2, v),
            0.0,
        )
    start = min(max(i - 1, 0), n - 4)
    x0, x1, x2, x3 = nodes[start], nodes[start + 1], nodes[start + 2], nodes[start + 3]
    d0, d1, d2, d3 = v - x0, v - x1, v - x2, v - x3
    e0 = (x0 - x1) * (x0 - x2) * (x0 - x3)
    e1 = (x1 - x0) * (x1 - x2) * (x1 - x3)
    e2 = (x2 - x0) * (x2 - x1) * (x2 - x3)
    e3 = (x3 - x0) * (x3 - x1) * (x3 - x2)
    e01, e23 = e0 * e1, e2 * e3
    r = 1.0 / (e01 * e23)
    return (
        start,
        4,
        d1 * d2 * d3 * (e1 * e23 * r),
        d0 * d2 * d3 * (e0 * e23 * r),
        d0 * d1 * d3 * (e01 * e3 * r),
        d0 * d1 * d2 * (e01 * e2 * r),
    )


@njit(cache=True, inline="always")
def _block(v, i1, i2, i3, b0, b1, b2, b3, c0, c1, c2, c3, d0, d1, d2, d3):
    """sum_{j,k,l} b_j c_k d_l v[i1 + j, i2 + k, i3 + l, :] over the 4 x 4 x 4 nodes from
    (i1, i2, i3) of a (n_xi, n_eta, n_phi, 4) C-ordered array: the four outputs, contracted
    axis by axis (phi', then eta', then xi') with the four outputs in the four lanes of one
    vector (``lanes.contract_4x4x4``, which the packed fast path at the pair's a/b calls
    too: the same sums in the same order)."""
    ne, nphi = v.shape[1], v.shape[2]
    return contract_4x4x4(
        v, ((i1 * ne + i2) * nphi + i3) * 4, ne * nphi * 4, nphi * 4, (b0, b1, b2, b3),
        (c0, c1, c2, c3), (d0, d1, d2, d3),
    )  # fmt: skip


@njit(cache=True, _nrt=False)  # no reference counts on its array arguments
def _general(values, i0, i1, i2, i3, k0, k1, k2, k3, w0, w1, w2, w3):
    """The tensor-product sum over k0 x k1 x k2 x k3 nodes from (i0, i1, i2, i3) with the
    weight tuples w0..w3 (an axis of fewer than four nodes: ``_block`` needs four)."""
    out0 = out1 = out2 = out3 = 0.0
    for a in range(k0):
        for b in range(k1):
            wab = w0[a] * w1[b]
            for c in range(k2):
                wabc = wab * w2[c]
                for d in range(k3):
                    wt = wabc * w3[d]
                    v = values[i0 + a, i1 + b, i2 + c, i3 + d]
                    out0 += wt * v[0]
                    out1 += wt * v[1]
                    out2 += wt * v[2]
                    out3 += wt * v[3]
    return out0, out1, out2, out3


@njit(cache=True, inline="always")
def _fold_symmetries(xi: float, eta: float, phi: float) -> tuple[float, float, float, float, float]:
    """(xi', eta', phi', s_all, s_x) moved into the tabulated half-spaces phi' >= 0, xi' >= 0 by
    the module docstring's two symmetries; an output F of the folded creepages is
    (s_all s_x Tx, s_all Ty, s_all Mz) of the given ones."""
    s_all = 1.0
    if phi < 0.0:
        xi, eta, phi, s_all = -xi, -eta, -phi, -1.0
    s_x = 1.0
    if xi < 0.0:
        xi, s_x = -xi, -1.0
    return xi, eta, phi, s_all, s_x


@njit(cache=True, _nrt=False)  # no reference counts on its array arguments
def _interpolate(ab_nodes, xi_nodes, eta_nodes, phi_nodes, values, at_ab, a_over_b, xi, eta, phi):
    """``table_forces_nb`` on the table (``values``, 5-D) or, when ``at_ab`` is not empty,
    on ``at_ab`` (n_xi, n_eta, n_phi, 4): the table already interpolated in a/b at this
    a_over_b (``component.law_data.pack_table``), 64 nodes in place of 256."""
    xi, eta, phi, s_all, s_x = _fold_symmetries(xi, eta, phi)
    i1, k1, b0, b1, b2, b3 = _stencil(xi_nodes, xi)
    i2, k2, c0, c1, c2, c3 = _stencil(eta_nodes, eta)
    i3, k3, d0, d1, d2, d3 = _stencil(phi_nodes, phi)
    if i1 < 0 or i2 < 0 or i3 < 0:
        return 0.0, 0.0, 0.0, 0.0, False
    if at_ab.shape[0] > 0:
        if not (ab_nodes[0] <= a_over_b <= ab_nodes[ab_nodes.shape[0] - 1]):
            return 0.0, 0.0, 0.0, 0.0, False
        out0, out1, out2, out3 = _block(
            at_ab, i1, i2, i3, b0, b1, b2, b3, c0, c1, c2, c3, d0, d1, d2, d3
        )
    else:
        i0, k0, a0, a1, a2, a3 = _stencil(ab_nodes, a_over_b)
        if i0 < 0:
            return 0.0, 0.0, 0.0, 0.0, False
        if k0 == 4 and k1 == 4 and k2 == 4 and k3 == 4:
            out0 = out1 = out2 = out3 = 0.0
            for a in range(4):
                wa = a0 if a == 0 else a1 if a == 1 else a2 if a == 2 else a3
                p0, p1, p2, p3 = _block(
                    values[i0 + a], i1, i2, i3, b0, b1, b2, b3, c0, c1, c2, c3, d0, d1, d2, d3
                )
                out0 += wa * p0
                out1 += wa * p1
                out2 += wa * p2
                out3 += wa * p3
        else:
            out0, out1, out2, out3 = _general(
                values, i0, i1, i2, i3, k0, k1, k2, k3, (a0, a1, a2, a3), (b0, b1, b2, b3),
                (c0, c1, c2, c3), (d0, d1, d2, d3),
            )  # fmt: skip
    out0, out1 = _coulomb_bound(out0, out1)
    return s_all * s_x * out0, s_all * out1, s_all * out2, out3, True


@njit(cache=True)
def table_forces_nb(
    ab_nodes: np.ndarray,
    xi_nodes: np.ndarray,
    eta_nodes: np.ndarray,
    phi_nodes: np.ndarray,
    values: np.ndarray,
    a_over_b: float,
    xi: float,
    eta: float,
    phi: float,
) -> tuple[float, float, float, float, bool]:
    """Normalised (Tx/(mu N), Ty/(mu N), Mz/(mu N c), adhesion fraction, inside) by local
    cubic interpolation with the symmetries of the module docstring; inside = False (and
    zeros) off the table. Allocation-free."""
    return _interpolate(
        ab_nodes, xi_nodes, eta_nodes, phi_nodes, values, values[0, :0], a_over_b, xi,
        eta, phi,
    )  # fmt: skip


@njit(cache=True)
def _coulomb_bound(fx: float, fy: float) -> tuple[float, float]:
    """(fx, fy) scaled back onto the unit circle if outside: |T| <= mu N (Coulomb; the exact
    theory never exceeds it, the cubic interpolation can by up to ~0.5 % at the kink where
    the adhesion area vanishes)."""
    t2 = fx * fx + fy * fy
    if t2 > 1.0:  # the root only where the bound acts
        t = math.sqrt(t2)
        return fx / t, fy / t
    return fx, fy


def _lagrange_axis(nodes: np.ndarray, v: float) -> tuple[np.ndarray, np.ndarray]:
    """(indices, weights) of the local cubic Lagrange interpolation on one axis."""
    k = min(4, nodes.size)
    i = int(np.searchsorted(nodes, v)) - 1
    idx = np.arange(k) + min(max(i - 1, 0), nodes.size - k)
    x = nodes[idx]
    w = np.array(
        [np.prod([(v - x[m]) / (x[j] - x[m]) for m in range(k) if m != j]) for j in range(k)]
    )
    return idx, w


def table_forces_ref(
    table: CreepTable, a_over_b: float, xi: float, eta: float, phi: float
) -> tuple[float, float, float, float, bool]:
    """Readable twin of ``table_forces_nb``: per-axis Lagrange weights and one tensor
    contraction (``np.einsum``)."""
    s_all = -1.0 if phi < 0 else 1.0
    xi, eta, phi = s_all * xi, s_all * eta, s_all * phi
    s_x = -1.0 if xi < 0 else 1.0
    xi = abs(xi)
    axes = (table.a_over_b, table.xi, table.eta, table.phi)
    q = (a_over_b, xi, eta, phi)
    if any(not (n[0] <= v <= n[-1]) for n, v in zip(axes, q, strict=True)):
        return 0.0, 0.0, 0.0, 0.0, False
    (i0, w0), (i1, w1), (i2, w2), (i3, w3) = (
        _lagrange_axis(n, v) for n, v in zip(axes, q, strict=True)
    )
    block = table.values[np.ix_(i0, i1, i2, i3)]
    out = np.einsum("a,b,c,d,abcdk->k", w0, w1, w2, w3, block)
    t = float(np.hypot(out[0], out[1]))
    if t > 1.0:  # the Coulomb bound |T| <= mu N, as table_forces_nb
        out[:2] /= t
    return s_all * s_x * out[0], s_all * out[1], s_all * out[2], float(out[3]), True


@njit(cache=True)
def rigid_slip_limit_nb(
    a_over_b: float, xi: float, eta: float, phi: float, nx: int, ny: int
) -> tuple[float, float, float]:
    """(Tx/(mu N), Ty/(mu N), Mz/(mu N c)) of full slip at the rigid slip: the limit of the
    exact theory as the creepages (xi', eta', phi') grow along a ray. Every element slips and
    the elastic slip is negligible beside the rigid one, so p = -mu p_n w/|w| with
    w = (xi' - phi' y/c, eta' + phi' x/c); a sum over the exact solver's strip grid nx x ny
    (``exact.grid.strip_grid``: strips fitted to the ellipse, Hertz pressure at the element
    centres), so it is the exact solver's own limit on that grid. Scale-free in the creepages
    (only their direction matters); an element at the spin's pole (w = 0) adds nothing."""
    a = math.sqrt(a_over_b)
    b = 1.0 / a
    dy = 2.0 * b / ny
    tot = 0.0
    fx = 0.0
    fy = 0.0
    fm = 0.0
    t1 = -1.0
    f1 = 0.5 * (t1 * math.sqrt(max(0.0, 1.0 - t1 * t1)) + math.asin(t1))
    for j in range(ny):
        t2 = min(1.0, -1.0 + 2.0 * (j + 1) / ny)
        f2 = 0.5 * (t2 * math.sqrt(max(0.0, 1.0 - t2 * t2)) + math.asin(t2))
        h = a * b / dy * (f2 - f1)
        f1 = f2
        yj = -b + (j + 0.5) * dy
        dxj = 2.0 * h / nx
        for i in range(nx):
            x = h - (i + 0.5) * dxj
            wgt = math.sqrt(max(0.0, 1.0 - (x / a) ** 2 - (yj / b) ** 2)) * dxj
            tot += wgt
            wx = xi - phi * yj
            wy = eta + phi * x
            r = math.sqrt(wx * wx + wy * wy)
            if r > 0.0:
                fx -= wgt * wx / r
                fy -= wgt * wy / r
                fm -= wgt * (x * wy - yj * wx) / r
    return fx / tot, fy / tot, fm / tot


@njit(cache=True)
def _edge_scale(
    xi_nodes: np.ndarray, eta_nodes: np.ndarray, phi_nodes: np.ndarray, xi: float, eta: float,
    phi: float,
) -> float:  # fmt: skip
    """t in (0, 1]: t (xi', eta', phi') is where the ray from 0 through the creepages leaves
    the table's box (1 inside), after the symmetry phi' >= 0 of ``table_forces_nb``, a hair
    inside the box."""
    if phi < 0.0:
        xi, eta, phi = -xi, -eta, -phi
    t = 1.0
    if abs(xi) > xi_nodes[-1]:
        t = min(t, xi_nodes[-1] / abs(xi))
    if eta > eta_nodes[-1]:
        t = min(t, eta_nodes[-1] / eta)
    if eta < eta_nodes[0]:
        t = min(t, eta_nodes[0] / eta)
    if phi > phi_nodes[-1]:
        t = min(t, phi_nodes[-1] / phi)
    return t * (1.0 - 1e-12) if t < 1.0 else 1.0


RAY_INNER = 0.9  # the ray's second table point, as a fraction of its edge point [-]
AB_ROUND_OFF = 1e-12  # a/b this close (relative) to an end of the table is on it [-]


@njit(cache=True)
def _on_range(ab_nodes: np.ndarray, ab: float) -> float:
    """a/b moved onto the table's end node when within ``AB_ROUND_OFF`` of it (a/b = 0.2
    computed as c sqrt(0.2) / (c / sqrt(0.2)) is 0.2 - 3e-17), else unchanged."""
    lo, hi = ab_nodes[0], ab_nodes[ab_nodes.shape[0] - 1]
    if lo * (1.0 - AB_ROUND_OFF) <= ab < lo:
        return lo
    if hi < ab <= hi * (1.0 + AB_ROUND_OFF):
        return hi
    return ab


@njit(cache=True)
def _ray(edge: float, inner: float, rigid: float, t: float) -> float:
    """One normalised output beyond the table (module docstring): f(l) = l (F(l) - F_rigid) =
    A + B / l through the table's edge (l = 1) and inner (l = RAY_INNER) points, at l = 1/t."""
    f1 = edge - rigid
    fh = RAY_INNER * (inner - rigid)
    b = (fh - f1) * RAY_INNER / (1.0 - RAY_INNER)
    return rigid + t * f1 - t * (1.0 - t) * b


@njit(cache=True, inline="always")  # in its callers' IR: no call of five array structs
def table_law_nb(
    ab_nodes: np.ndarray,
    xi_nodes: np.ndarray,
    eta_nodes: np.ndarray,
    phi_nodes: np.ndarray,
    values: np.ndarray,
    a: float,
    b: float,
    normal_load: float,
    mu: float,
    shear_modulus: float,
    poisson_ratio: float,
    vx: float,
    vy: float,
    spin: float,
    nx: int,
    ny: int,
) -> tuple[float, float, float, float]:
    """(Tx [N], Ty [N], Mz [N m], adhesion fraction [-]) of the table law on the table's
    nodes and values (``CreepTable``'s arrays): semi-axes a, b [m], N [N] > 0, mu [-], G [Pa],
    nu [-] (the table's), creepages vx, vy [-], spin [1/m]; the normalisation of the module
    docstring, ``table_forces_nb``'s interpolation, beyond the tabulated creepages the ray
    to full slip (module docstring; the rigid-slip sum on nx x ny strips) and FASTSIM
    nx x ny (three flexibilities) outside the table's a/b range. Not validated (the caller's
    job)."""
    return table_law_at_nb(
        ab_nodes, xi_nodes, eta_nodes, phi_nodes, values, values[0, :0], a, b, normal_load, mu,
        shear_modulus, poisson_ratio, vx, vy, spin, nx, ny,
    )  # fmt: skip


@njit(cache=True, inline="always")
def table_law_at_nb(
    ab_nodes: np.ndarray,
    xi_nodes: np.ndarray,
    eta_nodes: np.ndarray,
    phi_nodes: np.ndarray,
    values: np.ndarray,
    at_ab: np.ndarray,
    a: float,
    b: float,
    normal_load: float,
    mu: float,
    shear_modulus: float,
    poisson_ratio: float,
    vx: float,
    vy: float,
    spin: float,
    nx: int,
    ny: int,
) -> tuple[float, float, float, float]:
    """``table_law_nb`` with ``at_ab``: empty, or the table already interpolated in a/b at
    this contact's a / b ((n_xi, n_eta, n_phi, 4), ``table_at``; the caller has checked that
    a / b is the one it was taken at), which is then read in place of ``values``: the same
    law, a quarter of the nodes per lookup."""
    c = math.sqrt(a * b)
    k = shear_modulus * c * c / (mu * normal_load)
    ab = _on_range(ab_nodes, a / b)
    xi, eta, phi = k * vx, k * vy, k * c * spin
    mun = mu * normal_load
    if ab_nodes[0] <= ab <= ab_nodes[-1]:
        t = _edge_scale(xi_nodes, eta_nodes, phi_nodes, xi, eta, phi)
        fx, fy, fm, adh, _ = _interpolate(
            ab_nodes, xi_nodes, eta_nodes, phi_nodes, values, at_ab, ab, t * xi, t * eta,
            t * phi,
        )  # fmt: skip
        if t < 1.0:
            h = RAY_INNER * t
            gx, gy, gm, _, _ = _interpolate(
                ab_nodes, xi_nodes, eta_nodes, phi_nodes, values, at_ab, ab, h * xi, h * eta,
                h * phi,
            )  # fmt: skip
            rx, ry, rm = rigid_slip_limit_nb(ab, xi, eta, phi, nx, ny)
            fx = _ray(fx, gx, rx, t)
            fy = _ray(fy, gy, ry, t)
            fm = _ray(fm, gm, rm, t)
            fx, fy = _coulomb_bound(fx, fy)
            adh *= t
        return mun * fx, mun * fy, mun * c * fm, adh
    c11, c22, c23, _ = kalker_coefficients_nb(ab, poisson_ratio)
    return fastsim_forces_nb(
        a, b, normal_load, mu, shear_modulus, c11, c22, c23, vx, vy, spin, nx, ny, False
    )


def table_at(table: CreepTable, a_over_b: float) -> np.ndarray:
    """The table interpolated in a/b at ``a_over_b`` (inside the table): (n_xi, n_eta,
    n_phi, 4), the cubic Lagrange weights of the a/b axis (``table_forces_ref``'s) applied
    once, so that a contact whose a/b never changes reads 64 nodes per lookup, not 256."""
    ab = float(a_over_b)
    if not (table.a_over_b[0] <= ab <= table.a_over_b[-1]):
        raise ContactInputError(
            f"a/b = {ab:.4g} is outside the creep table [{table.a_over_b[0]:g}, "
            f"{table.a_over_b[-1]:g}]"
        )
    idx, w = _lagrange_axis(table.a_over_b, ab)
    out = np.zeros(table.values.shape[1:])
    for i, wi in zip(idx, w, strict=True):
        out += wi * table.values[i]
    return out


def rigid_slip_limit_ref(
    a_over_b: float, xi: float, eta: float, phi: float, nx: int, ny: int
) -> tuple[float, float, float]:
    """Readable twin of ``rigid_slip_limit_nb`` on ``exact.grid.strip_grid``."""
    sg = strip_grid(math.sqrt(a_over_b), 1.0 / math.sqrt(a_over_b), 1.0, nx, ny)
    wx, wy = xi - phi * sg.y, eta + phi * sg.x
    r = np.hypot(wx, wy)
    with np.errstate(invalid="ignore", divide="ignore"):
        ux, uy = np.where(r > 0, wx / r, 0.0), np.where(r > 0, wy / r, 0.0)
    f = sg.pressure * sg.area  # sums to N = 1
    return (
        -float((f * ux).sum()),
        -float((f * uy).sum()),
        -float((f * (sg.x * uy - sg.y * ux)).sum()),
    )


def table_law_ref(
    table: CreepTable,
    a: float,
    b: float,
    normal_load: float,
    mu: float,
    shear_modulus: float,
    poisson_ratio: float,
    vx: float,
    vy: float,
    spin: float,
    nx: int,
    ny: int,
) -> tuple[float, float, float, float]:
    """Readable twin of ``table_law_nb`` on a ``CreepTable`` (``table_forces_ref``,
    ``rigid_slip_limit_ref``, ``fastsim_ref``)."""
    c = math.sqrt(a * b)
    k = shear_modulus * c**2 / (mu * normal_load)
    t_ = table
    q = np.array([k * vx, k * vy, k * c * spin])
    mun = mu * normal_load
    lo, hi = float(t_.a_over_b[0]), float(t_.a_over_b[-1])
    ab = a / b
    if lo * (1.0 - AB_ROUND_OFF) <= ab <= hi * (1.0 + AB_ROUND_OFF):  # round-off: on the ends
        ab = min(max(ab, lo), hi)
        r = q * (-1.0 if q[2] < 0 else 1.0)  # the symmetry phi' >= 0
        lim = np.array([t_.xi[-1], t_.eta[-1] if r[1] >= 0 else t_.eta[0], t_.phi[-1]])
        ratios = [lim[i] / abs(r[i]) if i != 1 else lim[1] / r[1] for i in range(3) if r[i] != 0]
        t = min([1.0] + [v for v in ratios if v < 1.0])
        t = t * (1.0 - 1e-12) if t < 1.0 else 1.0
        fx, fy, fm, adh, _ = table_forces_ref(t_, ab, t * q[0], t * q[1], t * q[2])
        if t < 1.0:
            h = RAY_INNER * t
            inner = table_forces_ref(t_, ab, h * q[0], h * q[1], h * q[2])[:3]
            rig = rigid_slip_limit_ref(ab, q[0], q[1], q[2], nx, ny)
            out = []
            lam = 1.0 / t
            for e, i, rv in zip((fx, fy, fm), inner, rig, strict=True):
                big_a, big_b = np.linalg.solve([[1.0, 1.0], [1.0, 1.0 / RAY_INNER]],
                                               [e - rv, RAY_INNER * (i - rv)])  # fmt: skip
                out.append(rv + (big_a + big_b / lam) / lam)
            fx, fy, fm = out
            norm = math.hypot(fx, fy)
            if norm > 1.0:
                fx, fy = fx / norm, fy / norm
            adh *= t
        return mun * fx, mun * fy, mun * c * fm, adh
    c11, c22, c23, _ = kalker_coefficients(a / b, poisson_ratio)
    res = fastsim_ref(a, b, normal_load, mu, shear_modulus, c11, c22, c23, vx, vy, spin, nx, ny)
    return res.tx, res.ty, res.mz, res.adhesion_fraction


@dataclass(frozen=True)
class TableLaw:
    """The table law (module docstring); beyond the tabulated creepages the ray to full slip
    (rigid-slip sums on 20 x 20 strips)."""

    youngs_modulus: float  # E [Pa]
    poisson_ratio: float  # nu [-], must equal the table's
    table: CreepTable | None = None  # from load_creep_table; the application passes its file

    def forces(
        self,
        semi_axis_a: float,
        semi_axis_b: float,
        normal_load: float,
        friction_coefficient: float,
        creepage_x: float,
        creepage_y: float,
        spin: float,
    ) -> CreepForces:
        """See ``contact_plugin.mechanics.creep.CreepForceModel.forces``."""
        t = self.table
        if t is None:
            raise ContactInputError(
                "the table law needs its table: load_creep_table(models/tables/creep_table.npz)"
            )
        a, b, n, mu, vx, vy, sp = validated_inputs(
            semi_axis_a, semi_axis_b, normal_load, friction_coefficient, creepage_x, creepage_y,
            spin,
        )  # fmt: skip
        e = require_positive("youngs_modulus", self.youngs_modulus)
        nu = float(self.poisson_ratio)
        if abs(nu - t.poisson_ratio) > 1e-9:
            raise ContactInputError(
                f"poisson_ratio = {nu:g} but the creep table was built for {t.poisson_ratio:g}; "
                "rebuild it with scripts/build_creep_table.py --nu"
            )
        ab = a / b
        lo, hi = float(t.a_over_b[0]), float(t.a_over_b[-1])
        if not (lo * (1.0 - AB_ROUND_OFF) <= ab <= hi * (1.0 + AB_ROUND_OFF)):
            raise ContactInputError(
                f"a/b = {ab:.4g} is outside the creep table [{t.a_over_b[0]:g}, "
                f"{t.a_over_b[-1]:g}]; use the exact or fastsim law"
            )
        tx, ty, mz, adh = table_law_nb(
            t.a_over_b, t.xi, t.eta, t.phi, t.values, a, b, n, mu, e / (2.0 * (1.0 + nu)), nu,
            vx, vy, sp, 20, 20,
        )  # fmt: skip
        return CreepForces(float(tx), float(ty), float(mz), float(adh))
