"""``wheelset-mj conicity``: equivalent conicity of a profile parameter set against amplitude,
with the rolling-radius difference table it comes from."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING, Any

from wheelset_mj.atomic import distinct_targets
from wheelset_mj.commands.common import (
    add_force_argument,
    checked_output,
    dump_json,
    params_from_args,
)
from wheelset_mj.errors import ParameterError

if TYPE_CHECKING:
    import numpy as np

    from wheelset_mj.analysis.profile_geometry import ConicityResult

METHOD = (
    "Klingel: wavelength L of d2y/dx2 = -Delta_r(y) / (2 e0 r0) from y = A, y' = 0; "
    "gamma_e = e0 r0 (2 pi / L)^2 (EN 15302 via Klingel's formula); harmonic: first Fourier "
    "coefficient of Delta_r(A sin phi) / (2 A)"
)


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``conicity`` sub-command."""
    p = sub.add_parser(
        "conicity",
        parents=[parent],
        help="equivalent conicity of real wheel and rail profiles against amplitude",
    )
    p.add_argument(
        "--amplitudes",
        default="0.001:0.007:0.001",
        metavar="LO:HI:STEP",
        help="amplitudes [m], inclusive range (default 0.001:0.007:0.001)",
    )
    p.add_argument("--plot", metavar="FILE.png", help="write the conicity figure (PNG)")
    p.add_argument("--map", metavar="FILE.png", help="write the contact-point map (PNG)")
    p.add_argument("--json", action="store_true", help="print JSON (SI units)")
    add_force_argument(p)
    p.set_defaults(handler=run)


def parse_amplitudes(text: str) -> np.ndarray:
    """``LO:HI:STEP`` [m] -> the amplitudes from LO to HI inclusive."""
    import numpy as np

    parts = text.split(":")
    try:
        lo, hi, step = (float(x) for x in parts)
    except ValueError:
        raise ParameterError(
            f"--amplitudes {text!r} must be LO:HI:STEP in m, e.g. 0.001:0.007:0.001"
        ) from None
    if not all(math.isfinite(x) for x in (lo, hi, step)) or not (0.0 < lo <= hi) or step <= 0.0:
        raise ParameterError(
            f"--amplitudes {text!r} needs 0 < LO <= HI and STEP > 0 (m), e.g. 0.001:0.007:0.001"
        )
    n = int(math.floor((hi - lo) / step + 1e-9)) + 1
    if n > 200:
        raise ParameterError(f"--amplitudes {text!r} gives {n} amplitudes; at most 200")
    return lo + step * np.arange(n)


def payload(result: ConicityResult, support: str) -> dict[str, Any]:
    """The JSON payload."""
    t = result.table
    return {
        "support": support,
        "method": METHOD,
        "amplitudes": result.amplitudes.tolist(),
        "equivalent_conicity": result.equivalent_conicity.tolist(),
        "equivalent_conicity_harmonic": result.equivalent_conicity_harmonic.tolist(),
        "rolling_radius_difference_table": {
            "lateral": t.lateral.tolist(),
            "rolling_radius_difference": t.rolling_radius_difference.tolist(),
            "contact_angle_difference": t.contact_angle_difference.tolist(),
            "roll": t.roll.tolist(),
        },
    }


def run(args: argparse.Namespace) -> int:
    """Print the conicity table (or JSON with ``--json``); write the figures asked for."""
    from wheelset_mj.analysis.profile_geometry import equivalent_conicity, profile_setup

    checked_output(args, "plot", "--plot", default_name="conicity.png")
    checked_output(args, "map", "--map", default_name="conicity_map.png")
    if args.plot and args.map:
        distinct_targets({"--plot": args.plot, "--map": args.map})
    params = params_from_args(args)
    from wheelset_mj.commands.common import range_list

    amplitudes = range_list(args.amplitudes, parse_amplitudes)
    setup = profile_setup(params)
    result = equivalent_conicity(setup, amplitudes)
    support = params.support.kind.value
    if args.plot or args.map:
        from wheelset_mj.output.figures_profiles import conicity_figure, contact_map_figure

        if args.plot:
            conicity_figure({support: result}, args.plot)
        if args.map:
            contact_map_figure(result.table, setup, args.map)
    if args.json:
        print(dump_json(payload(result, support)))
        return 0
    print(f"equivalent conicity, {params.source}, support {support}")
    print(f"method: {METHOD}")
    print(f"{'amplitude [mm]':>16s}{'Klingel':>12s}{'harmonic':>12s}")
    for a, k, h in zip(
        result.amplitudes,
        result.equivalent_conicity,
        result.equivalent_conicity_harmonic,
        strict=True,
    ):
        print(f"{a * 1e3:16.3f}{k:12.4f}{h:12.4f}")
    return 0
