"""Benchmark (not a test): the cost per step of moved supports (``SupportMotion``: the rails
displaced by an irregularity table) as a ratio to the perfect track, interleaved in ONE run on
one core so that the machine's load hits both alike.

Both models are the same single-wheelset scene with the native kernel; the irregular one gives
each wheel a support-motion table of 4000 samples (0.25 m apart: 1 km of random lateral and
vertical offsets, roll and yaw) played at the run's speed; a third gives each wheel a table
of zeros (the channel's own cost: the same physics as the perfect track, bit for bit). Each
round times ``--steps`` steps of each; the figures are min(irregular) / min(perfect) and
min(zero table) / min(perfect) over the rounds (the least disturbed run of each): 1 would be a
free channel. The irregular run's ratio also holds what the moving rails cost the contact
search (more Newton iterations on a moving support).

Usage: python scripts/bench_support_motion.py [--rounds R] [--steps K] [--params NAME]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time

import mujoco
import numpy as np

from contact_plugin import SupportMotion, declare_pairs, install_native, pack_motion, wheelset_pairs
from wheelset_mj.config.params import load_params, reference_params
from wheelset_mj.models.builder import WHEELSET_BODY, build_spec
from wheelset_mj.sim.simulation import Simulation


def _model(params, speed: float, motions) -> tuple[mujoco.MjModel, mujoco.MjData]:  # type: ignore[no-untyped-def]
    sim = Simulation(params, speed=speed)
    table = None if sim.profile is None else sim.profile.table
    pairs = [
        dataclasses.replace(p, motion=m)
        for p, m in zip(
            wheelset_pairs(WHEELSET_BODY, sim.setup, profile=table), motions, strict=True
        )
    ]
    model = declare_pairs(build_spec(sim.params, sim.dt), pairs)
    data = mujoco.MjData(model)
    data.qpos[:] = sim.data.qpos
    data.qvel[:] = sim.data.qvel
    data.qpos[1] += 5e-4
    return model, data


def main() -> None:
    """Print one line per parameter set."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=30)
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--speed", type=float, default=30.0)
    ap.add_argument("--params", nargs="*", default=["reference", "s1002_uic60"])
    args = ap.parse_args()
    os.sched_setaffinity(0, {0})
    rng = np.random.default_rng(1)
    n = 4000
    motions = [
        SupportMotion(
            pack_motion(0.0, 0.25, *(rng.normal(0, sd, n) for sd in (3e-4, 3e-5, 1e-4, 3e-4))),
            rate=args.speed,
        )
        for _ in range(2)
    ]
    print(f"{args.speed} m/s, {args.steps} steps x {args.rounds} rounds, one core, track")
    zero = [SupportMotion(pack_motion(0.0, 0.25, np.zeros(n)), rate=args.speed)] * 2
    print(
        "| parameter set | perfect [us/step] | irregular [us/step] | ratio | zero table "
        "[us/step] | ratio | load |"
    )
    print("|---|---|---|---|---|---|---|")
    install_native()
    for name in args.params:
        params = reference_params() if name == "reference" else load_params(name)
        params = params.with_support("track")
        perfect = _model(params, args.speed, (None, None))
        runs = {
            "perfect": perfect,
            "irregular": _model(params, args.speed, motions),
            "zero": _model(params, args.speed, zero),
        }
        best = dict.fromkeys(runs, float("inf"))
        for model, data in runs.values():  # warm-up: compilation, caches
            mujoco.mj_step(model, data, 200)
        for _ in range(args.rounds):
            for key, (model, data) in runs.items():
                t0 = time.perf_counter()
                mujoco.mj_step(model, data, args.steps)
                best[key] = min(best[key], time.perf_counter() - t0)
        us = {k: v / args.steps * 1e6 for k, v in best.items()}
        print(
            f"| {name} | {us['perfect']:.2f} | {us['irregular']:.2f} | "
            f"{us['irregular'] / us['perfect']:.3f} | {us['zero']:.2f} | "
            f"{us['zero'] / us['perfect']:.3f} | {os.getloadavg()[0]:.1f} |"
        )


if __name__ == "__main__":
    main()
