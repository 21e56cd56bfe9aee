"""The library never freezes its caller's heap; the ``wheelset-mj`` command does as it returns."""

from __future__ import annotations

import subprocess
import sys

from tests.paths import ROOT


def _freeze_count_after(code: str) -> int:
    script = f"import gc\n{code}\nprint(gc.get_freeze_count())"
    out = subprocess.run(
        [sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True, check=True
    )
    return int(out.stdout.strip().splitlines()[-1])


def test_importing_the_simulation_layer_leaves_the_collector_as_it_was():
    assert _freeze_count_after("import wheelset_mj.sim.simulation") == 0


def test_the_command_freezes_what_is_alive_as_it_returns():
    code = "from wheelset_mj.cli import main\nmain(['params', '--list'])"
    assert _freeze_count_after(code) > 1000
