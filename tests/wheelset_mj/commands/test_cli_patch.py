"""``wheelset-mj patch`` and ``tables``, in-process through ``main(argv)`` (the ``run_cli``
fixture of ``tests/conftest.py``)."""

import json

import pytest

KEYS = {
    "normal_load",
    "a",
    "b",
    "a_over_b",
    "c11",
    "c22",
    "c23",
    "c33",
    "f11",
    "f22",
    "f23",
    "f33",
    "creepage",
    "creep_coefficients",
    "friction_coefficient",
    "forces",
    "adhesion_fraction",
}


def test_patch_json_defaults_rollers(run_cli):
    """Defaults: N = m g / 2, the paper's Table 3 creepages, spin gamma0 (1/r0 + 1/r_r)."""
    code, out, err = run_cli(["patch", "--support", "rollers", "--json"])
    assert code == 0, err
    d = json.loads(out)
    assert set(d) == KEYS
    assert set(d["creepage"]) == {"longitudinal", "lateral", "spin"}
    assert set(d["forces"]) == {"Tx", "Ty", "Mz"}
    assert d["normal_load"] == pytest.approx(1618 * 9.81 / 2)
    assert d["creepage"]["spin"] == pytest.approx(0.035 * (1 / 0.46 + 1 / 0.9))
    assert d["a"] == pytest.approx(2.5e-3, rel=0.015)
    assert d["forces"]["Tx"] < 0 and 0 <= d["adhesion_fraction"] <= 1


def test_patch_linear_model_and_text(run_cli):
    code, out, err = run_cli(
        [
            "patch",
            "--creep-model",
            "linear",
            "--creepage",
            "1e-3",
            "0",
            "0",
            "--json",
            "--normal-load",
            "50000",
        ]
    )
    assert code == 0, err
    d = json.loads(out)
    assert d["forces"]["Tx"] == pytest.approx(-d["f11"] * 1e-3, rel=1e-12)
    assert d["normal_load"] == 50000
    code, text, _ = run_cli(["patch", "--grid", "10", "10"])
    assert code == 0 and "Tx =" in text


@pytest.mark.parametrize(
    ("args", "word"),
    [
        (("--normal-load", "-5"), "normal_load"),
        (("--creepage", "nan", "0", "0"), "creepage"),
        (("--set", "material.friction_coefficient=0"), "friction_coefficient"),
        (("--set", "material.poisson_ratio=0.5"), "poisson_ratio"),
        (("--set", "support.profile_radius=-0.3"), "profile_radius"),
        (("--set", "material.youngs_modulus=0"), "youngs_modulus"),
    ],
)
def test_patch_bad_input_one_line_exit_2(run_cli, args, word):
    code, _, err = run_cli(["patch", *args])
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and word in lines[0] and "Traceback" not in err


def test_tables_to_file(run_cli, out_dir):
    path = out_dir / "t.md"
    code, _, err = run_cli(["tables", "--out", str(path)])
    assert code == 0, err
    assert path.read_text().count("## Table") == 4


@pytest.mark.parametrize("law", ["linear", "vermeulen-johnson", "fastsim"])
def test_patch_json_says_which_creep_coefficients_are_in_use(run_cli, law):
    """The Cooperrider set prescribes f = G pi a_e b_e / c per wheel: the linear and
    Vermeulen-Johnson laws use them (no spin terms; the linear law's forces are -f vx, -f vy),
    FASTSIM keeps Kalker's and says the prescribed pair is not used; the default set has none."""
    code, out, _ = run_cli(["patch", "--params", "cooperrider_bogie", "--model", law, "--json"])
    assert code == 0
    d = json.loads(out)
    used = d["creep_coefficients"]
    if law == "fastsim":
        assert used["kind"] == "kalker" and "not used by the fastsim law" in used["source"]
        assert used["f11"] == d["f11"]
        return
    assert used["kind"] == "prescribed" and "material.creep_coefficient" in used["source"]
    assert used["f22"] == pytest.approx(6.563e6 / 0.54219, rel=1e-5)
    assert used["f11"] == pytest.approx(6.563e6 / 0.60252, rel=1e-5)
    assert d["forces"]["Mz"] == 0.0
    if law == "linear":
        vx, vy = d["creepage"]["longitudinal"], d["creepage"]["lateral"]
        assert d["forces"]["Tx"] == pytest.approx(-used["f11"] * vx, rel=1e-12)
        assert d["forces"]["Ty"] == pytest.approx(-used["f22"] * vy, rel=1e-12)
    code, out, _ = run_cli(["patch", "--model", law, "--json"])
    assert json.loads(out)["creep_coefficients"]["kind"] == "kalker"
