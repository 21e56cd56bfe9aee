"""The report's curve section (``output.report.section_curves``) held against the physics it
reports: the limit rig (r_r -> infinity) reproduces the track, a roller speed error moves the
steady state in proportion, and the text shows the record's numbers."""

from __future__ import annotations

import pytest

from wheelset_mj.output.report import section_curves as sc
from wheelset_mj.output.report.section_curves import CurvesSectionRecord


@pytest.fixture(scope="module")
def record(curves_study) -> CurvesSectionRecord:
    return curves_study.record


def test_the_limit_rig_reproduces_the_track_from_600_m(record: CurvesSectionRecord) -> None:
    """On rollers of 10 km (the limit r_r -> infinity) the emulation (a speed difference
    2 a0 / R and the deficiency's lateral load) gives the track's steady creepages, creep
    forces and normal loads within 5 % for R >= 600 m; the spin keeps the frame's 1/R that a
    rig cannot give (2.2 % at 600 m), and the 0.9 m rig's own kinematics move the spin by
    about half (what a rig cannot reproduce)."""
    limit = [r for r in record.radius_rows + record.case_rows if r.roller_radius == sc.LIMIT_RADIUS]
    assert limit and all(r.radius >= 600.0 for r in limit)
    for row in limit:
        assert row.errors is not None, row.reason
        for name in ("creepage_x", "creepage_y", "spin", "tx", "ty", "q"):
            assert row.errors[name] < 0.05, (row.label, name)
    small = [r for r in record.radius_rows if r.roller_radius == sc.RIG_RADIUS and r.errors]
    assert all(0.3 < r.errors["spin"] < 0.8 for r in small if r.errors is not None)


def test_a_roller_speed_error_moves_the_steady_state_in_proportion(
    record: CurvesSectionRecord,
) -> None:
    """One roller faster by e steers the wheelset like a rolling-radius difference: the lateral
    offset's error grows linearly in e (the 0.1 % row ten times the 0.01 % row, within 5 %)."""
    by_error = {r.speed_error: r.errors for r in record.speed_rows if r.errors is not None}
    small, large = by_error[1.0e-4], by_error[1.0e-3]
    assert small is not None and large is not None
    assert large["lateral"] / small["lateral"] == pytest.approx(10.0, rel=0.05)


def test_the_track_cases_balance_their_lateral_forces(record: CurvesSectionRecord) -> None:
    """The steady state on track is Newton's: its residual is below the solver's bound, and
    the wheelset's sum Y is the same sign as its offset's restoring direction (outwards at a
    cant deficiency)."""
    for case in record.cases:
        assert case.residual < 1e-6
        (ws,) = case.wheelsets
        assert ws.lateral < 0.0 and ws.sum_y < 0.0  # a left-hand curve: outwards is -y


def test_render_shows_the_record(record: CurvesSectionRecord) -> None:
    text = sc.render(record, {sc.FIGURE: "curves.png"})
    assert text.startswith("## Curves on track and their emulation on a rig")
    for row in record.case_rows + record.radius_rows + record.speed_rows:
        if row.errors is not None:
            assert f"| {row.label} | {100.0 * row.errors['creepage_x']:.2f} |" in text
    for case in record.cases:
        assert f"{case.wheelsets[0].lateral * 1e3:.3f}" in text
    assert "![curve emulation error](curves.png)" in text
