"""Traction and braking test: the longitudinal creep curve Tx(vx) measured in MuJoCo.

Quasi-static creepage steps on the full model (native contact, ``Simulation(axle_motor=True)``):
the wheelset's axle motor (``wheelset_mj.models.rig.AXLE_MOTOR``) is made a stiff velocity
servo, ``torque = kv (omega_target - omega)`` (MuJoCo's affine bias, integrated implicitly by
``implicitfast``, so any kv is stable; ``SERVO_GAIN``), and each step holds the wheelset spin at
``omega_target = (1 - xi) V / r0``, which is the longitudinal creepage ``vx = xi`` of a wheel
rolling at r0 on a support whose surface moves at -V (``vx = (v_wheel - v_support) . t_x / V
= 1 - omega r0 / V``; vx < 0 is traction, vx > 0 braking). The axle is held longitudinally
(``AXLE_HOLD``: else the creep force stretches the longitudinal suspension for ~5 c/k = 2 s, c =
2 f11 / V, k = 2 kx, and the creeping axle changes the creepage). After ``settle`` seconds the
kernel's contact records are read: per wheel the creepage vx actually reached and the creep
force Tx ON THE WHEEL (contact frame, forward positive). On track the vehicle speed V stays
prescribed (rails at -V: a vehicle of infinite mass). A first free-rolling step measures
the effective rolling radius r_e = (1 - vx0) r0 (vx0 at omega = V / r0, ~1e-8), and the set
points use r_e; on a driven rig the rollers' speed loops
hold the rollers at -V/r_r in steady state and their motors carry the torque (``roller_torque``).

Gross sliding: a step whose patch has no adhesion left (adhesion fraction below
``SLIDING_ADHESION``, FASTSIM and the saturated law) is "sliding": its branch stops there (the
rest of that branch is skipped) and the curve's ``status`` says so. The linear law has no
friction limit (Tx = -f11 vx without bound): a step where it asks more than mu N of a loaded
wheel (Coulomb's bound, the adhesion limit) is "sliding" as well, and that step is left out of
the curve, so the curve never carries more than friction can. ``adhesion_limit`` is the largest
|Tx| per wheel on the curve [N].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np

from contact_plugin import (
    CreepModel,
    WheelOut,
    drive_torques,
    make_creep_model,
    nominal_contact,
    nominal_spin,
)
from wheelset_mj.config.params import Params
from wheelset_mj.dofs import Dof
from wheelset_mj.errors import ScenarioError
from wheelset_mj.sim.simulation import Simulation

SERVO_GAIN = 1.0e7  # kv [N m s/rad]: spin error 1e-4 rad/s per kN m (creepage error ~1e-6)
AXLE_HOLD = 1.0e12  # [kg] armature on the longitudinal slide: the axle boxes are held
SLIDING_ADHESION = 1e-6  # adhesion fraction below which the whole patch slides [-]
RIGID_SETTLE = 0.3  # [s] per step on track and the ideal rig
SETTLE_TIME_CONSTANTS = 6.0  # driven rig: settle = this x the slowest roller time constant [-]


def roller_loop_roots(params: Params, speed: float) -> np.ndarray:
    """Roots s [1/s] of one roller shaft's speed loop with the wheels' creep damping, the
    wheelset's spin held by the axle servo: ``J s^2 + (kp + c) s + ki = 0``.

    J the shaft's inertia (``RigParams.shaft_inertia``); ``c = n f11 r_r^2 / V`` [N m s/rad]
    the linear creep law's damping of the roller's spin (a roller speed change dw moves the
    longitudinal creepage by r_r dw / V, each of the n contacts on the shaft answers with
    ``f11`` times it at the lever r_r; n = 2 on a common shaft, 1 on an independent roller).
    With the shipped rig the loop is overdamped by c and its slow root, about ki / (kp + c),
    sets how long a creepage step takes to settle (2 s on the common shaft at 30 m/s)."""
    _, coeffs = nominal_contact(params)
    rig = params.rig_or_ideal
    per_shaft = 2.0 if rig.drive.value == "common_shaft" else 1.0
    rr = params.support.roller_radius
    c = per_shaft * float(coeffs.f11) * rr * rr / float(speed)
    return np.roots([rig.shaft_inertia, rig.speed_kp + c, rig.speed_ki])


def default_settle(params: Params, speed: float) -> float:
    """Seconds per creepage step on a driven rig: ``SETTLE_TIME_CONSTANTS`` over the slowest
    decay rate of ``roller_loop_roots`` (at least ``RIGID_SETTLE``; free-wheeling rollers
    (ki = 0) keep the roller's speed error as long as the creep force acts: their slowest
    root is the creep damping's own, ``(kp + c) / J``)."""
    roots = roller_loop_roots(params, speed)
    rates = -np.real(roots)
    slow = float(np.min(rates[rates > 0.0])) if np.any(rates > 0.0) else 0.0
    if slow <= 0.0:
        raise ScenarioError(
            "traction: the rig's roller loop does not settle (no decaying root); give --settle"
        )
    return max(RIGID_SETTLE, SETTLE_TIME_CONSTANTS / slow)


@dataclass(frozen=True)
class TractionCurve:
    """A measured creep curve; per-wheel arrays are (n, 2), column 0 right, 1 left (SI)."""

    support: str
    drive: str
    creep_model: str
    speed: float  # V [m/s]
    targets: np.ndarray  # (n,) creepage set points xi [-]
    creepage: np.ndarray  # (n, 2) vx reached [-]
    creep_force: np.ndarray  # (n, 2) Tx on the wheel [N], forward positive
    normal_force: np.ndarray  # (n, 2) N [N]
    adhesion_fraction: np.ndarray  # (n, 2) [-]
    axle_torque: np.ndarray  # (n,) servo torque on the axle [N m] about +y
    roller_torque: np.ndarray  # (n, n_drives) motor torques [N m] (no columns without drives)
    status: str  # "completed" or "sliding"
    message: str
    f11: float  # Kalker f11 of this support's nominal patch [N]
    mu_n: float  # mu N of one wheel at the static load [N]
    extra: dict[str, float] = field(default_factory=dict)

    @property
    def adhesion_limit(self) -> np.ndarray:
        """(2,) the largest |Tx| per wheel reached on the curve [N]."""
        if self.creep_force.size == 0:
            return np.zeros(2)
        return np.abs(self.creep_force).max(axis=0)

    def small_creepage_slope(self, limit: float = 2e-4) -> float:
        """-dTx/dvx [N] from a least-squares line through the points with |vx| <= ``limit``
        (both wheels); f11 in the linear theory."""
        vx, tx = self.creepage.ravel(), self.creep_force.ravel()
        keep = np.abs(vx) <= limit
        if keep.sum() < 2:
            raise ScenarioError(
                f"traction: fewer than 2 points with |creepage| <= {limit:g}; add small "
                "creepages to --creepages"
            )
        return float(-np.polyfit(vx[keep], tx[keep], 1)[0])

    def law_curve(self, params: Params, creep_model: str | None = None) -> np.ndarray:
        """(n, 2) the creep law's own Tx [N] at the measured vx, the nominal patch and static
        load, vy = 0 and the nominal spin (+- gamma0 (1/r0 + 1/r_r), right wheel positive)."""
        patch, _ = nominal_contact(params)
        m = params.material
        law = make_creep_model(creep_model or self.creep_model, m.youngs_modulus, m.poisson_ratio)
        spin = nominal_spin(params)
        out = np.zeros_like(self.creepage)
        for i, row in enumerate(self.creepage):
            for side, sign in ((0, 1.0), (1, -1.0)):
                out[i, side] = law.forces(
                    patch.a,
                    patch.b,
                    params.normal_load_per_wheel,
                    m.friction_coefficient,
                    float(row[side]),
                    0.0,
                    sign * spin,
                ).tx
        return out

    def to_json(self) -> dict[str, object]:
        """The curve as JSON-ready values (SI; forces on the wheel)."""
        return {
            "support": self.support,
            "drive": self.drive,
            "creep_model": self.creep_model,
            "speed": self.speed,
            "status": self.status,
            "message": self.message,
            "creepage_targets": self.targets.tolist(),
            "wheels": {
                name: {
                    "creepage": self.creepage[:, j].tolist(),
                    "creep_force": self.creep_force[:, j].tolist(),
                    "normal_force": self.normal_force[:, j].tolist(),
                    "adhesion_limit": float(self.adhesion_limit[j]),
                }
                for j, name in ((0, "right"), (1, "left"))
            },
            "adhesion_limit": float(self.adhesion_limit.max()),
            "mu_n": self.mu_n,
            "f11": self.f11,
            "axle_torque": self.axle_torque.tolist(),
            "roller_torque": self.roller_torque.tolist(),
        }


def parse_creepages(text: str) -> np.ndarray:
    """``LO:HI:STEP`` (inclusive of HI within STEP/2) -> the creepage set points [-]."""
    parts = text.split(":")
    try:
        lo, hi, step = (float(x) for x in parts)
    except ValueError:
        raise ScenarioError(
            f"--creepages {text!r} must be LO:HI:STEP (numbers), e.g. -0.01:0.01:0.001"
        ) from None
    if not (np.isfinite([lo, hi, step]).all() and step > 0.0 and hi >= lo):
        raise ScenarioError(
            f"--creepages {text!r}: need STEP > 0 and HI >= LO (finite), e.g. -0.01:0.01:0.001"
        )
    if abs(lo) >= 1.0 or abs(hi) >= 1.0:
        raise ScenarioError(f"--creepages {text!r}: creepages must lie in (-1, 1)")
    n = int(np.floor((hi - lo) / step + 0.5)) + 1
    if n > 2000:
        raise ScenarioError(f"--creepages {text!r} gives {n} steps; use at most 2000")
    return lo + step * np.arange(n)


def _servo(model: mujoco.MjModel) -> None:
    """Turn the axle motor (actuator 0) into the velocity servo of the module docstring and
    hold the axle longitudinally (``AXLE_HOLD`` armature on the longitudinal slide)."""
    model.dof_armature[Dof.LONGITUDINAL] = AXLE_HOLD
    model.actuator_gainprm[0, 0] = SERVO_GAIN
    model.actuator_biastype[0] = mujoco.mjtBias.mjBIAS_AFFINE
    model.actuator_biasprm[0, :3] = [0.0, 0.0, -SERVO_GAIN]


def _beyond_friction(rec: np.ndarray, mu: float, xi: float) -> str | None:
    """For records ``rec`` ((2, N_WHEEL_OUTPUTS)) of the linear law at the set point ``xi``:
    the sliding message of a loaded wheel with |Tx| > mu N, else None."""
    for side, name in ((0, "right"), (1, "left")):
        n, tx = float(rec[side, WheelOut.N]), float(rec[side, WheelOut.TX])
        if n > 0.0 and abs(tx) > mu * n:
            return (
                f"the {name} wheel slides at creepage {xi:g}: the linear law asks |Tx| = "
                f"{abs(tx):.4g} N, beyond mu N = {mu * n:.4g} N (it has no friction limit; "
                "that step is left out: use a saturating law, e.g. --creep-model saturated, "
                "for the curve past the adhesion limit)"
            )
    return None


def traction_curve(
    params: Params,
    creepages: Sequence[float] | np.ndarray,
    speed: float = 30.0,
    creep_model: str | CreepModel = "linear",
    settle: float | None = None,
) -> TractionCurve:
    """The creep curve of ``params`` on its support (module docstring): one quasi-static step
    per creepage in ``creepages``, ``settle`` [s] each: the braking branch from 0 up, then the
    traction branch from 0 down, each stopped at its first sliding step; sorted by creepage.
    Default settle: ``default_settle`` (0.3 s on track and the ideal rig; on a driven rig six
    time constants of its slowest roller-speed root, with the creep damping)."""
    xs = np.asarray(list(creepages), dtype=float)
    if xs.size == 0:
        raise ScenarioError("traction: no creepage steps given")
    sim = Simulation(params, speed=speed, creep_model=creep_model, flange=False, axle_motor=True)
    model, data = sim.model, sim.data
    _servo(model)
    if settle is None:
        settle = default_settle(params, speed) if sim.rig is not None else RIGID_SETTLE
    n_steps = max(1, round(settle / sim.dt))
    r0 = params.wheelset.rolling_radius
    sim.reset()
    # free rolling first: the sunk wheel's effective rolling radius r_e (vx = 0 at V / r_e)
    data.ctrl[0] = speed / r0
    sim.step(n_steps)
    vx0 = float(np.mean(np.array(sim.wheel_records)[:, WheelOut.VX]))
    r_e = (1.0 - vx0) * r0
    n_drives = sim.rig.layout.n_drives if sim.rig is not None else 0
    slid = False
    rows: list[np.ndarray] = []
    axle: list[float] = []
    rollers: list[np.ndarray] = []
    status, message = "completed", "completed"
    traction = sorted((x for x in xs if x < 0.0), reverse=True)  # from 0 toward LO
    braking = sorted(x for x in xs if x >= 0.0)  # from 0 toward HI
    done: list[float] = []
    for xi in [*braking, None, *traction]:
        if xi is None:  # the traction branch starts again from free rolling
            slid = False
            continue
        if done and status == "sliding" and slid:
            continue  # the rest of a branch that slid
        data.ctrl[0] = (1.0 - xi) * speed / r_e
        sim.step(n_steps)
        rec = np.array(sim.wheel_records)
        rows.append(rec)
        axle.append(float(data.actuator_force[0]))
        rollers.append(np.array(drive_torques(data, 2, n_drives)))
        done.append(float(xi))
        loaded = rec[:, WheelOut.N] > 0.0
        over = _beyond_friction(rec, params.material.friction_coefficient, float(xi))
        if sim.creep_model is CreepModel.LINEAR and over is not None:
            status, message, slid = "sliding", over, True
            rows.pop(), axle.pop(), rollers.pop(), done.pop()
        elif sim.creep_model is not CreepModel.LINEAR and np.any(
            loaded & (rec[:, WheelOut.ADHESION] < SLIDING_ADHESION)
        ):
            status = "sliding"
            message = (
                f"gross sliding at creepage {xi:g}: no adhesion left in the patch "
                f"(|Tx| = {np.abs(rec[:, WheelOut.TX]).max():.4g} N, mu N = "
                f"{params.material.friction_coefficient * params.normal_load_per_wheel:.4g} N)"
            )
            slid = True
    order = np.argsort(done)
    rows, axle = [rows[i] for i in order], [axle[i] for i in order]
    rollers = [rollers[i] for i in order]
    rec_all = np.array(rows).reshape(len(rows), 2, -1)
    _, coeffs = nominal_contact(params)
    return TractionCurve(
        support=params.support.kind.value,
        drive=params.rig_or_ideal.drive.value,
        creep_model=sim.creep_model.value,
        speed=float(speed),
        targets=np.array(done)[order],
        creepage=rec_all[:, :, WheelOut.VX],
        creep_force=rec_all[:, :, WheelOut.TX],
        normal_force=rec_all[:, :, WheelOut.N],
        adhesion_fraction=rec_all[:, :, WheelOut.ADHESION],
        axle_torque=np.array(axle),
        roller_torque=np.array(rollers).reshape(len(rows), n_drives),
        status=status,
        message=message,
        f11=float(coeffs.f11),
        mu_n=float(params.material.friction_coefficient * params.normal_load_per_wheel),
    )


__all__ = [
    "SERVO_GAIN",
    "TractionCurve",
    "default_settle",
    "parse_creepages",
    "roller_loop_roots",
    "traction_curve",
]
