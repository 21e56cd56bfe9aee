"""``simulate --en14363-frequency``: a band centre that is not a frequency (<= 0, NaN, inf) or
whose band the run's samples cannot resolve (f0 + 2 Hz at or beyond the Nyquist frequency,
500 Hz at the default 1000 Hz samples, or 50 Hz at ``sample_rate = 100`` of a scenario) is one
line of error naming the option, exit 2, before the run; with ``--stream`` (no indices) the
option has no effect and is refused."""

from __future__ import annotations

import pytest


@pytest.mark.parametrize(
    ("value", "needles"),
    [
        ("0", ["--en14363-frequency must be a finite frequency > 0 Hz", "got 0.0"]),
        ("-3", ["--en14363-frequency must be a finite frequency > 0 Hz"]),
        ("nan", ["--en14363-frequency", "got nan"]),
        ("inf", ["--en14363-frequency", "got inf"]),
        ("498", ["--en14363-frequency 498 Hz", "Nyquist frequency 500 Hz", "below 498 Hz"]),
    ],
)
def test_a_bad_band_centre_is_a_one_line_error(run_cli, value, needles):
    run = run_cli(["simulate", "--duration", "0.01", "--json", "--en14363-frequency", value])
    assert run.code == 2 and run.out == ""
    lines = run.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("wheelset-mj: error: "), run.err
    for needle in needles:
        assert needle in lines[0]


def test_the_nyquist_limit_follows_the_scenario_s_sample_rate(run_cli, tmp_path):
    scenario = tmp_path / "slow_samples.toml"
    scenario.write_text("speed = 30.0\nduration = 0.01\nsample_rate = 100.0\n")
    run = run_cli(["simulate", str(scenario), "--json", "--en14363-frequency", "48"])
    assert run.code == 2 and "Nyquist frequency 50 Hz" in run.err
    assert "--en14363-frequency 48 Hz" in run.err
    ok = run_cli(["simulate", str(scenario), "--json", "--en14363-frequency", "47.5"])
    assert ok.code == 0, ok.err


def test_with_stream_the_option_has_no_effect(run_cli, tmp_path):
    csv = tmp_path / "run.csv"
    argv = ["simulate", "--duration", "0.01", "--stream", "--csv", csv, "--en14363-frequency", "5"]
    run = run_cli(argv)
    assert run.code == 2 and run.out == "" and not csv.exists()
    assert "simulate --en14363-frequency has no effect here" in run.err
    assert len(run.err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("value", "needles"),
    [
        ("0.0", ["scenario key 'en14363_frequency' must be > 0", "got 0"]),
        ("nan", ["scenario key 'en14363_frequency' must be finite"]),
        ('"5"', ["scenario key 'en14363_frequency' must be a number"]),
        ("48.0", ["scenario key 'en14363_frequency' 48 Hz", "Nyquist frequency 50 Hz"]),
    ],
)
def test_a_bad_band_centre_in_a_scenario_file_names_its_key(run_cli, tmp_path, value, needles):
    scenario = tmp_path / "band.toml"
    text = f"speed = 30.0\nduration = 0.01\nsample_rate = 100.0\nen14363_frequency = {value}\n"
    scenario.write_text(text)
    run = run_cli(["simulate", str(scenario), "--json"])
    assert run.code == 2 and run.out == ""
    lines = run.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("wheelset-mj: error: "), run.err
    for needle in needles:
        assert needle in lines[0]
