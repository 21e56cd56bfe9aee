"""``wheelset-mj patch --creep-model exact|polach|table|fastrip`` (same JSON keys as the default
FASTSIM patch) and ``wheelset-mj creep-curve``, in-process through the ``run_cli`` fixture."""

import json
import math

import pytest

from contact_plugin.mechanics.exact.solver import exact_rolling
from contact_plugin.mechanics.kalker import creep_coefficients
from wheelset_mj.commands.creep_curve import parse_range
from wheelset_mj.config.params import reference_params
from wheelset_mj.errors import ScenarioError


def _keys(d):
    return {k: (_keys(v) if isinstance(v, dict) else None) for k, v in d.items()}


@pytest.mark.parametrize("model", ["exact", "polach", "fastrip"])
def test_patch_models_keep_the_keys(run_cli, model):
    code, out, _ = run_cli(["patch", "--support", "rollers", "--json"])
    assert code == 0
    base = json.loads(out)
    code, out, err = run_cli(["patch", "--support", "rollers", "--creep-model", model, "--json"])
    assert code == 0, err
    got = json.loads(out)
    assert _keys(got) == _keys(base)
    assert got["forces"]["Tx"] < 0 and got["forces"]["Ty"] < 0  # vx, vy > 0


def test_patch_exact_is_the_solver(run_cli):
    code, out, _ = run_cli(
        ["patch", "--support", "track", "--creep-model", "exact", "--grid", "12", "12", "--json"]
    )
    assert code == 0
    d = json.loads(out)
    cr = d["creepage"]
    e, nu = 2.1e11, 0.3  # the reference parameter set's material
    r = exact_rolling(
        d["a"], d["b"], d["normal_load"], d["friction_coefficient"], e, nu,
        cr["longitudinal"], cr["lateral"], cr["spin"], grid=(12, 12),
    )  # fmt: skip
    assert d["forces"]["Tx"] == pytest.approx(r.tx, rel=1e-12)
    assert d["adhesion_fraction"] == pytest.approx(r.adhesion_fraction, rel=1e-12)


@pytest.mark.parametrize("support", ["track", "rollers"])
def test_patch_fastrip_at_small_creepage_is_kalkers_linear_theory(run_cli, support):
    """FaStrip's strip coefficients are chosen so that its tractions integrate to Kalker's
    linear theory at small creepage (fastrip module docstring): Tx = -G a b C11 vx and
    Ty = -G a b C22 vy - G c^3 C23 phi, c = sqrt(a b); on 20 x 20 within 1 % (the midpoint rule
    over the strips alone is 1/(2 ny^2) = 0.125 %)."""
    vx, vy, spin = 1e-5, 1e-5, 1e-3
    code, out, err = run_cli(
        ["patch", "--support", support, "--creep-model", "fastrip", "--creepage", vx, vy, spin,
         "--json"]
    )  # fmt: skip
    assert code == 0, err
    d = json.loads(out)
    m = reference_params().material
    g = m.youngs_modulus / (2 * (1 + m.poisson_ratio))
    ab = d["a"] * d["b"]
    assert d["forces"]["Tx"] == pytest.approx(-g * ab * d["c11"] * vx, rel=0.01)
    ty = -g * ab * d["c22"] * vy - g * ab**1.5 * d["c23"] * spin
    assert d["forces"]["Ty"] == pytest.approx(ty, rel=0.01)
    assert d["adhesion_fraction"] > 0.99


def test_creep_curve_fastrip_slides_where_the_strip_theory_says(run_cli):
    """``creep-curve --creep-model fastrip``: pure vx, the strips' slip length d = a |kx vx| with
    kx = -2 G C11 / (pi^2 mu p0), p0 = 3 N / (2 pi a b) (fastrip module docstring), so every
    strip slides from vx* = pi^2 mu p0 / (2 G C11) on (p0 within 1/(2 ny^2) = 0.125 % of
    3 N / (2 pi a b): ``fastrip.peak_pressure``). At 0.9 vx* the central strips (h_j > 0.9 a)
    still adhere; at 1.8 vx* none does and each cell carries mu p, whose sum is exactly mu N."""
    code, out, _ = run_cli(["patch", "--support", "rollers", "--json"])
    assert code == 0
    d = json.loads(out)
    m = reference_params().material
    co = creep_coefficients(d["a"], d["b"], m.youngs_modulus, m.poisson_ratio)
    p0 = 3 * d["normal_load"] / (2 * math.pi * d["a"] * d["b"])
    v_star = math.pi**2 * d["friction_coefficient"] * p0 / (2 * co.shear_modulus * co.c11)
    code, out, err = run_cli(
        ["creep-curve", "--support", "rollers", "--creep-model", "fastrip", "--creepage-axis", "x",
         "--range", f"0:{1.8 * v_star!r}:{0.9 * v_star!r}", "--json"]
    )  # fmt: skip
    assert code == 0, err
    c = json.loads(out)
    assert c["model"] == "fastrip" and list(c["curves"]) == ["fastrip"]
    zero, partial, full = c["curves"]["fastrip"]
    mu_n = c["friction_coefficient"] * c["normal_load"]
    assert zero["Tx"] == 0.0 and zero["adhesion_fraction"] == pytest.approx(1.0)
    assert partial["adhesion_fraction"] > 0.0 and -mu_n < partial["Tx"] < 0.0
    assert full["adhesion_fraction"] == 0.0
    assert full["Tx"] == pytest.approx(-mu_n, rel=1e-9)
    assert full["Ty"] == 0.0


def test_creep_curve_json_and_plot(run_cli, tmp_path):
    png = tmp_path / "c.png"
    code, out, err = run_cli(
        ["creep-curve", "--support", "rollers", "--creep-model", "polach", "--creepage-axis", "x",
         "--range", "0:0.004:0.001", "--json", "--plot", str(png)]
    )  # fmt: skip
    assert code == 0, err
    d = json.loads(out)
    pts = d["curves"]["polach"]
    assert [p["creepage"] for p in pts] == pytest.approx([0, 0.001, 0.002, 0.003, 0.004])
    assert pts[0]["Tx"] == 0.0 and all(p["Tx"] < 0 for p in pts[1:])
    assert all(abs(p["Tx"]) <= d["friction_coefficient"] * d["normal_load"] for p in pts)
    assert png.stat().st_size > 1000


def test_creep_curve_bad_range_is_one_line(run_cli):
    code, _, err = run_cli(["creep-curve", "--range", "0:1"])
    assert code == 2 and "--range" in err and len(err.strip().splitlines()) == 1


def test_parse_range():
    assert parse_range("0:1:0.25") == pytest.approx([0, 0.25, 0.5, 0.75, 1.0])
    assert parse_range("-2:-2:1") == pytest.approx([-2.0])
    for bad in ("1:0:1", "0:1:0", "a:b:c", f"0:{math.inf}:1", "0:1e6:1e-3"):
        with pytest.raises(ScenarioError):
            parse_range(bad)
