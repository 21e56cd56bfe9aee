"""The support-frame channel (``contact_plugin.geometry.support_motion``) and the kernel on it.

- the compiled frame equals its readable twin (scipy's Hermite spline and rotation) anywhere,
  inside the table and beyond its ends;
- the interpolant is exact for a cubic (values and derivatives at the knots of a cubic give the
  cubic and its derivative everywhere between them);
- frame covariance of the whole kernel: a support displaced by a rigid motion (offsets, roll,
  yaw, their rates, a frame yaw rate) under a wheelset displaced by the same rigid motion gives
  the nominal contact exactly, its force turned by ``R_s`` (the geometry and the creepages see
  nothing of a motion the wheel shares);
- a zero-motion table runs bit for bit as no table;
- bad tables: one-line errors when packed, refused by the block check.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

import contact_plugin as cp
from contact_plugin.component.native import install_native
from contact_plugin.component.pairs import HEADER_SIZE, PAIR_STRIDE, PairSlot
from contact_plugin.geometry.support_motion import (
    MOTION_HEADER,
    N_MOTION_FRAME,
    MotionFrame,
    MotionHeader,
    pack_motion,
    support_frame_nb,
    support_frame_ref,
)

RNG = np.random.default_rng(7)


@pytest.fixture(autouse=True)
def _restore_passive():
    """The process-global passive callback as it was (a Simulation installs the kernel; the
    face's tests, possibly next on this worker, start without one)."""
    previous = mujoco.get_mjcb_passive()
    yield
    mujoco.set_mjcb_passive(previous)


def _random_table(n: int = 40) -> np.ndarray:
    return pack_motion(
        -1.0, 0.25, RNG.normal(0, 2e-3, n), RNG.normal(0, 1e-3, n), RNG.normal(0, 2e-3, n),
        RNG.normal(0, 3e-3, n), frame_yaw=RNG.normal(0, 1e-3, n), pivot_x=1.3,
    )  # fmt: skip


def test_support_frame_kernel_equals_its_twin():
    table = _random_table()
    frame = np.zeros(N_MOTION_FRAME)
    for u in np.concatenate([RNG.uniform(-3.0, 12.0, 60), [-1.0, 8.75, 0.0, 0.25]]):
        rate = float(RNG.uniform(-40.0, 40.0))
        support_frame_nb(table, u, rate, frame)
        ref = support_frame_ref(table, float(u), rate)
        np.testing.assert_allclose(frame, ref, rtol=0.0, atol=1e-13 * (1.0 + abs(rate)))


def test_a_periodic_table_wraps_and_equals_its_twin():
    """A radius harmonic around a circumference of 2 m: the same frame one period on, or
    back, and the kernel equal to its twin there."""
    u = np.linspace(0.0, 2.0, 41)
    q = 1e-4 * np.cos(2 * np.pi * 3 * u / 2.0)
    q[-1] = q[0]
    table = pack_motion(0.0, 0.05, vertical=q, periodic=True)
    a, b = np.zeros(N_MOTION_FRAME), np.zeros(N_MOTION_FRAME)
    for x in RNG.uniform(0.0, 2.0, 20):
        support_frame_nb(table, x, 7.0, a)
        for shift in (-4.0, 2.0, 6.0):
            support_frame_nb(table, x + shift, 7.0, b)
            np.testing.assert_allclose(b, a, rtol=0.0, atol=1e-15)
        np.testing.assert_allclose(a, support_frame_ref(table, x + 6.0, 7.0), atol=1e-13)
    # the spline is periodic: the rate is continuous across the seam
    support_frame_nb(table, 2.0 - 1e-9, 7.0, a)
    support_frame_nb(table, 1e-9, 7.0, b)
    assert a[MotionFrame.V + 2] == pytest.approx(b[MotionFrame.V + 2], abs=1e-9)
    with pytest.raises(cp.ContactInputError, match="first and last samples"):
        pack_motion(0.0, 0.05, vertical=q + np.linspace(0, 1e-5, q.size), periodic=True)


def test_the_interpolant_is_exact_for_a_cubic():
    def q(u):
        return 1e-3 * (0.3 - 0.5 * u + 0.2 * u**2 - 0.07 * u**3)

    def dq(u):
        return 1e-3 * (-0.5 + 0.4 * u - 0.21 * u**2)

    u = 0.5 * np.arange(9)
    table = pack_motion(0.0, 0.5, vertical=q(u), derivatives={"vertical": dq(u)})
    frame = np.zeros(N_MOTION_FRAME)
    for x in np.linspace(0.01, 3.99, 37):
        support_frame_nb(table, x, 2.0, frame)
        assert frame[MotionFrame.D + 2] == pytest.approx(q(x), rel=1e-13, abs=1e-18)
        assert frame[MotionFrame.V + 2] == pytest.approx(2.0 * dq(x), rel=1e-13, abs=1e-18)


# --- the kernel on a moved support ------------------------------------------------------------


def _scene(
    name: str, support: str, motions: tuple[cp.SupportMotion | None, cp.SupportMotion | None]
) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The single-wheelset scene of parameter set ``name`` on ``support`` with each pair's
    ``motions`` (a ``SupportMotion`` or None), and its Simulation (state, setup)."""
    from wheelset_mj.config.params import load_params, reference_params
    from wheelset_mj.models.builder import WHEELSET_BODY, build_spec
    from wheelset_mj.sim.simulation import Simulation

    params = reference_params() if name == "reference" else load_params(name)
    params = params.with_support(support)
    sim = Simulation(params, speed=30.0)
    table = None if sim.profile is None else sim.profile.table
    pairs = [
        dataclasses.replace(p, motion=m)
        for p, m in zip(
            cp.wheelset_pairs(WHEELSET_BODY, sim.setup, profile=table), motions, strict=True
        )
    ]
    model = cp.declare_pairs(build_spec(sim.params, sim.dt), pairs)
    data = mujoco.MjData(model)
    data.qpos[:] = sim.data.qpos
    data.qvel[:] = sim.data.qvel
    return model, data


def _forward(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    install_native()
    mujoco.mj_forward(model, data)
    return np.array(cp.pair_records(data))


RIGID = {"y": 1.2e-3, "z": -0.8e-3, "phi": 2e-3, "psi": -1.5e-3}
RATES = {"y": 0.02, "z": -0.01, "phi": 0.03, "psi": 0.015, "omega": 0.01}


def _rigid_motion(time_now: float) -> cp.SupportMotion:
    """A support at RIGID, moving at RATES (a table in time, linear channels)."""
    t = np.array([-1.0, 0.0, 1.0, 2.0]) + time_now
    tau = t - time_now
    table = pack_motion(
        float(t[0]), 1.0,
        RIGID["y"] + RATES["y"] * tau, RIGID["z"] + RATES["z"] * tau,
        RIGID["phi"] + RATES["phi"] * tau, RIGID["psi"] + RATES["psi"] * tau,
        derivatives={k: np.full(4, RATES[c]) for k, c in
                     (("lateral", "y"), ("vertical", "z"), ("roll", "phi"), ("yaw", "psi"))},
        frame_yaw=np.full(4, RATES["omega"]), pivot_x=0.0,
    )  # fmt: skip
    return cp.SupportMotion(table, rate=1.0, phase=0.0)


@pytest.mark.parametrize(
    ("name", "support"),
    [("reference", "track"), ("reference", "rollers"), ("s1002_uic60", "track")],
)
def test_a_motion_the_wheelset_shares_leaves_the_contact_unchanged(name, support):
    """Support and wheelset displaced by one rigid motion: the nominal records, turned."""
    from wheelset_mj.dofs import Dof

    nominal_model, nominal = _scene(name, support, (None, None))
    base = _forward(nominal_model, nominal)
    assert np.all(base[:, cp.WheelOut.N] > 0.0)
    motion = _rigid_motion(0.0)
    model, data = _scene(name, support, (motion, motion))
    q, v = data.qpos, data.qvel
    assert q[Dof.YAW] == q[Dof.ROLL] == v[Dof.YAW] == v[Dof.ROLL] == 0.0
    frame = support_frame_ref(motion.table, 0.0, 1.0)
    rot = frame[MotionFrame.R : MotionFrame.R + 9].reshape(3, 3)
    d = frame[MotionFrame.D : MotionFrame.D + 3]
    w = frame[MotionFrame.W : MotionFrame.W + 3]
    # the wheelset's centre and velocity carried by the support's rigid motion
    centre0 = np.array([q[Dof.LONGITUDINAL], q[Dof.LATERAL], q[Dof.VERTICAL]])
    v0 = np.array([v[Dof.LONGITUDINAL], v[Dof.LATERAL], v[Dof.VERTICAL]])
    centre = d + rot @ centre0
    vs = frame[MotionFrame.V : MotionFrame.V + 3] + np.cross(w, centre - d)
    vs += RATES["omega"] * np.cross([0.0, 0.0, 1.0], centre)
    velocity = rot @ v0 + vs
    for i, dof in enumerate((Dof.LONGITUDINAL, Dof.LATERAL, Dof.VERTICAL)):
        q[dof] = centre[i]
        v[dof] = velocity[i]
    # yaw, then roll about the yawed x (R_s = Rz Rx); the chain's angular velocity is w + Omega
    q[Dof.YAW] = RIGID["psi"]
    q[Dof.ROLL] = RIGID["phi"]
    v[Dof.YAW] = RATES["psi"] + RATES["omega"]
    v[Dof.ROLL] = RATES["phi"]
    moved = _forward(model, data)
    scalar = [cp.WheelOut.N, cp.WheelOut.TX, cp.WheelOut.TY, cp.WheelOut.MZ, cp.WheelOut.VX,
              cp.WheelOut.VY, cp.WheelOut.SPIN, cp.WheelOut.A, cp.WheelOut.B]  # fmt: skip
    np.testing.assert_allclose(moved[:, scalar], base[:, scalar], rtol=1e-7, atol=1e-9)
    for col in (cp.WheelOut.FX, cp.WheelOut.MX, cp.WheelOut.NX):
        np.testing.assert_allclose(
            moved[:, col : col + 3], base[:, col : col + 3] @ rot.T, rtol=1e-7, atol=1e-6
        )
    np.testing.assert_allclose(
        moved[:, cp.WheelOut.PX : cp.WheelOut.PX + 3],
        d + base[:, cp.WheelOut.PX : cp.WheelOut.PX + 3] @ rot.T, rtol=0.0, atol=1e-9,
    )  # fmt: skip


def test_a_moved_support_under_a_still_wheelset_changes_the_contact():
    """The comparison above can fail: the support raised 0.1 mm under a wheelset that stays
    loads both wheels more, as Hertz's law N = K delta^1.5 of the larger approach says."""
    model0, d0 = _scene("reference", "track", (None, None))
    base = _forward(model0, d0)
    rise = 1e-4
    table = pack_motion(-1.0, 1.0, vertical=np.full(4, rise), derivatives={"vertical": np.zeros(4)})
    motion = cp.SupportMotion(table)
    model, data = _scene("reference", "track", (motion, motion))
    moved = _forward(model, data)
    n0 = base[:, cp.WheelOut.N]
    n1 = moved[:, cp.WheelOut.N]
    assert np.all(n1 > n0)
    k = float(cp.pair_contact(model, 0)[cp.ContactParam.K])
    delta0 = (n0 / k) ** (2.0 / 3.0)
    # the approach grows by the rise along the normal: rise n_z (n_z = cos of the contact angle)
    expected = k * (delta0 + rise * base[:, cp.WheelOut.NX + 2]) ** 1.5
    np.testing.assert_allclose(n1, expected, rtol=1e-4)


def test_zero_motion_runs_bit_for_bit_as_no_motion():
    for name, support in (("reference", "track"), ("s1002_uic60", "track")):
        zero = pack_motion(0.0, 0.5, np.zeros(50), np.zeros(50), np.zeros(50), np.zeros(50))
        motion = cp.SupportMotion(zero, rate=30.0, phase=0.0)
        runs = []
        for motions in ((None, None), (motion, motion)):
            model, data = _scene(name, support, motions)
            data.qpos[1] += 1.5e-3
            install_native()
            for _ in range(150):
                mujoco.mj_step(model, data)
            runs.append((np.array(data.qpos), np.array(data.qvel), np.array(cp.pair_records(data))))
        for a, b in zip(*runs, strict=True):
            assert np.array_equal(a, b), name


def test_bad_tables_are_one_line_errors():
    with pytest.raises(cp.ContactInputError, match="step du > 0"):
        pack_motion(0.0, 0.0, np.zeros(4))
    with pytest.raises(cp.ContactInputError, match="same length >= 2"):
        pack_motion(0.0, 1.0, np.zeros(4), np.zeros(3))
    with pytest.raises(cp.ContactInputError, match="finite"):
        pack_motion(0.0, 1.0, np.array([0.0, np.nan, 0.0]))
    table = pack_motion(0.0, 1.0, np.zeros(4))
    with pytest.raises(cp.ContactInputError, match="rate must be finite"):
        _scene("reference", "track", (cp.SupportMotion(table, rate=np.inf), None))
    with pytest.raises(cp.ContactInputError, match="does not hold"):
        _scene("reference", "track", (cp.SupportMotion(table[:-1]), None))


def test_the_block_check_refuses_a_forged_motion_table():
    table = pack_motion(0.0, 1.0, np.zeros(4))
    model, _ = _scene("reference", "track", (cp.SupportMotion(table), None))
    cp.check_block(model)
    block = cp.pair_block(model)
    start = int(block[HEADER_SIZE + PairSlot.MOTION])
    assert block[start + MotionHeader.N_SAMPLES] == 4 and block.size >= start + MOTION_HEADER
    block[start + MotionHeader.DU] = -1.0
    with pytest.raises(cp.ContactInputError, match="support-motion table"):
        cp.check_block(model)
    block[start + MotionHeader.DU] = 1.0
    block[HEADER_SIZE + PairSlot.MOTION_RATE] = np.nan
    with pytest.raises(cp.ContactInputError, match="rate or phase"):
        cp.check_block(model)
    block[HEADER_SIZE + PairSlot.MOTION_RATE] = 1.0
    block[HEADER_SIZE + PAIR_STRIDE + PairSlot.MOTION_SIZE] = 3.0  # pair 1 has no table
    with pytest.raises(cp.ContactInputError, match="support-motion table"):
        cp.check_block(model)
