"""Report section: scaled roller rigs and the roller radius.

Two studies of the report's parameter set, both with the linear closed-form model
(``wheelset_mj.analysis.stability``) and both kinematics (the paper's and the exact contact):

- the 1:``REPORT_PHI`` rig under each published scaling strategy
  (``wheelset_mj.analysis.scaling.prediction.scaled_rig_table``): the rig's critical speed, its
  similarity map to full scale (V_full = V_rig phi**n_speed), the scaling distortion c_scale and
  the rig's own bias c_rig (V_track = V_rig phi**n c_scale c_rig);
- the bias of the rollers against the track over the roller radius
  (``wheelset_mj.analysis.rig_design.rig_design`` over ``report_radii``, r0 / 4 .. 100 r0): every
  ratio to the track, the convergence to 1 as r_r -> infinity, and the smallest radius keeping
  the critical-speed bias within 2 % and 5 %.

``compute`` returns the typed record (the same numbers as ``rig_design.report_data``);
``render`` formats it as markdown and computes nothing. Speeds [m/s] (and km/h), radii [m].
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from wheelset_mj.analysis.rig_design import REPORT_PHI, RigDesign, report_radii, rig_design
from wheelset_mj.analysis.scaling.prediction import ScaledRigComparison, scaled_rig_table
from wheelset_mj.config.params import Params
from wheelset_mj.output.json_schema import source_name

__all__ = [
    "BIAS_PERCENT",
    "FIGURE",
    "RigDesignSectionRecord",
    "compute",
    "render",
]

BIAS_PERCENT = (2.0, 5.0)  # critical-speed biases [%] whose smallest roller radius is reported
FIGURE = "rig_design"  # key of the section's figure in ``render``'s figure_names
CONVERGENCE_RADII = (1.0, 10.0, 100.0)  # r_r / r0 at which the convergence is shown (nearest)


@dataclass(frozen=True)
class RigDesignSectionRecord:
    """The numbers of the section."""

    source: str  # the parameter set's file
    phi: float  # rig scale 1:phi [-]
    comparisons: tuple[ScaledRigComparison, ...]  # per published strategy and kinematics
    design: RigDesign  # the roller-radius study (exact_search off: F, e from the stability's)
    bias_percent: tuple[float, ...]  # [%]


def compute(
    params: Params, progress: Callable[[str], None] | None = None
) -> RigDesignSectionRecord:
    """The 1:``REPORT_PHI`` comparison and the roller-radius study of ``params`` (a few s)."""
    if progress is not None:
        progress(f"rig design: the 1:{REPORT_PHI:g} rig under each scaling strategy")
    comparisons = tuple(scaled_rig_table(params, REPORT_PHI))
    if progress is not None:
        progress("rig design: bias against the roller radius")
    design = rig_design(params, report_radii(params), BIAS_PERCENT, exact_search=False)
    return RigDesignSectionRecord(
        source=str(params.source),
        phi=REPORT_PHI,
        comparisons=comparisons,
        design=design,
        bias_percent=BIAS_PERCENT,
    )


def _speed(value: float | None) -> str:
    return "none in range" if value is None else f"{value:.2f} ({3.6 * value:.0f} km/h)"


def _num(value: float | None, fmt: str = ".4f") -> str:
    return "-" if value is None or not np.isfinite(value) else format(value, fmt)


def _scaling_table(rec: RigDesignSectionRecord) -> str:
    head = (
        "| strategy | kinematics | V_c rig [m/s] | phi^n | mapped [m/s] | full-scale rollers "
        "[m/s] | full-scale track [m/s] | c_scale | c_rig | similarities given up |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---|"
    )
    rows = []
    for c in rec.comparisons:
        v_rig = c.rig.critical_speed
        mapped = None if v_rig is None else v_rig * c.factor("speed")
        c_scale, c_rig = c.speed_corrections
        name = c.strategy.name + ("" if c.strategy.verified else " *")
        rows.append(
            f"| {name} | {c.kinematics.value} | {_speed(v_rig)} | {c.factor('speed'):.4g} | "
            f"{_speed(mapped)} | {_speed(c.full_rollers.critical_speed)} | "
            f"{_speed(c.full_track.critical_speed)} | {_num(c_scale)} | {_num(c_rig)} | "
            f"{', '.join(q.value for q in c.similarity.violated) or 'none'} |"
        )
    return head + "\n" + "\n".join(rows)


def _bias_table(design: RigDesign) -> str:
    r0 = design.rolling_radius
    head = (
        "| kinematics | critical-speed bias | smallest r_r [m] | r_r / r0 | note |\n"
        "|---|---:|---:|---:|---|"
    )
    rows = [
        f"| {b.kinematics.value} | {100.0 * b.bias:g} % | {_num(b.radius)} | "
        f"{_num(None if b.radius is None else b.radius / r0, '.3g')} | {b.note or '-'} |"
        for b in design.bias_radii
    ]
    return head + "\n" + "\n".join(rows)


def _convergence_table(design: RigDesign) -> str:
    x = design.radii / design.rolling_radius
    picks = sorted({int(np.argmin(np.abs(np.log(x / t)))) for t in CONVERGENCE_RADII})
    head = "| quantity | " + " | ".join(f"r_r / r0 = {x[i]:.3g}" for i in picks)
    head += " | (ratio - 1) r_r / r0 at the largest radius |\n|---|" + "---:|" * (len(picks) + 1)
    lines = [
        ("V_c rollers / track, paper kinematics", design.ratios["critical_speed_paper"]),
        ("V_c rollers / track, exact kinematics", design.ratios["critical_speed_exact"]),
        ("F paper, (r0 + r_r) / r_r", design.creepage_factor_paper),
        ("F derived closed form", design.creepage_factor_closed_form),
        ("F of the exact kinematics", design.creepage_factor_exact),
        ("D0 rollers / track, exact", design.ratios["D0_exact"]),
        ("Hertz semi-axis a rollers / track", design.ratios["semi_axis_a"]),
        ("Kalker f11 rollers / track", design.ratios["f11"]),
    ]
    body = "\n".join(
        f"| {name} | "
        + " | ".join(f"{float(v[i]):.6f}" for i in picks)
        + f" | {(float(v[-1]) - 1.0) * x[-1]:.4g} |"
        for name, v in lines
    )
    return head + "\n" + body


def render(record: RigDesignSectionRecord, figure_names: dict[str, str]) -> str:
    """The section's markdown; ``figure_names[FIGURE]``, when given, is the figure's file."""
    d = record.design
    unverified = any(not c.strategy.verified for c in record.comparisons)
    figure = (
        f"\n\n![bias of the rollers against the roller radius]({figure_names[FIGURE]})"
        if FIGURE in figure_names
        else ""
    )
    track = ", ".join(
        f"V_c = {_speed(v if np.isfinite(v) else None).replace(' (', ' m/s (', 1)} "
        f"with the {k} kinematics"
        for k, v in d.track_critical_speed.items()
    )
    note = (
        "\n\n\\* factor table derived from the strategy's stated base choices, not checked "
        "against the printed tables (`verified = false` in `models/scaling/strategies.toml`)."
        if unverified
        else ""
    )
    return (
        "## Scaled rigs and the roller radius\n\n"
        f"Parameter set `{source_name(record.source)}`; linear closed-form model. "
        f"A 1:{record.phi:g} rig "
        f"(rollers of radius r_r / {record.phi:g}) under each published scaling strategy: its "
        "critical speed V_c, mapped to full scale by the strategy's similarity factor phi^n; "
        "c_scale = V_c(full-scale rollers) / mapped is the scaling distortion (what the strategy "
        "does not keep similar), c_rig = V_c(track) / V_c(full-scale rollers) the rig's own bias "
        "(the finite roller radius); mapped x c_scale x c_rig is the track's V_c.\n\n"
        f"{_scaling_table(record)}{note}\n\n"
        f"Roller radius study (r_r from {d.radii[0]:.3g} m to {d.radii[-1]:.3g} m, "
        f"r0 = {d.rolling_radius:g} m; track: {track}). The smallest roller radius keeping "
        "|V_c(rollers) / V_c(track) - 1| within the bias from that radius up:\n\n"
        f"{_bias_table(d)}\n\n"
        "Convergence to the track: every ratio tends to 1 as r_r -> infinity like 1 + k r0 / r_r "
        "(the last column is k estimated at the largest radius; D0's track value is small, so "
        "its k is the largest). The paper's longitudinal creepage factor F = (r0 + r_r) / r_r "
        "stands beside the derived closed form and the exact contact's:\n\n"
        f"{_convergence_table(d)}{figure}"
    )
