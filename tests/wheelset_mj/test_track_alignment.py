"""Track geometry by distance: circles and clothoids against their closed forms, the cant and
curvature ramps, the one-line errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import fresnel

from wheelset_mj.errors import ScenarioError
from wheelset_mj.track.alignment import (
    Alignment,
    Segment,
    check_radius,
    check_transition,
    curve_alignment,
    minimum_radius,
    reverse_curve_alignment,
)
from wheelset_mj.track.steady_curve import SteadyCurve


def test_constant_radius_is_a_circle() -> None:
    """x = R sin(s/R), y = R (1 - cos(s/R)) for a left-hand curve from the origin."""
    radius = 600.0
    track = Alignment((Segment(400.0, 1 / radius, 1 / radius),))
    s = np.array([0.0, 37.0, 150.0, 400.0])
    xy = track.position(s)
    assert np.allclose(xy[:, 0], radius * np.sin(s / radius), atol=1e-9, rtol=0)
    assert np.allclose(xy[:, 1], radius * (1 - np.cos(s / radius)), atol=1e-9, rtol=0)
    assert np.allclose(track.heading(s), s / radius, atol=1e-15)


def test_clothoid_against_fresnel_integrals() -> None:
    """A clothoid kappa = s / A^2 (A^2 = R L): x = A sqrt(pi) C(t), y = A sqrt(pi) S(t),
    t = s / (A sqrt(pi)) (scipy's Fresnel integrals, argument pi t^2 / 2)."""
    radius, length = 300.0, 120.0
    track = Alignment((Segment(length, 0.0, 1 / radius),))
    a = math.sqrt(radius * length)
    s = np.array([10.0, 60.0, 120.0])
    sine, cosine = fresnel(s / (a * math.sqrt(math.pi)))
    xy = track.position(s)
    assert np.allclose(xy[:, 0], a * math.sqrt(math.pi) * cosine, atol=1e-9, rtol=0)
    assert np.allclose(xy[:, 1], a * math.sqrt(math.pi) * sine, atol=1e-9, rtol=0)
    assert track.heading(length) == pytest.approx(length / (2 * radius), rel=1e-14)


def test_transition_curve_transition_ramps_and_hands() -> None:
    """Curvature and cant rise linearly along the transition, hold in the curve, and carry the
    hand's sign; the exit heading is the curve's total turn L_c / R + L_t / R."""
    radius, cant, lc, lt = 800.0, 0.1, 200.0, 80.0
    left = curve_alignment(radius, cant, lc, lt, tangent=50.0, hand="left")
    right = curve_alignment(radius, cant, lc, lt, tangent=50.0, hand="right")
    s = np.array([25.0, 50.0 + lt / 4, 50.0 + lt + 10.0])
    assert np.allclose(left.curvature(s), [0.0, 0.25 / radius, 1 / radius], rtol=1e-14)
    assert np.allclose(left.cant(s), [0.0, 0.25 * cant, cant], rtol=1e-14)
    assert np.allclose(right.curvature(s), -left.curvature(s), rtol=0, atol=0)
    end = left.length
    assert left.heading(end) == pytest.approx((lc + lt) / radius, rel=1e-13)
    assert left.cant_angle(60.0 + lt) == pytest.approx(math.asin(cant / 1.5), rel=1e-14)
    assert np.allclose(right.position(end)[1], -left.position(end)[1], rtol=1e-13)


def test_reverse_curve_ends_on_its_start_heading() -> None:
    track = reverse_curve_alignment(500.0, 0.08, 100.0, 60.0, tangent=20.0)
    assert track.heading(track.length) == pytest.approx(0.0, abs=1e-13)
    mid = 20.0 + 60.0 + 100.0 + 60.0  # the reverse point
    assert track.curvature(mid) == pytest.approx(0.0, abs=1e-15)
    assert track.cant(mid) == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: curve_alignment(600.0, 0.25, 100.0, 50.0), "cant"),
        (lambda: check_radius(30.0, minimum_radius(1.074, 0.007, 0.75)), "curve radius"),
        (lambda: check_transition(10.0, 17.148), "transition length"),
        (lambda: SteadyCurve(600.0, 0.21, 30.0), "cant"),
        (lambda: curve_alignment(-5.0, 0.1, 100.0, 50.0), "curve radius"),
    ],
)
def test_bad_input_is_one_line(call: object, field: str) -> None:
    with pytest.raises(ScenarioError) as info:
        call()  # type: ignore[operator]
    message = str(info.value)
    assert "\n" not in message and message.startswith(field)


def test_geometric_limit_of_the_bogie() -> None:
    """The Cooperrider bogie (b = 1.074 m, clearance 7 mm): versine b^2/(2R) = 2c at the
    limit R = b^2/(4c)."""
    limit = minimum_radius(1.074, 0.007, 0.75)
    assert 1.074**2 / (2 * limit) == pytest.approx(2 * 0.007, rel=1e-14)
    assert minimum_radius(0.0, 0.007, 0.75) == 0.75
