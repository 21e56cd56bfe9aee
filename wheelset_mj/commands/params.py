"""``wheelset-mj params``: print the resolved parameter set (after --set and --support), or with
``--list`` the shipped parameter sets, scenarios and vehicles, each with its one-line summary
(the first comment line of its file)."""

from __future__ import annotations

import argparse
from typing import Any

from wheelset_mj.commands.common import dump_json, params_from_args


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``params`` sub-command."""
    p = sub.add_parser("params", parents=[parent], help="show the resolved parameter set")
    p.add_argument(
        "--list",
        action="store_true",
        help="list the shipped parameter sets (--params NAME), scenarios (simulate NAME) and "
        "vehicles (--vehicle NAME) instead",
    )
    p.add_argument("--json", action="store_true", help="with --list: print the lists as JSON")
    p.set_defaults(handler=run)


def shipped() -> dict[str, dict[str, str]]:
    """Every shipped parameter set, scenario and vehicle by name, with its summary."""
    from wheelset_mj.config.files import (
        data_path,
        first_comment,
        scenario_path,
        shipped_params_names,
        shipped_scenario_names,
    )

    vehicles = sorted(p.stem for p in data_path("vehicles").glob("*.toml"))
    return {
        "params": {
            n: first_comment(data_path("params", f"{n}.toml")) for n in shipped_params_names()
        },
        "scenarios": {n: first_comment(scenario_path(n)) for n in shipped_scenario_names()},
        "vehicles": {n: first_comment(data_path("vehicles", f"{n}.toml")) for n in vehicles},
    }


def run(args: argparse.Namespace) -> int:
    """Print the parameter set as JSON, with the derived normal load per wheel (or the lists)."""
    if args.list:
        lists = shipped()
        if args.json:
            print(dump_json(lists))
            return 0
        heads = {
            "params": "parameter sets (--params NAME)",
            "scenarios": "scenarios (simulate NAME)",
            "vehicles": "vehicles (--vehicle NAME)",
        }
        for kind, names in lists.items():
            print(f"{heads[kind]}:")
            for name, text in names.items():
                print(f"  {name:<22} {text}")
        return 0
    params = params_from_args(args)
    payload: dict[str, Any] = params.to_dict()
    payload["derived"] = {
        "normal_load_per_wheel": params.normal_load_per_wheel,
        "support_radius": params.support_radius,
        "yaw_stiffness": params.suspension.yaw_stiffness,
    }
    print(dump_json(payload))
    return 0
