"""The Batch stepper (``bifurcation --threads``) for vehicles of several bodies: every sample
and every verdict equal to the serial ``Simulation.run``, bit for bit."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pytest

from wheelset_mj.analysis.hunting import batch
from wheelset_mj.analysis.hunting.runs import (
    Branch,
    RunSpec,
    run_one,
    simulation_of,
    sweep_run,
)
from wheelset_mj.config.params import load_params
from wheelset_mj.vehicles.data import load_vehicle

LAW = "vermeulen-johnson"
UNSTABLE = {"bogie": 90.0, "car": 230.0}  # [m/s] well above each one's V_c (54.6, 170.6)


DRIVEN = [
    "rig.drive=independent", "rig.roller_inertia=500", "rig.motor_inertia=50",
    "rig.speed_kp=5e3", "rig.speed_ki=1e5", "rig.torque_limit=2e4",
]  # fmt: skip


def _specs(vehicle: str, support: str) -> list[RunSpec]:
    params = load_params("cooperrider_bogie")
    if support == "driven":  # one driven roller pair per wheelset, a PI loop per roller
        params = params.with_support("rollers").with_overrides(DRIVEN)
    else:
        params = params.with_support(support)
    v = load_vehicle(vehicle)
    base = RunSpec(
        params, sweep_run(50.0, 5e-4, duration=1.0, creep_model=LAW), Branch.SMALL,
        max_duration=1.0, vehicle=v,
    )  # fmt: skip

    def at(speed: float, v0: float = 5e-4, **run: Any) -> RunSpec:
        branch = Branch.SMALL if v0 == 5e-4 else Branch.LARGE
        settings = dataclasses.replace(base.run, speed=speed, initial_lateral=v0, **run)
        return dataclasses.replace(base, run=settings, branch=branch)

    return [
        base,
        at(60.0),
        at(60.0, 9e-3),
        # no flange far above V_c from 9 mm: the run stops within the second (a verdict)
        at(UNSTABLE[vehicle], 9e-3, flange=False),
    ]


@pytest.mark.parametrize("vehicle", ["bogie", pytest.param("car", marks=pytest.mark.slow)])
@pytest.mark.parametrize(
    "support", ["track", "rollers", pytest.param("driven", marks=pytest.mark.slow)]
)
def test_batch_samples_equal_the_serial_runs_bit_for_bit(vehicle: str, support: str) -> None:
    """Track, ideal and driven rollers: four runs of one vehicle (50, 60, 60 m/s and one far
    above V_c without flange, which stops early: derailed, or diverged on the driven rig)
    stepped as one Batch on 2 threads: every body series, every contact record and (driven)
    every roller's speed and torque of every sample is the serial run's, bit for bit, with
    the same status, message and steps; the outcomes classify the same."""
    specs = _specs(vehicle, support)
    batched = batch._simulate(specs, [s.duration for s in specs], threads=2)
    statuses = set()
    for spec, result in zip(specs, batched, strict=True):
        serial = simulation_of(spec).run_config(spec.run)
        assert (result.status, result.message, result.steps) == (
            serial.status, serial.message, serial.steps,
        )  # fmt: skip
        assert np.array_equal(result.time, serial.time)
        for body, channels in serial.bodies.items():
            for channel, values in channels.items():
                assert np.array_equal(result.bodies[body][channel], values), (body, channel)
        for name, values in serial.wheels.items():
            assert np.array_equal(result.wheels[name], values), name
        assert result.wheel_labels == serial.wheel_labels
        for name in ("roller_speed", "roller_torque"):  # a driven rig's series
            assert (name in result.metadata) == (support == "driven")
            if name in serial.metadata:
                assert np.array_equal(result.metadata[name], serial.metadata[name]), name
        statuses.add(result.status.value)
    assert "completed" in statuses and statuses & {"derailed", "diverged"}
    assert batch.run_batch(specs, threads=2) == [run_one(s) for s in specs]


def test_the_single_wheelset_on_a_driven_rig_batches_bit_for_bit() -> None:
    """The shipped driven rig (``paper_dicone_driven``): two speeds in one Batch equal their
    serial runs, the rollers' speed and torque series included."""
    params = load_params("paper_dicone_driven")
    specs = [
        RunSpec(params, sweep_run(v, 1e-3, duration=0.5), Branch.SMALL, max_duration=0.5)
        for v in (40.0, 60.0)
    ]
    batched = batch._simulate(specs, [s.duration for s in specs], threads=2)
    for spec, result in zip(specs, batched, strict=True):
        serial = simulation_of(spec).run_config(spec.run)
        assert result.status is serial.status
        for name, values in serial.pose.items():
            assert np.array_equal(result.pose[name], values), name
        for name in ("roller_speed", "roller_torque"):
            assert np.array_equal(result.metadata[name], serial.metadata[name]), name
