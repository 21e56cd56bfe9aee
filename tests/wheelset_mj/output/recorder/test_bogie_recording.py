"""Vehicle recordings (``wheelset_mj.output.recorder.vehicle``, ``simulate --vehicle bogie|car
--out``): every body and every roller pair is in the file, the series are the run's samples
bit for bit, the rollers turn at -V / r_r, contact points and forces on every wheel."""

import json
import math
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
from rerun.chunk import RrdReader

from wheelset_mj.config.params import load_params
from wheelset_mj.output.recorder.entities import TIMELINE
from wheelset_mj.output.recorder.vehicle import VehicleRecorder
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.vehicles.data import load_vehicle


def _chunks(path):
    out: dict[str, list[pa.RecordBatch]] = {}
    for chunk in RrdReader(str(path)).stream():
        out.setdefault(chunk.entity_path, []).append(chunk.to_record_batch())
    return out


def _column(batches, name):
    times, values = [], []
    for rb in batches:
        if name in rb.schema.names and TIMELINE in rb.schema.names:
            col = rb.column(name)
            while pa.types.is_list(col.type) or pa.types.is_fixed_size_list(col.type):
                col = col.flatten()  # rows of lists of (fixed-size) vectors -> values
            times.append(rb.column(TIMELINE).cast(pa.int64()).to_numpy(zero_copy_only=False))
            values.append(np.asarray(col.to_numpy(zero_copy_only=False), dtype=float))
    if not times:
        raise AssertionError(f"no column {name}")
    return np.concatenate(times) * 1e-9, np.concatenate(values)


@pytest.fixture(scope="module")
def rig_run(tmp_path_factory):
    params = load_params("cooperrider_bogie").with_support("rollers")
    sim = Simulation(params, 30.0, creep_model="vermeulen-johnson", vehicle="bogie")
    path = tmp_path_factory.mktemp("rrd") / "bogie.rrd"
    result = sim.run(0.2, initial_lateral=0.005, sample_rate=200.0,
                     observers=(VehicleRecorder(path, chunk=16),))  # fmt: skip
    return sim, result, _chunks(path)


def test_recording_holds_the_whole_bogie_and_four_rollers(rig_run):
    sim, result, chunks = rig_run
    for body in ("frame", "axle1", "axle2"):
        assert f"/scene/vehicle/{body}" in chunks
        assert f"/scene/vehicle/{body}/body" in chunks
    assert {e for e in chunks if e.startswith("/scene/rollers/") and e.count("/") == 3} == {
        "/scene/rollers/axle1",
        "/scene/rollers/axle2",
    }  # one pair (two rollers) per wheelset
    for label in result.wheel_labels:
        assert f"/scene/contacts/{label}" in chunks
    meta = json.loads(chunks["/metadata"][0].column("TextDocument:text").flatten().to_pylist()[0])
    assert meta["vehicle"] == "bogie" and meta["support"] == "rollers"
    assert meta["speed"] == result.speed
    status = chunks["/metadata/status"][0].column("TextDocument:text").flatten().to_pylist()[0]
    assert json.loads(status)["status"] == result.status.value


def test_series_and_poses_are_the_runs_samples(rig_run):
    sim, result, chunks = rig_run
    t, v1 = _column(chunks["/series/axle1/lateral"], "Scalars:scalars")
    np.testing.assert_array_equal(v1, result.bodies["axle1"]["lateral"])
    np.testing.assert_allclose(t, result.time, atol=1e-9)  # rerun stores whole nanoseconds
    _, roll = _column(chunks["/series/frame/roll"], "Scalars:scalars")
    np.testing.assert_array_equal(roll, result.bodies["frame"]["roll"])
    _, n = _column(chunks["/series/axle2/left/normal_force"], "Scalars:scalars")
    np.testing.assert_array_equal(n, result.wheels["normal_force"][:, 3])
    _, xyz = _column(chunks["/scene/vehicle/axle1"], "Transform3D:translation")
    ws = sim.fleet.built.wheelsets[0]
    nominal = np.asarray(ws.origin, dtype=np.float32)
    last = xyz.reshape(-1, 3)[-1]
    assert last[1] - nominal[1] == pytest.approx(result.bodies["axle1"]["lateral"][-1], abs=1e-6)


def test_contact_points_and_forces_are_the_wheel_records(rig_run):
    """The drawn contact point is the record's (contact_y), the arrow the force on the wheel
    scaled by FORCE_SCALE, its vertical part about the static normal force ~ 66.7 kN."""
    from wheelset_mj.output.recorder.entities import FORCE_SCALE

    _, result, chunks = rig_run
    _, points = _column(chunks["/scene/contacts/axle1/right"], "Points3D:positions")
    y = points.reshape(-1, 3)[:, 1]
    np.testing.assert_allclose(y, result.wheels["contact_y"][:, 0], atol=1e-6)  # float32
    _, arrows = _column(chunks["/scene/contacts/axle1/right"], "Arrows3D:vectors")
    fz = arrows.reshape(-1, 3)[-1, 2] / FORCE_SCALE
    assert fz == pytest.approx(66737.7, rel=0.05)


def test_rollers_turn_backwards_at_v_over_r(rig_run):
    """The roller pair's quaternion about y at the last sample is that of theta = -V t / r_r."""
    sim, result, chunks = rig_run
    _, quat = _column(chunks["/scene/rollers/axle1"], "Transform3D:quaternion")
    q = quat.reshape(-1, 4)[-1]
    theta = -result.speed * result.time[-1] / sim.params.support.roller_radius
    assert theta < 0.0
    assert q == pytest.approx([0.0, math.sin(0.5 * theta), 0.0, math.cos(0.5 * theta)], abs=1e-6)


@pytest.mark.parametrize("vehicle", ["bogie", "car"])
def test_simulate_vehicle_writes_the_recording(tmp_path, capsys, vehicle):
    from wheelset_mj.cli import main

    out = tmp_path / "run.rrd"
    argv = ["simulate", "--vehicle", vehicle, "--speed", "40", "--duration", "0.1"]
    assert main([*argv, "--out", str(out), "--json", "--support", "rollers"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["paths"]["rrd"] == str(out) and out.stat().st_size > 0
    chunks = _chunks(out)
    for name in payload["wheelsets"]:
        assert f"/scene/vehicle/{name}" in chunks and f"/scene/rollers/{name}" in chunks


def test_a_vehicle_recording_can_be_served_on_loopback(tmp_path: Path) -> None:
    """``VehicleRecorder(serve=True)`` (``simulate --vehicle ... --out --serve``): the web
    viewer listens on 127.0.0.1, the file is complete when the run ends while the servers
    stay up, and ``close()`` stops the viewer process."""
    from wheelset_mj.output.recorder.viewer import rerun_binary

    if not rerun_binary().is_file():
        pytest.skip("the rerun viewer binary (rerun_cli) is absent")
    params, bogie = load_params("cooperrider_bogie"), load_vehicle("bogie")
    path = tmp_path / "served.rrd"
    recorder = VehicleRecorder(path, chunk=16, serve=True)
    sim = Simulation(params, 40.0, vehicle=bogie)
    result = sim.run(0.05, initial_lateral=1e-3, observers=(recorder,))
    try:
        assert result.status.value == "completed"
        assert recorder.viewer_url is not None
        assert recorder.viewer_url.startswith("http://127.0.0.1:")
        process = recorder._viewer
        assert process is not None and process.poll() is None  # serving after the run
        chunks = _chunks(path)
        assert "/scene/vehicle/axle1" in chunks and "/metadata/status" in chunks
    finally:
        recorder.close()
    assert process.poll() is not None, "the web viewer process is still running after close()"
