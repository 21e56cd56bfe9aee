"""The native kernel held equal to its independent reference (``component.reference``: MuJoCo's
own kinematics and ``mj_applyFT``, no code of the kernel's body-state and Jacobian path) on the
four model kinds it serves: the single wheelset (track and rollers), the bogie, a driven roller
rig (rollers on hinges, PI drives) and profile pairs (S1002/UIC60), plus a model of a user's
own (a wheel on a roller, ``examples/wheel_on_roller.py``), and each of them on moved supports
(``contact_plugin.geometry.support_motion``: rails, ideal rollers, profile pairs and a roller
body taking the reaction, every channel and a frame yaw moving).

At three states along a kernel-driven run, one ``mj_forward`` with the kernel installed and one
without a callback followed by ``reference_passive`` give the same ``qfrc_passive`` and the same
block userdata (records, warm starts, drive torques, contact regions) within 1e-10 of their
largest magnitude.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np
import pytest

import contact_plugin as cp
from contact_plugin.component.native import install_native

TOL = 1e-10
ROOT = Path(__file__).resolve().parents[2]


def _close(a: np.ndarray, b: np.ndarray, what: str) -> float:
    scale = max(1.0, float(np.max(np.abs(a))))
    err = float(np.max(np.abs(a - b))) / scale
    assert err <= TOL, f"{what}: relative difference {err:.3g} > {TOL:g}"
    return err


def _compare(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    kernel, reference = mujoco.MjData(model), mujoco.MjData(model)
    mujoco.mj_copyData(kernel, model, data)
    mujoco.mj_copyData(reference, model, data)
    with cp.install():
        mujoco.mj_forward(model, kernel)
    previous = mujoco.get_mjcb_passive()
    mujoco.set_mjcb_passive(None)
    try:
        mujoco.mj_forward(model, reference)
    finally:
        mujoco.set_mjcb_passive(previous)
    cp.reference_passive(model, reference)
    records = cp.pair_records(kernel)
    assert np.all(records[:, cp.WheelOut.N] >= 0.0) and np.any(records[:, cp.WheelOut.N] > 0.0)
    err = _close(kernel.qfrc_passive, reference.qfrc_passive, "qfrc_passive")
    ua, ub = cp.block_userdata(model, kernel), cp.block_userdata(model, reference)
    n = cp.pair_block(model)[cp.BlockHeader.N_PAIRS]
    err = max(err, _close(records, cp.pair_records(reference), "records"))
    used = int(n) * cp.USERDATA_PER_PAIR
    return max(err, _close(ua[:used], ub[:used], "userdata"))


def _along_a_run(model: mujoco.MjModel, data: mujoco.MjData, steps: int = 40) -> float:
    install_native()
    worst = 0.0
    for _ in range(3):
        for _ in range(steps):
            mujoco.mj_step(model, data)
        worst = max(worst, _compare(model, data))
    return worst


def _simulation(name: str, support: str | None = None) -> tuple[mujoco.MjModel, mujoco.MjData]:
    from wheelset_mj.config.params import load_params, reference_params
    from wheelset_mj.sim.simulation import Simulation

    params = reference_params() if name == "reference" else load_params(name)
    if support is not None:
        params = params.with_support(support)
    sim = Simulation(params, speed=30.0)
    sim.data.qpos[1] = 1.5e-3
    sim.data.qvel[3] = 0.05
    return sim.model, sim.data


def _vehicle(name: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """A vehicle of several bodies (``wheelset_mj.vehicles``): the leading wheelset 2 mm to
    the left, the next one 1 mm to the right."""
    from wheelset_mj.config.params import load_params
    from wheelset_mj.dofs import Dof
    from wheelset_mj.sim.simulation import Simulation

    sim = Simulation(load_params("cooperrider_bogie"), speed=30.0, vehicle=name)
    sim.reset(2e-3, 0.0)
    assert sim.fleet is not None
    sim.data.qpos[sim.fleet.built.wheelsets[1].qpos[Dof.LATERAL]] = -1e-3
    return sim.model, sim.data


def _wheel_on_roller() -> tuple[mujoco.MjModel, mujoco.MjData]:
    spec = importlib.util.spec_from_file_location("ex", ROOT / "examples" / "wheel_on_roller.py")
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)
    model, setup = ex.build()
    data = mujoco.MjData(model)
    data.qpos[model.joint("lift").qposadr[0]] = setup.static_vertical
    data.qvel[model.joint("roller").dofadr[0]] = -ex.SPEED / ex.R_ROLLER
    return model, data


def _motion(seed: int, scale: float = 1.0) -> cp.SupportMotion:
    """A support wandering by a fraction of a mm and mrad along 20 m (a sample a metre),
    played at 30 m/s, with a frame yaw (a curvature of up to 1e-3 1/m about x = 0.4 m)."""
    rng = np.random.default_rng(seed)
    n = 21
    table = cp.pack_motion(
        -0.5, 1.0, *(scale * rng.normal(0, sd, n) for sd in (3e-4, 3e-5, 1e-4, 3e-4)),
        frame_yaw=scale * rng.normal(0, 1e-3, n), pivot_x=0.4,
    )  # fmt: skip
    return cp.SupportMotion(table, rate=30.0, phase=0.1)


def _moved(name: str, support: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The single wheelset with each wheel's support moving (``geometry.support_motion``)."""
    from tests.contact_plugin.geometry.test_support_motion import _scene

    model, data = _scene(name, support, (_motion(1), _motion(2)))
    data.qpos[1] += 1.5e-3
    data.qvel[3] = 0.05
    return model, data


def _moved_roller() -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The user's wheel on its roller body, the roller moving: the reaction on a moved body."""
    import dataclasses

    spec = importlib.util.spec_from_file_location("ex", ROOT / "examples" / "wheel_on_roller.py")
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)
    setup = cp.build_contact_setup(
        ex.contact_params(), ex.SPEED, cp.CreepModel.SATURATED, flange=False
    )
    pair = cp.WheelPair("wheel", 0, setup, "roller", (0.0, 0.0, ex.CENTRE_Z))
    pair = dataclasses.replace(pair, motion=_motion(3, scale=0.1))  # one wheel: no roll dof
    drive = cp.RollerDrive(
        "roller", kp=2e4, ki=2e5, torque_limit=5e4, speed_ref=-ex.SPEED / ex.R_ROLLER
    )
    model = cp.declare_pairs(mujoco.MjSpec.from_string(ex.MJCF), [pair], [drive])
    data = mujoco.MjData(model)
    data.qpos[model.joint("lift").qposadr[0]] = setup.static_vertical
    data.qvel[model.joint("roller").dofadr[0]] = -ex.SPEED / ex.R_ROLLER
    return model, data


CASES: dict[str, Callable[[], tuple[mujoco.MjModel, mujoco.MjData]]] = {
    "moved-track": lambda: _moved("reference", "track"),
    "moved-rollers": lambda: _moved("reference", "rollers"),
    "moved-profiles": lambda: _moved("s1002_uic60", "track"),
    "moved-roller-body": _moved_roller,
    "wheelset-track": lambda: _simulation("reference", "track"),
    "wheelset-rollers": lambda: _simulation("reference", "rollers"),
    "bogie": lambda: _vehicle("bogie"),
    "car": lambda: _vehicle("car"),
    "driven-rig": lambda: _simulation("paper_dicone_driven"),
    "profile-pairs": lambda: _simulation("s1002_uic60"),
    "wheel-on-roller": _wheel_on_roller,
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_kernel_equals_its_independent_reference(case):
    model, data = CASES[case]()
    if case == "driven-rig":
        assert int(cp.pair_block(model)[cp.BlockHeader.N_DRIVES]) > 0
    if case == "profile-pairs":
        assert int(cp.pair_block(model)[cp.BlockHeader.N_CONTACT_REGIONS]) == 2
    _along_a_run(model, data)


def test_the_reference_sees_a_wrong_kernel():
    """The comparison can fail: a reference whose roller twist is off by a tiny spin differs."""
    model, data = _simulation("paper_dicone_driven")
    install_native()
    for _ in range(40):
        mujoco.mj_step(model, data)
    data.qvel[cp.drive_slots(model, 0)[cp.DriveSlot.DOF].astype(int)] += 1e-6
    shifted = mujoco.MjData(model)
    mujoco.mj_copyData(shifted, model, data)
    with cp.install():
        mujoco.mj_forward(model, shifted)
    data.qvel[cp.drive_slots(model, 0)[cp.DriveSlot.DOF].astype(int)] -= 1e-6
    with cp.install():
        mujoco.mj_forward(model, data)
    with pytest.raises(AssertionError, match="relative difference"):
        _close(data.qfrc_passive, shifted.qfrc_passive, "qfrc_passive")
