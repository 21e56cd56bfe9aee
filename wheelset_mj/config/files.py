"""Where the shipped data lives: the MJCF scenes, parameter sets and profiles of the repository's
``models/`` folder, installed inside the package as ``wheelset_mj.data`` (so a wheel install needs
no checkout). Found with ``importlib.resources``; pip installs packages unzipped, so each resource
is a real file path.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

DATA_PACKAGE = "wheelset_mj.data"
SCENARIO_PACKAGE = "wheelset_mj.scenarios"  # the repository's scenarios/ folder


def data_path(*parts: str) -> Path:
    """The path of a shipped data file, e.g. ``data_path("params", "paper_dicone.toml")``."""
    return Path(str(files(DATA_PACKAGE).joinpath(*parts)))


def shipped_params_names() -> list[str]:
    """Names of the shipped parameter sets (file stems in ``models/params``)."""
    return sorted(p.stem for p in data_path("params").glob("*.toml"))


def shipped_scenario_names() -> list[str]:
    """Names of the shipped scenarios (file stems in ``scenarios/``)."""
    return sorted(p.stem for p in Path(str(files(SCENARIO_PACKAGE))).glob("*.toml"))


def scenario_path(name: str) -> Path:
    """The shipped scenario ``name`` (``hunting_rollers``), as a file path."""
    return Path(str(files(SCENARIO_PACKAGE).joinpath(f"{name}.toml")))


def first_comment(path: Path) -> str:
    """The first ``#`` comment line of a TOML file, without the ``#`` (its one-line summary)."""
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            return line.lstrip("#").strip()
    return ""


def is_bare_name(text: str) -> bool:
    """``text`` is a name, not a path: no folder separator and no suffix."""
    return "/" not in text and "\\" not in text and Path(text).suffix == ""
