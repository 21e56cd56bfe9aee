"""The four-lane contraction of the table law equals its plain twin bit for bit."""

from __future__ import annotations

import numpy as np
from numba import njit

from contact_plugin.mechanics.lanes import contract_4x4x4, contract_4x4x4_ref


@njit(cache=False)
def _flat(a, base, sj, sk, b, c, d):  # type: ignore[no-untyped-def]
    return contract_4x4x4(a, base, sj, sk, b, c, d)


@njit(cache=False)
def _plane(a5, i, base, sj, sk, b, c, d):  # type: ignore[no-untyped-def]
    return contract_4x4x4(a5[i], base, sj, sk, b, c, d)


def test_contraction_equals_its_twin_bit_for_bit():
    """Random nodes, weights and strides: the vector lanes do the twin's operations in the
    twin's order (no reassociation, no fused multiply-add), so the results are equal, on a
    flat array and on a plane of a five-dimensional one (the table's two shapes)."""
    rng = np.random.default_rng(1)
    flat = rng.normal(size=5000)
    for _ in range(200):
        b, c, d = (tuple(float(x) for x in rng.normal(size=4)) for _ in range(3))
        sk = 4 * int(rng.integers(4, 8))
        sj = sk * int(rng.integers(4, 8))
        base = int(rng.integers(0, 500))
        want = contract_4x4x4_ref(flat, base, sj, sk, b, c, d)
        assert _flat(flat, base, sj, sk, b, c, d) == want
    table = rng.normal(size=(3, 6, 7, 8, 4))
    base = 4 * (8 * (7 * 2 + 3) + 1)
    want = contract_4x4x4_ref(table[1].ravel(), base, 7 * 8 * 4, 8 * 4, b, c, d)
    assert _plane(table, 1, base, 7 * 8 * 4, 8 * 4, b, c, d) == want


def test_contraction_of_a_polynomial_is_exact_interpolation():
    """Nodes of f(x, y, z) = x^3 - 2 y^2 z + z^3 (cubic in each axis) on a 4 x 4 x 4 grid with
    Lagrange weights at a point: the contraction is f at the point (Lagrange interpolation
    of degree 3 reproduces a cubic), in each of the four lanes (the lanes scaled 1..4)."""
    x = np.array([0.0, 0.5, 1.5, 2.0])
    point = (0.7, 1.2, 0.3)

    def weights(v: float) -> tuple[float, float, float, float]:
        w = [np.prod([(v - x[m]) / (x[j] - x[m]) for m in range(4) if m != j]) for j in range(4)]
        return float(w[0]), float(w[1]), float(w[2]), float(w[3])

    f = x[:, None, None] ** 3 - 2 * x[None, :, None] ** 2 * x[None, None, :] + x[None, None, :] ** 3
    nodes = np.ascontiguousarray(f[..., None] * np.arange(1.0, 5.0))
    got = _flat(nodes.ravel(), 0, 64, 16, *(weights(v) for v in point))
    px, py, pz = point
    exact = px**3 - 2 * py**2 * pz + pz**3
    np.testing.assert_allclose(got, exact * np.arange(1.0, 5.0), rtol=1e-13, atol=1e-13)
