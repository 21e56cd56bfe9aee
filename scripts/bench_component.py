"""Benchmark of the native contact component (not a test): step rates on one core as ratios to
MuJoCo's bare step of the same model, and a mujoco.batch.Batch on 1 vs 2 threads.

    .venv/bin/python scripts/bench_component.py [--steps 40000] [--batch-steps 4000] [--repeat 3]

"bare" is the same compiled model with no passive callback installed (no contact forces; the
wheelset falls freely, which costs MuJoCo the same). Each rate is the best of three runs; the
whole table is measured ``--repeat`` times, interleaved (the machine is shared: the best of
each case over all repetitions is the one least disturbed by other load), and each ratio is a
case's best rate over the bare step's best rate, both measured in this run. The Batch speed-up
is likewise the best 1-thread time over the best 2-thread time, beside the bare model's Batch
speed-up in the same run (what MuJoCo itself gets from the free cores); on a loaded machine
neither can show, so the process CPU times of both are printed too (equal CPU time: the
threads do not serialize or contend, the speed-up is then the free cores') with the 1-minute
load average.
The laws: Kalker's linear, FASTSIM 20 x 20, Polach (dry set) and the table law (the shipped
exact-solver table).
"""

from __future__ import annotations

import argparse
import os
import time

import mujoco
import numpy as np
from mujoco.batch import Batch

from contact_plugin.component.native import install_native
from wheelset_mj.analysis.hunting.batch import run_batch
from wheelset_mj.analysis.hunting.runs import Branch, RunSpec, sweep_run
from wheelset_mj.config.params import Params, load_params
from wheelset_mj.sim.simulation import Simulation


def step_rate(sim: Simulation, steps: int, contact: bool) -> float:
    """Best of three: steps/s of ``sim``'s model with the native contact (or none)."""
    best = 0.0
    for _ in range(3):
        sim.reset(initial_lateral=1e-3)
        if contact:
            install_native()
        else:
            mujoco.set_mjcb_passive(None)
        start = time.perf_counter()
        mujoco.mj_step(sim.model, sim.data, steps)
        best = max(best, steps / (time.perf_counter() - start))
    install_native()
    return best


def _batch_time(sim: Simulation, nsim: int, steps: int, threads: int) -> float:
    return _batch_times(sim, nsim, steps, threads)[0]


def _batch_times(
    sim: Simulation, nsim: int, steps: int, threads: int, contact: bool = True
) -> tuple[float, float]:
    """Best of three (wall [s], process CPU [s]) of ``steps`` Batch steps of ``nsim`` copies,
    with the native contact or (``contact=False``) the bare model."""
    best = float("inf")
    best_cpu = float("inf")
    for _ in range(3):
        sim.reset(initial_lateral=1e-3)
        if contact:
            install_native()
        else:
            mujoco.set_mjcb_passive(None)
        batch = Batch(sim.model, nsim, nthread=threads)
        batch.bind("qpos")[:] = sim.data.qpos
        batch.bind("qvel")[:] = sim.data.qvel
        batch.bind("xfrc_applied")[:] = sim.data.xfrc_applied
        start, cpu = time.perf_counter(), time.process_time()
        batch.step(nstep=steps)
        best = min(best, time.perf_counter() - start)
        best_cpu = min(best_cpu, time.process_time() - cpu)
    install_native()
    return best, best_cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=40000)
    parser.add_argument("--batch-steps", type=int, default=4000)
    parser.add_argument("--repeat", type=int, default=3, help="repetitions of the whole table")
    args = parser.parse_args()
    params = load_params()
    sims = {
        name: Simulation(params, speed=30.0, creep_model=law, dt=5e-4)
        for name, law in (("linear", "linear"), ("fastsim 20x20", "fastsim"),
                          ("polach (dry)", "polach"), ("table", "table"))
    }  # fmt: skip
    for sim in sims.values():
        sim.step(1)
    best: dict[str, float] = {}  # case -> best steps/s
    one = two = float("inf")  # best Batch times [s], 1 and 2 threads
    cpu_one = cpu_two = float("inf")  # their best process CPU times [s]
    bare_one = bare_two = float("inf")  # the bare model's Batch times [s], the same way
    for _ in range(max(1, args.repeat)):
        best["bare step"] = max(
            best.get("bare step", 0.0), step_rate(sims["linear"], args.steps, contact=False)
        )
        for name, sim in sims.items():
            best[name] = max(best.get(name, 0.0), step_rate(sim, args.steps, contact=True))
        wall, cpu = _batch_times(sims["fastsim 20x20"], 8, args.batch_steps, 1)
        one, cpu_one = min(one, wall), min(cpu_one, cpu)
        wall, cpu = _batch_times(sims["fastsim 20x20"], 8, args.batch_steps, 2)
        two, cpu_two = min(two, wall), min(cpu_two, cpu)
        bare_one = min(bare_one, _batch_times(sims["linear"], 8, args.batch_steps, 1, False)[0])
        bare_two = min(bare_two, _batch_times(sims["linear"], 8, args.batch_steps, 2, False)[0])
    print(f"{'case':<16}{'steps/s':>12}{'ratio to bare':>16}   (best of {args.repeat})")
    for name, rate in best.items():
        print(f"{name:<16}{rate:>12.0f}{rate / best['bare step']:>16.2f}")
    speedup = one / two
    print(
        f"Batch of 8 (FASTSIM), {args.batch_steps} steps: 1 thread {one:.3f} s, "
        f"2 threads {two:.3f} s, speed-up {speedup:.2f}x; CPU time 1 thread {cpu_one:.3f} s, "
        f"2 threads {cpu_two:.3f} s (ratio {cpu_two / cpu_one:.2f}: 1.00 is no overhead from "
        f"threading, whatever the other load), load {os.getloadavg()[0]:.1f}"
    )
    print(
        f"Batch of 8, bare model (no contact), the same steps: 1 thread {bare_one:.3f} s, "
        f"2 threads {bare_two:.3f} s, speed-up {bare_one / bare_two:.2f}x (what the free cores "
        "allow MuJoCo itself in this run)"
    )
    sweep_one, sweep_two = _sweep_time(params, 1), _sweep_time(params, 2)
    print(
        f"bifurcation runs (8 x 2 s, FASTSIM, sampled at 200 Hz) by run_batch: 1 thread "
        f"{sweep_one:.2f} s, 2 threads {sweep_two:.2f} s, speed-up {sweep_one / sweep_two:.2f}x"
    )


def _sweep_time(params: Params, threads: int) -> float:
    specs = [
        RunSpec(params, sweep_run(speed, 5e-4, duration=2.0), Branch.SMALL, max_duration=2.0)
        for speed in np.linspace(55.0, 90.0, 8)
    ]
    best = float("inf")
    for _ in range(2):
        start = time.perf_counter()
        run_batch(specs, threads)
        best = min(best, time.perf_counter() - start)
    return best


if __name__ == "__main__":
    main()
