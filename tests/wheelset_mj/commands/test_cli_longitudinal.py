"""``simulate --vehicle-mass-per-axle KG --axle-torque NM``: the speed follows the vehicle; in
process (``run_cli`` of tests/conftest.py)."""

from __future__ import annotations

import json

import pytest


def test_braking_run_reports_the_vehicle_speed(run_cli) -> None:
    """The JSON's impulse is M (V_end - V_start) (momentum balance, 1e-9), and V fell."""
    mass = 4000.0
    code, out, err = run_cli(["simulate", "--duration", "0.5", "--no-flange",
                              "--vehicle-mass-per-axle", str(mass), "--axle-torque", "-300",
                              "--json"])  # fmt: skip
    assert code == 0, err
    payload = json.loads(out)
    assert payload["status"] == "completed"
    assert payload["vehicle_speed_start"] == 30.0
    assert payload["vehicle_speed_end"] < 30.0
    dv = payload["vehicle_speed_end"] - payload["vehicle_speed_start"]
    assert mass * dv == pytest.approx(payload["vehicle_impulse"], rel=1e-9)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("--vehicle-mass-per-axle", "0"), "vehicle_mass_per_axle must be a finite mass > 0"),
        (("--vehicle-mass-per-axle", "-5"), "vehicle_mass_per_axle must be a finite mass > 0"),
        (("--support", "rollers", "--vehicle-mass-per-axle", "5000"), "applies on track only"),
        (("--axle-torque", "nan"), "--axle-torque must be a finite torque"),
    ],
)
def test_bad_options_are_one_line_errors(run_cli, args: tuple[str, ...], needle: str) -> None:
    code, _, err = run_cli(["simulate", "--duration", "0.1", *args])
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], err
