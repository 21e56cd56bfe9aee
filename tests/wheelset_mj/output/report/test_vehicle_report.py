"""The report of a chosen vehicle (``compare --vehicle``, ``output.report.vehicle_report``),
held against the physics it reports: statics, the rig's bias and the Hopf point."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import pytest

from wheelset_mj.config.params import load_params
from wheelset_mj.output.report import vehicle_report as vr
from wheelset_mj.vehicles.data import load_vehicle


@pytest.fixture(scope="module")
def bogie_report(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, vr.VehicleReportRecord]:
    out = tmp_path_factory.mktemp("bogie_report")
    params, bogie = load_params("cooperrider_bogie"), load_vehicle("bogie")
    _, record = vr.make_vehicle_report(params, bogie, out, jobs=1)
    return out, record


@pytest.mark.slow
def test_the_report_names_the_vehicle_and_has_its_four_sections(
    bogie_report: tuple[Path, vr.VehicleReportRecord],
) -> None:
    out, _ = bogie_report
    text = (out / "report.md").read_text()
    assert text.startswith("# bogie: track against roller rig")
    heads = [line for line in text.splitlines() if line.startswith("## ")]
    assert heads == [
        "## 1. The vehicle",
        "## 2. Statics",
        "## 3. Linear stability on track and on rigs",
        "## 4. Nonlinear hunting",
    ]
    assert (out / vr.FIGURE).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| axle1 | frame |" in text and "axle2/left" in text


@pytest.mark.slow
def test_every_wheel_carries_its_share_of_the_weight(
    bogie_report: tuple[Path, vr.VehicleReportRecord],
) -> None:
    """Each of the four wheels carries (wheelset weight + applied load) / 2: the normal force,
    along the contact normal inclined by the cone angle, times cos(gamma0) within 0.1 % of the
    share (the benchmark's knife-edge set: gamma0 = atan 0.05, N exceeds the share by 0.125 %)."""
    _, record = bogie_report
    gamma0 = load_params("cooperrider_bogie").wheelset.cone_angle
    assert len(record.statics) == 4
    assert all(abs(w.normal * math.cos(gamma0) / w.share - 1.0) < 1e-3 for w in record.statics)


@pytest.mark.slow
def test_linear_and_nonlinear_critical_speeds_agree(
    bogie_report: tuple[Path, vr.VehicleReportRecord],
) -> None:
    """The bogie's exact track V_c is the bogie section's 68.351 m/s (the benchmark bogie with
    exact kinematics, within 0.1 %); on the rigs it is lower and tends to the track's as r_r
    grows; the sweep's nonlinear bracket on track holds the linear V_c."""
    _, record = bogie_report
    track = record.case("exact", math.inf).speed
    assert track == pytest.approx(68.351, rel=1e-3)
    ratios = [record.ratio("exact", r) for r in vr.RADII]
    assert all(q is not None and q < 1.0 for q in ratios)
    assert ratios == sorted(ratios)  # type: ignore[type-var]
    crit = record.nonlinear_critical("track")
    assert crit is not None and crit.bracket is not None
    low, high = crit.bracket
    assert low < track <= high


def test_compare_vehicle_runs_the_vehicle_report(
    run_cli: Callable[[Sequence[str]], Any], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``compare --vehicle car`` hands the car and its own parameter set to the vehicle report
    (computation stubbed); an unknown vehicle is one line."""
    seen: dict[str, Any] = {}

    def stub(params: Any, vehicle: Any, out_dir: Any, **_: Any) -> Any:
        seen.update(params=params, vehicle=vehicle)
        return vr.Report(out_dir=Path(out_dir)), None

    monkeypatch.setattr(vr, "make_vehicle_report", stub)
    code, out, err = run_cli(["compare", "--vehicle", "car", "--out", tmp_path])
    assert code == 0, err
    assert seen["vehicle"].name == "car" and seen["params"].source.endswith(
        "cooperrider_bogie.toml"
    )
    assert f"report: {tmp_path / 'report.md'}" in out
    code, _, err = run_cli(["compare", "--vehicle", "no_such_car", "--out", tmp_path])
    assert code == 2 and err.count("\n") == 1
