"""Hunting runs as one ``mujoco.batch.Batch`` per group of like runs: several simulations
stepped together on a thread pool in one process (``bifurcation --threads N``).

The contact is a native, stateless MuJoCo component (``contact_plugin.component.native``):
each simulation keeps its speed in its own model's contact block and its warm starts and
contact records in its own ``userdata``, so a Batch of models that differ only in speed steps
exactly as the single runs do. Runs that share a parameter set, creep law, kinematics, time
step and sampling form a group; the batch advances every active simulation by one sample's
steps, then one vectorised pass keeps the samples and applies ``wheelset_mj.sim.limits``'
checks (a simulation that stops leaves the batch). The samples and the verdict are those of
``Simulation.run``: the same steps, the same kept samples (the contact records are brought to
the sampled state by stepping with ``mjSTAGE_VEL``), the same limits.

Any vehicle runs so (``RunSpec.vehicle``): its samples are kept from the batch's rows of
``xpos``, ``xmat``, ``qvel`` and the block's userdata region by the vehicle's own
``sim.vehicle_run.VehicleRun.keep`` and checked by its limits (``within_limits``, then
``check`` on the row's ``MjData`` for the message), as ``Simulation.run`` does. A driven rig's
rollers are sampled on the row's ``MjData`` (``DrivenRig.record``: roller speeds and motor
torques), and a run whose torques can make a wheel slide (driven rig, axle motor) gets the
sliding check after the limits, as in ``Simulation.run``.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from typing import Any

import mujoco
import numpy as np
from mujoco.batch import Batch

from contact_plugin import (
    N_WHEEL_OUTPUTS,
    RECORD_START,
    USERDATA_PER_PAIR,
    install_native,
    pair_records,
)
from wheelset_mj.analysis.hunting.runs import (
    UNSETTLED,
    RunOutcome,
    RunSpec,
    classify_result,
    simulation_of,
)
from wheelset_mj.dofs import Dof
from wheelset_mj.errors import ScenarioError
from wheelset_mj.sim.limits import RUNAWAY_ROLL, RUNAWAY_VELOCITY, RUNAWAY_VERTICAL, check_state
from wheelset_mj.sim.result import Result, RunStatus
from wheelset_mj.sim.samples import SampleBuffers
from wheelset_mj.sim.simulation import Simulation
from wheelset_mj.sim.sliding import check_sliding
from wheelset_mj.sim.vehicle_series import VehicleSamples

__all__ = ["batch_map", "run_batch"]


def run_batch(specs: Sequence[RunSpec], threads: int) -> list[RunOutcome]:
    """Every spec's outcome (in the order given), simulated in Batches on ``threads`` threads.

    Unsettled verdicts are repeated twice as long, as ``runs.run_one`` does, in a new batch of
    the runs concerned."""
    if threads < 1:
        raise ScenarioError(f"threads must be >= 1, got {threads}")
    outcomes: list[RunOutcome | None] = [None] * len(specs)
    pending = list(range(len(specs)))
    durations = [s.duration for s in specs]
    walls = [0.0] * len(specs)
    while pending:
        results = _simulate([specs[i] for i in pending], [durations[i] for i in pending], threads)
        again = []
        for i, result in zip(pending, results, strict=True):
            outcome = classify_result(specs[i], result, durations[i])
            walls[i] += outcome.wall_time
            outcomes[i] = dataclasses.replace(outcome, wall_time=walls[i])
            longest = specs[i].max_duration or 4.0 * specs[i].duration
            if outcome.kind in UNSETTLED and 2.0 * durations[i] <= longest * (1.0 + 1e-12):
                durations[i] *= 2.0
                again.append(i)
        pending = again
    return [o for o in outcomes if o is not None]


def batch_map(
    specs: Sequence[RunSpec], threads: int, done: Callable[[int, RunOutcome], None]
) -> None:
    """``run_batch``, reporting each outcome through ``done(index, outcome)``."""
    for index, outcome in enumerate(run_batch(specs, threads)):
        done(index, outcome)


def _group_key(spec: RunSpec, sim: Simulation, duration: float) -> tuple[Any, ...]:
    model = sim.model
    return (
        sim.dt,
        spec.run.sample_rate,
        duration,
        model.nq,
        model.nv,
        model.nbody,
        model.nmocap,
        model.nu,
        model.nuserdata,
        model.nnumericdata,
    )


def _simulate(specs: Sequence[RunSpec], durations: Sequence[float], threads: int) -> list[Result]:
    sims = [simulation_of(spec) for spec in specs]
    groups: dict[tuple[Any, ...], list[int]] = {}
    for k, (spec, sim) in enumerate(zip(specs, sims, strict=True)):
        groups.setdefault(_group_key(spec, sim, durations[k]), []).append(k)
    results: list[Result | None] = [None] * len(specs)
    for members in groups.values():
        group = _run_group(
            [specs[k] for k in members], [sims[k] for k in members], durations[members[0]],
            threads,
        )  # fmt: skip
        for k, result in zip(members, group, strict=True):
            results[k] = result
    return [r for r in results if r is not None]


def _run_group(
    specs: Sequence[RunSpec], sims: Sequence[Simulation], duration: float, threads: int
) -> list[Result]:
    """One Batch for simulations of equal layout, time step and sampling."""
    n = len(sims)
    first = sims[0]
    dt = first.dt
    n_steps = max(1, round(duration / dt))
    stride = max(1, round(1.0 / (specs[0].run.sample_rate * dt)))
    n_samples = n_steps // stride + 1
    install_native()
    for spec, sim in zip(specs, sims, strict=True):
        sim.reset(spec.initial_lateral)
        sim.samples = (
            SampleBuffers(n_samples)
            if sim.fleet is None
            else VehicleSamples(sim.fleet.layout, n_samples)
        )
    batch = Batch(first.model, n, nthread=threads, persistent=True)
    batch.set_models([sim.model for sim in sims])
    state = ("qpos", "qvel", "userdata", "xfrc_applied", "ctrl")
    fields = {name: batch.bind(name) for name in state}
    for k, sim in enumerate(sims):
        for name, view in fields.items():
            view[k] = getattr(sim.data, name)
    poses = (batch.bind("xpos"), batch.bind("xmat")) if first.fleet is not None else None
    clock = batch.bind("time")
    clock[:] = 0.0
    record_cols = slice(RECORD_START, RECORD_START + N_WHEEL_OUTPUTS)
    derail = np.array([sim.params.flange.derailment_displacement for sim in sims])
    active = np.ones(n, dtype=bool)
    kept = np.ones(n, dtype=int)
    steps = np.zeros(n, dtype=int)
    verdicts: list[tuple[RunStatus, str]] = [(RunStatus.COMPLETED, "completed")] * n
    for sim in sims:
        if sim.fleet is None:
            d = sim.data
            _keep(sim, 0, d.time, d.qpos, d.qvel, d.userdata, record_cols)
            if sim.rig is not None:
                sim.rig.record(0, d)
        else:
            sim._record(0)
    start = time.perf_counter()
    for index in range(1, n_samples):
        ids = np.nonzero(active)[0]
        if ids.size == 0:
            break
        batch.step(ids=ids, nstep=stride, stage=mujoco.mjtStage.mjSTAGE_VEL)
        qpos, qvel = fields["qpos"][ids], fields["qvel"][ids]
        ud = fields["userdata"][ids]
        now = clock[ids]
        steps[ids] += stride
        kept[ids] = index + 1
        if poses is None:
            for j, sim_id in enumerate(ids.tolist()):
                _keep(sims[sim_id], index, now[j], qpos[j], qvel[j], ud[j], record_cols)
            bad = ids[~_within_limits(qpos, qvel, derail[ids])]
        else:
            bad = _keep_vehicles(sims, ids, index, now, poses, qpos, qvel, ud, derail)
        bad = list(bad) + _driven(sims, ids, index, batch, set(int(k) for k in bad), verdicts)
        for k in bad:
            if verdicts[k][0] is RunStatus.SLIDING:
                active[k] = False
                continue
            data = batch.get_data(int(k))
            fleet = sims[k].fleet
            verdict = (
                check_state(data, sims[k].frame_speed, float(derail[k]))
                if fleet is None
                else fleet.check(data, float(derail[k]))
            )
            verdicts[k] = verdict or (RunStatus.DIVERGED, "left the limits")
            active[k] = False
        warnings = _warnings(batch, ids)
        for k in ids[warnings & active[ids]]:
            verdicts[k] = (
                RunStatus.DIVERGED,
                f"MuJoCo reported an unstable step by t = {float(clock[k]):.6g} s",
            )
            active[k] = False
    wall = (time.perf_counter() - start) / n
    results = []
    for k, sim in enumerate(sims):
        result = sim._result(0, int(kept[k]), verdicts[k][0], verdicts[k][1], int(steps[k]), wall)
        if sim.rig is not None:  # roller_speed, roller_torque, as Simulation.run gives them
            result.metadata.update(sim.rig.series(0, int(kept[k])))
        results.append(result)
    return results


def _driven(
    sims: Sequence[Simulation],
    ids: np.ndarray,
    index: int,
    batch: Batch,
    beyond: set[int],
    verdicts: list[tuple[RunStatus, str]],
) -> list[int]:
    """The rollers' samples of every driven rig of ``ids`` (``DrivenRig.record`` on the row's
    ``MjData``) and the sliding check of runs whose torques can make a wheel slide (a driven
    rig, an axle motor; ``sim.sliding``), after the limits as in ``Simulation.run``: the ids
    that slide, their verdict set."""
    sliding = []
    for k in ids.tolist():
        sim = sims[k]
        if sim.rig is None and not sim._check_sliding:
            continue
        data = batch.get_data(int(k))
        if sim.rig is not None:
            sim.rig.record(index, data)
        if k in beyond or not sim._check_sliding:
            continue
        labels = ("right", "left") if sim.fleet is None else sim.fleet.labels
        records = pair_records(data, sim.n_pairs)
        verdict = check_sliding(records, float(data.time), labels)
        if verdict is not None:
            verdicts[k] = verdict
            sliding.append(k)
    return sliding


def _keep(
    sim: Simulation,
    index: int,
    now: float,
    qpos: np.ndarray,
    qvel: np.ndarray,
    userdata: np.ndarray,
    record_cols: slice,
) -> None:
    b = sim.samples
    assert not isinstance(b, VehicleSamples)  # the Batch path runs the single wheelset
    b.time[index] = now
    b.qpos[index] = qpos[:6]
    b.spin_rate[index] = qvel[Dof.SPIN]
    records = userdata[: 2 * USERDATA_PER_PAIR].reshape(2, USERDATA_PER_PAIR)
    b.wheels[index] = records[:, record_cols]


def _keep_vehicles(
    sims: Sequence[Simulation],
    ids: np.ndarray,
    index: int,
    now: np.ndarray,
    poses: tuple[np.ndarray, np.ndarray],
    qpos: np.ndarray,
    qvel: np.ndarray,
    userdata: np.ndarray,
    derail: np.ndarray,
) -> list[int]:
    """Keep sample ``index`` of every vehicle ``ids`` from the batch's rows (``VehicleRun.keep``);
    the ids of those beyond their limits (``VehicleRun.within_limits``)."""
    xpos, xmat = poses[0][ids], poses[1][ids]
    bad = []
    for j, k in enumerate(ids.tolist()):
        fleet = sims[k].fleet
        samples = sims[k].samples
        assert fleet is not None and isinstance(samples, VehicleSamples)
        records = fleet.records_of(userdata[j])
        fleet.keep(samples, index, float(now[j]), xpos[j], xmat[j], qvel[j], records)
        if not fleet.within_limits(qpos[j], qvel[j], float(derail[k])):
            bad.append(k)
    return bad


def _within_limits(qpos: np.ndarray, qvel: np.ndarray, derail: np.ndarray) -> np.ndarray:
    """Vectorised fast path of ``wheelset_mj.sim.limits.check_state`` (frame speed 0)."""
    finite = np.isfinite(qpos[:, :6]).all(axis=1) & np.isfinite(qvel[:, :6]).all(axis=1)
    with np.errstate(invalid="ignore"):
        return (
            finite
            & (np.abs(qvel[:, : Dof.SPIN]).max(axis=1) <= RUNAWAY_VELOCITY)
            & (np.abs(qpos[:, Dof.LONGITUDINAL]) <= derail)
            & (np.abs(qpos[:, Dof.LATERAL]) <= derail)
            & (np.abs(qpos[:, Dof.VERTICAL]) <= RUNAWAY_VERTICAL)
            & (np.abs(qpos[:, Dof.ROLL]) <= RUNAWAY_ROLL)
        )


def _warnings(batch: Batch, ids: np.ndarray) -> np.ndarray:
    """Per simulation of ``ids``: did MuJoCo count a bad-acceleration or instability warning?"""
    status = getattr(batch, "status", None)
    if status is None:
        return np.zeros(ids.size, dtype=bool)
    flags = np.asarray(status)[ids]
    return flags != 0
