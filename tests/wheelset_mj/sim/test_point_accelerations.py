"""Point accelerations of a run (``wheelset_mj.sim.accelerations``), on irregular track.

- a body-fixed point's recorded acceleration equals the second time derivative of its recorded
  position (central differences of ``xpos + R offset``) within 1 % of its amplitude, on the
  car body's floor corner of the car over a harmonic level and alignment;
- a body at rest reads zero (gravity taken out);
- a missing body is a one-line error.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from wheelset_mj.config.params import load_params
from wheelset_mj.errors import ScenarioError
from wheelset_mj.sim.accelerations import PointAccelerations
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.track import TrackIrregularity

V = 30.0


class _Positions:
    def __init__(self, body: str, offset: np.ndarray) -> None:
        self.body, self.offset, self.rows = body, offset, []

    def start(self, sim):
        self.id = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_BODY, self.body)

    def sample(self, sim, index):
        d = sim.data
        self.rows.append(d.xpos[self.id] + d.xmat[self.id].reshape(3, 3) @ self.offset)

    def finish(self, sim, result):
        pass


def _track(length: float) -> TrackIrregularity:
    s = np.arange(0.0, length, 0.1)
    wave = np.sin(2 * math.pi * s / 15.0)
    zero = np.zeros_like(s)
    return TrackIrregularity(s, 1e-3 * wave, 1e-3 * np.cos(2 * math.pi * s / 9.0), zero, zero)


def test_the_point_acceleration_is_the_second_derivative_of_its_position():
    params = load_params("cooperrider_bogie").with_support("track")
    sim = Simulation(params, speed=V, vehicle="car", irregularity=_track(200.0))
    body = "car"
    offset = np.array([7.0, 1.2, 1.1])
    acc = PointAccelerations({"floor": (body, offset)})
    pos = _Positions(body, offset)
    result = sim.run(2.0, sample_rate=2000.0, observers=(acc, pos))
    assert result.status.value == "completed"
    p = np.asarray(pos.rows)
    t = acc.time
    dt = np.diff(t)
    assert np.allclose(dt, dt[0], rtol=1e-6)
    second = (p[2:] - 2 * p[1:-1] + p[:-2]) / dt[0] ** 2
    a = acc.series["floor"][1:-1]
    keep = t[1:-1] > 0.8
    for axis in (1, 2):
        scale = float(np.max(np.abs(a[keep, axis])))
        assert scale > 1e-3
        err = float(np.max(np.abs(second[keep, axis] - a[keep, axis])))
        assert err <= 0.01 * scale, (axis, err, scale)


def test_a_body_at_rest_reads_zero_and_a_missing_body_is_one_line():
    params = load_params("cooperrider_bogie").with_support("track")
    sim = Simulation(params, speed=V)
    acc = PointAccelerations({"world_fixed": ("wheelset", (0.0, 0.0, 0.0))})
    acc.start(sim)
    mujoco.mj_forward(sim.model, sim.data)
    sim.data.qacc[:] = 0.0
    sim.data.qvel[:] = 0.0
    acc.sample(sim, 0)
    acc.finish(sim, None)
    np.testing.assert_allclose(acc.series["world_fixed"][0], 0.0, atol=1e-12)
    with pytest.raises(ScenarioError, match="does not have"):
        PointAccelerations({"x": ("nobody", (0, 0, 0))}).start(sim)
