"""Complete elliptic integrals by the arithmetic-geometric mean: closed forms, scipy, and the
power series in m (exact rational coefficients) where scipy's K - E cancels."""

import math
from fractions import Fraction

import numpy as np
import pytest
from scipy.special import ellipe, ellipkm1

from contact_plugin.errors import ContactInputError
from contact_plugin.mechanics.elliptic import complete_elliptic

# complementary moduli kc = minor/major over the range the Hertz solve uses (1e-9 .. 1)
KC = (
    [float(x) for x in np.logspace(-9.0, 0.0, 721)[:-1]]
    + [1.0 - 10.0**-j for j in range(1, 16)]
    + [math.sqrt(1.0 - m) for m in np.logspace(-15.0, -1.4, 41)]  # m from 1e-15 to 0.04
)
SERIES_TERMS = 30  # m < 0.05: the terms fall as m^n, 0.05^30 ~ 1e-39


def _series_coefficients() -> tuple[list[Fraction], list[Fraction]]:
    """Coefficients of m^n (n >= 1) of (K - E) and (E - (1 - m) K), over pi/2.

    K = pi/2 sum c_n m^n and E = pi/2 sum c_n m^n / (1 - 2n), c_n = ((2n)! / (2^2n n!^2))^2
    (A&S eqs 17.3.11-12), so K - E has c_n 2n / (2n - 1) and E - (1 - m) K has
    c_n / (1 - 2n) - c_n + c_(n-1).
    """
    c = [Fraction(1)]
    for n in range(1, SERIES_TERMS + 1):
        c.append(c[-1] * Fraction(2 * n - 1, 2 * n) ** 2)
    k_minus_e = [c[n] * Fraction(2 * n, 2 * n - 1) for n in range(1, SERIES_TERMS + 1)]
    e_minus = [c[n] / (1 - 2 * n) - c[n] + c[n - 1] for n in range(1, SERIES_TERMS + 1)]
    return k_minus_e, e_minus


def _series(coefs: list[Fraction], m: float) -> float:
    """pi/2 sum_{n >= 1} coefs[n-1] m^n, summed in exact rationals then rounded once."""
    mm = Fraction(m)
    total = sum((cf * mm ** (n + 1) for n, cf in enumerate(coefs)), Fraction(0))
    return 0.5 * math.pi * float(total)


def test_closed_forms():
    """kc = 1 (circle): K = E = pi/2. m = 1/2 (the lemniscatic case): K = Gamma(1/4)^2 /
    (4 sqrt(pi)) and, from Legendre's relation with K' = K and E' = E, E = K/2 + pi / (4 K)."""
    one = complete_elliptic(1.0)
    assert one.big_k == one.big_e == 0.5 * math.pi
    assert one.k_minus_e == one.e_minus_kc2_k == 0.0
    half = complete_elliptic(math.sqrt(0.5))
    k_exact = math.gamma(0.25) ** 2 / (4.0 * math.sqrt(math.pi))
    assert half.big_k == pytest.approx(k_exact, rel=2e-15)
    assert half.big_e == pytest.approx(k_exact / 2 + math.pi / (4 * k_exact), rel=2e-15)


def test_k_and_e_equal_scipys():
    """K against ellipkm1(kc^2) (K from 1 - m, accurate at m -> 1), E against ellipe(m);
    the worst measured differences are 5e-16 (K) and 1.5e-15 (E, at kc ~ 1e-8, where a 50-digit
    evaluation of the same means puts this module within 3e-16 and scipy 1.5e-15 off)."""
    for kc in KC:
        m = (1.0 - kc) * (1.0 + kc)
        got = complete_elliptic(kc)
        assert got.big_k == pytest.approx(float(ellipkm1(kc * kc)), rel=1e-15), kc
        assert got.big_e == pytest.approx(float(ellipe(m)), rel=3e-15), kc


def test_differences_equal_scipys_and_the_series():
    """K - E and E - kc^2 K: against scipy's K and E where their difference keeps its digits
    (m >= 0.05; scipy's rounding grows as (K + E) / (K - E), the tolerance with it), and
    against the power series in m below (exact coefficients, no cancellation)."""
    k_minus_e_coefs, e_minus_coefs = _series_coefficients()
    n_series = 0
    for kc in KC:
        m = (1.0 - kc) * (1.0 + kc)
        got = complete_elliptic(kc)
        assert got.k_minus_e > 0.0 and got.e_minus_kc2_k > 0.0
        if m < 0.05:
            n_series += 1
            assert got.k_minus_e == pytest.approx(_series(k_minus_e_coefs, m), rel=2e-15), kc
            assert got.e_minus_kc2_k == pytest.approx(_series(e_minus_coefs, m), rel=2e-15), kc
            continue
        big_k, big_e = float(ellipkm1(kc * kc)), float(ellipe(m))
        d1, d2 = big_k - big_e, big_e - kc * kc * big_k
        assert got.k_minus_e == pytest.approx(d1, rel=2e-15 * (big_k + big_e) / d1), kc
        assert got.e_minus_kc2_k == pytest.approx(d2, rel=2e-15 * (big_k + big_e) / d2), kc
    assert n_series >= 50  # the series branch was exercised, m down to 1e-15


@pytest.mark.parametrize("kc", [0.0, -0.5, 1.5, math.nan, math.inf])
def test_bad_modulus(kc):
    with pytest.raises(ContactInputError, match="complementary modulus"):
        complete_elliptic(kc)
