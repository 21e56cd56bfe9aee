"""Map runs over local worker processes or a dask.distributed cluster, surviving faults.

``map_runs(specs)`` returns one ``RunOutcome`` per spec, sorted by (speed, branch), whatever
the backend or the order of completion (runs are deterministic). Faults:

- **a failed run** (its worker process died, the dask scheduler or worker was lost, or the run
  raised something other than an input error) is retried once, then recorded as a failed
  outcome (``RunOutcome.failed``, status "failed", the last error in its message) while the
  other runs go on; a dead worker is replaced;
- **an input error** (``ContactError``: a parameter or setting the user can fix) stops the map
  at once and is raised: every other run would refuse the same input;
- **Ctrl-C** (or any ``KeyboardInterrupt`` in the caller) kills the workers at once, drops the
  pending runs and raises ``SweepInterrupted`` (a ``KeyboardInterrupt``) saying how many runs
  were finished; ``on_outcome`` has seen each of them as it finished, so nothing is lost;
- **the parent dies**: local workers die with it (``PR_SET_PDEATHSIG`` on Linux, plus a watchdog
  thread that polls the parent's pid everywhere), and run in their own process group so a
  terminal's Ctrl-C reaches only the parent, which then stops them.

Local workers are processes of their own (MuJoCo's callback is process-global, so a process
never runs two simulations at once), each fed one run at a time through a pipe: the parent
always knows which run a dead worker held. On Linux a parent with no other thread forks them
(``_context``): a forked worker starts with the parent's imports and loaded kernels, ready in
tens of milliseconds where a 'spawn' worker takes a second or two to import and load them
again (the whole of a short sweep's gain on two cores); elsewhere, or with other threads
alive (a fork copies no thread and may copy a lock one of them held), they are 'spawn'
processes. A forked worker puts the stop signals back to their defaults, as a spawned one has
them. dask workers should be started with ``--nthreads 1``; a
per-process lock serialises runs anyway.
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any

from contact_plugin import ContactInputError
from wheelset_mj.analysis.hunting.runs import RunOutcome, RunSpec, failed_outcome, run_one
from wheelset_mj.errors import ParameterError, ScenarioError, WheelsetError

__all__ = ["SweepInterrupted", "default_jobs", "map_runs", "process_map"]

RETRIES = 1  # a failed run is tried at most 1 + RETRIES times
# errors the user can fix: every other run would refuse the same input, so the map stops
INPUT_ERRORS = (ContactInputError, ParameterError, ScenarioError)
_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
_WATCHDOG_PERIOD = 1.0  # [s] between the watchdog's looks at the parent pid


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C during a map: ``finished`` of ``total`` runs were done (and handed to
    ``on_outcome``); the pending ones were cancelled."""

    def __init__(self, finished: int, total: int) -> None:
        super().__init__(f"interrupted: {finished} of {total} runs finished")
        self.finished = finished
        self.total = total


@dataclass(frozen=True)
class TaskFailure:
    """A task that gave no result after every attempt."""

    message: str  # one line: the last attempt's error
    attempts: int


def default_jobs() -> int:
    """Cores available to this process."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def map_runs(
    specs: Sequence[RunSpec],
    jobs: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    on_outcome: Callable[[RunSpec, RunOutcome], None] | None = None,
    threads: int | None = None,
) -> list[RunOutcome]:
    """Run every spec; outcomes sorted by (speed, branch), whatever the backend.

    ``scheduler`` (e.g. "tcp://127.0.0.1:8786"): a dask.distributed scheduler (imported only
    then). ``threads``: every run in this process, as ``mujoco.batch.Batch`` groups stepped on
    that many threads (``wheelset_mj.analysis.hunting.batch``). Else ``jobs`` local processes
    (default: every core; 1: in this process).
    ``on_outcome(spec, outcome)`` as each run finishes (failed ones included), then
    ``progress(done, total)``. Faults and Ctrl-C: module docstring.
    """
    specs = list(specs)
    if jobs is not None and jobs < 1:
        raise ScenarioError(f"jobs must be >= 1, got {jobs}")
    if scheduler is not None:
        check_scheduler_address(scheduler)
        _require_distributed()
    total = len(specs)
    outcomes: list[RunOutcome] = []

    def done(index: int, result: RunOutcome | TaskFailure) -> None:
        spec = specs[index]
        outcome = (
            failed_outcome(spec, f"{result.message} (after {result.attempts} attempts)")
            if isinstance(result, TaskFailure)
            else result
        )
        outcomes.append(outcome)
        if on_outcome is not None:
            on_outcome(spec, outcome)
        if progress is not None:
            progress(len(outcomes), total)

    try:
        if scheduler is not None:
            _map_dask(specs, scheduler, done)
        elif threads is not None:
            from wheelset_mj.analysis.hunting.batch import batch_map

            batch_map(specs, threads, done)
        else:
            workers = min(jobs or default_jobs(), max(1, total))
            process_map(run_one, specs, workers, done)
    except KeyboardInterrupt:
        raise SweepInterrupted(len(outcomes), total) from None
    return sorted(outcomes, key=lambda o: o.sort_key)


# ---- local processes -------------------------------------------------------------------------


def process_map(
    fn: Callable[[Any], Any],
    items: Sequence[Any],
    workers: int,
    done: Callable[[int, Any], None],
    retries: int = RETRIES,
) -> None:
    """Call ``done(index, fn(items[index]))`` for every item, on ``workers`` spawned processes
    (1: in this process), in the order of completion; ``done(index, TaskFailure)`` for an item
    whose every attempt (1 + ``retries``) died or raised. ``fn`` must be a picklable top-level
    function. ``ContactError`` (an input error) and ``KeyboardInterrupt`` stop everything at
    once (workers killed) and propagate. Inside a worker of another map (a process that may
    not start processes of its own) the items are mapped in that worker, one after another."""
    if workers <= 1 or multiprocessing.current_process().daemon:
        _serial_map(fn, items, done, retries)
    else:
        _Pool(fn, items, workers, done, retries).run()


def _serial_map(
    fn: Callable[[Any], Any],
    items: Sequence[Any],
    done: Callable[[int, Any], None],
    retries: int,
) -> None:
    for index, item in enumerate(items):
        for attempt in range(1, retries + 2):
            try:
                result = fn(item)
            except (*INPUT_ERRORS, KeyboardInterrupt):
                raise
            except Exception as exc:
                if attempt > retries:
                    done(index, TaskFailure(_one_line(exc), attempt))
            else:
                done(index, result)
                break


class _Worker:
    """One spawned process, fed one task at a time through a pipe."""

    def __init__(self, context: Any, fn: Callable[[Any], Any]) -> None:
        self.conn, child = context.Pipe()
        self.process = context.Process(
            target=_worker_main, args=(child, fn, os.getpid()), daemon=True
        )
        self.process.start()
        child.close()
        self.task: int | None = None

    def kill(self) -> None:
        if self.process.is_alive():
            self.process.kill()
        self.process.join(5.0)
        self.conn.close()


class _Pool:
    """The parent side of ``process_map`` with worker processes."""

    def __init__(
        self,
        fn: Callable[[Any], Any],
        items: Sequence[Any],
        workers: int,
        done: Callable[[int, Any], None],
        retries: int,
    ) -> None:
        self.fn, self.items, self.done, self.retries = fn, items, done, retries
        self.size = min(workers, len(items))
        self.context = _context()
        self.pending: deque[int] = deque(range(len(items)))
        self.attempts = [0] * len(items)
        self.workers: list[_Worker] = []

    def run(self) -> None:
        try:
            self.workers = [_Worker(self.context, self.fn) for _ in range(self.size)]
            while self.pending or any(w.task is not None for w in self.workers):
                self._assign()
                busy = [w for w in self.workers if w.task is not None]
                ready = set(wait([w.conn for w in busy] + [w.process.sentinel for w in busy]))
                for w in busy:
                    if w.conn in ready or w.process.sentinel in ready:
                        self._collect(w)
        finally:
            for w in self.workers:
                w.kill()

    def _assign(self) -> None:
        for k, w in enumerate(self.workers):
            if not self.pending:
                return
            if w.task is not None:
                continue
            if not w.process.is_alive():  # died while idle: replace it
                w.kill()
                w = self.workers[k] = _Worker(self.context, self.fn)
            index = self.pending.popleft()
            self.attempts[index] += 1
            w.task = index
            with contextlib.suppress(BrokenPipeError, EOFError, OSError):
                w.conn.send((index, self.items[index]))  # dead: _collect sees its sentinel

    def _collect(self, w: _Worker) -> None:
        index = w.task
        assert index is not None
        message: tuple[int, bool, Any] | None = None
        try:
            if w.conn.poll():
                message = w.conn.recv()
        except (EOFError, OSError):  # the pipe closed: the process is exiting
            w.process.join(5.0)
        if message is None:
            if w.process.is_alive():
                return  # spurious wake-up
            code = w.process.exitcode
            self._failed(index, f"worker process died (exit code {code})")
            w.task = None
            w.kill()
            self.workers[self.workers.index(w)] = _Worker(self.context, self.fn)
            return
        w.task = None
        _, ok, payload = message
        if ok:
            self._assign()  # the worker's next task first: ``done`` may take a while
            self.done(index, payload)
        elif isinstance(payload, INPUT_ERRORS):
            raise payload  # a worker's KeyboardInterrupt is a failed attempt: only ours stops
        else:
            self._failed(index, _one_line(payload))

    def _failed(self, index: int, message: str) -> None:
        if self.attempts[index] <= self.retries:
            self.pending.appendleft(index)
        else:
            self.done(index, TaskFailure(message, self.attempts[index]))


def _context() -> Any:
    """The start method of the workers (module docstring): 'fork' on Linux from a parent with
    one thread, else 'spawn'."""
    if sys.platform.startswith("linux") and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("spawn")


def _worker_main(conn: Connection, fn: Callable[[Any], Any], parent: int) -> None:
    """A worker's loop: ``(index, item)`` in, ``(index, ok, result or exception)`` out."""
    for name in ("SIGTERM", "SIGHUP"):  # a forked worker has the parent's handlers
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), signal.SIG_DFL)
    _die_with_parent(parent)
    while True:
        try:
            task = conn.recv()
        except (EOFError, OSError):
            return
        index, item = task
        try:
            reply: tuple[int, bool, Any] = (index, True, fn(item))
        except BaseException as exc:  # noqa: BLE001 - every failure goes back to the parent
            reply = (index, False, _picklable(exc))
        try:
            conn.send(reply)
        except (BrokenPipeError, EOFError, OSError):
            return


def _die_with_parent(parent: int) -> None:
    """Own process group (the terminal's Ctrl-C goes to the parent only), SIGINT ignored,
    SIGKILL when the parent dies (Linux prctl), and a watchdog thread for other systems."""
    with contextlib.suppress(OSError):
        os.setpgid(0, 0)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:  # the parent died before prctl took effect
        os._exit(1)

    def watchdog() -> None:
        while True:
            time.sleep(_WATCHDOG_PERIOD)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watchdog, name="parent-watchdog", daemon=True).start()


def _picklable(exc: BaseException) -> BaseException:
    import pickle

    try:
        pickle.loads(pickle.dumps(exc))
    except Exception:
        return RuntimeError(_one_line(exc))
    return exc


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


# ---- dask.distributed --------------------------------------------------------------------------


def _require_distributed() -> None:
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise WheelsetError(
            "--scheduler needs dask.distributed, which is not installed: "
            "pip install 'wheelset-mj[cluster]' (or pip install distributed)"
        ) from None


def check_scheduler_address(address: str) -> None:
    """``--scheduler`` must be ``[tcp://|tls://]HOST:PORT`` (PORT 1-65535): refused in one line
    before anything starts, not a traceback from deep in dask."""
    rest = address.split("://", 1)[1] if "://" in address else address
    scheme = address.split("://", 1)[0] if "://" in address else "tcp"
    host, _, port = rest.rpartition(":")
    if scheme not in ("tcp", "tls", "inproc", "ws", "wss") or not host or not port.isdigit():
        raise WheelsetError(
            f"--scheduler {address!r} is not a scheduler address: give tcp://HOST:PORT, "
            "e.g. tcp://127.0.0.1:8786"
        )
    if not 0 < int(port) < 65536:
        raise WheelsetError(f"--scheduler {address!r}: the port must be 1-65535")


def _map_dask(specs: Sequence[RunSpec], address: str, done: Callable[[int, Any], None]) -> None:
    """Each spec as one dask task; a task that errs (worker lost, scheduler lost, the run
    raised) is resubmitted once, then recorded failed; an input error stops the map."""
    from distributed import Client
    from distributed import as_completed as dask_as_completed

    try:
        client = Client(address, timeout="20s")
    except (OSError, TimeoutError) as exc:
        raise WheelsetError(
            f"--scheduler {address}: cannot connect ({_one_line(exc)}); start the scheduler "
            "(dask scheduler) or give its address"
        ) from None
    try:
        index_of: dict[Any, int] = {}
        attempts = [1] * len(specs)
        for k, spec in enumerate(specs):
            index_of[client.submit(run_one, spec, pure=False)] = k
        queue = dask_as_completed(list(index_of))
        for future in queue:
            k = index_of.pop(future)
            try:
                result = future.result()
            except INPUT_ERRORS:
                raise
            except Exception as exc:
                error = _one_line(exc)
                if attempts[k] <= RETRIES:
                    try:
                        retry = client.submit(run_one, specs[k], pure=False)
                    except Exception as lost:  # the scheduler is gone
                        error = _one_line(lost)
                    else:
                        attempts[k] += 1
                        index_of[retry] = k
                        queue.add(retry)
                        continue
                done(k, TaskFailure(error, attempts[k]))
            else:
                done(k, result)
    finally:
        with contextlib.suppress(Exception):
            client.cancel(list(index_of), force=True)
        with contextlib.suppress(Exception):
            client.close(timeout=5)
