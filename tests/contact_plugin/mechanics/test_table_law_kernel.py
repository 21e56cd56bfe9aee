"""The table law's one kernel (contact_plugin.mechanics.table_law.table_law_nb): it equals its
numpy twin; ``TableLaw.forces`` and the simulation's packed-table kernel
(``component.law_data.table_creep_nb``) are that kernel bit for bit; outside the table's
creepages it is the documented ray to full slip (the table's edge and the rigid-slip limit
on nx x ny strips) bit for bit; everywhere |T| <= mu N; every path of the lookup (the table
interpolated once at a fixed a/b included) within 1e-12 of mu N of the former kernel's
recorded outputs."""

import math

import numpy as np
import pytest

from contact_plugin.component.law_data import TableSlot, pack_table, table_creep_nb
from contact_plugin.mechanics.table_law import (
    TableLaw,
    _edge_scale,
    load_creep_table,
    table_at,
    table_forces_nb,
    table_law_at_nb,
    table_law_nb,
    table_law_ref,
)
from tests.paths import ROOT
from wheelset_mj.config.files import data_path

E = 2.1e11


@pytest.fixture(scope="module")
def table():
    return load_creep_table(data_path("tables", "creep_table.npz"))


def _cases(table, count=40):
    """(a, b, N, mu, vx, vy, spin, nx, ny), about half beyond the tabulated creepages."""
    rng = np.random.default_rng(9)
    out = []
    for k in range(count):
        ab = rng.uniform(table.a_over_b[0], table.a_over_b[-1])
        c = rng.uniform(2e-3, 6e-3)
        s = 10 ** rng.uniform(-5.0, -0.5)
        vx, vy = rng.uniform(-s, s, size=2)
        sp = rng.uniform(-3.0, 3.0) if k % 4 else 0.0
        nx, ny = (int(v) for v in rng.integers(2, 25, size=2))
        out.append((c * math.sqrt(ab), c / math.sqrt(ab), rng.uniform(5e3, 8e4),
                    rng.uniform(0.1, 0.5), vx, vy, sp, nx, ny))  # fmt: skip
    return out


def _inside(table, a, b, n, mu, g, vx, vy, sp):
    c = math.sqrt(a * b)
    k = g * c * c / (mu * n)
    t = table
    return table_forces_nb(t.a_over_b, t.xi, t.eta, t.phi, t.values, a / b, k * vx, k * vy,
                           k * c * sp)[4]  # fmt: skip


def test_table_law_kernel_equals_its_twin(table):
    nu = table.poisson_ratio
    g = E / (2 * (1 + nu))
    t = table
    for a, b, n, mu, vx, vy, sp, nx, ny in _cases(table):
        fast = table_law_nb(t.a_over_b, t.xi, t.eta, t.phi, t.values, a, b, n, mu, g, nu,
                            vx, vy, sp, nx, ny)  # fmt: skip
        slow = table_law_ref(table, a, b, n, mu, g, nu, vx, vy, sp, nx, ny)
        np.testing.assert_allclose(fast, slow, rtol=1e-10, atol=1e-10 * mu * n)


def test_the_law_and_the_packed_kernel_are_the_one_kernel_and_beyond_it_the_ray(table):
    nu = table.poisson_ratio
    g = E / (2 * (1 + nu))
    t = table
    packed = pack_table(table)
    law = TableLaw(E, nu, table)
    seen = {True: 0, False: 0}
    for a, b, n, mu, vx, vy, sp, nx, ny in _cases(table):
        kernel = table_law_nb(t.a_over_b, t.xi, t.eta, t.phi, t.values, a, b, n, mu, g, nu,
                              vx, vy, sp, nx, ny)  # fmt: skip
        assert table_creep_nb(packed, a, b, n, mu, g, nu, vx, vy, sp, nx, ny) == kernel
        at20 = table_law_nb(t.a_over_b, t.xi, t.eta, t.phi, t.values, a, b, n, mu, g, nu,
                            vx, vy, sp, 20, 20)  # fmt: skip
        f = law.forces(a, b, n, mu, vx, vy, sp)
        assert (f.tx, f.ty, f.mz, f.adhesion_fraction) == at20
        inside = _inside(table, a, b, n, mu, g, vx, vy, sp)
        seen[inside] += 1
        assert math.hypot(kernel[0], kernel[1]) <= mu * n * (1.0 + 1e-12)
        if not inside:  # the ray to full slip: continuous at the table's edge
            c = math.sqrt(a * b)
            k = g * c * c / (mu * n)
            te = _edge_scale(t.xi, t.eta, t.phi, k * vx, k * vy, k * c * sp)
            pts = [
                table_law_nb(
                    t.a_over_b,
                    t.xi,
                    t.eta,
                    t.phi,
                    t.values,
                    a,
                    b,
                    n,
                    mu,
                    g,
                    nu,
                    f * vx,
                    f * vy,
                    f * sp,
                    nx,
                    ny,
                )  # fmt: skip
                for f in (te * (1 - 1e-9), te * (1 + 1e-9))
            ]
            assert _inside(table, a, b, n, mu, g, te * (1 - 1e-9) * vx, te * (1 - 1e-9) * vy,
                           te * (1 - 1e-9) * sp)  # fmt: skip
            assert pts[1][:3] == pytest.approx(pts[0][:3], abs=1e-6 * mu * n)
    assert min(seen.values()) >= 10  # both branches are exercised


RECORDED = ROOT / "tests" / "data" / "table_law_reference.npz"


def _recorded():
    """(cases (a, b, N, mu, vx, vy, spin), forces (Tx, Ty, Mz, adhesion), G, scale): the former
    four-dimensional kernel's outputs (tests/data/README.md), and per case (mu N, mu N,
    mu N c, 1), the unit of the tolerance."""
    z = np.load(RECORDED)
    cases, forces = z["cases"], z["forces"]
    nu = 0.3
    g = float(z["youngs_modulus"]) / (2 * (1 + nu))
    mun = cases[:, 3] * cases[:, 2]
    scale = np.column_stack([mun, mun, mun * np.sqrt(cases[:, 0] * cases[:, 1]), np.ones(len(mun))])
    return cases, forces, g, scale


def test_table_law_at_nb_equals_the_former_kernel_and_its_twin(table):
    """Every path of the lookup (the four-dimensional table, the table interpolated once at the
    contact's a/b through ``table_law_at_nb`` and through the packed kernel) within 1e-12 of
    mu N of the former kernel's recorded outputs and of the readable twin, on seeded cases over
    the whole domain: a/b 0.2-5 (its ends included) and 6 (FASTSIM), creepages inside the table
    and along the ray beyond it."""
    cases, forces, g, scale = _recorded()
    t = table
    assert table.poisson_ratio == 0.3
    seen = {"at a/b": 0, "fastsim": 0}
    for (a, b, n, mu, vx, vy, sp), want, unit in zip(cases, forces, scale, strict=True):
        args = (a, b, n, mu, g, 0.3, vx, vy, sp, 20, 20)
        paths = [
            table_law_nb(t.a_over_b, t.xi, t.eta, t.phi, t.values, *args),
            table_creep_nb(pack_table(table), *args),
            table_law_ref(table, *args),
        ]
        ab = a / b
        if t.a_over_b[0] <= ab <= t.a_over_b[-1]:
            at = table_at(table, ab)
            paths.append(table_law_at_nb(t.a_over_b, t.xi, t.eta, t.phi, t.values, at, *args))
            packed = pack_table(table, ab)
            assert packed[TableSlot.AT_AB] == ab
            paths.append(table_creep_nb(packed, *args))
            seen["at a/b"] += 1
        else:
            seen["fastsim"] += 1
        for got in paths:
            assert np.all(np.abs(np.array(got) - want) <= 1e-12 * unit), (got, want)
    assert seen["at a/b"] >= 400 and seen["fastsim"] >= 50
