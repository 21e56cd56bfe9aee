"""``wheelset-mj geometry``: contact geometry and creepages in steady rolling at the
constrained pose, as text or JSON."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from contact_plugin import GeometryModel
from wheelset_mj.commands.common import dump_json, params_from_args
from wheelset_mj.commands.option_bounds import check_pose
from wheelset_mj.config.scenario import VALID_KINEMATICS
from wheelset_mj.errors import NumericalError, ScenarioError

if TYPE_CHECKING:
    from contact_plugin import SteadyRolling
    from wheelset_mj.analysis.profile_geometry import PoseContacts


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``geometry`` sub-command."""
    p = sub.add_parser(
        "geometry",
        parents=[parent],
        help="contact geometry and creepages in steady rolling at the constrained pose",
    )
    p.add_argument(
        "--kinematics",
        choices=VALID_KINEMATICS,
        default="exact",
        help="paper closed forms (eqs 7-28, 48-49, corrected: docs/ERRATA.md) or the exact search",
    )
    p.add_argument(
        "--lateral",
        type=float,
        default=0.0,
        metavar="V",
        help="lateral displacement v [m], + left (default 0)",
    )
    p.add_argument(
        "--yaw",
        type=float,
        default=0.0,
        metavar="PSI",
        help="yaw angle psi [rad], + about z up (default 0)",
    )
    p.add_argument(
        "--longitudinal",
        type=float,
        default=0.0,
        metavar="U",
        help="longitudinal displacement u [m], + forward (matters on rollers)",
    )
    p.add_argument(
        "--speed",
        type=float,
        default=30.0,
        metavar="V",
        help="rolling speed V [m/s] > 0 (default 30)",
    )
    p.add_argument("--json", action="store_true", help="print JSON (SI units)")
    p.set_defaults(handler=run)


def payload(state: SteadyRolling) -> dict[str, Any]:
    """The JSON payload (wheelset keys, then one record per wheel, right then left)."""
    return {
        "kinematics": state.model.value,
        "speed": state.speed,
        "lateral": state.lateral,
        "yaw": state.yaw,
        "longitudinal": state.longitudinal,
        "roll": state.roll,
        "vertical": state.vertical,
        "wheels": [
            {
                "side": w.side,
                "rolling_radius": w.rolling_radius,
                "support_rolling_radius": w.support_rolling_radius,
                "contact_angle": w.contact_angle,
                "lateral_position": w.lateral_position,
                "shift": w.shift,
                "support_shift": w.support_shift,
                "gap": w.gap,
                "creepage": {
                    "longitudinal": w.creep_longitudinal,
                    "lateral": w.creep_lateral,
                    "spin": w.creep_spin,
                },
            }
            for w in state.wheels
        ],
        "coefficients": {
            "A0": state.A0,
            "C0": state.C0,
            "D0": state.D0,
            "lambda": state.lambda_,
        },
        "longitudinal_creepage_factor": state.longitudinal_creepage_factor,
    }


def profile_payload(pose: PoseContacts, support: str) -> dict[str, Any]:
    """The JSON payload of a profile parameter set (keys documented in the README)."""
    return {
        "support": support,
        "lateral": pose.lateral,
        "yaw": pose.yaw,
        "roll": pose.roll,
        "vertical": pose.vertical,
        "contacts": [
            {
                "wheel": c.wheel,
                "y": c.y,
                "z": c.z,
                "contact_angle": c.contact_angle,
                "rolling_radius": c.rolling_radius,
                "semi_axes": list(c.semi_axes),
                "normal_force": c.normal_force,
                "gap": c.gap,
            }
            for c in pose.contacts
        ],
        "rolling_radius_difference": pose.rolling_radius_difference,
    }


def _profile_table(pose: PoseContacts, support: str) -> str:
    lines = [
        f"support {support}, real profiles, v = {pose.lateral:g} m, psi = {pose.yaw:g} rad",
        f"roll phi = {pose.roll:.6e} rad, vertical w = {pose.vertical:.6e} m",
        f"{'wheel':>6s}{'y [m]':>12s}{'z [m]':>12s}{'angle [rad]':>13s}{'r [m]':>11s}"
        f"{'a [mm]':>9s}{'b [mm]':>9s}{'N [N]':>11s}",
    ]
    for c in pose.contacts:
        lines.append(
            f"{c.wheel:>6s}{c.y:12.6f}{c.z:12.6f}{c.contact_angle:13.5f}{c.rolling_radius:11.6f}"
            f"{c.semi_axes[0] * 1e3:9.3f}{c.semi_axes[1] * 1e3:9.3f}{c.normal_force:11.1f}"
        )
    lines.append(
        f"rolling radius difference r_left - r_right = {pose.rolling_radius_difference:.6e} m"
    )
    return "\n".join(lines)


def _table(state: SteadyRolling, support: str) -> str:
    lines = [
        f"support {support}, kinematics {state.model.value}, V = {state.speed:g} m/s, "
        f"v = {state.lateral:g} m, psi = {state.yaw:g} rad, u = {state.longitudinal:g} m",
        f"roll phi = {state.roll:.6e} rad, vertical w = {state.vertical:.6e} m",
        f"{'':24s}{'right':>16s}{'left':>16s}",
    ]
    rows = [
        ("rolling radius [m]", "rolling_radius"),
        ("support radius [m]", "support_rolling_radius"),
        ("contact angle [rad]", "contact_angle"),
        ("lateral position [m]", "lateral_position"),
        ("shift xi* [m]", "shift"),
        ("support shift xi [m]", "support_shift"),
        ("gap [m]", "gap"),
        ("creep long. [-]", "creep_longitudinal"),
        ("creep lat. [-]", "creep_lateral"),
        ("spin [1/m]", "creep_spin"),
    ]
    for label, attr in rows:
        r, le = (getattr(w, attr) for w in state.wheels)
        lines.append(f"{label:24s}{r:16.8g}{le:16.8g}")
    lines.append(
        f"A0 = {state.A0:.6g} 1/m, C0 = {state.C0:.6g} 1/m, D0 = {state.D0:.6g} m, "
        f"lambda = {state.lambda_:.6g}"
    )
    factor = state.longitudinal_creepage_factor
    lines.append(f"longitudinal creepage factor (vs track) = {factor:.6g}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Print the steady-rolling contact state (table, or JSON with ``--json``)."""
    from contact_plugin import steady_rolling
    from wheelset_mj.analysis.profile_geometry import pose_contacts

    params = params_from_args(args)
    check_pose(params, args.lateral, args.yaw, args.longitudinal)  # the flange's range
    if params.profiles is not None:
        try:
            pose = pose_contacts(params, args.lateral, args.yaw)
        except NumericalError as exc:  # the profile pair's contact search found no pose
            raise ScenarioError(
                f"--lateral {args.lateral:g} m --yaw {args.yaw:g} rad: no contact pose of the "
                f"profile pair ({exc}); try a smaller |--yaw| or |--lateral|"
            ) from None
        support = params.support.kind.value
        print(
            dump_json(profile_payload(pose, support))
            if args.json
            else _profile_table(pose, support)
        )
        return 0
    state = steady_rolling(
        params,
        GeometryModel(args.kinematics),
        lateral=args.lateral,
        yaw=args.yaw,
        longitudinal=args.longitudinal,
        speed=args.speed,
    )
    notes = model_notes(params, state)
    if args.json:
        out = payload(state)
        out["support"] = params.support.kind.value
        out["notes"] = notes
        print(dump_json(out))
    else:
        print("\n".join([_table(state, params.support.kind.value), *notes]))
    return 0


def model_notes(params: Any, state: SteadyRolling) -> list[str]:
    """Where a printed quantity differs from the one the linear stability model uses."""
    from wheelset_mj.analysis.stability.closed_form import linear_coefficients

    if state.model is not GeometryModel.PAPER:
        return []
    used = linear_coefficients(params, "paper").yaw_stiffness_factor
    if abs(used - state.D0) <= 1e-12 * max(1.0, abs(used)):
        return []
    return [
        f"note: D0 above is the paper's gamma0^2/A0 = {state.D0:.6g} m; on rollers the linear "
        f"stability model uses the corrected D0_eff = b0 (gamma0 + a0 kappa)/(1 + r0 kappa) = "
        f"{used:.6g} m (docs/ERRATA.md)"
    ]
