"""Stop signals (SIGINT, SIGTERM, SIGHUP): handlers for the length of a ``with`` block, and the
command's handlers that never lose a signal.

A command (``wheelset_mj.cli``) runs inside ``command_signals()``: a stop signal is noted, then
raised as ``Interrupted`` (a ``KeyboardInterrupt`` carrying the signal) where Python code runs.
While numba compiles, an exception raised by a handler can be swallowed on its way through
llvmlite (the process then went on to the end and exited 0), so there the signal is only noted
(``deferred``, entered and left through numba's compiler-lock events) and raised when the
compile is over. ``Simulation.run`` installs handlers of its own that end the run at the next
sample with the status "interrupted"; it starts that way if a signal is still pending. The
process exits with 128 + the signal (130 SIGINT, 143 SIGTERM, 129 SIGHUP) wherever it lands.
"""

from __future__ import annotations

import functools
import signal
import threading
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from typing import Any, ParamSpec, TypeVar

_P = ParamSpec("_P")
_T = TypeVar("_T")


def signals_named(*names: str) -> tuple[signal.Signals, ...]:
    """The signals of ``names`` this platform has (``SIGHUP`` is missing on Windows)."""
    return tuple(getattr(signal, n) for n in names if hasattr(signal, n))


STOP_SIGNALS = signals_named("SIGINT", "SIGTERM", "SIGHUP")


class Interrupted(KeyboardInterrupt):
    """A stop signal ended the command; ``signum`` is the signal, ``exit_code`` 128 + it."""

    def __init__(self, signum: int) -> None:
        self.signum = int(signum)
        super().__init__(f"interrupted ({signal.Signals(self.signum).name})")

    @property
    def exit_code(self) -> int:
        return 128 + self.signum


class _State:
    """The command's signal state (main thread only): the first stop signal received, whether
    it still waits to be raised or reported, and how deep the deferring blocks are nested."""

    active = False
    received: int | None = None
    pending = False
    defer_depth = 0


def _on_main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


@contextmanager
def handling(signals: Iterable[int], handler: Callable[[int, Any], None]) -> Iterator[None]:
    """``handler`` for each of ``signals`` inside the block, the previous handlers restored
    after it. Python only lets the main thread install handlers: elsewhere nothing is
    installed and the block runs as it is."""
    if not _on_main_thread():
        yield
        return
    previous = {sig: signal.getsignal(sig) for sig in signals}
    for sig in previous:
        signal.signal(sig, handler)
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


def note(signum: int) -> None:
    """Record a stop signal under ``command_signals`` (the first one is kept); pending until it
    is raised (``raise_pending``) or reported by whoever handled it (``consume``)."""
    if not _State.active:
        return
    if _State.received is None:
        _State.received = int(signum)
    _State.pending = True


def _command_handler(signum: int, _frame: object) -> None:
    note(signum)
    if _State.defer_depth == 0:  # pending until its catcher consumes it (an exception can be
        raise Interrupted(_State.received or signum)  # lost in a C callback: never the signal)


def received() -> int | None:
    """The first stop signal the command received (None if none, or outside a command)."""
    return _State.received if _State.active else None


def pending() -> bool:
    """A stop signal was received and nothing has raised or reported it yet."""
    return _State.active and _State.pending


def consume() -> int | None:
    """The pending signal is handled (a run stopped with the status "interrupted", the CLI
    reported it); returns the signal received (None if none)."""
    _State.pending = False
    return _State.received


def raise_pending() -> None:
    """Raise ``Interrupted`` for a pending signal (outside a deferring block)."""
    if pending() and _State.defer_depth == 0 and _State.received is not None:
        raise Interrupted(_State.received)


@contextmanager
def deferred() -> Iterator[None]:
    """Inside the block a stop signal is only noted; it is raised when the block ends (main
    thread; elsewhere the block runs as it is)."""
    if not _on_main_thread():
        yield
        return
    _State.defer_depth += 1
    try:
        yield
    finally:
        _State.defer_depth -= 1
    raise_pending()


def deferring(function: Callable[_P, _T]) -> Callable[_P, _T]:
    """``function`` run inside ``deferred()`` (a constructor that compiles and calls MuJoCo,
    whose callbacks would lose an exception raised in them)."""

    @functools.wraps(function)
    def held(*args: _P.args, **kwargs: _P.kwargs) -> _T:
        with deferred():
            return function(*args, **kwargs)

    return held


class _CompileListener:
    """Defers stop signals while numba holds its compiler lock (compiles, links, loads)."""

    def on_start(self, _event: object) -> None:
        if _on_main_thread():
            _State.defer_depth += 1

    def on_end(self, _event: object) -> None:
        if not _on_main_thread():
            return
        _State.defer_depth = max(0, _State.defer_depth - 1)
        if _State.defer_depth == 0 and pending() and _State.received is not None:
            signal.raise_signal(_State.received)  # delivered again, now outside the compile


def _compile_listener() -> Any:
    """numba's compiler-lock listener (``numba.core.event``), made on first use."""
    import numba.core.event as ev

    class Listener(_CompileListener, ev.Listener):
        pass

    return ev.install_listener("numba:compiler_lock", Listener())


@contextmanager
def command_signals() -> Iterator[None]:
    """A command's stop signals: noted, and raised as ``Interrupted`` where Python code runs
    (deferred while numba compiles: ``compiles_deferred``, entered inside this block, where an
    ``Interrupted`` raised by importing numba can be caught); the state is reset for the next
    command."""
    if not _on_main_thread():
        yield
        return
    _State.active, _State.received, _State.pending, _State.defer_depth = True, None, False, 0
    try:
        with handling(STOP_SIGNALS, _command_handler):
            yield
    finally:
        _State.active, _State.received, _State.pending = False, None, False


@contextmanager
def compiles_deferred() -> Iterator[None]:
    """Stop signals deferred while numba holds its compiler lock, inside the block."""
    with _compile_listener():
        yield
