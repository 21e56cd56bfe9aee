"""The knife-edge kinematics (``GeometryModel.KNIFE_EDGE``): conical wheels on knife-edge rails,
the Cooperrider benchmark's (Kaas-Petersen 1986): creepages -sigma (a0 psi'/V + lambda v / r0)
and v'/V - psi, no spin, the normal vertical (no gravitational stiffness), the gap of the wheel's
point at the fixed arm a0."""

from __future__ import annotations

import math

import numpy as np
import pytest

from contact_plugin.geometry.contact import (
    MODEL_KNIFE_EDGE,
    GeometryModel,
    constrained_pose,
    knife_edge_contact_kernel,
    pack_geometry,
    rotation_from_angles,
    wheel_contact_ref,
)
from contact_plugin.geometry.exact import N_OUT, GeometryOut, GeometryParam
from wheelset_mj.config.params import load_params

V = 60.0


@pytest.fixture(scope="module")
def gp() -> np.ndarray:
    return pack_geometry(load_params("cooperrider_bogie"))


def _state(v: float, psi: float, v_dot: float, psi_dot: float, gp: np.ndarray):
    r0 = gp[GeometryParam.R0]
    centre = np.array([0.0, v, 0.0])
    rot = rotation_from_angles(0.0, psi)
    linvel = np.array([0.0, v_dot, 0.0])
    angvel = psi_dot * np.array([0.0, 0.0, 1.0]) + (V / r0) * rot[:, 1]
    return centre, rot, linvel, angvel


def test_knife_edge_is_a_kinematics_model() -> None:
    assert GeometryModel("knife-edge").code == MODEL_KNIFE_EDGE


@pytest.mark.parametrize("side", [0, 1])
def test_creepages_are_the_benchmarks(gp: np.ndarray, side: int) -> None:
    """Small lateral v, yaw psi and their rates: the benchmark's creepages to first order."""
    sg = -1.0 if side == 0 else 1.0
    v, psi, v_dot, psi_dot = 2e-4, 1e-4, 3e-3, 2e-3
    out = np.zeros(N_OUT)
    knife_edge_contact_kernel(*_state(v, psi, v_dot, psi_dot, gp), side, gp, V, out)
    a0, r0, lam = gp[GeometryParam.A0], gp[GeometryParam.R0], gp[GeometryParam.TAN]
    assert lam == pytest.approx(0.05, rel=1e-9)  # the set's conicity: tan(gamma0) = 0.05
    vx = -sg * (a0 * psi_dot / V + lam * v / r0)
    assert out[GeometryOut.VX] == pytest.approx(vx, rel=1e-6)
    assert out[GeometryOut.VY] == pytest.approx(v_dot / V - psi, rel=1e-6)
    assert out[GeometryOut.SPIN] == 0.0
    assert list(out[GeometryOut.N : GeometryOut.N + 3]) == [0.0, 0.0, 1.0]


def test_no_kinematic_roll_and_no_gravitational_stiffness(gp: np.ndarray) -> None:
    """The constrained pose at a lateral displacement is level (no roll, no rise), and the
    normals are vertical: the normal forces give no lateral force whatever the load."""
    w, phi = constrained_pose(gp, 5e-3, 0.0, 0.0, MODEL_KNIFE_EDGE)
    assert abs(w) < 1e-12 and abs(phi) < 1e-12


@pytest.mark.parametrize("side", [0, 1])
def test_knife_edge_contact_kernel_equals_its_twin(gp: np.ndarray, side: int) -> None:
    rng = np.random.default_rng(7)
    for _ in range(5):
        v, psi, v_dot, psi_dot = rng.normal(scale=[3e-3, 2e-3, 0.05, 0.05])
        centre, rot, linvel, angvel = _state(v, psi, v_dot, psi_dot, gp)
        centre[2] = rng.normal(scale=1e-4)
        rot = rot @ rotation_from_angles(rng.normal(scale=1e-3), 0.0)
        out = np.zeros(N_OUT)
        knife_edge_contact_kernel(centre, rot, linvel, angvel, side, gp, V, out)
        ref = wheel_contact_ref(centre, rot, linvel, angvel, side, gp, V, MODEL_KNIFE_EDGE, None)
        np.testing.assert_allclose(out[: GeometryOut.ITER], ref[: GeometryOut.ITER], atol=1e-12)
    assert math.isfinite(out[GeometryOut.GAP])
