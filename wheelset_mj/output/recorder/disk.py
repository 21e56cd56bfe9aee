"""A recording that runs out of disk: detected, reported as an ``OSError``, the file kept valid.

rerun writes an .rrd from a background thread and reports a write error only in its own log:
``send_record_batch`` and ``log`` return normally, the writer thread stops, the file ends inside
a message (unreadable by ``rerun.chunk.RrdReader``) and only a later ``flush`` raises
``RuntimeError("File-writer thread shut down prematurely")``. ``DiskGuard`` makes a full disk an
``OSError`` (which ``wheelset_mj.sim.observers`` turns into the run's status "failed", exit 5,
naming the recording) at the chunk where it happens, keeping what was written readable:

- before each chunk is sent (``check_room``), the free space of the file's filesystem
  (``shutil.disk_usage``) must hold the chunk (its Arrow size, an upper bound: rerun stored
  0.77 of it in a 20 s run of the reference set, 890 kB -> 680 kB a 4000-sample chunk), the
  footer rerun writes at ``disconnect`` (its manifest: ``FOOTER_BASE`` plus ``FOOTER_PER_CHUNK``
  per chunk sent; measured 136 kB for six chunks, 23 kB each) and the final status
  (``STATUS_BYTES``). While the free space also holds every byte sent since the last flush
  (``pending``, which rerun's writer may not have written yet) nothing is flushed; otherwise
  (and every ``FLUSH_EVERY`` chunks) the recording is flushed first, so that the free space is
  current (a flush blocks: ``scripts/bench_recorder.py`` measures it). If the chunk
  does not fit, it is not sent: ``OSError(ENOSPC)``; the recorder then logs the status and
  closes, so the file ends with its status and footer (readable up to the last chunk sent);
- a flush that fails (the disk filled by someone else, the file removed) is an ``OSError``
  (EIO) too: the file is truncated back to its size at the last good flush (a whole number of
  messages: readable, without the footer; at most ``FLUSH_EVERY`` chunks back, and the last
  chunk once the disk is tight, as flushes are then made before every chunk) and abandoned;
- after ``disconnect`` (``verify``) the file must read back with rerun's own reader: its
  footer and manifest (``RrdReader(path).store()``); if not (the footer did not
  fit: rerun's ``disconnect`` reports nothing), ``OSError`` (EIO) and the file is cut back to
  its size at the last flush (the status included, no footer).
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
import warnings
from pathlib import Path
from typing import Any

from rerun.chunk import RrdReader

FOOTER_BASE = 64 * 1024  # [B] rerun's footer without chunks, and the static data's share
FOOTER_PER_CHUNK = 32 * 1024  # [B] the footer's manifest grows by this per chunk sent
STATUS_BYTES = 16 * 1024  # [B] the status text, its JSON and their manifest entries
FLUSH_EVERY = 64  # chunks between flushes while the disk is roomy (the last good size)
WRITER_STOPPED = "File-writer thread shut down prematurely"  # rerun 0.41's flush error


def free_bytes(path: Path) -> int:
    """Free bytes [B] for an unprivileged writer on the filesystem holding ``path``'s folder."""
    return int(shutil.disk_usage(path.parent).free)


def _mib(n: float) -> str:
    return f"{n / 2**20:.3g} MiB"


class DiskGuard:
    """The full-disk checks of one recording ``path`` (module docstring)."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.chunks = 0  # record batches sent
        self.pending = 0  # [B] Arrow bytes sent since the last flush (maybe not yet written)
        self.good_size = 0  # [B] file size at the last flush that succeeded
        self.failure: OSError | None = None  # the first failure detected (then: abandoned)

    def reset(self) -> None:
        """A new recording of the same path."""
        self.chunks, self.pending, self.good_size, self.failure = 0, 0, 0, None

    @property
    def abandoned(self) -> bool:
        """True after rerun's writer failed: nothing more can be written to the file."""
        return self.failure is not None and self.failure.errno == errno.EIO

    def flush(self, rec: Any) -> None:
        """Flush ``rec`` (a ``rerun.RecordingStream``); rerun's writer error -> ``OSError``
        (the file is truncated to the last good flush and the recording abandoned)."""
        try:
            rec.flush()
        except RuntimeError as exc:
            self._abandon(rec)
            self.failure = OSError(
                errno.EIO,
                f"rerun's file writer stopped ({exc}; a full disk or a removed file, see rerun's "
                f"log above); the recording is cut back to its last complete chunk",
                str(self.path),
            )
            raise self.failure from exc
        self.good_size = self._size()
        self.pending = 0

    def check_room(self, rec: Any, chunk_bytes: int) -> None:
        """Raise ``OSError(ENOSPC)`` unless the disk holds a chunk of ``chunk_bytes`` [B] (Arrow
        size), the footer and the status (flushing first when that is not sure: module
        docstring); else count the chunk as pending."""
        need = chunk_bytes + self.reserve(self.chunks + 1)
        free = free_bytes(self.path)
        if free < need + self.pending or (self.chunks + 1) % FLUSH_EVERY == 0:
            self.flush(rec)
            free = free_bytes(self.path)
        if free < need:
            self.failure = OSError(
                errno.ENOSPC,
                f"No space left on device: {_mib(free)} free, the next chunk of the recording "
                f"and its footer need {_mib(need)}; the recording keeps every chunk before it",
                str(self.path),
            )
            raise self.failure
        self.pending += chunk_bytes

    def reserve(self, chunks: int) -> int:
        """Bytes [B] the footer and the status need after ``chunks`` chunks were sent."""
        return FOOTER_BASE + FOOTER_PER_CHUNK * chunks + STATUS_BYTES

    def check_open(self, rec: Any) -> None:
        """After the static data: flushed (the first good size: a file cut back after a writer
        error keeps its static data), the disk must hold at least the footer and the status."""
        self.flush(rec)
        self.check_room(rec, 0)

    def verify(self) -> None:
        """Raise ``OSError(EIO)`` unless the closed file reads back with rerun's reader (its
        footer and manifest). A recording abandoned after a writer error is not checked."""
        if self.abandoned:
            return
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error")  # a missing footer is only a RerunWarning
                store = RrdReader(self.path).store()
            chunks = len(store)
        except Exception as exc:  # noqa: BLE001 - rerun raises its own types
            self._cut_back()  # e.g. the footer did not fit: keep the messages before it
            raise OSError(
                errno.EIO,
                f"the recording does not read back ({type(exc).__name__}: {exc}); it is cut "
                "back to its last complete message",
                str(self.path),
            ) from None
        if chunks == 0:
            raise OSError(errno.EIO, "the recording holds no chunk", str(self.path))

    def _size(self) -> int:
        try:
            return self.path.stat().st_size
        except OSError:
            return 0

    def _abandon(self, rec: Any) -> None:
        """Stop writing and cut the file back to its size at the last good flush."""
        with contextlib.suppress(Exception):  # the writer is gone already
            rec.disconnect()
        self._cut_back()

    def _cut_back(self) -> None:
        """Truncate the file to its size at the last good flush (a whole number of messages)."""
        if self.good_size and self._size() > self.good_size:
            with open(self.path, "r+b") as fh:
                fh.truncate(self.good_size)
                os.fsync(fh.fileno())


__all__ = ["DiskGuard", "free_bytes"]
