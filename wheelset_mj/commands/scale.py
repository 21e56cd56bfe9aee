"""``wheelset-mj scale``: write a parameter set scaled for a 1:PHI rig under a scaling strategy,
with a header saying which similarities hold and which do not (in numbers)."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from wheelset_mj.atomic import write_text
from wheelset_mj.commands.common import (
    add_force_argument,
    add_out_argument,
    checked_output,
    dump_json,
    params_from_args,
    resolve_out,
)
from wheelset_mj.config.scenario import VALID_KINEMATICS
from wheelset_mj.errors import ScenarioError

SCALE_FILES = {"--toml": "scaled.toml"}


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``scale`` sub-command."""
    p = sub.add_parser(
        "scale",
        parents=[parent],
        help="scale a parameter set for a scaled rig (DLR, MMU, INRETS strategies)",
    )
    p.add_argument(
        "--factor",
        required=True,
        metavar="PHI",
        help="linear scale full / rig, e.g. 5 for a 1:5 rig (1/PHI scales back)",
    )
    p.add_argument(
        "--strategy",
        default="dlr",
        metavar="NAME",
        help="scaling strategy: dlr, mmu or inrets (models/scaling/strategies.toml; default dlr)",
    )
    add_out_argument(p, SCALE_FILES, " (with its scaled profile files beside it)")
    p.add_argument("--toml", metavar="FILE.toml", default=None, help="write the scaled set here")
    p.add_argument(
        "--kinematics",
        choices=VALID_KINEMATICS,
        default="exact",
        help="kinematics of the critical-speed similarity check (default exact, as in every "
        "command)",
    )
    p.add_argument("--json", action="store_true", help="print the similarity report as JSON")
    add_force_argument(p)
    p.set_defaults(handler=run)


def _beside(profile: str, toml: Path) -> str:
    """``profile`` (a file written into ``toml``'s folder) named relative to that folder, as
    ``load_params`` resolves a ``[profiles]`` path against the file that names it."""
    return Path(os.path.relpath(Path(profile).resolve(), toml.parent.resolve())).as_posix()


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    return repr(float(value))


def scaled_params_toml(header: list[str], raw: dict[str, dict[str, Any]]) -> str:
    """TOML text (loadable by ``load_params``) with ``header`` as comment lines."""
    lines = [f"# {line}" if line else "#" for line in header]
    for section, values in raw.items():
        lines.append("")
        lines.append(f"[{section}]")
        for key, value in values.items():
            lines.append(f"{key} = {_toml_value(value)}")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    """Scale, check, write the file (if ``--out``) and print a summary or JSON."""
    resolve_out(args, "scale", SCALE_FILES, legacy={".toml": "--toml"})
    checked_output(args, "toml", "--toml", inputs=(args.params,))
    from wheelset_mj.analysis.scaling.prediction import compare_scaled_rig
    from wheelset_mj.analysis.scaling.strategies import parse_phi, scale_params, strategy_by_name

    phi = parse_phi(args.factor)
    strategy = strategy_by_name(args.strategy)
    params = params_from_args(args)
    if params.profiles is not None and not args.toml:
        raise ScenarioError(
            "scale: a set with [profiles] needs --toml FILE.toml or --out DIR (its scaled wheel "
            "and rail profiles are written beside it)"
        )
    comparison = compare_scaled_rig(params, phi, strategy, args.kinematics)
    report = comparison.similarity
    rig = report.rig.with_support(params.support.kind)
    header = report.header_lines()
    header.append(
        f"Critical-speed check: {args.kinematics} kinematics, both sets on rollers "
        "(closed-form linear model)."
    )
    if params.profiles is not None:
        out = Path(args.toml)
        rig = scale_params(params, phi, strategy, out.parent, out.stem).with_support(
            params.support.kind
        )
        assert rig.profiles is not None
        wheel, rail = (
            _beside(p, out) for p in (rig.profiles.wheel_profile, rig.profiles.rail_profile)
        )
        header.append(
            f"Profiles: wheel and rail profiles divided by phi^l = "
            f"{strategy.factor('length', phi):.6g} in y and z, written to "
            f"{wheel} and {rail} (beside this file); the checks above "
            "use the dicone sections, not the profiles."
        )
    header.append("Scaled from: " + str(params.source))
    raw = rig.to_dict()
    if params.profiles is not None:  # named relative to the file: the folder can be moved
        raw["profiles"]["wheel_profile"], raw["profiles"]["rail_profile"] = wheel, rail
    text = scaled_params_toml(header, raw)
    if args.toml:
        write_text(args.toml, text, "--toml")
    if args.json:
        payload = report.to_dict()
        payload["params"] = raw
        payload["comparison"] = comparison.to_dict()
        payload["out"] = args.toml
        print(dump_json(payload))
        return 0
    violated = ", ".join(q.value for q in report.violated) or "none"
    target = f" -> {args.toml}" if args.toml else " (no --toml or --out: nothing written)"
    print(f"scaled by phi = {phi:g} under {strategy.key}{target}; violated: {violated}")
    return 0
