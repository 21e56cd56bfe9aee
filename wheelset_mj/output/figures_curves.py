"""The curves report section's figure (PNG): the rig's emulation error against the curve radius
(the set's rig and the limit rig) and against one roller's speed error. Computes no physics."""

from __future__ import annotations

from typing import TYPE_CHECKING

from wheelset_mj.atomic import save_figure

if TYPE_CHECKING:
    from wheelset_mj.output.report.section_curves import CurvesSectionRecord

QUANTITIES = (("creepage_y", "nu_y"), ("spin", "spin"), ("ty", "Ty"), ("lateral", "y"))


def plot_curves(record: CurvesSectionRecord, path: str) -> None:
    """Emulation error [%] per quantity against R [m] (one line per rig) and against the
    roller speed error [%], written to ``path``."""
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 5.2))
    rigs = sorted({r.roller_radius for r in record.radius_rows if r.errors is not None})
    for roller, line in zip(rigs, ("-", "--"), strict=False):
        rows = [r for r in record.radius_rows if r.roller_radius == roller and r.errors]
        for (key, label), marker in zip(QUANTITIES, ("o", "s", "^", "v"), strict=True):
            ys = [100.0 * r.errors[key] for r in rows if r.errors is not None]
            left.plot([r.radius for r in rows], ys, ls=line, marker=marker,
                      label=f"{label}, r_r {roller:g} m")  # fmt: skip
    left.set_xscale("log")
    left.set_yscale("log")
    left.set_xlabel("curve radius R [m]")
    left.set_ylabel("emulation error [% of the track's]")
    left.grid(alpha=0.3, which="both")
    left.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    rows = [r for r in record.speed_rows if r.errors is not None]
    for (key, label), marker in zip(QUANTITIES, ("o", "s", "^", "v"), strict=True):
        xs = [100.0 * r.speed_error for r in rows]
        ys = [100.0 * r.errors[key] for r in rows if r.errors is not None]
        right.plot(xs, ys, marker=marker, label=label)
    right.set_xscale("log")
    right.set_yscale("log")
    right.set_xlabel("one roller's speed error [%]")
    right.set_title("1600 m, the limit rig")
    right.grid(alpha=0.3, which="both")
    right.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)


__all__ = ["plot_curves"]
