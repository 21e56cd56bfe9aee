"""The component's creep-law dispatch (``component.forces.creep_law_nb``): Polach and the table
law from the model's data, a user-supplied cfunc law through its pointer, and the allocation-free
native kernel.

References: the laws' own classes and reference twins (``PolachLaw``, ``TableLaw``,
``polach_forces_ref``, ``table_forces_ref``, ``fastsim_ref``); Polach's closed-form limits
(O. Polach, Wear 258 (2005) 992-1000, eqs 4 and 9: initial slope (k_A + k_S)/2 times Kalker's
linear one, |T| -> mu(w) N at large creepage with mu(w) = mu0 ((1 - A) exp(-B w) + A)); Kalker's
linear law for the user law built to equal it.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import mujoco
import numpy as np
import pytest
from numba import cfunc

from contact_plugin.component.forces import (
    N_WHEEL_OUTPUTS,
    ContactParam,
    WheelOut,
    build_contact_setup,
    creep_law_nb,
    creep_law_ref,
    wheel_forces_law_nb,
    wheel_forces_nb,
    wheel_forces_ref,
)
from contact_plugin.component.law_data import (
    TABLE_HEADER,
    TABLE_LAYOUT,
    TableSlot,
    pack_table,
    table_creep_nb,
    table_creep_ref,
    unpack_table,
)
from contact_plugin.component.pairs import (
    PairSlot,
    declare_pairs,
    pair_block,
    pair_contact,
    pair_records,
    wheelset_pairs,
)
from contact_plugin.component.user_law import (
    USER_LAW_SIGNATURE,
    call_user_law_nb,
    call_user_law_ref,
    user_law,
)
from contact_plugin.errors import ContactInputError
from contact_plugin.mechanics.creep import (
    MODEL_USER,
    CreepModel,
    PolachLaw,
    creep_forces_nb,
)
from contact_plugin.mechanics.kalker import creep_coefficients, kalker_coefficients_nb
from contact_plugin.mechanics.polach import POLACH_DRY, POLACH_WET
from contact_plugin.mechanics.table_law import TableLaw, load_creep_table
from tests.paths import ROOT
from wheelset_mj.config.files import data_path
from wheelset_mj.config.params import load_params, reference_params
from wheelset_mj.errors import ScenarioError
from wheelset_mj.models.builder import WHEELSET_BODY, build_spec
from wheelset_mj.sim.simulation import Simulation

E, NU = 2.1e11, 0.3
A, B, N = 6.0e-3, 5.0e-3, 7.5e4  # semi-axes [m], normal load [N]: a/b = 1.2, inside the table
MU, SPEED = 0.3, 30.0


@pytest.fixture(scope="module")
def table():  # type: ignore[no-untyped-def]
    return load_creep_table(data_path("tables", "creep_table.npz"))


def _settings(model: CreepModel, polach=POLACH_DRY, table=None):  # type: ignore[no-untyped-def]
    """The contact settings of the reference set with the law's slots at (E, NU, MU, SPEED)."""
    setup = build_contact_setup(
        reference_params(), SPEED, model, polach=polach, table=table, fastsim_grid=(20, 20)
    )
    c = setup.contact.copy()
    c[ContactParam.E], c[ContactParam.NU], c[ContactParam.MU] = E, NU, MU
    return c, setup.law_data


CREEPAGES = [(1e-4, 2e-4, 0.05), (-2e-3, 1e-3, -0.4), (5e-3, -4e-3, 1.5), (0.05, 0.0, 0.0)]


@pytest.mark.parametrize("creepages", CREEPAGES)
@pytest.mark.parametrize("polach", [POLACH_DRY, POLACH_WET])
def test_polach_dispatch_equals_the_law_and_its_twin(creepages, polach):
    """The kernel reads k_A, k_S, A, B from the settings and V from ContactParam.SPEED: equal to
    ``PolachLaw`` (same set, same speed) and to the reference dispatch."""
    contact, law = _settings(CreepModel.POLACH, polach)
    vx, vy, sp = creepages
    got = creep_law_nb(contact, law, A, B, N, vx, vy, sp)
    want = PolachLaw(E, NU, polach, SPEED).forces(A, B, N, MU, vx, vy, sp)
    np.testing.assert_allclose(got, (want.tx, want.ty, want.mz, want.adhesion_fraction),
                               rtol=1e-12, atol=1e-9)  # fmt: skip
    np.testing.assert_allclose(got, creep_law_ref(contact, law, A, B, N, vx, vy, sp),
                               rtol=1e-12, atol=1e-9)  # fmt: skip


@pytest.mark.parametrize("creepages", [*CREEPAGES, (0.2, 0.1, 3.0)])
def test_table_dispatch_equals_the_table_law_and_its_twin(table, creepages):
    """The packed table in the law data: equal to ``TableLaw`` (inside the table, and its
    FASTSIM fallback outside, the last creepages) and to the reference dispatch."""
    contact, law = _settings(CreepModel.TABLE, table=table)
    vx, vy, sp = creepages
    got = creep_law_nb(contact, law, A, B, N, vx, vy, sp)
    want = TableLaw(E, NU, table).forces(A, B, N, MU, vx, vy, sp)
    np.testing.assert_allclose(got, (want.tx, want.ty, want.mz, want.adhesion_fraction),
                               rtol=1e-10, atol=1e-8)  # fmt: skip
    np.testing.assert_allclose(got, creep_law_ref(contact, law, A, B, N, vx, vy, sp),
                               rtol=1e-10, atol=1e-8)  # fmt: skip


def test_packed_table_round_trips_and_its_kernel_equals_its_twin(table):
    law = pack_table(table)
    back = unpack_table(law)
    for name in ("a_over_b", "xi", "eta", "phi", "values"):
        np.testing.assert_array_equal(getattr(back, name), getattr(table, name))
    g = E / (2 * (1 + NU))
    for vx, vy, sp in [*CREEPAGES, (0.2, 0.1, 3.0)]:
        fast = table_creep_nb(law, A, B, N, MU, g, NU, vx, vy, sp, 20, 20)
        slow = table_creep_ref(table, A, B, N, MU, g, NU, vx, vy, sp, 20, 20)
        np.testing.assert_allclose(fast, slow, rtol=1e-10, atol=1e-8)
    assert all(math.isnan(x) for x in table_creep_nb(law[:3], A, B, N, MU, g, NU, 1e-3, 0, 0,
                                                      20, 20))  # fmt: skip


def test_packed_table_at_the_pairs_a_over_b_is_read_for_that_a_over_b_only(table):
    """The setup packs the table interpolated at the pair's nominal a/b = A1/B1; the kernel
    reads it when a / b is that one (a = A1 N^(1/3), b = B1 N^(1/3), whatever N), the
    four-dimensional table for any other a/b (a profile pair's contact points); a packed
    array of another layout, or one too short for its header, gives NaN forces."""
    contact, law = _settings(CreepModel.TABLE, table=table)
    a1, b1 = contact[ContactParam.A1], contact[ContactParam.B1]
    assert law[TableSlot.LAYOUT] == TABLE_LAYOUT and law[TableSlot.AT_AB] == a1 / b1
    plane = table.xi.size * table.eta.size * table.phi.size * 4
    start = TABLE_HEADER + sum(x.size for x in (table.a_over_b, table.xi, table.eta, table.phi))
    marked = law.copy()
    marked[start : start + plane] = np.nan  # only the table at the pair's a/b
    g = E / (2 * (1 + NU))
    for n in (2e4, 7.3e4, 1.1e5):
        a, b = a1 * n ** (1 / 3), b1 * n ** (1 / 3)
        got = table_creep_nb(marked, a, b, n, MU, g, NU, 1e-3, -2e-4, 0.1, 20, 20)
        assert all(math.isnan(x) for x in got)
        want = table_creep_ref(table, a, b, n, MU, g, NU, 1e-3, -2e-4, 0.1, 20, 20)
        got = table_creep_nb(law, a, b, n, MU, g, NU, 1e-3, -2e-4, 0.1, 20, 20)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * MU * n)
        other = table_creep_nb(marked, a * 1.01, b, n, MU, g, NU, 1e-3, -2e-4, 0.1, 20, 20)
        assert all(math.isfinite(x) for x in other)
    back = unpack_table(law)
    np.testing.assert_array_equal(back.values, table.values)
    args = (A, B, N, MU, g, NU, 1e-3, 0.0, 0.0, 20, 20)
    former = np.concatenate([law[:5], law[TABLE_HEADER:]])  # the five-number header before
    for bad in (former, law[:-1], np.concatenate([law[:TableSlot.LAYOUT], [1.0],
                                                   law[TableSlot.LAYOUT + 1 :]])):  # fmt: skip
        assert all(math.isnan(x) for x in table_creep_nb(bad, *args))
    with pytest.raises(ContactInputError, match="outside the creep table"):
        pack_table(table, 6.0)


@pytest.mark.slow
def test_laws_with_data_give_nan_without_it_not_another_law():
    """``creep_forces_nb`` has no Polach set or table: NaN, never a silent other law."""
    for model in (CreepModel.POLACH, CreepModel.TABLE):
        got = creep_forces_nb(model.code, A, B, N, MU, E, NU, 1e-3, 0, 0, 20, 20, False)
        assert all(math.isnan(x) for x in got)
    contact, _ = _settings(CreepModel.TABLE, table=load_creep_table(
        data_path("tables", "creep_table.npz")))  # fmt: skip
    assert all(math.isnan(x) for x in creep_law_nb(contact, np.zeros(0), A, B, N, 1e-3, 0, 0))


@pytest.mark.parametrize("polach", [POLACH_DRY, POLACH_WET])
def test_polach_initial_slope_is_the_documented_one(polach):
    """Small creepage: dTx/dvx = -(k_A + k_S)/2 G a b c11 (Polach 2005 eq 4 linearised; the
    polach module's docstring), with the model's own set."""
    contact, law = _settings(CreepModel.POLACH, polach)
    vx = 1e-8
    tx = creep_law_nb(contact, law, A, B, N, vx, 0.0, 0.0)[0]
    coeffs = creep_coefficients(A, B, E, NU)
    slope = -(polach.k_a + polach.k_s) / 2 * coeffs.shear_modulus * A * B * coeffs.c11
    assert tx / vx == pytest.approx(slope, rel=1e-6)
    assert polach.k_s < polach.k_a  # the slope is below Kalker's: (k_A + k_S)/2 < 1


def test_polach_large_creepage_falls_to_a_mu0_and_uses_the_models_speed():
    """Gross sliding: |T| -> A mu0 N (mu(w) = mu0 ((1 - A) e^(-B w) + A), w = V s -> infinity);
    at moderate slip a larger V (the settings' SPEED) gives a lower friction, a lower |T|."""
    pp = POLACH_DRY
    contact, law = _settings(CreepModel.POLACH, pp)
    tx, ty, _, adhesion = creep_law_nb(contact, law, A, B, N, 3.0, 0.0, 0.0)
    assert math.hypot(tx, ty) == pytest.approx(pp.a_ratio * MU * N, rel=1e-3)
    assert adhesion == pytest.approx(0.0, abs=1e-3)
    slow = creep_law_nb(contact, law, A, B, N, 0.05, 0.0, 0.0)[0]
    contact[ContactParam.SPEED] = 2 * SPEED
    fast = creep_law_nb(contact, law, A, B, N, 0.05, 0.0, 0.0)[0]
    mu = [MU * ((1 - pp.a_ratio) * math.exp(-pp.b_decay * v * 0.05) + pp.a_ratio)
          for v in (SPEED, 2 * SPEED)]  # fmt: skip
    assert abs(fast) < abs(slow) and abs(fast / slow) == pytest.approx(mu[1] / mu[0], rel=0.05)


@pytest.mark.parametrize("support", ["track", "rollers"])
def test_table_wheel_kernel_equals_reference(table, support):
    params = reference_params().with_support(support)
    setup = build_contact_setup(params, 30.0, CreepModel.TABLE, table=table)
    qpos = np.array([0.0, 1e-3, setup.static_vertical - 2e-5, 1e-3, 0.0, 0.3])
    qvel = np.array([0.01, -0.05, 0.001, 0.02, -0.003, 30.0 / 0.46])
    fast = np.zeros((2, N_WHEEL_OUTPUTS))
    wheel_forces_law_nb(qpos, qvel, setup.geometry, setup.contact, setup.law_data,
                        setup.warm_start.copy(), fast)  # fmt: skip
    slow = wheel_forces_ref(qpos, qvel, setup.geometry, setup.contact, setup.warm_start.copy(),
                            setup.law_data)  # fmt: skip
    np.testing.assert_allclose(fast[:, :-1], slow[:, :-1], rtol=1e-9, atol=1e-9)
    assert np.all(fast[:, WheelOut.N] > 0) and np.all(np.abs(fast[:, WheelOut.TY]) > 0)
    bare = np.zeros((2, N_WHEEL_OUTPUTS))  # without its table: NaN, loudly
    wheel_forces_nb(qpos, qvel, setup.geometry, setup.contact, setup.warm_start.copy(), bare)
    assert np.all(np.isnan(bare[:, WheelOut.TX]))


def test_table_setup_errors_name_the_fix(table):
    with pytest.raises(ContactInputError, match="needs its table"):
        build_contact_setup(reference_params(), 30.0, CreepModel.TABLE)
    with pytest.raises(ContactInputError, match="0 < k_S <= k_A"):
        build_contact_setup(reference_params(), 30.0, CreepModel.POLACH,
                            polach=POLACH_DRY.__class__(0.2, 0.5, 0.4, 0.6, 0.5))  # fmt: skip


@pytest.mark.parametrize("law", ["polach", "table"])
@pytest.mark.parametrize("support", ["track", "rollers"])
def test_simulation_with_each_law_equals_its_python_reference(law, support):
    """0.1 s from a 2 mm lateral disturbance: the native component == the plain-Python
    reference callback of the same law, within 1e-10 m."""
    params = load_params().with_support(support)
    runs = []
    for compiled in (True, False):
        sim = Simulation(params, speed=30.0, creep_model=law, dt=5e-4, compiled=compiled)
        sim.reset(initial_lateral=2e-3, initial_yaw=1e-3)
        sim.step(200)
        runs.append(sim.data.qpos.copy())
    assert np.abs(runs[0] - runs[1]).max() < 1e-10
    assert abs(runs[0][1] - 2e-3) > 1e-5  # it moved


def test_polach_set_lives_in_the_model():
    """The Polach set is the pair's data: wet and dry give other runs; the slots hold them."""
    params = load_params()
    finals = {}
    for name, pp in (("dry", POLACH_DRY), ("wet", POLACH_WET)):
        sim = Simulation(params, speed=30.0, creep_model="polach", polach=pp, dt=5e-4)
        c = pair_contact(sim.model, 0)
        assert (c[ContactParam.POLACH_KA], c[ContactParam.POLACH_KS]) == (pp.k_a, pp.k_s)
        assert (c[ContactParam.POLACH_A], c[ContactParam.POLACH_B]) == (pp.a_ratio, pp.b_decay)
        sim.reset(initial_lateral=2e-3)
        sim.step(200)
        finals[name] = sim.data.qpos.copy()
    assert np.abs(finals["dry"] - finals["wet"]).max() > 1e-6


def test_table_is_stored_once_in_the_model(table):
    sim = Simulation(load_params(), speed=30.0, creep_model="table", dt=5e-4)
    block = pair_block(sim.model)
    starts = set()
    for k in range(2):
        from contact_plugin.component.pairs import HEADER_SIZE, PAIR_STRIDE

        row = block[HEADER_SIZE + k * PAIR_STRIDE :]
        starts.add(int(row[PairSlot.LAW]))
    (start,) = starts
    law = sim.setup.law_data
    assert int(row[PairSlot.LAW_SIZE]) == law.size
    np.testing.assert_array_equal(block[start : start + law.size], law)
    contact = sim.setup.contact
    assert law[TableSlot.AT_AB] == contact[ContactParam.A1] / contact[ContactParam.B1]


# ---- user-supplied laws -----------------------------------------------------------------------


@cfunc(USER_LAW_SIGNATURE)
def kalker_as_user_law(vx, vy, spin, a, b, normal_load, mu, g, nu, speed, out):  # type: ignore[no-untyped-def]
    """Kalker's linear law written as a user law, in the same operations as creep_forces_nb."""
    c11, c22, c23, c33 = kalker_coefficients_nb(a / b, nu)
    c2 = a * b
    c = math.sqrt(c2)
    f11, f22, f23, f33 = g * c2 * c11, g * c2 * c22, g * c2 * c * c23, g * c2 * c2 * c33
    out[0] = -f11 * vx
    out[1] = -f22 * vy - f23 * spin
    out[2] = f23 * vy - f33 * spin
    out[3] = 1.0


K_USER = 2.0e7  # [N] creep stiffness of the hand-checkable user law


@cfunc(USER_LAW_SIGNATURE)
def stiff_user_law(vx, vy, spin, a, b, normal_load, mu, g, nu, speed, out):  # type: ignore[no-untyped-def]
    """Tx = -K vx, Ty = -K vy, Mz = -K a b spin, adhesion = mu (a marker)."""
    out[0] = -K_USER * vx
    out[1] = -K_USER * vy
    out[2] = -K_USER * a * b * spin
    out[3] = mu


def test_user_law_call_equals_its_ctypes_twin():
    law = user_law(stiff_user_law)
    args = (1e-3, -2e-3, 0.3, A, B, N, MU, 8e10, NU, SPEED)
    fast = call_user_law_nb(law.address, *args)
    assert fast == call_user_law_ref(law.address, *args)
    assert fast == (-K_USER * 1e-3, K_USER * 2e-3, -K_USER * A * B * 0.3, MU)


def test_user_law_equal_to_kalker_is_bit_identical_to_the_builtin_linear_law():
    params = load_params().with_support("rollers")
    runs = []
    for creep_law in (None, kalker_as_user_law):
        sim = Simulation(params, speed=30.0, dt=5e-4, creep_law=creep_law)
        sim.reset(initial_lateral=2e-3, initial_yaw=1e-3)
        sim.step(400)
        runs.append((sim.data.qpos.copy(), np.array(pair_records(sim.data, 2))))
    assert pair_contact(sim.model, 0)[ContactParam.MODEL] == MODEL_USER
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    np.testing.assert_array_equal(runs[0][1], runs[1][1])


def test_a_different_user_law_gives_the_hand_computed_forces():
    """declare_pairs(..., creep_law=cfunc) on a user's spec: each record's forces are the
    user law's of the record's own creepages and patch (checked by hand), not Kalker's."""
    params = load_params()
    setup = build_contact_setup(params, 30.0)
    spec = build_spec(params, 5e-4)
    model = declare_pairs(spec, wheelset_pairs(WHEELSET_BODY, setup), creep_law=stiff_user_law)
    ref = Simulation(params, speed=30.0, dt=5e-4)
    ref.reset(initial_lateral=2e-3)
    data = mujoco.MjData(model)
    data.qpos[:], data.qvel[:] = ref.data.qpos, ref.data.qvel
    from contact_plugin.component.native import install_native

    install_native()
    mujoco.mj_forward(model, data)
    rec = np.array(pair_records(data, 2))
    assert np.all(rec[:, WheelOut.N] > 0)
    np.testing.assert_array_equal(rec[:, WheelOut.TX], -K_USER * rec[:, WheelOut.VX])
    np.testing.assert_array_equal(rec[:, WheelOut.TY], -K_USER * rec[:, WheelOut.VY])
    np.testing.assert_array_equal(
        rec[:, WheelOut.MZ],
        -K_USER * rec[:, WheelOut.A] * rec[:, WheelOut.B] * rec[:, WheelOut.SPIN],
    )
    np.testing.assert_array_equal(rec[:, WheelOut.ADHESION], params.material.friction_coefficient)
    linear = np.array(pair_records(ref.data, 2))
    assert np.all(np.abs(rec[:, WheelOut.TY] - linear[:, WheelOut.TY]) > 1.0)


def test_user_law_errors_name_the_fix():
    def plain(*args):  # type: ignore[no-untyped-def]
        return 0.0

    with pytest.raises(ContactInputError, match="not a numba cfunc"):
        user_law(plain)
    from numba import types

    @cfunc(types.float64(types.float64))
    def other(x):  # type: ignore[no-untyped-def]
        return x

    with pytest.raises(ContactInputError, match="USER_LAW_SIGNATURE"):
        user_law(other)
    with pytest.raises(ScenarioError, match="not a numba cfunc"):
        Simulation(load_params(), speed=30.0, creep_law=plain)


# ---- the native kernel: allocation-free, cached ------------------------------------------------

_ALLOCATIONS = """
import json, mujoco
from numba.core.runtime import rtsys
from wheelset_mj.config.params import load_params
from wheelset_mj.sim.simulation import Simulation
from contact_plugin.component.native import native_callback, pairs_passive_nb
out = {}
for law in ("linear", "fastsim", "polach", "table"):
    sim = Simulation(load_params(), speed=30.0, creep_model=law, dt=5e-4)
    sim.step(2)
    before = rtsys.get_allocation_stats().alloc
    mujoco.mj_step(sim.model, sim.data, 50)
    out[law] = rtsys.get_allocation_stats().alloc - before
# the kernel from the cache: itself, or inside the cached cfunc (kernel_cache.cached_cfunc)
out["hits"] = sum(pairs_passive_nb.stats.cache_hits.values()) + native_callback().cache_hits
print(json.dumps(out))
"""


@pytest.mark.slow
def test_native_kernel_allocates_nothing_per_step_and_loads_from_the_cache():
    """NRT allocation count over 50 steps (NUMBA_NRT_STATS=1), in a fresh process that loads
    the kernels from numba's cache (the table law's data is model data, not a frozen global).
    Every law allocates nothing, the table law's interpolation included (its weights are
    returned as numbers, not arrays)."""
    env = dict(os.environ, NUMBA_NRT_STATS="1")
    results = []
    for _ in range(2):  # the first may compile and write the cache, the second must load it
        out = subprocess.run([sys.executable, "-c", _ALLOCATIONS], capture_output=True,
                             text=True, env=env, check=True)  # fmt: skip
        results.append(json.loads(out.stdout.strip().splitlines()[-1]))
    got = results[-1]
    assert got["linear"] == got["fastsim"] == got["polach"] == got["table"] == 0
    assert got["hits"] >= 1


@pytest.mark.slow
def test_bifurcation_with_polach_classifies_decay_and_limit_cycle(tmp_path):
    """``bifurcation --creep-model polach`` (Polach's dry set): centred running at 60 m/s
    (both branches decay), hunting at 130 m/s (limit cycles), above the linear critical speed
    of this suspension (about 100 m/s); the JSON names the law."""
    out = subprocess.run(
        [sys.executable, "-m", "wheelset_mj.cli", "bifurcation", "--set",
         "suspension.longitudinal_stiffness=5e5", "--set", "suspension.lateral_stiffness=1e6",
         "--speeds", "60:130:70", "--creep-model", "polach", "--duration", "2", "--jobs", "1",
         "--json"],
        capture_output=True, text=True, cwd=tmp_path,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["creep_model"] == "polach"
    low, high = d["points"]
    assert low["small"]["kind"] == low["large"]["kind"] == "decayed" and not low["hunting"]
    assert high["small"]["kind"] == high["large"]["kind"] == "limit_cycle" and high["hunting"]
    assert d["nonlinear_critical_bracket"] == [60.0, 130.0]


@pytest.mark.parametrize("law", ["polach", "table"])
def test_profile_pairs_run_the_law_of_the_simulation(law):
    """A [profiles] set (S1002/UIC60): the profile pairs take the law's slots and data
    (``forces.with_law``); each contact's record equals ``profile_wheel_ref`` of that law."""
    from contact_plugin.component.profile_law import (
        CONTACT_REGION,
        N_CONTACT_OUTPUTS,
        profile_wheel_law_nb,
        profile_wheel_ref,
    )
    from contact_plugin.geometry.contact import rotation_from_angles
    from contact_plugin.geometry.exact import N_OUT
    from contact_plugin.geometry.profiles.kinematics import constrained_pose
    from contact_plugin.geometry.profiles.setup import MAX_CONTACTS
    from contact_plugin.mechanics.hertz_table import hertz_table

    sim = Simulation(load_params("s1002_uic60"), speed=30.0, creep_model=law, dt=2e-4)
    pc, setup = sim.profile, sim.setup
    assert pc is not None and setup.creep_model is CreepModel(law)
    assert pair_contact(sim.model, 0)[ContactParam.MODEL] == CreepModel(law).code
    w, phi = constrained_pose(pc.setup, 0.001, 0.002, tab=pc.table)
    centre, rot = np.array([0.0, 0.001, w - 1e-4]), rotation_from_angles(phi, 0.002)
    linvel, angvel = np.array([0.01, -0.05, 0.002]), np.array([0.01, 30.0 / 0.46 + 0.1, -0.02])
    for side in (0, 1):
        region, record = np.zeros(CONTACT_REGION), np.zeros(N_WHEEL_OUTPUTS)
        n = profile_wheel_law_nb(
            centre, rot, linvel, angvel, side, setup.geometry, setup.contact, setup.law_data,
            pc.table, hertz_table(), np.zeros((MAX_CONTACTS, N_OUT)),
            np.zeros(len(setup.contact)), region, record,
        )  # fmt: skip
        rows, rec_ref = profile_wheel_ref(
            centre, rot, linvel, angvel, side, setup.geometry, setup.contact, pc.table,
            setup.law_data,
        )  # fmt: skip
        assert n == len(rows) >= 1 and record[WheelOut.N] > 0
        got = region[1 : 1 + n * N_CONTACT_OUTPUTS].reshape(n, N_CONTACT_OUTPUTS)
        np.testing.assert_allclose(got, rows, rtol=1e-8, atol=1e-9)
    sim.step(50)
    assert np.all(np.isfinite(pair_records(sim.data, 2)))


def test_a_user_law_run_is_named_after_it():
    sim = Simulation(load_params(), speed=30.0, creep_law=stiff_user_law)
    assert sim.law_name == "user:stiff_user_law"
    assert sim.run(0.01).creep_model == "user:stiff_user_law"


@pytest.mark.parametrize("law", ["polach", "table"])
def test_batch_in_two_threads_equals_single_runs(law):
    """mujoco.batch.Batch (2 threads, per-data scratch in userdata, the law's data in the
    shared model) == single mj_step loops, bit for bit."""
    from mujoco.batch import Batch

    from contact_plugin.component.native import install_native

    sim = Simulation(load_params(), speed=30.0, creep_model=law, dt=5e-4)
    starts = []
    for v0 in (1e-3, 2e-3, -1e-3, 3e-3):
        sim.reset(initial_lateral=v0)
        starts.append((sim.data.qpos.copy(), sim.data.qvel.copy()))
    install_native()
    singles = []
    for qpos, qvel in starts:
        d = mujoco.MjData(sim.model)
        d.qpos[:], d.qvel[:], d.xfrc_applied[:] = qpos, qvel, sim.data.xfrc_applied
        mujoco.mj_step(sim.model, d, 200)
        singles.append(d.qpos.copy())
    batch = Batch(sim.model, len(starts), nthread=2)
    batch.bind("qpos")[:] = [s[0] for s in starts]
    batch.bind("qvel")[:] = [s[1] for s in starts]
    batch.bind("xfrc_applied")[:] = sim.data.xfrc_applied
    batch.step(nstep=200)
    np.testing.assert_array_equal(batch.bind("qpos"), np.array(singles))


def test_a_block_of_another_layout_version_is_refused_and_left_untouched():
    """A model saved with an older block (version 1: no law slots) must not be misread: the
    kernel leaves it untouched, the Python side names the fix."""
    from contact_plugin.component.native import install_native
    from contact_plugin.component.pairs import BlockHeader

    sim = Simulation(load_params(), speed=30.0, dt=5e-4)
    m, d = sim.model, sim.data
    m.numeric_data[BlockHeader.VERSION] = 1.0
    install_native()
    d.qfrc_passive[:] = 0.0
    mujoco.mj_forward(m, d)
    mujoco.set_mjcb_passive(None)
    plain = mujoco.MjData(m)
    plain.qpos[:], plain.qvel[:] = d.qpos, d.qvel
    mujoco.mj_forward(m, plain)
    install_native()
    np.testing.assert_array_equal(d.qfrc_passive, plain.qfrc_passive)
    with pytest.raises(ContactInputError, match="declare the pairs again"):
        pair_block(m)


@pytest.mark.parametrize("model", [m for m in CreepModel if m.scalar])
def test_scalar_laws_through_the_dispatch_equal_creep_forces_nb_exactly(model):
    """The scalar laws (FASTSIM by its own allocation-free branch) are creep_forces_nb's."""
    contact, law = _settings(model)
    for vx, vy, sp in CREEPAGES:
        got = creep_law_nb(contact, law, A, B, N, vx, vy, sp)
        assert got == creep_forces_nb(model.code, A, B, N, MU, E, NU, vx, vy, sp, 20, 20, False)


def test_readme_user_law_example_runs(capsys):
    """README's 'A creep law of your own' block runs as written and names the law."""
    import re

    readme = (ROOT / "README.md").read_text()
    blocks = [b for b in re.findall(r"```python\n(.*?)```", readme, flags=re.S)
              if "USER_LAW_SIGNATURE" in b]  # fmt: skip
    assert len(blocks) == 1
    exec(compile(blocks[0], "README.md", "exec"), {})
    assert capsys.readouterr().out.strip().splitlines()[-1] == "user:stiff_law"
