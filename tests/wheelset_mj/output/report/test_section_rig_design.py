"""The rig-design report section: compute() holds the library's numbers
(``rig_design.report_data``), and those numbers obey their definitions: the paper's F =
(r0 + r_r) / r_r, the derived closed form equal to the exact kinematics' F, the 1:5 rig's
V_track = mapped x c_scale x c_rig, the DLR strategy's similar critical speed, the bias radius
at exactly the bias, the convergence to the track like 1 / r_r; render() prints them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wheelset_mj.analysis.rig_design import report_data, rig_design
from wheelset_mj.analysis.stability.closed_form import Kinematics
from wheelset_mj.config.params import reference_params
from wheelset_mj.output.figures_rig_section import plot_rig_design_section
from wheelset_mj.output.report.section_rig_design import (
    FIGURE,
    RigDesignSectionRecord,
    render,
)


@pytest.fixture(scope="module")
def record(rig_design_study) -> RigDesignSectionRecord:
    """The session's rig-design study (``compute(reference_params(), messages.append)``)."""
    messages = rig_design_study.messages
    assert messages and all(m.startswith("rig design") for m in messages)
    return rig_design_study.record


def test_the_record_holds_report_data(record: RigDesignSectionRecord) -> None:
    data = report_data(reference_params(), record.phi, bias_percent=record.bias_percent)
    np.testing.assert_equal([c.to_dict() for c in record.comparisons], data["scaled_rig_table"])
    np.testing.assert_equal(record.design.to_dict(), data["rig_design"])
    keys = {(c.strategy.key, c.kinematics) for c in record.comparisons}
    closed_forms = (Kinematics.PAPER, Kinematics.EXACT)  # knife-edge has no closed form
    assert keys == {(s, k) for s in ("dlr", "mmu", "inrets") for k in closed_forms}


def test_creepage_factors_follow_their_closed_forms(record: RigDesignSectionRecord) -> None:
    d = record.design
    r0 = d.rolling_radius
    np.testing.assert_allclose(d.creepage_factor_paper, (r0 + d.radii) / d.radii, rtol=1e-14)
    # the derived closed form against the exact kinematics' factor (central differences)
    np.testing.assert_allclose(d.creepage_factor_exact, d.creepage_factor_closed_form, rtol=1e-6)


def test_the_corrections_rebuild_the_track_critical_speed(record: RigDesignSectionRecord) -> None:
    for c in record.comparisons:
        v_rig, v_rollers = c.rig.critical_speed, c.full_rollers.critical_speed
        v_track = c.full_track.critical_speed
        assert v_rig is not None and v_rollers is not None and v_track is not None
        c_scale, c_rig = c.speed_corrections
        assert v_rig * c.factor("speed") * c_scale * c_rig == pytest.approx(v_track, rel=1e-12)
        assert c_rig == pytest.approx(v_track / v_rollers, rel=1e-15)
        if c.strategy.key == "dlr":  # claims a similar critical speed (speed unscaled)
            assert c.factor("speed") == 1.0 and c_scale == pytest.approx(1.0, abs=1e-6)
        else:  # steel's E is not scaled: the Hertz patch and the creep forces are not similar
            assert abs(c_scale - 1.0) > 1e-4


def test_bias_radii_sit_at_the_bias(record: RigDesignSectionRecord) -> None:
    params = reference_params()
    for b in record.design.bias_radii:
        assert b.radius is not None
        if b.note:  # within the bias over the whole range: the smallest radius of the grid
            assert b.radius == record.design.radii[0]
            continue
        point = rig_design(params, [b.radius], exact_search=False)
        ratio = point.ratios[f"critical_speed_{b.kinematics.value}"][0]
        assert abs(ratio - 1.0) == pytest.approx(b.bias, abs=1e-6)


def test_ratios_tend_to_one_like_one_over_the_radius(record: RigDesignSectionRecord) -> None:
    d = record.design
    far = rig_design(reference_params(), [10.0 * d.radii[-1]], exact_search=False)
    for name in ("critical_speed_paper", "critical_speed_exact", "D0_exact", "semi_axis_a", "f11"):
        near_err = d.ratios[name][-1] - 1.0
        far_err = far.ratios[name][0] - 1.0
        assert abs(far_err) < abs(near_err)
        # ten times the radius, a tenth of the bias (1 / r_r), to 10 %
        assert far_err * 10.0 == pytest.approx(near_err, rel=0.1), name


def test_render(record: RigDesignSectionRecord, tmp_path: Path) -> None:
    text = render(record, {FIGURE: "rig_design.png"})
    assert text.startswith("## ") and "(rig_design.png)" in text
    assert "rig_design.png" not in render(record, {})
    for c in record.comparisons:
        v = c.rig.critical_speed
        assert v is not None and f"{v:.2f} ({3.6 * v:.0f} km/h)" in text
        assert f"{c.speed_corrections[1]:.4f}" in text
    for b in record.design.bias_radii:
        assert b.radius is not None and f"{b.radius:.4f}" in text
    path = tmp_path / "rig_design.png"
    plot_rig_design_section(record, str(path))
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
