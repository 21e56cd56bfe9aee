"""The table law inside a model: the creep table packed as a flat array, and its kernel.

The table law (``contact_plugin.mechanics.table_law``) interpolates normalised exact-solver
forces; in a model its ``CreepTable`` is packed into the pair's law data (``pack_table``), a
flat float64 array stored once per model in the contact block's extra part
(``contact_plugin.component.pairs``, ``PairSlot.LAW``), so the table, like every other
parameter, lives in the model and not in a Python global. (A global array would also work: numba
freezes a global array into the compiled code as a constant; the 377 kB table would then be
compiled into every kernel that reads it and into their cache files, and a second table in the
same process would need a second compilation. The per-model array avoids both.)

Layout (``TableSlot``): the header ``[n_ab, n_xi, n_eta, n_phi, nu, TABLE_LAYOUT, at_ab]``,
then the nodes of a/b, xi', eta', phi'; when at_ab > 0 the table interpolated in a/b at at_ab
(n_xi, n_eta, n_phi, 4) (``table_law.table_at``: ``build_contact_setup`` packs it at the
pair's nominal a/b = A1/B1, which a pair of fixed patch shape keeps for the whole run); then
the values (n_ab, n_xi, n_eta, n_phi, 4), all in C order. A lookup at a / b within
``AT_AB_MATCH`` of at_ab reads the 64 nodes around it in the interpolated table, any other
(a profile pair's contact points) the 256 of the four-dimensional one; the two agree within
a few 1e-15 of mu N. With the table at at_ab come, after the values, the search data of the
xi', eta' and phi' axes (``_search_data``: m uniform cells over the axis, each with the interval
below its lower end, then the four Lagrange denominators 1 / D_j of every four-node stencil),
so that a lookup at at_ab finds each interval in a step or two and divides nowhere; the header
holds the array's whole length (SIZE) and the offsets of the table at at_ab and of the search
data, so that lookup indexes the array directly, with no view. A table with an axis of fewer
than four nodes is packed without the table at at_ab and the search data.

``table_creep_nb`` is the law from the packed array: the table law's own kernel
(``table_law.table_law_nb``: the normalisation of its module docstring, ``table_forces_nb``'s
interpolation, beyond the tabulated creepages the ray to full slip, and outside its a/b range
its documented fallback, FASTSIM on the pair's grid (``ContactParam.NX``, ``NY``; 20 x 20 by
default, the table law's))
on the unpacked views; ``table_creep_ref`` is its twin on the unpacked table
(``table_law.table_law_ref``). An array too short to be a table, or of another layout (its
LAYOUT slot not ``TABLE_LAYOUT``: the five-number header before it, layout 2 without the
search data), gives NaN forces (a table
law without its table is never silently another law).
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

from contact_plugin.component.views import _view5
from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.lanes import contract_4x4x4
from contact_plugin.mechanics.table_law import (
    RAY_INNER,
    CreepTable,
    _coulomb_bound,
    _fold_symmetries,
    _ray,
    rigid_slip_limit_nb,
    table_at,
    table_law_at_nb,
    table_law_ref,
)

# table_law_at_nb called, not inlined: the four-dimensional path (a/b away from AT_AB) is
# compiled once, not again in the caller's IR (a call costs a few ns of its ~750)
_table_law_call = njit(cache=True)(table_law_at_nb.py_func)

__all__ = [
    "AT_AB_MATCH",
    "TABLE_HEADER",
    "TABLE_LAYOUT",
    "TableSlot",
    "pack_table",
    "table_creep_nb",
    "table_creep_ref",
    "unpack_table",
]


class TableSlot(IntEnum):
    """Header of a packed creep table."""

    N_AB = 0  # nodes of a/b
    N_XI = 1  # nodes of xi'
    N_ETA = 2  # nodes of eta'
    N_PHI = 3  # nodes of phi'
    NU = 4  # Poisson's ratio of the table [-]
    LAYOUT = 5  # TABLE_LAYOUT: this layout (an array of another is refused: NaN forces)
    AT_AB = 6  # a/b of the table interpolated in a/b after the nodes; 0: none [-]
    SIZE = 7  # length of the whole packed array (shorter: NaN forces)
    AT = 8  # offset of the table at AT_AB (when AT_AB > 0)
    XI_SEARCH = 9  # offsets of the xi', eta', phi' search data (when AT_AB > 0)
    ETA_SEARCH = 10
    PHI_SEARCH = 11


TABLE_HEADER = len(TableSlot)
TABLE_LAYOUT = 3.0  # the layout of this module's docstring
# a/b within this (relative) of the header's AT_AB reads the table interpolated at it; a pair
# whose patch shape is fixed computes a/b = A1 N^(1/3) / (B1 N^(1/3)) within a few ulp of it
AT_AB_MATCH = 1e-13
SEARCH_CELLS_MAX = 1024  # cells of an axis's interval index (module docstring)


def pack_table(table: CreepTable, a_over_b: float | None = None) -> np.ndarray:
    """The flat array of ``table`` (``TableSlot`` layout); with ``a_over_b`` (inside the
    table) also the table interpolated in a/b at it (``table_law.table_at``), which the
    kernel reads for a contact of that a/b (a pair whose patch shape is fixed)."""
    head = [table.a_over_b.size, table.xi.size, table.eta.size, table.phi.size]
    at_ab = 0.0 if a_over_b is None else float(a_over_b)
    small = min(head[1:]) < 4  # an axis of fewer than four nodes: the 4-D lookup's own loop
    if small:
        at_ab = 0.0
    parts = [np.asarray(x, dtype=float) for x in (table.a_over_b, table.xi, table.eta, table.phi)]
    o = TABLE_HEADER + sum(x.size for x in parts)
    at, search = 0, [0, 0, 0]
    if at_ab > 0.0:
        at = o
        parts.append(table_at(table, at_ab).ravel())
        o += parts[-1].size
    parts.append(np.ascontiguousarray(table.values, dtype=float).ravel())
    o += parts[-1].size
    if at_ab > 0.0:
        for axis, nodes in enumerate((table.xi, table.eta, table.phi)):
            search[axis] = o
            parts.append(_search_data(np.asarray(nodes, dtype=float)))
            o += parts[-1].size
    header = [*head, table.poisson_ratio, TABLE_LAYOUT, at_ab, o, at, *search]
    return np.concatenate([np.array(header, dtype=float), *parts])


def _search_data(nodes: np.ndarray) -> np.ndarray:
    """One axis's search data (module docstring): [m, m / (x_n - x_0)], the m cells' first
    guesses of the interval (the number of nodes below the cell's lower end, less one), then
    for each start s of a four-node stencil the four 1 / D_j, D_j = prod_{k != j} (x_j - x_k)
    over the nodes s..s+3 (Lagrange's denominators)."""
    n = nodes.size
    span = float(nodes[-1] - nodes[0])
    m = int(min(SEARCH_CELLS_MAX, max(1, math.ceil(4.0 * span / float(np.diff(nodes).min())))))
    scale = m / span
    lower = nodes[0] + np.arange(m) / scale
    guess = np.searchsorted(nodes, lower, side="left") - 1.0
    inv = np.empty((n - 3, 4))
    for s in range(n - 3):
        x = nodes[s : s + 4]
        for j in range(4):
            inv[s, j] = 1.0 / float(np.prod([x[j] - x[k] for k in range(4) if k != j]))
    return np.concatenate([[m, scale], guess, inv.ravel()])


def unpack_table(law: np.ndarray) -> CreepTable:
    """The ``CreepTable`` of a packed array (copies; the table at one a/b is left out: it is
    the table's own interpolation)."""
    na, nx, ne, npf = (int(law[s]) for s in (TableSlot.N_AB, TableSlot.N_XI, TableSlot.N_ETA,
                                              TableSlot.N_PHI))  # fmt: skip
    o = TABLE_HEADER
    axes = []
    for n in (na, nx, ne, npf):
        axes.append(np.array(law[o : o + n], dtype=float))
        o += n
    if law[TableSlot.AT_AB] > 0.0:
        o += nx * ne * npf * 4
    values = np.array(law[o : o + na * nx * ne * npf * 4], dtype=float).reshape(na, nx, ne, npf, 4)
    ab, xi, eta, phi = axes
    return CreepTable(ab, xi, eta, phi, values, float(law[TableSlot.NU]), (0, 0))


@njit(cache=True)
def table_creep_nb(law, a, b, normal_load, mu, shear_modulus, poisson_ratio, vx, vy, spin, nx, ny):
    """(Tx [N], Ty [N], Mz [N m], adhesion) of the table law from the packed table ``law``;
    semi-axes a, b [m], N [N] > 0, mu [-], G [Pa], nu [-], creepages vx, vy [-], spin [1/m];
    FASTSIM nx x ny outside the table's a/b range (module docstring). For a / b within
    ``AT_AB_MATCH`` of the header's AT_AB the table interpolated at it is read (64 nodes per
    lookup, not 256). NaN for a ``law`` of another layout or too short for its header's
    counts."""
    if (
        law.shape[0] < TABLE_HEADER
        or law[TableSlot.LAYOUT] != TABLE_LAYOUT
        or not law.shape[0] >= law[TableSlot.SIZE]
    ):
        return math.nan, math.nan, math.nan, math.nan
    at_ab = law[TableSlot.AT_AB]
    if at_ab > 0.0 and abs(a / b - at_ab) <= AT_AB_MATCH * at_ab:
        return _law_at_ab(law, a, b, normal_load, mu, shear_modulus, vx, vy, spin, nx, ny)
    na = int(law[TableSlot.N_AB])
    nxi = int(law[TableSlot.N_XI])
    ne = int(law[TableSlot.N_ETA])
    nphi = int(law[TableSlot.N_PHI])
    o = TABLE_HEADER
    ab_nodes = law[o : o + na]
    o += na
    xi_nodes = law[o : o + nxi]
    o += nxi
    eta_nodes = law[o : o + ne]
    o += ne
    phi_nodes = law[o : o + nphi]
    o += nphi
    plane = float(nxi) * float(ne) * float(nphi) * 4.0
    cells = float(na) * plane + (plane if at_ab > 0.0 else 0.0)
    if min(na, nxi, ne, nphi) < 1 or not cells <= law.shape[0] - o:
        return math.nan, math.nan, math.nan, math.nan
    at = _view5(law, o, 1, 0, ne, nphi, 4)[0]  # empty: the four-dimensional table
    if at_ab > 0.0:
        o += nxi * ne * nphi * 4
    values = _view5(law, o, na, nxi, ne, nphi, 4)  # no reshape per call (component.views)
    return _table_law_call(
        ab_nodes, xi_nodes, eta_nodes, phi_nodes, values, at, a, b, normal_load, mu,
        shear_modulus, poisson_ratio, vx, vy, spin, nx, ny,
    )  # fmt: skip


@njit(cache=True, inline="always")
def _stencil_at(law, nodes, n, search, v):
    """``table_law._stencil`` on the packed array: (start, w0, w1, w2, w3) of the four nodes
    law[nodes + start ...] around v (start = -1 off the axis) from the axis's search data at
    ``search`` (``_search_data``): the interval from the cell index and one comparison (the
    loops after it step only where round-off put v in the cell beside its own, to keep
    searchsorted's interval exactly), and the stored Lagrange denominators."""
    x_lo = law[nodes]
    if not (x_lo <= v <= law[nodes + n - 1]):
        return -1, 0.0, 0.0, 0.0, 0.0
    m = int(law[search])
    cell = min(int((v - x_lo) * law[search + 1]), m - 1)
    i = int(law[search + 2 + cell])  # the last node below the cell's lower end (-1: none)
    # a cell is at most a quarter of the closest nodes' spacing (below SEARCH_CELLS_MAX cells):
    # one node at most between its lower end and v (a select, not a branch); the loops mend
    # round-off and wider cells
    i += 1 if law[nodes + i + 1] < v else 0
    while i >= 0 and law[nodes + i] >= v:
        i -= 1
    while i + 1 < n and law[nodes + i + 1] < v:
        i += 1
    start = min(max(i - 1, 0), n - 4)
    p = nodes + start
    d0, d1, d2, d3 = v - law[p], v - law[p + 1], v - law[p + 2], v - law[p + 3]
    q = search + 2 + m + 4 * start
    d01, d23 = d0 * d1, d2 * d3
    return (
        start,
        d1 * d23 * law[q],
        d0 * d23 * law[q + 1],
        d01 * d3 * law[q + 2],
        d01 * d2 * law[q + 3],
    )


@njit(cache=True, _nrt=False)  # called (three sites), no reference counts
def _forces_at_ab(law, xi, eta, phi):
    """``table_law.table_forces_nb`` on the packed table at the pair's a/b: the symmetries,
    the three stencils, the 4 x 4 x 4 nodes contracted axis by axis with the four outputs in
    the four lanes of a vector (``lanes.contract_4x4x4``, also ``table_law._block``'s), the
    Coulomb bound; zeros off the table."""
    xi, eta, phi, s_all, s_x = _fold_symmetries(xi, eta, phi)
    nxi, ne, nphi = int(law[TableSlot.N_XI]), int(law[TableSlot.N_ETA]), int(law[TableSlot.N_PHI])
    o_xi = TABLE_HEADER + int(law[TableSlot.N_AB])
    i1, b0, b1, b2, b3 = _stencil_at(law, o_xi, nxi, int(law[TableSlot.XI_SEARCH]), xi)
    i2, c0, c1, c2, c3 = _stencil_at(law, o_xi + nxi, ne, int(law[TableSlot.ETA_SEARCH]), eta)
    i3, d0, d1, d2, d3 = _stencil_at(
        law, o_xi + nxi + ne, nphi, int(law[TableSlot.PHI_SEARCH]), phi
    )
    if i1 < 0 or i2 < 0 or i3 < 0:
        return 0.0, 0.0, 0.0, 0.0
    row = nphi * 4
    base = int(law[TableSlot.AT]) + ((i1 * ne + i2) * nphi + i3) * 4
    o0, o1, o2, o3 = contract_4x4x4(
        law, base, ne * row, row, (b0, b1, b2, b3), (c0, c1, c2, c3), (d0, d1, d2, d3)
    )
    o0, o1 = _coulomb_bound(o0, o1)
    return s_all * s_x * o0, s_all * o1, s_all * o2, o3


@njit(cache=True, inline="always")
def _law_at_ab(law, a, b, normal_load, mu, shear_modulus, vx, vy, spin, nx, ny):
    """``table_law.table_law_at_nb`` for a / b at the header's AT_AB (inside the table by
    ``pack_table``): the same normalisation, edge scale and ray, on the packed array."""
    c = math.sqrt(a * b)
    k = shear_modulus * c * c / (mu * normal_load)
    xi, eta, phi = k * vx, k * vy, k * c * spin
    o_xi = TABLE_HEADER + int(law[TableSlot.N_AB])
    nxi, ne = int(law[TableSlot.N_XI]), int(law[TableSlot.N_ETA])
    o_phi = o_xi + nxi + ne
    # table_law._edge_scale on the packed nodes
    sx, sy, sp = (-xi, -eta, -phi) if phi < 0.0 else (xi, eta, phi)
    t = 1.0
    x_hi, e_lo, e_hi = law[o_xi + nxi - 1], law[o_xi + nxi], law[o_phi - 1]
    p_hi = law[o_phi + int(law[TableSlot.N_PHI]) - 1]
    if abs(sx) > x_hi:
        t = min(t, x_hi / abs(sx))
    if sy > e_hi:
        t = min(t, e_hi / sy)
    if sy < e_lo:
        t = min(t, e_lo / sy)
    if sp > p_hi:
        t = min(t, p_hi / sp)
    mun = mu * normal_load
    if t >= 1.0:
        fx, fy, fm, adh = _forces_at_ab(law, xi, eta, phi)
        return mun * fx, mun * fy, mun * c * fm, adh
    t *= 1.0 - 1e-12
    fx, fy, fm, adh = _forces_at_ab(law, t * xi, t * eta, t * phi)
    h = RAY_INNER * t
    gx, gy, gm, _ = _forces_at_ab(law, h * xi, h * eta, h * phi)
    rx, ry, rm = rigid_slip_limit_nb(a / b, xi, eta, phi, nx, ny)
    fx, fy = _coulomb_bound(_ray(fx, gx, rx, t), _ray(fy, gy, ry, t))
    return mun * fx, mun * fy, mun * c * _ray(fm, gm, rm, t), adh * t


# the twin of ``table_creep_nb`` on an unpacked table (the kernel unpacks, then is the table law's)
table_creep_ref = table_law_ref
