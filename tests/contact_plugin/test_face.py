"""contact_plugin's face: what a user imports, the block beside a model's own numerics and
userdata, and ``install()`` chaining to a user's own passive callback."""

from __future__ import annotations

import ast
import ctypes
import dataclasses
import importlib.util
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

import contact_plugin as cp

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def _no_passive_callback():
    """Each test starts with no process-global passive callback (a test before it on this
    xdist worker may have left the kernel installed: a Simulation installs it for good) and
    gets the previous one back after."""
    previous = mujoco.get_mjcb_passive()
    mujoco.set_mjcb_passive(None)
    yield
    mujoco.set_mjcb_passive(previous)


def _example():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(
        "wheel_on_roller", ROOT / "examples" / "wheel_on_roller.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_face_table_equals_its_type_checking_imports_and_all():
    tree = ast.parse((ROOT / "contact_plugin" / "__init__.py").read_text())
    checked = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING":
            for imp in node.body:
                for alias in imp.names:
                    checked[alias.asname] = (imp.module, alias.name)
    assert checked == cp._FACE
    assert sorted(cp.__all__) == sorted(cp._FACE)
    for name in cp.__all__:
        module, attribute = cp._FACE[name]
        assert getattr(cp, name) is getattr(importlib.import_module(module), attribute)
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        cp.nothing  # noqa: B018


def test_the_wheel_on_a_roller_rolls_and_its_own_callback_acts():
    """The example model (own numeric, own userdata, own passive callback): the contact spins
    the wheel up until it rolls (omega r0 = V within the steady creepage) and the creep force's
    moment balances the callback's drag, -r0 F_x = c omega (moments about the axle)."""
    ex = _example()
    out = ex.run(duration=1.5)
    assert 0.995 < out["rolling_ratio"] < 1.0, out
    assert out["contact_moment"] == pytest.approx(out["drag_moment"], rel=1e-3)
    assert out["normal_force"] == pytest.approx(out["weight"], rel=1e-3)
    assert out["dissipated"] > 0.0
    assert out["numeric_kept"] == ex.DRAG and out["block_userdata_start"] == 1.0
    assert mujoco.get_mjcb_passive() is None


def _roller_model(own: bool) -> mujoco.MjModel:
    ex = _example()
    xml = ex.MJCF
    if not own:
        xml = xml.replace('<size nuserdata="1"/>', "")
        xml = xml.replace(f'<numeric name="bearing_drag" data="{ex.DRAG}"/>', "")
    spec = mujoco.MjSpec.from_string(xml)
    if own:
        spec.add_numeric(name="after", data=[7.0, 8.0], size=2)
    setup = cp.build_contact_setup(ex.contact_params(), ex.SPEED, flange=False)
    pair = cp.WheelPair("wheel", 0, setup, support_body="roller", origin=(0.0, 0.0, ex.CENTRE_Z))
    return cp.declare_pairs(spec, [pair])


def test_a_models_own_numerics_and_userdata_change_nothing_of_the_contact():
    """The same pair in a model with numerics before and after the block and userdata of its
    own gives bit-identical states and records; the model's own userdata is left alone."""
    runs = []
    for own in (False, True):
        model = _roller_model(own)
        data = mujoco.MjData(model)
        if own:
            data.userdata[0] = 42.0
        data.qvel[model.joint("roller").dofadr[0]] = -3.0
        with cp.install():
            for _ in range(200):
                mujoco.mj_step(model, data)
        runs.append((data.qpos.copy(), data.qvel.copy(), cp.pair_records(data).copy()))
        if own:
            assert data.userdata[0] == 42.0
            assert int(cp.pair_block(model)[cp.BlockHeader.USERDATA_START]) == 1
            assert model.numeric("after").data.tolist() == [7.0, 8.0]
    for a, b in zip(*runs, strict=True):
        np.testing.assert_array_equal(a, b)
    assert runs[0][2][0, cp.WheelOut.N] > 0.0


def test_install_restores_the_previous_callback_and_installs_the_kernel_once():
    calls = []

    def mine(m, d):  # type: ignore[no-untyped-def]
        calls.append(1)

    assert mujoco.get_mjcb_passive() is None
    with cp.install() as kernel:
        assert mujoco.get_mjcb_passive() is kernel
        with cp.install() as inner:
            assert inner is kernel
    assert mujoco.get_mjcb_passive() is None
    mujoco.set_mjcb_passive(mine)
    try:
        with cp.install() as chained:
            assert isinstance(chained, cp.component.passive.ChainedCallback)
            with cp.install() as again:
                assert again is chained  # the contact is not chained twice
            model = _roller_model(True)
            data = mujoco.MjData(model)
            mujoco.mj_forward(model, data)
        assert mujoco.get_mjcb_passive() is mine
        assert calls
    finally:
        mujoco.set_mjcb_passive(None)


def test_a_ctypes_callback_of_the_users_is_chained_too():
    """A C function pointer (mjfGeneric) set before ``install()`` is called with the struct
    addresses, then the contact: the records are those of the kernel alone."""
    seen = []
    function = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)
    pointer = function(lambda m, d: seen.append((m, d)))
    model = _roller_model(True)
    data, alone = mujoco.MjData(model), mujoco.MjData(model)
    with cp.install():
        mujoco.mj_forward(model, alone)
    mujoco.set_mjcb_passive(pointer)
    try:
        with cp.install():
            mujoco.mj_forward(model, data)
    finally:
        mujoco.set_mjcb_passive(None)
    assert seen and seen[0] == (model._address, data._address)
    np.testing.assert_array_equal(cp.pair_records(data), cp.pair_records(alone))
    np.testing.assert_array_equal(data.qfrc_passive, alone.qfrc_passive)


def test_the_ready_made_record_is_a_contact_params_and_checks_its_fields():
    p = _example().contact_params()
    assert p.support_radius == 0.70 and p.support_curvature == pytest.approx(1 / 0.70)
    track = p.with_support("track")
    assert track.support_radius == math.inf and track.support_curvature == 0.0
    bad = dataclasses.replace(p.wheelset, rolling_radius=-1.0)
    with pytest.raises(cp.ContactInputError, match=r"wheelset\.rolling_radius"):
        dataclasses.replace(p, wheelset=bad)
    with pytest.raises(cp.ContactInputError, match="support.kind"):
        p.with_support("water")


def test_a_model_without_the_block_is_refused_in_one_line():
    model = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")
    with pytest.raises(cp.ContactInputError, match="declares no contact pairs"):
        cp.pair_block(model)
    assert cp.find_block(model) is None
