"""Benchmark (not a test): a fresh process's start-up, from ``python`` to a first ``Simulation``.

Each round starts, interleaved so that the machine's load hits them alike, (a) the floor, a
process that imports only what any simulation needs (``mujoco``, ``numba``, ``numpy``), and
(b) the user's first line, ``Simulation(load_params(), 30.0)`` from a fresh interpreter, with
numba's cache warm (one warm-up run first). The figures are the minimum wall times over the
rounds and their ratio (b) / (a): what the package adds to the libraries it stands on. A third
line times ``wheelset-mj --version``.

Usage: python scripts/bench_startup.py [--rounds R]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

FLOOR = "import mujoco, numba, numpy"
FIRST = (
    "from wheelset_mj.sim.simulation import Simulation\n"
    "from wheelset_mj.config.params import load_params\n"
    "Simulation(load_params(), 30.0)"
)
VERSION = (
    "import sys\nfrom wheelset_mj.cli import main\nsys.argv = ['wheelset-mj', '--version']\nmain()"
)


def _wall(code: str) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    """Print the three minima and the ratio."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    args = ap.parse_args()
    for code in (FLOOR, FIRST):  # warm numba's cache and the OS's file cache
        _wall(code)
    rounds = {"floor": [], "first": [], "version": []}
    for _ in range(args.rounds):
        rounds["floor"].append(_wall(FLOOR))
        rounds["first"].append(_wall(FIRST))
        try:
            rounds["version"].append(_wall(VERSION))
        except subprocess.CalledProcessError:
            rounds["version"].append(float("nan"))
    best = {k: min(v) for k, v in rounds.items()}
    load = os.getloadavg()[0]
    print(f"{args.rounds} rounds, load {load:.1f}; minimum wall times")
    print(f"| floor ({FLOOR}) | {best['floor']:.2f} s |")
    ratio = best["first"] / best["floor"]
    print(f"| first Simulation | {best['first']:.2f} s | {ratio:.2f} x floor |")
    print(f"| wheelset-mj --version | {best['version']:.2f} s |")


if __name__ == "__main__":
    main()
