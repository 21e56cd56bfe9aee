"""One interface for every creep-force law: ``CreepForceModel`` and its implementations.

A model is built with the material (E, nu) and, where it has any, its numerical settings; per
call it takes the contact ellipse (a, b), the normal load N, the friction coefficient mu and
the creepages, and returns ``CreepForces`` (forces ON THE WHEEL in the contact frame: x rolling
direction, y lateral, z normal; creepages as in ``contact_plugin.mechanics.kalker``).

Laws:
- ``KalkerLinear``: Kalker's linear theory (no saturation; mu is ignored).
- ``Fastsim``: Kalker's FASTSIM (``contact_plugin.mechanics.fastsim``).
- ``Fastrip``: FaStrip, Kalker's strip solution in each strip's adhesion zone and a FASTSIM march
  (Hertz traction bound, slip of maximum dissipation) for the slip zone's traction direction
  (``contact_plugin.mechanics.fastrip``).
- ``SaturatedLinear``: the linear law with the saturation of Shen, Hedrick and Elkins
  (Z. Y. Shen, J. K. Hedrick, J. A. Elkins, "A comparison of alternative creep force models for
  rail vehicle dynamic analysis", Proc. 8th IAVSD Symposium, Cambridge MA 1983, 591-605):
  with the linear resultant T_lin = sqrt(Tx^2 + Ty^2) and u = T_lin / (mu N),
      T = mu N (u - u^2/3 + u^3/27)  for u < 3,    T = mu N  for u >= 3,
  Tx, Ty and Mz all scaled by eps = T / T_lin (eps = 1 at T_lin = 0). Its adhesion fraction is
  an estimate from Vermeulen and Johnson's circular-contact theory (adhesion circle of radius
  a (1 - T/(mu N))^(1/3)): (1 - T/(mu N))^(2/3).

Laws with data (``CreepLaw``, a superset of ``CreepModel``; selectable for patches, creep
curves and tables; ``CreepLaw.steppable`` says whether the time-stepping kernel runs it):
- ``ExactLaw``: Kalker's exact steady rolling (``contact_plugin.mechanics.exact``), nx x ny
  strips; slow (dense solves), for patches and tables; not steppable.
- ``PolachLaw``: Polach 1999/2005 with falling friction (``contact_plugin.mechanics.polach``);
  steppable, its parameter set packed in the pair's contact settings.
- ``TableLaw``: interpolation in tabulated exact-solver results
  (``contact_plugin.mechanics.table_law``); steppable, the table packed in the model.

Numba: ``linear_creep_forces_nb`` (in ``kalker``), ``saturated_creep_forces_nb`` (here) and
``fastsim_forces_nb`` (in ``fastsim``) take plain floats and can be called from another
``@njit`` function; ``creep_forces_nb(model_code, ...)`` dispatches on ``CreepModel.code`` for
the laws that need nothing but those floats (``CreepModel.scalar``). Polach (its parameter set
k_A, k_S, A, B and the rolling speed), the table law (its table) and a user-supplied law (a
function pointer) take data that a model carries: the simulation's dispatch over every law is
``contact_plugin.component.forces.creep_law_nb``, which reads them from a pair's contact
settings (``ContactParam``) and its law data.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, Protocol, runtime_checkable

from contact_plugin.errors import (
    ContactInputError,
    NumericalError,
    require_finite,
    require_positive,
)
from contact_plugin.kernel_cache import njit
from contact_plugin.mechanics.exact.solver import exact_rolling
from contact_plugin.mechanics.fastrip import fastrip_forces_nb
from contact_plugin.mechanics.fastsim import Flexibility, fastsim_forces_nb
from contact_plugin.mechanics.kalker import kalker_coefficients, kalker_coefficients_nb
from contact_plugin.mechanics.law_names import (
    MODEL_FASTRIP,
    MODEL_FASTSIM,
    MODEL_LINEAR,
    MODEL_POLACH,
    MODEL_SATURATED,
    MODEL_TABLE,
    MODEL_USER,
    MODEL_VERMEULEN_JOHNSON,
    CreepLaw,
    CreepModel,
)
from contact_plugin.mechanics.polach import POLACH_DRY, PolachParameters, polach_forces_nb
from contact_plugin.mechanics.vermeulen_johnson import vermeulen_johnson_forces_nb

if TYPE_CHECKING:
    from contact_plugin.mechanics.table_law import CreepTable

__all__ = [
    "MODEL_FASTRIP",
    "MODEL_FASTSIM",
    "MODEL_LINEAR",
    "MODEL_POLACH",
    "MODEL_SATURATED",
    "MODEL_TABLE",
    "MODEL_USER",
    "CreepForceModel",
    "CreepForces",
    "CreepLaw",
    "CreepModel",
    "ExactLaw",
    "Fastrip",
    "Fastsim",
    "KalkerLinear",
    "PolachLaw",
    "SaturatedLinear",
    "creep_forces_nb",
    "finite_forces",
    "make_creep_model",
    "require_grid",
    "saturated_creep_forces_nb",
    "validated_inputs",
    "validated_material",
]


@dataclass(frozen=True)
class CreepForces:
    """Tangential contact forces on the wheel in the contact frame."""

    tx: float  # Tx [N], longitudinal
    ty: float  # Ty [N], lateral
    mz: float  # Mz [N m], spin moment about the contact normal, about the patch centre
    adhesion_fraction: float  # [-], area fraction in adhesion (1 for the linear law)


@runtime_checkable
class CreepForceModel(Protocol):
    """A creep-force law. Implementations hold the material and their numerical settings."""

    def forces(
        self,
        semi_axis_a: float,
        semi_axis_b: float,
        normal_load: float,
        friction_coefficient: float,
        creepage_x: float,
        creepage_y: float,
        spin: float,
    ) -> CreepForces:
        """Forces on the wheel.

        semi_axis_a, semi_axis_b  Hertz semi-axes a (rolling direction), b (lateral) [m] > 0
        normal_load               N [N] > 0
        friction_coefficient      mu [-] > 0
        creepage_x, creepage_y    vx, vy [-], (wheel - support material velocity) / V
        spin                      phi [1/m], (wheel - support angular velocity about n) / V
        """
        ...


def validated_inputs(
    a: float, b: float, n: float, mu: float, vx: float, vy: float, sp: float
) -> tuple[float, float, float, float, float, float, float]:
    """A ``CreepForceModel.forces`` call's arguments, checked: a, b [m], N [N], mu [-] > 0;
    vx, vy [-], spin [1/m] finite (else ``ContactInputError`` naming the argument)."""
    return (
        require_positive("semi_axis_a", a),
        require_positive("semi_axis_b", b),
        require_positive("normal_load", n),
        require_positive("friction_coefficient", mu),
        require_finite("creepage_x", vx),
        require_finite("creepage_y", vy),
        require_finite("spin", sp),
    )


def finite_forces(
    tx: float, ty: float, mz: float, adh: float, vx: float, vy: float, sp: float
) -> CreepForces:
    """The forces, or ``NumericalError`` if any is non-finite (creepages so large that the law
    overflows, e.g. 1e300): the Python-facing laws never return NaN or inf."""
    values = (float(tx), float(ty), float(mz), float(adh))
    if not all(math.isfinite(v) for v in values):
        raise NumericalError(
            f"the creep law gave non-finite forces for creepages (vx, vy, spin) = "
            f"({vx:g}, {vy:g}, {sp:g} 1/m): creepages are ratios of order 0.01; pass |vx|, "
            "|vy| <= 1 (gross sliding beyond)"
        )
    return CreepForces(*values)


def validated_material(youngs_modulus: float, poisson_ratio: float) -> tuple[float, float]:
    """(E [Pa] > 0, nu [-] in [0, 0.5)), checked (else ``ContactInputError``)."""
    e = require_positive("youngs_modulus", youngs_modulus)
    nu = require_finite("poisson_ratio", poisson_ratio)
    if not (0.0 <= nu < 0.5):
        raise ContactInputError(f"poisson_ratio must lie in [0, 0.5), got {poisson_ratio!r}")
    return e, nu


def require_grid(nx: int, ny: int) -> None:
    """The grid of FASTSIM or FaStrip (nx elements per strip, ny strips) must be >= 1 x 1."""
    if nx < 1 or ny < 1:
        raise ContactInputError(
            f"the grid of FASTSIM or FaStrip must be >= 1 x 1, got {nx} x {ny}; pass --grid NX NY"
        )


@njit(cache=True)
def _f_coefficients(
    a: float, b: float, shear_modulus: float, c11: float, c22: float, c23: float, c33: float
) -> tuple[float, float, float, float]:
    c2 = a * b
    c = math.sqrt(c2)
    return (
        shear_modulus * c2 * c11,
        shear_modulus * c2 * c22,
        shear_modulus * c2 * c * c23,
        (shear_modulus * c2 * c2 * c33),
    )


@njit(cache=True)
def saturated_creep_forces_nb(
    f11: float,
    f22: float,
    f23: float,
    f33: float,
    mu: float,
    normal_load: float,
    vx: float,
    vy: float,
    spin: float,
) -> tuple[float, float, float, float]:
    """Shen-Hedrick-Elkins saturated linear law: (Tx, Ty, Mz, adhesion fraction estimate).

    Huge finite creepages (where f11 vx or the squared resultant overflow, |vx| beyond about
    1e147) are first divided by their largest magnitude s: the linear forces are linear in the
    creepages, so their direction is that of the scaled ones and T = mu N (|T_lin| / (mu N) =
    s |T_lin(scaled)| / (mu N) >= 3). |(Tx, Ty)| = mu N then holds up to the largest float
    (without the scaling, eps = mu N / inf = 0 gave -0.0, or 0 x inf = NaN)."""
    tx = -f11 * vx
    ty = -f22 * vy - f23 * spin
    mz = f23 * vy - f33 * spin
    t_lin = math.sqrt(tx * tx + ty * ty)
    mun = mu * normal_load
    if not (mun > 0.0):
        return tx, ty, mz, 1.0
    if not (t_lin < math.inf):  # overflow (or a non-finite creepage: NaN stays NaN)
        s = max(abs(vx), abs(vy), abs(spin))
        if s < math.inf:
            sx = -f11 * (vx / s)
            sy = -f22 * (vy / s) - f23 * (spin / s)
            smz = f23 * (vy / s) - f33 * (spin / s)
            t_scaled = math.hypot(sx, sy)
            if t_scaled > 0.0 and (t_scaled / mun) * s >= 3.0:
                scale = mun / t_scaled  # ratio T / (mu N) = 1
                return scale * sx, scale * sy, scale * smz, 0.0
    if not (t_lin > 0.0):
        return tx, ty, mz, 1.0
    u = t_lin / mun
    ratio = 1.0 if u >= 3.0 else u - u * u / 3.0 + u * u * u / 27.0  # T / (mu N)
    eps = ratio * mun / t_lin
    adh = (1.0 - ratio) ** (2.0 / 3.0) if ratio < 1.0 else 0.0
    return eps * tx, eps * ty, eps * mz, adh


@njit(cache=True)
def creep_forces_nb(
    model_code: int,
    a: float,
    b: float,
    normal_load: float,
    mu: float,
    youngs_modulus: float,
    poisson_ratio: float,
    vx: float,
    vy: float,
    spin: float,
    nx: int,
    ny: int,
    weighted: bool,
) -> tuple[float, float, float, float]:
    """The scalar laws (``CreepModel.scalar``) behind one numba entry: (Tx, Ty, Mz, adhesion
    fraction).

    ``model_code`` is ``CreepModel.code``; nx, ny are used by FASTSIM and FaStrip, weighted
    by FASTSIM only. Kalker's coefficients are looked up at a/b each call; zeros for N <= 0
    (no contact). The laws that need data (Polach, table, user) give NaN here: call
    ``component.forces.creep_law_nb``.
    """
    if not (normal_load > 0.0):
        return 0.0, 0.0, 0.0, 0.0
    if model_code in (MODEL_POLACH, MODEL_TABLE, MODEL_USER):
        return math.nan, math.nan, math.nan, math.nan
    g = youngs_modulus / (2.0 * (1.0 + poisson_ratio))
    c11, c22, c23, c33 = kalker_coefficients_nb(a / b, poisson_ratio)
    if model_code == MODEL_FASTSIM:
        return fastsim_forces_nb(
            a, b, normal_load, mu, g, c11, c22, c23, vx, vy, spin, nx, ny, weighted
        )
    if model_code == MODEL_FASTRIP:
        return fastrip_forces_nb(a, b, normal_load, mu, g, c11, c22, c23, vx, vy, spin, nx, ny)
    f11, f22, f23, f33 = _f_coefficients(a, b, g, c11, c22, c23, c33)
    if model_code == MODEL_SATURATED:
        return saturated_creep_forces_nb(f11, f22, f23, f33, mu, normal_load, vx, vy, spin)
    if model_code == MODEL_VERMEULEN_JOHNSON:
        return vermeulen_johnson_forces_nb(f11, f22, mu, normal_load, vx, vy)
    return -f11 * vx, -f22 * vy - f23 * spin, f23 * vy - f33 * spin, 1.0


@dataclass(frozen=True)
class _ClosedFormLaw:
    """A law given in closed form by the Kalker coefficients (no grid); ``_code`` selects it."""

    youngs_modulus: float  # E [Pa]
    poisson_ratio: float  # nu [-]
    _code: ClassVar[int] = MODEL_LINEAR

    def forces(
        self,
        semi_axis_a: float,
        semi_axis_b: float,
        normal_load: float,
        friction_coefficient: float,
        creepage_x: float,
        creepage_y: float,
        spin: float,
    ) -> CreepForces:
        """See ``CreepForceModel.forces``."""
        return _call(
            self._code,
            self.youngs_modulus,
            self.poisson_ratio,
            1,
            1,
            False,
            semi_axis_a,
            semi_axis_b,
            normal_load,
            friction_coefficient,
            creepage_x,
            creepage_y,
            spin,
        )


@dataclass(frozen=True)
class KalkerLinear(_ClosedFormLaw):
    """Kalker's linear theory (Tx = -f11 vx, Ty = -f22 vy - f23 phi, Mz = f23 vy - f33 phi);
    mu is validated but not used (no saturation)."""

    _code: ClassVar[int] = MODEL_LINEAR


@dataclass(frozen=True)
class SaturatedLinear(_ClosedFormLaw):
    """The linear law saturated toward mu N (Shen, Hedrick, Elkins 1983)."""

    _code: ClassVar[int] = MODEL_SATURATED


@dataclass(frozen=True)
class VermeulenJohnson(_ClosedFormLaw):
    """Vermeulen-Johnson saturation of the linear law without spin (Cooperrider benchmark;
    ``contact_plugin.mechanics.vermeulen_johnson``)."""

    _code: ClassVar[int] = MODEL_VERMEULEN_JOHNSON


@dataclass(frozen=True)
class _GridLaw:
    """A law on an nx x ny grid (FASTSIM, FaStrip, the exact law): material and grid.
    ``forces`` runs ``creep_forces_nb`` with ``_code``, the law's ``CreepModel.code``;
    ``ExactLaw`` overrides it (the exact solver is not a kernel law)."""

    youngs_modulus: float  # E [Pa]
    poisson_ratio: float  # nu [-]
    nx: int = 20  # elements per strip
    ny: int = 20  # strips

    _code: ClassVar[int] = MODEL_FASTSIM

    def _weighted(self) -> bool:
        """FASTSIM's single weighted flexibility (else Kalker's three)."""
        return False

    def forces(
        self,
        semi_axis_a: float,
        semi_axis_b: float,
        normal_load: float,
        friction_coefficient: float,
        creepage_x: float,
        creepage_y: float,
        spin: float,
    ) -> CreepForces:
        """See ``CreepForceModel.forces``."""
        require_grid(self.nx, self.ny)
        return _call(
            self._code, self.youngs_modulus, self.poisson_ratio, self.nx, self.ny,
            self._weighted(), semi_axis_a, semi_axis_b, normal_load, friction_coefficient,
            creepage_x, creepage_y, spin,
        )  # fmt: skip


@dataclass(frozen=True)
class Fastsim(_GridLaw):
    """Kalker's FASTSIM on an nx x ny grid."""

    flexibility: Flexibility = Flexibility.THREE

    def _weighted(self) -> bool:
        return Flexibility(self.flexibility) is Flexibility.WEIGHTED


@dataclass(frozen=True)
class Fastrip(_GridLaw):
    """FaStrip (``contact_plugin.mechanics.fastrip``) on an nx x ny grid."""

    _code: ClassVar[int] = MODEL_FASTRIP


def _call(
    code: int,
    e: float,
    nu: float,
    nx: int,
    ny: int,
    weighted: bool,
    a: float,
    b: float,
    n: float,
    mu: float,
    vx: float,
    vy: float,
    sp: float,
) -> CreepForces:
    e, nu = validated_material(e, nu)
    a, b, n, mu, vx, vy, sp = validated_inputs(a, b, n, mu, vx, vy, sp)
    kalker_coefficients(a / b, nu)  # raises ContactInputError outside the table
    tx, ty, mz, adh = creep_forces_nb(code, a, b, n, mu, e, nu, vx, vy, sp, nx, ny, weighted)
    return finite_forces(tx, ty, mz, adh, vx, vy, sp)


@dataclass(frozen=True)
class ExactLaw(_GridLaw):
    """Kalker's exact steady rolling on nx x ny ellipse-fitted strips (no time stepping)."""

    def forces(
        self,
        semi_axis_a: float,
        semi_axis_b: float,
        normal_load: float,
        friction_coefficient: float,
        creepage_x: float,
        creepage_y: float,
        spin: float,
    ) -> CreepForces:
        """See ``CreepForceModel.forces``."""
        r = exact_rolling(
            semi_axis_a, semi_axis_b, normal_load, require_positive("friction_coefficient",
            friction_coefficient), self.youngs_modulus, self.poisson_ratio, creepage_x,
            creepage_y, spin, grid=(self.nx, self.ny),
        )  # fmt: skip
        return finite_forces(r.tx, r.ty, r.mz, r.adhesion_fraction, creepage_x, creepage_y, spin)


@dataclass(frozen=True)
class PolachLaw:
    """Polach's law with falling friction; mu0 is the call's friction coefficient."""

    youngs_modulus: float  # E [Pa]
    poisson_ratio: float  # nu [-]
    parameters: PolachParameters = POLACH_DRY
    speed: float = 0.0  # V [m/s], rolling speed for the slip velocity w = V s (0: mu = mu0)

    def forces(
        self,
        semi_axis_a: float,
        semi_axis_b: float,
        normal_load: float,
        friction_coefficient: float,
        creepage_x: float,
        creepage_y: float,
        spin: float,
    ) -> CreepForces:
        """See ``CreepForceModel.forces``."""
        e, nu = validated_material(self.youngs_modulus, self.poisson_ratio)
        a, b, n, mu, vx, vy, sp = validated_inputs(
            semi_axis_a, semi_axis_b, normal_load, friction_coefficient, creepage_x, creepage_y,
            spin,
        )  # fmt: skip
        speed = require_finite("speed", self.speed)
        if speed < 0.0:
            raise ContactInputError(f"speed must be >= 0 m/s, got {self.speed!r}")
        c11, c22, c23, c33 = kalker_coefficients(a / b, nu)
        pp = self.parameters
        if not (0.0 < pp.k_s <= pp.k_a <= 1.0) or not (0.0 < pp.a_ratio <= 1.0):
            raise ContactInputError(
                f"Polach parameters need 0 < k_S <= k_A <= 1 and 0 < A <= 1, got {pp!r}"
            )
        tx, ty, mz, adh = polach_forces_nb(
            a, b, n, mu, e / (2.0 * (1.0 + nu)), c11, c22, c23, c33, vx, vy, sp, speed,
            pp.k_a, pp.k_s, pp.a_ratio, pp.b_decay,
        )  # fmt: skip
        return finite_forces(tx, ty, mz, adh, vx, vy, sp)


def make_creep_model(
    model: CreepLaw | CreepModel | str,
    youngs_modulus: float,
    poisson_ratio: float,
    grid: tuple[int, int] = (20, 20),
    flexibility: Flexibility = Flexibility.THREE,
    polach: PolachParameters = POLACH_DRY,
    speed: float = 0.0,
    table: CreepTable | None = None,
) -> CreepForceModel:
    """The ``CreepForceModel`` for a law (grid: FASTSIM's, FaStrip's and the exact solver's;
    flexibility: FASTSIM's; polach, speed [m/s]: Polach's parameter set and rolling speed;
    table: the table law's data, ``table_law.load_creep_table``)."""
    kind = CreepLaw(model.value if isinstance(model, CreepModel) else model)
    if kind is CreepLaw.LINEAR:
        return KalkerLinear(youngs_modulus, poisson_ratio)
    if kind is CreepLaw.SATURATED:
        return SaturatedLinear(youngs_modulus, poisson_ratio)
    if kind is CreepLaw.VERMEULEN_JOHNSON:
        return VermeulenJohnson(youngs_modulus, poisson_ratio)
    if kind is CreepLaw.EXACT:
        return ExactLaw(youngs_modulus, poisson_ratio, int(grid[0]), int(grid[1]))
    if kind is CreepLaw.POLACH:
        return PolachLaw(youngs_modulus, poisson_ratio, polach, float(speed))
    if kind is CreepLaw.FASTRIP:
        return Fastrip(youngs_modulus, poisson_ratio, int(grid[0]), int(grid[1]))
    if kind is CreepLaw.TABLE:
        from contact_plugin.mechanics.table_law import TableLaw

        return TableLaw(youngs_modulus, poisson_ratio, table)
    return Fastsim(youngs_modulus, poisson_ratio, int(grid[0]), int(grid[1]), flexibility)
