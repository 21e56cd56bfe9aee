"""Every public compiled kernel of contact_plugin has a readable twin that a test holds it equal to.

``TWINS`` names, for each public compiled function (a numba dispatcher or cfunc, whatever its
name), its twin and the one test function that compares them (an entry naming only a file or a
prefix is refused); a building block of a registered kernel names the twin and test of the
kernel that calls it. A new kernel without an entry fails
``test_every_public_kernel_has_a_registered_twin``; the kernels no other test compares
directly are compared here.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

import contact_plugin

ROOT = Path(__file__).resolve().parents[1]
HERE = "tests/test_twins.py"
LAWS = "tests/contact_plugin/component/test_component_laws.py"
PROFILES = "tests/contact_plugin/geometry/profiles/test_profiles.py"
PROFILE_LAW = "tests/wheelset_mj/sim/test_profile_dynamics.py::test_profile_law_nb_equals_ref"
TABLE = "tests/contact_plugin/mechanics/test_table_law_kernel.py"
POLACH = "tests/contact_plugin/mechanics/test_polach.py::test_twins_agree"
EXACT = "tests/contact_plugin/mechanics/exact/test_exact.py"
GEOMETRY = (
    "tests/contact_plugin/geometry/test_geometry_exact.py::test_numba_kernel_equals_reference_twin"
)
FASTRIP = "tests/contact_plugin/mechanics/test_fastrip.py::test_kernel_equals_its_twin"
FRAME = (
    "tests/contact_plugin/geometry/test_geometry_exact.py::"
    "test_wheel_contact_frame_equals_wheel_contact_and_its_twin"
)
FASTSIM = "tests/contact_plugin/mechanics/test_fastsim.py::test_numba_equals_numpy"

# kernel (module.function) -> (twin, the test file::function that holds them equal)
TWINS: dict[str, tuple[str, str]] = {
    "mechanics.fastrip.fastrip_nb": (
        "fastrip_ref",
            "tests/contact_plugin/mechanics/test_fastrip.py::"
            "test_kernel_equals_its_twin"),
    "mechanics.fastrip.fastrip_forces_nb": (
        "fastrip_ref",
            "tests/contact_plugin/mechanics/test_fastrip.py::"
            "test_kernel_equals_its_twin"),
    "geometry.profiles.search.profile_contacts_nb": (
        "profile_contacts_ref",
        "tests/contact_plugin/geometry/profiles/test_profiles_search.py::test_table_equals_online",
    ),
    "geometry.profiles.smooth.bspline_eval_nb": (
        "bspline_eval_ref", f"{PROFILES}::test_spline_fit_and_compiled_twin"),
    "geometry.profiles.smooth.bspline_value_nb": (
        "bspline_eval_ref", f"{PROFILES}::test_spline_fit_and_compiled_twin"),
    "geometry.creepage.relative_velocity_nb": (
        "relative_velocity_ref", f"{HERE}::test_relative_velocity_kernel_equals_its_twin"),
    "component.forces.body_state_nb": (
        "body_state_ref",
        "tests/wheelset_mj/models/test_model.py::"
        "test_angular_velocity_of_the_joint_chain_matches_mujoco"),
    "component.forces.contact_law_nb": (
        "wheel_forces_ref",
        "tests/contact_plugin/component/test_forces.py::test_compiled_kernel_equals_reference",
    ),
    "component.forces.wheel_forces_nb": (
        "wheel_forces_ref",
        "tests/contact_plugin/component/test_forces.py::test_compiled_kernel_equals_reference",
    ),
    "component.forces.flange_force_nb": (
        "flange_force", f"{HERE}::test_flange_force_kernel_equals_its_twin"),
    "component.native.apply_ft_nb": (
        "mujoco.mj_applyFT", f"{HERE}::test_apply_ft_kernel_equals_mujocos_mj_applyft"),
    "geometry.support_motion.support_frame_nb": (
        "support_frame_ref",
        "tests/contact_plugin/geometry/test_support_motion.py::"
        "test_support_frame_kernel_equals_its_twin"),
    "geometry.support_motion.moved_support_nb": (
        "reference_passive",
        "tests/contact_plugin/test_reference_kernel.py::"
        "test_the_kernel_equals_its_independent_reference"),
    "geometry.support_motion.to_support_nb": (
        "reference_passive",
        "tests/contact_plugin/test_reference_kernel.py::"
        "test_the_kernel_equals_its_independent_reference"),
    "geometry.support_motion.vector_to_track_nb": (
        "reference_passive",
        "tests/contact_plugin/test_reference_kernel.py::"
        "test_the_kernel_equals_its_independent_reference"),
    "geometry.support_motion.record_to_track_nb": (
        "reference_passive",
        "tests/contact_plugin/test_reference_kernel.py::"
        "test_the_kernel_equals_its_independent_reference"),
    "component.native.pairs_passive_nb": (
        "reference_passive",
        "tests/contact_plugin/test_reference_kernel.py::"
        "test_the_kernel_equals_its_independent_reference",
    ),
    "component.profile_law.profile_wheel_nb": (
        "profile_wheel_ref", PROFILE_LAW),
    "component.profile_law.profile_wheel_law_nb": ("profile_wheel_ref", PROFILE_LAW),
    "component.profile_law.patch_constants": ("profile_wheel_ref", PROFILE_LAW),
    "component.forces.creep_law_nb": (
        "creep_law_ref", f"{LAWS}::test_polach_dispatch_equals_the_law_and_its_twin"),
    "component.forces.wheel_forces_law_nb": (
        "wheel_forces_ref", f"{LAWS}::test_table_wheel_kernel_equals_reference"),
    "component.law_data.table_creep_nb": (
        "table_creep_ref", f"{LAWS}::test_packed_table_round_trips_and_its_kernel_equals_its_twin"),
    "component.user_law.call_user_law_nb": (
        "call_user_law_ref", f"{LAWS}::test_user_law_call_equals_its_ctypes_twin"),
    "mechanics.table_law.table_law_nb": (
        "table_law_ref", f"{TABLE}::test_table_law_kernel_equals_its_twin"),
    "mechanics.table_law.table_law_at_nb": (
        "table_law_ref", f"{TABLE}::test_table_law_at_nb_equals_the_former_kernel_and_its_twin"),
    "mechanics.table_law.table_forces_nb": (
        "table_forces_ref",
        "tests/contact_plugin/mechanics/test_table_law.py::"
        "test_multilinear_field_is_reproduced_and_twins_agree",
    ),
    "mechanics.hertz.hertz_normal_force_nb": (
        "hertz_normal_force",
        "tests/contact_plugin/mechanics/test_hertz.py::test_force_approach_law_and_numba_twin",
    ),
    "mechanics.hertz.hertz_semi_axes_nb": (
        "hertz_patch", f"{HERE}::test_hertz_semi_axes_kernel_equals_hertz_patch"),
    "mechanics.kalker.kalker_coefficients_nb": (
        "kalker_coefficients",
        "tests/contact_plugin/mechanics/test_kalker.py::"
        "test_interpolation_matches_numpy_twin_and_is_continuous",
    ),
    "mechanics.kalker.linear_creep_forces_nb": (
        "linear_creep_forces", f"{HERE}::test_linear_law_kernel_equals_its_twin"),
    "mechanics.vermeulen_johnson.vermeulen_johnson_forces_nb": (
        "vermeulen_johnson_forces_ref",
        "tests/contact_plugin/mechanics/test_vermeulen_johnson.py::"
        "test_compiled_law_equals_reference_twin",
    ),
    "mechanics.fastsim.fastsim_forces_nb": (
        "fastsim_ref", "tests/contact_plugin/mechanics/test_fastsim.py::test_numba_equals_numpy"),
    "mechanics.fastsim.fastsim_full_nb": (
        "fastsim_ref", f"{HERE}::test_fastsim_full_output_equals_its_twin"),
    "mechanics.exact.grid.slip_matrix_rows_nb": (
        "slip_matrix_reference",
        "tests/contact_plugin/mechanics/exact/test_exact_coefficients.py::"
        "test_slip_matrix_rows_are_the_dense_rows",
    ),
    "mechanics.table_law.rigid_slip_limit_nb": (
        "rigid_slip_limit_ref",
        "tests/contact_plugin/mechanics/test_table_law.py::"
        "test_rigid_slip_limit_closed_forms_and_twin",
    ),
    "mechanics.fastsim_scratch.stack_vector": (  # a building block of strip_march_nb
        "fastsim_ref",
        "tests/contact_plugin/test_fastsim_blocks.py::"
        "test_block_march_equals_the_scalar_march_and_the_numpy_twin",
    ),
    "mechanics.fastsim_scratch.stack_empty_2d": (  # a building block of strip_march_nb
        "fastsim_ref",
        "tests/contact_plugin/test_fastsim_blocks.py::"
        "test_block_march_equals_the_scalar_march_and_the_numpy_twin",
    ),
    "mechanics.fastsim.strip_march_nb": (
        "fastsim_ref",
        "tests/contact_plugin/mechanics/test_fastsim_march.py::test_march_equals_its_numpy_twin",
    ),
    "mechanics.fastsim_variants.fastsim_variant_nb": (
        "fastsim_variant_ref",
        "tests/contact_plugin/mechanics/test_fastsim_variants.py::"
        "test_kernel_equals_its_numpy_twin",
    ),
    "mechanics.hertz_table.hertz_table_nb": (
        "hertz_table_ref",
        "tests/contact_plugin/mechanics/test_hertz_table.py::"
        "test_table_equals_hertz_shape_over_the_curvature_range",
    ),
    "mechanics.creep.saturated_creep_forces_nb": (
        "saturated_creep_forces_nb.py_func",
        "tests/faults/test_creep_extremes.py::test_saturated_law_is_mu_n_at_extreme_creepages",
    ),
    "mechanics.creep.creep_forces_nb": (
        "the laws' classes",
        "tests/contact_plugin/mechanics/test_creep.py::test_dispatch_kernel_matches_models",
    ),
    "mechanics.polach.polach_forces_nb": (
        "polach_forces_ref", POLACH),
    "mechanics.polach.falling_friction": ("polach_forces_ref", POLACH),
    "mechanics.exact.grid.slip_matrix_nb": (
        "slip_matrix_reference", f"{EXACT}::test_slip_matrix_twins_agree"),
    "mechanics.exact.solver.active_set_nb": (
        "active_set_reference", f"{EXACT}::test_active_set_twins_agree"),
    "mechanics.exact.influence.rectangle_influence": (
        "influence", f"{EXACT}::test_influence_twins_agree"),
    "geometry.contact.wheel_contact": ("wheel_contact_ref", GEOMETRY),
    "geometry.contact.paper_contact_kernel": ("wheel_contact_ref", GEOMETRY),
    "geometry.contact.knife_edge_contact_kernel": (
        "wheel_contact_ref",
        "tests/contact_plugin/geometry/test_knife_edge.py::"
        "test_knife_edge_contact_kernel_equals_its_twin"),
    "geometry.exact.exact_search": ("wheel_contact_ref", GEOMETRY),
    "geometry.contact.wheel_contact_frame": ("wheel_contact_ref", FRAME),
    "geometry.exact.exact_contact_frame": ("wheel_contact_ref", FRAME),
    "geometry.exact.spin_free_frame": ("wheel_contact_ref", GEOMETRY),
    "geometry.exact.write_contact_frame": ("wheel_contact_ref", GEOMETRY),
    "geometry.creepage.creepage_kernel": (
        "creepage",
            "tests/contact_plugin/geometry/test_kinematics.py::"
            "test_kernel_equals_reference"),
    "mechanics.fastrip.dissipative_step": ("fastrip_ref", FASTRIP),
    "mechanics.fastrip.upper_angle": (
        "math.atan2",
            "tests/contact_plugin/mechanics/test_fastrip.py::"
            "test_upper_angle_is_atan2_of_the_upper_half_plane"),
    "mechanics.fastrip.ellipse_cell": (
        "math.asin",
            "tests/contact_plugin/mechanics/test_fastrip.py::"
            "test_ellipse_cell_is_the_area_under_the_ellipse"),
    "mechanics.fastrip.peak_pressure": ("fastrip_ref", FASTRIP),
    "mechanics.fastrip.strip_slip_length": ("fastrip_ref", FASTRIP),
    "mechanics.fastsim.strip_geometry": ("fastsim_ref", FASTSIM),
    "mechanics.fastsim.trial_step": ("fastsim_ref", FASTSIM),
    "component.law_registry.registered_nb": (
        "is_registered", f"{HERE}::test_user_law_registry_kernel_equals_its_twin"),
    "component.validate.block_problem_nb": (
        "block_problem_nb.py_func", f"{HERE}::test_block_validation_kernel_equals_its_python_run"),
}  # fmt: skip


def _is_compiled(obj: object) -> bool:
    """A numba dispatcher (``@njit``) or compiled C callback (``@cfunc``), whatever its name."""
    from numba.core.ccallback import CFunc
    from numba.core.registry import CPUDispatcher

    return isinstance(obj, CPUDispatcher | CFunc)


def _public_kernels() -> set[str]:
    found = set()
    for info in pkgutil.walk_packages(contact_plugin.__path__, "contact_plugin."):
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if name.startswith("_") or not _is_compiled(obj):
                continue
            python = getattr(obj, "py_func", None) or getattr(obj, "_pyfunc", None)
            if getattr(python, "__module__", None) == info.name:
                found.add(f"{info.name.removeprefix('contact_plugin.')}.{name}")
    return found


def test_every_public_kernel_has_a_registered_twin():
    missing = sorted(_public_kernels() - set(TWINS))
    assert not missing, f"register a twin and its test in TWINS for: {missing}"


def test_kernels_are_found_whatever_their_suffix():
    found = _public_kernels()
    assert "geometry.contact.wheel_contact" in found  # no _nb suffix
    assert "component.native.pairs_passive_nb" in found
    assert not any(k.rsplit(".", 1)[1].startswith("_") for k in found)


def _test_function(where: str) -> tuple[str, str]:
    """(file text, test name) of a registry entry, which must name one test function."""
    path, sep, test = where.partition("::")
    assert sep and re.fullmatch(r"test_\w*[A-Za-z0-9]", test), (
        f"{where}: name the test function that compares the kernel and its twin, not only "
        "its file (or a prefix)"
    )
    text = (ROOT / path).read_text()
    assert re.search(rf"^def {re.escape(test)}\(", text, flags=re.M), f"{where}: no such test"
    return text, test


def test_the_registry_refuses_an_entry_that_names_only_a_file():
    for where in (
        "tests/test_twins.py",
        "tests/test_twins.py::",
        "tests/test_twins.py::test_",
        f"{HERE}::test_kernels_are",
    ):
        with pytest.raises(AssertionError):
            _test_function(where)
    assert _test_function(f"{HERE}::test_kernels_are_found_whatever_their_suffix")


@pytest.mark.parametrize("kernel", sorted(TWINS))
def test_the_registered_test_exists_and_names_the_kernel(kernel):
    twin, where = TWINS[kernel]
    text, _ = _test_function(where)
    module_name, function = kernel.rsplit(".", 1)
    module = importlib.import_module(f"contact_plugin.{module_name}")
    assert hasattr(module, function)
    if not twin.startswith(("mujoco.", "the ")):
        owner = importlib.import_module(f"contact_plugin.{module_name}")
        source = inspect.getsource(owner) + text
        assert twin.split(".")[0] in source, f"twin {twin} of {kernel} not found"


def test_hertz_semi_axes_kernel_equals_hertz_patch():
    from contact_plugin.mechanics.hertz import hertz_patch, hertz_semi_axes_nb, hertz_shape

    shape = hertz_shape(1.0863, 1.6667, 2.1e11, 0.28)
    for load in (1e3, 5.9e4, 2e5):
        patch = hertz_patch(1.0863, 1.6667, load, 2.1e11, 0.28)
        a, b = hertz_semi_axes_nb(load, shape.a_per_cbrt_load, shape.b_per_cbrt_load)
        assert a == pytest.approx(patch.a, rel=1e-12) and b == pytest.approx(patch.b, rel=1e-12)
    assert hertz_semi_axes_nb(0.0, shape.a_per_cbrt_load, shape.b_per_cbrt_load) == (0.0, 0.0)


def test_relative_velocity_kernel_equals_its_twin():
    from contact_plugin.geometry.contact import MODEL_EXACT, pack_geometry, pose_contacts
    from contact_plugin.geometry.creepage import relative_velocity_nb, relative_velocity_ref
    from contact_plugin.geometry.exact import GeometryOut, GeometryParam
    from wheelset_mj.config.params import reference_params

    rng = np.random.default_rng(3)
    for support in ("track", "rollers"):
        params = reference_params().with_support(support)
        gp = pack_geometry(params)
        out = pose_contacts(gp, 2e-3, 1e-3, 0.0, -1e-5, 2e-3, 1.0, MODEL_EXACT)
        for side in (0, 1):
            row = out[side]
            centre = np.array([0.0, 2e-3, -1e-5])
            linvel, angvel = rng.normal(size=3), rng.normal(size=3)
            fast = relative_velocity_nb(centre, linvel, angvel, gp, 30.0, row)
            slow = relative_velocity_ref(
                centre, linvel, angvel, row[GeometryOut.P : GeometryOut.P + 3],
                row[GeometryOut.Q : GeometryOut.Q + 3], gp[GeometryParam.KAPPA],
                gp[GeometryParam.R0], 30.0,
            )  # fmt: skip
            np.testing.assert_allclose(fast, slow, rtol=1e-12, atol=1e-12)


def test_flange_force_kernel_equals_its_twin():
    from contact_plugin.component.forces import build_contact_setup, flange_force, flange_force_nb
    from wheelset_mj.config.params import reference_params

    contact = build_contact_setup(reference_params(), 30.0).contact
    for lateral in (-0.012, -0.0071, -0.003, 0.0, 0.004, 0.0075, 0.011):
        assert flange_force_nb(lateral, contact) == flange_force(lateral, contact)
    assert flange_force_nb(0.011, contact) < 0.0 < flange_force_nb(-0.011, contact)


def test_linear_law_kernel_equals_its_twin():
    from contact_plugin.mechanics.kalker import (
        creep_coefficients,
        linear_creep_forces,
        linear_creep_forces_nb,
    )

    c = creep_coefficients(3.1e-3, 2.3e-3, 2.1e11, 0.3)
    for vx, vy, spin in ((1e-3, 0.0, 0.0), (-2e-4, 5e-4, 0.1), (0.0, 0.0, -0.3)):
        assert linear_creep_forces_nb(c.f11, c.f22, c.f23, c.f33, vx, vy, spin) == pytest.approx(
            linear_creep_forces(c, vx, vy, spin), rel=1e-14, abs=1e-12
        )


def test_fastsim_full_output_equals_its_twin():
    from contact_plugin.mechanics.fastsim import fastsim_full_nb, fastsim_ref
    from contact_plugin.mechanics.kalker import kalker_coefficients

    a, b, n, mu, e, nu = 3.1e-3, 2.3e-3, 7936.0, 0.3, 2.1e11, 0.3
    c11, c22, c23, _ = kalker_coefficients(a / b, nu)
    g = e / (2.0 * (1.0 + nu))
    args = (a, b, n, mu, g, c11, c22, c23, 8e-4, -5e-4, 0.2, 12, 10, False)
    maps = [np.empty((10, 12)) for _ in range(5)] + [np.empty((10, 12), dtype=np.bool_)]
    forces = fastsim_full_nb(*args, *maps)
    ref = fastsim_ref(*args)
    np.testing.assert_allclose(forces, (ref.tx, ref.ty, ref.mz, ref.adhesion_fraction), rtol=1e-9)
    np.testing.assert_allclose(maps[2], ref.px, rtol=1e-9, atol=1e-6)
    np.testing.assert_array_equal(maps[5], ref.adhesion)


def test_apply_ft_kernel_equals_mujocos_mj_applyft():
    """J_p^T F + J_r^T M along the dof chain == mj_applyFT, for the wheelset body (6 joints)
    and for a wheelset under a user's frame (its own slide joints)."""
    from contact_plugin.component.native import apply_ft_nb
    from wheelset_mj.config.params import reference_params
    from wheelset_mj.models.embed import add_wheelset

    spec = mujoco.MjSpec()
    frame = spec.worldbody.add_body(name="frame", pos=[0.1, -0.2, 0.3])
    frame.add_geom(size=[0.1, 0.0, 0.0], contype=0, conaffinity=0, mass=100.0)
    for axis in ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]):
        frame.add_joint(type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
    add_wheelset(spec, "frame", reference_params(), speed=30.0, vertical_suspension=(1.0e6, 0.0))
    model = spec.compile()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(7)
    data.qpos[:] = rng.normal(scale=0.05, size=model.nq)
    data.qvel[:] = rng.normal(size=model.nv)
    mujoco.mj_forward(model, data)
    for body in (1, 2):
        force, torque = rng.normal(size=3) * 1e3, rng.normal(size=3) * 10.0
        point = data.xpos[body] + rng.normal(scale=0.5, size=3)
        ours = np.zeros(model.nv)
        apply_ft_nb(
            force, torque, point, body, data.cdof, data.subtree_com, model.body_parentid,
            model.body_rootid, model.body_dofnum, model.body_dofadr, model.dof_parentid, ours,
        )  # fmt: skip
        theirs = np.zeros(model.nv)
        mujoco.mj_applyFT(model, data, force, torque, point, body, theirs)
        np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-9)


def test_user_law_registry_kernel_equals_its_twin():
    from contact_plugin.component.law_registry import is_registered, register, registered_nb

    register(123456789)
    for address in (123456789, 123456789.0, 987654321, 0.0):
        assert registered_nb(address) == is_registered(address)
    assert registered_nb(123456789.0) and not registered_nb(987654321.0)


def test_block_validation_kernel_equals_its_python_run():
    """``block_problem_nb`` compiled and run as plain Python give the same code on a valid
    block and on every crafted one of ``tests/faults/test_crafted_block.py``."""
    from contact_plugin.component.validate import block_problem_nb
    from tests.faults.test_crafted_block import CASES, _spec

    model = _spec().compile()
    block = np.array(contact_plugin.pair_block(model))
    sizes = (model.nbody, model.nv, model.nq, model.nuserdata)
    assert block_problem_nb(block, *sizes) == block_problem_nb.py_func(block, *sizes) == 0
    codes = set()
    for edits in CASES.values():
        crafted = block.copy()
        for slot, value in edits:
            crafted[slot] = value
        code = block_problem_nb(crafted, *sizes)
        assert code == block_problem_nb.py_func(crafted, *sizes) and code > 0
        codes.add(code)
    assert len(codes) >= 10
