"""The steady curve's effective gravity and cant deficiency against their definitions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wheelset_mj.track.steady_curve import SteadyCurve


def test_balanced_cant_has_no_uncompensated_acceleration() -> None:
    """At the equilibrium cant tan(phi) = V^2 / (g R) the lateral component vanishes."""
    curve = SteadyCurve(1600.0, 0.11, 30.0)
    balanced = SteadyCurve(1600.0, curve.equilibrium_cant, 30.0)
    assert balanced.uncompensated_acceleration == pytest.approx(0.0, abs=1e-14)
    assert balanced.cant_deficiency == pytest.approx(0.0, abs=1e-14)


def test_effective_gravity_is_gravity_plus_centrifugal() -> None:
    """|g_eff| = sqrt(g^2 + (V^2/R)^2) whatever the cant (a rotation of the same vector)."""
    for cant in (0.0, 0.05, 0.15):
        curve = SteadyCurve(600.0, cant, 35.0, hand="right")
        g = curve.effective_gravity
        assert np.linalg.norm(g) == pytest.approx(math.hypot(9.81, 35.0**2 / 600.0), rel=1e-14)
        assert g[1] > 0.0  # outwards of a right-hand curve is +y


def test_cant_deficiency_round_trip() -> None:
    """from_cant_deficiency gives the speed at which a_nc = g I / s, and I ~ h_eq - h."""
    curve = SteadyCurve.from_cant_deficiency(600.0, 0.1, 0.1)
    assert curve.cant_deficiency == pytest.approx(0.1, rel=1e-13)
    assert curve.uncompensated_acceleration == pytest.approx(9.81 * 0.1 / 1.5, rel=1e-13)
    # first order only: the two differ by O(phi_eq^2), phi_eq = 0.13 rad here
    assert curve.equilibrium_cant - curve.cant == pytest.approx(0.1, rel=0.02)
    assert curve.yaw_rate == pytest.approx(curve.speed / 600.0, rel=1e-15)
