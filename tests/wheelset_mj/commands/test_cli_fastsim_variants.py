"""``wheelset-mj patch --creep-model fastsim-...``: FASTSIM's variants selectable by name, the same
JSON keys as the default law, the numbers equal to the library's (``fastsim_variants``)."""

import json

import pytest

from contact_plugin.mechanics.fastsim_variants import FASTSIM_VARIANTS, make_variant_law


@pytest.mark.parametrize("name", sorted(FASTSIM_VARIANTS))
def test_patch_selects_each_variant(run_cli, name):
    code, out, err = run_cli(["patch", "--creep-model", name, "--grid", "16", "12", "--json"])
    assert code == 0, err
    d = json.loads(out)
    code, base, err = run_cli(["patch", "--json"])
    assert code == 0, err
    assert set(d) == set(json.loads(base))
    cr = d["creepage"]
    law = make_variant_law(name, 2.1e11, 0.3, grid=(16, 12))
    f = law.forces(d["a"], d["b"], d["normal_load"], d["friction_coefficient"],
                   cr["longitudinal"], cr["lateral"], cr["spin"])  # fmt: skip
    assert (d["forces"]["Tx"], d["forces"]["Ty"], d["forces"]["Mz"]) == pytest.approx(
        (f.tx, f.ty, f.mz), rel=1e-12
    )


def test_unknown_variant_is_a_usage_error(run_cli):
    code, _, err = run_cli(["patch", "--creep-model", "fastsim-cubic"])
    assert code == 2 and "fastsim-elliptic" in err
