"""Creep laws against Kalker's exact theory: pure creep curves, and the paper's cases.

The paper's cases are the conditions of its Tables 3-4 (``paper_tables``): the nominal contact
on track and on rollers, with the wheelset's own load (Table 3) and with m0 = 11000 kg added
(Table 4), creepages vx = vy = 0.002 and the spin gamma0 (1/r0 + 1/r_r) (gamma0/r0 on track),
mu = ``TABLES_FRICTION_COEFFICIENT``. Each law's Tx, Ty, Mz are set beside the exact solver's
(``contact_plugin.mechanics.exact``, ``EXACT_REFERENCE_GRID`` strips); deviations are
law / exact - 1 in percent (positive: the law's force is larger in magnitude). Polach is
taken without reduction or falling friction (``POLACH_1999``), the form comparable with
Kalker's Coulomb theory.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from contact_plugin import (
    FASTSIM_VARIANTS,
    POLACH_1999,
    CreepForceModel,
    CreepForces,
    CreepLaw,
    CreepTable,
    PolachParameters,
    make_creep_model,
    make_variant_law,
    nominal_contact,
    nominal_spin,
)
from wheelset_mj.analysis.creep_axis import CreepAxis
from wheelset_mj.analysis.paper_tables import (
    PAPER_BOGIE_MASS,
    TABLES_CREEPAGE,
    TABLES_FRICTION_COEFFICIENT,
)
from wheelset_mj.config.params import Params, SupportKind, reference_params
from wheelset_mj.errors import ScenarioError

__all__ = [
    "EXACT_REFERENCE_GRID",
    "CreepAxis",
    "CurvePoint",
    "LawRow",
    "PaperCase",
    "creep_curve",
    "law_vs_exact",
    "law_vs_exact_markdown",
    "paper_cases",
]

EXACT_REFERENCE_GRID = (40, 40)  # exact solver strips for the reference (~0.5 % of converged)


@dataclass(frozen=True)
class CurvePoint:
    """One point of a creep curve: the swept creepage and the law's forces on the wheel."""

    creepage: float  # vx, vy [-] or phi [1/m], per the axis
    forces: CreepForces


def creep_curve(
    law: CreepForceModel,
    semi_axis_a: float,
    semi_axis_b: float,
    normal_load: float,
    friction_coefficient: float,
    axis: CreepAxis | str,
    values: np.ndarray | list[float],
) -> list[CurvePoint]:
    """The law's forces with one creepage swept over ``values`` and the others zero.

    semi_axis_a, semi_axis_b [m], normal_load N [N], friction_coefficient mu [-]."""
    ax = CreepAxis(axis)
    out = []
    for v in values:
        vx = float(v) if ax is CreepAxis.X else 0.0
        vy = float(v) if ax is CreepAxis.Y else 0.0
        sp = float(v) if ax is CreepAxis.SPIN else 0.0
        f = law.forces(semi_axis_a, semi_axis_b, normal_load, friction_coefficient, vx, vy, sp)
        out.append(CurvePoint(float(v), f))
    return out


@dataclass(frozen=True)
class PaperCase:
    """One of the paper's Tables 3-4 conditions."""

    table: int  # 3 (own load) or 4 (with m0)
    support: str  # "track" or "rollers"
    normal_load: float  # N [N]
    a: float  # [m]
    b: float  # [m]
    vx: float  # [-]
    vy: float  # [-]
    spin: float  # [1/m]
    friction_coefficient: float  # mu [-]


def paper_cases(
    params: Params | None = None, friction_coefficient: float = TABLES_FRICTION_COEFFICIENT
) -> list[PaperCase]:
    """The four cases (Tables 3, 4 x track, rollers) from ``params`` (default: reference)."""
    base = reference_params() if params is None else params
    cases = []
    for table in (3, 4):
        extra = PAPER_BOGIE_MASS * base.load.gravity if table == 4 else 0.0
        loaded = base.with_overrides({"load.extra_axle_load": extra})
        for kind in (SupportKind.TRACK, SupportKind.ROLLERS):
            p = loaded.with_support(kind)
            patch, _ = nominal_contact(p)
            cases.append(
                PaperCase(
                    table,
                    kind.value,
                    patch.normal_load,
                    patch.a,
                    patch.b,
                    TABLES_CREEPAGE,
                    TABLES_CREEPAGE,
                    nominal_spin(p),
                    friction_coefficient,
                )  # fmt: skip
            )
    return cases


@dataclass(frozen=True)
class LawRow:
    """One law on one case beside the exact solver."""

    case: PaperCase
    law: str
    forces: CreepForces
    exact: CreepForces
    seconds_per_call: float  # wall time of the law's call [s]

    def deviation(self, component: str) -> float:
        """(law / exact - 1) [%] of "tx", "ty" or "mz" (positive: the law's is larger)."""
        ref = float(getattr(self.exact, component))
        return 100.0 * (float(getattr(self.forces, component)) / ref - 1.0)


def law_vs_exact(
    laws: tuple[str, ...] = ("linear", "saturated", "fastsim", "fastrip", "polach", "table"),
    params: Params | None = None,
    table: CreepTable | None = None,
    exact_grid: tuple[int, int] = EXACT_REFERENCE_GRID,
    law_grid: tuple[int, int] = (20, 20),
    polach: PolachParameters = POLACH_1999,
) -> list[LawRow]:
    """Every law on every paper case beside the exact solver (the table law needs ``table``;
    it is skipped when ``table`` is None). A law is a ``CreepLaw`` name or one of FASTSIM's
    variants (``fastsim_variants.FASTSIM_VARIANTS``: fastsim-weighted, fastsim-elliptic,
    fastsim-weighted-elliptic), those, FASTSIM and FaStrip ("fastrip") on ``law_grid``."""
    base = reference_params() if params is None else params
    e, nu = base.material.youngs_modulus, base.material.poisson_ratio
    exact = make_creep_model(CreepLaw.EXACT, e, nu, grid=exact_grid)
    rows = []
    for case in paper_cases(base):
        args = (case.a, case.b, case.normal_load, case.friction_coefficient, case.vx, case.vy)
        ref = exact.forces(*args, case.spin)
        for name in laws:
            if name == CreepLaw.TABLE.value and table is None:
                continue
            try:
                law = (
                    make_variant_law(name, e, nu, grid=law_grid)
                    if name in FASTSIM_VARIANTS
                    else make_creep_model(name, e, nu, grid=law_grid, polach=polach, table=table)
                )
            except ValueError as exc:
                raise ScenarioError(f"law {name!r}: {exc}") from None
            law.forces(*args, case.spin)  # compile / warm
            t0 = time.perf_counter()
            f = law.forces(*args, case.spin)
            rows.append(LawRow(case, name, f, ref, time.perf_counter() - t0))
    return rows


def law_vs_exact_markdown(rows: list[LawRow]) -> str:
    """The rows as a markdown table (forces in N, moment in N m, deviations in %); each case
    opens with its reference row ("reference: exact", on the reference grid)."""
    head = (
        "| table | support | N [kN] | law | Tx [N] | dTx % | Ty [N] | dTy % | Mz [N m] | dMz % |\n"
        "|---|---|---|---|---|---|---|---|---|---|"
    )
    lines = [head]
    seen: set[tuple[int, str]] = set()
    for r in rows:
        c = r.case
        if (c.table, c.support) not in seen:
            seen.add((c.table, c.support))
            x = r.exact
            lines.append(
                f"| {c.table} | {c.support} | {c.normal_load / 1e3:.2f} | reference: exact "
                f"| {x.tx:.1f} | | {x.ty:.1f} | | {x.mz:.3f} | |"
            )
        f = r.forces
        lines.append(
            f"| {c.table} | {c.support} | {c.normal_load / 1e3:.2f} | {r.law} | {f.tx:.1f} | "
            f"{r.deviation('tx'):+.1f} | {f.ty:.1f} | {r.deviation('ty'):+.1f} | {f.mz:.3f} | "
            f"{r.deviation('mz'):+.1f} |"
        )
    return "\n".join(lines)
