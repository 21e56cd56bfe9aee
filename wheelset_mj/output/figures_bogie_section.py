"""The bogie report section's figure (PNG, matplotlib Agg): the linear critical speeds of the
bogie and of the single wheelset on track and rig, and the rig's gap to the track against the
roller radius with a 1/r_r reference line."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from wheelset_mj.atomic import save_figure

if TYPE_CHECKING:
    from wheelset_mj.output.report.section_bogie import BogieSectionRecord

__all__ = ["plot_bogie_section"]


def plot_bogie_section(record: BogieSectionRecord, path: str) -> None:
    """Left: V_c [m/s] of the bogie and the single wheelset (frame fixed) on track and on the
    rig, per kinematics (grouped bars; a missing V_c is left out). Right: |V_c(r_r) -
    V_c(track)| [m/s] against r_r [m] (log-log) per kinematics, with a dotted 1/r_r line
    through each series' last point. Written to ``path``."""
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11.0, 4.5))
    groups = [(r.support, r.kinematics) for r in record.bogie]
    single = {(s.support, s.kinematics): s.critical_speed for s in record.single}
    width = 0.38
    for k, (support, kin) in enumerate(groups):
        bogie = record.bogie[k].critical_speed
        lone = single.get((support, kin))
        if bogie is not None:
            ax.bar(k - width / 2, bogie, width, color="C0", label="bogie" if k == 0 else None)
        if lone is not None:
            ax.bar(
                k + width / 2, lone, width, color="C1",
                label="single wheelset (frame fixed)" if k == 0 else None,
            )  # fmt: skip
    ax.axhline(
        record.published_hopf, color="k", linestyle="--", label="published Hopf point (track)"
    )
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels([f"{s}\n{kin}" for s, kin in groups])
    ax.set_ylabel("linear critical speed [m/s]")
    ax.set_title(f"r_r = {record.roller_radius:g} m, {record.creep_model}")
    ax.legend(fontsize=8)
    for k, lim in enumerate(record.limits):
        pts = [
            (r, g) for r, g in zip(lim.radii, lim.gaps, strict=True) if g > 0 and math.isfinite(g)
        ]
        if not pts:
            continue
        radii, gaps = zip(*pts, strict=True)
        bx.loglog(radii, gaps, marker="o", color=f"C{k}", label=f"{lim.kinematics} kinematics")
        last_r, last_g = radii[-1], gaps[-1]
        bx.loglog(
            radii, [last_g * last_r / r for r in radii], linestyle=":", color=f"C{k}",
            label="1/r_r" if k == 0 else None,
        )  # fmt: skip
    bx.set_xlabel("roller radius r_r [m]")
    bx.set_ylabel("|V_c(rig) - V_c(track)| [m/s]")
    bx.set_title("rig -> track as r_r -> infinity")
    bx.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
