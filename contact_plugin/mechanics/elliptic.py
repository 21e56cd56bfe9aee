"""Complete elliptic integrals K and E, and the two differences Hertz's ellipse needs, in plain
Python (no scipy: this runs at the start of every simulation).

Argument: the complementary modulus ``kc = sqrt(1 - m)`` in (0, 1], ``m`` being the parameter
(scipy's ``m``, ``m = e^2`` for an ellipse of eccentricity e; in a Hertz contact ``kc`` is the
ratio minor/major of the semi-axes). Taking ``kc`` rather than ``m`` keeps full relative
precision at both ends: ``m = (1 - kc)(1 + kc)`` is exact to rounding as ``kc -> 1``, and K's
logarithmic growth ``K ~ ln(4 / kc)`` as ``kc -> 0`` is computed from ``kc`` itself.

Method: the arithmetic-geometric mean (Abramowitz & Stegun, *Handbook of Mathematical
Functions*, 1964, section 17.6, eqs 17.6.1-17.6.4). With ``a0 = 1``, ``b0 = kc``,
``c0^2 = m`` and

    a(n+1) = (a(n) + b(n)) / 2,   b(n+1) = sqrt(a(n) b(n)),   c(n+1) = c(n)^2 / (4 a(n+1))

(the last is ``(a(n) - b(n)) / 2`` written without its cancellation: ``a(n)^2 - b(n)^2 =
c(n)^2``), the means meet quadratically and

    K = pi / (2 a(inf)),     K - E = K S,    S = sum_{n >= 0} 2^(n-1) c(n)^2      (17.6.4)

so ``K - E`` is a sum of positive terms, precise however small m is. The other difference is

    E - kc^2 K = K (m - S) = K (c0^2 / 2 - sum_{n >= 1} 2^(n-1) c(n)^2),

free of cancellation for m <= 1/2 (the first term dominates). For m > 1/2, E itself comes from
Legendre's relation (A&S eq 17.3.13) ``E K' + E' K - K K' = pi / 2`` with K', E' at the
complementary parameter 1 - m (modulus ``sqrt(m)``), as

    E = (pi / 2 + K (K' - E')) / K',

all positive terms (``K' - E'`` from a second mean), where ``K (1 - S)`` would lose a factor K
(about 22 at kc = 1e-9); then ``E - kc^2 K`` is a difference of terms of which E dominates.
Measured against scipy (``ellipkm1``, ``ellipe``) and the power series in m: within 1e-15
relative for kc in [1e-9, 1] (tests).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from contact_plugin.errors import ContactInputError

__all__ = ["CompleteElliptic", "complete_elliptic"]

_CONVERGED = 1.0e-9  # c(n) / a(n) below this: the next c is below 2.5e-19 a, a(n) is final
_MAX_MEANS = 64  # far above the 6-10 means kc in [1e-300, 1] needs


class CompleteElliptic(NamedTuple):
    """K(m), E(m) and two differences, all [-], for complementary modulus kc = sqrt(1 - m)."""

    big_k: float  # K, the complete integral of the first kind
    big_e: float  # E, the complete integral of the second kind
    k_minus_e: float  # K - E >= 0, precise as m -> 0
    e_minus_kc2_k: float  # E - kc^2 K >= 0, precise as m -> 0


def _mean(kc: float, m: float) -> tuple[float, float, float]:
    """(a(inf), S, sum_{n >= 1} 2^(n-1) c(n)^2) of the mean started at a0 = 1, b0 = kc."""
    a, b = 1.0, kc
    c2 = m  # c(n)^2
    head = 0.5 * m  # the n = 0 term of S
    tail = 0.0  # sum over n >= 1
    weight = 0.5  # 2^(n-1)
    for _ in range(_MAX_MEANS):
        a_next = 0.5 * (a + b)
        b = math.sqrt(a * b)
        c = c2 / (4.0 * a_next)
        a = a_next
        c2 = c * c
        weight *= 2.0
        tail += weight * c2
        if c <= _CONVERGED * a:
            break
    return a, head + tail, tail


def complete_elliptic(kc: float) -> CompleteElliptic:
    """K, E, K - E and E - kc^2 K at complementary modulus kc in (0, 1] (module docstring).

    kc = 1 is the circle: K = E = pi/2, both differences 0.
    """
    kc = float(kc)
    if not (0.0 < kc <= 1.0):
        raise ContactInputError(
            f"complementary modulus kc must lie in (0, 1] (minor/major semi-axis), got {kc!r}"
        )
    m = (1.0 - kc) * (1.0 + kc)
    a, s, tail = _mean(kc, m)
    big_k = 0.5 * math.pi / a
    k_minus_e = big_k * s
    if m <= 0.5:
        big_e = big_k - k_minus_e
        e_minus_kc2_k = big_k * (0.5 * m - tail)
    else:
        kc_comp = math.sqrt(m)  # modulus of the complementary parameter 1 - m = kc^2
        a_comp, s_comp, _ = _mean(kc_comp, kc * kc)
        big_k_comp = 0.5 * math.pi / a_comp
        big_e = (0.5 * math.pi + big_k * big_k_comp * s_comp) / big_k_comp
        e_minus_kc2_k = big_e - kc * kc * big_k
    return CompleteElliptic(big_k, big_e, k_minus_e, e_minus_kc2_k)
