"""Benchmark (not a test): a fresh process's start-up, from ``python`` to a first ``Simulation``.

Each round starts, interleaved so that the machine's load hits them alike:

- the floor, a process that imports only what any simulation needs (``mujoco``, ``numba``,
  ``numpy``);
- the user's first line, ``Simulation(load_params(), 30.0)`` from a fresh interpreter, with
  numba's cache warm (one warm-up run first): wall time from the parent (interpreter start to
  exit) and CPU time (user + system);
- the same line with its stages timed inside the child: the interpreter's start, the import,
  ``Simulation()`` split into the time-step guard (Hertz and Kalker at the nominal contact),
  the kernel-cache loads (the first one carries numba's one-time setup of its typing and
  lowering registries, which imports scipy.linalg for BLAS), the MuJoCo struct offsets and the
  rest; the garbage collector's share of the whole; the exit (interpreter shutdown);
- ``wheelset-mj --version``.

The figures are the minimum and median over the rounds and the ratio first / floor (what the
package adds to the libraries it stands on). The load average is printed before and after;
start-up times move with it. ``--bytecode``: the children keep their compiled bytecode in a
temporary folder (``PYTHONPYCACHEPREFIX``), as an installed package has it, where an
environment with ``PYTHONDONTWRITEBYTECODE`` set compiles every module of the package from
source in every process.

Usage: python scripts/bench_startup.py [--rounds R] [--bytecode]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

FLOOR = "import mujoco, numba, numpy"
FIRST = "from wheelset_mj import Simulation, load_params; Simulation(load_params(), 30.0)"
VERSION = (
    "import sys\nfrom wheelset_mj.cli import main\nsys.argv = ['wheelset-mj', '--version']\nmain()"
)
STAGED = """
import time
T0 = time.time()
import gc, json, sys
gc_time = [0.0, 0.0]
def _gc(phase, info):
    if phase == "start":
        gc_time[1] = time.perf_counter()
    else:
        gc_time[0] += time.perf_counter() - gc_time[1]
gc.callbacks.append(_gc)
p0 = time.perf_counter()
from wheelset_mj import Simulation, load_params
import wheelset_mj.sim.simulation as simulation
import contact_plugin.component.native as native
import contact_plugin.kernel_cache as kernel_cache
p1 = time.perf_counter()
gc_import = gc_time[0]
spans = {"guard": 0.0, "offsets": 0.0}
loads = []
inside = []
def timed(name, function):
    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        inside.append(name)
        try:
            return function(*args, **kwargs)
        finally:
            inside.pop()
            spans[name] += time.perf_counter() - start
    return wrapper
simulation.stable_time_step = timed("guard", simulation.stable_time_step)
native.struct_offsets = timed("offsets", native.struct_offsets)
load_overload = kernel_cache.CodeKeyedCache.load_overload
def timed_load(self, *args):
    start = time.perf_counter()
    try:
        return load_overload(self, *args)
    finally:
        loads.append((time.perf_counter() - start, "guard" in inside))
kernel_cache.CodeKeyedCache.load_overload = timed_load
params = load_params()
p2 = time.perf_counter()
Simulation(params, 30.0)
p3 = time.perf_counter()
in_guard = sum(t for t, g in loads if g)
print(json.dumps(dict(
    t0=T0, t_end=time.time(), load=p1 - p0, simulation=p3 - p2,
    guard=spans["guard"] - in_guard, offsets=spans["offsets"], n_loads=len(loads),
    first_load=loads[0][0] if loads else 0.0, other_loads=sum(t for t, _ in loads[1:]),
    gc_import=gc_import, gc_total=gc_time[0],
)))
"""


def _run(code: str, env: dict[str, str]) -> tuple[float, float, str]:
    """(wall [s], CPU [s] user + system, standard output) of ``python -c code``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-c", code], check=True, capture_output=True, text=True, env=env
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, out.stdout


def _staged(env: dict[str, str]) -> dict[str, float]:
    spawn = time.time()
    wall, _, out = _run(STAGED, env)
    end = time.time()
    row = json.loads(out.strip().splitlines()[-1])
    row["start"] = row.pop("t0") - spawn
    row["exit"] = end - row.pop("t_end")
    row["wall"] = wall
    return row


def _line(label: str, values: list[float], note: str = "") -> str:
    finite = [v for v in values if v == v]
    if not finite:
        return f"| {label} | - | - | {note} |"
    return f"| {label} | {min(finite):.3f} | {statistics.median(finite):.3f} | {note} |"


def main() -> None:
    """Print the table of minima and medians, with the load average."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--bytecode", action="store_true", help="children keep their bytecode")
    args = ap.parse_args()
    env = dict(os.environ)
    scratch = None
    if args.bytecode:
        scratch = tempfile.TemporaryDirectory(prefix="bench_startup_pyc_")
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = scratch.name
    load_before = os.getloadavg()
    for code in (FLOOR, FIRST):  # warm numba's cache, the bytecode and the OS's file cache
        _run(code, env)
    floor_wall, first_wall, first_cpu, version = [], [], [], []
    staged: list[dict[str, float]] = []
    for _ in range(args.rounds):
        floor_wall.append(_run(FLOOR, env)[0])
        wall, cpu, _ = _run(FIRST, env)
        first_wall.append(wall)
        first_cpu.append(cpu)
        staged.append(_staged(env))
        try:
            version.append(_run(VERSION, env)[0])
        except subprocess.CalledProcessError:
            version.append(float("nan"))
    load_after = os.getloadavg()
    bytecode = (
        "kept (PYTHONPYCACHEPREFIX)"
        if args.bytecode
        else ("not written (PYTHONDONTWRITEBYTECODE)" if env.get("PYTHONDONTWRITEBYTECODE") else
              "as the environment has it")
    )  # fmt: skip
    print(
        f"{args.rounds} rounds; load average (1, 5, 15 min) before "
        f"{', '.join(f'{x:.2f}' for x in load_before)}, after "
        f"{', '.join(f'{x:.2f}' for x in load_after)}; bytecode {bytecode}"
    )
    print("| stage | min [s] | median [s] | |")
    print("|---|---|---|---|")
    print(_line(f"floor ({FLOOR})", floor_wall))
    ratio = min(first_wall) / min(floor_wall)
    print(_line("first Simulation, wall", first_wall, f"{ratio:.2f} x floor (minima)"))
    print(_line("first Simulation, CPU", first_cpu))
    column = {k: [row[k] for row in staged] for k in staged[0]}
    rest = [
        s - g - o - f - r
        for s, g, o, f, r in zip(
            column["simulation"], column["guard"], column["offsets"], column["first_load"],
            column["other_loads"], strict=True,
        )
    ]  # fmt: skip
    print(_line("staged run, wall", column["wall"]))
    print(_line("- interpreter start", column["start"]))
    print(_line("- import", column["load"], "from wheelset_mj import Simulation, load_params"))
    print(_line("- Simulation()", column["simulation"]))
    print(_line("  - time-step guard", column["guard"], "Hertz + Kalker, without kernel loads"))
    loads = int(statistics.median(column["n_loads"]))
    print(_line("  - first kernel load", column["first_load"], "with numba's one-time setup"))
    print(_line(f"  - other kernel loads ({loads - 1})", column["other_loads"]))
    print(_line("  - MuJoCo struct offsets", column["offsets"]))
    print(_line("  - the rest", rest, "model, contact setup, callback, reset"))
    print(_line("- exit", column["exit"], "interpreter shutdown"))
    print(_line("garbage collector, import", column["gc_import"]))
    print(_line("garbage collector, all", column["gc_total"], "import + Simulation()"))
    print(_line("wheelset-mj --version", version))
    if scratch is not None:
        scratch.cleanup()


if __name__ == "__main__":
    main()
