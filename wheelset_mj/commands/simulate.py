"""``wheelset-mj simulate``: run a scenario in MuJoCo and summarise it (optionally CSV, .rrd)."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from contact_plugin import POLACH_SET_NAMES
from wheelset_mj.atomic import distinct_targets
from wheelset_mj.commands.common import dump_json
from wheelset_mj.commands.exit_codes import EXIT_CODES_HELP
from wheelset_mj.config.params import load_params
from wheelset_mj.config.scenario import (
    VALID_CREEP_MODELS,
    VALID_INTEGRATORS,
    VALID_KINEMATICS,
    Scenario,
    load_scenario,
    validate_scenario,
)
from wheelset_mj.config.units import parse_speed
from wheelset_mj.errors import ScenarioError
from wheelset_mj.sim import signals
from wheelset_mj.sim.status import RunStatus

if TYPE_CHECKING:
    import numpy as np

EXIT_CODES = {
    RunStatus.COMPLETED: 0,
    RunStatus.DIVERGED: 3,
    RunStatus.DERAILED: 4,
    RunStatus.FAILED: 5,
    RunStatus.SLIDING: 6,  # a wheel in gross sliding (axle or roller torque beyond adhesion)
    RunStatus.INTERRUPTED: 130,  # 128 + signal: 130 SIGINT (and stop()), 143 SIGTERM, 129 SIGHUP
}


SIMULATE_FILES = {"--rrd": "run.rrd", "--csv": "run.csv"}  # --out DIR: the files inside it


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``simulate`` sub-command."""
    p = sub.add_parser(
        "simulate",
        parents=[parent],
        help="simulate the wheelset or any vehicle in MuJoCo (track or rollers)",
        description="Simulate a scenario; flags override the scenario file's keys.",
        epilog=EXIT_CODES_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "scenario",
        nargs="?",
        help="a scenario TOML file or a shipped scenario's name (wheelset-mj params --list)",
    )
    p.add_argument("--speed", type=_speed_arg, help="V: m/s or with a unit (30, 30m/s, 250km/h)")
    p.add_argument("--duration", type=float, help="simulated time [s]")
    p.add_argument("--initial-lateral", type=float, help="v(0) [m]")
    p.add_argument("--initial-yaw", type=float, help="psi(0) [rad]")
    p.add_argument("--creep-model", choices=VALID_CREEP_MODELS)
    p.add_argument(
        "--polach-set",
        choices=sorted(POLACH_SET_NAMES),
        default="dry",
        help="Polach 2005 parameter set k_A, k_S, A, B with --creep-model polach (default: dry)",
    )
    p.add_argument("--kinematics", choices=VALID_KINEMATICS)
    p.add_argument("--dt", type=float, help="time step [s] (default: a safe fraction of the limit)")
    p.add_argument(
        "--integrator",
        choices=VALID_INTEGRATORS,
        help="MuJoCo's integrator (default: implicitfast; rk4 removes the O(dt) bias of growth "
        "rates near the critical speed at about 1.6 x the cost)",
    )
    p.add_argument("--no-flange", action="store_true", help="switch flange contact off")
    from wheelset_mj.commands.common import add_out_argument

    add_out_argument(p, SIMULATE_FILES)
    p.add_argument("--rrd", metavar="RUN.rrd", help="write a rerun recording")
    p.add_argument(
        "--serve",
        action="store_true",
        help="also serve the rerun web viewer on 127.0.0.1 (needs --out); Ctrl-C ends it",
    )
    p.add_argument(
        "--csv", metavar="RUN.csv", help="write the time series as CSV (streamed as the run goes)"
    )
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.add_argument(
        "--stream",
        action="store_true",
        help="keep only the last samples in memory (flat memory however long the run; needs "
        "--csv, --rrd or --out, which get every sample; the summary is of the last samples)",
    )
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument(
        "--vehicle-mass-per-axle",
        type=float,
        metavar="KG",
        help="track only: the speed follows M dV/dt = sum of the wheels' longitudinal contact "
        "forces, M [kg] per axle (default: speed prescribed)",
    )
    p.add_argument(
        "--axle-torque",
        type=float,
        metavar="NM",
        help="torque on every wheelset's axle about +y [N m] (> 0 traction, < 0 braking)",
    )
    p.add_argument(
        "--irregularity",
        metavar="FILE|SPECTRUM:LEVEL",
        help="irregular track: a measured CSV (distance and the four channels) or a spectrum "
        "(german:low|high, fra:1..6) synthesised with --seed; on a rig the rollers play it back",
    )
    p.add_argument("--seed", type=int, help="the spectrum's random phases (default 0)")
    p.add_argument(
        "--en14363-frequency",
        type=float,
        metavar="HZ",
        help="centre f0 [Hz] of EN 14363's sum Y band (f0 +- 2 Hz); default: the linear "
        "model's least-damped hunting mode on an excited run (irregularity, out-of-roundness) "
        "while it is damped, else the lateral displacement's spectral peak (near that mode "
        "where it grows)",
    )
    p.add_argument(
        "--roller-harmonic",
        action="append",
        type=_harmonic_arg,
        metavar="ORDER:AMPLITUDE[:PHASE]",
        help="an out-of-round roller: radius harmonic (amplitude [m], phase [rad]); repeatable",
    )
    p.add_argument(
        "--wheel-harmonic",
        action="append",
        type=_harmonic_arg,
        metavar="ORDER:AMPLITUDE[:PHASE]",
        help="an out-of-round (polygonal) wheel: radius harmonic; repeatable",
    )
    p.add_argument(
        "--wheel-flat",
        type=_flat_arg,
        metavar="LENGTH:DEPTH",
        help="a flat on every wheel [m]",
    )
    p.add_argument(
        "--roller-roundness",
        metavar="FILE",
        help="measured roundness of every roller: CSV 'angle [deg],radius_deviation [um]'",
    )
    p.add_argument(
        "--wheel-roundness", metavar="FILE", help="measured roundness of every wheel (CSV)"
    )
    from wheelset_mj.commands.common import add_vehicle_arguments

    add_vehicle_arguments(p)
    p.set_defaults(handler=run)


def resolve_scenario(args: argparse.Namespace) -> Scenario:
    """The scenario file (or defaults) with the command-line flags applied."""
    base = load_scenario(args.scenario) if args.scenario else validate_scenario(Scenario())
    outputs = dict(base.outputs)
    if args.rrd:
        outputs["rrd"] = args.rrd
    if args.csv:
        outputs["csv"] = args.csv
    return base.with_updates(
        support=args.support,
        speed=args.speed,
        duration=args.duration,
        initial_lateral=args.initial_lateral,
        initial_yaw=args.initial_yaw,
        creep_model=args.creep_model,
        kinematics=args.kinematics,
        dt=args.dt,
        integrator=args.integrator,
        flange=False if args.no_flange else None,
        outputs=outputs,
        irregularity=args.irregularity,
        seed=args.seed,
        roller_harmonics=None if not args.roller_harmonic else tuple(args.roller_harmonic),
        wheel_harmonics=None if not args.wheel_harmonic else tuple(args.wheel_harmonic),
        wheel_flat=args.wheel_flat,
        roller_roundness=args.roller_roundness,
        wheel_roundness=args.wheel_roundness,
    )


def _irregularity(scenario: Scenario) -> Any:
    """The scenario's track irregularity (``wheelset_mj.track.source``), None without one."""
    if scenario.irregularity is None:
        return None
    from wheelset_mj.track.source import irregularity_from_text

    reach = scenario.irregularity_start + scenario.run.speed * scenario.run.duration
    return irregularity_from_text(scenario.irregularity, scenario.seed, reach)


def _roundness(scenario: Scenario) -> Any:
    """The scenario's out-of-roundness (``wheelset_mj.track.roundness``), None without one."""
    files = (scenario.roller_roundness, scenario.wheel_roundness)
    if not (scenario.roller_harmonics or scenario.wheel_harmonics or scenario.wheel_flat) and (
        files == (None, None)
    ):
        return None
    from wheelset_mj.track.roundness import OutOfRoundness, RadiusHarmonic
    from wheelset_mj.track.roundness_file import read_roundness_csv

    roller, wheel = (None if f is None else read_roundness_csv(f) for f in files)
    return OutOfRoundness(
        roller=tuple(RadiusHarmonic(*h) for h in scenario.roller_harmonics),
        wheel=tuple(RadiusHarmonic(*h) for h in scenario.wheel_harmonics),
        flat=scenario.wheel_flat,
        roller_profile=roller,
        wheel_profile=wheel,
    )


def _numbers(text: str, option: str, counts: tuple[int, ...]) -> list[float]:
    parts = text.split(":")
    try:
        values = [float(x) for x in parts]
    except ValueError:
        values = []
    if len(values) not in counts:
        raise argparse.ArgumentTypeError(f"{option} takes {text!r}: give numbers as in --help")
    return values


def _harmonic_arg(text: str) -> tuple[int, float, float]:
    """ORDER:AMPLITUDE[:PHASE] of ``--roller-harmonic`` / ``--wheel-harmonic``."""
    values = _numbers(text, "a radius harmonic", (2, 3))
    if not values[0].is_integer() or values[0] < 1:
        raise argparse.ArgumentTypeError(f"a radius harmonic's order must be >= 1, got {text!r}")
    return (int(values[0]), values[1], values[2] if len(values) == 3 else 0.0)


def _flat_arg(text: str) -> tuple[float, float]:
    """LENGTH:DEPTH of ``--wheel-flat``."""
    values = _numbers(text, "--wheel-flat", (2,))
    return (values[0], values[1])


def _speed_arg(text: str) -> float:
    """``--speed`` through ``parse_speed``, its one-line error as argparse's."""
    try:
        return parse_speed(text, "--speed")
    except ScenarioError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _frequency_summary(time: np.ndarray, lateral: np.ndarray) -> dict[str, Any]:
    """``dominant_frequency`` [Hz] with the method that found it (``signals.run_frequency``:
    a damped-sine fit, a limit cycle, or the spectral peak) and the fitted growth rate [1/s]."""
    from wheelset_mj.analysis.signals import run_frequency

    found = run_frequency(time, lateral)
    return {
        "dominant_frequency": found.frequency,
        "frequency_method": found.method,
        "growth_rate": found.growth_rate,
    }


def _indices_summary(
    sim: Any, result: Any, params: Any, flange: bool, user_f0: float | None = None
) -> dict[str, Any]:
    """The railway indices of the run (``wheelset_mj.analysis.indices.summary_indices``: Y/Q,
    sum Y, Nadal, Prud'homme, EN 14363, T-gamma) from its per-wheel records, the same keys for
    every vehicle: ``vehicle`` (its name), ``wheelsets`` (per wheelset its indices,
    ``lateral_amplitude`` and ``normal_force_mean``) and the leading wheelset's indices at the
    top; only ``vehicle`` when the run kept only its last samples (``--stream``).

    With profile contacts the wheel record's force is the sum over the wheel's contacts (flange
    contact included: no flange spring), so Y, Q, sum Y and Y/Q are exact; its creepages are the
    dominant contact's, so ``t_gamma_mean`` is the summed creep force times the dominant
    contact's creepage (exact while each wheel has one contact), and ``t_gamma_method`` says so.

    EN 14363's band centre: ``user_f0`` [Hz] (``--en14363-frequency``), else the rule of
    ``analysis.en14363_band`` (on an excited run the linear model's hunting mode at the run's
    speed and support, built only then).
    """
    import numpy as np

    from wheelset_mj.analysis.en14363_band import simulation_rule
    from wheelset_mj.analysis.indices import summary_indices, wheelset_indices
    from wheelset_mj.sim.samples import SampleBuffers
    from wheelset_mj.sim.vehicle_series import VehicleSamples

    n = result.time.size
    if sim.fleet is not None:
        if n < 2 or not isinstance(sim.samples, VehicleSamples) or sim.samples.ring:
            return {"vehicle": result.vehicle}
        record = np.asarray(sim.samples.wheels[:n])
        per_ws = {w.name: w.params for w in sim.fleet.built.wheelsets}
        rule = simulation_rule(sim, user_f0)
        wheelsets = wheelset_indices(result, record, per_ws, flange, rule)
        lead = dict(wheelsets[result.wheelsets[0]])  # the leading wheelset's, at the top
        for key in ("lateral_amplitude", "normal_force_mean"):
            lead.pop(key)
        return {**lead, "vehicle": result.vehicle, "wheelsets": wheelsets}
    if n < 2 or not isinstance(sim.samples, SampleBuffers):
        return {"vehicle": "wheelset"}
    record = np.asarray(sim.samples.wheels[:n])
    rule = simulation_rule(sim, user_f0)
    if params.profiles is None:
        out = summary_indices(result, params, record=record, flange=flange, rule=rule)
    else:
        out = summary_indices(result, params, record=record, flange=False, rule=rule)
        out["t_gamma_method"] = "summed creep force x dominant contact's creepage"
    tail = slice(int(0.8 * n), n)
    entry = {
        **out,
        "lateral_amplitude": float(np.max(np.abs(result.lateral[tail]))),
        "normal_force_mean": [float(np.mean(result.wheels["normal_force"][:, j])) for j in (0, 1)],
    }
    return {**out, "vehicle": "wheelset", "wheelsets": {"wheelset": entry}}


def _floor_observer(sim: Any, params: Any) -> Any:
    """The car-body floor's point accelerations (``analysis.ride_comfort.floor_points``), or
    None for a vehicle without a car body."""
    from wheelset_mj.analysis.ride_comfort import floor_points
    from wheelset_mj.sim.accelerations import PointAccelerations
    from wheelset_mj.vehicles.data import VehicleData

    vehicle = sim.vehicle_data if isinstance(sim.vehicle_data, VehicleData) else None
    points = floor_points(vehicle, params.wheelset.rolling_radius)
    return PointAccelerations(points) if points else None


def _comfort(sim: Any, floor: Any) -> dict[str, Any]:
    """``comfort`` (EN 12299's N_MV and Sperling's Wz per floor point) and ``comfort_reason``
    (why there is none: no car body), ``analysis.ride_comfort``."""
    from wheelset_mj.analysis.ride_comfort import comfort_summary, no_body_reason
    from wheelset_mj.vehicles.data import VehicleData

    if floor is None:
        vehicle = sim.vehicle_data if isinstance(sim.vehicle_data, VehicleData) else None
        if sim.vehicle_data is not None and vehicle is None:
            reason = "a user's MuJoCo model names no car body: no EN 12299 / Sperling indices"
        else:
            reason = no_body_reason(vehicle)
        return {"comfort": None, "comfort_reason": reason}
    if floor.time.size < 2:
        return {"comfort": None, "comfort_reason": "the run kept fewer than two samples"}
    return {
        "comfort": comfort_summary(floor.points, floor.time, floor.series),
        "comfort_reason": None,
    }


def summary(result: Any, paths: dict[str, str]) -> dict[str, Any]:
    """The JSON summary of a run (SI units). ``samples``: samples the run kept (written to the
    outputs); ``samples_in_summary``: those the statistics use (fewer with ``--stream``)."""
    import numpy as np

    n = result.time.size
    tail = slice(int(0.8 * n), n) if n else slice(0, 0)
    lateral = result.lateral
    return {
        "status": result.status.value,
        "message": result.message,
        "support": result.support,
        "speed": result.speed,
        "creep_model": result.creep_model,
        "kinematics": result.kinematics,
        "dt": result.dt,
        "duration": result.duration,
        "steps": result.steps,
        "wall_time": result.wall_time,
        "steps_per_second": result.steps / result.wall_time if result.wall_time > 0 else None,
        "real_time_factor": result.duration / result.wall_time if result.wall_time > 0 else None,
        "normal_force_mean": [
            float(np.mean(result.wheels["normal_force"][:, j]))
            for j in range(result.wheels["normal_force"].shape[1])
        ],
        "lateral_amplitude": float(np.max(np.abs(lateral[tail]))) if n else None,
        **_frequency_summary(result.time, lateral),
        "samples": int(result.metadata.get("kept_samples", n)),
        "samples_in_summary": n,
        "paths": paths,
        **roller_summary(result.metadata),
        **vehicle_summary(result.metadata),
    }


def versioned(payload: dict[str, Any], result: Any, params: Any) -> dict[str, Any]:
    """``payload`` under its schema name (``wheelset_mj.output.json_schema``), with the unit of
    every key, the parameter set's name and content hash, and the ``wheels`` block (per wheel
    label its mean normal force [N])."""
    import numpy as np

    from wheelset_mj.output.json_schema import SIMULATE_SCHEMA, SIMULATE_UNITS, params_provenance

    normal = result.wheels["normal_force"]
    wheels = {
        label: {"normal_force_mean": float(np.mean(normal[:, k])) if normal.size else None}
        for k, label in enumerate(result.wheel_labels)
    }
    return {
        "schema": SIMULATE_SCHEMA,
        **payload,
        "params": params_provenance(params),
        "wheels": wheels,
        "units": dict(SIMULATE_UNITS),
    }


def vehicle_summary(metadata: dict[str, Any]) -> dict[str, float]:
    """With ``--vehicle-mass-per-axle``: ``vehicle_speed_start`` / ``_end`` [m/s] and
    ``vehicle_impulse`` [N s] (sum of the wheels' longitudinal contact forces x dt over the
    samples summarised); empty elsewhere."""
    import numpy as np

    impulse = metadata.get("vehicle_impulse")
    speeds = metadata.get("speed")
    if impulse is None or speeds is None or np.size(speeds) == 0:
        return {}
    return {
        "vehicle_speed_start": float(speeds[0]),
        "vehicle_speed_end": float(speeds[-1]),
        "vehicle_impulse": float(impulse[-1] - impulse[0]),
    }


def _check_axle_torque(torque: float, params: Any, creep_model: Any) -> None:
    """A torque beyond the adhesion limit 2 mu N r0 (both wheels, static load) with the linear
    law, which has no friction limit (its creep force would carry any torque), is refused:
    the run would neither slide nor say so. A saturating law slides (status "sliding")."""
    if not math.isfinite(torque):
        raise ScenarioError(f"--axle-torque must be a finite torque [N m], got {torque!r}")
    law = getattr(creep_model, "value", creep_model)
    limit = (
        2.0
        * params.material.friction_coefficient
        * params.normal_load_per_wheel
        * params.wheelset.rolling_radius
    )
    if law == "linear" and abs(torque) > limit:
        raise ScenarioError(
            f"--axle-torque {torque:g} N m is beyond the adhesion limit 2 mu N r0 = "
            f"{limit:.4g} N m, and the linear creep law has no friction limit (it would carry "
            "it without sliding); use a saturating law (--creep-model saturated, fastsim, "
            f"polach, ...) to see the wheels slide, or a torque within {limit:.4g} N m"
        )


def _set_axle_torque(sim: Any, torque: float) -> None:
    """Every axle motor's torque [N m] (``Simulation.axle_motors``: one per wheelset), held
    for the whole run."""
    if not math.isfinite(torque):
        raise ScenarioError(f"--axle-torque must be a finite torque [N m], got {torque!r}")
    for index in sim.axle_motors:
        sim.data.ctrl[index] = float(torque)


def roller_summary(metadata: dict[str, Any]) -> dict[str, float]:
    """On a driven rig: ``roller_speed_min`` / ``_max`` [rad/s] (about +y, both rollers, all
    samples) and ``roller_torque_rms`` [N m] (all motors); empty elsewhere."""
    import numpy as np

    speeds = metadata.get("roller_speed")
    if speeds is None or np.size(speeds) == 0:
        return {}
    torques = np.asarray(metadata.get("roller_torque", np.zeros(0)))
    return {
        "roller_speed_min": float(np.min(speeds)),
        "roller_speed_max": float(np.max(speeds)),
        "roller_torque_rms": float(np.sqrt(np.mean(torques**2))) if torques.size else 0.0,
    }


def exit_code(status: RunStatus, stop_signal: int | None = None) -> int:
    """The process exit code of a run that ended with ``status`` (``EXIT_CODES_HELP``)."""
    if status is RunStatus.INTERRUPTED and stop_signal is not None:
        return 128 + int(stop_signal)
    return EXIT_CODES[status]


def check_output_path(path: Path, option: str, force: bool) -> Path:
    """Refuse an output that exists (without ``--force``), is a folder, or cannot be created;
    probe it by creating it (and its folder, with a line on stderr saying so), removing the
    probe if the file was new."""
    if path.is_dir():
        raise ScenarioError(f"{option} {path}: is a folder; pass a file path")
    existed = path.exists()
    if existed and not force:
        raise ScenarioError(f"{option} {path}: the file exists; pass --force to overwrite it")
    try:
        if not path.parent.exists():
            path.parent.mkdir(parents=True)
            print(f"wheelset-mj: created folder {path.parent} for {option}", file=sys.stderr)
        with open(path, "ab"):
            pass
    except OSError as exc:
        raise ScenarioError(
            f"{option} {path}: cannot write ({exc.strerror or exc}); pass a writable path"
        ) from None
    if not existed:
        path.unlink(missing_ok=True)
    return path


def run(args: argparse.Namespace) -> int:
    """Run the scenario, write the requested outputs as it goes, print the summary; the exit
    code says how the run ended (``EXIT_CODES_HELP``)."""

    if args.scenario and getattr(args, "vehicle", "wheelset") == "wheelset":
        scenario_vehicle = load_scenario(args.scenario).vehicle  # --vehicle wins over the file
        if scenario_vehicle is not None:
            args.vehicle = scenario_vehicle
    return _run(args)


def _run(args: argparse.Namespace) -> int:
    from contact_plugin import POLACH_SETS
    from wheelset_mj.commands.common import (
        is_general_vehicle,
        resolve_out,
        vehicle_params_from_args,
    )
    from wheelset_mj.output.csv_stream import CsvStream
    from wheelset_mj.sim.simulation import Simulation

    resolve_out(args, "simulate", SIMULATE_FILES, legacy={".rrd": "--rrd"})
    scenario = resolve_scenario(args)
    if args.serve and "rrd" not in scenario.outputs:
        raise ScenarioError("--serve needs a recording: add --rrd RUN.rrd or --out DIR")
    if args.stream and not scenario.outputs:
        raise ScenarioError(
            "--stream keeps only the last samples: add --csv RUN.csv, --rrd RUN.rrd or --out DIR"
        )
    options = {"rrd": "--rrd", "csv": "--csv"}
    distinct_targets({options[kind]: path for kind, path in scenario.outputs.items()})
    targets = {
        kind: check_output_path(Path(path), options[kind], args.force)
        for kind, path in scenario.outputs.items()
    }
    vehicle = None
    if is_general_vehicle(args):
        vehicle, params = vehicle_params_from_args(args)
        if scenario.params is not None:
            params = load_params(scenario.params)
    else:
        params = load_params(scenario.params or args.params)
    overrides = list(scenario.set) + ([] if vehicle is not None else list(args.overrides))
    if overrides:
        params = params.with_overrides(overrides)
    if scenario.support is not None:
        params = params.with_support(scenario.support)
    run = scenario.run  # the one run configuration, from the file and the flags
    user_f0 = None
    from_flag = args.en14363_frequency is not None  # the flag wins over the file's key
    f0 = args.en14363_frequency if from_flag else scenario.en14363_frequency
    if f0 is not None:
        from wheelset_mj.analysis.en14363_band import FREQUENCY_OPTION, check_user_frequency

        source = FREQUENCY_OPTION if from_flag else "scenario key 'en14363_frequency'"
        user_f0 = check_user_frequency(f0, run.sample_rate, source)
    if args.axle_torque is not None:
        _check_axle_torque(args.axle_torque, params, run.creep_model)
    motion = _curve_motion(params, scenario, vehicle is not None)
    sim = Simulation.from_config(
        params,
        run,
        axle_motor=args.axle_torque is not None,
        vehicle_mass=args.vehicle_mass_per_axle,
        polach=POLACH_SETS[args.polach_set],
        vehicle=vehicle,
        irregularity=_irregularity(scenario),
        irregularity_start=scenario.irregularity_start,
        roundness=_roundness(scenario),
        support_motion=motion,
    )
    if args.axle_torque is not None:
        _set_axle_torque(sim, args.axle_torque)
    observers: list[Any] = []
    paths = {kind: str(path) for kind, path in targets.items()}
    recorder = None
    csv_stream = None
    try:
        if "csv" in targets:
            csv_stream = CsvStream(targets["csv"], layout=sim.series_layout)
            try:
                csv_stream.open()
            except OSError as exc:
                raise ScenarioError(
                    f"--csv {targets['csv']}: cannot write ({exc.strerror or exc})"
                ) from None
            observers.append(csv_stream)
        if "rrd" in targets:
            recorder = _recorder(sim, targets["rrd"], args.serve)
            observers.append(recorder)
        if scenario.curve:
            observers.append(_curve_observer(sim, scenario.curve))
        floor = _floor_observer(sim, params)
        if floor is not None:
            observers.append(floor)
        progress, close_progress = _progress_bar(run.duration)
        try:
            result = sim.run_config(
                run,
                observers=tuple(observers),
                progress=progress,
                keep_samples=not args.stream,
            )
        finally:
            close_progress()
        payload = versioned(summary(result, paths), result, params)
        payload.update(_indices_summary(sim, result, params, run.flange, user_f0))
        payload.update(_comfort(sim, floor))
        if args.json:
            print(dump_json(payload))
        else:
            _print_summary(payload)
        if result.status is RunStatus.FAILED:
            print(f"wheelset-mj: error: {result.message}", file=sys.stderr)
        elif recorder is not None and args.serve and sim.stop_signal is None:
            try:  # a stop request from here on ends the serving, not the (completed) run
                print(
                    f"serving the rerun web viewer at {recorder.viewer_url} (Ctrl-C to stop)",
                    file=sys.stderr,
                    flush=True,
                )
                recorder.wait_for_viewer()
            except KeyboardInterrupt:
                signals.consume()  # it ended the serving, as asked
    finally:
        if csv_stream is not None:
            csv_stream.close()
        if recorder is not None:
            recorder.close()
    return exit_code(result.status, sim.stop_signal)


def _curve_motion(params: Any, scenario: Scenario, vehicle: bool) -> Any:
    """The support-frame motion of the scenario's ``[curve]`` (``wheelset_mj.sim.curve.
    alignment_motion``): on track the local track under each wheelset, on rollers a vehicle's
    roller pairs placed as that track in time; None without one or for the single wheelset on
    rollers (its emulation: roller speeds and lateral force only)."""
    from wheelset_mj.config.params import SupportKind
    from wheelset_mj.sim.curve import alignment_motion
    from wheelset_mj.track.alignment import alignment_from_table

    rig = params.support.kind is SupportKind.ROLLERS
    if not scenario.curve or (rig and not vehicle):
        return None
    start = float(scenario.curve.get("start_distance", 0.0))
    track = alignment_from_table(scenario.curve)
    return alignment_motion(track, scenario.run.speed, start, rig=rig)


def _curve_observer(sim: Any, table: dict[str, Any]) -> Any:
    """The scenario's ``[curve]`` as a run observer (``wheelset_mj.sim.curve``): on track the
    curve, on rollers the rig's emulation of it."""
    from wheelset_mj.config.params import SupportKind
    from wheelset_mj.sim.curve import AlignmentObserver
    from wheelset_mj.track.alignment import alignment_from_table, check_transition

    alignment = alignment_from_table(table)
    transition = float(table.get("transition", 0.0))
    if sim.fleet is not None and transition > 0.0:
        xs = [w.origin[0] for w in sim.fleet.built.wheelsets]
        check_transition(transition, max(xs) - min(xs))
    rig = sim.params.support.kind is SupportKind.ROLLERS
    start = float(table.get("start_distance", 0.0))
    return AlignmentObserver(alignment, "rig" if rig else "track", start)


def _recorder(sim: Any, path: Path, serve: bool) -> Any:
    """The recording observer: the single wheelset's ``Recorder``, or for a vehicle of
    several bodies ``VehicleRecorder`` (every body, roller pair and wheel)."""
    if sim.fleet is None:
        from wheelset_mj.output.recorder.recorder import Recorder

        return Recorder(path, serve=serve)
    from wheelset_mj.output.recorder.vehicle import VehicleRecorder

    return VehicleRecorder(path, serve=serve)


def _progress_bar(duration: float) -> tuple[Any, Any]:
    if not sys.stderr.isatty():
        return None, lambda: None
    from tqdm import tqdm

    bar = tqdm(total=100, desc="simulate", unit="%", leave=False, file=sys.stderr)

    def update(fraction: float) -> None:
        bar.n = round(100 * fraction)
        bar.set_postfix_str(f"t = {fraction * duration:.2f} s")
        bar.refresh()

    return update, bar.close


def _print_summary(payload: dict[str, Any]) -> None:
    rows = [
        ("status", payload["status"]),
        (
            "support / creep law / kinematics",
            f"{payload['support']} / {payload['creep_model']} / {payload['kinematics']}",
        ),
        ("speed", f"{payload['speed']:g} m/s"),
        (
            "simulated",
            f"{payload['duration']:.3f} s in {payload['steps']} steps of {payload['dt']:g} s",
        ),
        (
            "wall time",
            f"{payload['wall_time']:.2f} s ({payload['steps_per_second'] or 0:,.0f} steps/s)",
        ),
        ("normal force mean [N]", ", ".join(f"{x:.1f}" for x in payload["normal_force_mean"])),
        ("lateral amplitude (last 20 %)", f"{payload['lateral_amplitude']:.3e} m"),
        ("dominant frequency", f"{payload['dominant_frequency'] or float('nan'):.3f} Hz"),
    ]
    if "vehicle_speed_end" in payload:
        rows.append(
            (
                "vehicle speed (M dV/dt = sum Fx)",
                f"{payload['vehicle_speed_start']:g} -> {payload['vehicle_speed_end']:.6g} m/s",
            )
        )
    for key, value in rows:
        print(f"{key:>34}: {value}")
    for kind, path in payload["paths"].items():
        print(f"{'wrote ' + kind:>34}: {path}")
    if payload["status"] != "completed":
        print(f"{'note':>34}: {payload['message']}")
