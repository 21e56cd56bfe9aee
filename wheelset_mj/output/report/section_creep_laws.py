"""Report section: the creep-force laws against Kalker's exact theory, track vs rollers.

``compute(params, progress)`` evaluates every law of ``LAWS`` on the paper's Tables 3-4 cases
(``wheelset_mj.analysis.creep_laws.law_vs_exact``: the nominal contact on track and on rollers,
own load and with m0, vx = vy = 0.002, the spin gamma0 (1/r0 + 1/r_r), mu = 0.37) beside the
exact solver on ``EXACT_GRID`` strips (FASTSIM, its variants and FaStrip on ``LAW_GRID``),
and one pure lateral creep curve (Table 3, rollers) for the figure. ``render(record,
figure_names)`` writes the markdown.

Deviations. Per case, e_T = |T_law - T_exact| / (mu N) (T = (Tx, Ty), the error in units of
the friction limit) and the components' law / exact - 1 [%]. The question of the section is
whether a law's error cancels between the two supports: the rig-to-track ratio of the
resultant |T| computed with the law against the same ratio with the exact theory,

    r_err = (|T|_rollers / |T|_track)_law / (|T|_rollers / |T|_track)_exact - 1   [%],

per load (Table 3, Table 4). |r_err| small means the law's error is common to both supports
and drops out of a rig-vs-track comparison; otherwise it does not.

Traction distributions. On the same patch, for pure longitudinal creepage and pure spin of
normalised size s = ``DISTRIBUTION_SIZE`` (s = 1: Vermeulen-Johnson's saturation point,
vx = 3 mu N / (G c^2 C11), phi = 3 mu N / (G c^3 C23), c = sqrt(a b); as the FaStrip tests),
the exact solver's traction maps (``EXACT_GRID``, ``full=True``), FaStrip's (``fastrip_ref``)
and FASTSIM's (``fastsim_ref``, parabolic bound) on the same nx x ny. Per law and case the
pressure-weighted RMS of the traction error,

    e_p = sqrt( sum_k w_k |p_law,k - p_exact,k|^2 ) / (mu p0),   w_k = p_exact,k / sum p_exact,

p0 = 3N / (2 pi a b), elementwise (the three grids have the same strips and nx elements per
strip; the exact solver's element centres lie within 0.3 % of a of FASTSIM's, 1.8 % on the two
outermost strips, whose half-lengths it fits to the ellipse), and the centre strip's (j = ny // 2,
y = b / ny) traction series for the figure.

The exact reference here is the 20 x 20 strip grid (the analysis' default 40 x 40 costs about
(40/20)^6 = 64 times as much: the dense solve grows as (NX NY)^3). Measured once for the reference
parameters: the 20 x 20 resultants differ from 40 x 40 by at most 1.1 % (Table 4, heavier load),
which bounds how finely the deviations below can be read.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from contact_plugin import (
    FASTSIM_VARIANTS,
    POLACH_1999,
    POLACH_DRY,
    CreepLaw,
    CreepTable,
    exact_rolling,
    fastrip_ref,
    fastsim_ref,
    kalker_coefficients,
    load_creep_table,
    make_creep_model,
    make_variant_law,
)
from wheelset_mj.analysis.creep_laws import (
    CreepAxis,
    CurvePoint,
    LawRow,
    PaperCase,
    creep_curve,
    law_vs_exact,
    paper_cases,
)
from wheelset_mj.config.files import data_path
from wheelset_mj.config.params import Params

__all__ = [
    "EXACT_GRID",
    "LAWS",
    "CreepLawsRecord",
    "RatioRow",
    "StripTraction",
    "compute",
    "render",
    "resultant_error",
]

EXACT_GRID = (20, 20)  # exact solver strips for the section's reference
LAW_GRID = (20, 20)  # the grid of FASTSIM, its variants and FaStrip
LAWS = (
    "saturated",
    "fastsim",
    "fastsim-weighted",
    "fastsim-elliptic",
    "fastsim-weighted-elliptic",
    "fastrip",
    "polach",
    "table",
)
CURVE_LAWS = ("fastsim", "fastsim-elliptic", "fastrip", "polach", "table")
CURVE_VY = tuple(float(v) for v in np.linspace(0.0, 4e-3, 11))  # lateral creepage vy [-]
TRACTION_SPEED = 30.0  # V [m/s] of the falling-friction traction curve (slip velocity w = V vx)
TRACTION_VX = tuple(
    float(v) for v in np.concatenate([np.linspace(0.0, 0.004, 9), np.linspace(0.006, 0.04, 9)])
)  # longitudinal creepage [-]: fine where the curves rise, coarse on the falling branch
TABLE_FILE = ("tables", "creep_table.npz")
DISTRIBUTION_SIZE = 0.3  # normalised creepage s of the traction-distribution cases [-]
DISTRIBUTION_CASES = ("vx", "spin")  # pure longitudinal creepage, pure spin
DISTRIBUTION_LAWS = ("exact", "fastrip", "fastsim")
LAW_LABELS = {"exact": "exact", "fastrip": "FaStrip", "fastsim": "FASTSIM"}


@dataclass(frozen=True)
class RatioRow:
    """One law, one load: its resultant's deviation on each support and the ratio's error."""

    law: str
    table: int  # 3 or 4
    track: float  # |T|_law / |T|_exact - 1 on track [%]
    rollers: float  # the same on rollers [%]
    ratio_error: float  # r_err of the module docstring [%]


@dataclass(frozen=True)
class StripTraction:
    """One law's traction distribution on one case of the module docstring: its centre strip
    and the RMS of its error map against the exact theory's."""

    law: str  # "exact", "fastrip" or "fastsim"
    case: str  # "vx" (pure longitudinal creepage) or "spin" (pure spin)
    creepages: tuple[float, float, float]  # (vx [-], vy [-], spin [1/m])
    component: str  # the plotted component: "px" for the vx case, "py" for the spin case
    y_over_b: float  # the centre strip's y / b [-]
    x_over_a: tuple[float, ...]  # its element centres x / a [-], leading edge (+1) first
    traction: tuple[float, ...]  # the component (on the wheel) / (mu p0) [-]
    pressure: tuple[float, ...]  # the law's normal pressure / p0 [-]
    rms_error: float  # e_p of the module docstring [-] (0 for the exact theory)


@dataclass(frozen=True)
class CreepLawsRecord:
    """Everything the section prints."""

    rows: tuple[LawRow, ...]  # law_vs_exact's rows (each law on each case)
    ratios: tuple[RatioRow, ...]
    exact_grid: tuple[int, int]
    law_grid: tuple[int, int]
    curve_case: PaperCase  # the case of the creep curves (vx = spin = 0 there)
    curves: tuple[tuple[str, tuple[CurvePoint, ...]], ...]  # ("exact", ...) first
    seconds: float  # wall time of compute [s]
    # longitudinal traction curves on curve_case's patch: exact (constant mu), Polach 2005 dry
    # without and with falling friction at TRACTION_SPEED
    traction: tuple[tuple[str, tuple[CurvePoint, ...]], ...] = ()
    # traction distributions on curve_case's patch (DISTRIBUTION_LAWS x DISTRIBUTION_CASES)
    distribution: tuple[StripTraction, ...] = ()


def resultant_error(row: LawRow) -> float:
    """e_T = |T_law - T_exact| / (mu N) [-] of one row."""
    f, x, c = row.forces, row.exact, row.case
    return math.hypot(f.tx - x.tx, f.ty - x.ty) / (c.friction_coefficient * c.normal_load)


def _resultant_deviation(row: LawRow) -> float:
    """|T|_law / |T|_exact - 1 [%]."""
    f, x = row.forces, row.exact
    return 100.0 * (math.hypot(f.tx, f.ty) / math.hypot(x.tx, x.ty) - 1.0)


def _ratios(rows: list[LawRow]) -> list[RatioRow]:
    by_key = {(r.law, r.case.table, r.case.support): r for r in rows}
    out = []
    for law in dict.fromkeys(r.law for r in rows):
        for table in (3, 4):
            t, r = by_key.get((law, table, "track")), by_key.get((law, table, "rollers"))
            if t is None or r is None:
                continue
            law_ratio = math.hypot(r.forces.tx, r.forces.ty) / math.hypot(t.forces.tx, t.forces.ty)
            ex_ratio = math.hypot(r.exact.tx, r.exact.ty) / math.hypot(t.exact.tx, t.exact.ty)
            out.append(
                RatioRow(
                    law,
                    table,
                    _resultant_deviation(t),
                    _resultant_deviation(r),
                    100.0 * (law_ratio / ex_ratio - 1.0),
                )  # fmt: skip
            )
    return out


def _load_table() -> CreepTable | None:
    try:
        return load_creep_table(data_path(*TABLE_FILE))
    except (OSError, ValueError):
        return None


def compute(params: Params, progress: Callable[[str], None] | None = None) -> CreepLawsRecord:
    """Every law of ``LAWS`` on the paper's cases beside the exact solver (``EXACT_GRID``),
    and the lateral creep curves of ``CURVE_LAWS`` and the exact theory."""
    start = time.perf_counter()
    if progress is not None:
        progress("compare: creep laws vs the exact theory (paper's Tables 3-4 cases)")
    table = _load_table()
    rows = law_vs_exact(LAWS, params, table=table, exact_grid=EXACT_GRID, law_grid=LAW_GRID)
    case = next(c for c in paper_cases(params) if c.table == 3 and c.support == "rollers")
    e, nu = params.material.youngs_modulus, params.material.poisson_ratio
    curves: list[tuple[str, tuple[CurvePoint, ...]]] = []
    for name in ("exact", *CURVE_LAWS):
        if name == CreepLaw.TABLE.value and table is None:
            continue
        grid = EXACT_GRID if name == CreepLaw.EXACT.value else LAW_GRID
        law = (
            make_variant_law(name, e, nu, grid=LAW_GRID)
            if name in FASTSIM_VARIANTS
            else make_creep_model(name, e, nu, grid=grid, polach=POLACH_1999, table=table)
        )
        pts = creep_curve(
            law, case.a, case.b, case.normal_load, case.friction_coefficient, CreepAxis.Y,
            list(CURVE_VY),
        )  # fmt: skip
        curves.append((name, tuple(pts)))
    traction = _traction_curves(case, e, nu)
    distribution = _distributions(case, e, nu)
    return CreepLawsRecord(
        tuple(rows), tuple(_ratios(rows)), EXACT_GRID, LAW_GRID, case, tuple(curves),
        time.perf_counter() - start, traction, distribution,
    )  # fmt: skip


def distribution_creepages(
    case: PaperCase, youngs_modulus: float, poisson_ratio: float, which: str, size: float
) -> tuple[float, float, float]:
    """(vx [-], vy [-], spin [1/m]) of normalised size ``size`` on ``case``'s patch: pure vx
    (``which == "vx"``, vx = 3 s mu N / (G c^2 C11)) or pure spin (phi = 3 s mu N /
    (G c^3 C23)); G = E / (2 (1 + nu)), c = sqrt(a b), Kalker's coefficients at a/b."""
    g = youngs_modulus / (2.0 * (1.0 + poisson_ratio))
    c = math.sqrt(case.a * case.b)
    c11, _, c23, _ = kalker_coefficients(case.a / case.b, poisson_ratio)
    unit = 3.0 * size * case.friction_coefficient * case.normal_load / (g * c * c)
    if which == "vx":
        return unit / c11, 0.0, 0.0
    if which == "spin":
        return 0.0, 0.0, unit / (c * c23)
    raise ValueError(f"distribution case must be 'vx' or 'spin', got {which!r}")


def _distributions(
    case: PaperCase, youngs_modulus: float, poisson_ratio: float
) -> tuple[StripTraction, ...]:
    """The traction distributions of the module docstring (exact, FaStrip, FASTSIM per case)."""
    a, b, n, mu = case.a, case.b, case.normal_load, case.friction_coefficient
    g = youngs_modulus / (2.0 * (1.0 + poisson_ratio))
    c11, c22, c23, _ = kalker_coefficients(a / b, poisson_ratio)
    p0 = 1.5 * n / (math.pi * a * b)
    nx, ny = EXACT_GRID
    j = ny // 2
    out: list[StripTraction] = []
    for which in DISTRIBUTION_CASES:
        cr = distribution_creepages(case, youngs_modulus, poisson_ratio, which, DISTRIBUTION_SIZE)
        ex = exact_rolling(
            a, b, n, mu, youngs_modulus, poisson_ratio, *cr, grid=EXACT_GRID, full=True
        )
        assert ex.x is not None and ex.y is not None and ex.px is not None
        assert ex.py is not None and ex.pressure is not None
        weight = ex.pressure / ex.pressure.sum()
        maps = [("exact", ex.x, ex.y, ex.px, ex.py, ex.pressure)]
        for name, law in (("fastrip", fastrip_ref), ("fastsim", fastsim_ref)):
            r = law(a, b, n, mu, g, c11, c22, c23, *cr, nx, ny)
            assert r.x is not None and r.y is not None and r.px is not None
            assert r.py is not None and r.pressure is not None
            maps.append((name, r.x, r.y, r.px, r.py, r.pressure))
        for name, x, y, px, py, pressure in maps:
            err = np.hypot(px - ex.px, py - ex.py) / (mu * p0)
            q = px if which == "vx" else py
            out.append(
                StripTraction(
                    name,
                    which,
                    cr,
                    "px" if which == "vx" else "py",
                    float(y[j, 0] / b),
                    tuple(float(v) for v in x[j] / a),
                    tuple(float(v) for v in q[j] / (mu * p0)),
                    tuple(float(v) for v in pressure[j] / p0),
                    float(np.sqrt((err**2 * weight).sum())),
                )  # fmt: skip
            )
    return tuple(out)


def strip_traction(rec: CreepLawsRecord, law: str, case: str) -> StripTraction:
    """The record's distribution of ``law`` on ``case`` ("vx" or "spin")."""
    return next(d for d in rec.distribution if d.law == law and d.case == case)


def _traction_curves(
    case: PaperCase, youngs_modulus: float, poisson_ratio: float
) -> tuple[tuple[str, tuple[CurvePoint, ...]], ...]:
    """Tx against vx (``TRACTION_VX``) on ``case``'s patch: the exact theory (constant mu),
    Polach 2005 dry at rest (mu = mu0) and at ``TRACTION_SPEED`` (falling friction
    mu(w) = mu0 ((1 - A) exp(-B w) + A), w = V vx; Polach 2005 eq 9)."""
    laws = (
        ("exact", make_creep_model("exact", youngs_modulus, poisson_ratio, grid=EXACT_GRID)),
        (
            "polach dry, mu = mu0",
            make_creep_model("polach", youngs_modulus, poisson_ratio, polach=POLACH_DRY),
        ),
        (
            f"polach dry, falling friction at {TRACTION_SPEED:g} m/s",
            make_creep_model(
                "polach", youngs_modulus, poisson_ratio, polach=POLACH_DRY, speed=TRACTION_SPEED
            ),
        ),
    )
    out = []
    for name, law in laws:
        pts = creep_curve(
            law, case.a, case.b, case.normal_load, case.friction_coefficient, CreepAxis.X,
            list(TRACTION_VX),
        )  # fmt: skip
        out.append((name, tuple(pts)))
    return tuple(out)


def traction_end(rec: CreepLawsRecord, name_start: str) -> float:
    """|Tx| / (mu0 N) at the largest creepage of the traction curve whose name starts so."""
    pts = next(p for n, p in rec.traction if n.startswith(name_start))
    c = rec.curve_case
    return abs(pts[-1].forces.tx) / (c.friction_coefficient * c.normal_load)


def _law_table(rec: CreepLawsRecord) -> str:
    lines = [
        "| table | support | N [kN] | law | Tx [N] | dTx % | Ty [N] | dTy % | e_T [% mu N] "
        "| Mz [N m] |",
        "|---|---|---:|---|---:|---:|---:|---:|---:|---:|",
    ]
    seen: set[tuple[int, str]] = set()
    for r in rec.rows:
        c = r.case
        head = f"| {c.table} | {c.support} | {c.normal_load / 1e3:.2f} "
        if (c.table, c.support) not in seen:
            seen.add((c.table, c.support))
            x = r.exact
            lines.append(f"{head}| **exact** | {x.tx:.1f} | | {x.ty:.1f} | | | {x.mz:.3f} |")
        f = r.forces
        lines.append(
            f"{head}| {r.law} | {f.tx:.1f} | {r.deviation('tx'):+.1f} | {f.ty:.1f} | "
            f"{r.deviation('ty'):+.1f} | {100.0 * resultant_error(r):.2f} | {f.mz:.3f} |"
        )
    return "\n".join(lines)


def _ratio_table(rec: CreepLawsRecord) -> str:
    lines = [
        "| law | table | resultant dev. track % | resultant dev. rollers % "
        "| rig/track ratio error % |",
        "|---|---|---:|---:|---:|",
    ]
    for q in rec.ratios:
        lines.append(
            f"| {q.law} | {q.table} | {q.track:+.2f} | {q.rollers:+.2f} | {q.ratio_error:+.2f} |"
        )
    return "\n".join(lines)


def _finding(rec: CreepLawsRecord) -> str:
    fast = [q for q in rec.ratios if q.law == "fastsim"]
    if not fast:
        return ""
    parts = [
        f"Table {q.table}: {q.track:+.1f} % on track, {q.rollers:+.1f} % on rollers, "
        f"so the rig-to-track ratio is off by {q.ratio_error:+.1f} %"
        for q in fast
    ]
    worst = max(fast, key=lambda q: abs(q.ratio_error))
    verdict = (
        "FASTSIM's error does not cancel between the supports"
        if abs(worst.ratio_error) >= 0.5
        else "FASTSIM's error cancels between the supports to within 0.5 %"
    )
    best = min(
        (q for q in rec.ratios if q.table == worst.table),
        key=lambda q: abs(q.ratio_error),
    )
    return (
        f"FASTSIM's resultant against the exact theory: {'; '.join(parts)}. {verdict} "
        f"(worst at Table {worst.table}: {worst.ratio_error:+.1f} %). At that load the "
        f"smallest ratio error is {best.law}'s ({best.ratio_error:+.2f} %).{_fastrip_finding(rec)}"
    )


def _fastrip_finding(rec: CreepLawsRecord) -> str:
    """FaStrip's resultant deviations and ratio errors in one sentence ("" without its rows)."""
    strip = [q for q in rec.ratios if q.law == "fastrip"]
    if not strip:
        return ""
    worst = max(max(abs(q.track), abs(q.rollers)) for q in strip)
    parts = ", ".join(f"{q.ratio_error:+.2f} % (Table {q.table})" for q in strip)
    return (
        f" FaStrip's resultant is within {worst:.1f} % of the exact theory on every case and "
        f"its rig-to-track ratio error is {parts}."
    )


def _peak_x(d: StripTraction) -> float:
    """x / a [-] of the largest |traction| on the strip."""
    return d.x_over_a[int(np.argmax(np.abs(d.traction)))]


def _distribution_text(rec: CreepLawsRecord) -> str:
    """The traction-distribution paragraph, its RMS table and its reading ("" without them)."""
    if not rec.distribution:
        return ""
    vx = strip_traction(rec, "exact", "vx").creepages[0]
    spin = strip_traction(rec, "exact", "spin").creepages[2]
    lines = [
        "| law | RMS error vx [% mu p0] | RMS error spin [% mu p0] |",
        "|---|---:|---:|",
    ]
    for law in DISTRIBUTION_LAWS[1:]:
        e_vx, e_sp = (100.0 * strip_traction(rec, law, k).rms_error for k in DISTRIBUTION_CASES)
        lines.append(f"| {LAW_LABELS[law]} | {e_vx:.1f} | {e_sp:.1f} |")
    ratios = [
        strip_traction(rec, "fastrip", k).rms_error / strip_traction(rec, "fastsim", k).rms_error
        for k in DISTRIBUTION_CASES
    ]
    fs_spin, ex_spin = strip_traction(rec, "fastsim", "spin"), strip_traction(rec, "exact", "spin")
    excess = max(
        abs(q) - p for q, p in zip(fs_spin.traction, ex_spin.pressure, strict=True)
    )  # above the Hertz bound mu p, in mu p0
    peaks = {law: _peak_x(strip_traction(rec, law, "vx")) for law in DISTRIBUTION_LAWS}
    times = f"{ratios[0]:.2f} (vx) and {ratios[1]:.2f} (spin) times FASTSIM's"
    closer = (
        "FaStrip's strip solution puts the adhesion-zone traction where the exact theory has "
        f"it (its RMS error is {times})"
        if max(ratios) < 0.5
        else f"FaStrip's RMS error is {times}"
    )
    nx, ny = rec.exact_grid
    return (
        "\n\nTraction distributions, not only forces (FaStrip's point: Sichani, Enblom and Berg "
        "2016): on the same patch, pure longitudinal creepage and pure spin of normalised size "
        f"s = {DISTRIBUTION_SIZE:g} (s = 1: 3 mu N / (G c^2 C11) for vx, 3 mu N / (G c^3 C23) "
        f"for spin; here vx = {vx:.3g}, spin = {spin:.3g} 1/m), the exact, FaStrip and "
        f"FASTSIM traction maps on {nx} x {ny} elements, and the pressure-weighted RMS of "
        "|p_law - p_exact| / (mu p0) over the patch (weights p_exact / sum p_exact, p0 = "
        "3N / (2 pi a b)).\n\n"
        + "\n".join(lines)
        + f"\n\n{closer}; FASTSIM's parabolic traction bound lets its traction exceed the "
        f"Hertz bound mu p (by up to {excess:.2f} mu p0 on the centre strip under spin) and "
        f"shifts the peak of |p_x| under vx to x/a = {peaks['fastsim']:+.2f} (exact "
        f"{peaks['exact']:+.2f}, FaStrip {peaks['fastrip']:+.2f}; elements of "
        f"{2.0 / nx:.2f} a on the centre strip)."
    )


def render(rec: CreepLawsRecord, figure_names: dict[str, str]) -> str:
    """The section's markdown; ``figure_names["creep_laws"]``, if given, is the creep-curve
    figure's file name (``wheelset_mj.output.figures_creep_laws.plot_creep_laws``)."""
    fig = figure_names.get("creep_laws")
    figure = ""
    if fig:
        c = rec.curve_case
        left = "Top left" if rec.distribution else "Left"
        figure = (
            f"\n\n![Creep curves, Table 3 rollers patch]({fig})\n\n"
            f"{left}: lateral creep curves on the Table 3 rollers patch (a = {c.a * 1e3:.2f} mm, "
            f"b = {c.b * 1e3:.2f} mm, N = {c.normal_load:.0f} N), vx = spin = 0; Polach as in "
            "the table (1999, no falling friction)."
        )
    if fig and rec.traction:
        d = POLACH_DRY
        w_end = TRACTION_SPEED * TRACTION_VX[-1]
        right = "Top right" if rec.distribution else "Right"
        figure += (
            f" {right}: the longitudinal traction curve on the same patch with Polach's 2005 dry "
            f"set (k_A = {d.k_a:g}, k_S = {d.k_s:g}, A = {d.a_ratio:g}, B = {d.b_decay:g} s/m) "
            f"at rest and with falling friction at V = {TRACTION_SPEED:g} m/s: at vx = "
            f"{TRACTION_VX[-1]:g} (slip velocity w = {w_end:.2f} m/s) |Tx| / (mu0 N) is "
            f"{traction_end(rec, 'polach dry, falling'):.3f}, against "
            f"{traction_end(rec, 'polach dry, mu'):.3f} without falling friction and "
            f"{traction_end(rec, 'exact'):.3f} for the exact theory (constant mu); the "
            f"falling branch tends to A mu0 N = {d.a_ratio:g} mu0 N."
        )
    if fig and rec.distribution:
        y = strip_traction(rec, "exact", "vx").y_over_b
        figure += (
            f" Bottom: the tractions on the centre strip (y = {y:.3f} b) of the distribution "
            "cases above, p_x under pure vx and p_y under pure spin, over mu p0; the grey "
            "line is the Hertz bound -mu p, material enters at the leading edge x = +a."
        )
    return (
        "## Creep-force laws against Kalker's exact theory, track vs rollers\n\n"
        "Each law on the conditions of the paper's Tables 3-4 (nominal contact, vx = vy = "
        f"0.002, spin gamma0 (1/r0 + 1/r_r), mu = {rec.rows[0].case.friction_coefficient:g}), "
        f"beside Kalker's exact theory (`contact_plugin.mechanics.exact`, "
        f"{rec.exact_grid[0]} x {rec.exact_grid[1]} strips; 20 x 20 is within 1.1 % of "
        f"40 x 40 on these cases). FASTSIM, its variants and FaStrip (Kalker's strip theory "
        "in each strip's adhesion zone, a FASTSIM march's maximum-dissipation slip direction in "
        "its slip zone; "
        f"`contact_plugin.mechanics.fastrip`) on {rec.law_grid[0]} x {rec.law_grid[1]}; "
        "Polach without falling friction or reduction (Polach 1999); "
        "the table law interpolates exact results (`models/tables/creep_table.npz`). dTx, "
        "dTy: law / exact - 1; e_T = |T_law - T_exact| / (mu N). Mz is printed, not compared: "
        "on Table 3 it is near zero and its relative deviation means nothing.\n\n"
        f"{_law_table(rec)}\n\n"
        "Does the error cancel between the supports? Resultant deviation: |T|_law / "
        "|T|_exact - 1 on each support; the ratio error: (|T|_rollers/|T|_track)_law / "
        "(|T|_rollers/|T|_track)_exact - 1.\n\n"
        f"{_ratio_table(rec)}\n\n"
        f"{_finding(rec)}{_distribution_text(rec)}{figure}\n\n"
        f"(computed in {rec.seconds:.1f} s)"
    )
