"""Linear stability of any MuJoCo model with the native contact active: eigenvalues, hunting
mode, critical speed, without a hand-derived linear model.

The state x = (q, qdot) (positions in MuJoCo's tangent space, nv of each) is linearised about
the steady rolling state at speed V by finite differences of MuJoCo's own transition,
``mujoco.mjd_transitionFD`` (centred, step ``eps``), with the contact forces of
``contact_plugin.component.native`` (installed by ``install_native``) inside every evaluation.

Discrete -> continuous. One step of MuJoCo's semi-implicit Euler (``mjINT_EULER`` with
``mjDSBL_EULERDAMP``: no implicit joint damping) is ``v+ = v + dt a(q, v)``, ``q+ = q + dt v+``,
so the lower block rows of its Jacobian A are ``dv+/dq = dt a_q`` and ``dv+/dv = I + dt a_v``.
The continuous Jacobian is therefore recovered exactly (up to the finite differences),

    J = [[0, I], [a_q, a_v]],   a_q = A_vq / dt,   a_v = (A_vv - I) / dt,        (1)

and its eigenvalues s = sigma + i omega are the model's (``Conversion.EULER_BLOCKS``, the
default). ``Conversion.LOG`` instead takes ``s = log(z) / dt`` of the eigenvalues z of the
model's own transition (its own integrator), with one Richardson step over dt and dt/2 that
removes the O(dt) bias of a first-order integrator; it is the check of (1).

Hunting mode, by its shape across all wheelsets. Hunting is the motion in which the creep
forces do their work: the wheelsets move laterally and yaw. For each eigenvalue with
frequency in ``band`` [Hz] (Im s > 0), the wheelset participation of its mode x (velocity part
u = s x over the nv dofs, M the joint-space mass matrix) is the fraction of the mode's kinetic
energy in the world lateral and yaw motions of the wheelset bodies
(``RollingState.wheelset_bodies``; J_y, J_psi the rows of their centre-of-mass Jacobians for
world y and rotation about world z, m_w their masses, I_w their inertias about world z),

    p = sum_w (m_w |J_y,w u|^2 + I_w |J_psi,w u|^2) / (u^H M u),    0 <= p <= 1,      (2)

independent of how the model names or nests its joints. At the centred state of a laterally
symmetric vehicle the symmetric motions (longitudinal, vertical, spin, pitch) have p = 0 to
round-off, and every lateral mode that carries the wheelsets has p of the order of the largest
in the band; a car body's or frame's own modes on a soft suspension carry them little. The
hunting candidates are the in-band eigenvalues with p >= ``SHAPE_FRACTION`` x the band's
largest p (and above the round-off floor ``PARTICIPATION_FLOOR``), and the least-damped hunting
eigenvalue is the candidate with the largest real part. Measured: symmetric modes p < 1e-18;
the car body's drift (0.07 Hz) 3.5e-10 and its sway modes 1e-6 to 1.3e-4; the bogie's frame
roll 0.007; hunting 0.24 (bogie at 68 m/s), 0.16-0.73 (car), 0.999 (single wheelset), so the
fraction separates orders of magnitude and the car needs no frequency band. ``frequency=F``
[Hz] names the mode instead: the in-band eigenvalue whose frequency is nearest F. The former
rule, the share of the lateral joints (``RollingState.lateral_dofs``) in the unweighted
eigenvector of at least ``min_share``, is kept behind ``min_share=...``: it needs joints named
lateral, yaw and roll (a user model's own joint names are invisible to it), and for the car a
band above its body's drift. The linear critical speed is where the least-damped hunting
real part crosses zero from below (bracketed on a speed grid, refined by
``scipy.optimize.brentq``).

One compiled model per factory. A factory (``wheelset_factory``, ``vehicle_factory``) compiles
its model at the first speed asked and moves the same model to every later speed
(``Simulation.restart_at``: the contact pairs' speed, the time step when it is the default,
a driven rig's set points, then the reset from a cleared ``MjData``), so a factory's states are
those of a fresh build at each speed, bit for bit (the tests compare every model array, the
state and the eigenvalues), at a fraction of the cost: building and compiling was three
quarters of a bogie's critical-speed search. A factory's state is valid until its next call;
``reuse=False`` builds anew at every speed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

import mujoco
import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from contact_plugin import install_native, restart_clock
from wheelset_mj.config.params import Params
from wheelset_mj.dofs import Dof
from wheelset_mj.errors import NumericalError, ParameterError

if TYPE_CHECKING:
    from wheelset_mj.sim.simulation import Simulation

__all__ = [
    "AnyCriticalSpeed",
    "Conversion",
    "HuntingEigen",
    "RollingState",
    "continuous_jacobian",
    "critical_speed",
    "eigen",
    "hunting_eigen",
    "reused_simulation",
    "settle",
    "vehicle_factory",
    "wheelset_factory",
    "wheelset_participation",
]

DEFAULT_BAND = (0.05, 30.0)  # hunting frequencies [Hz]
DEFAULT_MIN_SHARE = 0.5  # the former rule's lateral share of a hunting eigenvector [-]
SHAPE_FRACTION = 0.1  # a hunting candidate's wheelset participation / the band's largest [-]
PARTICIPATION_FLOOR = 1e-12  # p below it: no wheelset motion (round-off; eq 2) [-]
FD_EPS = 1e-6  # finite-difference step of mjd_transitionFD [m, rad, m/s, rad/s]


class Conversion(Enum):
    """How the discrete transition becomes continuous eigenvalues (module docstring)."""

    EULER_BLOCKS = "euler-blocks"
    LOG = "log"


@dataclass(frozen=True)
class RollingState:
    """A compiled model with contact pairs and a data at its steady rolling state at speed V."""

    model: mujoco.MjModel
    data: mujoco.MjData
    speed: float  # V [m/s]
    lateral_dofs: tuple[int, ...]  # dof indices of the lateral motions (lateral, yaw, roll)
    names: tuple[str, ...] = ()  # optional dof names (for mode tables)
    wheelset_bodies: tuple[int, ...] = ()  # body ids of the wheelsets (eq 2); () = the
    # bodies owning ``lateral_dofs`` (the single wheelset's scene)

    def participation_bodies(self) -> tuple[int, ...]:
        """The wheelset bodies of eq (2): ``wheelset_bodies``, else the bodies owning
        ``lateral_dofs``."""
        if self.wheelset_bodies:
            return self.wheelset_bodies
        owners = {int(self.model.dof_bodyid[d]) for d in self.lateral_dofs}
        return tuple(sorted(owners))


@dataclass(frozen=True)
class HuntingEigen:
    """The least-damped hunting eigenvalue at one speed and its mode."""

    speed: float  # V [m/s]
    eigenvalue: complex  # s [1/s], Im >= 0
    mode: NDArray[np.complex128]  # velocity part over the dofs, largest lateral entry = 1
    lateral_share: float  # [-] the lateral joints' share of the eigenvector (former rule)
    participation: float = math.nan  # [-] wheelset participation p, eq (2)

    @property
    def growth_rate(self) -> float:
        """Re(s) [1/s], > 0 unstable."""
        return float(self.eigenvalue.real)

    @property
    def frequency(self) -> float:
        """|Im(s)| / (2 pi) [Hz]."""
        return abs(self.eigenvalue.imag) / (2.0 * math.pi)


@dataclass(frozen=True)
class AnyCriticalSpeed:
    """The linear critical speed on a grid, or why there is none."""

    speed: float | None  # V_c [m/s]
    reason: str
    crossings: tuple[tuple[float, str], ...]  # (V [m/s], "loses"/"regains")
    at_critical: HuntingEigen | None
    speeds: NDArray[np.float64]  # the grid [m/s]
    growth_rates: NDArray[np.float64]  # least-damped hunting Re(s) on the grid [1/s]


def _transition(model: mujoco.MjModel, data: mujoco.MjData, eps: float) -> NDArray[np.float64]:
    nx = 2 * model.nv + model.na
    a = np.zeros((nx, nx))
    mujoco.mjd_transitionFD(model, data, eps, True, a, None, None, None)
    return a


def _restore(data: mujoco.MjData, saved: tuple[NDArray[np.float64], ...]) -> None:
    data.qpos[:], data.qvel[:], data.act[:], data.userdata[:] = saved
    data.time = 0.0


def continuous_jacobian(
    model: mujoco.MjModel, data: mujoco.MjData, eps: float = FD_EPS
) -> NDArray[np.float64]:
    """J of eq (1) [(2 nv) x (2 nv), SI] at the state of ``data`` (model options restored)."""
    if model.na:
        raise ParameterError("any_model: models with actuator activations are not supported")
    install_native()
    integrator, flags, dt = model.opt.integrator, model.opt.disableflags, model.opt.timestep
    saved = (data.qpos.copy(), data.qvel.copy(), data.act.copy(), data.userdata.copy())
    try:
        model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
        model.opt.disableflags = flags | int(mujoco.mjtDisableBit.mjDSBL_EULERDAMP)
        a = _transition(model, data, eps)
    finally:
        model.opt.integrator, model.opt.disableflags = integrator, flags
        _restore(data, saved)
    nv = model.nv
    jac = np.zeros((2 * nv, 2 * nv))
    jac[:nv, nv:] = np.eye(nv)
    jac[nv:, :nv] = a[nv:, :nv] / dt
    jac[nv:, nv:] = (a[nv:, nv:] - np.eye(nv)) / dt
    return jac


def _log_eigenvalues(
    model: mujoco.MjModel, data: mujoco.MjData, eps: float
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """s = log(z)/dt at dt and dt/2, Richardson-combined and paired by nearest neighbour."""
    install_native()
    dt = model.opt.timestep
    saved = (data.qpos.copy(), data.qvel.copy(), data.act.copy(), data.userdata.copy())
    out = []
    try:
        for h in (dt, 0.5 * dt):
            model.opt.timestep = h
            z, vecs = np.linalg.eig(_transition(model, data, eps))
            out.append((np.log(z.astype(complex)) / h, vecs))
            _restore(data, saved)
    finally:
        model.opt.timestep = dt
        _restore(data, saved)
    (s1, v1), (s2, _) = out
    paired = np.array([s2[np.argmin(np.abs(s2 - s))] for s in s1])
    return 2.0 * paired - s1, v1


def eigen(
    state: RollingState, conversion: Conversion = Conversion.EULER_BLOCKS, eps: float = FD_EPS
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Continuous eigenvalues s [1/s] and eigenvectors (columns over (q, qdot))."""
    if conversion is Conversion.LOG:
        return _log_eigenvalues(state.model, state.data, eps)
    vals, vecs = np.linalg.eig(continuous_jacobian(state.model, state.data, eps))
    return vals, vecs


def wheelset_participation(
    state: RollingState, modes: NDArray[np.complex128]
) -> NDArray[np.float64]:
    """p of eq (2) [-] for each column of ``modes`` (nv rows: position or velocity parts, the
    ratio is the same), from the Jacobians and mass matrix at the state of ``state.data``
    (positions only are used, on a scratch MjData: ``state.data`` is not touched)."""
    model = state.model
    data = mujoco.MjData(model)  # a scratch copy at the same positions
    data.qpos[:] = state.data.qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_crb(model, data)
    nv = model.nv
    mass = np.zeros((nv, nv))
    mujoco.mj_fullM(model, data, mass)
    u = np.asarray(modes).reshape(nv, -1)
    total = np.real(np.einsum("ik,ij,jk->k", u.conj(), mass, u))
    wheels = np.zeros(u.shape[1])
    jacp, jacr = np.zeros((3, nv)), np.zeros((3, nv))
    for body in state.participation_bodies():
        mujoco.mj_jacBodyCom(model, data, jacp, jacr, body)
        rot = data.ximat[body].reshape(3, 3)  # inertial frame -> world
        i_zz = float(rot[2] @ (model.body_inertia[body] * rot[2]))  # about world z
        wheels += model.body_mass[body] * np.abs(jacp[1] @ u) ** 2 + i_zz * np.abs(jacr[2] @ u) ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0.0, wheels / total, 0.0)


@dataclass(frozen=True)
class _Candidate:
    """One in-band eigenvalue and the measures of its mode."""

    index: int  # column of the eigen decomposition
    eigenvalue: complex  # s [1/s]
    participation: float  # p, eq (2) [-]
    share: float  # the former rule's lateral share [-]

    @property
    def frequency(self) -> float:
        return abs(self.eigenvalue.imag) / (2.0 * math.pi)


def _candidates(
    state: RollingState,
    vals: NDArray[np.complex128],
    vecs: NDArray[np.complex128],
    band: tuple[float, float],
) -> list[_Candidate]:
    nv = state.model.nv
    lateral = np.array(state.lateral_dofs, dtype=int)
    rows = np.concatenate([lateral, lateral + nv])
    keep = [
        k
        for k, s in enumerate(vals)
        if s.imag >= 0.0 and band[0] <= abs(s.imag) / (2.0 * math.pi) <= band[1]
    ]
    if not keep:
        return []
    part = wheelset_participation(state, vecs[:nv, keep])
    out = []
    for k, pk in zip(keep, part, strict=True):
        vec = vecs[:, k]
        share = float(np.sum(np.abs(vec[rows]) ** 2) / np.sum(np.abs(vec) ** 2))
        out.append(_Candidate(k, complex(vals[k]), float(pk), share))
    return out


def _choose(
    found: list[_Candidate], min_share: float | None, frequency: float | None
) -> _Candidate | None:
    """The hunting candidate of the module docstring's rule (None if none qualifies)."""
    if frequency is not None:
        return min(found, key=lambda c: abs(c.frequency - frequency), default=None)
    if min_share is not None:
        qualified = [c for c in found if c.share >= min_share]
    else:
        top = max((c.participation for c in found), default=0.0)
        least = max(SHAPE_FRACTION * top, PARTICIPATION_FLOOR)
        qualified = [c for c in found if c.participation >= least]
    return max(qualified, key=lambda c: c.eigenvalue.real, default=None)


def _no_hunting_message(
    state: RollingState,
    found: list[_Candidate],
    band: tuple[float, float],
    min_share: float | None,
    frequency: float | None,
) -> str:
    rule = (
        f"nearest {frequency:g} Hz"
        if frequency is not None
        else f"lateral share >= {min_share:g}"
        if min_share is not None
        else "wheelset participation in lateral and yaw motion"
    )
    head = (
        f"any_model: no hunting eigenvalue ({rule}, frequency in {band[0]:g}..{band[1]:g} Hz) "
        f"at V = {state.speed:g} m/s"
    )
    if not found:
        return f"{head}; no eigenvalue in the band: widen the band"
    if min_share is not None:
        top = sorted(found, key=lambda c: -c.share)[:3]
        seen = ", ".join(
            f"{c.frequency:.3g} Hz share {c.share:.2f} Re {c.eigenvalue.real:.3g} 1/s" for c in top
        )
        return (
            f"{head}; in band: {seen}; pass min_share (critical_speed(..., min_share=...)) just "
            "below the share of the mode whose lateral and yaw motions of the wheelsets lead, "
            "or drop it to select by the wheelsets' participation"
        )
    top = sorted(found, key=lambda c: -c.eigenvalue.real)[:4]
    seen = ", ".join(
        f"{c.frequency:.3g} Hz Re {c.eigenvalue.real:.3g} 1/s participation {c.participation:.2g}"
        for c in top
    )
    return (
        f"{head}; in band: {seen}; no in-band mode moves the wheelset bodies "
        f"{state.participation_bodies()} laterally or in yaw: check RollingState."
        "wheelset_bodies, widen the band, or name the mode with frequency=F [Hz] "
        "(critical_speed(..., frequency=F))"
    )


def hunting_eigen(
    state: RollingState,
    band: tuple[float, float] = DEFAULT_BAND,
    min_share: float | None = None,
    conversion: Conversion = Conversion.EULER_BLOCKS,
    frequency: float | None = None,
) -> HuntingEigen:
    """The least-damped hunting eigenvalue at the state's speed: by the wheelsets'
    participation (eq 2, the default), by the former lateral share ``min_share`` [-], or the
    mode nearest ``frequency`` [Hz] (module docstring)."""
    if frequency is not None and not (math.isfinite(frequency) and frequency > 0.0):
        raise ParameterError(f"any_model: frequency must be > 0 Hz, got {frequency!r}")
    vals, vecs = eigen(state, conversion)
    found = _candidates(state, vals, vecs, band)
    best = _choose(found, min_share, frequency)
    if best is None:
        raise NumericalError(_no_hunting_message(state, found, band, min_share, frequency))
    nv = state.model.nv
    vec = vecs[:, best.index]
    vel = vec[nv:] if conversion is Conversion.EULER_BLOCKS else vec[:nv]
    lateral = np.array(state.lateral_dofs, dtype=int)
    pool = lateral if lateral.size else np.arange(nv)
    pivot = pool[int(np.argmax(np.abs(vel[pool])))]
    return HuntingEigen(
        state.speed, best.eigenvalue, vel / vel[pivot], best.share, best.participation
    )


def critical_speed(
    factory: Callable[[float], RollingState],
    speeds: Sequence[float] | NDArray[np.float64],
    band: tuple[float, float] = DEFAULT_BAND,
    min_share: float | None = None,
    xtol: float = 1e-4,
    frequency: float | None = None,
) -> AnyCriticalSpeed:
    """The lowest stable -> unstable crossing of the least-damped hunting real part
    (``hunting_eigen``'s selection: ``min_share``, ``frequency``).

    ``factory(V)`` builds the rolling state at V [m/s]; the grid ``speeds`` [m/s] brackets each
    sign change, ``brentq`` refines it to ``xtol`` [m/s].
    """
    vs = np.asarray(speeds, dtype=float)
    if vs.size < 2 or np.any(np.diff(vs) <= 0.0) or vs[0] <= 0.0:
        raise ParameterError("any_model: speeds must be >= 2 increasing values > 0 m/s")

    def hunt(v: float) -> HuntingEigen:
        return hunting_eigen(factory(float(v)), band, min_share, frequency=frequency)

    def growth(v: float) -> float:
        return hunt(v).growth_rate

    real = np.array([growth(float(v)) for v in vs])
    crossings: list[tuple[float, str]] = []
    for k in range(vs.size - 1):
        if (real[k] < 0.0) != (real[k + 1] < 0.0):
            root = float(brentq(growth, vs[k], vs[k + 1], xtol=xtol))
            crossings.append((root, "loses" if real[k] < 0.0 else "regains"))
    losses = [v for v, kind in crossings if kind == "loses"]
    if losses:
        vc = losses[0]
        return AnyCriticalSpeed(vc, "", tuple(crossings), hunt(vc), vs, real)
    reason = (
        "stable at every speed in range"
        if np.all(real < 0.0)
        else "unstable at every speed in range"
        if not crossings
        else "unstable at the lowest speed in range (no loss of stability in range)"
    )
    return AnyCriticalSpeed(None, reason, tuple(crossings), None, vs, real)


def settle(model: mujoco.MjModel, data: mujoco.MjData, duration: float) -> None:
    """Step ``duration`` [s] with the model's own integrator (the vertical Hertz bounce decays,
    the lateral state stays at its symmetric zero), then zero the time with any roller drive's
    reference angle kept continuous (``contact_plugin.component.restart_clock``)."""
    install_native()
    for _ in range(int(round(duration / model.opt.timestep))):
        mujoco.mj_step(model, data)
    restart_clock(model, data)


def reused_simulation(
    make: Callable[[float], Simulation], reuse: bool = True
) -> Callable[[float], Simulation]:
    """``V -> Simulation``: ``make(V)`` at the first call, then the same simulation moved to
    each later V [m/s] by ``Simulation.restart_at`` (module docstring; ``reuse=False``:
    ``make(V)`` at every call). The simulation returned is the caller's until the next call."""
    held: list[Simulation] = []

    def at(speed: float) -> Simulation:
        if not reuse or not held:
            held[:] = [make(float(speed))]
        else:
            held[0].restart_at(float(speed))
        return held[0]

    return at


def wheelset_factory(
    params: Params, kinematics: str = "paper", settle_time: float = 0.1, reuse: bool = True
) -> Callable[[float], RollingState]:
    """``V -> RollingState`` of the single wheelset of ``params`` (``wheelset_mj.sim.
    Simulation``'s model: track or ideal rollers per ``params.support.kind``, linear creep),
    settled for ``settle_time`` [s] from the centred rolling pose; one compiled model for
    every speed unless ``reuse=False`` (module docstring)."""
    from wheelset_mj.sim.simulation import Simulation

    sims = reused_simulation(lambda v: Simulation(params, v, kinematics=kinematics), reuse)

    def build(speed: float) -> RollingState:
        sim = sims(speed)
        settle(sim.model, sim.data, settle_time)
        return RollingState(
            sim.model, sim.data, float(speed), (int(Dof.LATERAL), int(Dof.YAW), int(Dof.ROLL))
        )

    return build


def vehicle_factory(
    params: Params,
    vehicle: object,
    kinematics: str = "exact",
    creep_model: str = "linear",
    settle_time: float = 0.05,
    dt: float | None = None,
    check_rollers: bool = True,
    reuse: bool = True,
) -> Callable[[float], RollingState]:
    """``V -> RollingState`` of any vehicle (``wheelset_mj.vehicles``: a ``VehicleData``, a
    shipped name or a vehicle file) on ``params.support``, built by ``Simulation`` (the same
    model a run steps), settled for ``settle_time`` [s] from the centred rolling start; the
    wheelset bodies (eq 2, the hunting mode's participation) are the vehicle's wheelsets, the
    lateral dofs (the former rule's share, ``min_share``) every body's lateral slides, yaw
    and roll hinges. One compiled model for every speed unless ``reuse=False`` (module
    docstring)."""
    from wheelset_mj.sim.simulation import Simulation

    def make(speed: float) -> Simulation:
        return Simulation(
            params, speed, creep_model=creep_model, kinematics=kinematics, dt=dt,
            vehicle=vehicle, check_rollers=check_rollers,  # type: ignore[arg-type]
        )  # fmt: skip

    sims = reused_simulation(make, reuse)

    def build(speed: float) -> RollingState:
        sim = sims(speed)
        settle(sim.model, sim.data, settle_time)
        if sim.fleet is None:  # the single wheelset
            dofs = (int(Dof.LATERAL), int(Dof.YAW), int(Dof.ROLL))
            return RollingState(sim.model, sim.data, float(speed), dofs)
        built = sim.fleet.built
        return RollingState(
            sim.model, sim.data, float(speed), built.lateral_dofs(), built.dof_names(),
            tuple(w.body for w in built.wheelsets),
        )  # fmt: skip

    return build
