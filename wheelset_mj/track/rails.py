"""Each rail's position, slope and velocity under a wheel at distance s along the track.

``RailSplines(track)`` fits a cubic spline (scipy ``CubicSpline``, not-a-knot ends) through each
rail's samples of ``TrackIrregularity.rails()``: y_L, y_R (lateral, left > 0) and z_L, z_R
(vertical, up > 0) [m]. ``at(s)`` gives the four positions [m] and slopes d/ds [m/m] at the
distances ``s`` [m]; a wheel moving forward at speed V [m/s] sees the rail move at
``velocity = V * slope`` [m/s] (the irregularity is fixed to the ground). The spline is C2, so
the contact sees a continuous slope between samples; between samples it follows the data to
O(h^4) in position and O(h^3) in slope for a step h much shorter than the wavelength.
``breakpoints`` and ``coefficients`` (shape (4, n - 1) per rail, scipy's power basis on each
interval: sum_m c[m, i] (s - s_i)^(3 - m)) are the arrays a compiled kernel evaluates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wheelset_mj.errors import ParameterError
from wheelset_mj.track.irregularity import TrackIrregularity

RAILS: tuple[str, ...] = ("y_left", "y_right", "z_left", "z_right")


@dataclass(frozen=True)
class RailSample:
    """Rail positions [m] and slopes [m/m] at distances ``s`` [m], each (len(s),) per rail."""

    s: np.ndarray
    position: dict[str, np.ndarray]
    slope: dict[str, np.ndarray]

    def velocity(self, speed: float) -> dict[str, np.ndarray]:
        """Each rail's velocity [m/s] under a wheel moving forward at ``speed`` [m/s]."""
        return {name: speed * value for name, value in self.slope.items()}


class RailSplines:
    """Cubic splines of the four rail positions of ``track`` (module docstring)."""

    def __init__(self, track: TrackIrregularity) -> None:
        if track.distance.size < 4:
            raise ParameterError("a rail spline needs at least 4 samples of the irregularity")
        from scipy.interpolate import CubicSpline  # deferred: a slow import a run may not need

        rails = track.rails()
        self.breakpoints = np.asarray(track.distance, dtype=float)
        self._splines = {
            name: CubicSpline(self.breakpoints, getattr(rails, name)) for name in RAILS
        }

    @property
    def coefficients(self) -> dict[str, np.ndarray]:
        """Per rail, scipy's (4, n - 1) power-basis coefficients (module docstring)."""
        return {name: np.asarray(sp.c) for name, sp in self._splines.items()}

    def at(self, s: np.ndarray | float) -> RailSample:
        """Positions and slopes at ``s`` [m]; outside the track's range it raises."""
        s_arr = np.atleast_1d(np.asarray(s, dtype=float))
        lo, hi = float(self.breakpoints[0]), float(self.breakpoints[-1])
        if float(np.min(s_arr)) < lo or float(np.max(s_arr)) > hi:
            raise ParameterError(
                f"distance outside the irregularity's range {lo:g}..{hi:g} m; "
                "give a longer track or a shorter run"
            )
        position = {name: np.asarray(sp(s_arr)) for name, sp in self._splines.items()}
        slope = {name: np.asarray(sp(s_arr, 1)) for name, sp in self._splines.items()}
        return RailSample(s_arr, position, slope)


__all__ = ["RAILS", "RailSample", "RailSplines"]
