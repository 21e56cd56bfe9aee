"""Linear stability with real profiles, track against rollers: equivalent conicity and the
linear critical speeds (closed form at the equivalent conicity, and the any-model
linearisation of the MuJoCo model with the profile contact).

Methods (both supports, the set's suspension and masses):

- ``conicity``: the equivalent conicity at ``amplitude`` (default 3 mm) by the Klingel
  wavelength of the rolling-radius-difference function on the constraint manifold
  (``wheelset_mj.analysis.profile_geometry.equivalent_conicity``; EN 15302's definition);
- ``closed_form``: the closed-form (v, psi) model of ``wheelset_mj.analysis.stability.
  closed_form`` with its coefficient record from the paper's closed forms of the set's dicone
  stand-in (``[wheelset]``, ``[support]``), where the conicity lambda is replaced by the
  equivalent conicity and the roll per lateral A0 and the yaw gravitational factor D0 by the
  profile manifold's (``contact_plugin.geometry.profiles.kinematics.profile_coefficients``);
  the Kalker coefficients are those of the nominal dicone patch (``nominal_patch``), so this is
  the textbook "wheelset at the equivalent conicity" estimate, not a profile-exact one;
- ``any_model``: the least-damped hunting eigenvalue of the MuJoCo model itself
  (``stability.any_model``, linear creep) about the centred rolling pose with the profile
  pairs, critical speed where its real part crosses zero. The profile contact is piecewise
  smooth (two points at the centred S1002/UIC60 pose), so this is a local linearisation.

``linear_stability`` is what ``wheelset-mj stability`` reports for a profile set: the
any-model critical speed (``LinearMethod.ANY_MODEL``, the default) or the closed form at the
equivalent conicity (``LinearMethod.EQUIVALENT_CONICITY``), saying which in ``method``. Check:
the paper's dicone written as profiles (``contact_plugin.geometry.profiles.dicone``) gives the
analytic dicone's critical speed (tests/wheelset_mj/analysis/test_profile_stability.py).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING, Any

import numpy as np

from contact_plugin import ProfileContactSetup, nominal_contact, profile_coefficients
from wheelset_mj.analysis.profile_geometry import equivalent_conicity, profile_setup
from wheelset_mj.analysis.stability import any_model
from wheelset_mj.analysis.stability.closed_form import (
    LinearModel,
    closed_form_model,
    linear_coefficients,
)
from wheelset_mj.analysis.stability.sweep import CriticalSpeed
from wheelset_mj.analysis.stability.sweep import critical_speed as closed_critical_speed
from wheelset_mj.analysis.stability.sweep import sweep as closed_sweep
from wheelset_mj.config.params import Params
from wheelset_mj.dofs import Dof
from wheelset_mj.errors import ParameterError

if TYPE_CHECKING:
    from wheelset_mj.sim.simulation import Simulation

DEFAULT_AMPLITUDE = 3.0e-3  # [m], amplitude of the equivalent conicity used as lambda
SETTLE_TIME = 0.1  # [s], settling of the centred rolling pose before the linearisation
MAX_BRACKETS = 40  # any-model: at most this many grid intervals (brentq refines each crossing)


class LinearMethod(Enum):
    """How the linear critical speed of a profile set is found (module docstring)."""

    ANY_MODEL = "any-model"
    EQUIVALENT_CONICITY = "closed-form-equivalent-conicity"


@dataclass(frozen=True)
class ProfileStability:
    """One support's linear stability with real profiles (SI)."""

    support: str
    amplitude: float  # [m], amplitude of the equivalent conicity
    equivalent_conicity: float  # [-], Klingel
    local_conicity: float  # [-], d r_left / dv at the centre (profile manifold)
    roll_per_lateral: float  # A0 [1/m], profile manifold
    yaw_factor: float  # D0 [m], profile manifold
    longitudinal_creepage_per_v: float  # d xi_x,right / dv [1/m], steady rolling
    closed_form_critical_speed: float | None  # [m/s]
    any_model_critical_speed: float | None  # [m/s], None when not computed or not bracketed

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return dataclasses.asdict(self)


def equivalent_cone_model(params: Params, conicity: float) -> LinearModel:
    """The closed-form (v, psi) state model at conicity lambda = ``conicity`` [-], A0 and D0
    of the profile manifold, the nominal dicone patch's Kalker coefficients (module
    docstring)."""
    pc = profile_coefficients(profile_setup(params))
    coeffs = dataclasses.replace(
        linear_coefficients(params, "paper"),
        conicity=float(conicity),
        roll_per_lateral=float(pc.A0),
        yaw_stiffness_factor=float(pc.D0),
    )
    return closed_form_model(params, coeffs, nominal_contact(params)[1], "profiles")


def closed_form_critical(
    params: Params, conicity: float, speeds: np.ndarray | None = None
) -> CriticalSpeed:
    """The closed-form critical-speed record at conicity lambda = ``conicity`` [-] on the
    grid ``speeds`` [m/s] (default 1..150 m/s every 1 m/s; module docstring)."""
    grid = np.linspace(1.0, 150.0, 150) if speeds is None else speeds
    return closed_critical_speed(equivalent_cone_model(params, conicity), grid)


def closed_form_critical_speed(
    params: Params, conicity: float, speeds: np.ndarray | None = None
) -> float | None:
    """Closed-form critical speed [m/s] at conicity lambda = ``conicity`` (module docstring)."""
    return closed_form_critical(params, conicity, speeds).speed


def profile_factory(
    params: Params,
    profiles: ProfileContactSetup | None = None,
    settle_time: float = SETTLE_TIME,
    reuse: bool = True,
) -> Callable[[float], any_model.RollingState]:
    """``V -> RollingState`` of the wheelset with profile pairs (``params``' ``[profiles]``,
    or ``profiles`` instead, e.g. the dicone written as profiles), linear creep, settled for
    ``settle_time`` [s] from the centred rolling pose on the profile manifold; one compiled
    model for every speed unless ``reuse=False`` (``any_model.reused_simulation``)."""
    from wheelset_mj.sim.simulation import Simulation

    def make(speed: float) -> Simulation:
        return Simulation(params, speed, kinematics="exact", profiles=profiles)

    sims = any_model.reused_simulation(make, reuse)

    def build(speed: float) -> any_model.RollingState:
        sim = sims(speed)
        any_model.settle(sim.model, sim.data, settle_time)
        lateral = (int(Dof.LATERAL), int(Dof.YAW), int(Dof.ROLL))
        return any_model.RollingState(sim.model, sim.data, float(speed), lateral)

    return build


def any_model_critical(
    params: Params, speeds: np.ndarray, profiles: ProfileContactSetup | None = None
) -> any_model.AnyCriticalSpeed:
    """The any-model linear critical speed of the profile wheelset on ``speeds`` [m/s]
    (thinned to at most ``MAX_BRACKETS`` intervals, ends kept; brentq refines to 1e-4 m/s)."""
    vs = np.asarray(speeds, dtype=float)
    step = max(1, -(-(vs.size - 1) // MAX_BRACKETS))
    grid = vs[::step] if (vs.size - 1) % step == 0 else np.append(vs[::step], vs[-1])
    return any_model.critical_speed(profile_factory(params, profiles), grid)


@dataclass(frozen=True)
class ProfileLinearResult:
    """``wheelset-mj stability`` for a profile set (SI; keys of the dicone's JSON kept)."""

    support: str
    method: LinearMethod
    critical_speed: float | None  # V_c [m/s]
    reason: str  # "" or why there is no V_c
    crossings: tuple[tuple[float, str], ...]  # (V [m/s], "loses"/"regains")
    hunting_frequency: float | None  # [Hz] at V_c
    amplitude: float  # [m], of the equivalent conicity
    equivalent_conicity: float  # [-], Klingel
    kinematic_wavelength: float  # 2 pi sqrt(r0 e0 / lambda_e) [m]
    speeds: tuple[float, ...]  # the grid [m/s]
    growth_rates: tuple[float, ...]  # least-damped Re(s) on the grid [1/s]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        vc, f = self.critical_speed, self.hunting_frequency
        return {
            "support": self.support,
            "kinematics": "profiles",
            "model": self.method.value,
            "method": self.method.value,
            "critical_speed": vc,
            "critical_speed_kmh": None if vc is None else vc * 3.6,
            "reason": self.reason,
            "crossings": [{"speed": v, "stability": k} for v, k in self.crossings],
            "hunting_frequency": f,
            "hunting_wavelength": None if vc is None or not f else vc / f,
            "amplitude": self.amplitude,
            "equivalent_conicity": self.equivalent_conicity,
            "kinematic_wavelength": self.kinematic_wavelength,
            "sweep": {"speeds": list(self.speeds), "real": list(self.growth_rates)},
        }


def linear_stability(
    params: Params,
    speeds: np.ndarray,
    method: LinearMethod = LinearMethod.ANY_MODEL,
    amplitude: float = DEFAULT_AMPLITUDE,
    profiles: ProfileContactSetup | None = None,
) -> ProfileLinearResult:
    """The linear critical speed of the profile wheelset on ``params.support.kind`` by
    ``method`` on the grid ``speeds`` [m/s]; ``profiles`` replaces the set's ``[profiles]``
    (``EQUIVALENT_CONICITY`` reads the set's own)."""
    setup = profile_setup(params) if profiles is None else profiles
    lam = float(equivalent_conicity(setup, np.array([amplitude])).equivalent_conicity[0])
    wavelength = 2.0 * math.pi * math.sqrt(setup.rolling_radius * setup.wheel_offset / lam)
    if method is LinearMethod.ANY_MODEL:
        crit = any_model_critical(params, speeds, profiles)
        at = crit.at_critical
        freq, grid, real = None if at is None else at.frequency, crit.speeds, crit.growth_rates
        vc, reason, crossings = crit.speed, crit.reason, crit.crossings
    else:
        if profiles is not None:
            raise ParameterError("the equivalent-conicity closed form reads the set's [profiles]")
        model = equivalent_cone_model(params, lam)
        grid = np.asarray(speeds, dtype=float)
        closed = closed_critical_speed(model, grid)
        at_c = closed.at_critical
        freq = None if at_c is None else at_c.frequency
        vc, reason, crossings = closed.speed, closed.reason, closed.crossings
        real = closed_sweep(model, grid).real
    return ProfileLinearResult(
        support=params.support.kind.value,
        method=method,
        critical_speed=vc,
        reason=reason,
        crossings=tuple(crossings),
        hunting_frequency=freq,
        amplitude=float(amplitude),
        equivalent_conicity=lam,
        kinematic_wavelength=wavelength,
        speeds=tuple(float(v) for v in grid),
        growth_rates=tuple(float(r) for r in real),
    )


def profile_stability(
    params: Params,
    amplitude: float = DEFAULT_AMPLITUDE,
    any_model_speeds: np.ndarray | None = None,
) -> ProfileStability:
    """The record of ``params`` on its support (``any_model_speeds``: the speed grid of the
    any-model linearisation [m/s]; None skips it)."""
    setup = profile_setup(params)
    con = equivalent_conicity(setup, np.array([amplitude]))
    lam = float(con.equivalent_conicity[0])
    pc = profile_coefficients(setup)
    vc_any = None
    if any_model_speeds is not None:
        vc_any = any_model.critical_speed(profile_factory(params), any_model_speeds).speed
    return ProfileStability(
        support=params.support.kind.value,
        amplitude=float(amplitude),
        equivalent_conicity=lam,
        local_conicity=float(pc.lambda_),
        roll_per_lateral=float(pc.A0),
        yaw_factor=float(pc.D0),
        longitudinal_creepage_per_v=float(pc.longitudinal_creepage_per_v),
        closed_form_critical_speed=closed_form_critical_speed(params, lam),
        any_model_critical_speed=vc_any,
    )


def rig_vs_track(
    params: Params,
    amplitude: float = DEFAULT_AMPLITUDE,
    any_model_speeds: np.ndarray | None = None,
) -> dict[str, Any]:
    """The rig-vs-track table with real profiles: per support its ``ProfileStability`` and the
    rollers/track ratio of each critical speed (None when either is missing)."""
    rows = {
        kind: profile_stability(params.with_support(kind), amplitude, any_model_speeds)
        for kind in ("track", "rollers")
    }

    def ratio(name: str) -> float | None:
        a, b = getattr(rows["rollers"], name), getattr(rows["track"], name)
        return None if a is None or b is None or not math.isfinite(b) else float(a / b)

    return {
        "track": rows["track"].to_dict(),
        "rollers": rows["rollers"].to_dict(),
        "ratio_closed_form": ratio("closed_form_critical_speed"),
        "ratio_any_model": ratio("any_model_critical_speed"),
        "method": (
            f"lambda = equivalent conicity at {amplitude * 1e3:g} mm (Klingel); A0, D0 from the "
            "profile manifold; Kalker coefficients of the nominal dicone patch; any-model: "
            "MuJoCo linearisation about the centred pose with the profile pairs, linear creep"
        ),
    }
