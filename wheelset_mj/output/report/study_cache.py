"""The report's studies kept on disk, keyed by everything they depend on.

A study (one section's computed record) is a pure function of the parameter set and the code:
the cache key is the SHA-256 of the study's name, the parameter set (its ``repr``: every
value), and the digest of the code and data it runs on (every ``.py`` file of ``wheelset_mj``
and ``contact_plugin`` and every file of the shipped data, names and contents). Any edit of
code, data or parameters gives a new key, so a stale record is never read back; a rerun with
nothing changed reads every record and only draws and writes.

Records are pickled to ``FOLDER/<name>-<key>.pkl`` inside the report's folder, written to a
temporary file first and renamed (a stopped run never leaves half a record). A record that
cannot be read (another Python, a truncated file) is computed again. The wall time of each
study is kept beside it (``timings.json``), so that a later run can estimate the time left.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import pickle
import re
import time
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any, TypeVar

import contact_plugin
import wheelset_mj
from wheelset_mj.config.files import data_path

FOLDER = ".studies"  # inside the report's folder
TIMINGS = "timings.json"  # {study name: wall time of its last computation [s]}

T = TypeVar("T")


def _tree_digest(root: Path, pattern: str, digest: Any) -> None:
    for path in sorted(root.rglob(pattern)):
        if path.is_file() and "__pycache__" not in path.parts:
            digest.update(path.relative_to(root).as_posix().encode())
            digest.update(path.read_bytes())


@cache
def code_digest() -> str:
    """SHA-256 of the sources of both packages and of the shipped data (once per process)."""
    digest = hashlib.sha256()
    for package in (wheelset_mj, contact_plugin):
        _tree_digest(Path(package.__path__[0]).resolve(), "*.py", digest)
    _tree_digest(data_path(), "*", digest)
    return digest.hexdigest()


def study_key(name: str, params: Any) -> str:
    """The cache key of study ``name`` on ``params`` (module docstring)."""
    text = f"{name}\n{params!r}\n{code_digest()}"
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def slug(name: str) -> str:
    """``name`` as a file-name part: lower case, each run of other characters one ``_``."""
    return re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")


# what reading back a kept pickle may raise: the entry is then a miss (computed or drawn again)
UNREADABLE = (OSError, EOFError, pickle.UnpicklingError, AttributeError, ImportError)


class StudyCache:
    """Records of one report folder's studies (module docstring); ``enabled=False`` computes
    every study and reads nothing (it still writes, so the next run can read)."""

    def __init__(self, out_dir: Path, enabled: bool = True) -> None:
        self.folder = Path(out_dir) / FOLDER
        self.enabled = enabled
        self.hits: list[str] = []

    def path(self, name: str, params: Any) -> Path:
        """Where study ``name`` on ``params`` is kept."""
        return self.folder / f"{slug(name)}-{study_key(name, params)}.pkl"

    def get(self, name: str, params: Any, compute: Callable[[], T]) -> T:
        """The record of study ``name`` on ``params``: read back if kept, else ``compute()``d
        and kept."""
        kept = self.read(name, params)
        if kept is not None:
            return kept[0]
        start = time.perf_counter()
        record = compute()
        self.keep(name, params, record, time.perf_counter() - start)
        return record

    def read(self, name: str, params: Any) -> tuple[Any] | None:
        """``(record,)`` of study ``name`` on ``params`` if it is kept and readable (and the
        cache is enabled; noted in ``hits``), else None."""
        path = self.path(name, params)
        if not (self.enabled and path.is_file()):
            return None
        try:
            with path.open("rb") as handle:
                record = pickle.load(handle)
        except UNREADABLE:
            return None  # unreadable: computed again
        self.hits.append(name)
        return (record,)

    def keep(self, name: str, params: Any, record: Any, seconds: float) -> None:
        """Keep ``record`` of study ``name`` on ``params``, computed in ``seconds`` [s]."""
        self._keep(self.path(name, params), record)
        self._time(name, seconds)

    def _keep(self, path: Path, record: Any) -> None:
        scratch = path.with_suffix(f".{os.getpid()}.tmp")
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            with scratch.open("wb") as handle:
                pickle.dump(record, handle, protocol=pickle.HIGHEST_PROTOCOL)
            scratch.replace(path)
        except (OSError, pickle.PicklingError, TypeError, AttributeError):
            # not kept: the report is still right, the next run computes it again; a part
            # written on a full disk is removed
            with contextlib.suppress(OSError):
                scratch.unlink(missing_ok=True)

    def timings(self) -> dict[str, float]:
        """{study name: its last computation's wall time [s]} as kept."""
        try:
            data = json.loads((self.folder / TIMINGS).read_text())
        except (OSError, ValueError):
            return {}
        return {str(k): float(v) for k, v in data.items()} if isinstance(data, dict) else {}

    def _time(self, name: str, seconds: float) -> None:
        data = self.timings()
        data[name] = seconds
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            scratch = self.folder / f"{TIMINGS}.{os.getpid()}.tmp"
            scratch.write_text(json.dumps(data, indent=1, sort_keys=True))
            scratch.replace(self.folder / TIMINGS)
        except OSError:
            pass


__all__ = ["FOLDER", "TIMINGS", "UNREADABLE", "StudyCache", "code_digest", "slug", "study_key"]
