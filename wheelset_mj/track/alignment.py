"""Track geometry by distance: tangents, clothoid transitions and constant-radius curves.

The design centre line is a chain of segments, each with a curvature and a cant that vary
linearly along it (a tangent: both zero; a constant-radius curve: both constant; a transition:
the clothoid, curvature linear in distance, with the linear cant ramp that goes with it). Signs
follow the project's frame (x forward, y left, z up): curvature kappa = 1/R > 0 for a curve to
the left (centre on the left, +y), < 0 to the right; cant h [m] is the height of the outer rail
above the inner one, signed like the curvature, so h > 0 raises the right rail in a left-hand
curve. The cant angle is ``phi = asin(h / s)`` with ``s`` the distance between the rails'
contact points (``track_spacing``, 1.5 m for standard gauge; EN 13803 and the railway practice
of quoting cant over 1500 mm).

Plan geometry (the centre line in the horizontal plane, from the start point at the origin
heading along +x): heading ``theta(s) = int kappa ds`` (quadratic on a transition), position
``(x, y)(s) = int (cos theta, sin theta) ds``, evaluated per segment with 8-point Gauss-Legendre
quadrature on sub-intervals of at most 5 m (exact for the tangent, within 1e-12 m of the
Fresnel integrals for the clothoid lengths used here).

Validity checks (one-line ``ScenarioError``):

* a radius below the vehicle's geometric limit ``R_min = b^2 / (4 c)``, the radius at which the
  versine ``b^2 / (2 R)`` of a rigid wheelbase 2 b (the two outer wheelsets of one frame)
  takes up the whole play ``2 c`` (``c`` the flange clearance per side) -- below it the
  wheelsets cannot both stand between the rails without both flanges in contact; for a vehicle
  without a rigid wheelbase (a single wheelset) the limit is ``a0`` (the radius must exceed
  half the track spacing);
* a cant above 200 mm (EN 13803: 180 mm is the usual maximum, 200 mm the exceptional one);
* a transition shorter than the vehicle (its wheelsets' longitudinal span): with a shorter one
  the vehicle's axles straddle both ends of the ramp, a case this model does not represent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from wheelset_mj.errors import ScenarioError

__all__ = [
    "MAX_CANT",
    "STANDARD_TRACK_SPACING",
    "Alignment",
    "alignment_from_table",
    "Hand",
    "Segment",
    "check_cant",
    "check_radius",
    "check_transition",
    "curve_alignment",
    "minimum_radius",
    "reverse_curve_alignment",
]

MAX_CANT = 0.200  # [m]: the largest cant accepted (EN 13803's exceptional limit)
STANDARD_TRACK_SPACING = 1.5  # s [m]: distance between the rails' contact points (EN 13803)
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(8)
_MAX_PIECE = 5.0  # [m]: longest quadrature sub-interval of a segment


class Hand(Enum):
    """The side the curve turns to (the side of its centre)."""

    LEFT = "left"
    RIGHT = "right"

    @property
    def sign(self) -> float:
        """+1 for a left-hand curve (kappa > 0 in the project's frame), -1 for a right-hand."""
        return 1.0 if self is Hand.LEFT else -1.0


@dataclass(frozen=True)
class Segment:
    """A piece of centre line of ``length`` [m] whose curvature [1/m] and cant [m] go linearly
    from ``curvature0``, ``cant0`` at its start to ``curvature1``, ``cant1`` at its end
    (signed: > 0 to the left, see the module docstring)."""

    length: float
    curvature0: float = 0.0
    curvature1: float = 0.0
    cant0: float = 0.0
    cant1: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.length) and self.length > 0.0):
            raise ScenarioError(
                f"track segment length = {self.length!r} m; give a finite length > 0"
            )


def check_radius(radius: float, minimum: float) -> None:
    """Refuse a curve radius [m] that is not finite or is below ``minimum`` [m]."""
    if not (math.isfinite(radius) and radius > 0.0):
        raise ScenarioError(f"curve radius = {radius!r} m; give a finite radius > 0")
    if radius < minimum:
        raise ScenarioError(
            f"curve radius = {radius:g} m is below the vehicle's geometric limit "
            f"{minimum:.4g} m (rigid wheelbase versine equal to the flange play); "
            "give a larger radius"
        )


def check_cant(cant: float) -> None:
    """Refuse a cant [m] that is not finite, negative or above ``MAX_CANT``."""
    if not (math.isfinite(cant) and 0.0 <= cant <= MAX_CANT):
        raise ScenarioError(
            f"cant = {cant * 1e3:g} mm; give a cant between 0 and {MAX_CANT * 1e3:g} mm"
        )


def check_transition(length: float, vehicle_length: float) -> None:
    """Refuse a transition length [m] shorter than the vehicle's wheelset span [m]."""
    if not (math.isfinite(length) and length >= vehicle_length and length > 0.0):
        raise ScenarioError(
            f"transition length = {length:g} m is shorter than the vehicle "
            f"({vehicle_length:g} m between its outer wheelsets); give a transition of at "
            f"least {max(vehicle_length, 1e-3):g} m"
        )


def minimum_radius(half_wheelbase: float, clearance: float, half_spacing: float) -> float:
    """The geometric limit [m] of the module docstring: ``b^2 / (4 c)`` for a rigid half
    wheelbase ``b`` [m] and flange clearance ``c`` [m] per side, at least ``half_spacing``
    (a0 [m])."""
    versine = half_wheelbase**2 / (4.0 * clearance) if clearance > 0.0 else math.inf
    return max(versine, half_spacing)


@dataclass(frozen=True)
class Alignment:
    """A centre line: ``segments`` end to end from distance 0, ``track_spacing`` s [m] between
    the rails' contact points (for the cant angle). Beyond the last segment the track goes on
    with the last segment's end curvature and cant."""

    segments: tuple[Segment, ...]
    track_spacing: float = STANDARD_TRACK_SPACING

    def __post_init__(self) -> None:
        if not self.segments:
            raise ScenarioError("alignment has no segments; give at least one")
        if not (math.isfinite(self.track_spacing) and self.track_spacing > 0.0):
            raise ScenarioError(
                f"track_spacing = {self.track_spacing!r} m; give the contact-point distance > 0"
            )
        for seg in self.segments:
            for h in (seg.cant0, seg.cant1):
                check_cant(abs(h))

    @property
    def starts(self) -> np.ndarray:
        """Distance [m] at the start of each segment, and the total length last."""
        return np.concatenate([[0.0], np.cumsum([seg.length for seg in self.segments])])

    @property
    def length(self) -> float:
        """Total length [m]."""
        return float(self.starts[-1])

    def _locate(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Segment index and distance into it for each distance in ``s`` (clipped to >= 0)."""
        starts = self.starts
        s = np.maximum(np.asarray(s, dtype=float), 0.0)
        index = np.clip(np.searchsorted(starts, s, side="right") - 1, 0, len(self.segments) - 1)
        return index, s - starts[index]

    def _linear(self, s: np.ndarray | float, a: str, b: str) -> np.ndarray:
        index, u = self._locate(np.asarray(s, dtype=float))
        v0 = np.array([getattr(seg, a) for seg in self.segments])[index]
        v1 = np.array([getattr(seg, b) for seg in self.segments])[index]
        length = np.array([seg.length for seg in self.segments])[index]
        t = np.minimum(u / length, 1.0)
        return np.asarray(v0 + (v1 - v0) * t)

    def curvature(self, s: np.ndarray | float) -> np.ndarray:
        """Curvature kappa(s) [1/m], > 0 to the left."""
        return self._linear(s, "curvature0", "curvature1")

    def curvature_rate(self, s: np.ndarray | float) -> np.ndarray:
        """d kappa / ds [1/m^2] (0 beyond the end)."""
        index, u = self._locate(np.asarray(s, dtype=float))
        rate = np.array([(g.curvature1 - g.curvature0) / g.length for g in self.segments])
        inside = u < np.array([g.length for g in self.segments])[index]
        return np.where(inside, rate[index], 0.0)

    def cant(self, s: np.ndarray | float) -> np.ndarray:
        """Cant h(s) [m], signed like the curvature (the outer rail's height above the inner)."""
        return self._linear(s, "cant0", "cant1")

    def cant_angle(self, s: np.ndarray | float) -> np.ndarray:
        """Cant angle phi(s) = asin(h / s_track) [rad], signed like the curvature."""
        return np.arcsin(self.cant(s) / self.track_spacing)

    def heading(self, s: np.ndarray | float) -> np.ndarray:
        """Heading theta(s) [rad] of the centre line (from +x, > 0 turning left)."""
        index, u = self._locate(np.asarray(s, dtype=float))
        theta0 = self._start_headings()[index]
        k0 = np.array([seg.curvature0 for seg in self.segments])[index]
        rate = np.array([(g.curvature1 - g.curvature0) / g.length for g in self.segments])
        length = np.array([seg.length for seg in self.segments])[index]
        inside = np.minimum(u, length)
        beyond = u - inside
        k_end = k0 + rate[index] * inside
        return np.asarray(theta0 + k0 * inside + 0.5 * rate[index] * inside**2 + k_end * beyond)

    def _start_headings(self) -> np.ndarray:
        theta = [0.0]
        for seg in self.segments:
            theta.append(theta[-1] + 0.5 * (seg.curvature0 + seg.curvature1) * seg.length)
        return np.array(theta[:-1])

    def position(self, s: np.ndarray | float) -> np.ndarray:
        """Plan position (x, y) [m] of the centre line at each distance, shape (..., 2)."""
        flat = np.atleast_1d(np.asarray(s, dtype=float)).ravel()
        out = np.empty((flat.size, 2))
        for i, si in enumerate(flat):
            out[i] = self._integrate_position(float(si))
        return out.reshape(np.shape(s) + (2,))

    def _integrate_position(self, s: float) -> np.ndarray:
        n = max(1, math.ceil(max(s, 0.0) / _MAX_PIECE))
        edges = np.linspace(0.0, max(s, 0.0), n + 1)
        half = 0.5 * np.diff(edges)
        mid = 0.5 * (edges[1:] + edges[:-1])
        nodes = (mid[:, None] + half[:, None] * _GAUSS_X[None, :]).ravel()
        weights = (half[:, None] * _GAUSS_W[None, :]).ravel()
        theta = self.heading(nodes)
        return np.array([np.sum(weights * np.cos(theta)), np.sum(weights * np.sin(theta))])


def curve_alignment(
    radius: float,
    cant: float,
    curve_length: float,
    transition: float,
    tangent: float = 50.0,
    hand: Hand | str = Hand.LEFT,
    track_spacing: float = STANDARD_TRACK_SPACING,
) -> Alignment:
    """Tangent, transition in (clothoid, linear cant ramp), ``curve_length`` of constant
    ``radius`` [m] with ``cant`` [m], transition out, tangent; lengths [m]. A ``transition``
    of 0 joins the curve to the tangents directly."""
    sign = Hand(hand).sign
    check_radius(radius, track_spacing / 2.0)
    check_cant(cant)
    k, h = sign / radius, sign * cant
    segments = [Segment(tangent)] if tangent > 0.0 else []
    if transition > 0.0:
        segments.append(Segment(transition, 0.0, k, 0.0, h))
    segments.append(Segment(curve_length, k, k, h, h))
    if transition > 0.0:
        segments.append(Segment(transition, k, 0.0, h, 0.0))
    if tangent > 0.0:
        segments.append(Segment(tangent))
    return Alignment(tuple(segments), track_spacing)


def reverse_curve_alignment(
    radius: float,
    cant: float,
    curve_length: float,
    transition: float,
    tangent: float = 50.0,
    hand: Hand | str = Hand.LEFT,
    track_spacing: float = STANDARD_TRACK_SPACING,
) -> Alignment:
    """A reverse curve: the ``curve_alignment`` to ``hand``, then without a tangent between
    them (one transition of length ``2 transition`` through zero curvature) the same curve to
    the other hand, then the tangent."""
    sign = Hand(hand).sign
    check_radius(radius, track_spacing / 2.0)
    check_cant(cant)
    if transition <= 0.0:
        raise ScenarioError(
            f"transition = {transition:g} m; a reverse curve needs a transition > 0"
        )
    k, h = sign / radius, sign * cant
    pieces = [
        (tangent, 0.0, 0.0, 0.0, 0.0),
        (transition, 0.0, k, 0.0, h),
        (curve_length, k, k, h, h),
        (2.0 * transition, k, -k, h, -h),
        (curve_length, -k, -k, -h, -h),
        (transition, -k, 0.0, -h, 0.0),
        (tangent, 0.0, 0.0, 0.0, 0.0),
    ]
    return Alignment(tuple(Segment(*p) for p in pieces if p[0] > 0.0), track_spacing)


def alignment_from_table(table: dict[str, object]) -> Alignment:
    """The alignment of a scenario's ``[curve]`` table (``wheelset_mj.config.scenario``):
    ``curve_alignment`` or, with ``reverse = true``, ``reverse_curve_alignment``; defaults:
    cant 0, curve_length 100 m, transition 0 m (50 m for a reverse curve), tangent 20 m, left."""

    def number(key: str, default: float) -> float:
        value = table.get(key, default)
        assert isinstance(value, int | float)
        return float(value)

    reverse = bool(table.get("reverse", False))
    build = reverse_curve_alignment if reverse else curve_alignment
    return build(
        number("radius", math.nan),
        number("cant", 0.0),
        number("curve_length", 100.0),
        number("transition", 50.0 if reverse else 0.0),
        number("tangent", 20.0),
        Hand(str(table.get("hand", "left"))),
    )
