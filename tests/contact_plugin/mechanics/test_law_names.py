"""The law names the command line offers (``contact_plugin.mechanics.law_names``) are the laws'
own: the variants' and Polach's sets' keys, and the Enums re-exported where they were."""

from __future__ import annotations

import subprocess
import sys

from contact_plugin.mechanics import creep, law_names
from contact_plugin.mechanics.fastsim_variants import FASTSIM_VARIANTS
from contact_plugin.mechanics.polach import POLACH_SETS


def test_variant_and_polach_set_names_are_the_laws_keys():
    assert tuple(FASTSIM_VARIANTS) == law_names.FASTSIM_VARIANT_NAMES
    assert tuple(POLACH_SETS) == law_names.POLACH_SET_NAMES


def test_the_enums_are_the_ones_creep_re_exports():
    assert creep.CreepModel is law_names.CreepModel and creep.CreepLaw is law_names.CreepLaw
    assert creep.MODEL_TABLE == law_names.MODEL_TABLE == law_names.CreepModel.TABLE.code


def test_law_names_import_neither_numba_nor_numpy():
    probe = (
        "import sys\n"
        "import contact_plugin.mechanics.law_names, contact_plugin.geometry.models\n"
        "print(sorted(m for m in ('numba', 'numpy', 'mujoco') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    assert out.stdout.strip() == "[]", out.stderr
