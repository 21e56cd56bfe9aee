"""A constant-radius curve seen from a frame that follows the vehicle: the frame's yaw rate,
the cant deficiency and the effective gravity every body feels.

The simulation frame translates with the vehicle at V along the track and, in a curve of
radius R, turns with it at ``Omega = V / R`` about the vertical (signed: > 0 for a left-hand
curve, the project's frame x forward, y left, z up); it is rolled with the track's cant angle
``phi = asin(h / s)`` (h the cant, s the track spacing). In that frame every body feels,
besides gravity, the centrifugal acceleration ``V^2 / R`` away from the curve's centre; the
sum, resolved in the canted frame (Iwnicki 2006, Handbook of Railway Vehicle Dynamics,
ch. 5 and 10; EN 13803 for the cant relations), is

    lateral (towards the curve's outside)  a_nc = V^2 / R cos(phi) - g sin(phi)
    vertical (downwards)                   g_n  = g cos(phi) + V^2 / R sin(phi)

``a_nc`` is the uncompensated lateral acceleration; the equilibrium cant is
``h_eq = s V^2 / (g R)`` (small angles) and the cant deficiency ``I = h_eq - h``, with
``a_nc ~= g I / s``. The centrifugal acceleration varies over the vehicle by ``Omega^2`` times
the distance (relative a0 / R): it is taken uniform, which is what ``opt.gravity`` of a
MuJoCo model can carry. The Coriolis accelerations ``2 Omega x v_rel`` of the bodies' motion
relative to the frame and the gyroscopic moment ``Omega x (I omega)`` of the spinning wheels
are left out (see ``docs/CURVES.md`` for their size).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wheelset_mj.errors import ScenarioError
from wheelset_mj.track.alignment import (
    STANDARD_TRACK_SPACING,
    Hand,
    check_cant,
)

__all__ = ["SteadyCurve"]


@dataclass(frozen=True)
class SteadyCurve:
    """A constant curve of ``radius`` R [m] with ``cant`` h [m] (>= 0, the outer rail raised)
    run at ``speed`` V [m/s], turning to ``hand``; ``track_spacing`` s [m]; ``gravity`` g
    [m/s^2]."""

    radius: float
    cant: float
    speed: float
    hand: Hand = Hand.LEFT
    track_spacing: float = STANDARD_TRACK_SPACING
    gravity: float = 9.81

    def __post_init__(self) -> None:
        if not (math.isfinite(self.radius) and self.radius > 0.0):
            raise ScenarioError(f"curve radius = {self.radius!r} m; give a finite radius > 0")
        check_cant(self.cant)
        if not (math.isfinite(self.speed) and self.speed > 0.0):
            raise ScenarioError(f"speed = {self.speed!r} m/s; give a finite speed > 0")
        object.__setattr__(self, "hand", Hand(self.hand))

    @classmethod
    def from_cant_deficiency(
        cls,
        radius: float,
        cant: float,
        deficiency: float,
        hand: Hand | str = Hand.LEFT,
        track_spacing: float = STANDARD_TRACK_SPACING,
        gravity: float = 9.81,
    ) -> SteadyCurve:
        """The curve run at the speed whose cant deficiency is ``deficiency`` [m]: the exact
        ``a_nc = g I / s`` with the angles, ``V^2 / R = g (sin(phi) + I / s) / cos(phi)``."""
        check_cant(cant)
        phi = math.asin(cant / track_spacing)
        centripetal = gravity * (math.sin(phi) + deficiency / track_spacing) / math.cos(phi)
        if centripetal <= 0.0:
            raise ScenarioError(
                f"cant deficiency = {deficiency * 1e3:g} mm with cant {cant * 1e3:g} mm needs "
                "a speed <= 0; give a larger cant deficiency"
            )
        speed = math.sqrt(centripetal * radius)
        return cls(radius, cant, speed, Hand(hand), track_spacing, gravity)

    @property
    def sign(self) -> float:
        """+1 for a left-hand curve, -1 for a right-hand one."""
        return self.hand.sign

    @property
    def curvature(self) -> float:
        """Signed curvature 1/R [1/m] (> 0 to the left)."""
        return self.sign / self.radius

    @property
    def cant_angle(self) -> float:
        """phi = asin(h / s) [rad], unsigned (the outer rail up)."""
        return math.asin(self.cant / self.track_spacing)

    @property
    def yaw_rate(self) -> float:
        """Omega = V / R [rad/s] about +z (signed with the hand)."""
        return self.speed * self.curvature

    @property
    def centripetal(self) -> float:
        """V^2 / R [m/s^2]."""
        return self.speed**2 / self.radius

    @property
    def equilibrium_cant(self) -> float:
        """The cant [m] with no uncompensated acceleration: ``s sin(phi_eq)`` with
        ``tan(phi_eq) = V^2 / (g R)``."""
        return self.track_spacing * math.sin(math.atan2(self.centripetal, self.gravity))

    @property
    def cant_deficiency(self) -> float:
        """I [m], defined by ``a_nc = g I / s`` (exact in the angles; ``h_eq - h`` to first
        order)."""
        return self.uncompensated_acceleration * self.track_spacing / self.gravity

    @property
    def uncompensated_acceleration(self) -> float:
        """a_nc = V^2 / R cos(phi) - g sin(phi) [m/s^2], towards the curve's outside."""
        phi = self.cant_angle
        return self.centripetal * math.cos(phi) - self.gravity * math.sin(phi)

    @property
    def normal_acceleration(self) -> float:
        """g_n = g cos(phi) + V^2 / R sin(phi) [m/s^2], the effective gravity normal to the
        track plane (downwards)."""
        phi = self.cant_angle
        return self.gravity * math.cos(phi) + self.centripetal * math.sin(phi)

    @property
    def effective_gravity(self) -> np.ndarray:
        """The effective gravity (x, y, z) [m/s^2] in the canted, turning frame, MuJoCo's
        ``opt.gravity``: outwards is -y in a left-hand curve."""
        return np.array(
            [0.0, -self.sign * self.uncompensated_acceleration, -self.normal_acceleration]
        )
