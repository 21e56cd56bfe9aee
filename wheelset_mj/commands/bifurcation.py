"""``wheelset-mj bifurcation``: limit cycles against speed, the nonlinear critical speed.

``--method sweep`` (default): two runs per speed (small and large initial lateral
disturbance), mapped over ``--jobs`` local processes or a dask.distributed ``--scheduler``;
``--method ramp``: one run with the speed lowered from HI to LO at ``--ramp-rate``.
``--compare-supports`` analyses track AND rollers and draws both on one figure (the JSON is
then ``{"track": {...}, "rollers": {...}}``). ``--out DIR`` writes the bifurcation diagram
``DIR/bifurcation_<support>_<kinematics>_<creep>_<method>.png`` (``..._track_vs_rollers_...``
with ``--compare-supports``).

``--vehicle bogie|car|FILE``: the same sweep of any vehicle (``RunSpec.vehicle``): the leading
wheelset displaced, its absolute lateral displacement classified; the linear critical speed is
the any-model linearisation of the same model, creep law and kinematics (hunting band
``stability.VEHICLE_BAND``), and the JSON says where a flange limit cycle coexists with the
stable centred state below it (``subcritical_speeds``, ``hard_loss_of_stability``). The
diagram is ``DIR/bifurcation_<vehicle>_<support>_...``; ``--method ramp`` ramps the vehicle
(the leading wheelset's lateral displacement measured), ``--threads`` steps its runs as
``mujoco.batch.Batch`` groups, as for the single wheelset.

Sweeps survive: every finished run is written as it completes to a results file (JSON lines,
``--results FILE``; default ``<stem>.jsonl`` beside the diagram in ``--out``, else in the current
folder); ``--resume`` continues from it, running only the runs it lacks (the JSON is then that of
an uninterrupted sweep). A run whose worker died is retried once, then kept as failed while the
sweep goes on (the command then exits with code 5 and one line counting them). Ctrl-C stops at
once, keeps the finished runs and exits with code 130 and one line
saying how to resume. Outputs are checked (writable) before the computation starts.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import tempfile
from pathlib import Path
from typing import Any

from contact_plugin import CreepModel
from wheelset_mj.commands.common import (
    add_vehicle_arguments,
    dump_json,
    vehicle_params_from_args,
)
from wheelset_mj.config.scenario import VALID_INTEGRATORS, VALID_KINEMATICS
from wheelset_mj.errors import ScenarioError
from wheelset_mj.sim import signals


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``bifurcation`` sub-command."""
    p = sub.add_parser(
        "bifurcation",
        parents=[parent],
        help="nonlinear hunting: bifurcation diagram and nonlinear critical speed",
        description="Limit-cycle amplitude against speed (small and large initial disturbance, "
        "or a ramp-down run), the nonlinear critical speed, and the linear one for reference.",
    )
    p.add_argument(
        "--kinematics",
        choices=VALID_KINEMATICS,
        default="exact",
        help="contact kinematics (default: exact)",
    )
    p.add_argument(
        "--creep-model",
        choices=[m.value for m in CreepModel],
        default="fastsim",
        help="creep law (default: fastsim)",
    )
    p.add_argument(
        "--integrator",
        choices=VALID_INTEGRATORS,
        default="implicitfast",
        help="MuJoCo's integrator of the sweep's runs (default: implicitfast; rk4 removes the "
        "O(dt) bias that puts the simulated critical speed 0.4-0.6 %% above the linear one, at "
        "about 1.6 x the cost)",
    )
    p.add_argument(
        "--speeds",
        required=True,
        metavar="LO:HI:STEP",
        help="speed grid, m/s or with a unit: 80:130:5 (m/s), 290km/h:470km/h:10km/h or "
        "290:470:10km/h",
    )
    p.add_argument(
        "--method",
        choices=["sweep", "ramp"],
        default="sweep",
        help="speed sweep with two disturbances, or one ramp-down run (default sweep)",
    )
    p.add_argument(
        "--duration",
        type=float,
        default=8.0,
        help="simulated time per sweep run [s] (default 8; the first half settles)",
    )
    p.add_argument(
        "--ramp-rate",
        type=float,
        default=5.0 / 3.6,
        help="ramp-down rate [m/s^2] (default 1.389 = 5 km/h per s)",
    )
    p.add_argument("--no-flange", action="store_true", help="switch flange contact off")
    p.add_argument(
        "--jobs", type=int, default=None, help="local worker processes (default: every core)"
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="dask.distributed scheduler, e.g. tcp://127.0.0.1:8786; needs the "
        "'distributed' package",
    )
    p.add_argument(
        "--threads",
        type=int,
        default=None,
        help="run every simulation in this process as mujoco.batch.Batch groups on N threads",
    )
    p.add_argument(
        "--compare-supports",
        action="store_true",
        help="analyse track and rollers, one figure (ignores --support)",
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        default=None,
        help="output folder: writes the diagram bifurcation_<...>.png and, with --method sweep, "
        "the results <...>.jsonl inside it (created if missing); one file alone: --plot, "
        "--results",
    )
    p.add_argument("--plot", metavar="FILE.png", default=None, help="write the diagram here")
    p.add_argument(
        "--results",
        metavar="FILE",
        default=None,
        help="results file of the sweep (JSON lines, one finished run a line; default "
        "<stem>.jsonl in --out, else in the current folder)",
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="continue the sweep of an existing results file (runs only what it lacks)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="overwrite an existing results file (start the sweep afresh)",
    )
    p.add_argument("--json", action="store_true", help="print the result as JSON (SI)")
    add_vehicle_arguments(p)
    p.set_defaults(handler=run)


EXIT_INTERRUPTED = 130  # Ctrl-C (128 + the signal): the finished runs are kept in the results file
EXIT_RUNS_FAILED = 5  # as simulate's "failed": some runs failed twice (the others are kept)


def run(args: argparse.Namespace) -> int:
    """Run the analysis; print a summary per support or the JSON payload."""
    from wheelset_mj.analysis.hunting.bifurcation import ResultsFile, SweepInterrupted, analyse
    from wheelset_mj.analysis.hunting.parallel import check_scheduler_address
    from wheelset_mj.analysis.profile_hunting import LINEAR_METHOD, analyse_profiles
    from wheelset_mj.commands.common import speed_list
    from wheelset_mj.output.figures import plot_bifurcation

    speeds = speed_list(args.speeds)
    if args.jobs is not None and args.jobs < 1:
        raise ScenarioError(f"--jobs must be >= 1, got {args.jobs}")
    if args.threads is not None and args.threads < 1:
        raise ScenarioError(f"--threads must be >= 1, got {args.threads}")
    if args.duration <= 0.0:
        raise ScenarioError(f"--duration must be > 0 [s], got {args.duration:g}")
    if args.resume and args.force:
        raise ScenarioError("--resume and --force exclude each other: keep one")
    vehicle, params = vehicle_params_from_args(args)
    profiles = params.profiles is not None  # real profiles: analysis.profile_hunting
    if profiles and args.no_flange:
        raise ScenarioError(
            f"--no-flange does not apply to a [profiles] parameter set ({params.source}): its "
            "flange contact comes from the profiles; drop it"
        )
    kinematics = "profiles" if profiles else args.kinematics
    supports = ["track", "rollers"] if args.compare_supports else [params.support.kind.value]
    which = "track_vs_rollers" if args.compare_supports else supports[0]
    stem = f"bifurcation_{which}_{kinematics}_{args.creep_model}_{args.method}"
    if vehicle is not None:
        stem = f"bifurcation_{vehicle.name}_{stem.removeprefix('bifurcation_')}"
    plot_path = None
    if args.plot:
        plot_path = _writable_file(Path(args.plot), "--plot")
    elif args.out:
        plot_path = _writable_file(Path(args.out) / f"{stem}.png", "--out")
    if args.scheduler is not None:
        check_scheduler_address(args.scheduler)
    results: ResultsFile | None = None
    if args.method == "sweep":
        default = Path(args.out) if args.out else Path.cwd()
        path = Path(args.results) if args.results else default / f"{stem}.jsonl"
        if args.force:
            _remove(path)
        results = ResultsFile.open(path, resume=args.resume)
    elif args.resume or args.results:
        raise ScenarioError("--resume and --results apply to --method sweep only: drop them")
    progress = _progress_bar() if sys.stderr.isatty() and not args.json else None
    total = 2 * len(speeds) * len(supports)
    kept = 0
    results_list = []
    common: dict[str, Any] = {
        "method": args.method,
        "creep_model": args.creep_model,
        "jobs": args.jobs,
        "scheduler": args.scheduler,
        "threads": args.threads,
        "duration": args.duration,
        "integrator": args.integrator,
        "rate": args.ramp_rate,
        "progress": progress,
        "results": results,
    }
    with results if results is not None else contextlib.nullcontext():
        for s in supports:
            try:
                if profiles:
                    result = analyse_profiles(params.with_support(s), speeds.tolist(), **common)
                else:
                    extra = {} if vehicle is None else _vehicle_options(
                        vehicle, params.with_support(s), args, speeds.tolist()
                    )  # fmt: skip
                    result = analyse(
                        params.with_support(s),
                        speeds.tolist(),
                        kinematics=args.kinematics,
                        flange=not args.no_flange,
                        **common,
                        **extra,
                    )
            except SweepInterrupted as exc:
                if results is None:
                    raise
                kept += exc.finished
                print(
                    f"wheelset-mj: bifurcation interrupted: {kept} of {total} runs kept in "
                    f"{results.path}; run the same command with --resume to finish the other "
                    f"{total - kept}",
                    file=sys.stderr,
                )
                return 128 + (signals.consume() or EXIT_INTERRUPTED - 128)
            kept += 2 * len(speeds) - result.failed_runs
            results_list.append(result)
    failed = sum(r.failed_runs for r in results_list)
    if failed:
        retry = (
            "run the same command with --resume to retry them"
            if results is not None
            else "fix the cause and run again"
        )
        print(
            f"wheelset-mj: error: {failed} of {total} runs failed twice (their message is in "
            f"the JSON); {retry}",
            file=sys.stderr,
        )
    code = EXIT_RUNS_FAILED if failed else 0
    if plot_path is not None:
        option = "--plot" if args.plot else "--out"
        _plot(plot_bifurcation, results_list, plot_path, results, option)
    payloads = [r.to_dict() for r in results_list]
    for d in payloads:  # how the linear critical speed was found
        if vehicle is not None:  # the any-model linearisation with the runs' law
            d["linear_method"], d["linear_creep_law"] = "any-model", args.creep_model
            continue
        d["linear_method"] = LINEAR_METHOD if profiles else "full-order"
        d["linear_creep_law"] = "linear"  # always Kalker's linear law
    if args.json:
        payload: dict[str, Any] = (
            {r["support"]: r for r in payloads} if args.compare_supports else payloads[0]
        )
        if plot_path is not None:
            payload["plot"] = str(plot_path)
        if results is not None:
            payload["results"] = str(results.path)
        print(dump_json(payload))
        return code
    for d in payloads:
        nonlinear = _speed(d["nonlinear_critical_speed"], d["nonlinear_reason"])
        if d["nonlinear_critical_bracket"] is not None:
            lo, hi = d["nonlinear_critical_bracket"]
            est = d["nonlinear_critical_estimate"]
            nonlinear = (
                f"in ({lo:g}, {hi:g}] m/s (({lo * 3.6:.4g}, {hi * 3.6:.4g}] km/h), estimate "
                f"{est:.4g} m/s ({est * 3.6:.4g} km/h) +- {0.5 * (hi - lo):.4g} m/s "
                f"({1.8 * (hi - lo):.4g} km/h, half the grid step)"
            )
        linear = _speed(d["linear_critical_speed"], d["linear_reason"])
        law = "Kalker's linear law" if vehicle is None else f"any-model, {d['creep_model']}"
        hard = ""
        if vehicle is not None:
            at = ", ".join(f"{v:g}" for v in d["subcritical_speeds"])
            hard = "; loss of stability: " + (
                f"hard (flange limit cycle below the linear critical speed at {at} m/s)"
                if at
                else "no coexisting limit cycle below the linear critical speed in the grid"
            )
        print(
            f"{d['vehicle'] + ', ' if vehicle is not None else ''}{d['support']}, "
            f"{d['kinematics']} kinematics, {d['creep_model']}, {d['method']}: "
            f"nonlinear critical speed {nonlinear}; linear {linear} ({law}){hard}"
        )
    if plot_path is not None:
        print(f"diagram: {plot_path}")
    if results is not None:
        print(f"results: {results.path}")
    return code


def _vehicle_options(
    vehicle: Any, params: Any, args: argparse.Namespace, speeds: list[float]
) -> dict[str, Any]:
    """``analyse``'s vehicle options: the vehicle and its any-model linear critical speed on
    the sweep's grid (same creep law and kinematics; ``stability.VEHICLE_BAND``)."""
    from wheelset_mj.analysis.stability.any_model import critical_speed
    from wheelset_mj.analysis.stability.rig_vs_track import linear_factory
    from wheelset_mj.commands.stability import VEHICLE_BAND

    grid = sorted({float(v) for v in speeds})
    linear: tuple[float | None, str] = (None, "fewer than two grid speeds")
    if len(grid) >= 2:
        factory = linear_factory(params, vehicle, args.kinematics, args.creep_model)
        crit = critical_speed(factory, grid, band=VEHICLE_BAND)
        linear = (crit.speed, crit.reason)
    return {"vehicle": vehicle, "linear": linear}


def _plot(plot: Any, results_list: list[Any], path: Path, results: Any, option: str) -> None:
    """The diagram; a disk that refuses it (full, gone) is one line naming ``option`` and the
    file, and saying that a sweep's finished runs are kept in its results file and
    ``--resume`` draws it without running them again."""
    from wheelset_mj.atomic import OutputError

    try:
        plot(results_list, str(path))
    except OutputError as exc:
        text = f"{option} {str(exc).removeprefix('--plot ')}"
        if results is not None:
            text += (
                f"; every run is kept in {results.path}: free space and run the same command "
                "with --resume to draw it without running them again"
            )
        raise OutputError(text) from None


def _writable_file(path: Path, option: str) -> Path:
    """``path`` once its folder exists and takes a new file (checked by writing one), and the
    file itself, if it exists, can be replaced; ``ScenarioError`` naming ``option`` otherwise."""
    try:
        if not path.parent.exists():
            path.parent.mkdir(parents=True)
            print(f"wheelset-mj: created folder {path.parent} for {option}", file=sys.stderr)
        with tempfile.NamedTemporaryFile(dir=path.parent, prefix=".write-check-"):
            pass
        if path.is_dir():
            raise IsADirectoryError(21, "is a folder")
        if path.exists():
            with path.open("ab"):
                pass
    except OSError as exc:
        raise ScenarioError(
            f"{option} {path.parent if option == '--out' else path}: cannot write there "
            f"({exc.strerror or exc}); choose a writable folder"
        ) from None
    return path


def _remove(path: Path) -> None:
    try:
        path.unlink(missing_ok=True)
    except OSError as exc:
        raise ScenarioError(
            f"--force: cannot remove the results file {path} ({exc.strerror or exc})"
        ) from None


def _speed(value: float | None, reason: str) -> str:
    return reason if value is None else f"{value:.2f} m/s ({value * 3.6:.1f} km/h)"


def _progress_bar() -> Any:
    from tqdm import tqdm

    bar: dict[str, Any] = {}

    def update(done: int, total: int) -> None:
        if "bar" not in bar:
            bar["bar"] = tqdm(total=total, unit="run", file=sys.stderr)
        bar["bar"].n = done
        bar["bar"].refresh()
        if done >= total:
            bar.pop("bar").close()

    return update
