"""Nonlinear critical speed of the driven rig, bracketed (analysis.hunting.driven_critical)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from wheelset_mj.analysis.hunting.driven_critical import (
    GrowthRun,
    NonlinearTable,
    bracket_critical,
    growth_rate_of,
    nonlinear_table,
)
from wheelset_mj.analysis.stability.driven import critical_speeds
from wheelset_mj.config.params import Params, load_params
from wheelset_mj.config.rig import DriveKind
from wheelset_mj.errors import ParameterError
from wheelset_mj.output.report import section_driven_nonlinear as section


def test_growth_rate_of_a_damped_sine_is_its_exponent() -> None:
    """sigma of eq (1) for v = A exp(sigma t) sin(2 pi f t): the exponent itself (the peaks of
    |v| lie on A exp(sigma t) up to the sampling, a common factor that the slope ignores)."""
    t = np.arange(0.0, 10.0, 1.0 / 4000.0)
    for sigma in (-0.2, -0.01, 0.0, 0.05):
        v = 5e-4 * np.exp(sigma * t) * np.sin(2.0 * math.pi * 3.9 * t)
        got, peaks = growth_rate_of(t, v)
        assert peaks >= 60
        assert got == pytest.approx(sigma, abs=2e-4)


def test_growth_rate_of_too_short_a_run_is_nan() -> None:
    t = np.linspace(0.0, 1.2, 500)
    got, peaks = growth_rate_of(t, np.sin(2.0 * math.pi * 3.9 * t))
    assert math.isnan(got) and peaks < 8


def _linear_sigma(root: float) -> Callable[[Params, float], GrowthRun]:
    def run_at(_params: Params, speed: float) -> GrowthRun:
        return GrowthRun(speed, 0.15 * (speed - root), 40, "completed", 0.0)

    return run_at


@pytest.mark.parametrize(("root", "start"), [(76.3, (75.0, 78.0)), (79.7, (75.0, 76.0))])
def test_bracket_of_a_known_root(root: float, start: tuple[float, float]) -> None:
    """A sigma(V) with a known zero: the bracket holds it and is no wider than the tolerance
    (the second case first expands the start bracket upward)."""
    b = bracket_critical(load_params(None), "ideal", 1.0, start, 0.05, run_at=_linear_sigma(root))
    assert b.low < root < b.high
    assert b.width <= 0.05 + 1e-12
    assert b.estimate == pytest.approx(root, abs=1e-9)


def test_bad_brackets_are_one_line_errors() -> None:
    params = load_params(None)
    with pytest.raises(ParameterError, match="lo < hi"):
        bracket_critical(params, "ideal", 1.0, (77.0, 76.0))
    with pytest.raises(ParameterError, match="tolerance"):
        bracket_critical(params, "ideal", 1.0, (76.0, 77.0), tolerance=0.0)
    with pytest.raises(ParameterError, match="drive"):
        bracket_critical(params, "belt", 1.0, (76.0, 77.0))


@pytest.fixture(scope="module")
def table() -> NonlinearTable:
    """The reference set's table at the set's roller inertia only (ideal, common shaft,
    independent; ~12 s)."""
    return nonlinear_table(load_params(None), (1.0,), 0.05)


@pytest.mark.slow
def test_nonlinear_brackets_agree_with_the_linearisation(table: NonlinearTable) -> None:
    """Linear creep law, exact kinematics (the simulation's), sigma extrapolated to dt -> 0:
    the ideal rig's bracket holds the linear critical speed (any_model linearisation, same
    kinematics: 76.313 m/s) within one bracket width, and independent rollers at the set's
    inertia lie above it as the linearisation says (+0.49 %), the brackets apart."""
    linear = critical_speeds(
        load_params(None), (DriveKind.IDEAL, DriveKind.INDEPENDENT), (1.0,), "exact"
    )
    v_ideal = linear.row("ideal").speed
    v_ind = linear.row("independent", 1.0).speed
    assert v_ideal is not None and v_ind is not None
    ideal, ind = table.row("ideal").extrapolated, table.row("independent", 1.0).extrapolated
    assert table.row("ideal").linear == v_ideal
    for b, v in ((ideal, v_ideal), (ind, v_ind)):
        assert b.width <= 0.05 + 1e-12
        assert b.contains(v, margin=b.width)
    assert v_ind > v_ideal
    assert ind.low > ideal.high  # the brackets separate, in the linearisation's direction
    # at the default time step the simulation's brackets lie higher (eq 1: first-order error)
    as_run = table.row("ideal").default_dt
    assert as_run.width <= 0.05 + 1e-12 and as_run.low > ideal.high


@pytest.mark.slow
def test_section_shows_the_library_table(
    table: NonlinearTable, monkeypatch: pytest.MonkeyPatch
) -> None:
    """compute() returns nonlinear_table's record as it is; render() prints its numbers."""
    calls: list[tuple[object, ...]] = []

    def fake(params: Params, factors: object, tolerance: float) -> NonlinearTable:
        calls.append((factors, tolerance))
        return table

    monkeypatch.setattr(section, "nonlinear_table", fake)
    rec = section.compute(load_params(None))
    assert calls == [(section.INERTIA_FACTORS, section.TOLERANCE)]
    assert rec.table is table and rec.rig_from_set is False
    text = section.render(rec, {})
    assert text.startswith("## Driven rollers: nonlinear critical speeds")
    for r in table.rows:
        e = r.extrapolated
        assert f"[{e.low:.3f}, {e.high:.3f}] ({e.width:.3f})" in text
        assert f"{r.linear:.3f}" in text
    held = sum(1 for r in table.rows if r.extrapolated.contains(r.linear))
    assert f"{held} of {len(table.rows)} brackets hold the linear V_c" in text


@pytest.mark.slow
@pytest.mark.parametrize("support", ["track", "rollers"])
def test_simulated_critical_speed_with_the_defaults_is_the_linear_one(support: str) -> None:
    """The bracket of the simulated growth rate with its defaults (RK4 at the default time
    step, linear law, exact kinematics, 0.5 mm) on the track and on the ideal rollers: its
    estimate within 0.1 % of the full-order linear critical speed of the same MuJoCo model
    (``any_model``, exact kinematics), the bracket no wider than 0.05 m/s."""
    from wheelset_mj.analysis.hunting.driven_critical import bracket_on
    from wheelset_mj.analysis.stability.any_model import critical_speed, wheelset_factory

    params = load_params(None).with_support(support)
    crit = critical_speed(wheelset_factory(params, "exact"), np.arange(60.0, 100.1, 10.0))
    assert crit.speed is not None, crit.reason
    b = bracket_on(params, (crit.speed - 0.3, crit.speed + 0.3), 0.05)
    assert b.width <= 0.05 + 1e-12
    assert b.estimate == pytest.approx(crit.speed, rel=1e-3)
    assert b.contains(crit.speed, margin=0.1e-2 * crit.speed)
