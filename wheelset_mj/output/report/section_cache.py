"""The report's sections kept as drawn, so that a rerun with nothing changed draws nothing.

A section's output (its markdown, its figures, the numbers it gives the summary) is a pure
function of its study's record, of the code that draws and writes it, and of the options that
change the drawing. The key of a drawn section is the SHA-256 of:

- the study's name and its cache key (``study_cache.study_key``: the parameters, and the digest
  of every source and data file of both packages, the drawing code among them);
- the drawing digest (``drawing_digest``): the sources of the figure and text code
  (``wheelset_mj/output``: figure style, figure modules, the report's section modules), the
  versions of matplotlib, numpy and Pillow (the PNG writer), and matplotlib's configuration as
  a user may set it (the ``MPLBACKEND``, ``MATPLOTLIBRC``, ``MPLCONFIGDIR`` variables and the
  ``matplotlibrc`` files matplotlib would read); the library versions and configuration are
  what the study key does not cover;
- the section's options (``options``: its number in the report, and whether the hunting runs
  write recordings).

A section is kept in ``FOLDER/<name>-<key>.pkl`` (a ``Drawn``: the markdown, each figure's file
name and the SHA-256 of its bytes, the recordings it lists, its numbers) with a copy of each
figure in ``FOLDER/figures/<SHA-256><suffix>``. A later run with the same key reads no study
record and draws nothing: a figure in the report folder with the recorded digest is left as it
is (not even rewritten), a figure that is gone or differs (a user deleted or edited it) is
copied back from the kept copy (checked against its digest), and a section whose copy is gone
too, or whose recordings are gone, is drawn again from its study. Every file is written to a
temporary file first and renamed, the entry last, after its figure copies: a stopped run or a
full disk leaves no half entry, and a section the disk refuses to keep is drawn again by the
next run (the report itself is complete). An entry that cannot be read is a miss.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import pickle
import sys
from dataclasses import dataclass
from functools import cache
from importlib import metadata
from pathlib import Path
from typing import Any

import wheelset_mj
from wheelset_mj.atomic import OutputError, atomic_target
from wheelset_mj.output.report.study_cache import UNREADABLE, slug

FOLDER = ".sections"  # inside the report's folder
COPIES = "figures"  # inside FOLDER: the figures' kept copies, by the SHA-256 of their bytes
LIBRARIES = ("matplotlib", "numpy", "pillow")  # whose versions change the drawn bytes
MPL_VARIABLES = ("MPLBACKEND", "MATPLOTLIBRC", "MPLCONFIGDIR")


@dataclass(frozen=True)
class Drawn:
    """One section as drawn: ``text`` (markdown), ``figures`` ((file name in the report folder,
    SHA-256 of its bytes), ...), ``recordings`` (the .rrd files it lists) and ``numbers`` (what
    it gives the report's summary)."""

    text: str
    figures: tuple[tuple[str, str], ...]
    recordings: tuple[Path, ...]
    numbers: dict[str, Any]


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _version(library: str) -> str:
    try:
        return metadata.version(library)
    except metadata.PackageNotFoundError:
        return "absent"


def _matplotlibrc_files() -> list[Path]:
    """The ``matplotlibrc`` files matplotlib would look for, besides its own defaults: the
    working folder's, ``$MATPLOTLIBRC`` (a file or a folder holding one) and the user's
    (``$MPLCONFIGDIR``, else ``$XDG_CONFIG_HOME/matplotlib``, else ``~/.config/matplotlib``)."""
    candidates = [Path("matplotlibrc")]
    rc = os.environ.get("MATPLOTLIBRC")
    if rc:
        candidates += [Path(rc), Path(rc) / "matplotlibrc"]
    config = os.environ.get("MPLCONFIGDIR") or os.path.join(
        os.environ.get("XDG_CONFIG_HOME") or os.path.expanduser("~/.config"), "matplotlib"
    )
    candidates.append(Path(config) / "matplotlibrc")
    return [p for p in candidates if p.is_file()]


@cache
def drawing_digest() -> str:
    """SHA-256 of what draws and writes the sections besides their records (module docstring;
    once per process)."""
    return _drawing_digest(Path(wheelset_mj.__path__[0]).resolve() / "output")


def _drawing_digest(code: Path) -> str:
    """``drawing_digest`` of the drawing code in folder ``code``."""
    digest = hashlib.sha256()
    for path in sorted(code.rglob("*.py")):
        if "__pycache__" not in path.parts:
            digest.update(path.relative_to(code).as_posix().encode())
            digest.update(path.read_bytes())
    digest.update(f"python {sys.version_info[:2]}".encode())
    for library in LIBRARIES:
        digest.update(f"{library} {_version(library)}\n".encode())
    for variable in MPL_VARIABLES:
        digest.update(f"{variable}={os.environ.get(variable, '')}\n".encode())
    for path in _matplotlibrc_files():
        digest.update(str(path.resolve()).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def section_key(name: str, study: str, options: tuple[Any, ...]) -> str:
    """The key of section ``name`` drawn from the record of study key ``study`` with
    ``options`` (module docstring)."""
    text = f"{name}\n{study}\n{options!r}\n{drawing_digest()}"
    return hashlib.sha256(text.encode()).hexdigest()[:32]


class SectionCache:
    """The drawn sections of one report folder (module docstring); ``enabled=False`` reads
    nothing (every section is drawn) but still keeps what it draws, for the next run."""

    def __init__(self, out_dir: Path, enabled: bool = True) -> None:
        self.out_dir = Path(out_dir)
        self.folder = self.out_dir / FOLDER
        self.enabled = enabled
        self.hits: list[str] = []  # sections served as kept
        self.restored: list[Path] = []  # figures copied back into the report folder

    def path(self, name: str, key: str) -> Path:
        """Where section ``name`` of key ``key`` is kept."""
        return self.folder / f"{slug(name)}-{key}.pkl"

    def _copy(self, digest: str, suffix: str) -> Path:
        return self.folder / COPIES / f"{digest}{suffix}"

    def read(self, name: str, key: str) -> Drawn | None:
        """The section kept for ``name`` and ``key`` with its figures in place in the report
        folder (restored from their copies where gone or changed; noted in ``hits``), or None
        (not kept, unreadable, a figure or recording that cannot be restored, or the cache is
        disabled: the section is drawn). A figure the disk refuses raises ``OutputError`` (the
        same as drawing it would)."""
        if not self.enabled:
            return None
        try:
            with self.path(name, key).open("rb") as handle:
                drawn = pickle.load(handle)
        except UNREADABLE:
            return None
        if not isinstance(drawn, Drawn) or not all(p.is_file() for p in drawn.recordings):
            return None
        for figure, digest in drawn.figures:
            if not self._in_place(self.out_dir / figure, digest):
                return None
        self.hits.append(name)
        return drawn

    def _in_place(self, target: Path, digest: str) -> bool:
        """``target`` holds the bytes of SHA-256 ``digest``, as it was or copied back."""
        with contextlib.suppress(OSError):
            if _sha256(target) == digest:
                return True
        copy = self._copy(digest, target.suffix)
        try:
            data = copy.read_bytes()
        except OSError:
            return False
        if hashlib.sha256(data).hexdigest() != digest:
            return False  # a copy cut short (a crash before it reached the disk): drawn again
        with atomic_target(target, "--out") as temp:
            temp.write_bytes(data)
        self.restored.append(target)
        return True

    def keep(self, name: str, key: str, drawn: Drawn) -> None:
        """Keep section ``name`` of key ``key`` as ``drawn`` (its figures read from the report
        folder). Anything the disk refuses is left out (no part left behind): the next run
        draws the section again."""
        try:
            for figure, digest in drawn.figures:
                copy = self._copy(digest, Path(figure).suffix)
                if not copy.is_file() or _sha256(copy) != digest:
                    data = (self.out_dir / figure).read_bytes()
                    with atomic_target(copy) as temp:
                        temp.write_bytes(data)
            entry = pickle.dumps(drawn, pickle.HIGHEST_PROTOCOL)
            with atomic_target(self.path(name, key)) as temp:
                temp.write_bytes(entry)
        except (OSError, OutputError, pickle.PicklingError, TypeError, AttributeError):
            pass  # atomic_target removed its temporary file: the section is drawn next time


def drawn_section(
    text: str, figures: list[Path], recordings: list[Path], numbers: dict[str, Any]
) -> Drawn:
    """A ``Drawn`` of a section just made: its figures' names and the digests of their bytes
    as written."""
    return Drawn(
        text,
        tuple((f.name, _sha256(f)) for f in figures),
        tuple(recordings),
        dict(numbers),
    )


__all__ = [
    "COPIES",
    "FOLDER",
    "Drawn",
    "SectionCache",
    "drawing_digest",
    "drawn_section",
    "section_key",
]
