"""A constant curve, or its emulation on a rig, written into a Simulation's model.

On track (``docs/CURVES.md``) the MuJoCo world is the frame that follows the track centre
line; in a curve it turns at ``Omega = V / R``. What the curve changes for the bodies and the
contact, and how each part reaches the model:

* the effective gravity of the turning, canted frame (``SteadyCurve.effective_gravity``:
  lateral ``-sign a_nc``, vertical ``-g_n``) on every body: ``model.opt.gravity``;
* the rails' material velocity in the turning frame, ``-V x - Omega z x r``: at a wheel's
  contact, ``sigma a0`` to the side of the centre, the rail runs at ``-V (1 - sigma a0 / R)``
  (the outer rail faster). It reaches the kernel as each pair's frame speed
  (``ContactParam.FRAME_SPEED = sigma Omega a0``, subtracted from the wheel's velocity): the
  longitudinal part of the wheel's twist relative to the turning rails at the nominal lever
  ``a0``. The frame's rotation about the contact normal in the spin creepage (``Omega / V =
  1 / R``) and the yaw of the track under a wheelset away from the vehicle's reference
  (``x_i / R``) need the kernel's support-frame channel and are not in this path
  (``docs/CURVES.md``: their size);
* a rig's emulation of the same curve (``Emulation.RIG``): the roller pair's surface speeds
  ``V (1 -+ a0 / R)`` (the ideal rollers' pair frame speeds, as on track: what independent
  drives give with no speed error; ``speed_error`` adds a relative error to the left roller's
  speed only, ``docs/CURVES.md``), and the cant deficiency's lateral force ``m a_nc`` on every
  body (``opt.gravity`` lateral, vertical ``g``: the rig is not canted and does not turn).

Nothing is written without a curve, so a straight run is the model as built.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from contact_plugin import ContactParam, pair_contact
from wheelset_mj.errors import ScenarioError
from wheelset_mj.track.steady_curve import SteadyCurve

if TYPE_CHECKING:
    from wheelset_mj.sim.simulation import Simulation

__all__ = ["CurvePair", "Emulation", "apply_curve", "curve_pairs", "clear_curve"]


class Emulation(Enum):
    """How a curve reaches the model: on track, or emulated on a rig."""

    TRACK = "track"
    RIG = "rig"


@dataclass(frozen=True)
class CurvePair:
    """One contact pair as the curve sees it: index, side sign (-1 right, +1 left), the
    wheelset's nominal longitudinal position x_i [m] and its half contact spacing a0 [m]."""

    index: int
    sigma: float
    x: float
    a0: float


def curve_pairs(sim: Simulation) -> tuple[CurvePair, ...]:
    """The pairs of a ``Simulation`` (the single wheelset's two, or every wheelset's), with
    the half contact spacing of the wheelset's parameter set."""
    fleet = sim.fleet
    params = sim.params
    if fleet is None:
        a0 = params.wheelset.contact_half_distance
        return (CurvePair(0, -1.0, 0.0, a0), CurvePair(1, 1.0, 0.0, a0))
    out: list[CurvePair] = []
    for ws in fleet.built.wheelsets:
        right, left = ws.pairs
        a0 = ws.params.wheelset.contact_half_distance
        out.append(CurvePair(right, -1.0, ws.origin[0], a0))
        out.append(CurvePair(left, 1.0, ws.origin[0], a0))
    return tuple(out)


def apply_curve(
    sim: Simulation,
    curve: SteadyCurve,
    emulation: Emulation | str = Emulation.TRACK,
    speed_error: float = 0.0,
) -> None:
    """Write ``curve`` (or a rig's emulation of it) into ``sim.model`` (module docstring);
    ``speed_error`` [-]: relative error of the left roller's surface speed (rig only)."""
    mode = Emulation(emulation)
    speed = float(sim.speed)  # noqa: B009
    if abs(speed - curve.speed) > 1e-9 * curve.speed:
        raise ScenarioError(
            f"curve speed = {curve.speed:g} m/s differs from the simulation's {speed:g} m/s; "
            "build the curve at the simulation's speed"
        )
    if mode is Emulation.TRACK and speed_error != 0.0:
        raise ScenarioError("speed_error applies to a rig's emulation only; give 0 on track")
    model = sim.model
    gravity = curve.effective_gravity
    if mode is Emulation.RIG:
        gravity = np.array([0.0, gravity[1], -curve.gravity])
    model.opt.gravity[:] = gravity
    omega = curve.yaw_rate
    for pair in curve_pairs(sim):
        frame = pair.sigma * omega * pair.a0
        if mode is Emulation.RIG and pair.sigma > 0.0:
            frame -= speed_error * speed  # the left roller's surface runs at -V (1 + error) ...
        pair_contact(model, pair.index)[ContactParam.FRAME_SPEED] = frame


def clear_curve(sim: Simulation, gravity: float) -> None:
    """Back to straight track: gravity ``(0, 0, -g)`` and no pair frame speed."""
    model = sim.model
    model.opt.gravity[:] = [0.0, 0.0, -gravity]
    for pair in curve_pairs(sim):
        pair_contact(model, pair.index)[ContactParam.FRAME_SPEED] = 0.0
