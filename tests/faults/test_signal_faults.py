"""Stop signals are never lost: SIGINT and SIGTERM sent at points spread through start-up
(imports, numba's compile and cache loads, the model's construction) and the run all stop the
process within 5 s with 128 + the signal, one line and no traceback, and leave a CSV whose
rows are complete. In process: a signal while numba compiles or a Simulation is built is
raised when that is over, and one still pending when a run starts stops it at once."""

from __future__ import annotations

import os
import signal
import subprocess
import time

import pytest

from tests.faults.helpers import CLI, read_csv, summary_json
from wheelset_mj.config.params import reference_params
from wheelset_mj.sim import signals
from wheelset_mj.sim.result import RunStatus
from wheelset_mj.sim.simulation import Simulation

# [s] after the command's handlers are in (its first lines): the imports (to ~0.5 s on this
# machine), numba's cache loads and the callback's compile (to ~2.5 s), the run (after that); a
# loaded machine stretches each phase, so the points are spread wide rather than aimed. Before
# the handlers the Python interpreter itself starts (~0.1 s, none of this package's code has
# run): a signal there gets Python's own default (SIGTERM kills the process, which a shell
# reports as 143), so the clock starts when /proc shows SIGTERM caught.
DELAYS = (0.0, 0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9, 1.05, 1.2,
          1.4, 1.6, 1.8, 2.0, 2.3, 2.6, 3.0, 3.5, 4.0, 5.0)  # fmt: skip


def _wait_for_handlers(pid: int, timeout: float = 30.0) -> None:
    """Until the process at ``pid`` catches SIGTERM (``SigCgt`` in /proc/PID/status)."""
    bit = 1 << (signal.SIGTERM - 1)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with open(f"/proc/{pid}/status") as status:
            for line in status:
                if line.startswith("SigCgt:") and int(line.split()[1], 16) & bit:
                    return
        time.sleep(0.005)
    raise AssertionError("the command never installed its signal handlers")


def _stop_at(tmp_path, delay: float, sig: signal.Signals) -> None:
    csv = tmp_path / f"run_{sig.name}_{delay}.csv"
    proc = subprocess.Popen(
        [*CLI, "simulate", "--duration", "1000", "--stream", "--json", "--csv", str(csv)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path,
    )  # fmt: skip
    _wait_for_handlers(proc.pid)
    time.sleep(delay)
    proc.send_signal(sig)
    sent = time.monotonic()
    stdout, stderr = proc.communicate(timeout=60)
    took = time.monotonic() - sent
    case = f"{sig.name} at {delay} s: rc {proc.returncode}, {took:.2f} s\n{stderr}"
    assert proc.returncode == 128 + sig, case
    assert took < 5.0, case
    assert "Traceback" not in stderr and "Exception ignored" not in stderr, case
    if stdout.strip():  # the run had started: its summary says how it ended
        s = summary_json(stdout)
        assert s["status"] == "interrupted" and sig.name in s["message"], case
        _, rows = read_csv(csv)
        assert rows.shape[0] == s["samples"], case
    else:
        assert f"wheelset-mj: interrupted ({sig.name})" in stderr, case
        if csv.exists():
            read_csv(csv)
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


@pytest.mark.slow
@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="needs Linux's /proc")
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_stop_signal_anywhere_in_start_up_and_run_stops_cleanly(tmp_path, sig):
    for delay in DELAYS:
        _stop_at(tmp_path, delay, sig)


class _KillOnCompile:
    """A numba compiler-lock listener sending ``sig`` to this process once, as a compile starts."""

    def __init__(self, sig: signal.Signals) -> None:
        self.sig, self.sent = sig, False

    def on_start(self, _event: object) -> None:
        if not self.sent:
            self.sent = True
            os.kill(os.getpid(), self.sig)

    def on_end(self, _event: object) -> None:
        pass


def test_a_signal_while_numba_compiles_is_raised_after_the_compile():
    import numba
    import numba.core.event as ev

    @numba.njit(cache=False)
    def twice(x: float) -> float:
        return 2.0 * x

    listener = type("Kill", (_KillOnCompile, ev.Listener), {})(signal.SIGTERM)
    with (
        signals.command_signals(),
        pytest.raises(signals.Interrupted) as caught,
        signals.compiles_deferred(),
        ev.install_listener("numba:compiler_lock", listener),
    ):
        twice(1.0)
    assert listener.sent and twice.signatures, "the compile ran to its end"
    assert caught.value.signum == signal.SIGTERM and caught.value.exit_code == 143


def test_a_signal_while_a_simulation_is_built_is_raised_when_it_is_built(monkeypatch):
    import wheelset_mj.sim.simulation as simulation

    built = []
    original_reset = Simulation.reset

    original_install = simulation.install_native

    def kill_then_install() -> None:
        os.kill(os.getpid(), signal.SIGINT)
        original_install()

    monkeypatch.setattr(simulation, "install_native", kill_then_install)

    def reset(self, *args, **kwargs):  # the constructor's last step
        original_reset(self, *args, **kwargs)
        built.append(True)

    monkeypatch.setattr(Simulation, "reset", reset)
    with signals.command_signals(), pytest.raises(signals.Interrupted) as caught:
        Simulation(reference_params(), speed=30.0)
    assert built == [True]
    assert caught.value.signum == signal.SIGINT


def test_a_signal_pending_when_a_run_starts_stops_it_at_once():
    sim = Simulation(reference_params(), speed=30.0)
    with signals.command_signals():
        signals.note(signal.SIGTERM)  # noted, its exception lost on the way
        result = sim.run(1.0)
        assert not signals.pending()
    assert result.status is RunStatus.INTERRUPTED and "SIGTERM" in result.message
    assert sim.stop_signal == signal.SIGTERM
    assert result.time.size == 2  # the initial sample and the first


def test_outside_a_command_nothing_is_noted():
    signals.note(signal.SIGTERM)
    assert signals.received() is None and not signals.pending()
