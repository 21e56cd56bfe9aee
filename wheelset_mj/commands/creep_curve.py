"""``wheelset-mj creep-curve``: a creep law's forces against one swept creepage at the nominal
contact of the chosen support (optionally beside the exact solver), as text, JSON or PNG."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING, Any

from contact_plugin import CreepLaw
from wheelset_mj.analysis.creep_axis import CreepAxis
from wheelset_mj.commands.common import (
    add_force_argument,
    checked_output,
    dump_json,
    params_from_args,
)
from wheelset_mj.commands.patch import add_law_arguments, law_from_args
from wheelset_mj.errors import ScenarioError

if TYPE_CHECKING:
    import numpy as np

    from wheelset_mj.analysis.creep_laws import CurvePoint

MAX_POINTS = 2000


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``creep-curve`` sub-command."""
    p = sub.add_parser(
        "creep-curve",
        parents=[parent],
        help="a creep law's forces against one creepage at the nominal contact",
    )
    add_law_arguments(p)
    p.add_argument(
        "--creepage-axis",
        choices=[a.value for a in CreepAxis],
        default="x",
        help="which creepage to sweep: x (vx), y (vy) or spin [1/m] (default: x)",
    )
    p.add_argument(
        "--range",
        default="0:0.01:0.0005",
        metavar="LO:HI:STEP",
        help="swept values, LO to HI inclusive in steps of STEP (default: 0:0.01:0.0005)",
    )
    p.add_argument(
        "--normal-load",
        type=float,
        default=None,
        metavar="N",
        help="normal load per wheel [N] (default: (m g + extra_axle_load) / 2)",
    )
    p.add_argument(
        "--compare-exact",
        action="store_true",
        help="also compute Kalker's exact theory on the same grid (slow)",
    )
    p.add_argument("--json", action="store_true", help="print JSON (SI units)")
    p.add_argument("--plot", metavar="FILE.png", default=None, help="write a PNG figure")
    add_force_argument(p)
    p.set_defaults(handler=run)


def parse_range(text: str) -> np.ndarray:
    """LO:HI:STEP -> the values LO, LO + STEP, ..., up to HI inclusive (ScenarioError if bad)."""
    import numpy as np

    parts = text.split(":")
    try:
        lo, hi, step = (float(v) for v in parts)
    except ValueError:
        raise ScenarioError(f"--range = {text!r}: give LO:HI:STEP, e.g. 0:0.01:0.0005") from None
    if not all(math.isfinite(v) for v in (lo, hi, step)) or not (step > 0.0) or hi < lo:
        raise ScenarioError(f"--range = {text!r}: need finite LO <= HI and STEP > 0")
    count = int(math.floor((hi - lo) / step + 1e-9)) + 1
    if count > MAX_POINTS:
        raise ScenarioError(f"--range = {text!r} gives {count} points; at most {MAX_POINTS}")
    return lo + step * np.arange(count)


def _points(pts: list[CurvePoint]) -> list[dict[str, float]]:
    return [
        {
            "creepage": p.creepage,
            "Tx": p.forces.tx,
            "Ty": p.forces.ty,
            "Mz": p.forces.mz,
            "adhesion_fraction": p.forces.adhesion_fraction,
        }
        for p in pts
    ]


def run(args: argparse.Namespace) -> int:
    """Compute and print (and plot) the curve."""
    from contact_plugin import make_creep_model, nominal_contact
    from wheelset_mj.analysis.creep_laws import creep_curve

    checked_output(args, "plot", "--plot", default_name="creep_curve.png")
    from wheelset_mj.commands.common import range_list

    values = range_list(args.range, parse_range)
    params = params_from_args(args)
    patch, _ = nominal_contact(params, args.normal_load)
    m = params.material
    law = law_from_args(args, m.youngs_modulus, m.poisson_ratio)
    mu = m.friction_coefficient
    curves = {
        args.model: creep_curve(
            law, patch.a, patch.b, patch.normal_load, mu, args.creepage_axis, values
        )
    }
    if args.compare_exact and args.model != CreepLaw.EXACT.value:
        exact = make_creep_model(
            CreepLaw.EXACT, m.youngs_modulus, m.poisson_ratio, grid=(args.grid[0], args.grid[1])
        )
        curves["exact"] = creep_curve(
            exact, patch.a, patch.b, patch.normal_load, mu, args.creepage_axis, values
        )
    payload: dict[str, Any] = {
        "support": params.support.kind.value,
        "model": args.model,
        "creepage_axis": args.creepage_axis,
        "normal_load": patch.normal_load,
        "a": patch.a,
        "b": patch.b,
        "a_over_b": patch.a_over_b,
        "friction_coefficient": mu,
        "curves": {name: _points(pts) for name, pts in curves.items()},
    }
    if args.plot:
        from wheelset_mj.output.figures_creep import plot_creep_curves

        title = (
            f"{params.support.kind.value}, N = {patch.normal_load / 1e3:.2f} kN, "
            f"a/b = {patch.a_over_b:.3f}, mu = {mu:g}"
        )
        plot_creep_curves(curves, args.creepage_axis, mu * patch.normal_load, args.plot, title)
    if args.json:
        print(dump_json(payload))
        return 0
    print(
        f"support {params.support.kind.value}, N = {patch.normal_load:.1f} N, "
        f"a/b = {patch.a_over_b:.4f}, mu = {mu:g}, axis {args.creepage_axis}"
    )
    for name, pts in curves.items():
        print(f"{name}:")
        for p in pts:
            f = p.forces
            print(
                f"  {p.creepage:12.6g}  Tx = {f.tx:10.1f} N  Ty = {f.ty:10.1f} N  "
                f"Mz = {f.mz:9.3f} N m  adhesion = {f.adhesion_fraction:.3f}"
            )
    return 0
