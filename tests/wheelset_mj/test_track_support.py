"""Track irregularities on the contact pairs (``wheelset_mj.track.support``) and in a run.

- a single harmonic alignment of wavelength L at speed V excites the wheelset's lateral motion
  at V / L with the amplitude of the linearised model's frequency response
  ``H(w) = C (i w I - J)^-1 (b_y + i w b_ydot)`` (J: the any-model Jacobian; b_y, b_ydot: the
  accelerations per metre of rail offset and per m/s of rail velocity, by central differences
  of MuJoCo's forward dynamics with the live support-motion table set) within 2 %;
- every pair of a vehicle reads its rail at its own distance ``start + V t + x``;
- the rail frame puts the nominal contact point where the irregularity puts the rail;
- bad input: a rail beyond the flange clearance, a run longer than the track, an uneven step.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

import contact_plugin as cp
from contact_plugin.geometry.support_motion import MOTION_HEADER
from wheelset_mj.analysis.stability.any_model import continuous_jacobian, settle
from wheelset_mj.config.params import load_params, reference_params
from wheelset_mj.dofs import Dof
from wheelset_mj.errors import ScenarioError
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.track import TrackIrregularity
from wheelset_mj.track.support import RailExcitation

V = 30.0  # [m/s]


def _harmonic(
    length: float,
    wavelength: float,
    amplitude: float,
    step: float = 0.1,
    channel: str = "alignment",
) -> TrackIrregularity:
    s = np.arange(0.0, length, step)
    channels = dict.fromkeys(("alignment", "level", "cross_level", "gauge"), np.zeros_like(s))
    channels[channel] = amplitude * np.sin(2.0 * math.pi * s / wavelength)
    return TrackIrregularity(s, **channels, source="harmonic")


# channel -> (the wheelset dof it moves, the table's value and derivative columns)
INPUTS = {
    "alignment": (Dof.LATERAL, cp.MotionColumn.LATERAL, cp.MotionColumn.LATERAL_DU),
    "level": (Dof.VERTICAL, cp.MotionColumn.VERTICAL, cp.MotionColumn.VERTICAL_DU),
}


def _frequency_response(params, omega: float, channel: str = "alignment") -> complex:
    """The wheelset's displacement per metre of ``channel`` at ``omega`` [rad/s] (module
    docstring)."""
    flat = _harmonic(400.0, 20.0, 0.0)
    sim = Simulation(params, speed=V, irregularity=flat)
    settle(sim.model, sim.data, 0.2)
    mujoco.mj_forward(sim.model, sim.data)
    jac = continuous_jacobian(sim.model, sim.data)
    block = cp.pair_block(sim.model)
    stride = int(block[cp.BlockHeader.PAIR_STRIDE])
    rows = []
    for k in range(2):
        start = int(block[len(cp.BlockHeader) + k * stride + cp.PairSlot.MOTION])
        n = int(block[start])
        rows.append(block[start + MOTION_HEADER : start + MOTION_HEADER + 9 * n].reshape(n, 9))
    saved = [np.array(r) for r in rows]
    sim.data.time = 1.0  # inside the table (at its ends the rail's velocity is zero)

    def qacc(column: int, value: float) -> np.ndarray:
        for r in rows:
            r[:, column] = value
        mujoco.mj_forward(sim.model, sim.data)
        out = np.array(sim.data.qacc)
        for r, s in zip(rows, saved, strict=True):
            r[:] = s
        return out

    eps = 1e-6
    dof, value, rate = (int(i) for i in INPUTS[channel])
    b_y = (qacc(value, eps) - qacc(value, -eps)) / (2 * eps)
    # the kernel's rail velocity is rate * dq/du = V * (the derivative column)
    b_v = (qacc(rate, eps / V) - qacc(rate, -eps / V)) / (2 * eps)
    nv = sim.model.nv
    b = np.zeros(2 * nv, dtype=complex)
    b[nv:] = b_y + 1j * omega * b_v
    x = np.linalg.solve(1j * omega * np.eye(2 * nv) - jac, b)
    return complex(x[dof])


def _fit(t: np.ndarray, y: np.ndarray, omega: float) -> float:
    basis = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(basis, y, rcond=None)
    return float(math.hypot(coef[0], coef[1]))


@pytest.mark.slow
@pytest.mark.parametrize(
    ("channel", "wavelength"), [("alignment", 12.0), ("alignment", 25.0), ("level", 12.0)]
)
def test_a_harmonic_irregularity_gives_the_linear_frequency_response(channel, wavelength):
    params = reference_params().with_support("track")
    amplitude = 0.2e-3
    omega = 2.0 * math.pi * V / wavelength
    duration = 8.0
    track = _harmonic(V * duration + 60.0, wavelength, amplitude, channel=channel)
    sim = Simulation(params, speed=V, irregularity=track)
    result = sim.run(duration)
    assert result.status.value == "completed"
    dof = INPUTS[channel][0]
    series = result.pose["lateral" if dof == Dof.LATERAL else "vertical"]
    keep = result.time > duration - 4.0  # the transient and the fade-in gone
    t = result.time[keep]
    measured = _fit(t, series[keep], omega)
    # the response is at V / L: what the fit at that frequency leaves is small
    spectrum = np.abs(np.fft.rfft(series[keep] - series[keep].mean()))
    freqs = np.fft.rfftfreq(t.size, t[1] - t[0])
    assert abs(freqs[int(np.argmax(spectrum))] - V / wavelength) <= 1.0 / (t[-1] - t[0])
    h = abs(_frequency_response(params, omega, channel))
    assert measured == pytest.approx(h * amplitude, rel=0.02), (measured / amplitude, h)


def test_each_pair_reads_its_rail_at_its_own_distance():
    params = load_params("cooperrider_bogie").with_support("track")
    track = _harmonic(600.0, 20.0, 1e-3)
    sim = Simulation(params, speed=V, vehicle="car", irregularity=track, irregularity_start=50.0)
    block = cp.pair_block(sim.model)
    stride = int(block[cp.BlockHeader.PAIR_STRIDE])
    xs = sim._pair_x()
    assert len(set(np.round(xs, 6))) == 4  # four wheelsets, four places
    for k, x in enumerate(xs):
        row = block[len(cp.BlockHeader) + k * stride :]
        assert row[cp.PairSlot.MOTION_RATE] == V
        assert row[cp.PairSlot.MOTION_PHASE] == pytest.approx(50.0 + x, abs=1e-12)


@pytest.mark.parametrize("side", [0, 1])
def test_the_rail_frame_puts_the_contact_point_on_the_rail(side):
    """d + Rx(phi) P0 = P0 + (0, y_rail, z_rail) at every sample, for a track of all four
    channels (cross level 4 mm: phi = 2.7 mrad)."""
    s = np.arange(0.0, 50.0, 0.25)
    wave = np.sin(2 * math.pi * s / 17.0)
    track = TrackIrregularity(s, 2e-3 * wave, 1e-3 * wave, 4e-3 * wave, 1.5e-3 * wave)
    b, r0 = 0.75, 0.45
    ex = RailExcitation(track, V, b, fade_in=0.0)
    table = ex.table(side, r0)
    rows = table[MOTION_HEADER:].reshape(-1, 9)
    rails = track.rails()
    y = rails.y_left if side else rails.y_right
    z = rails.z_left if side else rails.z_right
    phi = (rails.z_left - rails.z_right) / (2 * b)
    assert np.allclose(rows[:, cp.MotionColumn.ROLL], phi, rtol=0, atol=1e-15)
    p0 = np.array([0.0, b if side else -b, -r0])
    for k in range(0, s.size, 7):
        c, sn = math.cos(phi[k]), math.sin(phi[k])
        rot = np.array([[1, 0, 0], [0, c, -sn], [0, sn, c]])
        d = np.array([0.0, rows[k, cp.MotionColumn.LATERAL], rows[k, cp.MotionColumn.VERTICAL]])
        np.testing.assert_allclose(d + rot @ p0, p0 + [0.0, y[k], z[k]], rtol=0, atol=1e-15)


def test_bad_irregularities_are_one_line_errors():
    params = reference_params().with_support("track")
    big = _harmonic(200.0, 20.0, 2.0 * params.flange.clearance)
    with pytest.raises(ScenarioError, match="flange clearance"):
        Simulation(params, speed=V, irregularity=big)
    short = _harmonic(50.0, 20.0, 1e-4)
    sim = Simulation(params, speed=V, irregularity=short)
    with pytest.raises(ScenarioError, match="longer track"):
        sim.run(2.0)
    s = np.array([0.0, 0.25, 0.5, 1.0, 1.25])
    uneven = TrackIrregularity(s, *(np.zeros(5) for _ in range(4)))
    with pytest.raises(ScenarioError, match="evenly spaced"):
        Simulation(params, speed=V, irregularity=uneven)
    with pytest.raises(ScenarioError, match="compiled=True"):
        Simulation(params, speed=V, irregularity=short, compiled=False)
