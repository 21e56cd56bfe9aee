"""contact_plugin: wheel-support rolling contact (Hertz, Kalker, FASTSIM, Polach, profiles) for
any MuJoCo model. What a user imports, from this package alone:

- the records (``WheelsetParams``, ``SupportParams``, ``MaterialParams``, ``FlangeParams``,
  ``SupportKind``) and ``ContactParamSet``, a ready-made record satisfying ``ContactParams``;
- ``build_contact_setup(params, speed, ...)``: the packed contact setup of one wheelset;
- ``WheelPair`` / ``wheelset_pairs`` and ``RollerDrive``, a pair's moved support
  (``SupportMotion`` of a ``pack_motion`` table: rails or rollers displaced over time),
  ``declare_pairs(spec, pairs, drives)``:
  the model compiled with its contact block (a numeric element named ``BLOCK_NAME`` beside the
  model's own numerics, its userdata region after the model's own userdata);
- ``install()``: a context manager making the native kernel MuJoCo's passive callback, chained
  after a passive callback of the user's own if one is set, the previous one restored on exit
  (``install_native()`` sets it for good);
- ``pair_records(model, data)`` (``WheelOut`` columns, ``WHEEL_OUTPUT_NAMES``),
  ``pair_contact_records`` (profile pairs, ``ContactOut`` columns), ``drive_torques(data)``;
- ``reference_passive(model, data)``: the plain-Python reference of the kernel (MuJoCo's own
  kinematics and ``mj_applyFT``), for checks; ``check_block(model)``: the one-line refusal of a
  block the kernel would not trust (a crafted or foreign model file);
- the contact mechanics and geometry the application uses (creep laws, Hertz, profiles).

The names load lazily (PEP 562): ``import contact_plugin`` costs nothing until a name is used.
The pure numerics (``mechanics``, ``geometry``, ``records``) import neither mujoco, rerun nor
wheelset_mj (an import-linter contract holds this).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from contact_plugin.component.forces import N_CONTACT as N_CONTACT
    from contact_plugin.component.forces import N_WHEEL_OUTPUTS as N_WHEEL_OUTPUTS
    from contact_plugin.component.forces import WHEEL_OUTPUT_NAMES as WHEEL_OUTPUT_NAMES
    from contact_plugin.component.forces import ContactParam as ContactParam
    from contact_plugin.component.forces import ContactSetup as ContactSetup
    from contact_plugin.component.forces import WheelOut as WheelOut
    from contact_plugin.component.forces import build_contact_setup as build_contact_setup
    from contact_plugin.component.forces import creep_law_ref as creep_law_ref
    from contact_plugin.component.forces import flange_force as flange_force
    from contact_plugin.component.forces import flange_force_nb as flange_force_nb
    from contact_plugin.component.forces import wheel_forces_law_nb as wheel_forces_law_nb
    from contact_plugin.component.forces import wheel_forces_nb as wheel_forces_nb
    from contact_plugin.component.forces import wheel_forces_ref as wheel_forces_ref
    from contact_plugin.component.forces import with_law as with_law
    from contact_plugin.component.native import install_native as install_native
    from contact_plugin.component.native import pairs_passive_ref as pairs_passive_ref
    from contact_plugin.component.pairs import BLOCK_NAME as BLOCK_NAME
    from contact_plugin.component.pairs import DRIVE_T0 as DRIVE_T0
    from contact_plugin.component.pairs import DRIVE_THETA_REF0 as DRIVE_THETA_REF0
    from contact_plugin.component.pairs import RECORD_START as RECORD_START
    from contact_plugin.component.pairs import USERDATA_PER_PAIR as USERDATA_PER_PAIR
    from contact_plugin.component.pairs import BlockHeader as BlockHeader
    from contact_plugin.component.pairs import DriveSlot as DriveSlot
    from contact_plugin.component.pairs import PairSlot as PairSlot
    from contact_plugin.component.pairs import RollerDrive as RollerDrive
    from contact_plugin.component.pairs import SupportMotion as SupportMotion
    from contact_plugin.component.pairs import WheelPair as WheelPair
    from contact_plugin.component.pairs import block_userdata as block_userdata
    from contact_plugin.component.pairs import declare_pairs as declare_pairs
    from contact_plugin.component.pairs import drive_slots as drive_slots
    from contact_plugin.component.pairs import drive_torques as drive_torques
    from contact_plugin.component.pairs import find_block as find_block
    from contact_plugin.component.pairs import pair_block as pair_block
    from contact_plugin.component.pairs import pair_contact as pair_contact
    from contact_plugin.component.pairs import pair_contact_records as pair_contact_records
    from contact_plugin.component.pairs import pair_records as pair_records
    from contact_plugin.component.pairs import pair_warm_starts as pair_warm_starts
    from contact_plugin.component.pairs import restart_clock as restart_clock
    from contact_plugin.component.pairs import set_drive_speed as set_drive_speed
    from contact_plugin.component.pairs import wheelset_pairs as wheelset_pairs
    from contact_plugin.component.passive import install as install
    from contact_plugin.component.profile_law import N_CONTACT_OUTPUTS as N_CONTACT_OUTPUTS
    from contact_plugin.component.profile_law import ContactOut as ContactOut
    from contact_plugin.component.reference import reference_passive as reference_passive
    from contact_plugin.component.user_law import USER_LAW_SIGNATURE as USER_LAW_SIGNATURE
    from contact_plugin.component.user_law import UserLaw as UserLaw
    from contact_plugin.component.user_law import user_law as user_law
    from contact_plugin.component.validate import check_block as check_block
    from contact_plugin.errors import ContactError as ContactError
    from contact_plugin.errors import ContactInputError as ContactInputError
    from contact_plugin.errors import NumericalError as NumericalError
    from contact_plugin.errors import ParameterError as ParameterError
    from contact_plugin.errors import parse_choice as parse_choice
    from contact_plugin.errors import require_finite as require_finite
    from contact_plugin.errors import require_positive as require_positive
    from contact_plugin.geometry.contact import SteadyRolling as SteadyRolling
    from contact_plugin.geometry.contact import constrained_pose as constrained_pose
    from contact_plugin.geometry.contact import effective_coefficients as effective_coefficients
    from contact_plugin.geometry.contact import pack_geometry as pack_geometry
    from contact_plugin.geometry.contact import pose_contacts as pose_contacts
    from contact_plugin.geometry.contact import rotation_from_angles as rotation_from_angles
    from contact_plugin.geometry.contact import steady_rolling as steady_rolling
    from contact_plugin.geometry.exact import GeometryOut as GeometryOut
    from contact_plugin.geometry.exact import GeometryParam as GeometryParam
    from contact_plugin.geometry.models import MODEL_EXACT as MODEL_EXACT
    from contact_plugin.geometry.models import MODEL_PAPER as MODEL_PAPER
    from contact_plugin.geometry.models import GeometryModel as GeometryModel
    from contact_plugin.geometry.nominal_patch import nominal_contact as nominal_contact
    from contact_plugin.geometry.nominal_patch import nominal_spin as nominal_spin
    from contact_plugin.geometry.paper import paper_coefficients as paper_coefficients
    from contact_plugin.geometry.paper import paper_wheel_contact as paper_wheel_contact
    from contact_plugin.geometry.profiles.kinematics import StaticContact as StaticContact
    from contact_plugin.geometry.profiles.kinematics import analysis_table as analysis_table
    from contact_plugin.geometry.profiles.kinematics import (
        constrained_pose as profile_constrained_pose,
    )
    from contact_plugin.geometry.profiles.kinematics import continued_pose as continued_pose
    from contact_plugin.geometry.profiles.kinematics import creep_params as creep_params
    from contact_plugin.geometry.profiles.kinematics import manifold_pose as manifold_pose
    from contact_plugin.geometry.profiles.kinematics import primary as primary
    from contact_plugin.geometry.profiles.kinematics import (
        profile_coefficients as profile_coefficients,
    )
    from contact_plugin.geometry.profiles.kinematics import solve_pose as solve_pose
    from contact_plugin.geometry.profiles.kinematics import static_contacts as static_contacts
    from contact_plugin.geometry.profiles.kinematics import wheelset_contacts as wheelset_contacts
    from contact_plugin.geometry.profiles.params import PROFILE_KEYS as PROFILE_KEYS
    from contact_plugin.geometry.profiles.params import ProfileParams as ProfileParams
    from contact_plugin.geometry.profiles.params import (
        profile_params_from_dict as profile_params_from_dict,
    )
    from contact_plugin.geometry.profiles.reader import ProfileKind as ProfileKind
    from contact_plugin.geometry.profiles.reader import read_profile as read_profile
    from contact_plugin.geometry.profiles.setup import ProfileContactSetup as ProfileContactSetup
    from contact_plugin.geometry.profiles.setup import setup_from_files as setup_from_files
    from contact_plugin.geometry.support import Support as Support
    from contact_plugin.geometry.support import support_from_params as support_from_params
    from contact_plugin.geometry.support_motion import MotionColumn as MotionColumn
    from contact_plugin.geometry.support_motion import pack_motion as pack_motion
    from contact_plugin.mechanics.creep import CreepForceModel as CreepForceModel
    from contact_plugin.mechanics.creep import CreepForces as CreepForces
    from contact_plugin.mechanics.creep import make_creep_model as make_creep_model
    from contact_plugin.mechanics.exact.solver import exact_rolling as exact_rolling
    from contact_plugin.mechanics.fastrip import fastrip_ref as fastrip_ref
    from contact_plugin.mechanics.fastsim import fastsim as fastsim
    from contact_plugin.mechanics.fastsim import fastsim_full_nb as fastsim_full_nb
    from contact_plugin.mechanics.fastsim import fastsim_ref as fastsim_ref
    from contact_plugin.mechanics.fastsim_variants import FASTSIM_VARIANTS as FASTSIM_VARIANTS
    from contact_plugin.mechanics.fastsim_variants import make_variant_law as make_variant_law
    from contact_plugin.mechanics.hertz import hertz_patch as hertz_patch
    from contact_plugin.mechanics.hertz_table import hertz_table as hertz_table
    from contact_plugin.mechanics.hertz_table import hertz_table_nb as hertz_table_nb
    from contact_plugin.mechanics.kalker import CreepCoefficients as CreepCoefficients
    from contact_plugin.mechanics.kalker import creep_coefficients as creep_coefficients
    from contact_plugin.mechanics.kalker import kalker_coefficients as kalker_coefficients
    from contact_plugin.mechanics.kalker import kalker_coefficients_nb as kalker_coefficients_nb
    from contact_plugin.mechanics.kalker import linear_creep_forces_nb as linear_creep_forces_nb
    from contact_plugin.mechanics.law_names import FASTSIM_VARIANT_NAMES as FASTSIM_VARIANT_NAMES
    from contact_plugin.mechanics.law_names import POLACH_SET_NAMES as POLACH_SET_NAMES
    from contact_plugin.mechanics.law_names import CreepLaw as CreepLaw
    from contact_plugin.mechanics.law_names import CreepModel as CreepModel
    from contact_plugin.mechanics.polach import POLACH_1999 as POLACH_1999
    from contact_plugin.mechanics.polach import POLACH_DRY as POLACH_DRY
    from contact_plugin.mechanics.polach import POLACH_SETS as POLACH_SETS
    from contact_plugin.mechanics.polach import POLACH_WET as POLACH_WET
    from contact_plugin.mechanics.polach import PolachParameters as PolachParameters
    from contact_plugin.mechanics.table_law import CreepTable as CreepTable
    from contact_plugin.mechanics.table_law import load_creep_table as load_creep_table
    from contact_plugin.records import ContactParams as ContactParams
    from contact_plugin.records import ContactParamSet as ContactParamSet
    from contact_plugin.records import FlangeParams as FlangeParams
    from contact_plugin.records import MaterialParams as MaterialParams
    from contact_plugin.records import SupportKind as SupportKind
    from contact_plugin.records import SupportParams as SupportParams
    from contact_plugin.records import WheelsetParams as WheelsetParams

# public name -> (module, attribute); tests/contact_plugin/test_face.py holds it equal to the
# TYPE_CHECKING imports above
_FACE: dict[str, tuple[str, str]] = {
    "SupportKind": ("contact_plugin.records", "SupportKind"),
    "WheelsetParams": ("contact_plugin.records", "WheelsetParams"),
    "SupportParams": ("contact_plugin.records", "SupportParams"),
    "MaterialParams": ("contact_plugin.records", "MaterialParams"),
    "FlangeParams": ("contact_plugin.records", "FlangeParams"),
    "ContactParams": ("contact_plugin.records", "ContactParams"),
    "ContactParamSet": ("contact_plugin.records", "ContactParamSet"),
    "ContactError": ("contact_plugin.errors", "ContactError"),
    "ContactInputError": ("contact_plugin.errors", "ContactInputError"),
    "ParameterError": ("contact_plugin.errors", "ParameterError"),
    "NumericalError": ("contact_plugin.errors", "NumericalError"),
    "parse_choice": ("contact_plugin.errors", "parse_choice"),
    "require_finite": ("contact_plugin.errors", "require_finite"),
    "require_positive": ("contact_plugin.errors", "require_positive"),
    "BLOCK_NAME": ("contact_plugin.component.pairs", "BLOCK_NAME"),
    "BlockHeader": ("contact_plugin.component.pairs", "BlockHeader"),
    "find_block": ("contact_plugin.component.pairs", "find_block"),
    "pair_block": ("contact_plugin.component.pairs", "pair_block"),
    "WheelPair": ("contact_plugin.component.pairs", "WheelPair"),
    "RollerDrive": ("contact_plugin.component.pairs", "RollerDrive"),
    "PairSlot": ("contact_plugin.component.pairs", "PairSlot"),
    "SupportMotion": ("contact_plugin.component.pairs", "SupportMotion"),
    "wheelset_pairs": ("contact_plugin.component.pairs", "wheelset_pairs"),
    "declare_pairs": ("contact_plugin.component.pairs", "declare_pairs"),
    "pair_records": ("contact_plugin.component.pairs", "pair_records"),
    "pair_warm_starts": ("contact_plugin.component.pairs", "pair_warm_starts"),
    "pair_contact_records": ("contact_plugin.component.pairs", "pair_contact_records"),
    "pair_contact": ("contact_plugin.component.pairs", "pair_contact"),
    "block_userdata": ("contact_plugin.component.pairs", "block_userdata"),
    "drive_slots": ("contact_plugin.component.pairs", "drive_slots"),
    "drive_torques": ("contact_plugin.component.pairs", "drive_torques"),
    "set_drive_speed": ("contact_plugin.component.pairs", "set_drive_speed"),
    "restart_clock": ("contact_plugin.component.pairs", "restart_clock"),
    "DriveSlot": ("contact_plugin.component.pairs", "DriveSlot"),
    "DRIVE_T0": ("contact_plugin.component.pairs", "DRIVE_T0"),
    "DRIVE_THETA_REF0": ("contact_plugin.component.pairs", "DRIVE_THETA_REF0"),
    "RECORD_START": ("contact_plugin.component.pairs", "RECORD_START"),
    "USERDATA_PER_PAIR": ("contact_plugin.component.pairs", "USERDATA_PER_PAIR"),
    "install": ("contact_plugin.component.passive", "install"),
    "install_native": ("contact_plugin.component.native", "install_native"),
    "pairs_passive_ref": ("contact_plugin.component.native", "pairs_passive_ref"),
    "reference_passive": ("contact_plugin.component.reference", "reference_passive"),
    "check_block": ("contact_plugin.component.validate", "check_block"),
    "USER_LAW_SIGNATURE": ("contact_plugin.component.user_law", "USER_LAW_SIGNATURE"),
    "UserLaw": ("contact_plugin.component.user_law", "UserLaw"),
    "user_law": ("contact_plugin.component.user_law", "user_law"),
    "ContactSetup": ("contact_plugin.component.forces", "ContactSetup"),
    "build_contact_setup": ("contact_plugin.component.forces", "build_contact_setup"),
    "with_law": ("contact_plugin.component.forces", "with_law"),
    "ContactParam": ("contact_plugin.component.forces", "ContactParam"),
    "creep_law_ref": ("contact_plugin.component.forces", "creep_law_ref"),
    "N_CONTACT": ("contact_plugin.component.forces", "N_CONTACT"),
    "WheelOut": ("contact_plugin.component.forces", "WheelOut"),
    "N_WHEEL_OUTPUTS": ("contact_plugin.component.forces", "N_WHEEL_OUTPUTS"),
    "WHEEL_OUTPUT_NAMES": ("contact_plugin.component.forces", "WHEEL_OUTPUT_NAMES"),
    "flange_force": ("contact_plugin.component.forces", "flange_force"),
    "flange_force_nb": ("contact_plugin.component.forces", "flange_force_nb"),
    "wheel_forces_nb": ("contact_plugin.component.forces", "wheel_forces_nb"),
    "wheel_forces_law_nb": ("contact_plugin.component.forces", "wheel_forces_law_nb"),
    "wheel_forces_ref": ("contact_plugin.component.forces", "wheel_forces_ref"),
    "ContactOut": ("contact_plugin.component.profile_law", "ContactOut"),
    "N_CONTACT_OUTPUTS": ("contact_plugin.component.profile_law", "N_CONTACT_OUTPUTS"),
    "GeometryModel": ("contact_plugin.geometry.models", "GeometryModel"),
    "MODEL_EXACT": ("contact_plugin.geometry.models", "MODEL_EXACT"),
    "MODEL_PAPER": ("contact_plugin.geometry.models", "MODEL_PAPER"),
    "SteadyRolling": ("contact_plugin.geometry.contact", "SteadyRolling"),
    "constrained_pose": ("contact_plugin.geometry.contact", "constrained_pose"),
    "effective_coefficients": ("contact_plugin.geometry.contact", "effective_coefficients"),
    "pack_geometry": ("contact_plugin.geometry.contact", "pack_geometry"),
    "pose_contacts": ("contact_plugin.geometry.contact", "pose_contacts"),
    "rotation_from_angles": ("contact_plugin.geometry.contact", "rotation_from_angles"),
    "steady_rolling": ("contact_plugin.geometry.contact", "steady_rolling"),
    "GeometryOut": ("contact_plugin.geometry.exact", "GeometryOut"),
    "GeometryParam": ("contact_plugin.geometry.exact", "GeometryParam"),
    "paper_coefficients": ("contact_plugin.geometry.paper", "paper_coefficients"),
    "paper_wheel_contact": ("contact_plugin.geometry.paper", "paper_wheel_contact"),
    "nominal_contact": ("contact_plugin.geometry.nominal_patch", "nominal_contact"),
    "nominal_spin": ("contact_plugin.geometry.nominal_patch", "nominal_spin"),
    "Support": ("contact_plugin.geometry.support", "Support"),
    "support_from_params": ("contact_plugin.geometry.support", "support_from_params"),
    "MotionColumn": ("contact_plugin.geometry.support_motion", "MotionColumn"),
    "pack_motion": ("contact_plugin.geometry.support_motion", "pack_motion"),
    "PROFILE_KEYS": ("contact_plugin.geometry.profiles.params", "PROFILE_KEYS"),
    "ProfileParams": ("contact_plugin.geometry.profiles.params", "ProfileParams"),
    "profile_params_from_dict": (
        "contact_plugin.geometry.profiles.params",
        "profile_params_from_dict",
    ),
    "ProfileKind": ("contact_plugin.geometry.profiles.reader", "ProfileKind"),
    "read_profile": ("contact_plugin.geometry.profiles.reader", "read_profile"),
    "ProfileContactSetup": ("contact_plugin.geometry.profiles.setup", "ProfileContactSetup"),
    "setup_from_files": ("contact_plugin.geometry.profiles.setup", "setup_from_files"),
    "StaticContact": ("contact_plugin.geometry.profiles.kinematics", "StaticContact"),
    "creep_params": ("contact_plugin.geometry.profiles.kinematics", "creep_params"),
    "primary": ("contact_plugin.geometry.profiles.kinematics", "primary"),
    "profile_coefficients": ("contact_plugin.geometry.profiles.kinematics", "profile_coefficients"),
    "static_contacts": ("contact_plugin.geometry.profiles.kinematics", "static_contacts"),
    "analysis_table": ("contact_plugin.geometry.profiles.kinematics", "analysis_table"),
    "continued_pose": ("contact_plugin.geometry.profiles.kinematics", "continued_pose"),
    "manifold_pose": ("contact_plugin.geometry.profiles.kinematics", "manifold_pose"),
    "solve_pose": ("contact_plugin.geometry.profiles.kinematics", "solve_pose"),
    "wheelset_contacts": ("contact_plugin.geometry.profiles.kinematics", "wheelset_contacts"),
    "profile_constrained_pose": ("contact_plugin.geometry.profiles.kinematics", "constrained_pose"),
    "CreepModel": ("contact_plugin.mechanics.law_names", "CreepModel"),
    "CreepForceModel": ("contact_plugin.mechanics.creep", "CreepForceModel"),
    "CreepForces": ("contact_plugin.mechanics.creep", "CreepForces"),
    "CreepLaw": ("contact_plugin.mechanics.law_names", "CreepLaw"),
    "FASTSIM_VARIANT_NAMES": ("contact_plugin.mechanics.law_names", "FASTSIM_VARIANT_NAMES"),
    "POLACH_SET_NAMES": ("contact_plugin.mechanics.law_names", "POLACH_SET_NAMES"),
    "make_creep_model": ("contact_plugin.mechanics.creep", "make_creep_model"),
    "CreepCoefficients": ("contact_plugin.mechanics.kalker", "CreepCoefficients"),
    "creep_coefficients": ("contact_plugin.mechanics.kalker", "creep_coefficients"),
    "kalker_coefficients": ("contact_plugin.mechanics.kalker", "kalker_coefficients"),
    "kalker_coefficients_nb": ("contact_plugin.mechanics.kalker", "kalker_coefficients_nb"),
    "linear_creep_forces_nb": ("contact_plugin.mechanics.kalker", "linear_creep_forces_nb"),
    "POLACH_1999": ("contact_plugin.mechanics.polach", "POLACH_1999"),
    "POLACH_DRY": ("contact_plugin.mechanics.polach", "POLACH_DRY"),
    "POLACH_WET": ("contact_plugin.mechanics.polach", "POLACH_WET"),
    "POLACH_SETS": ("contact_plugin.mechanics.polach", "POLACH_SETS"),
    "PolachParameters": ("contact_plugin.mechanics.polach", "PolachParameters"),
    "CreepTable": ("contact_plugin.mechanics.table_law", "CreepTable"),
    "load_creep_table": ("contact_plugin.mechanics.table_law", "load_creep_table"),
    "fastsim": ("contact_plugin.mechanics.fastsim", "fastsim"),
    "fastsim_ref": ("contact_plugin.mechanics.fastsim", "fastsim_ref"),
    "fastsim_full_nb": ("contact_plugin.mechanics.fastsim", "fastsim_full_nb"),
    "FASTSIM_VARIANTS": ("contact_plugin.mechanics.fastsim_variants", "FASTSIM_VARIANTS"),
    "make_variant_law": ("contact_plugin.mechanics.fastsim_variants", "make_variant_law"),
    "fastrip_ref": ("contact_plugin.mechanics.fastrip", "fastrip_ref"),
    "exact_rolling": ("contact_plugin.mechanics.exact.solver", "exact_rolling"),
    "hertz_patch": ("contact_plugin.mechanics.hertz", "hertz_patch"),
    "hertz_table": ("contact_plugin.mechanics.hertz_table", "hertz_table"),
    "hertz_table_nb": ("contact_plugin.mechanics.hertz_table", "hertz_table_nb"),
}

__all__ = [
    "BLOCK_NAME",
    "BlockHeader",
    "ContactError",
    "ContactInputError",
    "ContactOut",
    "ContactParam",
    "creep_law_ref",
    "ContactParamSet",
    "ContactParams",
    "ContactSetup",
    "CreepCoefficients",
    "CreepForceModel",
    "CreepForces",
    "CreepLaw",
    "CreepModel",
    "CreepTable",
    "DRIVE_T0",
    "DRIVE_THETA_REF0",
    "DriveSlot",
    "FASTSIM_VARIANTS",
    "FASTSIM_VARIANT_NAMES",
    "FlangeParams",
    "GeometryModel",
    "GeometryOut",
    "GeometryParam",
    "MODEL_EXACT",
    "MODEL_PAPER",
    "MaterialParams",
    "MotionColumn",
    "N_CONTACT",
    "N_CONTACT_OUTPUTS",
    "N_WHEEL_OUTPUTS",
    "NumericalError",
    "POLACH_1999",
    "POLACH_DRY",
    "POLACH_SETS",
    "POLACH_SET_NAMES",
    "POLACH_WET",
    "PROFILE_KEYS",
    "PairSlot",
    "ParameterError",
    "PolachParameters",
    "ProfileContactSetup",
    "ProfileKind",
    "ProfileParams",
    "RECORD_START",
    "RollerDrive",
    "StaticContact",
    "SteadyRolling",
    "Support",
    "SupportKind",
    "SupportMotion",
    "SupportParams",
    "USERDATA_PER_PAIR",
    "USER_LAW_SIGNATURE",
    "UserLaw",
    "WHEEL_OUTPUT_NAMES",
    "WheelOut",
    "WheelPair",
    "WheelsetParams",
    "block_userdata",
    "build_contact_setup",
    "check_block",
    "constrained_pose",
    "creep_coefficients",
    "creep_params",
    "declare_pairs",
    "drive_slots",
    "drive_torques",
    "effective_coefficients",
    "exact_rolling",
    "fastrip_ref",
    "fastsim",
    "fastsim_full_nb",
    "fastsim_ref",
    "find_block",
    "flange_force",
    "flange_force_nb",
    "hertz_patch",
    "hertz_table",
    "hertz_table_nb",
    "install",
    "install_native",
    "kalker_coefficients",
    "kalker_coefficients_nb",
    "linear_creep_forces_nb",
    "load_creep_table",
    "make_creep_model",
    "make_variant_law",
    "nominal_contact",
    "nominal_spin",
    "pack_geometry",
    "pack_motion",
    "pair_block",
    "pair_contact",
    "pair_contact_records",
    "pair_records",
    "pair_warm_starts",
    "pairs_passive_ref",
    "paper_coefficients",
    "paper_wheel_contact",
    "parse_choice",
    "pose_contacts",
    "primary",
    "profile_coefficients",
    "profile_constrained_pose",
    "profile_params_from_dict",
    "read_profile",
    "reference_passive",
    "require_finite",
    "require_positive",
    "restart_clock",
    "rotation_from_angles",
    "set_drive_speed",
    "setup_from_files",
    "static_contacts",
    "analysis_table",
    "continued_pose",
    "manifold_pose",
    "solve_pose",
    "steady_rolling",
    "support_from_params",
    "user_law",
    "wheel_forces_law_nb",
    "wheel_forces_nb",
    "wheel_forces_ref",
    "wheelset_contacts",
    "wheelset_pairs",
    "with_law",
]


def __getattr__(name: str) -> Any:
    try:
        module, attribute = _FACE[name]
    except KeyError:
        raise AttributeError(f"module 'contact_plugin' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), attribute)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_FACE))
