"""One speed-range parser (``wheelset_mj.config.units.parse_speed_range``) for ``stability`` and
``bifurcation --speeds``: km/h and m/s (the default), 1 km/h = 1/3.6 m/s exactly; bad units are
one-line errors with exit code 2; the summaries show both units."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wheelset_mj.analysis.stability import sweep as stability_sweep
from wheelset_mj.analysis.stability.sweep import analyse
from wheelset_mj.cli import main
from wheelset_mj.config.params import reference_params
from wheelset_mj.config.units import parse_speed_range
from wheelset_mj.errors import ScenarioError


def test_the_stability_module_uses_the_units_parser() -> None:
    assert stability_sweep.parse_speed_range is parse_speed_range


@pytest.mark.parametrize(
    ("text", "expected_kmh"),
    [
        ("100km/h:300km/h:10km/h", np.arange(100.0, 300.5, 10.0)),
        ("100:300:10km/h", np.arange(100.0, 300.5, 10.0)),
        ("100 KM/H:300 kph:10kmh", np.arange(100.0, 300.5, 10.0)),
        ("1e2:3e2:1e1km/h", np.arange(100.0, 300.5, 10.0)),  # "e" is an exponent, not a unit
        ("36km/h:72km/h:5m/s", [36.0, 54.0, 72.0]),
    ],
)
def test_kmh_ranges(text: str, expected_kmh: list[float]) -> None:
    np.testing.assert_allclose(parse_speed_range(text), np.asarray(expected_kmh) / 3.6, rtol=1e-14)


def test_plain_ms_ranges_include_their_end() -> None:
    np.testing.assert_allclose(parse_speed_range("1:150:0.5"), np.arange(1.0, 150.25, 0.5))
    np.testing.assert_allclose(parse_speed_range("1:2:0.3"), [1.0, 1.3, 1.6, 1.9, 2.0])
    np.testing.assert_allclose(parse_speed_range("5m/s:5m/s:1m/s"), [5.0])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("100:300:10mph", "unknown speed unit 'mph'"),
        ("100km/h:300:10furlong", "unknown speed unit 'furlong'"),
        ("100:300", "LO:HI:STEP"),
        ("300km/h:100km/h:10km/h", "HI must be >= LO"),
        ("0:300:10km/h", "LO must be > 0"),
        ("100:300:0km/h", "STEP must be > 0"),
        ("1:1e9:0.001", "at most 100000"),
        ("a:b:c", "must be a speed such as"),
        ("nan:5:1", "must be finite"),
    ],
)
def test_bad_ranges_are_one_line_scenario_errors(text: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message) as err:
        parse_speed_range(text)
    assert "\n" not in str(err.value) and "--speeds" in str(err.value)


def test_stability_takes_kmh_and_gives_the_ms_result(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["stability", "--speeds", "100km/h:300km/h:10km/h", "--json"]) == 0
    kmh = json.loads(capsys.readouterr().out)
    grid = np.arange(100.0, 300.5, 10.0) / 3.6
    np.testing.assert_allclose(kmh["sweep"]["speeds"], grid, rtol=1e-14)
    direct = analyse(reference_params(), "exact", speeds=grid)  # the CLI default: exact
    assert direct.critical.speed is not None
    assert kmh["critical_speed"] == pytest.approx(direct.critical.speed, rel=1e-12)
    assert kmh["critical_speed_kmh"] == pytest.approx(3.6 * direct.critical.speed, rel=1e-12)
    # the same root on the default m/s grid (brentq refines both brackets to the same crossing)
    assert main(["stability", "--speeds", "1:150:0.5", "--json"]) == 0
    ms = json.loads(capsys.readouterr().out)
    assert kmh["critical_speed"] == pytest.approx(ms["critical_speed"], rel=1e-8)


def test_stability_summary_shows_both_units(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["stability", "--speeds", "100:200:10km/h"]) == 0
    line = capsys.readouterr().out
    assert "27.78 m/s (100 km/h)" in line and "55.56 m/s (200 km/h)" in line
    assert main(["stability", "--speeds", "100:300:10km/h"]) == 0
    line = capsys.readouterr().out
    assert " m/s (" in line and " km/h)" in line


@pytest.mark.parametrize("command", ["stability", "bifurcation"])
def test_bad_units_exit_2_with_one_line(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main([command, "--speeds", "100:300:10mph"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "unknown speed unit 'mph'" in err and "km/h" in err
