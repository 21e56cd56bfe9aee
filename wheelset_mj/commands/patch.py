"""``wheelset-mj patch``: the contact patch and creep forces of one wheel at the nominal contact."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from contact_plugin import FASTSIM_VARIANT_NAMES, POLACH_SET_NAMES, CreepLaw, require_finite
from wheelset_mj.commands.common import dump_json, params_from_args
from wheelset_mj.commands.option_bounds import check_creepages, check_grid, check_normal_load

if TYPE_CHECKING:
    from contact_plugin import CreepForceModel

CREEP_TABLE_FILE = ("tables", "creep_table.npz")
PRESCRIBED_LAWS = ("linear", "vermeulen-johnson")  # the laws that use a set's coefficients


def _coefficients_in_use(
    params: Any, co: Any, a_over_b: float, prescribed: bool, law: str
) -> dict[str, Any]:
    """Which linear creep coefficients the law uses and where they come from: the parameter
    set's prescribed f11, f22 (no spin terms) with the linear and Vermeulen-Johnson laws,
    else Kalker's at the patch (a prescribed pair is then ignored, and said so)."""
    m = params.material
    if prescribed:
        return {
            "kind": "prescribed",
            "source": f"{params.source}: material.creep_coefficient_longitudinal/lateral",
            "f11": m.creep_coefficient_longitudinal,
            "f22": m.creep_coefficient_lateral,
            "f23": 0.0,
            "f33": 0.0,
        }
    note = ""
    if m.prescribed_creep:
        note = f" (the set's prescribed coefficients are not used by the {law} law)"
    return {
        "kind": "kalker",
        "source": f"Kalker's coefficients at the patch, a/b = {a_over_b:.4f}{note}",
        "f11": co.f11,
        "f22": co.f22,
        "f23": co.f23,
        "f33": co.f33,
    }


def add_law_arguments(p: argparse.ArgumentParser) -> None:
    """The creep-law options shared by ``patch`` and ``creep-curve``."""
    p.add_argument(
        "--model",
        choices=[m.value for m in CreepLaw] + list(FASTSIM_VARIANT_NAMES),
        default="fastsim",
        help="creep-force law (default: fastsim; exact is Kalker's exact theory, slow; "
        "fastsim-weighted, -elliptic, -weighted-elliptic: FASTSIM's variants; fastrip: "
        "FaStrip, Kalker's strip theory with FASTSIM for the slip direction under spin)",
    )
    p.add_argument(
        "--grid",
        type=int,
        nargs=2,
        default=[20, 20],
        metavar=("NX", "NY"),
        help="FASTSIM / FaStrip / exact solver grid (default: 20 20)",
    )
    p.add_argument(
        "--polach-set",
        choices=sorted(POLACH_SET_NAMES),
        default="dry",
        help="Polach 2005 parameter set k_A, k_S, A, B (default: dry)",
    )
    p.add_argument(
        "--speed",
        type=float,
        default=0.0,
        metavar="V",
        help="rolling speed [m/s] for Polach's falling friction (default 0: mu = mu0)",
    )


def law_from_args(
    args: argparse.Namespace, youngs_modulus: float, poisson_ratio: float
) -> CreepForceModel:
    """The creep law the options select (the table law reads the shipped table). ``--grid``
    is bounded (``option_bounds.check_grid``; the exact solver's bound with ``--compare-exact``)."""
    from contact_plugin import POLACH_SETS, make_creep_model, make_variant_law

    check_grid(args.model, args.grid)
    if getattr(args, "compare_exact", False):
        check_grid("exact", args.grid)
    if args.model in FASTSIM_VARIANT_NAMES:
        return make_variant_law(
            args.model, youngs_modulus, poisson_ratio, grid=(args.grid[0], args.grid[1])
        )
    table = None
    if args.model == CreepLaw.TABLE.value:
        from contact_plugin import load_creep_table
        from wheelset_mj.config.files import data_path

        table = load_creep_table(data_path(*CREEP_TABLE_FILE))
    return make_creep_model(
        args.model,
        youngs_modulus,
        poisson_ratio,
        grid=(args.grid[0], args.grid[1]),
        polach=POLACH_SETS[args.polach_set],
        speed=require_finite("speed", args.speed),
        table=table,
    )


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``patch`` sub-command."""
    p = sub.add_parser(
        "patch", parents=[parent], help="Hertz patch and creep forces at the nominal contact"
    )
    p.add_argument(
        "--normal-load",
        type=float,
        default=None,
        metavar="N",
        help="normal load per wheel [N] (default: (m g + extra_axle_load) / 2)",
    )
    p.add_argument(
        "--creepage",
        type=float,
        nargs=3,
        default=None,
        metavar=("VX", "VY", "SPIN"),
        help="creepages vx, vy [-] and spin [1/m] (default: the paper's Table 3: "
        "0.002 0.002 gamma0 (1/r0 + 1/r_r))",
    )
    add_law_arguments(p)
    p.add_argument("--json", action="store_true", help="print JSON (SI units)")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Compute and print the patch and forces."""
    from contact_plugin import (
        CreepModel,
        build_contact_setup,
        creep_law_ref,
        nominal_contact,
        nominal_spin,
    )
    from wheelset_mj.analysis.paper_tables import TABLES_CREEPAGE

    params = params_from_args(args)
    check_normal_load(args.normal_load)
    patch, co = nominal_contact(params, args.normal_load)
    if args.creepage is None:
        vx, vy, spin = TABLES_CREEPAGE, TABLES_CREEPAGE, nominal_spin(params)
    else:
        vx, vy, spin = (
            require_finite(n, v)
            for n, v in zip(
                ("creepage vx", "creepage vy", "creepage spin"), args.creepage, strict=True
            )
        )
        check_creepages(vx, vy, spin)
    m = params.material
    model = law_from_args(args, m.youngs_modulus, m.poisson_ratio)
    f = model.forces(patch.a, patch.b, patch.normal_load, m.friction_coefficient, vx, vy, spin)
    forces = {"Tx": f.tx, "Ty": f.ty, "Mz": f.mz}
    adhesion = f.adhesion_fraction
    prescribed = m.prescribed_creep and args.model in PRESCRIBED_LAWS
    if prescribed:  # the kernel's law with the set's coefficients (forces.creep_law_nb)
        setup = build_contact_setup(params, 1.0, CreepModel(args.model))
        tx, ty, mz, adhesion = creep_law_ref(
            setup.contact, setup.law_data, patch.a, patch.b, patch.normal_load, vx, vy, spin
        )
        forces = {"Tx": tx, "Ty": ty, "Mz": mz}
    in_use = _coefficients_in_use(params, co, patch.a_over_b, prescribed, args.model)
    payload: dict[str, Any] = {
        "normal_load": patch.normal_load,
        "a": patch.a,
        "b": patch.b,
        "a_over_b": patch.a_over_b,
        "c11": co.c11,
        "c22": co.c22,
        "c23": co.c23,
        "c33": co.c33,
        "f11": co.f11,
        "f22": co.f22,
        "f23": co.f23,
        "f33": co.f33,
        "creepage": {"longitudinal": vx, "lateral": vy, "spin": spin},
        "friction_coefficient": m.friction_coefficient,
        "creep_coefficients": in_use,
        "forces": forces,
        "adhesion_fraction": adhesion,
    }
    if args.json:
        print(dump_json(payload))
        return 0
    lines = [
        f"support {params.support.kind.value}, model {args.model}, "
        f"N = {patch.normal_load:.1f} N, mu = {m.friction_coefficient:g}",
        f"a = {patch.a * 1e3:.3f} mm, b = {patch.b * 1e3:.3f} mm, a/b = {patch.a_over_b:.4f}, "
        f"p0 = {patch.peak_pressure / 1e6:.1f} MPa",
        f"C11 = {co.c11:.4f}, C22 = {co.c22:.4f}, C23 = {co.c23:.4f}, C33 = {co.c33:.4f}",
        f"f11 = {co.f11:.4g} N, f22 = {co.f22:.4g} N, f23 = {co.f23:.4g} N m, "
        f"f33 = {co.f33:.4g} N m^2",
        f"coefficients in use: {in_use['source']} (f11 = {in_use['f11']:.4g} N, "
        f"f22 = {in_use['f22']:.4g} N)",
        f"creepage vx = {vx:g}, vy = {vy:g}, spin = {spin:g} 1/m",
        f"Tx = {forces['Tx']:.1f} N, Ty = {forces['Ty']:.1f} N, Mz = {forces['Mz']:.3f} N m, "
        f"adhesion fraction = {adhesion:.3f}",
    ]
    print("\n".join(lines))
    return 0
