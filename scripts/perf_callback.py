"""Profiling aid (not a test): the native contact callback with its compiled functions named
for ``perf``, and its cost alone, without MuJoCo's step.

numba's machine code is anonymous to ``perf`` (``[JIT] tid`` addresses). This script compiles
the callback afresh (the kernel cache is not read, so that the code library still holds its
assembly and symbol names; what it compiles is saved to the cache as usual), writes
``/tmp/perf-<pid>.map`` (perf's map of JIT symbols: address, size, name, for every function of
the callback's library; a function's size is the distance to the next one's address), and
then spins for ``--seconds``: either the callback alone (``--spin callback``: the cfunc called
from a compiled loop on one state, so the contact search converges in one iteration) or the
simulation's steps (``--spin step``: two iterations a wheel, as in a run). With ``--record``
it runs ``perf record`` on itself and prints ``perf report``'s table by symbol; with
``--annotate NAME`` also the hottest instructions of the first symbol containing NAME (its
code is copied out of memory and disassembled with ``objdump``).

    .venv/bin/python scripts/perf_callback.py --law linear --spin step --record \
        [--annotate pairs_passive_nb] [--seconds 8]

``--spin callback`` also prints the callback's time per call (thread CPU time, best of 15
runs of 20000 calls). Functions numba inlines (``inline="always"``, or LLVM's own inlining)
have no symbol of their own: their time is their caller's.
"""

from __future__ import annotations

import argparse
import collections
import ctypes
import os
import re
import subprocess
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import contact_plugin.kernel_cache as kernel_cache


def _compile_afresh() -> None:
    """Make the kernel cache miss on load (it still saves), so the libraries keep their
    assembly."""

    def miss(self: Any, sig: Any, target_context: Any) -> None:
        return None

    kernel_cache.CodeKeyedCache.load_overload = miss  # type: ignore[method-assign,assignment]


def _short(name: str) -> str:
    """A numba symbol without its mangled argument types."""
    name = re.sub(r"B\d+v\d+B.*$", "", name)
    return re.sub(r"^_ZN\d+", "", name)


def write_perf_map(library: Any, folder: Path) -> list[tuple[int, int, str]]:
    """Write ``/tmp/perf-<pid>.map`` for the functions of ``library`` and copy their code to
    ``folder``; returns (address, size, short name) sorted by address."""
    names = set(re.findall(r"^([A-Za-z_][\w.$]*):$", library.get_asm_str(), re.M))
    found = sorted((library.get_pointer_to_function(n), n) for n in names)
    found = [(a, n) for a, n in found if a]
    rows = []
    for (address, name), (following, _) in zip(
        found, [*found[1:], (found[-1][0] + 4096, "")], strict=True
    ):
        rows.append((address, min(following - address, 1 << 16), _short(name)))
    with open(f"/tmp/perf-{os.getpid()}.map", "w", encoding="ascii") as out:
        for address, size, name in rows:
            out.write(f"{address:x} {size:x} {name}\n")
    for address, size, _name in rows:
        (folder / f"{address:x}.bin").write_bytes(ctypes.string_at(address, size))
    return rows


def annotate(data: Path, rows: list[tuple[int, int, str]], folder: Path, pattern: str) -> None:
    """Print the 30 hottest instructions of the first symbol whose name contains ``pattern``."""
    address, _size, name = next(r for r in rows if pattern in r[2])
    samples = subprocess.run(
        ["perf", "script", "-i", str(data), "-F", "ip,sym"], capture_output=True, text=True
    ).stdout
    hits: collections.Counter[int] = collections.Counter()
    for line in samples.splitlines():
        parts = line.split()
        if len(parts) >= 2 and pattern in parts[1]:
            hits[int(parts[0], 16)] += 1
    listing = subprocess.run(
        ["objdump", "-D", "-b", "binary", "-m", "i386:x86-64", f"--adjust-vma={address:#x}",
         str(folder / f"{address:x}.bin")],
        capture_output=True, text=True,
    ).stdout  # fmt: skip
    total = max(1, sum(hits.values()))
    lines = {}
    for line in listing.splitlines():
        m = re.match(r"\s*([0-9a-f]+):\s*(.*)", line)
        if m:
            lines[int(m.group(1), 16)] = m.group(2)
    print(f"\nhottest instructions of {name} ({total} samples):")
    for ip, count in hits.most_common(30):
        print(f"{100 * count / total:5.1f}%  {ip:x}  {lines.get(ip, '?')}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--law", default="linear")
    ap.add_argument("--spin", choices=("callback", "step"), default="callback")
    ap.add_argument("--seconds", type=float, default=8.0)
    ap.add_argument("--record", action="store_true", help="run perf record on this process")
    ap.add_argument("--annotate", default="", help="a symbol's hottest instructions")
    args = ap.parse_args()
    _compile_afresh()
    from numba import njit

    from contact_plugin.component.native import native_callback
    from wheelset_mj.config.params import reference_params
    from wheelset_mj.sim.simulation import Simulation

    os.sched_setaffinity(0, {0})
    sim = Simulation(reference_params(), speed=30.0, creep_model=args.law)
    sim.run(0.02, initial_lateral=5e-4)
    callback = native_callback()
    folder = Path(tempfile.mkdtemp(prefix="perf_callback_"))
    rows = write_perf_map(callback._library, folder)  # type: ignore[attr-defined]
    print(f"/tmp/perf-{os.getpid()}.map: {len(rows)} functions; code in {folder}")
    pointer = callback.ctypes  # type: ignore[attr-defined]

    @njit
    def calls(n: int, model: int, data: int) -> None:
        for _ in range(n):
            pointer(model, data)

    m, d = sim.model._address, sim.data._address
    calls(10, m, d)
    if args.spin == "callback":
        best = min(_timed(calls, 20000, m, d) for _ in range(15))
        print(f"callback alone ({args.law}): {best / 20000 * 1e6:.3f} us per call")
    data = folder / "perf.data"
    recorder = None
    if args.record:
        command = ["perf", "record", "-F", "10000", "-p", str(os.getpid()), "-o", str(data),
                   "--", "sleep", str(args.seconds)]  # fmt: skip
        recorder = threading.Thread(target=subprocess.run, args=(command,),
                                    kwargs={"capture_output": True})  # fmt: skip
        recorder.start()
        time.sleep(0.5)
    end = time.time() + args.seconds
    while time.time() < end:
        if args.spin == "step":
            sim.step(1000)
        else:
            calls(100000, m, d)
    if recorder is not None:
        recorder.join()
        report = subprocess.run(
            ["perf", "report", "-i", str(data), "--no-children", "--sort", "sym"],
            capture_output=True, text=True,
        ).stdout  # fmt: skip
        print("\n".join([ln for ln in report.splitlines() if ln and ln[0] != "#"][:30]))
        if args.annotate:
            annotate(data, rows, folder, args.annotate)


def _timed(function: Any, *call: Any) -> float:
    start = time.thread_time()
    function(*call)
    return time.thread_time() - start


if __name__ == "__main__":
    main()
