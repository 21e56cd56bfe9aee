"""``wheelset-mj curve``: the JSON of a steady curve, the rig's emulation error, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from wheelset_mj.cli import main


@pytest.mark.slow
def test_curve_json_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "curve.png"
    code = main(
        ["curve", "--radius", "3000", "--cant", "0.05", "--cant-deficiency", "0.05",
         "--settle", "1", "--support", "rollers", "--json", "--plot", str(png)]
    )  # fmt: skip
    assert code == 0
    payload = json.loads(capsys.readouterr().out)
    track, rig = payload["results"]
    assert track["support"] == "track" and rig["support"] == "rollers"
    assert track["cant_deficiency"] == pytest.approx(0.05, rel=1e-12)
    closed = track["closed_form"]["lateral"]
    assert track["wheelsets"][0]["lateral"] == pytest.approx(closed, rel=0.02)
    assert set(payload["emulation_error"]) >= {"creepage_x", "tx", "ty", "q"}
    assert png.stat().st_size > 0


@pytest.mark.parametrize(
    "argv",
    [
        ["curve", "--radius", "600", "--cant", "0.25", "--speed", "30"],
        pytest.param(
            ["curve", "--radius", "600", "--speed", "30", "--speed-error", "0.001"],
            marks=pytest.mark.slow,  # builds the wheelset before the curve refuses it
        ),
    ],
)
def test_curve_bad_input_is_one_line(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("wheelset-mj: error:")
