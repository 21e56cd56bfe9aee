"""The FASTSIM and FaStrip kernels give the numbers they gave before their per-cell work was cut
(commit b0560ea): within 1e-12 of mu N on the forces, 1e-12 of mu N sqrt(a b) on the moment and
1e-12 on the adhesion fraction, over seeded random patches (a/b 0.1-10 for FASTSIM, 0.2-5 for
FaStrip), loads, friction, creepages from full adhesion to full slip, spin, both traction
bounds, both flexibility rules and grids of one to three stack blocks, the simulation's 20 x 20
grid among them. The reference numbers are tests/data/grid_laws_reference.npz, written by
``record()`` below at that commit (running this module as a script rewrites it: do that only
at that commit)."""

from __future__ import annotations

import numpy as np
import pytest

from contact_plugin.mechanics.fastrip import fastrip_forces_nb, fastrip_nb
from contact_plugin.mechanics.fastsim import fastsim_forces_nb, fastsim_full_nb, strip_march_nb
from contact_plugin.mechanics.fastsim_scratch import SCRATCH
from contact_plugin.mechanics.kalker import kalker_coefficients
from tests.paths import ROOT

REFERENCE = ROOT / "tests" / "data" / "grid_laws_reference.npz"
E, NU = 2.1e11, 0.3
G = E / (2.0 * (1.0 + NU))
VARIANTS = ((False, False), (True, False), (False, True), (True, True))  # (weighted, elliptic)


def cases(count: int, seed: int) -> np.ndarray:
    """(count, 9) rows a, b [m], N [N], mu, vx, vy [-], spin [1/m], nx, ny; every third row on
    the 20 x 20 grid."""
    rng = np.random.default_rng(seed)
    rows = np.empty((count, 9))
    for k in range(count):
        b = 10 ** rng.uniform(-3.3, -2.0)
        a = b * 10 ** rng.uniform(-1.0, 1.0)
        n = 10 ** rng.uniform(3.0, 5.0)
        mu = rng.uniform(0.05, 0.6)
        s = 10 ** rng.uniform(-7.0, -0.5)
        vx, vy = rng.uniform(-s, s, size=2)
        sp = rng.uniform(-3.0, 3.0) * 10 ** rng.uniform(-3.0, 0.0) * (k % 5 != 0)
        nx = int(rng.integers(1, 41))
        ny = int(rng.choice([1, 2, 7, 20, SCRATCH, SCRATCH + 1, 2 * SCRATCH + 5]))
        if k % 3 == 0:
            nx = ny = 20
        rows[k] = (a, b, n, mu, vx, vy, sp, nx, ny)
    return rows


def _fastsim(row: np.ndarray, weighted: bool, elliptic: bool) -> tuple[float, ...]:
    a, b, n, mu, vx, vy, sp, nx, ny = row
    c11, c22, c23, _ = kalker_coefficients(a / b, NU)
    none = np.empty((0, 0))
    return strip_march_nb(a, b, n, mu, G, c11, c22, c23, vx, vy, sp, int(nx), int(ny), weighted,
                          elliptic, none, none, none, none, none, none)  # fmt: skip


def _fastrip(row: np.ndarray) -> tuple[float, ...]:
    a, b, n, mu, vx, vy, sp, nx, ny = row
    c11, c22, c23, _ = kalker_coefficients(a / b, NU)
    return fastrip_forces_nb(a, b, n, mu, G, c11, c22, c23, vx, vy, sp, int(nx), int(ny))


def fastrip_cases() -> np.ndarray:
    """FaStrip's rows: a/b within 0.2-5 (the range its tests cover)."""
    rows = cases(400, 31)
    return rows[(rows[:, 0] / rows[:, 1] >= 0.2) & (rows[:, 0] / rows[:, 1] <= 5.0)]


def record() -> None:
    """Write REFERENCE from the kernels of the checkout (only at commit b0560ea)."""
    out: dict[str, np.ndarray] = {}
    for weighted, elliptic in VARIANTS:
        rows = cases(300, 7 + 2 * weighted + elliptic)
        out[f"fastsim_{int(weighted)}{int(elliptic)}_in"] = rows
        out[f"fastsim_{int(weighted)}{int(elliptic)}_out"] = np.array(
            [_fastsim(r, weighted, elliptic) for r in rows]
        )
    rows = fastrip_cases()
    out["fastrip_in"] = rows
    out["fastrip_out"] = np.array([_fastrip(r) for r in rows])
    np.savez_compressed(REFERENCE, **out)


def _assert_close(rows: np.ndarray, got: np.ndarray, want: np.ndarray) -> None:
    a, b, n, mu = rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3]
    force = mu * n
    assert np.all(np.abs(got[:, 0] - want[:, 0]) <= 1e-12 * force)
    assert np.all(np.abs(got[:, 1] - want[:, 1]) <= 1e-12 * force)
    assert np.all(np.abs(got[:, 2] - want[:, 2]) <= 1e-12 * force * np.sqrt(a * b))
    assert np.all(np.abs(got[:, 3] - want[:, 3]) <= 1e-12)


@pytest.mark.parametrize(("weighted", "elliptic"), VARIANTS)
def test_fastsim_kernels_give_the_recorded_numbers(weighted: bool, elliptic: bool) -> None:
    ref = np.load(REFERENCE)
    key = f"fastsim_{int(weighted)}{int(elliptic)}"
    rows, want = ref[f"{key}_in"], ref[f"{key}_out"]
    got = np.array([_fastsim(r, weighted, elliptic) for r in rows])
    _assert_close(rows, got, want)
    if not elliptic:  # the two parabolic entries are the same march
        forces = np.array([fastsim_forces_nb(*_entry(r), weighted) for r in rows])
        none = np.empty((0, 0))
        full = np.array([fastsim_full_nb(*_entry(r), weighted, none, none, none, none, none,
                                         none) for r in rows])  # fmt: skip
        np.testing.assert_array_equal(forces, got)
        np.testing.assert_array_equal(full, got)


def test_fastrip_kernels_give_the_recorded_numbers() -> None:
    ref = np.load(REFERENCE)
    rows, want = ref["fastrip_in"], ref["fastrip_out"]
    got = np.array([_fastrip(r) for r in rows])
    _assert_close(rows, got, want)
    none = np.empty((0, 0))
    full = np.array([fastrip_nb(*_entry(r), none, none, none, none, none, none) for r in rows])
    np.testing.assert_array_equal(full, got)


def _entry(row: np.ndarray) -> tuple[float | int, ...]:
    a, b, n, mu, vx, vy, sp, nx, ny = row
    c11, c22, c23, _ = kalker_coefficients(a / b, NU)
    return (a, b, n, mu, G, c11, c22, c23, vx, vy, sp, int(nx), int(ny))


if __name__ == "__main__":
    record()
