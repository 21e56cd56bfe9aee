"""Benchmark of the FASTSIM and FaStrip kernels (not a test): time per call of today's kernels
against the same kernels as they were at a former commit (default b0560ea, before FaStrip's
per-cell work lost libm's atan2), in ONE run on one core, interleaved so that the machine's load
hits both alike.

The former kernels are read from git (``git show REV:contact_plugin/mechanics/...``) and compiled
in this process without the on-disk cache; their helpers from today's package are the same code
(they did not change). Times per call [ns] from a compiled loop over a batch of cases (no Python
dispatch in the figure), CPU time of the thread (``time.thread_time``: leaves out the time the
process waits for a core on a shared machine), the minimum over the rounds, with the load
average printed beside. Without git (an installed package), only today's kernels are timed.

Usage: python scripts/bench_fastsim.py [--rounds R] [--grid N] [--before REV]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
import types
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numba import njit

from contact_plugin.mechanics.fastrip import fastrip_forces_nb
from contact_plugin.mechanics.fastsim import strip_march_nb
from contact_plugin.mechanics.kalker import kalker_coefficients

ROOT = Path(__file__).resolve().parents[1]
E, NU = 2.1e11, 0.3
G = E / (2.0 * (1.0 + NU))
A, B, N, MU = 0.006, 0.0045, 6.0e4, 0.37  # about the track patch of Table 4
C11, C22, C23, _C33 = kalker_coefficients(A / B, NU)


def former_module(rev: str, name: str) -> types.ModuleType | None:
    """contact_plugin/mechanics/<name>.py at ``rev`` as a module compiled without the cache,
    or None without git."""
    try:
        source = subprocess.run(
            ["git", "show", f"{rev}:contact_plugin/mechanics/{name}.py"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    source = source.replace(
        "from contact_plugin.kernel_cache import njit", "from numba import njit"
    )
    source = source.replace("cache=True", "cache=False")
    module = types.ModuleType(f"former_{name}")
    sys.modules[module.__name__] = module
    exec(compile(source, f"{rev}:{name}.py", "exec"), module.__dict__)  # noqa: S102
    return module


def driver(kernel: Callable[..., tuple[float, ...]], fastsim: bool) -> Callable[..., float]:
    """A compiled loop calling ``kernel`` (FASTSIM's march, parabolic bound, forces only; or
    FaStrip's forces-only entry) on every case of a batch ``reps`` times."""
    if fastsim:

        @njit
        def call(vx, vy, sp, n):
            none = np.empty((0, 0))
            return kernel(A, B, N, MU, G, C11, C22, C23, vx, vy, sp, n, n, False, False,
                          none, none, none, none, none, none)  # fmt: skip

    else:

        @njit
        def call(vx, vy, sp, n):
            return kernel(A, B, N, MU, G, C11, C22, C23, vx, vy, sp, n, n)

    @njit
    def drive(cases, n, reps):
        s = 0.0
        for _ in range(reps):
            for c in range(cases.shape[0]):
                r = call(cases[c, 0], cases[c, 1], cases[c, 2], n)
                s += r[0] + r[3]
        return s

    return drive


def case_sets(count: int = 50) -> dict[str, np.ndarray]:
    """(vx, vy, spin) batches: the simulation's (the reference wheelset on track at 30 m/s:
    creepages about 4e-5, spin 0.08 1/m, 95 % adhesion), mostly adhesion, mixed, mostly slip."""
    rng = np.random.default_rng(1)

    def batch(s: float, spin: float) -> np.ndarray:
        return np.column_stack(
            [rng.uniform(-s, s, count), rng.uniform(-s, s, count), rng.uniform(-spin, spin, count)]
        )

    return {
        "simulation": batch(4e-5, 0.08),
        "adhesion": batch(1e-5, 0.0),
        "mixed": batch(2e-3, 1.0),
        "slip": batch(2e-2, 3.0),
    }


def per_call_ns(
    drivers: dict[str, Callable[..., float]], cases: np.ndarray, n: int, rounds: int
) -> dict[str, float]:
    """Minimum over ``rounds`` interleaved runs of each driver's CPU time per call [ns]."""
    reps = 2
    for drive in drivers.values():
        drive(cases, n, 1)
    best = dict.fromkeys(drivers, float("inf"))
    for _ in range(rounds):
        for name, drive in drivers.items():
            t0 = time.thread_time()
            drive(cases, n, reps)
            best[name] = min(best[name], time.thread_time() - t0)
    return {name: t / (reps * cases.shape[0]) * 1e9 for name, t in best.items()}


def main() -> None:
    """Print the timings (markdown)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=60)
    ap.add_argument("--grid", type=int, default=20, help="nx = ny")
    ap.add_argument("--before", default="b0560ea", help="the former kernels' commit")
    args = ap.parse_args()
    os.sched_setaffinity(0, {0})
    n = args.grid
    drivers = {"FASTSIM": driver(strip_march_nb, True), "FaStrip": driver(fastrip_forces_nb, False)}
    old_fs, old_fr = former_module(args.before, "fastsim"), former_module(args.before, "fastrip")
    if old_fs is not None and old_fr is not None:
        drivers["FASTSIM before"] = driver(old_fs.strip_march_nb, True)
        drivers["FaStrip before"] = driver(old_fr.fastrip_forces_nb, False)
    print(f"FASTSIM and FaStrip {n} x {n}, one core, CPU time per call [ns], min of "
          f"{args.rounds} interleaved rounds; before: {args.before}\n")  # fmt: skip
    before = "FASTSIM before" in drivers
    head = "| cases | adhesion | FASTSIM | FaStrip | FaStrip / FASTSIM |"
    if before:
        head += " FASTSIM before | FaStrip before | FASTSIM now / before | FaStrip now / before |"
    print(head + " load |")
    print("|---" * (head.count("|")) + "|")
    for name, cases in case_sets().items():
        t = per_call_ns(drivers, cases, n, args.rounds)
        adh = np.mean([strip_march_nb(A, B, N, MU, G, C11, C22, C23, vx, vy, sp, n, n, False,
                                      False, *(np.empty((0, 0)),) * 6)[3]
                       for vx, vy, sp in cases])  # fmt: skip
        row = (f"| {name} | {adh:.2f} | {t['FASTSIM']:.0f} | {t['FaStrip']:.0f} | "
               f"{t['FaStrip'] / t['FASTSIM']:.1f} |")  # fmt: skip
        if before:
            row += (f" {t['FASTSIM before']:.0f} | {t['FaStrip before']:.0f} | "
                    f"{t['FASTSIM'] / t['FASTSIM before']:.2f} | "
                    f"{t['FaStrip'] / t['FaStrip before']:.2f} |")  # fmt: skip
        print(row + f" {os.getloadavg()[0]:.1f} |")


if __name__ == "__main__":
    main()
