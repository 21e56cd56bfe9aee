"""The records the contact code reads: wheel, support, material and flange, the protocol a
complete contact setup satisfies, and a ready-made record that satisfies it (``ContactParamSet``).

``contact_plugin`` never reads a TOML file: the application (``wheelset_mj.config``) validates a
parameter set and fills these frozen records. SI units throughout; the paper's symbol is given
beside each field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import Enum
from typing import Protocol

from contact_plugin.errors import ContactInputError, parse_choice, require_finite, require_positive


class SupportKind(Enum):
    """What the wheelset runs on: rails (a roller of infinite radius) or driven rollers."""

    TRACK = "track"
    ROLLERS = "rollers"


@dataclass(frozen=True)
class WheelsetParams:
    """The wheelset: a rigid dicone (two conical wheels on an axle)."""

    rolling_radius: float  # r0 [m], nominal rolling radius at the centred contact
    contact_half_distance: float  # a0 [m], half the lateral distance between nominal contacts
    cone_angle: float  # gamma0 [rad], wheel cone angle (tread inclination)
    mass: float  # m [kg]
    roll_yaw_inertia: float  # I = Ix = Iz [kg m^2]
    spin_inertia: float  # Iy [kg m^2], about the axle


@dataclass(frozen=True)
class SupportParams:
    """The surface under each wheel: a body of revolution about an axis parallel to y."""

    kind: SupportKind
    profile_radius: float  # R_R [m], transverse crown radius (rail head or roller crown)
    roller_radius: float  # r_r [m], roller rolling radius (unused for kind = track)


@dataclass(frozen=True)
class MaterialParams:
    """Wheel and support material (the same for both bodies)."""

    youngs_modulus: float  # E [Pa]
    poisson_ratio: float  # nu [-], in [0, 0.5)
    friction_coefficient: float  # mu [-], > 0
    # Prescribed linear creep coefficients per wheel [N] (0: Kalker's at the current patch,
    # the default). A set that gives them (the Cooperrider benchmark's f = G pi a_e b_e / c)
    # has them used by the linear and the Vermeulen-Johnson laws in place of Kalker's f11, f22
    # (and no spin coefficients f23, f33); ``forces.build_contact_setup`` packs them.
    creep_coefficient_longitudinal: float = 0.0  # f11 [N], on the longitudinal creepage
    creep_coefficient_lateral: float = 0.0  # f22 [N], on the lateral creepage

    @property
    def prescribed_creep(self) -> bool:
        """True when the set prescribes its linear creep coefficients (both > 0)."""
        return self.creep_coefficient_longitudinal > 0.0 and self.creep_coefficient_lateral > 0.0

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))


@dataclass(frozen=True)
class FlangeParams:
    """Flange contact: a stiff lateral spring beyond a clearance (limits hunting amplitude)."""

    clearance: float  # [m], lateral displacement at which the flange touches, > 0
    stiffness: float  # [N/m], lateral flange stiffness beyond the clearance, >= 0
    derailment_displacement: float  # [m], |v| beyond which a run stops as "derailed"


class ContactParams(Protocol):
    """What the contact code needs of a parameter set (``wheelset_mj.config.params.Params`` is one).

    ``normal_load_per_wheel`` [N] is the static load per wheel; ``support_radius`` r_r [m]
    (``math.inf`` on track) and ``support_curvature`` 1/r_r [1/m] describe the support's
    longitudinal shape; ``with_support`` gives the same setup on the other support.
    """

    @property
    def wheelset(self) -> WheelsetParams: ...

    @property
    def support(self) -> SupportParams: ...

    @property
    def material(self) -> MaterialParams: ...

    @property
    def flange(self) -> FlangeParams: ...

    @property
    def normal_load_per_wheel(self) -> float: ...

    @property
    def support_radius(self) -> float: ...

    @property
    def support_curvature(self) -> float: ...

    def with_support(self, kind: SupportKind | str) -> ContactParams: ...


@dataclass(frozen=True)
class ContactParamSet:
    """A ready-made ``ContactParams``: the four records and the static load per wheel.

    ``normal_load_per_wheel`` [N] is the static normal load one wheel carries (it sets the
    Hertz approach of the static contact, ``forces.build_contact_setup``). The support's
    longitudinal radius is the roller radius on rollers and infinite on track. Checked on
    construction: every length, mass, modulus and load finite and > 0 where the physics needs
    it (``ContactInputError`` naming the field).
    """

    wheelset: WheelsetParams
    support: SupportParams
    material: MaterialParams
    flange: FlangeParams
    normal_load_per_wheel: float

    def __post_init__(self) -> None:
        w, s, m, f = self.wheelset, self.support, self.material, self.flange
        positive = {
            "wheelset.rolling_radius": w.rolling_radius,
            "wheelset.contact_half_distance": w.contact_half_distance,
            "wheelset.mass": w.mass,
            "wheelset.roll_yaw_inertia": w.roll_yaw_inertia,
            "wheelset.spin_inertia": w.spin_inertia,
            "support.profile_radius": s.profile_radius,
            "material.youngs_modulus": m.youngs_modulus,
            "material.friction_coefficient": m.friction_coefficient,
            "flange.clearance": f.clearance,
            "normal_load_per_wheel": self.normal_load_per_wheel,
        }
        if s.kind is SupportKind.ROLLERS:
            positive["support.roller_radius"] = s.roller_radius
        for name, value in positive.items():
            require_positive(name, value)
        require_finite("wheelset.cone_angle", w.cone_angle)
        if not (0.0 <= m.poisson_ratio < 0.5):
            raise ContactInputError(
                f"material.poisson_ratio must be in [0, 0.5), got {m.poisson_ratio!r}"
            )
        for name, value in (
            ("material.creep_coefficient_longitudinal", m.creep_coefficient_longitudinal),
            ("material.creep_coefficient_lateral", m.creep_coefficient_lateral),
        ):
            if not (math.isfinite(value) and value >= 0.0):
                raise ContactInputError(
                    f"{name} must be a finite number >= 0 [N] (0: Kalker's), got {value!r}"
                )
        if not (math.isfinite(f.stiffness) and f.stiffness >= 0.0):
            raise ContactInputError(
                f"flange.stiffness must be a finite number >= 0 [N/m], got {f.stiffness!r}"
            )

    @property
    def support_radius(self) -> float:
        """r_r [m]: the roller radius, ``math.inf`` on track."""
        if self.support.kind is SupportKind.TRACK:
            return math.inf
        return self.support.roller_radius

    @property
    def support_curvature(self) -> float:
        """1 / r_r [1/m] (0 on track)."""
        return 1.0 / self.support_radius

    def with_support(self, kind: SupportKind | str) -> ContactParamSet:
        """A copy on the other support (``"track"`` or ``"rollers"``)."""
        chosen = parse_choice(SupportKind, kind, "support.kind", ContactInputError)
        return replace(self, support=replace(self.support, kind=chosen))
