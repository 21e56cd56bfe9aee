"""Bounds: every parameter has a physical
range checked at load (wheelset_mj.config.params._UPPER / _LOWER, with the reasons), the
cross-checks a0 > r0 tan(gamma0) and clearance < derailment displacement, scenario bounds and
the memory budget; creep laws never return NaN; and a property test over the parameter space:
any set that loads gives finite results from patch, geometry and a 0.05 s simulate, or one
line of error, never a traceback."""

from __future__ import annotations

import contextlib
import io
import json
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from contact_plugin.mechanics.creep import make_creep_model
from tests.faults.helpers import cli, one_line_error
from wheelset_mj.cli import main
from wheelset_mj.config.params import reference_params
from wheelset_mj.errors import NumericalError, ParameterError


@pytest.mark.parametrize(
    ("override", "needle"),
    [
        ("suspension.spring_half_spacing=1e300", "spring_half_spacing must be <= 10"),
        ("wheelset.cone_angle=2.0", "cone_angle must be < 1.5708"),
        ("material.friction_coefficient=1e6", "friction_coefficient must be <= 2"),
        ("material.youngs_modulus=1", "youngs_modulus must be >= 1e+06"),
        ("flange.clearance=0.05", "must be below flange.derailment_displacement"),
        ("wheelset.cone_angle=1.1", "must exceed rolling_radius x tan(cone_angle)"),
        ("wheelset.rolling_radius=1e-6", "rolling_radius must be >= 0.01"),
        ("support.roller_radius=1e-6", "roller_radius must be >= 0.01"),
        ("support.profile_radius=1e-9", "profile_radius must be >= 0.001"),
    ],
)
@pytest.mark.slow
def test_out_of_range_parameters_are_one_line_errors(override, needle):
    out = cli("params", "--set", override)
    assert out.returncode == 2
    assert needle in one_line_error(out.stderr)


def test_every_shipped_parameter_set_is_within_the_bounds():
    from wheelset_mj.config.files import shipped_params_names
    from wheelset_mj.config.params import load_params

    for name in shipped_params_names():
        load_params(name)


@pytest.mark.parametrize("law", ["linear", "fastsim", "saturated"])
@pytest.mark.parametrize("creepage", [math.nan, math.inf, 1e300])
def test_creep_laws_never_return_nan(law, creepage):
    model = make_creep_model(law, 2.1e11, 0.3)
    try:
        f = model.forces(0.006, 0.004, 5e4, 0.3, creepage, 0.0, 0.0)
    except (NumericalError, ValueError) as exc:
        assert "\n" not in str(exc)
    else:
        assert all(math.isfinite(v) for v in (f.tx, f.ty, f.mz, f.adhesion_fraction))


@pytest.mark.slow
def test_patch_with_a_huge_creepage_is_not_nan():
    out = cli("patch", "--creepage", "1e300", "0", "0", "--creep-model", "fastsim", "--json")
    if out.returncode == 0:
        assert all(math.isfinite(v) for v in json.loads(out.stdout)["forces"].values())
    else:
        assert out.returncode == 2 and one_line_error(out.stderr)


# -- the property test ------------------------------------------------------------------------

REF = reference_params().to_dict()
KEYS = [
    "wheelset.rolling_radius", "wheelset.contact_half_distance", "wheelset.cone_angle",
    "wheelset.mass", "wheelset.roll_yaw_inertia", "wheelset.spin_inertia",
    "support.profile_radius", "support.roller_radius", "material.youngs_modulus",
    "material.friction_coefficient", "load.extra_axle_load", "suspension.lateral_stiffness",
    "suspension.longitudinal_stiffness", "flange.clearance", "flange.stiffness",
]  # fmt: skip


def _reference(dotted: str) -> float:
    section, key = dotted.split(".")
    return float(REF[section][key])


overrides = st.dictionaries(
    st.sampled_from(KEYS),
    st.floats(min_value=-3.0, max_value=3.0),  # log10 of the factor on the reference value
    min_size=1,
    max_size=4,
).map(lambda d: {k: max(_reference(k), 1e-3) * 10.0**e for k, e in d.items()})


def _finite_numbers(value, allowed_null=()):
    if isinstance(value, dict):
        return all(
            v is None and k in allowed_null or _finite_numbers(v, allowed_null)
            for k, v in value.items()
        )
    if isinstance(value, list):
        return all(_finite_numbers(v, allowed_null) for v in value)
    if isinstance(value, float):
        return math.isfinite(value)
    return True


def _main(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


@settings(
    max_examples=25,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(overrides, st.sampled_from(["track", "rollers"]))
@pytest.mark.slow
def test_any_loadable_parameter_set_gives_finite_results_or_one_line(values, support):
    try:
        reference_params().with_overrides(values)
    except ParameterError as exc:
        assert "\n" not in str(exc)
        return
    sets = [a for k, v in values.items() for a in ("--set", f"{k}={v!r}")]
    base = [*sets, "--support", support, "--json"]
    commands = [
        ["patch", *base],
        ["geometry", *base, "--lateral", "0.002"],
        ["simulate", *base, "--duration", "0.05", "--initial-lateral", "0.001"],
    ]
    for argv in commands:
        code, stdout, stderr = _main(argv)
        if code == 2:
            assert len(stderr.strip().splitlines()) == 1, stderr
            assert stderr.startswith("wheelset-mj: error: ")
            continue
        payload = json.loads(stdout)
        if argv[0] == "simulate":
            assert code in (0, 3, 4), stderr
            assert payload["status"] in ("completed", "diverged", "derailed")
            payload = {k: payload[k] for k in ("duration", "steps", "normal_force_mean")}
            if code == 0:
                assert payload["duration"] == pytest.approx(0.05, abs=1e-3)
        else:
            assert code == 0, stderr
        nullable = ("support_rolling_radius",)
        assert _finite_numbers(payload, nullable), (argv, payload)
