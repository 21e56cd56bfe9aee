"""Benchmark (not a test): the wall time of ``wheelset-mj --version``, ``wheelset-mj --help``
and ``wheelset-mj simulate --help`` as new processes, against a bare ``python -c pass`` in the
same run, interleaved so that the machine's load hits them alike (target: ``--version`` under
0.3 s; only the command that runs is imported, ``wheelset_mj.cli``).

Each round starts every command once (after one warm-up round: the first call fills the OS's
file cache and Python's bytecode cache); the figures are the median and the minimum over the
rounds, and each command's median as a ratio of the bare interpreter's.

Usage: python scripts/bench_cli_startup.py [--rounds R]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

COMMANDS = {
    "python -c pass": [sys.executable, "-c", "pass"],
    "wheelset-mj --version": [sys.executable, "-m", "wheelset_mj.cli", "--version"],
    "wheelset-mj --help": [sys.executable, "-m", "wheelset_mj.cli", "--help"],
    "wheelset-mj simulate --help": [sys.executable, "-m", "wheelset_mj.cli", "simulate", "--help"],
}


def _wall(argv: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    """Print one table row per command."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=10)
    args = ap.parse_args()
    for argv in COMMANDS.values():  # warm-up
        _wall(argv)
    times: dict[str, list[float]] = {name: [] for name in COMMANDS}
    for _ in range(args.rounds):
        for name, argv in COMMANDS.items():
            times[name].append(_wall(argv))
    base = statistics.median(times["python -c pass"])
    print(f"{args.rounds} rounds, load average {os.getloadavg()[0]:.2f}")
    print("| command | median [s] | min [s] | median / python -c pass |")
    print("|---|---:|---:|---:|")
    for name, values in times.items():
        median = statistics.median(values)
        print(f"| {name} | {median:.3f} | {min(values):.3f} | {median / base:.2f} |")


if __name__ == "__main__":
    main()
