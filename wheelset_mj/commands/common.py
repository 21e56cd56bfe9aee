"""Options and helpers shared by every sub-command."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from wheelset_mj.config.params import REFERENCE_PARAMS, Params, load_params
from wheelset_mj.config.scenario import VALID_SUPPORTS


def common_parent_parser() -> argparse.ArgumentParser:
    """``--params``, ``--set`` and ``--support``, shared by every sub-command."""
    parent = argparse.ArgumentParser(add_help=False)
    parent.add_argument(
        "--params",
        metavar="FILE",
        default=str(REFERENCE_PARAMS),
        help="TOML parameter set (default: models/params/paper_dicone.toml)",
    )
    parent.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help="override one parameter, e.g. --set material.friction_coefficient=0.4 (repeatable)",
    )
    parent.add_argument(
        "--support",
        choices=VALID_SUPPORTS,
        default=None,
        help="support under the wheels (default: the parameter set's support.kind)",
    )
    return parent


def params_from_args(args: argparse.Namespace) -> Params:
    """Load the parameter set, apply ``--set`` overrides, then ``--support``."""
    params = load_params(args.params)
    if args.overrides:
        params = params.with_overrides(list(args.overrides))
    if args.support is not None:
        params = params.with_support(args.support)
    return params


def add_vehicle_arguments(p: argparse.ArgumentParser, vehicle_help: str = "") -> None:
    """``--vehicle wheelset|bogie|car|FILE`` (default wheelset: the single wheelset of
    ``--params``; otherwise a shipped vehicle or a vehicle file, ``wheelset_mj.vehicles``,
    whose wheelsets use ``--params``, default the vehicle's own set)."""
    p.add_argument(
        "--vehicle",
        default="wheelset",
        metavar="wheelset|bogie|car|FILE",
        help=vehicle_help
        or "wheelset (default), bogie (the Cooperrider bogie, models/vehicles/bogie.toml), car "
        "(a car body on two of those bogies, models/vehicles/car.toml) or a vehicle FILE "
        "(README, 'Vehicle files'); the wheelsets use --params, default the vehicle's own set",
    )


def vehicle_params_from_args(args: argparse.Namespace) -> tuple[Any, Params]:
    """The vehicle of ``--vehicle`` (``wheelset_mj.vehicles.data.load_vehicle``; None for the
    single wheelset, the default) and its wheelsets' parameter set: ``--params``, or the
    vehicle's own ``params`` when ``--params`` is the default; then ``--set`` and
    ``--support`` as ``params_from_args``."""
    from wheelset_mj.vehicles.data import load_vehicle

    if not is_general_vehicle(args):
        return None, params_from_args(args)
    vehicle = load_vehicle(args.vehicle)
    default = args.params in (None, str(REFERENCE_PARAMS))
    params = load_params(vehicle.params if default else args.params)
    if args.overrides:
        params = params.with_overrides(list(args.overrides))
    if args.support is not None:
        params = params.with_support(args.support)
    return vehicle, params


def is_general_vehicle(args: argparse.Namespace) -> bool:
    """``--vehicle`` names a vehicle of several bodies or a file (not the single wheelset)."""
    return getattr(args, "vehicle", "wheelset") != "wheelset"


def _json_safe(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    if hasattr(value, "item") and callable(value.item):
        return _json_safe(value.item())
    return value


def dump_json(payload: dict[str, Any]) -> str:
    """JSON text with non-finite floats as null and numpy scalars as plain numbers."""
    return json.dumps(_json_safe(payload), indent=2)


# ---- one interface for every command: names, units, defaults --------------------------------

PHYSICAL_OPTIONS: dict[str, str] = {
    "--speed": "speed",
    "--duration": "time",
    "--dt": "time",
    "--settle": "time",
    "--segment": "time",
    "--initial-lateral": "length",
    "--lateral": "length",
    "--longitudinal": "length",
    "--initial-yaw": "angle",
    "--yaw": "angle",
    "--normal-load": "force",
    "--axle-torque": "torque",
    "--vehicle-mass-per-axle": "mass",
    "--ramp-rate": "acceleration",
    "--radius": "length",
    "--cant": "length",
    "--cant-deficiency": "length",
}
"""Options that are physical quantities, by dimension: every command reads them through
``wheelset_mj.config.units.parse_quantity`` (``5mm``, ``20kN``, ``250km/h``; a plain number is
SI as before). ``apply_conventions`` puts the parser on every such option whose type is float."""

OPTION_LIMITS: dict[str, tuple[float, str, str]] = {
    "speed": (300.0, "m/s", "the wheel-on-rail record is 157 m/s; Simulation's MAX_SPEED"),
    "time": (1.0e5, "s", "about 28 h of simulated time; the scenario's MAX_DURATION"),
    "length": (1.0e5, "m", "100 km: no wheelset, rig or curve length is longer"),
    "angle": (math.pi, "rad", "half a turn: a value beyond is degrees given as radians"),
    "force": (1.0e7, "N", "1000 t on one wheel"),
    "torque": (1.0e6, "N m", "20 x a locomotive axle's ~5e4 N m"),
    "mass": (1.0e6, "kg", "a heavy freight axle carries ~3e4 kg"),
    "acceleration": (100.0, "m/s^2", "10 g"),
}
"""Largest magnitude of a physical option by dimension (value, SI unit, why): beyond it a value
is a typo or a unit slip, refused in one line by ``check_physical_options`` before anything is
computed; each command's own, tighter ranges (``option_bounds``, the scenario's) still apply."""


_BOUNDED_BY_COMMAND = frozenset({"--lateral", "--longitudinal", "--yaw"})
"""Options whose command gives a tighter range with its reason (``option_bounds.check_pose``)."""


def check_physical_options(args: argparse.Namespace) -> None:
    """Every parsed physical option (``PHYSICAL_OPTIONS``) finite and within ``OPTION_LIMITS``,
    else a one-line ``ScenarioError`` naming the option, its value and the limit."""
    from wheelset_mj.errors import ScenarioError

    for option, dimension in PHYSICAL_OPTIONS.items():
        value = getattr(args, option[2:].replace("-", "_"), None)
        if not isinstance(value, float):
            continue
        limit, unit, reason = OPTION_LIMITS[dimension]
        if not math.isfinite(value):
            raise ScenarioError(f"{option} must be a finite {dimension} [{unit}], got {value!r}")
        if abs(value) > limit and option not in _BOUNDED_BY_COMMAND:
            raise ScenarioError(
                f"{option} = {value:g} {unit} is out of range: beyond {limit:g} {unit} "
                f"({reason}); check the value and its unit"
            )


def _law(args: argparse.Namespace) -> str | None:
    return getattr(args, "creep_model", None) or getattr(args, "model", None)


INEFFECTIVE_OPTIONS: tuple[tuple[tuple[str, ...], str, Any, str], ...] = (
    (("spectrum", "export"), "--params", lambda a: True, "the numbers come from the run file"),
    (("spectrum", "export"), "--set", lambda a: True, "the numbers come from the run file"),
    (("spectrum", "export"), "--support", lambda a: True, "the run file holds its support"),
    (("tables",), "--support", lambda a: True, "every table shows both supports"),
    (
        ("bifurcation",),
        "--ramp-rate",
        lambda a: a.method != "ramp",
        "it sets the speed ramp of --method ramp",
    ),
    (
        ("patch", "creep-curve", "simulate"),
        "--polach-set",
        lambda a: _law(a) is not None and _law(a) != "polach",
        "it parameterises --creep-model polach",
    ),
    (
        ("simulate",),
        "--seed",
        lambda a: a.irregularity is None and a.scenario is None,
        "it draws the phases of --irregularity SPECTRUM:LEVEL",
    ),
    (
        ("simulate",),
        "--en14363-frequency",
        lambda a: a.stream,
        "it centres the EN 14363 band of the summary's indices; a --stream run has none",
    ),
    (
        ("compare",),
        "--recompute",
        is_general_vehicle,
        "it recomputes the track-vs-rollers report's kept studies; a vehicle's report keeps none",
    ),
)
"""(commands, option, has no effect given the parsed args?, what it is for): an option a user
gave that would change nothing is refused in one line (``refuse_ineffective_options``)."""


def refuse_ineffective_options(args: argparse.Namespace, words: list[str]) -> None:
    """A one-line ``ScenarioError`` for the first option of ``words`` (the command line) that
    has no effect on ``args.command`` (``INEFFECTIVE_OPTIONS``)."""
    from wheelset_mj.errors import ScenarioError

    given = {w.split("=", 1)[0] for w in words if w.startswith("--")}
    command = getattr(args, "command", None)
    for commands, option, ineffective, purpose in INEFFECTIVE_OPTIONS:
        if command in commands and option in given and ineffective(args):
            raise ScenarioError(f"{command} {option} has no effect here ({purpose}); drop it")


RENAMED_OPTIONS: dict[tuple[str, str], str] = {
    ("patch", "--model"): "--creep-model",
    ("creep-curve", "--model"): "--creep-model",
    ("stability", "--model"): "--linear-model",
}
"""(command, old option) -> new option: one name per concept (``--creep-model`` the creep law,
``--linear-model`` the stability model's type). The old names are deprecated aliases for one
release: ``rewrite_deprecated`` turns them into the new ones with a warning line."""


def quantity_type(dimension: str, option: str) -> Any:
    """An argparse ``type`` reading ``option`` as a quantity of ``dimension`` (SI result)."""
    from wheelset_mj.config.units import parse_quantity
    from wheelset_mj.errors import ScenarioError

    def parse(text: str) -> float:
        try:
            return float(text)  # a plain number: SI, checked by the command as before
        except ValueError:
            pass
        try:
            return parse_quantity(text, dimension, option)
        except ScenarioError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = dimension  # argparse names the type in its messages
    return parse


def _default_text(value: Any) -> str:
    if isinstance(value, list | tuple):
        return " ".join(str(v) for v in value)
    return str(value)


def apply_conventions(parser: argparse.ArgumentParser, command: str) -> None:
    """Hold ``command``'s parser to the shared conventions: the renamed options under their new
    names (``RENAMED_OPTIONS``), units on every physical option (``PHYSICAL_OPTIONS``), and
    every default shown in ``--help`` (appended where the help does not say it)."""
    for (name, old), new in RENAMED_OPTIONS.items():
        action = parser._option_string_actions.get(old) if name == command else None
        if action is None:
            continue
        del parser._option_string_actions[old]
        action.option_strings = [new if s == old else s for s in action.option_strings]
        parser._option_string_actions[new] = action
    for action in parser._actions:
        if not action.option_strings or action.help == argparse.SUPPRESS:
            continue
        if any(o in LIST_OPTIONS for o in action.option_strings) and not action.choices:
            if action.nargs == "+" and type(action) is argparse._StoreAction:
                action.__class__ = CommaList  # type: ignore[assignment]  # same fields, new call
            if LIST_HELP not in (action.help or ""):
                action.help = f"{(action.help or '').rstrip()} ({LIST_HELP})".lstrip()
        suffix_option = next((o for o in action.option_strings if o in OUTPUT_SUFFIXES), None)
        if suffix_option is not None and action.type is None:
            action.type = suffix_checked(suffix_option)
        dimension = next(
            (PHYSICAL_OPTIONS[s] for s in action.option_strings if s in PHYSICAL_OPTIONS), None
        )
        if dimension is not None and action.type is float and action.nargs is None:
            action.type = quantity_type(dimension, action.option_strings[0])
            if dimension != "speed":
                from wheelset_mj.config.units import QUANTITY_UNITS

                units = ", ".join(QUANTITY_UNITS[dimension])
                action.help = f"{(action.help or '').rstrip()}; units: {units}".lstrip("; ")
        default = action.default
        shown = default not in (None, False, [], argparse.SUPPRESS) and action.nargs != 0
        if shown and "default" not in (action.help or ""):
            text = (action.help or "").rstrip()
            action.help = f"{text} (default: {_default_text(default)})".lstrip()


def rewrite_deprecated(argv: list[str]) -> list[str]:
    """``argv`` with the deprecated option names of its command replaced by the new ones
    (``RENAMED_OPTIONS``), a warning line on stderr for each."""
    import sys

    command = next((a for a in argv if not a.startswith("-")), "")
    out = []
    for word in argv:
        name, eq, value = word.partition("=")
        new = RENAMED_OPTIONS.get((command, name))
        if new is not None:
            print(
                f"wheelset-mj: warning: {command} {name} is deprecated, use {new} (the old name "
                "goes in the next release)",
                file=sys.stderr,
            )
            word = new + eq + value
        out.append(word)
    return out


def add_force_argument(p: argparse.ArgumentParser) -> None:
    """``--force``: overwrite existing output files (refused without it)."""
    p.add_argument("--force", action="store_true", help="overwrite existing output files")


def checked_output(
    args: argparse.Namespace,
    attr: str,
    option: str,
    default_name: str | None = None,
    inputs: tuple[str, ...] = (),
    create_folder: bool = True,
) -> str | None:
    """The output file of option ``attr`` (``--plot``, ``--out``) checked before computing
    (``wheelset_mj.atomic.check_target``: a folder gets ``default_name`` inside it, an existing
    file needs ``--force``, an input is never overwritten); stored back in ``args``."""
    from wheelset_mj.atomic import check_target

    value = getattr(args, attr, None)
    if not value:
        return None
    force = bool(getattr(args, "force", False))
    target = str(
        check_target(
            value, option, force, default_name=default_name, inputs=inputs,
            create_folder=create_folder,
        )
    )  # fmt: skip
    setattr(args, attr, target)
    return target


# ---- one meaning of --out: a folder with the command's files named inside --------------------

OUTPUT_FILE_OPTIONS: dict[str, str] = {
    "--rrd": "a rerun recording (.rrd)",
    "--csv": "a table (.csv)",
    "--parquet": "a table (.parquet)",
    "--plot": "a figure (.png)",
    "--map": "a second figure (.png)",
    "--results": "results written as they are computed (.jsonl)",
    "--md": "a markdown document (.md)",
    "--toml": "a parameter set (.toml)",
}
"""The options that name ONE output file, by format; ``--out`` is always a folder."""


OUTPUT_SUFFIXES: dict[str, tuple[str, ...]] = {
    "--rrd": (".rrd",),
    "--csv": (".csv",),
    "--parquet": (".parquet", ".pq"),
    "--results": (".jsonl",),
    "--md": (".md",),
    "--toml": (".toml",),
    "--plot": (".png",),
    "--map": (".png",),
}
"""The suffix each single-file output option's format has (the first one is the usual)."""

FIGURE_SUFFIXES = (".png", ".jpg", ".jpeg", ".svg", ".pdf", ".eps", ".ps", ".tif", ".tiff",
                   ".webp")  # fmt: skip
"""Figures take their format from the suffix (``wheelset_mj.atomic.save_figure``); these are
the formats matplotlib writes, another suffix is written as PNG."""


def suffix_checked(option: str) -> Any:
    """An argparse ``type`` returning the path and warning in one line when its suffix does not
    match the format ``option`` writes (``OUTPUT_SUFFIXES``; a folder, no suffix, is left to
    the command)."""
    import sys
    from pathlib import Path

    expected = OUTPUT_SUFFIXES[option]

    def check(text: str) -> str:
        suffix = Path(text).suffix.lower()
        if not suffix or suffix in expected or Path(text).is_dir():
            return text
        if option in ("--plot", "--map"):
            if suffix in FIGURE_SUFFIXES:
                return text  # the figure is written in the format its suffix names
            what = "a PNG figure"
        else:
            what = f"{expected[0].lstrip('.').upper()}"
        print(
            f"wheelset-mj: warning: {option} {text}: the suffix is not {expected[0]}, but the "
            f"file is written as {what}",
            file=sys.stderr,
        )
        return text

    check.__name__ = "path"
    return check


def add_out_argument(p: argparse.ArgumentParser, files: dict[str, str], what: str = "") -> None:
    """``--out DIR``: the folder the command writes its files into, named ``files`` (option ->
    file name; a missing folder is created with a line saying so). Each file also has its own
    option (``OUTPUT_FILE_OPTIONS``), which wins over ``--out`` for that file."""
    names = ", ".join(files.values())
    p.add_argument(
        "--out",
        metavar="DIR",
        default=None,
        help=f"output folder: writes {names} inside it{what} (created if missing); one file "
        f"alone: {', '.join(sorted(files))}",
    )


def resolve_out(
    args: argparse.Namespace,
    command: str,
    files: dict[str, str],
    legacy: dict[str, str] | None = None,
) -> None:
    """Turn ``--out DIR`` into the file options of ``files`` (option -> name inside DIR) not
    given explicitly, creating DIR with a line on stderr when it is missing. ``legacy``:
    suffix -> option of the older meaning of ``--out`` (``.rrd`` -> ``--rrd``): such a value
    (not an existing folder) is taken as that option, with a deprecation line."""
    import sys
    from pathlib import Path

    out = getattr(args, "out", None)
    if not out:
        return
    path = Path(out)
    option = (legacy or {}).get(path.suffix.lower())
    if option is not None and not path.is_dir():
        print(
            f"wheelset-mj: warning: {command} --out {out} as a file is deprecated: --out is a "
            f"folder now; use {option} {out} (the old meaning goes in the next release)",
            file=sys.stderr,
        )
        attr = option.lstrip("-").replace("-", "_")
        if not getattr(args, attr, None):
            setattr(args, attr, out)
        args.out = None
        return
    if path.exists() and not path.is_dir():
        from wheelset_mj.errors import ScenarioError

        raise ScenarioError(
            f"--out {out}: is a file; --out names a folder (give a new or existing folder, or "
            f"one file with {', '.join(sorted(files))})"
        )
    if not path.exists():
        path.mkdir(parents=True)
        print(f"wheelset-mj: created folder {out}", file=sys.stderr)
    for opt, name in files.items():
        attr = opt.lstrip("-").replace("-", "_")
        if not getattr(args, attr, None):
            setattr(args, attr, str(path / name))


# ---- one list syntax: comma-separated values and LO:HI:STEP ranges --------------------------

LIST_OPTIONS: tuple[str, ...] = (
    "--speeds",
    "--amplitudes",
    "--range",
    "--creepages",
    "--roller-radii",
    "--inertia-factors",
    "--loop-gains",
    "--drive",
    "--entities",
    "--entity",
    "--column",
)
"""Every list-valued option. One syntax for all: items separated by commas, each a value or,
for numbers, a ``LO:HI:STEP`` range (HI included), e.g. ``--speeds 50:100:10,105,110`` or
``--column lateral,yaw``. The older space-separated ``--column lateral yaw`` still works for
one release, with a deprecation line."""

LIST_HELP = "comma-separated; numbers also as LO:HI:STEP ranges"


def parse_number_list(
    text: str,
    one_range: Any,
    one_value: Any,
) -> Any:
    """The values of a list option (``LIST_OPTIONS``): ``text`` split at commas, each item a
    ``LO:HI:STEP`` range read by ``one_range`` (an array) or one value read by ``one_value``;
    one range alone is ``one_range``'s grid as it is, several items are sorted and merged."""
    import numpy as np

    items = [item.strip() for item in str(text).split(",") if item.strip()]
    if len(items) == 1 and ":" in items[0]:
        return one_range(items[0])
    if not items:
        return one_range(str(text))  # the range parser's own one-line error
    parts = [
        np.asarray(one_range(i), dtype=float) if ":" in i else np.array([one_value(i)], float)
        for i in items
    ]
    return np.unique(np.concatenate(parts))


class CommaList(argparse.Action):
    """``nargs="+"`` of names taking the comma syntax (``--column lateral,yaw``); several
    space-separated words (the older syntax) are taken with a deprecation line."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        import sys

        words = [values] if isinstance(values, str) else list(values)
        if len(words) > 1:
            print(
                f"wheelset-mj: warning: {option_string} {' '.join(words)}: space-separated "
                f"lists are deprecated, use {option_string} {','.join(words)} (the old syntax "
                "goes in the next release)",
                file=sys.stderr,
            )
        items = [item.strip() for word in words for item in word.split(",") if item.strip()]
        setattr(namespace, self.dest, items)


def range_list(text: str, one_range: Any) -> Any:
    """``parse_number_list`` where a single value ``v`` is ``one_range("v:v:1")`` (the range
    parser's own checks on it)."""
    return parse_number_list(text, one_range, lambda v: float(one_range(f"{v}:{v}:1")[0]))


def speed_list(text: str, option: str = "--speeds") -> Any:
    """Speeds [m/s] of a list option: ``180:300:10km/h``, ``50,60,70``, ``50:100:10,105km/h``
    (``wheelset_mj.config.units.parse_speed_range`` and ``parse_speed``)."""
    from wheelset_mj.config.units import parse_speed, parse_speed_range

    return parse_number_list(
        text, lambda t: parse_speed_range(t, option), lambda t: parse_speed(t, option)
    )
