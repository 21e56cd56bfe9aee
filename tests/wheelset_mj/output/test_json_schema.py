"""``simulate --json`` is one versioned schema for every vehicle: the shipped JSON Schema
(``models/schemas/simulate.schema.json``) validates the wheelset's, the bogie's and the car's
payloads, every numeric key has its unit, and the parameter set is named by name and content
hash, never by an absolute path."""

from __future__ import annotations

import json
import shutil

import pytest

from wheelset_mj.output.json_schema import SIMULATE_SCHEMA, SIMULATE_UNITS, schema_path

jsonschema = pytest.importorskip("jsonschema")


def _schema() -> dict:
    return json.loads(schema_path("simulate").read_text())


def _numeric_keys(payload: dict) -> set[str]:
    def numeric(v: object) -> bool:
        if isinstance(v, bool):
            return False
        if isinstance(v, int | float):
            return True
        return isinstance(v, list) and any(numeric(x) for x in v)

    keys = {k for k, v in payload.items() if numeric(v)}
    for block in ("wheelsets", "wheels"):
        for entry in payload.get(block, {}).values():
            keys |= {k for k, v in entry.items() if numeric(v)}
    return keys - {"steps", "samples", "samples_in_summary"}  # counts


@pytest.mark.parametrize("vehicle, wheels", [("wheelset", 2), ("bogie", 4), ("car", 8)])
def test_simulate_json_of_every_vehicle_validates_against_the_shipped_schema(
    run_cli, vehicle, wheels
):
    run = run_cli(["simulate", "--vehicle", vehicle, "--duration", "0.1", "--json"])
    assert run.code == 0, run.err
    payload = json.loads(run.out)
    jsonschema.Draft202012Validator(_schema()).validate(payload)
    assert payload["schema"] == SIMULATE_SCHEMA
    assert len(payload["wheels"]) == wheels == len(payload["normal_force_mean"])
    assert set(payload["wheelsets"]) and all(
        set(e) == set(next(iter(payload["wheelsets"].values())))
        for e in payload["wheelsets"].values()
    )
    assert _numeric_keys(payload) <= set(payload["units"]) == set(SIMULATE_UNITS)
    assert "/" not in payload["params"]["name"]


def test_the_schema_refuses_a_payload_without_its_blocks(run_cli):
    run = run_cli(["simulate", "--duration", "0.05", "--json"])
    payload = json.loads(run.out)
    validator = jsonschema.Draft202012Validator(_schema())
    for key in ("schema", "wheels", "units", "params"):
        broken = {k: v for k, v in payload.items() if k != key}
        assert not validator.is_valid(broken), key
    assert not validator.is_valid({**payload, "schema": "wheelset_mj.simulate/0"})
    assert not validator.is_valid({**payload, "unknown_key": 1.0})


def test_params_are_named_by_name_and_content_hash_not_by_path(run_cli, tmp_path):
    from wheelset_mj.config.params import REFERENCE_PARAMS

    copy = tmp_path / "my_set.toml"
    shutil.copy(REFERENCE_PARAMS, copy)
    shipped = json.loads(run_cli(["simulate", "--duration", "0.02", "--json"]).out)["params"]
    mine = json.loads(run_cli(["simulate", "--params", copy, "--duration", "0.02", "--json"]).out)[
        "params"
    ]
    changed = json.loads(
        run_cli(["simulate", "--duration", "0.02", "--json", "--set", "flange.clearance=0.008"]).out
    )["params"]
    assert shipped == {**mine, "name": "paper_dicone", "shipped": True}
    assert mine["name"] == "my_set" and not mine["shipped"]
    assert changed["overridden"] and changed["sha256"] != shipped["sha256"]


def test_source_name_shows_the_set_not_its_folder():
    from wheelset_mj.output.json_schema import source_name

    assert source_name("/any/where/models/params/s1002_uic60.toml") == "s1002_uic60"
    mark = " (with overrides)"
    assert source_name(f"/x/my_set.toml{mark}{mark}") == f"my_set{mark}"
    assert source_name("<built in code>") == "<built in code>"
