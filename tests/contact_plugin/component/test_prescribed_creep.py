"""Prescribed linear creep coefficients (``MaterialParams.creep_coefficient_*``, packed in
``ContactParam.CREEP_F11``/``CREEP_F22``): the linear and Vermeulen-Johnson laws use them in
place of Kalker's at the patch, with no spin terms, as the Cooperrider benchmark prescribes
(f = G pi a_e b_e / c: c = 0.54219 on the lateral, 0.60252 on the longitudinal creepage)."""

from __future__ import annotations

import dataclasses

import pytest

from contact_plugin.component.forces import (
    ContactParam,
    build_contact_setup,
    creep_law_nb,
    creep_law_ref,
)
from contact_plugin.errors import ContactInputError
from contact_plugin.mechanics.creep import CreepModel
from contact_plugin.mechanics.vermeulen_johnson import saturation_ratio
from wheelset_mj.config.params import load_params, reference_params
from wheelset_mj.errors import ParameterError

G_PI_AB = 6.563e6  # [N], Hassard's worksheet (Kaas-Petersen's G pi a_e b_e as printed)
A, B, N = 6.578e-3, 3.934e-3, 1.0e4 / 0.15


@pytest.fixture(scope="module")
def cooperrider():
    return load_params("cooperrider_bogie")


def test_the_benchmark_set_prescribes_g_pi_ab_over_c(cooperrider) -> None:
    m = cooperrider.material
    assert m.prescribed_creep
    assert m.creep_coefficient_lateral == pytest.approx(G_PI_AB / 0.54219, rel=1e-5)
    assert m.creep_coefficient_longitudinal == pytest.approx(G_PI_AB / 0.60252, rel=1e-5)
    mu_n = cooperrider.normal_load_per_wheel * m.friction_coefficient
    assert mu_n == pytest.approx(1e4, rel=1e-5)


@pytest.mark.parametrize("law", [CreepModel.LINEAR, CreepModel.VERMEULEN_JOHNSON])
def test_laws_use_the_prescribed_coefficients_without_spin(cooperrider, law) -> None:
    setup = build_contact_setup(cooperrider, 60.0, law)
    c = setup.contact
    f11, f22 = c[ContactParam.CREEP_F11], c[ContactParam.CREEP_F22]
    assert (f11, f22) == (
        cooperrider.material.creep_coefficient_longitudinal,
        cooperrider.material.creep_coefficient_lateral,
    )
    for vx, vy, spin in ((1e-4, -2e-4, 0.3), (2e-3, 1e-3, 0.0), (-0.01, 0.02, 1.0)):
        got = creep_law_nb(c, setup.law_data, A, B, N, vx, vy, spin)
        ref = creep_law_ref(c, setup.law_data, A, B, N, vx, vy, spin)
        tx, ty = -f11 * vx, -f22 * vy
        if law is CreepModel.VERMEULEN_JOHNSON:
            t = (tx * tx + ty * ty) ** 0.5
            scale = 1e4 * saturation_ratio(t / 1e4) / t
            tx, ty = scale * tx, scale * ty
        assert got[:3] == pytest.approx((tx, ty, 0.0), rel=1e-9, abs=1e-9)
        assert ref[:3] == pytest.approx(got[:3], rel=1e-12, abs=1e-9)


def test_other_laws_and_other_sets_keep_kalkers(cooperrider) -> None:
    """FASTSIM ignores the prescribed pair; a set without the keys packs zeros (Kalker's)."""
    setup = build_contact_setup(reference_params(), 30.0, CreepModel.LINEAR)
    assert setup.contact[ContactParam.CREEP_F11] == 0.0
    kalker = dataclasses.replace(
        cooperrider,
        material=dataclasses.replace(
            cooperrider.material, creep_coefficient_longitudinal=0.0, creep_coefficient_lateral=0.0
        ),
    )
    for law in (CreepModel.FASTSIM, CreepModel.VERMEULEN_JOHNSON):
        with_set = build_contact_setup(cooperrider, 60.0, law)
        without = build_contact_setup(kalker, 60.0, law)
        args = (A, B, N, 1e-4, 2e-4, 0.1)
        same = creep_law_nb(with_set.contact, with_set.law_data, *args) == creep_law_nb(
            without.contact, without.law_data, *args
        )
        assert same == (law is CreepModel.FASTSIM)


def test_bad_coefficients_are_one_line_errors(cooperrider) -> None:
    with pytest.raises(ParameterError, match="material.creep_coefficient_lateral") as err:
        cooperrider.with_overrides({"material.creep_coefficient_lateral": -1.0})
    assert "\n" not in str(err.value)
    with pytest.raises(ContactInputError, match="creep_coefficient_longitudinal"):
        from contact_plugin.records import ContactParamSet

        ContactParamSet(
            cooperrider.wheelset, cooperrider.support,
            dataclasses.replace(cooperrider.material, creep_coefficient_longitudinal=float("nan")),
            cooperrider.flange, 6e4,
        )  # fmt: skip
