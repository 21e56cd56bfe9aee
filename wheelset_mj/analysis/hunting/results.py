"""The results file of a sweep: every finished run written as it completes (JSON lines).

Line 1 is a header ``{"format": "wheelset-mj hunting runs", "version": 1}``; each further
line is one finished run, ``{"key": spec_key(spec), "support": "track"|"rollers",
"outcome": outcome_to_record(outcome)}``, flushed and fsync'ed before the next one, so a
killed process loses at most the line it was writing (a torn last line is dropped on
reopening). ``--resume`` reopens the file, takes every run whose key matches a run of the new
sweep as done (the same spec gives the same numbers, so the final JSON equals that of an
uninterrupted sweep) and runs only the others; failed runs (status "failed") are run again.
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Iterable
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from wheelset_mj.analysis.hunting.runs import (
    RunOutcome,
    RunSpec,
    outcome_from_record,
    outcome_to_record,
    spec_key,
)
from wheelset_mj.atomic import OutputError
from wheelset_mj.errors import ScenarioError

__all__ = ["HEADER", "ResultsFile"]

HEADER = {"format": "wheelset-mj hunting runs", "version": 1}


class ResultsFile:
    """An open results file (append mode). ``ResultsFile.open(path, resume)``: a new file, or
    (``resume``) the finished runs of an existing one; refuses to overwrite a file without
    ``resume`` and raises ``ScenarioError`` (one line, naming the path) when the file cannot be
    written or is not a results file. A file this opening created is removed again when the
    ``with`` block ends by an error (not Ctrl-C) before any run was written: a refused sweep
    leaves nothing behind to block the next one."""

    def __init__(
        self,
        path: Path,
        stream: IO[str],
        finished: dict[str, RunOutcome],
        created: bool = False,
    ) -> None:
        self.path = path
        self._stream = stream
        self._finished = finished
        self.resumed = len(finished)  # finished runs found on opening
        self._created = created
        self._written = 0

    @classmethod
    def open(cls, path: str | os.PathLike[str], resume: bool = False) -> ResultsFile:
        p = Path(path)
        finished: dict[str, RunOutcome] = {}
        good_bytes = 0
        exists = p.exists()
        if exists and not resume:
            raise ScenarioError(
                f"results file {p} exists: add --resume to continue that sweep "
                "(or --force to start afresh)"
            )
        if exists and p.is_dir():
            raise ScenarioError(f"results file {p} is a folder: give a file path")
        try:
            p.parent.mkdir(parents=True, exist_ok=True)
            if exists:
                finished, good_bytes = _read(p)
                with p.open("r+b") as raw:  # drop a torn last line
                    raw.truncate(good_bytes)
            stream = p.open("a", encoding="utf-8")
            if not exists or good_bytes == 0:
                stream.write(json.dumps(HEADER) + "\n")
                _sync(stream)
        except OSError as exc:
            if not exists:  # a refused sweep leaves nothing behind to block the next one
                p.unlink(missing_ok=True)
            raise ScenarioError(
                f"results file {p} cannot be written ({exc.strerror or exc}): "
                "choose a writable path (--results or --out)"
            ) from None
        return cls(p, stream, finished, created=not exists)

    def finished(self, spec: RunSpec) -> RunOutcome | None:
        """The finished (not failed) outcome of ``spec`` in this file, or None."""
        return self._finished.get(spec_key(spec))

    def count(self, specs: Iterable[RunSpec]) -> int:
        """How many of ``specs`` have a finished outcome in this file."""
        return sum(1 for s in specs if self.finished(s) is not None)

    def write(self, spec: RunSpec, outcome: RunOutcome) -> None:
        """Append one run (flushed and fsync'ed). A write the disk refuses (full, gone) stops
        the sweep with ``OutputError``, one line naming the file and how many finished runs it
        keeps (a torn last line is dropped on resuming), so ``--resume`` finishes it."""
        key = spec_key(spec)
        record = {
            "key": key,
            "support": spec.params.support.kind.value,
            "outcome": outcome_to_record(outcome),
        }
        try:
            self._stream.write(json.dumps(record, allow_nan=False) + "\n")
            _sync(self._stream)
        except OSError as exc:
            kept = self.resumed + self._written
            raise OutputError(
                f"results file {self.path}: cannot write ({exc.strerror or exc}); the sweep "
                f"stopped with its {kept} finished run(s) kept in it: free space and run the "
                "same command with --resume to finish it"
            ) from None
        self._written += 1
        if not outcome.failed:
            self._finished[key] = outcome

    def close(self) -> None:
        """Close the file; a flush the disk refuses here loses nothing (every finished run was
        synced as it was written) and is not raised over the error that ended the sweep."""
        with contextlib.suppress(OSError):
            self._stream.close()

    def __enter__(self) -> ResultsFile:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
        refused = kind is not None and not issubclass(kind, KeyboardInterrupt)
        if refused and self._created and self._written == 0:
            self.path.unlink(missing_ok=True)


def _sync(stream: IO[str]) -> None:
    stream.flush()
    os.fsync(stream.fileno())


def _read(path: Path) -> tuple[dict[str, RunOutcome], int]:
    """The finished runs of a results file and the length [bytes] of its whole lines."""
    data = path.read_bytes()
    end = data.rfind(b"\n") + 1  # a torn last line (no newline) is dropped
    lines = data[:end].decode("utf-8", errors="replace").splitlines()
    finished: dict[str, RunOutcome] = {}
    if not lines:  # empty, or the header's own write torn; anything else is not ours
        if data and not (json.dumps(HEADER) + "\n").encode().startswith(data):
            raise ScenarioError(f"{path} is not a bifurcation results file (line 1): remove it")
        return finished, 0
    try:
        header = json.loads(lines[0])
    except json.JSONDecodeError:
        header = None
    if not isinstance(header, dict) or header.get("format") != HEADER["format"]:
        raise ScenarioError(f"{path} is not a bifurcation results file (line 1): remove it")
    if header.get("version") != HEADER["version"]:
        raise ScenarioError(
            f"{path}: results file version {header.get('version')!r}, this program writes "
            f"{HEADER['version']}: remove it or use another --results file"
        )
    for number, line in enumerate(lines[1:], start=2):
        try:
            record: dict[str, Any] = json.loads(line)
            outcome = outcome_from_record(record["outcome"])
            key = str(record["key"])
        except (json.JSONDecodeError, KeyError, TypeError, ValueError):
            raise ScenarioError(
                f"{path} line {number} is not a run record: remove the line or the file"
            ) from None
        if outcome.failed:
            finished.pop(key, None)
        else:
            finished[key] = outcome
    return finished, end
