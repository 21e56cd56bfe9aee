"""A simulation's contact with real wheel and rail profiles (a parameter set with ``[profiles]``).

The wheelset's two pairs become profile pairs of the contact component
(``contact_plugin.component.pairs``, ``WheelPair.profile``; the law in
``contact_plugin.component.profile_law``): the packed profile table of the set's support
(track: kappa = 0; rollers: kappa = 1 / r_r, the rail-head section revolved as the crown), the
packed geometry holding r0 (the profiles' nominal radius) and kappa, and the contact settings
of ``forces.build_contact_setup`` with the flange spring off (the flange contact comes from the
profiles). The initial pose lies on the profile constraint manifold
(``contact_plugin.geometry.profiles.kinematics.constrained_pose``: both wheels touching),
lowered by the static approach that carries the axle load on the Hertz springs of the contact
points (``static_sink``).

``contact_rates`` gives the time-step guard (``wheelset_mj.sim.timestep``) the profile set's
own contact stiffness and creep coefficients: per wheel, at the centred static pose, the
vertical stiffness ``sum_k dN_k/ddelta_k n_z,k^2`` of its loaded points and the sum of their
Kalker coefficients (each point's Hertz patch at its share N_k of the load); and, over the
constraint manifold (yaw 0, every ``RATES_STEP`` out to where the manifold ends or
``RATES_SEARCH``), the stiffest primary point carrying the whole wheel load. The larger of the
two stiffnesses is used.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from contact_plugin import (
    ContactSetup,
    CreepCoefficients,
    CreepModel,
    GeometryOut,
    ProfileContactSetup,
    build_contact_setup,
    creep_coefficients,
    creep_params,
    hertz_patch,
    hertz_table,
    hertz_table_nb,
    setup_from_files,
    wheelset_contacts,
)
from contact_plugin import profile_constrained_pose as constrained_pose
from wheelset_mj.config.files import data_path
from wheelset_mj.config.params import Params
from wheelset_mj.errors import NumericalError, ParameterError

RATES_STEP = 2.5e-4  # [m], lateral step of the stiffness scan (continuation on the manifold)
RATES_SEARCH = 0.012  # [m], the scan ends here (or where the manifold ends)


OVERRIDDEN = " (with overrides)"  # the suffix ``Params.with_overrides`` puts on a source


def resolve_profile(name: str, source: str | None = None) -> Path:
    """A shipped profile (``models/profiles/<name>``), or a path: a relative one resolves
    against the folder of ``source``, the parameter file that names it (as an include would),
    and, where no such file is there, against the working folder (as before)."""
    shipped = data_path("profiles", name)
    if shipped.is_file():
        return shipped
    path = Path(name)
    if not path.is_absolute() and source:
        beside = Path(source.removesuffix(OVERRIDDEN)).parent / path
        if beside.is_file():
            return beside
    return path


def profile_setup_of(params: Params) -> ProfileContactSetup:
    """The profile contact setup of ``params`` (its ``[profiles]`` section) on its support."""
    pp = params.profiles
    if pp is None:
        raise ParameterError(
            f"{params.source}: no [profiles] section; use a profile parameter set such as "
            "s1002_uic60"
        )
    return setup_from_files(
        resolve_profile(pp.wheel_profile, params.source),
        resolve_profile(pp.rail_profile, params.source),
        rolling_radius=pp.nominal_radius,
        flange_back_spacing=pp.flange_back_spacing,
        flange_back_position=pp.flange_back_position,
        gauge=pp.gauge,
        rail_inclination=pp.rotation,
        gauge_height=pp.gauge_height,
        curvature=params.support_curvature,
        knot_spacing=pp.knot_spacing,
    )


@dataclass(frozen=True)
class ProfileContact:
    """The profile pairs' data: the setup, its packed table and the pairs' contact setup."""

    setup: ProfileContactSetup
    table: np.ndarray  # setup.pack()
    contact_setup: ContactSetup  # geometry = creep_params(setup), flange spring off


def build_profile_contact(
    params: Params,
    speed: float,
    creep_model: CreepModel,
    fastsim_grid: tuple[int, int] = (20, 20),
    frame_speed: float = 0.0,
    setup: ProfileContactSetup | None = None,
) -> ProfileContact:
    """The profile contact of ``params`` at speed ``speed`` [m/s] (``setup``: the profiles to
    use instead of the set's ``[profiles]``, e.g. the dicone written as profiles)."""
    prof = profile_setup_of(params) if setup is None else setup
    base = build_contact_setup(
        params, speed, creep_model, flange=False, fastsim_grid=fastsim_grid, frame_speed=frame_speed
    )
    contact_setup = dataclasses.replace(base, geometry=creep_params(prof))
    return ProfileContact(setup=prof, table=prof.pack(), contact_setup=contact_setup)


def static_sink(
    rows: tuple[np.ndarray, np.ndarray], axle_load: float, youngs_modulus: float, poisson: float
) -> float:
    """dz [m] (> 0): lowering the rigid pose by dz gives point k the approach
    ``dz n_z,k - gap_k`` and the Hertz force ``K_k (dz n_z,k - gap_k)^1.5`` (K_k from the
    point's A, B through ``hertz_table``); dz solves ``sum_k N_k n_z,k = axle_load`` [N] over
    both wheels (bisection to 1e-15 m)."""
    table = hertz_table()
    points = []
    for wheel in rows:
        for row in wheel:
            k_h = hertz_table_nb(
                table, float(row[GeometryOut.A]), float(row[GeometryOut.B]), youngs_modulus, poisson
            )[0]
            points.append((k_h, float(row[GeometryOut.N + 2]), float(row[GeometryOut.GAP])))

    def load(dz: float) -> float:
        return sum(k * max(0.0, dz * nz - g) ** 1.5 * nz for k, nz, g in points)

    lo, hi = 0.0, 1e-3
    while load(hi) < axle_load:
        hi *= 2.0
    while hi - lo > 1e-15:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if load(mid) < axle_load else (lo, mid)
    return 0.5 * (lo + hi)


def initial_pose(
    contact: ProfileContact, params: Params, lateral: float, yaw: float
) -> tuple[float, float]:
    """(vertical [m], roll [rad]) of the wheelset centre: on the profile constraint manifold
    at (lateral [m], yaw [rad]), lowered by ``static_sink`` under the axle load."""
    w, phi = constrained_pose(contact.setup, lateral, yaw, tab=contact.table)
    rows = wheelset_contacts(contact.setup, lateral, yaw, 0.0, w, phi, tab=contact.table)
    mat = params.material
    dz = static_sink(rows, params.axle_load, mat.youngs_modulus, mat.poisson_ratio)
    if not math.isfinite(dz):
        raise ParameterError("profile contact: no static approach carries the axle load")
    return w - dz, phi


@dataclass(frozen=True)
class ContactRates:
    """A profile set's contact stiffness and creep coefficients per wheel (module docstring)."""

    normal_stiffness: float  # [N/m], per wheel, the larger of centred and scanned
    centred_stiffness: float  # [N/m], sum_k dN_k/ddelta_k n_z,k^2 at the centred static pose
    scanned_stiffness: float  # [N/m], stiffest primary point under the whole wheel load
    scanned_lateral: float  # v [m] of that point
    creep: CreepCoefficients  # per wheel: f11, f22, f23, f33 summed over the centred points
    contact_half_distance: float  # e0 [m], the wheel profile's nominal offset
    rolling_radius: float  # r0 [m]


def contact_rates(params: Params, setup: ProfileContactSetup | None = None) -> ContactRates:
    """The contact rates of ``params`` on its support with its ``[profiles]`` (cached per
    set), or with ``setup`` instead (e.g. the dicone written as profiles; not cached)."""
    if setup is not None:
        return _compute_rates(params, setup)
    if params.profiles is None:
        raise ParameterError(f"{params.source}: contact_rates needs a [profiles] section")
    try:
        return _rates_cached(params)
    except TypeError:  # an unhashable parameter set: no cache
        return _compute_rates(params, profile_setup_of(params))


def _wheel_rates(params: Params, rows: np.ndarray, dz: float) -> tuple[float, CreepCoefficients]:
    """One wheel at the centred static pose sunk by ``dz`` [m]: (sum_k dN_k/ddelta_k n_z,k^2
    [N/m], its loaded points' Kalker coefficients summed)."""
    mat = params.material
    table = hertz_table()
    stiffness, coeffs = 0.0, []
    for row in rows:
        a_cap, b_cap = float(row[GeometryOut.A]), float(row[GeometryOut.B])
        nz = float(row[GeometryOut.N + 2])
        approach = dz * nz - float(row[GeometryOut.GAP])
        if approach <= 0.0:
            continue
        k_h = hertz_table_nb(table, a_cap, b_cap, mat.youngs_modulus, mat.poisson_ratio)[0]
        patch = hertz_patch(
            a_cap, b_cap, k_h * approach**1.5, mat.youngs_modulus, mat.poisson_ratio
        )
        stiffness += patch.normal_stiffness * nz * nz
        coeffs.append(creep_coefficients(patch.a, patch.b, mat.youngs_modulus, mat.poisson_ratio))
    if not coeffs:
        raise NumericalError(f"{params.source}: no loaded contact point at the centred pose")
    total = dataclasses.replace(
        max(coeffs, key=lambda c: c.f11),
        f11=sum(c.f11 for c in coeffs),
        f22=sum(c.f22 for c in coeffs),
        f23=sum(c.f23 for c in coeffs),
        f33=sum(c.f33 for c in coeffs),
    )
    return stiffness, total


def _scan(params: Params, setup: ProfileContactSetup, tab: np.ndarray) -> tuple[float, float]:
    """(stiffest primary point under the whole wheel load [N/m], its lateral v [m]) over the
    constraint manifold (module docstring)."""
    mat, q = params.material, params.normal_load_per_wheel
    w0, phi0 = constrained_pose(setup, 0.0, 0.0, tab=tab)
    best, at = 0.0, 0.0
    for sign in (1.0, -1.0):
        start = (w0, phi0)
        for v in sign * np.arange(0.0, RATES_SEARCH + 0.5 * RATES_STEP, RATES_STEP):
            try:
                start = constrained_pose(setup, float(v), 0.0, start=start, tab=tab)
            except NumericalError:
                break  # the manifold ends (the flange is climbed)
            for wheel in wheelset_contacts(setup, float(v), 0.0, 0.0, *start, tab=tab):
                for row in wheel:
                    if float(row[GeometryOut.GAP]) > 1e-9:
                        continue
                    k = hertz_patch(
                        float(row[GeometryOut.A]), float(row[GeometryOut.B]), q,
                        mat.youngs_modulus, mat.poisson_ratio,
                    ).normal_stiffness  # fmt: skip
                    if k > best:
                        best, at = k, float(v)
    return best, at


@functools.lru_cache(maxsize=16)
def _rates_cached(params: Params) -> ContactRates:
    return _compute_rates(params, profile_setup_of(params))


def _compute_rates(params: Params, setup: ProfileContactSetup) -> ContactRates:
    mat = params.material
    tab = setup.pack()
    w, phi = constrained_pose(setup, 0.0, 0.0, tab=tab)
    rows = wheelset_contacts(setup, 0.0, 0.0, 0.0, w, phi, tab=tab)
    dz = static_sink(rows, params.axle_load, mat.youngs_modulus, mat.poisson_ratio)
    wheels = [_wheel_rates(params, wheel, dz) for wheel in rows]
    centred, creep = max(wheels, key=lambda item: item[0])
    scanned, at = _scan(params, setup, tab)
    return ContactRates(
        normal_stiffness=max(centred, scanned),
        centred_stiffness=centred,
        scanned_stiffness=scanned,
        scanned_lateral=at,
        creep=creep,
        contact_half_distance=setup.wheel_offset,
        rolling_radius=setup.rolling_radius,
    )
