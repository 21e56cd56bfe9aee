"""A user creep law that raises ends the run as "failed", naming the law and the exception,
through the native kernel and its Python reference (``compiled=False``); ``step`` raises; the
exception is not printed as numba's "Exception ignored" traceback; an unraisable exception of
anything else still reaches the previous hook. A law returning NaN fails the run the same way,
naming its first NaN output and the inputs (tests/wheelset_mj/test_api.py)."""

from __future__ import annotations

import gc
import sys

import pytest
from numba import cfunc

import wheelset_mj
from contact_plugin import USER_LAW_SIGNATURE
from wheelset_mj.config.params import reference_params
from wheelset_mj.sim.law_faults import watch_law
from wheelset_mj.sim.simulation import Simulation


@cfunc(USER_LAW_SIGNATURE)
def raising_law(vx, vy, spin, a, b, normal_load, mu, g, nu, speed, out):  # type: ignore[no-untyped-def]
    """A linear law (1e7 N per unit creepage) that then raises ZeroDivisionError, every call."""
    out[0] = -1.0e7 * vx
    out[1] = -1.0e7 * vy
    out[3] = 1.0
    if abs(vx) >= 0.0:
        raise ZeroDivisionError("the law's own bug")


@pytest.mark.parametrize("compiled", [True, False], ids=["native", "reference"])
def test_a_raising_user_law_fails_the_run_naming_law_and_exception(compiled, capfd):
    sim = Simulation(reference_params(), speed=30.0, creep_law=raising_law, compiled=compiled)
    result = sim.run(0.05, initial_lateral=1e-3)
    assert result.status.value == "failed"
    assert "user creep law 'raising_law' raised ZeroDivisionError: the law's own bug" in (
        result.message
    )
    assert "Exception ignored" not in capfd.readouterr().err
    sim.reset(initial_lateral=1e-3)
    with pytest.raises(wheelset_mj.NumericalError, match="'raising_law' raised ZeroDivision"):
        sim.step(10)


def test_other_unraisable_exceptions_reach_the_previous_hook(monkeypatch):
    seen = []
    monkeypatch.setattr(sys, "unraisablehook", lambda u: seen.append(type(u.exc_value)))

    class Broken:
        def __del__(self):
            raise RuntimeError("not the law")

    with watch_law("raising_law") as watch:
        Broken()
        gc.collect()
        assert watch is not None and watch.pop() is None
    assert seen == [RuntimeError]
    assert sys.unraisablehook is not None and "law_faults" not in repr(sys.unraisablehook)


def test_no_user_law_installs_nothing():
    hook = sys.unraisablehook
    with watch_law(None) as watch:
        assert watch is None and sys.unraisablehook is hook
