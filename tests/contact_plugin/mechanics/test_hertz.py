"""Hertz: closed forms (sphere on plane), the cylinder limit, symmetry, the paper's Tables 1-2."""

import math
import subprocess
import sys

import numpy as np
import pytest

from contact_plugin.errors import ContactInputError
from contact_plugin.mechanics import hertz
from contact_plugin.mechanics.hertz import (
    effective_modulus,
    hertz_normal_force,
    hertz_normal_force_nb,
    hertz_patch,
    hertz_semi_axes_nb,
    hertz_shape,
    nominal_curvatures,
)

E, NU = 2.1e11, 0.3
N1 = 1618 * 9.81 / 2  # Table 1 load per wheel
N2 = (1618 + 11000) * 9.81 / 2  # Table 2


def test_sphere_on_plane_closed_form():
    """Johnson eq 4.22-4.23: A = B = 1/(2R): a = (3NR/(4E*))^(1/3), delta = a^2/R."""
    r, n = 0.3, 5000.0
    p = hertz_patch(1 / (2 * r), 1 / (2 * r), n, E, NU)
    a_exact = (3 * n * r / (4 * effective_modulus(E, NU))) ** (1 / 3)
    assert p.a == pytest.approx(a_exact, rel=1e-6) and p.b == pytest.approx(a_exact, rel=1e-6)
    assert p.approach == pytest.approx(a_exact**2 / r, rel=1e-6)
    assert p.peak_pressure == pytest.approx(3 * n / (2 * math.pi * a_exact**2), rel=1e-6)
    assert p.eccentricity == 0.0


def test_nearly_circular_is_continuous():
    """A/B -> 1: no 0/0; the semi-axes approach the sphere's smoothly."""
    r, n = 0.3, 5000.0
    a0 = hertz_patch(1 / (2 * r), 1 / (2 * r), n, E, NU).a
    for eps in (1e-3, 1e-6, 1e-9):
        p = hertz_patch((1 - eps) / (2 * r), 1 / (2 * r), n, E, NU)
        assert p.a > p.b and p.a == pytest.approx(a0, rel=2 * eps)


def test_cylinder_limit():
    """A/B -> 0 (Johnson 4.2: line contact): p0 / (E* b) -> B (cylinder: b^2 = 4P'R/(pi E*),
    p0 = E* b / (2R)), and A/B -> k^2 (ln(4/k) - 1) with k = b/a (K ~ ln(4/k), E ~ 1)."""
    b_cap, n = 1 / (2 * 0.3), 5000.0
    es = effective_modulus(E, NU)
    for ratio in (1e-6, 1e-8, 1e-10):
        p = hertz_patch(ratio * b_cap, b_cap, n, E, NU)
        # both errors vanish like A/B (measured: about 0.5 A/B)
        assert p.peak_pressure / (es * p.b) == pytest.approx(b_cap, rel=max(1e-6, ratio))
        k = p.b / p.a
        assert ratio == pytest.approx(k * k * (math.log(4 / k) - 1), rel=max(1e-6, ratio))


def test_swapping_curvatures_swaps_axes():
    p = hertz_patch(1.2, 3.4, 7000.0, E, NU)
    q = hertz_patch(3.4, 1.2, 7000.0, E, NU)
    assert p.a == pytest.approx(q.b, rel=1e-12) and p.b == pytest.approx(q.a, rel=1e-12)
    assert p.approach == pytest.approx(q.approach, rel=1e-12)


def test_force_approach_law_and_numba_twin():
    s = hertz_shape(1.0863, 1.6667, E, NU)
    p = hertz_patch(1.0863, 1.6667, N1, E, NU)
    n, k = hertz_normal_force(p.approach, s.hertz_constant)
    assert n == pytest.approx(N1, rel=1e-10)
    assert k == pytest.approx(p.normal_stiffness, rel=1e-10)
    h = 1e-9 * p.approach
    fd = (
        hertz_normal_force(p.approach + h, s.hertz_constant)[0]
        - hertz_normal_force(p.approach - h, s.hertz_constant)[0]
    ) / (2 * h)
    assert k == pytest.approx(fd, rel=1e-5)
    assert hertz_normal_force(-1e-6, s.hertz_constant) == (0.0, 0.0)
    assert hertz_normal_force_nb(math.nan, s.hertz_constant) == (0.0, 0.0)
    a, b = hertz_semi_axes_nb(N1, s.a_per_cbrt_load, s.b_per_cbrt_load)
    assert a == pytest.approx(p.a, rel=1e-12) and b == pytest.approx(p.b, rel=1e-12)


@pytest.mark.parametrize(
    ("support", "load", "paper_a"),
    [(math.inf, N1, 3.1e-3), (0.9, N1, 2.5e-3), (math.inf, N2, 6.1e-3), (0.9, N2, 5.0e-3)],
)
def test_paper_semi_axis_a(support, load, paper_a):
    """Paper, Tables 1-2, row a (r0 0.46, gamma0 0.035, R_R 0.30, r_r 0.90; E, nu per
    docs/ERRATA.md G2)."""
    a_cap, b_cap = nominal_curvatures(0.46, 0.035, support, 0.30)
    assert hertz_patch(a_cap, b_cap, load, E, NU).a == pytest.approx(paper_a, rel=0.015)


def test_paper_semi_axis_b_is_high():
    """Paper, Tables 1-2, row b: printed 2.4 / 2.5 mm (Table 1) and 4.7 / 5.0 mm (Table 2).

    Hertz with the same data gives b = 2.315 / 2.486 mm and 4.590 / 4.929 mm: the printed track
    values are 3.7 % and 2.4 % high, the roller ones 0.6 % and 1.4 % (docs/ERRATA.md G3). Our b
    with our a reproduce the paper's own f11, f22, f23 to about 1 % (test_kalker), while the
    printed b would raise f11 and f22 by 2-4 %: the printed b is inconsistent with the printed
    f, so we keep Hertz's value and hold here how far the print is off.
    """
    expected = {
        (math.inf, N1): 2.4e-3,
        (0.9, N1): 2.5e-3,
        (math.inf, N2): 4.7e-3,
        (0.9, N2): 5.0e-3,
    }
    for (support, load), printed in expected.items():
        a_cap, b_cap = nominal_curvatures(0.46, 0.035, support, 0.30)
        b = hertz_patch(a_cap, b_cap, load, E, NU).b
        assert 0.0 < (printed - b) / b < 0.04


def test_meusnier_option():
    """cos(gamma0)/r0 vs the paper's 1/r0: A differs by the factor cos(gamma0) on track."""
    a1, _ = nominal_curvatures(0.46, 0.035, math.inf, 0.30, meusnier=True)
    a2, _ = nominal_curvatures(0.46, 0.035, math.inf, 0.30, meusnier=False)
    assert a1 / a2 == pytest.approx(math.cos(0.035), rel=1e-14)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(curvature_x=-1.0),
        dict(normal_load=0.0),
        dict(youngs_modulus=0.0),
        dict(poisson_ratio=0.5),
        dict(poisson_ratio=-0.1),
        dict(normal_load=math.nan),
    ],
)
def test_bad_input(kwargs):
    args = dict(
        curvature_x=1.0, curvature_y=2.0, normal_load=1000.0, youngs_modulus=E, poisson_ratio=NU
    )
    args.update(kwargs)
    with pytest.raises(ContactInputError):
        hertz_patch(**args)


def _reference_ratio(k: float) -> float:
    """g(k) = (K - E) / (E/k^2 - K) from scipy's K and E where their differences keep their
    digits (m >= 0.3), else from the power series of K - E and E - (1 - m) K in m
    (A&S eqs 17.3.11-12; 60 terms, 0.3^60 ~ 1e-31)."""
    from scipy.special import ellipe, ellipkm1

    m = (1.0 - k) * (1.0 + k)
    if m >= 0.3:
        big_k, big_e = float(ellipkm1(k * k)), float(ellipe(m))
        return (big_k - big_e) / (big_e / (k * k) - big_k)
    c_prev, c, d1, d2, power = 1.0, 1.0, 0.0, 0.0, 1.0
    for n in range(1, 61):
        c_prev, c = c, c * ((2 * n - 1) / (2 * n)) ** 2
        power *= m
        d1 += c * 2 * n / (2 * n - 1) * power
        d2 += (c / (1 - 2 * n) - c + c_prev) * power
    return k * k * d1 / d2


def _reference_k(q: float) -> float:
    """minor/major for curvature ratio q by scipy's brentq on the reference ratio."""
    from scipy.optimize import brentq

    return brentq(lambda k: _reference_ratio(k) - q, 1e-9, 1.0 - 1e-16, xtol=1e-300, rtol=1e-15)


QS = [float(q) for q in np.logspace(-16.0, 0.0, 161)[:-1]] + [1.0 - 10.0**-j for j in range(1, 15)]


def test_shape_solve_equals_the_scipy_solve():
    """The ellipse ratio k = minor/major and the shape's constants against scipy's elliptic
    integrals and root finder, over curvature ratios 1e-16 .. 1 - 1e-14 (minor/major from 4e-9
    to 1): k within 1e-14, the semi-axis and stiffness constants within 1e-14."""
    from scipy.special import ellipe, ellipkm1

    es = effective_modulus(E, NU)
    for q in QS:
        s = hertz_shape(q, 1.0, E, NU)  # A = q <= B = 1: a is the major semi-axis
        k = s.b_per_cbrt_load / s.a_per_cbrt_load
        k_ref = _reference_k(q)
        assert k == pytest.approx(k_ref, rel=1e-14), q
        big_k, big_e = float(ellipkm1(k_ref * k_ref)), float(ellipe((1 - k_ref) * (1 + k_ref)))
        minor = (3.0 * k_ref * big_e / (2.0 * math.pi * es * (1.0 + q))) ** (1.0 / 3.0)
        delta1 = 3.0 * big_k * k_ref / (2.0 * math.pi * minor * es)
        assert s.b_per_cbrt_load == pytest.approx(minor, rel=1e-14), q
        assert s.a_per_cbrt_load == pytest.approx(minor / k_ref, rel=1e-14), q
        assert s.hertz_constant == pytest.approx(delta1**-1.5, rel=1e-14), q


def test_shape_solve_takes_few_elliptic_evaluations(monkeypatch):
    """Newton in ln k from Hamrock and Brewe's start: at most 6 evaluations of K and E per
    solve (one of them the extreme-ratio check), over the whole range."""
    calls = []
    real = hertz.complete_elliptic
    monkeypatch.setattr(hertz, "complete_elliptic", lambda k: calls.append(k) or real(k))
    worst = 0
    for q in QS:
        calls.clear()
        hertz._solve_k(q)
        worst = max(worst, len(calls))
    assert worst <= 6


def test_too_extreme_a_curvature_ratio_is_refused():
    """minor/major below 1e-9 (A/B below about 2e-17): a line contact, outside Hertz."""
    with pytest.raises(ContactInputError, match="too extreme"):
        hertz_shape(1e-18, 1.0, E, NU)


def test_the_shape_solve_imports_no_scipy():
    """The solve runs at every simulation's start: it must not pull scipy in (about half a
    second to import)."""
    probe = (
        "import sys\n"
        "from contact_plugin.mechanics.hertz import hertz_patch\n"
        "hertz_patch(1.0863, 1.6667, 7936.3, 2.1e11, 0.3)\n"
        "print(sorted(m for m in sys.modules if m.startswith(('scipy.special', 'scipy.optimize'))))"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
