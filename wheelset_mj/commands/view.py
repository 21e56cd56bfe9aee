"""``wheelset-mj view``: MuJoCo's interactive viewer on a scene with the contact active (the
single wheelset, or any vehicle with ``--vehicle``).

The viewer steps the model itself; the native contact component (installed as MuJoCo's passive
callback) adds the wheel-support forces, so the wheelset rolls and hunts in the window as in
``simulate``. Needs a display; ``--no-window`` builds the scene, steps it and prints a summary
instead (what the viewer would run).
"""

from __future__ import annotations

import argparse
import os
from typing import TYPE_CHECKING, Any

from wheelset_mj.commands.common import (
    add_vehicle_arguments,
    dump_json,
    vehicle_params_from_args,
)
from wheelset_mj.errors import ScenarioError

if TYPE_CHECKING:
    from wheelset_mj.sim.simulation import Simulation


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``view`` sub-command."""
    p = sub.add_parser(
        "view", parents=[parent], help="open MuJoCo's viewer on a scene with the contact active"
    )
    p.add_argument("--speed", type=float, default=30.0, help="V [m/s] (default 30)")
    p.add_argument("--initial-lateral", type=float, default=1e-3, help="v0 [m] (default 0.001)")
    from wheelset_mj.config.scenario import VALID_CREEP_MODELS, VALID_KINEMATICS

    p.add_argument(
        "--creep-model", choices=VALID_CREEP_MODELS, default="linear", help="creep-force law"
    )
    p.add_argument(
        "--kinematics", choices=VALID_KINEMATICS, default="exact", help="contact kinematics"
    )
    p.add_argument(
        "--no-window",
        action="store_true",
        help="build and step the scene 0.1 s without a window; print a JSON summary",
    )
    add_vehicle_arguments(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Open the viewer (blocking until it is closed), or step headless with ``--no-window``."""
    import numpy as np

    from contact_plugin import WheelOut
    from wheelset_mj.sim.simulation import Simulation

    vehicle, params = vehicle_params_from_args(args)
    sim = Simulation(
        params, speed=args.speed, creep_model=args.creep_model, kinematics=args.kinematics,
        vehicle=vehicle,
    )  # fmt: skip
    sim.reset(initial_lateral=args.initial_lateral)
    if args.no_window:
        sim.step(max(1, round(0.1 / sim.dt)))
        records = sim.wheel_records
        print(
            dump_json(
                {
                    "vehicle": sim.vehicle_name,
                    "support": params.support.kind.value,
                    "time": float(sim.data.time),
                    "lateral": _leading_lateral(sim),
                    "normal_force": np.asarray(records[:, WheelOut.N]).tolist(),
                }
            )
        )
        return 0
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise ScenarioError(
            "view needs a display (DISPLAY is not set); use --no-window, or `simulate --rrd "
            "RUN.rrd` and open the recording in the rerun viewer"
        )
    import mujoco.viewer

    mujoco.viewer.launch(sim.model, sim.data)
    return 0


def _leading_lateral(sim: Simulation) -> float:
    """The (leading) wheelset's lateral displacement in the track frame [m]."""
    if sim.fleet is None:
        return float(sim.data.qpos[1])
    built = sim.fleet.built
    row = built.body_names.index(built.wheelsets[0].name)
    return float(sim.fleet.poses(sim.data)[row, 1])
