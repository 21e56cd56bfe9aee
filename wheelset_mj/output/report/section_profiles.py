"""Report section: real profiles, track against rollers.

The S1002 wheel on UIC60 1:40 (``models/params/s1002_uic60.toml``: gauge 1.435 m, flange-back
1.360 m, r0 0.46 m; the report's own set when it has a ``[profiles]`` section), on the track
and on rollers whose crown is the rail-head section revolved about the roller axis:

- equivalent conicity against amplitude (1-7 mm; Klingel wavelength of the rolling-radius
  difference function on the constraint manifold, EN 15302's definition, with the first
  harmonic beside it: ``wheelset_mj.analysis.profile_geometry.equivalent_conicity``);
- the centred pose's profile coefficients per support: local conicity d r_left / dv, roll per
  lateral A0 [1/m], the yaw gravitational factor D0 [m] and the longitudinal creepage per
  lateral d xi_x / dv [1/m], whose rollers/track ratio is the longitudinal creepage factor F
  (the paper's (r0 + r_r) / r_r for the dicone);
- the flange clearance (the lateral displacement of the jump onto the flange,
  ``wheelset_mj.analysis.profile_hunting.flange_contact_lateral``);
- the linear critical speeds, track and rollers, by the closed form at the equivalent conicity
  (3 mm) and by the any-model linearisation of the MuJoCo model with the profile pairs
  (``wheelset_mj.analysis.profile_dynamics.rig_vs_track``), with the rollers/track ratios.

``compute`` returns the typed record (the library's numbers); ``render`` formats it and
computes nothing; ``write_figure`` draws the conicity figure (``FIGURE``). SI units (speeds
also in km/h).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wheelset_mj.analysis.profile_dynamics import (
    DEFAULT_AMPLITUDE,
    ProfileStability,
    profile_stability,
)
from wheelset_mj.analysis.profile_geometry import (
    ConicityResult,
    equivalent_conicity,
    profile_setup,
)
from wheelset_mj.analysis.profile_hunting import LINEAR_SPEEDS, flange_contact_lateral
from wheelset_mj.config.params import Params, load_params
from wheelset_mj.output.json_schema import source_name

__all__ = [
    "AMPLITUDES",
    "FIGURE",
    "PROFILE_SET",
    "ProfilesSectionRecord",
    "compute",
    "render",
    "write_figure",
]

PROFILE_SET = "s1002_uic60"  # the shipped profile set used when the report's set has none
AMPLITUDES = np.arange(1.0, 7.5, 1.0) * 1e-3  # [m], amplitudes of the conicity table
FIGURE = "profiles_conicity"  # key of the section's figure in ``render``'s figure_names
SUPPORTS = ("track", "rollers")


@dataclass(frozen=True)
class ProfilesSectionRecord:
    """The numbers of the section (per support: "track", "rollers")."""

    source: str  # the profile parameter set's file
    wheel_profile: str
    rail_profile: str
    roller_radius: float  # r_r [m]
    amplitude: float  # [m], amplitude of the conicity used as lambda in the closed form
    conicity: dict[str, ConicityResult]  # against AMPLITUDES
    stability: dict[str, ProfileStability]
    flange_clearance: dict[str, float]  # [m]

    def ratio(self, name: str) -> float | None:
        """rollers / track of a ``ProfileStability`` field (None if either is missing)."""
        a, b = getattr(self.stability["rollers"], name), getattr(self.stability["track"], name)
        return None if a is None or b is None or b == 0.0 else float(a / b)


def compute(params: Params, progress: Callable[[str], None] | None = None) -> ProfilesSectionRecord:
    """The section's numbers for ``params`` if it has ``[profiles]``, else for
    ``PROFILE_SET``."""
    prof = params if params.profiles is not None else load_params(PROFILE_SET)
    pp = prof.profiles
    assert pp is not None
    conicity, stability, clearance = {}, {}, {}
    for kind in SUPPORTS:
        p = prof.with_support(kind)
        if progress is not None:
            progress(f"real profiles: conicity, coefficients and critical speeds on {kind}")
        conicity[kind] = equivalent_conicity(profile_setup(p), AMPLITUDES)
        stability[kind] = profile_stability(p, DEFAULT_AMPLITUDE, LINEAR_SPEEDS)
        clearance[kind] = flange_contact_lateral(p)
    return ProfilesSectionRecord(
        source=str(prof.source),
        wheel_profile=pp.wheel_profile,
        rail_profile=pp.rail_profile,
        roller_radius=float(prof.support.roller_radius),
        amplitude=DEFAULT_AMPLITUDE,
        conicity=conicity,
        stability=stability,
        flange_clearance=clearance,
    )


def write_figure(record: ProfilesSectionRecord, path: str | Path) -> Path:
    """The equivalent conicity against amplitude on both supports (PNG at ``path``)."""
    from wheelset_mj.output.figures_profiles import conicity_figure

    return conicity_figure(record.conicity, path)


def _num(value: float | None, fmt: str) -> str:
    return "-" if value is None or not np.isfinite(value) else format(value, fmt)


def _speed(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f} ({value * 3.6:.1f} km/h)"


def _conicity_table(record: ProfilesSectionRecord) -> str:
    head = "| amplitude [mm] | " + " | ".join(f"{k} Klingel | {k} harmonic" for k in SUPPORTS)
    rule = "|---:|" + "---:|---:|" * len(SUPPORTS)
    rows = []
    amps = record.conicity["track"].amplitudes
    for i, a in enumerate(amps):
        cells = " | ".join(
            f"{record.conicity[k].equivalent_conicity[i]:.4f} | "
            f"{record.conicity[k].equivalent_conicity_harmonic[i]:.4f}"
            for k in SUPPORTS
        )
        rows.append(f"| {a * 1e3:g} | {cells} |")
    return "\n".join([head + " |", rule, *rows])


def _coefficient_table(record: ProfilesSectionRecord) -> str:
    t, r = record.stability["track"], record.stability["rollers"]
    lines = [
        ("equivalent conicity at 3 mm [-]", "equivalent_conicity", ".4f"),
        ("local conicity d r_left / dv [-]", "local_conicity", ".4f"),
        ("roll per lateral A0 [1/m]", "roll_per_lateral", ".5f"),
        ("yaw gravitational factor D0 [m]", "yaw_factor", ".5f"),
        ("longitudinal creepage per lateral [1/m]", "longitudinal_creepage_per_v", ".5f"),
    ]
    rows = [
        f"| {label} | {_num(getattr(t, name), fmt)} | {_num(getattr(r, name), fmt)} | "
        f"{_num(record.ratio(name), '.4f')} |"
        for label, name, fmt in lines
    ]
    rows.append(
        f"| flange clearance [mm] | {record.flange_clearance['track'] * 1e3:.2f} | "
        f"{record.flange_clearance['rollers'] * 1e3:.2f} | "
        f"{record.flange_clearance['rollers'] / record.flange_clearance['track']:.4f} |"
    )
    head = "| quantity | track | rollers | rollers / track |\n|---|---:|---:|---:|"
    return head + "\n" + "\n".join(rows)


def _speed_table(record: ProfilesSectionRecord) -> str:
    t, r = record.stability["track"], record.stability["rollers"]
    lines = [
        ("closed form at the equivalent conicity", "closed_form_critical_speed"),
        ("any-model linearisation (profile pairs)", "any_model_critical_speed"),
    ]
    rows = [
        f"| {label} | {_speed(getattr(t, name))} | {_speed(getattr(r, name))} | "
        f"{_num(record.ratio(name), '.4f')} |"
        for label, name in lines
    ]
    head = (
        "| method | track V_c [m/s] | rollers V_c [m/s] | rollers / track |\n|---|---:|---:|---:|"
    )
    return head + "\n" + "\n".join(rows)


def render(record: ProfilesSectionRecord, figure_names: dict[str, str]) -> str:
    """The section's markdown; ``figure_names[FIGURE]``, when given, is the figure's file."""
    figure = (
        f"\n\n![equivalent conicity against amplitude]({figure_names[FIGURE]})"
        if FIGURE in figure_names
        else ""
    )
    return (
        "## Real profiles: S1002 on UIC60, track and rollers\n\n"
        f"Parameter set `{source_name(record.source)}`: wheel `{record.wheel_profile}` on rail "
        f"`{record.rail_profile}`; the rollers (r_r = {record.roller_radius:g} m) carry the "
        "rail-head section revolved about their axis.\n\n"
        "Equivalent conicity against amplitude (EN 15302's definition: the Klingel wavelength "
        "of the rolling-radius difference function on the rigid constraint manifold; the first "
        "harmonic beside it). At zero yaw the roller's section under the wheel is the rail's, "
        "so the two supports agree:\n\n"
        f"{_conicity_table(record)}{figure}\n\n"
        "Profile coefficients at the centred pose (central differences on the constraint "
        "manifold); the rollers/track ratio of the longitudinal creepage per lateral is the "
        "longitudinal creepage factor F. The flange clearance is the lateral displacement of "
        "the jump onto the flange (0.25 mm resolution):\n\n"
        f"{_coefficient_table(record)}\n\n"
        "Linear critical speeds. Closed form: the (v, psi) model with lambda = the equivalent "
        f"conicity at {record.amplitude * 1e3:g} mm, A0 and D0 of the profiles and the Kalker "
        "coefficients of the nominal dicone patch (the textbook estimate). Any-model: the "
        "least-damped hunting eigenvalue of the MuJoCo model with the profile pairs and linear "
        "creep, linearised about the centred pose (a local linearisation: the contact is "
        "piecewise smooth):\n\n"
        f"{_speed_table(record)}"
    )
