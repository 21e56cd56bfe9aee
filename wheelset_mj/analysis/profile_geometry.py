"""Contact geometry of real wheel and rail profiles: the rolling-radius difference, contact
angle difference and roll angle against lateral displacement on the rigid contact constraint,
the equivalent conicity against amplitude, and the contacts at one pose under the static load.

Signs (README): y left, lateral v < 0 moves the wheelset toward the right rail;
``rolling_radius_difference = r_left - r_right`` (so it is negative for v < 0 on a wheel whose
radius grows toward the flange); ``contact_angle_difference = angle_left - angle_right``.

Equivalent conicity (the method): the wheelset's kinematic (Klingel) motion with the
rolling-radius difference function, ``d2y/dx2 = -Delta_r(y) / (2 e0 r0)`` (e0: half the
distance of the nominal contact points, a_w; r0 the nominal radius), from ``y = A, y' = 0``
over one period (its energy integral, across the contact jumps exactly:
``wheelset_mj.analysis.profile_conicity``) gives the wavelength L(A); the equivalent
conicity is the cone giving the same wavelength, ``gamma_e = e0 r0 (2 pi / L)^2`` (EN 15302's
definition through Klingel's formula). The harmonic linearisation (the first
Fourier coefficient of Delta_r along ``y = A sin phi``, ``gamma_e = (1 / (2 pi A)) int_0^2pi
Delta_r(A sin phi) sin phi dphi``) is given beside it. Both return tan(gamma) for a pure cone
(Delta_r = 2 tan(gamma) y) at every amplitude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from contact_plugin import (
    GeometryOut,
    ProfileContactSetup,
    StaticContact,
    analysis_table,
    continued_pose,
    manifold_pose,
    primary,
    solve_pose,
    static_contacts,
    wheelset_contacts,
)
from wheelset_mj.analysis.profile_conicity import (
    ContactJump,
    conicity_harmonic,
    conicity_klingel,
    refine_delta_r,
)
from wheelset_mj.config.params import Params
from wheelset_mj.errors import ParameterError
from wheelset_mj.sim.profile_contact import profile_setup_of


def profile_setup(params: Params) -> ProfileContactSetup:
    """The profile contact setup of a parameter set with a ``[profiles]`` section, on its
    support (``support_curvature``: 0 on track, 1 / r_r on rollers); the simulation's own
    (``wheelset_mj.sim.profile_contact.profile_setup_of``)."""
    return profile_setup_of(params)


@dataclass(frozen=True)
class GeometryTable:
    """Primary contact geometry on the constraint manifold (yaw 0) against lateral v [m]."""

    lateral: np.ndarray  # v [m], + left
    vertical: np.ndarray  # w [m]
    roll: np.ndarray  # phi [rad]
    radius_right: np.ndarray  # [m]
    radius_left: np.ndarray  # [m]
    angle_right: np.ndarray  # [rad], + toward the track centre
    angle_left: np.ndarray  # [rad]
    rail_point_right: np.ndarray  # v_rail [m], rail profile coordinate of the primary point
    wheel_point_right: np.ndarray  # u [m], wheel profile coordinate of the primary point
    rail_point_left: np.ndarray  # [m]
    wheel_point_left: np.ndarray  # [m]

    @property
    def rolling_radius_difference(self) -> np.ndarray:
        """r_left - r_right [m]."""
        return self.radius_left - self.radius_right

    @property
    def contact_angle_difference(self) -> np.ndarray:
        """angle_left - angle_right [rad]."""
        return self.angle_left - self.angle_right


def geometry_table(setup: ProfileContactSetup, laterals: np.ndarray) -> GeometryTable:
    """Sweep the constraint manifold (continuation outward from the centred pose)."""
    lat = np.asarray(laterals, dtype=float)
    order = np.argsort(lat)
    tab = analysis_table(setup)
    cols: dict[int, tuple[float, ...]] = {}
    w0, phi0 = solve_pose(setup, 0.0, tab=tab)
    neg = [i for i in order[::-1] if lat[i] < 0.0]
    pos = [i for i in order if lat[i] >= 0.0]
    for branch in (neg, pos):
        start, at = (w0, phi0), 0.0
        for i in branch:
            w, phi = continued_pose(
                setup, float(lat[i]), start=start, start_at=(at, 0.0, 0.0), tab=tab
            )
            start, at = (w, phi), float(lat[i])
            right, left = wheelset_contacts(setup, float(lat[i]), 0.0, 0.0, w, phi, tab=tab)
            r, le = primary(right), primary(left)
            cols[i] = (
                w,
                phi,
                float(r[GeometryOut.RW]),
                float(le[GeometryOut.RW]),
                float(r[GeometryOut.ANGLE]),
                float(le[GeometryOut.ANGLE]),
                -float(r[GeometryOut.Q + 1]) - setup.rail_offset,
                float(r[GeometryOut.LATPOS]) - setup.wheel_offset,
                float(le[GeometryOut.Q + 1]) - setup.rail_offset,
                float(le[GeometryOut.LATPOS]) - setup.wheel_offset,
            )
    data = np.array([cols[i] for i in range(len(lat))]).reshape(-1, 10)
    return GeometryTable(lat, *(data[:, k].copy() for k in range(10)))


@dataclass(frozen=True)
class ConicityResult:
    """Equivalent conicity against amplitude, with the Delta_r table it came from."""

    amplitudes: np.ndarray  # [m]
    equivalent_conicity: np.ndarray  # [-], Klingel wavelength method
    equivalent_conicity_harmonic: np.ndarray  # [-], first-harmonic linearisation
    table: GeometryTable
    jumps: tuple[ContactJump, ...] = ()  # the contact jumps within the table, by lateral


TABLE_MARGIN = 5  # [steps], the Delta_r table reaches this beyond the largest amplitude


def equivalent_conicity(
    setup: ProfileContactSetup, amplitudes: np.ndarray, step: float = 1e-4
) -> ConicityResult:
    """Conicity of the profile pair on its support at the given amplitudes [m] (> 0).

    Delta_r is tabulated on the constraint manifold every ``step`` [m] out to the largest
    amplitude + ``TABLE_MARGIN`` steps; it is refined and its jumps are located
    (``profile_conicity.refine_delta_r``, to 1e-3 steps) and it is interpolated by cubic
    pieces between them with the jumps' own limits;
    both conicities are integrated across the jumps exactly (``profile_conicity``)."""
    amps = np.asarray(amplitudes, dtype=float)
    if amps.size == 0 or not np.all(amps > 0.0) or not np.all(np.isfinite(amps)):
        raise ParameterError("--amplitudes must be finite values > 0 m, e.g. 0.001:0.007:0.001")
    n_side = int(math.ceil(float(np.max(amps)) / step - 1e-6)) + TABLE_MARGIN
    lat = step * np.arange(-n_side, n_side + 1)
    tab = analysis_table(setup)
    table = geometry_table(setup, lat)
    refined = refine_delta_r(
        setup, lat, table.vertical, table.roll, tab=tab, span=float(np.max(amps))
    )
    delta_r, jumps = refined.delta_r, refined.jumps
    breaks = np.array([j.lateral for j in jumps])
    e0, r0 = setup.wheel_offset, setup.rolling_radius
    lower = float(lat[0])
    klingel = np.array([conicity_klingel(delta_r, float(a), e0, r0, breaks, lower) for a in amps])
    harmonic = np.array([conicity_harmonic(delta_r, float(a), breaks) for a in amps])
    return ConicityResult(amps, klingel, harmonic, table, tuple(jumps))


@dataclass(frozen=True)
class PoseContacts:
    """Every contact point of both wheels at one pose on the constraint manifold."""

    lateral: float  # v [m]
    yaw: float  # psi [rad]
    vertical: float  # w [m]
    roll: float  # phi [rad]
    contacts: list[StaticContact]
    rolling_radius_difference: float  # r_left - r_right [m], primary points


def pose_contacts(params: Params, lateral: float, yaw: float = 0.0) -> PoseContacts:
    """Contacts at (v, psi) on the constraint manifold, loaded by the static wheel load."""
    setup = profile_setup(params)
    tab = analysis_table(setup)
    w, phi = manifold_pose(setup, lateral, yaw, tab=tab)
    right, left = wheelset_contacts(setup, lateral, yaw, 0.0, w, phi, tab=tab)
    mat = params.material
    contacts: list[StaticContact] = []
    for rows, name in ((right, "right"), (left, "left")):
        contacts += static_contacts(
            rows, name, params.normal_load_per_wheel, mat.youngs_modulus, mat.poisson_ratio
        )
    dr = float(primary(left)[GeometryOut.RW] - primary(right)[GeometryOut.RW])
    return PoseContacts(lateral, yaw, w, phi, contacts, dr)
