"""Out-of-round rollers and wheels (``wheelset_mj.track.roundness``) through the contact kernel.

On one wheel over an ideal roller (r_r = 0.7 m, crown 0.3 m; ``examples/wheel_on_roller.py``'s
contact data):

- a roller radius harmonic of order n shows in the normal force at ``n V / (2 pi r_r)``; with
  the wheel's axle held at its static height and at low speed (1.3 m/s: the contact damping's
  share ``c omega / k`` is 3e-3), its amplitude is the Hertz stiffness times the radius
  amplitude, ``k_H = dN/ddelta = 1.5 N0 / delta0`` (N = K delta^1.5), times n_z, within 2 %;
- a wheel flat rings the unsprung mass on its Hertz spring: the wheel's bounce after the flat
  oscillates at ``f = sqrt(k_H / m) sqrt(1 - zeta^2) / (2 pi)`` (zeta of the contact damping on
  this mass), within 5 %;
- a Simulation on the roller rig with a roller harmonic sees it in every wheel's normal force;
- bad input: one line.
"""

from __future__ import annotations

import importlib.util
import math

import mujoco
import numpy as np
import pytest

import contact_plugin as cp
from tests.paths import ROOT
from wheelset_mj.errors import ScenarioError
from wheelset_mj.track.roundness import OutOfRoundness, RadiusHarmonic, RoundnessExcitation

G = 9.81


def _example():
    spec = importlib.util.spec_from_file_location("ex", ROOT / "examples" / "wheel_on_roller.py")
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)
    return ex


def _wheel(held: bool, roundness: OutOfRoundness, speed: float):
    """The wheel on the ideal roller, its axle held at the static height or on a vertical
    slide; the support moved by ``roundness``."""
    ex = _example()
    setup = cp.build_contact_setup(ex.contact_params(), speed, cp.CreepModel.LINEAR, flange=False)
    z = ex.CENTRE_Z + (setup.static_vertical if held else 0.0)
    lift = "" if held else '<joint name="lift" type="slide" axis="0 0 1"/>'
    mjcf = f"""
    <mujoco><option timestep="1e-4" integrator="implicitfast" gravity="0 0 {-G}"/>
      <worldbody><body name="wheel" pos="0 0 {z}">{lift}
        <joint name="spin" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="{ex.MASS}" diaginertia="40 {ex.SPIN_INERTIA} 40"/>
      </body></worldbody></mujoco>"""
    pair = cp.WheelPair("wheel", 0, setup, None, (0.0, 0.0, ex.CENTRE_Z))
    (pair,) = RoundnessExcitation(roundness, speed, on_rollers=True).moved([pair])
    model = cp.declare_pairs(mujoco.MjSpec.from_string(mjcf), [pair])
    data = mujoco.MjData(model)
    if not held:
        data.qpos[model.joint("lift").qposadr[0]] = setup.static_vertical
    data.qvel[model.joint("spin").dofadr[0]] = speed / ex.R0
    return ex, setup, model, data


def _run(model, data, duration: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    cp.install_native()
    n = int(round(duration / model.opt.timestep))
    t, force, nz = np.zeros(n), np.zeros(n), np.zeros(n)
    for k in range(n):
        mujoco.mj_step(model, data)
        record = cp.pair_records(data)[0]
        t[k], force[k], nz[k] = data.time, record[cp.WheelOut.N], record[cp.WheelOut.NX + 2]
    return t, force, nz


def test_a_roller_harmonic_shows_at_its_frequency_with_the_hertz_stiffness():
    speed, order, amplitude = 1.3, 6, 0.2e-6
    harmonic = OutOfRoundness(roller=(RadiusHarmonic(order, amplitude, 0.4),))
    ex, setup, model, data = _wheel(True, harmonic, speed)
    t, force, nz = _run(model, data, 1.2)
    omega = order * speed / ex.R_ROLLER  # n V / r_r [rad/s]
    basis = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(basis, force, rcond=None)
    measured = math.hypot(coef[0], coef[1])
    n0 = coef[2]
    k = float(cp.pair_contact(model, 0)[cp.ContactParam.K])
    delta0 = (n0 / k) ** (2.0 / 3.0)
    hertz = 1.5 * n0 / delta0  # dN/ddelta at N0
    assert measured == pytest.approx(hertz * amplitude * float(np.mean(nz)), rel=0.02)
    # and at that frequency: the force's spectrum peaks at n V / (2 pi r_r)
    freqs = np.fft.rfftfreq(t.size, t[1] - t[0])
    peak = freqs[int(np.argmax(np.abs(np.fft.rfft(force - force.mean()))))]
    assert peak == pytest.approx(omega / (2 * math.pi), abs=1.0 / (t[-1] - t[0]))


def test_a_wheel_flat_rings_the_unsprung_mass_on_the_hertz_spring():
    speed = 4.0
    flat = OutOfRoundness(flat=(0.01, 5e-6))
    ex, setup, model, data = _wheel(False, flat, speed)
    # the flat sits at the start of the circumference: it passes in the first 2.5 ms
    t, force, _ = _run(model, data, 0.08)
    ring = t > 0.01  # after the flat
    dn = force[ring] - ex.MASS * G
    crossings = t[ring][1:][np.diff(np.sign(dn)) != 0]
    period = 2.0 * float(np.mean(np.diff(crossings[:12])))
    k = float(cp.pair_contact(model, 0)[cp.ContactParam.K])
    n0 = ex.MASS * G
    hertz = 1.5 * k ** (2.0 / 3.0) * n0 ** (1.0 / 3.0)
    c = float(cp.pair_contact(model, 0)[cp.ContactParam.DAMPING]) * math.sqrt(hertz)
    zeta = c / (2.0 * math.sqrt(hertz * ex.MASS))
    expected = math.sqrt(hertz / ex.MASS) * math.sqrt(1.0 - zeta**2) / (2.0 * math.pi)
    assert 1.0 / period == pytest.approx(expected, rel=0.05)


def test_a_rig_simulation_sees_the_roller_harmonic():
    from wheelset_mj.config.params import reference_params
    from wheelset_mj.sim.simulation import Simulation

    params = reference_params().with_support("rollers")
    order, speed = 8, 10.0
    sim = Simulation(
        params, speed=speed, roundness=OutOfRoundness(roller=(RadiusHarmonic(order, 2e-6),))
    )
    result = sim.run(0.5)
    assert result.status.value == "completed"
    force = result.wheels["normal_force"][result.time > 0.1, 0]
    t = result.time[result.time > 0.1]
    freqs = np.fft.rfftfreq(t.size, t[1] - t[0])
    peak = freqs[int(np.argmax(np.abs(np.fft.rfft(force - force.mean()))))]
    expected = order * speed / (2 * math.pi * params.support.roller_radius)
    assert peak == pytest.approx(expected, abs=1.5 / (t[-1] - t[0]))


def test_bad_out_of_roundness_is_one_line():
    from wheelset_mj.config.params import reference_params
    from wheelset_mj.sim.simulation import Simulation

    with pytest.raises(ScenarioError, match="order must be"):
        RadiusHarmonic(0, 1e-6)
    with pytest.raises(ScenarioError, match="not both"):
        OutOfRoundness(roller=(RadiusHarmonic(2, 1e-6),), flat=(0.05, 1e-3))
    track = reference_params().with_support("track")
    with pytest.raises(ScenarioError, match="need a roller rig"):
        Simulation(track, speed=10.0, roundness=OutOfRoundness(roller=(RadiusHarmonic(2, 1e-6),)))
    rig = reference_params().with_support("rollers")
    with pytest.raises(ScenarioError, match="not below the radius"):
        Simulation(rig, speed=10.0, roundness=OutOfRoundness(roller=(RadiusHarmonic(2, 5.0),)))
