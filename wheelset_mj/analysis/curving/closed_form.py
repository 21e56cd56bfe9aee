"""The quasi-static curving of a single wheelset: the linear steady state in a constant curve.

The wheelset's linear equations (``wheelset_mj.analysis.stability.closed_form``, q = (v, psi),
``M q'' + (C / V + G V + Cs) q' + K q = Q``) are written in the frame that follows the track
centre line; in a curve that frame turns at ``Omega = V / R`` (signed, > 0 to the left), so the
wheelset's absolute yaw rate is ``psi' + Omega``. Where the equations carry the yaw rate they
carry the absolute one:

* creepages (the ``C`` term): the longitudinal creepage of wheel j gains ``-sigma a0 / R``
  (the outer rail moves at ``V (1 + a0 / R)`` under the frame), the spin creepage ``+1 / R``
  (the frame's rotation about the contact normal); so ``Q += -C[:, 1] / R``;
* gyroscopics (the ``G V`` term, the spin ``Iy V / r0`` turned by the yaw rate): ``Q += -G[:, 1]
  V Omega``; the MuJoCo model, whose world is the turning frame taken as inertial, has no such
  term (``gyroscopic=False``, the default, matches it; ``docs/CURVES.md`` gives its size);
* the effective gravity of ``wheelset_mj.track.steady_curve``: ``Q_v += -sign m a_nc`` and the
  normal load ``P = m g_n + extra`` (``g_n`` for g) in the load stiffness and Kalker's
  coefficients.

In the steady state (q' = q'' = 0) this leaves ``K q = Q``. With no suspension and the
longitudinal creep alone (f33, f23 and the load stiffness -> 0) the yaw row is ``2 f11 lambda
a0 / r0 v = -2 f11 a0^2 / R``: the pure-rolling line ``v = -a0 r0 / (lambda R)`` (Wickens 2003,
Fundamentals of Rail Vehicle Dynamics, sec. 2.4; Iwnicki 2006, ch. 7), ``v < 0`` (outwards)
in a left-hand curve.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from contact_plugin import CreepCoefficients, nominal_contact
from wheelset_mj.analysis.stability.closed_form import (
    Kinematics,
    closed_form_model,
    linear_coefficients,
)
from wheelset_mj.config.params import Params
from wheelset_mj.track.steady_curve import SteadyCurve

__all__ = ["WheelsetCurving", "creep_in_use", "pure_rolling_offset", "quasi_static_wheelset"]


def creep_in_use(params: Params) -> CreepCoefficients:
    """The linear creep coefficients the simulation's linear law uses for ``params``: Kalker's
    at the nominal patch, or the set's prescribed f11, f22 (``material.creep_coefficient_*``,
    the Cooperrider benchmark's) with no spin coefficients (f23 = f33 = 0), as the kernel's
    ``_prescribed_creep_nb``."""
    creep = nominal_contact(params)[1]
    m = params.material
    if not m.prescribed_creep:
        return creep
    return dataclasses.replace(
        creep,
        f11=m.creep_coefficient_longitudinal,
        f22=m.creep_coefficient_lateral,
        f23=0.0,
        f33=0.0,
    )


def pure_rolling_offset(params: Params, radius: float) -> float:
    """|v| = a0 r0 / (lambda R) [m]: the offset at which the rolling-radius difference alone
    steers the free wheelset round the curve (lambda the equivalent conicity of the contact
    geometry's small-amplitude limit, ``linear_coefficients(..., "exact").conicity``)."""
    c = linear_coefficients(params, Kinematics.EXACT)
    return c.contact_half_distance * c.rolling_radius / (c.conicity * radius)


@dataclass(frozen=True)
class WheelsetCurving:
    """The linear steady state of one wheelset in a constant curve (project frame, SI).

    ``lateral`` v [m] and ``yaw`` psi [rad] relative to the track centre line (the angle of
    attack); per wheel (index 0 right, 1 left) the creepages ``creepage_x``, ``creepage_y``,
    ``spin`` [-, -, 1/m] and the linear creep forces on the wheel ``tx``, ``ty`` [N] and spin
    moment ``mz`` [N m] (contact frame); ``suspension`` the lateral suspension force on the
    wheelset [N]; ``body_force`` the effective gravity's lateral force ``-sign m a_nc`` [N].
    """

    lateral: float
    yaw: float
    creepage_x: np.ndarray
    creepage_y: np.ndarray
    spin: np.ndarray
    tx: np.ndarray
    ty: np.ndarray
    mz: np.ndarray
    suspension: float
    body_force: float
    creep: CreepCoefficients


def quasi_static_wheelset(
    params: Params,
    curve: SteadyCurve,
    kinematics: Kinematics | str = Kinematics.EXACT,
    spin: bool = True,
    gyroscopic: bool = False,
) -> WheelsetCurving:
    """The steady state of the module docstring for the wheelset of ``params`` (its primary
    suspension to the track-following frame) in ``curve``; ``spin=False`` drops the frame's
    rotation from the spin creepage (what a rig's speed difference gives), ``gyroscopic=True``
    keeps the spin's gyroscopic moment ``Iy (V / r0) Omega``."""
    ws = params.wheelset
    g_n = curve.normal_acceleration
    extra = params.load.extra_axle_load * g_n / params.load.gravity
    loaded = dataclasses.replace(
        params, load=dataclasses.replace(params.load, gravity=g_n, extra_axle_load=extra)
    )
    coeffs = linear_coefficients(loaded, kinematics)
    creep = creep_in_use(loaded)
    model = closed_form_model(loaded, coeffs, creep)
    k = curve.curvature
    c_yaw = model.creep_damping[:, 1].copy()
    if not spin:  # keep the longitudinal creep's yaw-rate term only (2 f11 a0^2)
        c_yaw = np.array([0.0, 2.0 * creep.f11 * coeffs.contact_half_distance**2])
    q_ext = -c_yaw * k
    if gyroscopic:
        q_ext -= model.gyroscopic[:, 1] * curve.speed * curve.yaw_rate
    body_force = -curve.sign * ws.mass * curve.uncompensated_acceleration
    q_ext[0] += body_force
    v, psi = np.linalg.solve(model.stiffness, q_ext)
    r0, a0, lam = coeffs.rolling_radius, coeffs.contact_half_distance, coeffs.conicity
    sigma = np.array([-1.0, 1.0])
    nu_x = -sigma * (coeffs.longitudinal_creepage_factor * lam * v / r0 + a0 * k)
    nu_y = np.full(2, -psi)
    phi = -sigma * coeffs.spin_creepage + (k if spin else 0.0)
    tx = -creep.f11 * nu_x
    ty = -creep.f22 * nu_y - creep.f23 * phi
    mz = creep.f23 * nu_y - creep.f33 * phi
    return WheelsetCurving(
        lateral=float(v),
        yaw=float(psi),
        creepage_x=nu_x,
        creepage_y=nu_y,
        spin=phi,
        tx=tx,
        ty=ty,
        mz=mz,
        suspension=-params.suspension.lateral_stiffness * float(v),
        body_force=body_force,
        creep=creep,
    )
