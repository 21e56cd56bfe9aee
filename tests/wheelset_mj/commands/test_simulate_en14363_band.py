"""``simulate --json``: EN 14363's band centre and its source (``analysis.en14363_band``).

- On irregular track (German low, seed 1, 30 m/s) the stable wheelset's and the bogie's
  f0 is the least-damped hunting mode of the linear model at the run's speed and support
  (``en14363_frequency_source`` "linear_mode", equal to ``linear_mode`` of the same vehicle,
  which ``test_en14363_band`` holds against the independent full-order model within 1e-4),
  one f0 for every wheelset, while the lateral displacement's spectral peak (the former
  centre) is the track's long wavelengths, below 1 Hz.
- On perfect track (no excitation) the centre is the spectral peak as before, and no linear
  model is built (``en14363_linear_frequency`` null).
- ``--en14363-frequency`` sets f0 (source "user") and the criterion uses it.
- Schema ``wheelset_mj.simulate/1`` is kept: the new keys are optional in the shipped JSON
  Schema (a payload of the former code, without them, still validates), each numeric one has
  its unit, and ``en14363_frequency`` keeps its meaning (the band's centre [Hz]).
"""

from __future__ import annotations

import json

import pytest

from wheelset_mj.analysis.en14363_band import linear_mode
from wheelset_mj.config.params import load_params, reference_params
from wheelset_mj.output.json_schema import SIMULATE_SCHEMA, SIMULATE_UNITS, schema_path

jsonschema = pytest.importorskip("jsonschema")
IRREGULAR = ["--irregularity", "german:low", "--seed", "1", "--speed", "30", "--duration", "5"]
NEW_KEYS = (
    "en14363_frequency_source",
    "en14363_frequency_note",
    "en14363_peak_frequency",
    "en14363_linear_frequency",
    "en14363_linear_growth_rate",
)


def _payload(run_cli, *argv: str) -> dict:
    run = run_cli(["simulate", *argv, "--json"])
    assert run.code == 0, run.err
    payload = json.loads(run.out)
    schema = json.loads(schema_path("simulate").read_text())
    jsonschema.Draft202012Validator(schema).validate(payload)
    assert payload["schema"] == SIMULATE_SCHEMA == "wheelset_mj.simulate/1"
    return payload


def test_irregular_track_centres_the_wheelset_s_band_on_its_linear_mode(run_cli):
    payload = _payload(run_cli, *IRREGULAR)
    mode = linear_mode(reference_params().with_support("track"), None, 30.0)
    assert mode.growth_rate < 0.0
    for entry in (payload, payload["wheelsets"]["wheelset"]):
        assert entry["en14363_frequency_source"] == "linear_mode"
        assert entry["en14363_frequency"] == pytest.approx(mode.frequency, rel=1e-9)
        assert entry["en14363_linear_growth_rate"] == pytest.approx(mode.growth_rate, rel=1e-9)
        assert entry["en14363_peak_frequency"] < 1.0  # the track's long wavelengths
        assert entry["en14363_frequency_note"].startswith(
            f"f0 = {mode.frequency:.4g} Hz, least-damped hunting mode of the linear model"
        )
    assert {"en14363_linear_frequency", "en14363_peak_frequency"} <= set(payload["units"])
    assert SIMULATE_UNITS["en14363_linear_growth_rate"] == "1/s"


@pytest.mark.slow
def test_irregular_track_gives_every_bogie_wheelset_the_vehicle_s_linear_mode(run_cli):
    payload = _payload(run_cli, "--vehicle", "bogie", *IRREGULAR)
    params = load_params("cooperrider_bogie").with_support("track")
    mode = linear_mode(params, "bogie", 30.0)
    assert mode.growth_rate < 0.0
    for entry in payload["wheelsets"].values():
        assert entry["en14363_frequency_source"] == "linear_mode"
        assert entry["en14363_frequency"] == pytest.approx(mode.frequency, rel=1e-9)
        assert entry["en14363_peak_frequency"] < 1.0


def test_perfect_track_keeps_the_spectral_peak_and_builds_no_linear_model(run_cli):
    payload = _payload(run_cli, "--speed", "30", "--duration", "4", "--initial-lateral", "0.001")
    assert payload["en14363_frequency_source"] == "spectral_peak"
    assert payload["en14363_frequency"] == payload["en14363_peak_frequency"]
    assert payload["en14363_linear_frequency"] is None
    assert "no excitation" in payload["en14363_frequency_note"]


def test_the_user_s_f0_is_the_band_centre(run_cli):
    payload = _payload(run_cli, *IRREGULAR, "--en14363-frequency", "4.5")
    assert payload["en14363_frequency"] == 4.5
    assert payload["en14363_frequency_source"] == "user"
    assert payload["en14363_linear_frequency"] is None  # not built: the user's f0 wins
    assert payload["en14363_sum_y_rms_max"] > 0.0


def test_the_scenario_file_s_f0_is_the_band_centre_and_the_flag_wins(run_cli, tmp_path):
    scenario = tmp_path / "band.toml"
    scenario.write_text("en14363_frequency = 3.25\n")
    from_file = _payload(run_cli, str(scenario), *IRREGULAR)
    assert from_file["en14363_frequency"] == 3.25
    assert from_file["en14363_frequency_source"] == "user"
    from_flag = _payload(run_cli, str(scenario), *IRREGULAR, "--en14363-frequency", "4.5")
    assert from_flag["en14363_frequency"] == 4.5 and from_flag["en14363_frequency_source"] == "user"
    assert from_file["en14363_sum_y_rms_max"] != from_flag["en14363_sum_y_rms_max"]


def test_a_payload_without_the_new_keys_still_validates(run_cli):
    payload = _payload(run_cli, "--duration", "0.05")
    former = {k: v for k, v in payload.items() if k not in NEW_KEYS}
    former["wheelsets"] = {
        name: {k: v for k, v in entry.items() if k not in NEW_KEYS}
        for name, entry in payload["wheelsets"].items()
    }
    former["units"] = {k: v for k, v in payload["units"].items() if k not in NEW_KEYS}
    schema = json.loads(schema_path("simulate").read_text())
    jsonschema.Draft202012Validator(schema).validate(former)
    assert payload["en14363_frequency_source"] is None  # no criterion on a 2 m run
