"""The Python face: ``from wheelset_mj import ...`` for every public name, loaded lazily; a
state read and written back replays bit for bit; ``pair_records(model, data)``; one creep law
per run; a user law's non-finite force named; the kept vertical joint under a sprung body."""

from __future__ import annotations

import math
import re
import subprocess
import sys

import mujoco
import numpy as np
import pytest

import wheelset_mj
from contact_plugin import USER_LAW_SIGNATURE, WheelOut, declare_pairs, install_native
from contact_plugin import pair_records as pair_records_cp
from wheelset_mj import ParameterError, ScenarioError, Simulation, add_wheelset, load_params
from wheelset_mj.sim.result import SERIES_UNITS, column_unit


def test_every_face_name_resolves_to_its_module_object():
    from wheelset_mj.models.embed import add_wheelset as embed_add
    from wheelset_mj.sim.simulation import Simulation as SimClass
    from wheelset_mj.vehicles.data import load_vehicle

    for name in wheelset_mj.__all__:
        assert getattr(wheelset_mj, name) is not None, name
    assert wheelset_mj.Simulation is SimClass
    assert wheelset_mj.add_wheelset is embed_add
    assert wheelset_mj.load_vehicle is load_vehicle
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        getattr(wheelset_mj, "nothing")  # noqa: B009 (a name the face does not have)


def test_import_wheelset_mj_loads_neither_mujoco_nor_numba():
    code = (
        "import sys, wheelset_mj; "
        "print(sorted(m for m in ('mujoco', 'numba', 'scipy', 'matplotlib') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize("support", ["track", "rollers"])
def test_state_written_back_replays_100_steps_bit_for_bit(support):
    """``sim.state`` holds the contact's warm starts (userdata): a replay of 100 steps from it
    gives the same state, every bit (MuJoCo's physics state alone differs by ~1e-15 here)."""
    sim = Simulation(load_params().with_support(support), speed=30.0)
    sim.reset(initial_lateral=2e-3, initial_yaw=1e-3)
    sim.step(37)
    start = sim.state
    sim.step(100)
    first, records = sim.state, np.array(sim.wheel_records)
    sim.state = start
    sim.step(100)
    np.testing.assert_array_equal(sim.state, first)
    np.testing.assert_array_equal(sim.wheel_records, records)


def test_a_state_of_the_wrong_size_is_refused_in_one_line():
    sim = Simulation(load_params(), speed=30.0)
    with pytest.raises(ScenarioError, match=r"state must have shape \(\d+,\)"):
        sim.state = np.zeros(3)


def test_pair_records_of_model_and_data_needs_no_pair_count():
    sim = Simulation(load_params(), speed=30.0)
    both = pair_records_cp(sim.model, sim.data)
    assert both.shape[0] == 2
    np.testing.assert_array_equal(both, pair_records_cp(sim.data, 2))
    assert both[0, WheelOut.N] > 0.0
    with pytest.raises(ScenarioError.__mro__[1], match="second argument must be the model's"):
        pair_records_cp(sim.model, 2)  # type: ignore[arg-type]


def _nan_beyond_law():  # type: ignore[no-untyped-def]
    from numba import cfunc

    @cfunc(USER_LAW_SIGNATURE)
    def nan_beyond(vx, vy, spin, a, b, normal_load, mu, g, nu, speed, out):  # type: ignore[no-untyped-def]
        """A linear law (1e7 N per unit creepage) that returns NaN for |vy| >= 1e-4."""
        out[0] = -1.0e7 * vx
        out[1] = -1.0e7 * vy if abs(vy) < 1.0e-4 else math.nan
        out[3] = 1.0

    return nan_beyond


def test_creep_model_and_creep_law_together_are_refused():
    with pytest.raises(ScenarioError, match="creep_model and creep_law were both given"):
        Simulation(load_params(), speed=30.0, creep_model="linear", creep_law=_nan_beyond_law())


@pytest.mark.parametrize("compiled", [True, False], ids=["native", "reference"])
def test_a_user_law_returning_nan_fails_the_run_naming_it(compiled):
    """The law broke, not the dynamics: the run ends "failed" (as a law that raises), naming
    the law, its first NaN output and the inputs it came from, which lie in the law's NaN
    region (|vy| >= 1e-4, where its Ty is NaN)."""
    sim = Simulation(load_params(), speed=30.0, creep_law=_nan_beyond_law(), compiled=compiled)
    result = sim.run(0.2, initial_lateral=3e-3)
    assert result.status.value == "failed"
    assert "user creep law 'nan_beyond' returned a non-finite force (Ty = nan)" in result.message
    found = re.search(r"vx = (\S+), vy = (\S+), spin", result.message)
    assert found is not None, result.message
    assert abs(float(found.group(2).rstrip(","))) >= 1.0e-4
    assert abs(float(found.group(1).rstrip(","))) < 1.0  # a creepage, not a stray number
    vy = float(result.message.split("vy = ")[1].split(",")[0])
    assert abs(vy) >= 1.0e-4  # the input the law refused, as the message reports it
    sim.reset(initial_lateral=3e-3)
    with pytest.raises(wheelset_mj.NumericalError, match="user creep law 'nan_beyond'"):
        sim.step(2000)


def _frame_spec(frame_mass: float) -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.option.timestep = 2.5e-4
    frame = spec.worldbody.add_body(name="frame")
    frame.add_geom(size=[0.1, 0, 0], contype=0, conaffinity=0, mass=frame_mass)
    for axis in ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]):
        frame.add_joint(type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis, damping=2e5 * axis[2])
    return spec


def test_a_kept_vertical_joint_under_a_sprung_body_without_a_spring_is_refused():
    with pytest.raises(ParameterError, match="kept joint 'vertical' carries body 'frame'"):
        add_wheelset(_frame_spec(3000.0), "frame", load_params(), speed=30.0)
    # under the world (no vertical freedom above) the vertical joint needs no spring
    add_wheelset(mujoco.MjSpec(), "world", load_params(), speed=30.0)


def test_the_vertical_spring_carries_the_frame_with_deflection_m_g_over_k():
    """A 3 t frame on the wheelset's primary vertical spring k_z = 2 MN/m: static deflection
    M g / k_z (Hooke) within 1 %, wheel loads (m + M) g / 2 within 0.5 % (after 1 s)."""
    params = load_params()
    frame_mass, k_z = 3000.0, 2.0e6
    spec = _frame_spec(frame_mass)
    pairs = add_wheelset(
        spec, "frame", params, speed=30.0, joints=("vertical", "yaw", "roll", "spin"),
        vertical_suspension=(k_z, 2.0e5),
    )  # fmt: skip
    model = declare_pairs(spec, pairs)
    data = mujoco.MjData(model)
    install_native()
    data.qvel[model.joint("axle1/spin").dofadr[0]] = 30.0 / params.wheelset.rolling_radius
    mujoco.mj_step(model, data, 4000)
    g = params.load.gravity
    deflection = data.qpos[model.joint("axle1/vertical").qposadr[0]]
    np.testing.assert_allclose(deflection, frame_mass * g / k_z, rtol=1e-2)
    loads = pair_records_cp(model, data)[:, WheelOut.N]
    expected = 0.5 * (params.wheelset.mass + frame_mass) * g
    np.testing.assert_allclose(loads, [expected, expected], rtol=5e-3)


def test_result_to_dataframe_has_every_column_with_its_unit():
    pd = pytest.importorskip("pandas")
    result = Simulation(load_params(), speed=30.0).run(0.02, initial_lateral=1e-3)
    df = result.to_dataframe()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(result.columns())
    np.testing.assert_array_equal(df["lateral"].to_numpy(), result.lateral)
    assert df.attrs["units"]["normal_force_right"] == "N"
    assert df.attrs["units"]["spin_creepage_left"] == "1/m"
    assert df.attrs["status"] == "completed"


def test_to_dataframe_without_pandas_says_how_to_get_it(monkeypatch):
    result = Simulation(load_params(), speed=30.0).run(0.01)
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ScenarioError, match=r"needs pandas: pip install"):
        result.to_dataframe()


def test_every_column_of_a_vehicle_has_a_unit():
    names = ["time", "frame/lateral", "axle1/yaw", "axle1/spin_rate", "creepage_x_axle1/left"]
    assert [column_unit(n) for n in names] == ["s", "m", "rad", "rad/s", "-"]
    assert set(SERIES_UNITS) >= {"normal_force", "spin_moment", "adhesion_fraction"}


def test_result_to_parquet_reads_back_every_column_bit_for_bit_with_units(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    result = Simulation(load_params(), speed=30.0).run(0.02, initial_lateral=1e-3)
    table = pq.read_table(result.to_parquet(tmp_path / "run.parquet"))
    cols = result.columns()
    assert table.column_names == list(cols)
    for name, values in cols.items():
        np.testing.assert_array_equal(table.column(name).to_numpy(), values)
        assert table.schema.field(name).metadata[b"unit"].decode() == column_unit(name)
    assert b'"status": "completed"' in table.schema.metadata[b"wheelset_mj"]
