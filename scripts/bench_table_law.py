"""Benchmark of the table law's lookup (not a test): nanoseconds per call of the simulation's
kernel ``table_creep_nb`` on the law data the simulation packs, beside the linear law's
``creep_law_nb`` branch in the same run.

The calls run inside one compiled loop over a fixed set of points (no Python call per
lookup), so the figure is the kernel's own cost: ``--points`` random creepages inside the
table (|xi'|, |eta'| <= 0.9, |phi'| <= 3.5, normalised with the reference wheel's a, b, N),
``--calls`` calls per round, the best of ``--rounds`` rounds (the least disturbed).

Rows: the reference wheelset's law data (``build_contact_setup``: for a pair whose patch
shape a/b is fixed, the table is contracted on its a/b once) at the reference a/b, the
same lookups at random a/b (a profile pair's contact points: the four-dimensional table),
the linear law (``MODEL_LINEAR``) through ``creep_law_nb`` at the same points, and the table
law through ``creep_law_nb``; the load average beside them.

Usage: python scripts/bench_table_law.py [--points P] [--calls C] [--rounds R]
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np
from numba import njit

from contact_plugin import CreepModel, build_contact_setup
from contact_plugin.component.forces import ContactParam, creep_law_nb
from contact_plugin.component.law_data import table_creep_nb
from contact_plugin.mechanics.table_law import load_creep_table
from wheelset_mj.config.files import data_path
from wheelset_mj.config.params import reference_params


@njit(cache=False)
def _loop_table(law, pts, g, nu, calls):  # type: ignore[no-untyped-def]
    s = 0.0
    n = pts.shape[0]
    for k in range(calls):
        p = pts[k % n]
        tx, ty, mz, adh = table_creep_nb(
            law, p[0], p[1], p[2], p[3], g, nu, p[4], p[5], p[6], 20, 20
        )
        s += tx + ty + mz + adh
    return s


@njit(cache=False)
def _loop_dispatch(contact, law, pts, calls):  # type: ignore[no-untyped-def]
    s = 0.0
    n = pts.shape[0]
    for k in range(calls):
        p = pts[k % n]
        tx, ty, mz, adh = creep_law_nb(contact, law, p[0], p[1], p[2], p[4], p[5], p[6])
        s += tx + ty + mz + adh
    return s


def _points(a, b, n, mu, g, count, random_ab, rng):  # type: ignore[no-untyped-def]
    """(a, b, N, mu, vx, vy, spin) rows: creepages inside the table at (a, b, N)."""
    out = np.empty((count, 7))
    for k in range(count):
        aa, bb = a, b
        if random_ab:
            c = math.sqrt(a * b)
            ab = rng.uniform(0.25, 4.5)
            aa, bb = c * math.sqrt(ab), c / math.sqrt(ab)
        c = math.sqrt(aa * bb)
        kk = g * c * c / (mu * n)
        xi, eta = rng.uniform(-0.9, 0.9, size=2)
        phi = rng.uniform(-3.5, 3.5)
        out[k] = (aa, bb, n, mu, xi / kk, eta / kk, phi / (kk * c))
    return out


def _best_ns(fn, calls: int, rounds: int) -> float:  # type: ignore[no-untyped-def]
    fn(1000)  # compile and warm
    best = math.inf
    for _ in range(rounds):
        t0 = time.thread_time()
        fn(calls)
        best = min(best, time.thread_time() - t0)
    return best / calls * 1e9


def main() -> None:
    """Print one markdown table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=512)
    ap.add_argument("--calls", type=int, default=200_000)
    ap.add_argument("--rounds", type=int, default=15)
    args = ap.parse_args()
    os.sched_setaffinity(0, {0})
    params = reference_params()
    table = load_creep_table(data_path("tables", "creep_table.npz"))
    setup = build_contact_setup(params, 30.0, CreepModel.TABLE, table=table)
    linear = build_contact_setup(params, 30.0, CreepModel.LINEAR)
    c = setup.contact
    mu, nu = float(c[ContactParam.MU]), float(c[ContactParam.NU])
    g = float(c[ContactParam.E]) / (2.0 * (1.0 + nu))
    n = params.normal_load_per_wheel
    cbrt = n ** (1.0 / 3.0)
    a, b = float(c[ContactParam.A1]) * cbrt, float(c[ContactParam.B1]) * cbrt
    rng = np.random.default_rng(7)
    fixed = _points(a, b, n, mu, g, args.points, False, rng)
    varied = _points(a, b, n, mu, g, args.points, True, rng)
    law = setup.law_data
    rows = [
        ("table_creep_nb, the pair's a/b", lambda k: _loop_table(law, fixed, g, nu, k)),
        ("table_creep_nb, random a/b", lambda k: _loop_table(law, varied, g, nu, k)),
        ("creep_law_nb, table", lambda k: _loop_dispatch(c, law, fixed, k)),
        ("creep_law_nb, linear", lambda k: _loop_dispatch(linear.contact, law, fixed, k)),
    ]
    print(
        f"{args.points} points, {args.calls} calls x {args.rounds} rounds, one core, CPU clock, "
        f"a/b = {a / b:.4f}"
    )
    print("| kernel | ns per call | load |")
    print("|---|---|---|")
    for name, fn in rows:
        ns = _best_ns(fn, args.calls, args.rounds)
        print(f"| {name} | {ns:.0f} | {os.getloadavg()[0]:.1f} |")


if __name__ == "__main__":
    main()
