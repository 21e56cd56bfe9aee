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
a few 1e-15 of mu N. A table with an axis of fewer than four nodes is packed without it.

``table_creep_nb`` is the law from the packed array: the table law's own kernel
(``table_law.table_law_nb``: the normalisation of its module docstring, ``table_forces_nb``'s
interpolation, beyond the tabulated creepages the ray to full slip, and outside its a/b range
its documented fallback, FASTSIM on the pair's grid (``ContactParam.NX``, ``NY``; 20 x 20 by
default, the table law's))
on the unpacked views; ``table_creep_ref`` is its twin on the unpacked table
(``table_law.table_law_ref``). An array too short to be a table, or of another layout (its
LAYOUT slot not ``TABLE_LAYOUT``: the five-number header before it), gives NaN forces (a table
law without its table is never silently another law).
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

from contact_plugin.component.views import _view5
from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.table_law import CreepTable, table_at, table_law_at_nb, table_law_ref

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


TABLE_HEADER = len(TableSlot)
TABLE_LAYOUT = 2.0  # the layout of this module's docstring
# a/b within this (relative) of the header's AT_AB reads the table interpolated at it; a pair
# whose patch shape is fixed computes a/b = A1 N^(1/3) / (B1 N^(1/3)) within a few ulp of it
AT_AB_MATCH = 1e-13


def pack_table(table: CreepTable, a_over_b: float | None = None) -> np.ndarray:
    """The flat array of ``table`` (``TableSlot`` layout); with ``a_over_b`` (inside the
    table) also the table interpolated in a/b at it (``table_law.table_at``), which the
    kernel reads for a contact of that a/b (a pair whose patch shape is fixed)."""
    head = [table.a_over_b.size, table.xi.size, table.eta.size, table.phi.size]
    at_ab = 0.0 if a_over_b is None else float(a_over_b)
    small = min(head[1:]) < 4  # an axis of fewer than four nodes: the 4-D lookup's own loop
    if small:
        at_ab = 0.0
    parts = [np.array([*head, table.poisson_ratio, TABLE_LAYOUT, at_ab], dtype=float)]
    parts += [np.asarray(x, dtype=float) for x in (table.a_over_b, table.xi, table.eta, table.phi)]
    if at_ab > 0.0:
        parts.append(table_at(table, at_ab).ravel())
    parts.append(np.ascontiguousarray(table.values, dtype=float).ravel())
    return np.concatenate(parts)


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
    if law.shape[0] < TABLE_HEADER or law[TableSlot.LAYOUT] != TABLE_LAYOUT:
        return math.nan, math.nan, math.nan, math.nan
    na = int(law[TableSlot.N_AB])
    nxi = int(law[TableSlot.N_XI])
    ne = int(law[TableSlot.N_ETA])
    nphi = int(law[TableSlot.N_PHI])
    at_ab = law[TableSlot.AT_AB]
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
    plane_size = nxi * ne * nphi * 4
    at = _view5(law, o, 1, 0, ne, nphi, 4)[0]  # empty: the four-dimensional table
    if at_ab > 0.0:
        if abs(a / b - at_ab) <= AT_AB_MATCH * at_ab:
            at = _view5(law, o, 1, nxi, ne, nphi, 4)[0]
        o += plane_size
    values = _view5(law, o, na, nxi, ne, nphi, 4)  # no reshape per call (component.views)
    return table_law_at_nb(
        ab_nodes, xi_nodes, eta_nodes, phi_nodes, values, at, a, b, normal_load, mu,
        shear_modulus, poisson_ratio, vx, vy, spin, nx, ny,
    )  # fmt: skip


# the twin of ``table_creep_nb`` on an unpacked table (the kernel unpacks, then is the table law's)
table_creep_ref = table_law_ref
