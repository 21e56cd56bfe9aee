"""FaStrip (contact_plugin.mechanics.fastrip) against closed forms and Kalker's exact theory.

Closed forms: at small creepage the strip solution integrates to Kalker's linear theory
(Tx = -G a b C11 vx, Ty = -G a b C22 vy - G c^3 C23 phi; the module docstring's proof), and at
large creepage |T| -> mu N. Exact theory: the deviations e_T = |T - T_exact| / (mu N) on pure
creep curves, measured once on the exact solver's 30 x 30 grid (nu = 0.28, mu = 0.3, the
creepage scaled so that s = 1 is Vermeulen-Johnson's saturation point) and held here on a
coarser 24 x 24 reference.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from contact_plugin.component.forces import ContactParam, creep_law_nb, creep_law_ref
from contact_plugin.mechanics.creep import CreepModel, make_creep_model
from contact_plugin.mechanics.fastrip import (
    dissipative_step,
    ellipse_cell,
    fastrip_forces_nb,
    fastrip_nb,
    fastrip_ref,
    peak_pressure,
    upper_angle,
)
from contact_plugin.mechanics.kalker import kalker_coefficients

E, NU, MU, N = 2.1e11, 0.28, 0.3, 1.0e5
G = E / (2.0 * (1.0 + NU))


def _patch(a_over_b: float) -> tuple[float, float, float]:
    """(a, b, c) [m] of a patch with c = sqrt(a b) = 5 mm."""
    b = 5e-3 / math.sqrt(a_over_b)
    a = a_over_b * b
    return a, b, math.sqrt(a * b)


def _args(a_over_b: float, vx: float, vy: float, spin: float, n: int) -> tuple:  # type: ignore[type-arg]
    a, b, _ = _patch(a_over_b)
    c11, c22, c23, _ = kalker_coefficients(a_over_b, NU)
    return (a, b, N, MU, G, c11, c22, c23, vx, vy, spin, n, n)


CASES = [
    (1.0, 1e-3, 0.0, 0.0),
    (0.5, 0.0, 1e-3, 0.0),
    (2.0, 1e-3, 1e-3, 0.5),
    (1.0, 0.0, 0.0, 2.0),  # large spin: |phi^| = 1.6 > 1, every strip keeps FASTSIM's tractions
    (0.7, -4e-4, 2e-3, -3.0),  # |phi^| > 1: the strips keep FASTSIM's tractions
    (1.0, 1e-7, 1e-7, 1e-5),
]


@pytest.mark.parametrize(("ab", "vx", "vy", "spin"), CASES)
def test_kernel_equals_its_twin(ab: float, vx: float, vy: float, spin: float) -> None:
    args = _args(ab, vx, vy, spin, 16)
    ref = fastrip_ref(*args)
    forces = fastrip_forces_nb(*args)
    maps = [np.zeros((16, 16)) for _ in range(6)]
    full = fastrip_nb(*args, *maps)
    scale = MU * N
    assert forces == full
    for got, want in zip(forces, (ref.tx, ref.ty, ref.mz, ref.adhesion_fraction), strict=True):
        assert abs(got - want) <= 1e-10 * scale
    assert ref.px is not None and ref.py is not None and ref.adhesion is not None
    np.testing.assert_allclose(maps[2], ref.px, rtol=0, atol=1e-9 * np.abs(ref.px).max())
    np.testing.assert_allclose(maps[3], ref.py, rtol=0, atol=1e-9 * np.abs(ref.py).max())
    np.testing.assert_array_equal(maps[5] > 0.5, ref.adhesion)


@pytest.mark.parametrize("ab", [0.5, 1.0, 2.0])
def test_small_creepage_is_kalkers_linear_theory(ab: float) -> None:
    """Tx, Ty and the spin's Ty equal Kalker's linear law; the only error is the midpoint rule
    over the strips (the half-length h(y) is a semicircle), falling with the grid."""
    a, b, c = _patch(ab)
    c11, c22, c23, _ = kalker_coefficients(ab, NU)
    for n, tol in ((20, 4e-3), (80, 6e-4)):
        tx = fastrip_forces_nb(*_args(ab, 1e-8, 0.0, 0.0, n))[0]
        ty = fastrip_forces_nb(*_args(ab, 0.0, 1e-8, 0.0, n))[1]
        ty_spin = fastrip_forces_nb(*_args(ab, 0.0, 0.0, 1e-6, n))[1]
        assert tx / (-G * a * b * c11 * 1e-8) == pytest.approx(1.0, abs=tol)
        assert ty / (-G * a * b * c22 * 1e-8) == pytest.approx(1.0, abs=tol)
        assert ty_spin / (-G * c**3 * c23 * 1e-6) == pytest.approx(1.0, abs=tol)


@pytest.mark.parametrize(("vx", "vy"), [(0.05, 0.0), (0.0, -0.05), (0.03, 0.04)])
def test_large_creepage_saturates_at_mu_n(vx: float, vy: float) -> None:
    """Every strip slides: every cell carries mu p (the discrete pressure sums to exactly N),
    so |T| <= mu N on any grid; it falls short of mu N only by the spread of the cells' slip
    directions (the dissipative march turns them towards the rigid slip's from the leading
    edge on), measured 1.5e-5 at vx = 0.03, vy = 0.04; none for pure creepage."""
    for n in (1, 3, 20):
        tx, ty, _, adh = fastrip_forces_nb(*_args(1.0, vx, vy, 0.0, n))
        ratio = math.hypot(tx, ty) / (MU * N)
        assert ratio <= 1.0 + 1e-12
        assert ratio == pytest.approx(1.0, abs=1e-12 if vx * vy == 0.0 else 5e-5)
        assert adh == 0.0
        assert tx * vx <= 0.0 and ty * vy <= 0.0  # the force opposes the creepage


@pytest.mark.parametrize(("ab", "vx", "vy", "spin"), CASES)
def test_reversing_every_creepage_reverses_the_forces(
    ab: float, vx: float, vy: float, spin: float
) -> None:
    plus = fastrip_forces_nb(*_args(ab, vx, vy, spin, 20))
    minus = fastrip_forces_nb(*_args(ab, -vx, -vy, -spin, 20))
    for p, m in zip(plus[:3], minus[:3], strict=True):
        assert m == pytest.approx(-p, abs=1e-9 * MU * N)
    assert minus[3] == pytest.approx(plus[3])


def test_adhesion_zone_is_haines_ollertons_shifted_ellipse() -> None:
    """Pure longitudinal creep: every strip's adhesion zone has the same length of slip 2d,
    d / a = 2 G C11 |vx| / (pi^2 mu p0), so strips shorter than d slide entirely."""
    ab, vx, n = 1.0, 4e-4, 40
    a, b, _ = _patch(ab)
    c11 = kalker_coefficients(ab, NU)[0]
    p0 = peak_pressure(a, b, N, n)
    d = 2.0 * G * c11 * vx / (math.pi**2 * MU * p0) * a
    r = fastrip_ref(*_args(ab, vx, 0.0, 0.0, n))
    assert r.x is not None and r.y is not None and r.adhesion is not None
    h = a * np.sqrt(1.0 - (r.y[:, 0] / b) ** 2)
    dx = 2.0 * h / n
    for j in range(n):
        expected = r.x[j] > 2.0 * d - h[j] if d < h[j] else np.zeros(n, dtype=bool)
        np.testing.assert_array_equal(r.adhesion[j], expected)
    assert (dx > 0).all()


def _scaled(ab: float, axis: str, s: float) -> tuple[float, float, float]:
    """Creepages (vx, vy, spin) of normalised size s along one axis (s = 1: saturation of the
    Vermeulen-Johnson law, 3 mu N / (G c^2 C))."""
    _, _, c = _patch(ab)
    c11, c22, c23, _ = kalker_coefficients(ab, NU)
    k = G * c * c / (MU * N)
    if axis == "x":
        return 3.0 * s / (k * c11), 0.0, 0.0
    if axis == "y":
        return 0.0, 3.0 * s / (k * c22), 0.0
    if axis == "x+y":
        return 3.0 * s / (k * c11), 3.0 * s / (k * c22), 0.0
    return 0.0, 0.0, 3.0 * s / (k * c * c23)


# measured max e_T over s in (0.1, 0.3, 0.6, 1, 2) against the exact 24 x 24 grid:
# (FaStrip 20 x 20, FASTSIM 20 x 20). The exact reference itself moves by up to ~1 % of mu N
# between 20 x 20 and 40 x 40, which bounds how finely the small figures can be read.
EXACT_DEVIATIONS = {
    ("x", 1.0): (0.0049, 0.0426),
    ("y", 1.0): (0.0051, 0.0403),
    ("spin", 1.0): (0.0463, 0.1127),
    ("x", 2.0): (0.0065, 0.0395),
    ("y", 0.5): (0.0010, 0.0449),
    ("spin", 2.0): (0.0415, 0.1322),
    ("x+y", 0.5): (0.0067, 0.1035),  # gross sliding: FASTSIM's slip direction is off
    ("x+y", 1.0): (0.0087, 0.0644),
}


@pytest.mark.parametrize(("axis", "ab"), list(EXACT_DEVIATIONS))
@pytest.mark.slow
def test_fastrip_is_closer_to_the_exact_theory_than_fastsim(axis: str, ab: float) -> None:
    a, b, _ = _patch(ab)
    exact = make_creep_model("exact", E, NU, grid=(24, 24))
    laws = {m: make_creep_model(m, E, NU, grid=(20, 20)) for m in ("fastrip", "fastsim")}
    worst = {m: 0.0 for m in laws}
    for s in (0.1, 0.3, 0.6, 1.0, 2.0):
        vx, vy, sp = _scaled(ab, axis, s)
        x = exact.forces(a, b, N, MU, vx, vy, sp)
        for m, law in laws.items():
            f = law.forces(a, b, N, MU, vx, vy, sp)
            worst[m] = max(worst[m], math.hypot(f.tx - x.tx, f.ty - x.ty) / (MU * N))
    fastrip_level, fastsim_level = EXACT_DEVIATIONS[(axis, ab)]
    assert worst["fastrip"] <= 1.25 * fastrip_level
    assert worst["fastsim"] >= 0.8 * fastsim_level  # the reference point of the comparison
    assert worst["fastrip"] < worst["fastsim"] / 2.0


def test_the_kernel_dispatch_runs_fastrip() -> None:
    """creep_law_nb with ContactParam.MODEL = fastrip's code gives the law's forces, and its
    readable twin creep_law_ref agrees."""
    a, b, _ = _patch(1.3)
    contact = np.zeros(max(int(p) for p in ContactParam) + 1)
    contact[ContactParam.MODEL] = CreepModel.FASTRIP.code
    contact[ContactParam.MU] = MU
    contact[ContactParam.NU] = NU
    contact[ContactParam.E] = E
    contact[ContactParam.NX] = 20
    contact[ContactParam.NY] = 20
    law = np.zeros(0)
    got = creep_law_nb(contact, law, a, b, N, 1e-3, -5e-4, 0.8)
    ref = creep_law_ref(contact, law, a, b, N, 1e-3, -5e-4, 0.8)
    f = make_creep_model("fastrip", E, NU, grid=(20, 20)).forces(a, b, N, MU, 1e-3, -5e-4, 0.8)
    assert got == pytest.approx((f.tx, f.ty, f.mz, f.adhesion_fraction), rel=1e-12, abs=1e-9)
    assert ref == pytest.approx(got, rel=1e-9, abs=1e-7)


def _rms_traction_error(ab: float, creepages: tuple[float, float, float]) -> dict[str, float]:
    """Pressure-weighted RMS of |p_law - p_exact| / (mu p0) over the patch (30 x 30 grids;
    the exact solver's strips are fitted to the ellipse, its element centres lie within 1 %
    of a of FASTSIM's)."""
    from contact_plugin.mechanics.exact.solver import exact_rolling
    from contact_plugin.mechanics.fastsim import fastsim_ref

    a, b, _ = _patch(ab)
    c11, c22, c23, _ = kalker_coefficients(ab, NU)
    p0 = 1.5 * N / (math.pi * a * b)
    ex = exact_rolling(a, b, N, MU, E, NU, *creepages, grid=(30, 30), full=True)
    assert ex.px is not None and ex.py is not None and ex.pressure is not None
    weight = ex.pressure / ex.pressure.sum()
    out = {}
    for name, law in (("fastrip", fastrip_ref), ("fastsim", fastsim_ref)):
        r = law(a, b, N, MU, G, c11, c22, c23, *creepages, 30, 30)
        assert r.px is not None and r.py is not None
        err = np.hypot(r.px - ex.px, r.py - ex.py) / (MU * p0)
        out[name] = float(np.sqrt((err**2 * weight).sum()))
    return out


@pytest.mark.parametrize("axis", ["x", "spin"])
def test_traction_distribution_is_closer_to_the_exact_theory_than_fastsims(axis: str) -> None:
    """FaStrip's point of being (Sichani et al. 2016): the traction distribution, not only the
    force. Measured at a/b = 1, s = 0.3: RMS error 0.041 (vx) and 0.053 (spin) of mu p0 against
    FASTSIM's 0.119 and 0.150 (FASTSIM's parabolic bound lets the traction exceed mu p)."""
    rms = _rms_traction_error(1.0, _scaled(1.0, axis, 0.3))
    assert rms["fastrip"] < 0.06
    assert rms["fastrip"] < 0.5 * rms["fastsim"]


@pytest.mark.parametrize("ab", [0.5, 1.0, 2.0])
def test_small_spin_moment_is_the_strip_theorys_closed_form(ab: float) -> None:
    """The spin's longitudinal slip -phi y, normalised with C11 (the module's choice (i)),
    gives Mz = -G C11 a b^3 phi / 4 at small spin (the lateral tractions phi^ mu p are even in
    x and add nothing); at a = b that is C11 / (4 C33) of Kalker's -G c^4 C33 phi: 0.87 at
    nu = 0.25 (the module docstring's figure), 0.90 at this test's nu = 0.28."""
    a, b, c = _patch(ab)
    c11, _, _, c33 = kalker_coefficients(ab, NU)
    spin = 1e-6
    mz = fastrip_forces_nb(*_args(ab, 0.0, 0.0, spin, 80))[2]
    assert mz / (-G * c11 * a * b**3 * spin / 4.0) == pytest.approx(1.0, abs=2e-3)
    if ab == 1.0:
        c11_25, _, _, c33_25 = kalker_coefficients(1.0, 0.25)
        assert c11_25 / (4.0 * c33_25) == pytest.approx(0.87, abs=0.01)
        assert c11 / (4.0 * c33) == pytest.approx(0.90, abs=0.01)


def _converged_projection(tx: float, ty: float, g: float, l1: float, l2: float) -> float:
    """Angle of the maximum-dissipation projection onto |p| = g, by bisection on log m."""
    lo, hi = 1e-300, 1e300
    for _ in range(4000):
        m = math.sqrt(lo * hi)
        if math.hypot(tx * m * l1 / (1 + m * l1), ty * m * l2 / (1 + m * l2)) < g:
            lo = m
        else:
            hi = m
        if hi / lo - 1.0 < 1e-15:
            break
    m = math.sqrt(lo * hi)
    return math.atan2(ty * m * l2 / (1 + m * l2), tx * m * l1 / (1 + m * l1))


def test_dissipative_step_is_opposite_to_its_slip_and_near_the_converged_projection() -> None:
    """The slipping traction p lies on |p| = g, opposite to the slip L (p - t) (maximum
    dissipation), within 5e-6 rad of the converged projection for L2/L1 in [0.7, 1.4]; with
    L1 = L2 it is FASTSIM's radial scaling."""
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(400):
        l1, l2 = 1e-11, 1e-11 * 10 ** rng.uniform(-0.15, 0.15)
        g = rng.uniform(1e6, 1e8)
        t = g * (1.0 + 10 ** rng.uniform(-6, 3))
        ang = rng.uniform(0.0, 2.0 * math.pi)
        tx, ty = t * math.cos(ang), t * math.sin(ang)
        # a step of zero length from the trial traction itself
        px, py, adhesive = dissipative_step(tx, ty, 0.0, 0.0, 0.0, 0.0, 0.0, g, l1, l2)
        assert not adhesive
        assert math.hypot(px, py) == pytest.approx(g, rel=1e-12)
        # the converged projection is opposite to its slip L (p - t) (times the step)
        ang_c = _converged_projection(tx, ty, g, l1, l2)
        cx, cy = g * math.cos(ang_c), g * math.sin(ang_c)
        sx, sy = l1 * (cx - tx), l2 * (cy - ty)
        assert (cx * sy - cy * sx) / (g * math.hypot(sx, sy)) == pytest.approx(0.0, abs=1e-7)
        assert cx * sx + cy * sy < 0.0
        diff = math.atan2(py, px) - ang_c
        worst = max(worst, abs((diff + math.pi) % (2.0 * math.pi) - math.pi))
    assert worst < 5e-6
    px, py, _ = dissipative_step(3e7, 4e7, 0.0, 0.0, 0.0, 0.0, 0.0, 1e7, 2e-11, 2e-11)
    assert (px, py) == pytest.approx((0.6e7, 0.8e7), rel=1e-12)


def test_upper_angle_is_atan2_of_the_upper_half_plane() -> None:
    """``upper_angle`` (branch-free, no libm) against math.atan2: random directions, the axes,
    the fold thresholds t = tan(pi/16), tan(3 pi/16) and both sides of them, tiny and huge
    scales; within 4 units in the last place of pi (absolute 1.8e-15)."""
    rng = np.random.default_rng(5)
    s = np.concatenate([rng.uniform(0.0, 1.0, 2000), [0.0, 0.0, 0.0, 1.0, 1.0, 1.0]])
    c = np.concatenate([rng.uniform(-1.0, 1.0, 2000), [0.0, 1.0, -1.0, 0.0, 1.0, -1.0]])
    for t in (math.tan(math.pi / 16), math.tan(3 * math.pi / 16), math.tan(math.pi / 8)):
        for k in (-1, 0, 1):
            tt = t + k * 1e-16
            s = np.concatenate([s, [tt, 1.0, tt, 1.0]])
            c = np.concatenate([c, [1.0, tt, -1.0, -tt]])
    for scale in (1e-300, 1e-9, 1.0, 1e300):
        for sk, ck in zip(s, c, strict=True):
            got = upper_angle(sk * scale, ck * scale)
            assert abs(got - math.atan2(sk * scale, ck * scale)) <= 4 * math.ulp(math.pi)


def test_ellipse_cell_is_the_area_under_the_ellipse() -> None:
    """``ellipse_cell`` = the integral of sqrt(R^2 - u^2) over [u_b, u_a]: the half disc
    pi R^2 / 2 over [-R, R], the quarter disc over [0, R], and the closed form with asin over
    random cells (relative 1e-14), zero for R = 0."""
    for radius in (1.0, 3e-3):
        r2 = radius * radius
        assert ellipse_cell(radius, 0.0, -radius, 0.0, radius) == pytest.approx(
            0.5 * math.pi * r2, rel=1e-15
        )
        assert ellipse_cell(radius, 0.0, 0.0, radius, radius) == pytest.approx(
            0.25 * math.pi * r2, rel=1e-15
        )
    assert ellipse_cell(0.0, 0.0, 0.0, 0.0, 0.0) == 0.0
    rng = np.random.default_rng(6)
    for _ in range(500):
        u_b, u_a = np.sort(rng.uniform(-1.0, 1.0, 2))
        r_a, r_b = math.sqrt(1 - u_a * u_a), math.sqrt(1 - u_b * u_b)
        want = 0.5 * (u_a * r_a + math.asin(u_a) - u_b * r_b - math.asin(u_b))
        assert ellipse_cell(u_a, r_a, u_b, r_b, 1.0) == pytest.approx(want, rel=1e-13, abs=1e-16)
