"""``wheelset-mj params``: print the resolved parameter set (after --set and --support)."""

from __future__ import annotations

import argparse
from typing import Any

from wheelset_mj.commands.common import dump_json, params_from_args


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``params`` sub-command."""
    p = sub.add_parser("params", parents=[parent], help="show the resolved parameter set")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Print the parameter set as JSON, with the derived normal load per wheel."""
    params = params_from_args(args)
    payload: dict[str, Any] = params.to_dict()
    payload["derived"] = {
        "normal_load_per_wheel": params.normal_load_per_wheel,
        "support_radius": params.support_radius,
        "yaw_stiffness": params.suspension.yaw_stiffness,
    }
    print(dump_json(payload))
    return 0
