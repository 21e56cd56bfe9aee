"""Scenario files: one TOML table describing a simulation run.

A scenario holds what a run needs beyond the parameter set (all keys optional)::

    params = "models/params/paper_dicone.toml"   # parameter set (relative to the scenario file)
    vehicle = "car"                               # "wheelset" | "bogie" | "car" | a vehicle
                                                  # file (*.toml, relative to the scenario)
    set = ["load.extra_axle_load=107910"]         # parameter overrides, as --set
    support = "rollers"                           # "track" | "rollers"
    speed = 30.0                                  # V [m/s], > 0
    duration = 5.0                                # [s], > 0
    initial_lateral = 0.0005                      # v(0) [m]
    initial_yaw = 0.0                             # psi(0) [rad]
    creep_model = "linear"                        # "linear" | "fastsim" | "saturated"
    kinematics = "exact"                          # "exact" | "paper"
    dt = 0.0005                                   # time step [s]; omitted: a safe default
    integrator = "implicitfast"                   # MuJoCo's: "implicitfast" | "rk4" | ...
    sample_rate = 1000.0                          # samples per second kept in the Result [Hz]
    flange = true                                 # flange contact on/off
    fastsim_grid = [20, 20]                       # FASTSIM elements (x, y)
    irregularity = "german:low"                   # track irregularity: a spectrum KIND:LEVEL
                                                  # (german:low|high, fra:1..6) or a measured
                                                  # CSV (relative to the scenario file)
    seed = 0                                      # the spectrum's random phases (>= 0)
    irregularity_start = 0.0                      # track distance of x = 0 at t = 0 [m]
    roller_harmonics = [[6, 2e-6, 0.0]]           # rollers' radius harmonics: order,
                                                  # amplitude [m], phase [rad] (a rig)
    wheel_harmonics = [[3, 1e-5, 0.0]]            # wheels' radius harmonics (polygons)
    wheel_flat = [0.04, 2e-4]                     # a wheel flat: length, depth [m]
    roller_roundness = "rollers.csv"              # measured roundness (angle, radius_deviation;
    wheel_roundness = "wheels.csv"                # relative to the scenario file)
    en14363_frequency = 1.7                       # EN 14363's band centre f0 [Hz], > 0; as
                                                  # simulate --en14363-frequency (which wins)
    [outputs]
    rrd = "run.rrd"                               # recording (relative to the working directory)
    csv = "run.csv"
    [curve]                                       # a curve along the run (docs/CURVES.md):
    radius = 600.0                                # R [m]
    cant = 0.1                                    # h [m], 0..0.2
    curve_length = 100.0                          # constant-radius length [m]
    transition = 60.0                             # each clothoid with its cant ramp [m]
    tangent = 20.0                                # straight before and after [m]
    hand = "left"                                 # "left" | "right"
    reverse = false                               # true: a reverse curve
    start_distance = 0.0                          # where along it the run starts [m]

An unknown key is a ``ScenarioError`` that names it and lists the valid ones.

Confined outputs: a scenario FILE's ``[outputs]`` are relative paths without ``..`` that stay
inside the working directory once resolved (a symbolic link out of it is refused too); an
absolute path or ``..`` is refused with a message saying to pass it on the command line
(``--csv``, ``--out``), which may write anywhere. Existing files are not overwritten without
``--force`` (``wheelset_mj.commands.simulate.check_output_path``).

Bounds (``validate_scenario``): ``duration`` <= ``MAX_DURATION`` and ``sample_rate`` <=
``MAX_SAMPLE_RATE``; the kept samples (duration x sample_rate) must fit the memory budget of
``wheelset_mj.sim.simulation.MEMORY_BUDGET`` (1 GiB, 680 B per sample) unless the run streams.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from contact_plugin import CreepModel, GeometryModel, SupportKind
from wheelset_mj.config.params import read_toml_file
from wheelset_mj.config.run import RunConfig
from wheelset_mj.errors import ScenarioError

# The CLI's choices, from the Enums (a new law or kinematics appears in every command at once);
# vermeulen-johnson is the Cooperrider benchmark's linearisation law, not a simulation's.
VALID_CREEP_MODELS = tuple(m.value for m in CreepModel if m is not CreepModel.VERMEULEN_JOHNSON)
VALID_KINEMATICS = tuple(g.value for g in GeometryModel)
VALID_SUPPORTS = tuple(k.value for k in SupportKind)
# MuJoCo's integrators by name: wheelset_mj.sim.timestep.Integrator's values (a test holds them
# equal; the config layer does not import the simulation's)
VALID_INTEGRATORS = ("implicitfast", "euler", "implicit", "rk4")
MAX_DURATION = 1.0e5  # [s] about 28 h of simulated time: far beyond any hunting study
MAX_SAMPLE_RATE = 1.0e6  # [Hz] beyond this samples are finer than any stable time step
MAX_INITIAL_LATERAL = 0.05  # [m] |v(0)|: beyond the flange and the contact's range
MAX_INITIAL_YAW = 0.1  # [rad] |psi(0)|: beyond this the small-yaw contact search fails


# the scenario keys of the run itself: fields of the RunConfig a scenario holds
RUN_KEYS = (
    "speed", "duration", "initial_lateral", "initial_yaw", "creep_model", "kinematics", "dt",
    "sample_rate", "flange", "fastsim_grid", "integrator",
)  # fmt: skip
DEFAULT_SPEED = 30.0  # [m/s] of a scenario that names none


@dataclass(frozen=True)
class Scenario:
    """A validated scenario (see the module docstring for the meaning and units of each key):
    what surrounds the run (parameter set, vehicle, overrides, support, outputs) and the run
    configuration it holds (``run``: the ``RUN_KEYS``)."""

    params: str | None = None
    vehicle: str | None = None
    set: tuple[str, ...] = ()
    support: str | None = None
    run: RunConfig = field(default_factory=lambda: RunConfig(speed=DEFAULT_SPEED))
    outputs: dict[str, str] = field(default_factory=dict)
    irregularity: str | None = None
    seed: int = 0
    irregularity_start: float = 0.0
    roller_harmonics: tuple[tuple[int, float, float], ...] = ()
    wheel_harmonics: tuple[tuple[int, float, float], ...] = ()
    wheel_flat: tuple[float, float] | None = None
    roller_roundness: str | None = None
    wheel_roundness: str | None = None
    curve: dict[str, Any] = field(default_factory=dict)
    en14363_frequency: float | None = None

    def with_updates(self, **changes: Any) -> Scenario:
        """A copy with the non-None ``changes`` applied and validated (CLI flags; a key of
        ``RUN_KEYS`` changes the run configuration)."""
        kept = {k: v for k, v in changes.items() if v is not None}
        run = {k: v for k, v in kept.items() if k in RUN_KEYS}
        rest = {k: v for k, v in kept.items() if k not in RUN_KEYS}
        return validate_scenario(replace(self, run=replace(self.run, **run), **rest))


_KEYS = tuple(f.name for f in fields(Scenario) if f.name != "run") + RUN_KEYS
_OUTPUT_KEYS = ("rrd", "csv")
CURVE_KEYS = (
    "radius", "cant", "curve_length", "transition", "tangent", "hand", "reverse",
    "start_distance",
)  # fmt: skip


def _curve_table(table: Any) -> dict[str, Any]:
    """The ``[curve]`` table checked for its keys and types (the geometry's own limits are
    checked where the alignment is built, ``wheelset_mj.track.alignment``)."""
    if not isinstance(table, dict):
        raise ScenarioError("scenario key 'curve' must be a table (see the module docstring)")
    out: dict[str, Any] = {}
    for key, value in table.items():
        if key not in CURVE_KEYS:
            raise ScenarioError(
                f"unknown scenario key 'curve.{key}'; valid keys in [curve]: "
                f"{', '.join(CURVE_KEYS)}"
            )
        if key == "hand":
            out[key] = _choice("curve.hand", value, ("left", "right"))
        elif key == "reverse":
            if not isinstance(value, bool):
                raise ScenarioError(
                    f"scenario key 'curve.reverse' must be true or false, got {value!r}"
                )
            out[key] = value
        else:
            out[key] = _number(f"curve.{key}", value, positive=key in ("radius", "curve_length"))
    if table and "radius" not in out:
        raise ScenarioError("scenario key 'curve.radius' is missing; give the curve's radius [m]")
    return out


def _number(name: str, value: Any, *, positive: bool = False, magnitude: float = math.inf) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ScenarioError(f"scenario key '{name}' must be a number, got {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise ScenarioError(f"scenario key '{name}' must be finite, got {value!r}")
    if positive and number <= 0.0:
        raise ScenarioError(f"scenario key '{name}' must be > 0, got {number:g}")
    if abs(number) > magnitude:
        raise ScenarioError(
            f"scenario key '{name}' = {number:g} is out of range: |{name}| <= {magnitude:g}"
        )
    return number


def confined_output(key: str, value: Any, cwd: Path | None = None) -> str:
    """A scenario file's output path, refused if absolute, through ``..`` or resolving outside
    ``cwd`` (default the working directory); pass such a path on the command line instead."""
    text = str(value)
    path = Path(text)
    flag = "--out" if key == "rrd" else "--csv"
    if not text or path.is_absolute() or ".." in path.parts:
        raise ScenarioError(
            f"scenario key 'outputs.{key}' = {text!r}: a scenario file may only write inside "
            f"the working directory (a relative path without '..'); pass {flag} PATH instead"
        )
    root = (cwd or Path.cwd()).resolve()
    resolved = (root / path).resolve()
    if not resolved.is_relative_to(root):
        raise ScenarioError(
            f"scenario key 'outputs.{key}' = {text!r} resolves to {resolved}, outside the "
            f"working directory; pass {flag} PATH instead"
        )
    return text


def _choice(name: str, value: Any, valid: tuple[str, ...]) -> str:
    if value not in valid:
        raise ScenarioError(f"scenario key '{name}' = {value!r} is not one of: {', '.join(valid)}")
    return str(value)


def validate_scenario(s: Scenario) -> Scenario:
    """Check every field's type and range; return the normalised scenario."""
    r = s.run
    grid = tuple(r.fastsim_grid)
    if len(grid) != 2 or not all(isinstance(g, int) and not isinstance(g, bool) for g in grid):
        raise ScenarioError(f"scenario key 'fastsim_grid' must be two integers, got {grid!r}")
    if not all(2 <= g <= 400 for g in grid):
        raise ScenarioError(f"scenario key 'fastsim_grid' entries must lie in [2, 400], got {grid}")
    if not isinstance(r.flange, bool):
        raise ScenarioError(f"scenario key 'flange' must be true or false, got {r.flange!r}")
    for key in s.outputs:
        if key not in _OUTPUT_KEYS:
            raise ScenarioError(
                f"unknown scenario key 'outputs.{key}'; valid keys in [outputs]: "
                f"{', '.join(_OUTPUT_KEYS)}"
            )
    return replace(
        s,
        set=tuple(str(x) for x in s.set),
        support=None if s.support is None else _choice("support", s.support, VALID_SUPPORTS),
        run=replace(
            r,
            speed=_number("speed", r.speed, positive=True),
            duration=_number("duration", r.duration, positive=True, magnitude=MAX_DURATION),
            initial_lateral=_number(
                "initial_lateral", r.initial_lateral, magnitude=MAX_INITIAL_LATERAL
            ),
            initial_yaw=_number("initial_yaw", r.initial_yaw, magnitude=MAX_INITIAL_YAW),
            creep_model=_choice("creep_model", r.creep_model, VALID_CREEP_MODELS),
            kinematics=_choice("kinematics", r.kinematics, VALID_KINEMATICS),
            dt=None if r.dt is None else _number("dt", r.dt, positive=True),
            integrator=_choice("integrator", r.integrator, VALID_INTEGRATORS),
            sample_rate=_number(
                "sample_rate", r.sample_rate, positive=True, magnitude=MAX_SAMPLE_RATE
            ),
            fastsim_grid=(int(grid[0]), int(grid[1])),
        ),
        outputs={k: str(v) for k, v in s.outputs.items()},
        irregularity=None if s.irregularity is None else _text("irregularity", s.irregularity),
        seed=_seed(s.seed),
        irregularity_start=_number("irregularity_start", s.irregularity_start),
        roller_harmonics=_harmonics("roller_harmonics", s.roller_harmonics),
        wheel_harmonics=_harmonics("wheel_harmonics", s.wheel_harmonics),
        wheel_flat=None if s.wheel_flat is None else _flat(s.wheel_flat),
        roller_roundness=_optional_text("roller_roundness", s.roller_roundness),
        wheel_roundness=_optional_text("wheel_roundness", s.wheel_roundness),
        curve=_curve_table(s.curve),
        en14363_frequency=None
        if s.en14363_frequency is None
        else _number("en14363_frequency", s.en14363_frequency, positive=True),
    )


def _harmonics(name: str, value: Any) -> tuple[tuple[int, float, float], ...]:
    """[[order, amplitude [m], phase [rad]], ...] (the phase may be left out)."""
    out = []
    for item in value:
        if not isinstance(item, list | tuple) or len(item) not in (2, 3):
            raise ScenarioError(
                f"scenario key '{name}' must be a list of [order, amplitude, phase], got {item!r}"
            )
        order = item[0]
        if isinstance(order, bool) or not isinstance(order, int) or order < 1:
            raise ScenarioError(f"scenario key '{name}': order must be a whole number >= 1")
        amplitude = _number(f"{name} amplitude", item[1])
        phase = _number(f"{name} phase", item[2]) if len(item) == 3 else 0.0
        out.append((int(order), amplitude, phase))
    return tuple(out)


def _flat(value: Any) -> tuple[float, float]:
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise ScenarioError(f"scenario key 'wheel_flat' must be [length, depth] [m], got {value!r}")
    return (
        _number("wheel_flat length", value[0], positive=True),
        _number("wheel_flat depth", value[1], positive=True),
    )


def _seed(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ScenarioError(f"scenario key 'seed' must be a whole number >= 0, got {value!r}")
    return int(value)


def _text(name: str, value: Any) -> str:
    if not isinstance(value, str) or not value:
        raise ScenarioError(f"scenario key '{name}' must be a non-empty string, got {value!r}")
    return value


def _optional_text(name: str, value: Any) -> str | None:
    return None if value is None else _text(name, value)


def scenario_from_dict(raw: dict[str, Any], base_dir: Path | None = None) -> Scenario:
    """Validate a scenario table; a relative ``params`` path is taken from ``base_dir``."""
    for key in raw:
        if key not in _KEYS:
            raise ScenarioError(f"unknown scenario key '{key}'; valid keys: {', '.join(_KEYS)}")
    values = dict(raw)
    if "set" in values:
        if not isinstance(values["set"], list):
            raise ScenarioError("scenario key 'set' must be a list of 'section.key=value' strings")
        values["set"] = tuple(values["set"])
    if "fastsim_grid" in values:
        values["fastsim_grid"] = tuple(values["fastsim_grid"])
    for key in ("roller_harmonics", "wheel_harmonics"):
        if key in values and not isinstance(values[key], list):
            raise ScenarioError(f"scenario key '{key}' must be a list of [order, amplitude, phase]")
    if "outputs" in values:
        if not isinstance(values["outputs"], dict):
            raise ScenarioError("scenario key 'outputs' must be a table with keys rrd, csv")
        values["outputs"] = {
            k: confined_output(k, v) if k in _OUTPUT_KEYS else v
            for k, v in values["outputs"].items()
        }
    vehicle = values.get("vehicle")
    if vehicle is not None:
        if not isinstance(vehicle, str) or not vehicle:
            raise ScenarioError("scenario key 'vehicle' must be a vehicle name or a file path")
        path = Path(vehicle)
        if path.suffix == ".toml" and not path.is_absolute() and base_dir is not None:
            values["vehicle"] = str((base_dir / path).resolve())
    irregularity = values.get("irregularity")
    if isinstance(irregularity, str) and base_dir is not None and ":" not in irregularity:
        path = Path(irregularity)  # a measured file (a spectrum is KIND:LEVEL)
        values["irregularity"] = str(path if path.is_absolute() else (base_dir / path).resolve())
    for key in ("roller_roundness", "wheel_roundness"):  # measured files
        if isinstance(values.get(key), str) and base_dir is not None:
            path = Path(values[key])
            values[key] = str(path if path.is_absolute() else (base_dir / path).resolve())
    if values.get("params") is not None and base_dir is not None:
        path = Path(str(values["params"]))
        values["params"] = str(path if path.is_absolute() else (base_dir / path).resolve())
    run: dict[str, Any] = {"speed": DEFAULT_SPEED}
    run.update((k, values.pop(k)) for k in RUN_KEYS if k in values)
    return validate_scenario(Scenario(run=RunConfig(**run), **values))


def resolve_scenario_path(path: str | Path) -> Path:
    """The file of a scenario: a shipped name (``hunting_rollers``; ``shipped_scenario_names``)
    or a path; a bare name that is neither is refused in one line listing the shipped ones."""
    from wheelset_mj.config.files import is_bare_name, scenario_path, shipped_scenario_names

    text = str(path)
    if Path(text).is_file() or not is_bare_name(text):
        return Path(text)
    names = shipped_scenario_names()
    if text in names:
        return scenario_path(text)
    raise ScenarioError(
        f"scenario {text!r} is neither a file nor a shipped scenario; shipped: "
        f"{', '.join(names)} (wheelset-mj params --list)"
    )


def load_scenario(path: str | Path) -> Scenario:
    """Load and validate a scenario: a TOML file or a shipped scenario's name."""
    path = resolve_scenario_path(path)
    raw = read_toml_file(path, "scenario", ScenarioError)
    return scenario_from_dict(raw, base_dir=path.parent)
