"""The backend API: ``Simulation(params, speed=...).run(duration)`` -> ``Result``.

The wheelset moves in the inertial track frame (x forward, y left, z up; docs/ARCHITECTURE.md):
it spins at V/r0 and the support under it moves (rails translate at -V, rollers turn at
-V/r_r about their axis). MuJoCo integrates the rigid wheelset with its primary suspension
(joint springs, ``wheelset_mj.models.builder``); every wheel-support force comes from
``wheelset_mj.sim.contact_callback``, which adds the elastic Hertz normal force, the creep forces
and
the spin moment of each wheel to ``qfrc_passive``. Those forces are explicit in every MuJoCo
integrator, so the time step is bounded (``wheelset_mj.sim.timestep``).

A run stops early with a status that says why and keeps every sample up to then:
``diverged`` (non-finite or runaway state: pose rates beyond 100 m/s or rad/s, the wheelset
more than 1 cm off its vertical position or rolled more than 0.1 rad, or a MuJoCo instability
warning such as mjWARN_BADQACC, after which MuJoCo resets the state: ``limits.check_warnings``),
``derailed`` (|v| or |u| beyond ``flange.derailment_displacement``), ``interrupted`` (SIGINT
(Ctrl-C), SIGTERM or SIGHUP, or ``stop()`` from a hook; ``stop_signal`` names the signal),
``failed`` (an observer could not write its output: ``wheelset_mj.sim.observers``).

Memory: a run keeps every sample (``BYTES_PER_SAMPLE`` = 680 bytes per kept sample at the peak,
``wheelset_mj.sim.ring``) up to ``MEMORY_BUDGET``; ``run(..., keep_samples=False)`` keeps only a
ring of the last ``RING_SAMPLES`` samples (for the checks, the observers and the Result), so a
run whose observers stream its outputs (CSV, .rrd) needs the same memory however long it is.

A speed that changes during a run (the ramp-down method of
``wheelset_mj.analysis.hunting.bifurcation``):
``run(..., speed_profile=V_of_t)``. Before each kept sample's steps the speed V(t) [m/s] is set
(zero-order hold over one sample interval): the contact kernel's speed (creepage normalisation
and the support's surface velocity, ``forces.ContactParam.SPEED``) and the wheelset's spin, which
gets the jump ``(V_new - V_old) / r0`` so that its nominal rolling follows the support (as if
the vehicle's traction/brakes kept the mean rolling matched: no braking creepage appears).
The inertial force of the decelerating vehicle frame on the wheelset (``-m dV/dt`` along x)
is neglected. Each new lowest speed is checked against the time step's stability limit.

On track the speed may instead follow the vehicle's longitudinal dynamics:
``Simulation(..., vehicle_mass=M)`` [kg per axle] integrates ``M dV/dt = sum F_x`` (the
wheels' longitudinal contact forces) after every MuJoCo step, the spin left to its own
dynamics (``wheelset_mj.sim.longitudinal``).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, Protocol, TypeVar

import mujoco
import numpy as np

from contact_plugin import (
    POLACH_DRY,
    BlockHeader,
    ContactInputError,
    ContactParam,
    ContactSetup,
    CreepModel,
    GeometryModel,
    PairSlot,
    PolachParameters,
    ProfileContactSetup,
    SupportKind,
    UserLaw,
    WheelOut,
    build_contact_setup,
    constrained_pose,
    declare_pairs,
    install_native,
    pair_block,
    pair_contact,
    pair_records,
    reference_passive,
    user_law,
    wheelset_pairs,
    with_law,
)
from wheelset_mj.config.params import Params
from wheelset_mj.config.run import RunConfig
from wheelset_mj.dofs import Dof
from wheelset_mj.errors import NumericalError, ParameterError, ScenarioError, parse_choice
from wheelset_mj.models.builder import (
    ROLLER_BODY,
    WHEELSET_BODY,
    BuiltModel,
    build_spec,
    roller_quaternion,
)
from wheelset_mj.models.rig import AXLE_MOTOR, DrivenRig, build_scene, is_driven
from wheelset_mj.sim import signals
from wheelset_mj.sim.contact_callback import ContactCallback, installed
from wheelset_mj.sim.law_faults import raised_message, watch_law
from wheelset_mj.sim.limits import (
    WarningWatch,
    check_state,
    check_warnings,
    install_warning_handler,
)
from wheelset_mj.sim.longitudinal import VehicleDynamics, check_vehicle_mass
from wheelset_mj.sim.observers import ObserverSet
from wheelset_mj.sim.profile_contact import ProfileContact, build_profile_contact, initial_pose
from wheelset_mj.sim.result import POSE_SERIES, WHEEL_SERIES, Result, RunStatus
from wheelset_mj.sim.ring import BYTES_PER_SAMPLE, RING_SAMPLES, RingArray, RingBuffers
from wheelset_mj.sim.samples import SampleBuffers
from wheelset_mj.sim.sliding import check_sliding
from wheelset_mj.sim.timestep import (
    Integrator,
    StepLimit,
    stable_time_step,
    vehicle_time_step,
)
from wheelset_mj.sim.vehicle_run import VehicleRun, leading_pose_series
from wheelset_mj.sim.vehicle_series import VehicleLayout, VehicleSamples, bytes_per_sample
from wheelset_mj.track.irregularity import TrackIrregularity
from wheelset_mj.track.roundness import OutOfRoundness, RoundnessExcitation
from wheelset_mj.track.superposed import SuperposedExcitation
from wheelset_mj.track.support import PairMotion, RailExcitation, moved_pairs, retime
from wheelset_mj.vehicles.build import build_vehicle
from wheelset_mj.vehicles.data import VehicleData, load_vehicle
from wheelset_mj.vehicles.user_model import UserModel, build_user_model

MEMORY_BUDGET = 2**30  # [B] kept samples of one run (keep_samples=True): 1 GiB, ~1.58 M samples
MAX_SPEED = 300.0  # [m/s] the wheel-on-rail record is 157 m/s (TGV, 2007); 1e6 m/s diverged
MAX_STEPS = 10**9  # steps of one run: about 9 h of wall time at the ~3e4 steps/s of a CLI run
_T = TypeVar("_T")


class RunObserver(Protocol):
    """Watches a run: ``start`` before the first sample, ``sample`` after every kept sample
    (index 0 is the initial state; read ``sim.samples`` at indices up to ``index``: in a
    streaming run only the last ``RING_SAMPLES`` are there), ``finish`` once with the Result, on
    every exit (completed, diverged, derailed, interrupted, failed), so it can flush and close
    (the run's last sample index is ``result.metadata["kept_samples"] - 1``). An ``OSError``
    from an observer stops the run as "failed" (``wheelset_mj.sim.observers``)."""

    def start(self, sim: Simulation) -> None: ...

    def sample(self, sim: Simulation, index: int) -> None: ...

    def finish(self, sim: Simulation, result: Result) -> None: ...


def _one_at_a_time(what: str) -> Callable[[Callable[..., _T]], Callable[..., _T]]:
    """Hold the simulation for one call of the decorated method (``run``, ``step``): a second
    one from another thread meanwhile would interleave on the same ``MjData`` and give wrong
    results without a word, so it is refused in one line."""

    def decorate(method: Callable[..., _T]) -> Callable[..., _T]:
        @functools.wraps(method)
        def held(self: Simulation, *args: Any, **kwargs: Any) -> _T:
            if not self._busy.acquire(blocking=False):
                raise ScenarioError(
                    f"{what}: this Simulation is already running in another thread; give each "
                    "thread its own Simulation (they share nothing)"
                )
            try:
                return method(self, *args, **kwargs)
            finally:
                self._busy.release()

        return held

    return decorate


class Simulation:
    """A wheelset on ``params.support.kind`` at speed ``speed`` [m/s].

    ``creep_model``: "linear" (Kalker, the default), "fastsim", "fastrip" (FaStrip,
    ``contact_plugin.mechanics.fastrip``), "saturated", "vermeulen-johnson", "polach"
    (with the parameter set ``polach``, default Polach's dry set; its mu0 is the material's
    friction coefficient) or "table" (the shipped exact-solver table,
    ``models/tables/creep_table.npz``); ``creep_law``: a user-supplied law (a numba cfunc of
    ``contact_plugin.component.user_law.USER_LAW_SIGNATURE``) in place of ``creep_model``
    (the two together are refused); ``kinematics``: "exact"
    (exact contact search and creepages) or "paper" (the paper's closed forms); ``dt``: the
    time step [s], default a safe fraction of the stable limit, refused above that limit;
    ``flange``: flange contact on or off; ``fastsim_grid``: FASTSIM's and FaStrip's elements (x, y);
    ``compiled=False``: the plain-Python reference callback instead of the native component
    (``contact_plugin.component.native``; for a vehicle of several bodies contact_plugin's
    independent reference of the kernel, ``reference_passive``); ``axle_motor``: a motor on
    every wheelset's axle (``axle_motors``: their actuator ids); ``frame_speed`` [m/s]: speed of the
    simulation frame relative to the track frame, for the Galilean check only (with it, the
    rails stand still and the wheelset starts at +frame_speed; use without suspension);
    ``profiles``: real profiles to run instead of the set's ``[profiles]`` (for example the
    dicone written as profiles, ``contact_plugin.geometry.profiles.dicone``); with either, the
    wheelset's pairs are profile pairs (``wheelset_mj.sim.profile_contact``, no flange spring).
    ``vehicle_mass`` [kg] per axle (track only): the speed follows the vehicle's longitudinal
    dynamics ``M dV/dt = sum F_x`` every step (``wheelset_mj.sim.longitudinal``; a vehicle of
    several wheelsets: M = vehicle_mass x wheelsets, F_x over all its wheels); None (the
    default): V prescribed.
    ``vehicle``: a vehicle (``wheelset_mj.vehicles.data.VehicleData``, a shipped name
    "wheelset", "bogie", "car", a vehicle file, or a user's own MuJoCo model naming its
    wheelset bodies, ``wheelset_mj.vehicles.user_model.user_model``) whose wheelsets all use
    ``params``'s wheel,
    support and contact data; default (and "wheelset"): the single wheelset of ``params``.
    A vehicle of several bodies runs through the same loop, with named series per body and
    per wheel (``Result.bodies``, ``Result.wheel_labels``; ``wheelset_mj.sim.vehicle_run``);
    ``check_rollers=False`` lets its ideal roller pairs overlap (the limit r_r -> infinity).
    ``integrator``: MuJoCo's integrator (``timestep.Integrator``): "implicitfast" (the default)
    or "euler" are first order in dt for the contact forces, which they treat explicitly (a
    growth rate near the critical speed is biased by O(dt)); "rk4" is fourth order at four
    contact evaluations per step; the time-step guard scales with each one's stability region.
    ``irregularity``: a track irregularity (``wheelset_mj.track``) that moves every wheel's
    rail (on track) or roller pair (on a rig, which plays it back: alignment, level and cross
    level, no gauge) under it, at its distance ``irregularity_start + V t + x`` [m]
    (``wheelset_mj.track.support``); it must cover the run, and no rail may move more than the
    flange clearance laterally (nor a roller more than its radius). ``roundness``: out-of-round
    rollers or wheels (``wheelset_mj.track.roundness``: radius harmonics, a measured profile, a
    wheel flat); with ``irregularity`` the two superpose (``wheelset_mj.track.superposed``).
    ``support_motion``: a ``wheelset_mj.track.support.PairMotion`` of the caller's (a curve's
    track under each wheelset, ``wheelset_mj.sim.curve.curve_motion``); not together with
    ``roundness``, nor with ``irregularity`` unless it is a curve's (``CurveMotion``, whose
    channels add to the rails').
    """

    @signals.deferring  # a stop signal while it builds and compiles ends it, then it is raised
    def __init__(
        self,
        params: Params,
        speed: float,
        creep_model: str | CreepModel | None = None,
        kinematics: str | GeometryModel = "exact",
        dt: float | None = None,
        flange: bool = True,
        fastsim_grid: tuple[int, int] = (20, 20),
        compiled: bool = True,
        frame_speed: float = 0.0,
        axle_motor: bool = False,
        profiles: ProfileContactSetup | None = None,
        polach: PolachParameters = POLACH_DRY,
        creep_law: object | None = None,
        vehicle_mass: float | None = None,
        vehicle: VehicleData | UserModel | str | None = None,
        check_rollers: bool = True,
        integrator: Integrator | str = Integrator.IMPLICITFAST,
        irregularity: TrackIrregularity | None = None,
        irregularity_start: float = 0.0,
        roundness: OutOfRoundness | None = None,
        support_motion: PairMotion | None = None,
    ) -> None:
        if not (isinstance(speed, int | float) and math.isfinite(speed) and speed > 0.0):
            raise ScenarioError(f"speed must be a finite number > 0 [m/s], got {speed!r}")
        if speed > MAX_SPEED:
            raise ScenarioError(
                f"speed = {speed:g} m/s is above {MAX_SPEED:g} m/s (the wheel-on-rail record is "
                "157 m/s); lower the speed"
            )
        self.params = params
        self.speed = float(speed)
        self.vehicle_data = _vehicle(vehicle)  # None: the single wheelset's scene
        if self.vehicle_data is not None and frame_speed != 0.0:
            raise ScenarioError(
                "a vehicle of several bodies does not run frame_speed (the Galilean check) "
                "yet; run the single wheelset for it (vehicle 'wheelset')"
            )
        mass = check_vehicle_mass(vehicle_mass, params)  # longitudinal dynamics, or None
        if creep_model is not None and creep_law is not None:
            raise ScenarioError(
                "creep_model and creep_law were both given: a run has one creep law; pass "
                "creep_law alone (a user law) or creep_model alone (a built-in law)"
            )
        self.creep_model = parse_choice(
            CreepModel, "linear" if creep_model is None else creep_model, "creep_model",
            ScenarioError,
        )  # fmt: skip
        law = _user_law(creep_law)
        self.kinematics = parse_choice(GeometryModel, kinematics, "kinematics", ScenarioError)
        # real profiles ([profiles]): profile pairs, no flange spring (sim.profile_contact)
        self.profile: ProfileContact | None = None
        with_profiles = params.profiles is not None or profiles is not None
        if with_profiles and self.vehicle_data is None:
            _check_profile_options(compiled)
            flange = False
        self.integrator = parse_choice(Integrator, integrator, "integrator", ScenarioError)
        self.excitation = _excitation(params, self.speed, irregularity, irregularity_start)
        self.roundness = _roundness(params, self.speed, roundness)
        if not compiled and (irregularity is not None or roundness is not None):
            raise ScenarioError(
                "irregularity and roundness move the supports in the native component; run "
                "them with compiled=True (the Python reference callback keeps them still)"
            )
        motion: PairMotion | None = None
        if self.excitation is not None and self.roundness is not None:
            motion = SuperposedExcitation(self.excitation, self.roundness).moved
        elif self.excitation is not None:
            motion = self.excitation.moved
        elif self.roundness is not None:
            motion = self.roundness.moved
        self.support_motion = support_motion  # a curve's (wheelset_mj.sim.curve), or None
        if support_motion is not None:
            over = getattr(support_motion, "over", None)  # a curve laid over the rails
            if self.excitation is not None and over is not None:
                motion = over(self.excitation)
            elif motion is not None:
                raise ScenarioError(
                    "support_motion with irregularity or roundness: one support table per "
                    "wheel; run them one at a time (a curve's motion and an irregularity add)"
                )
            else:
                motion = support_motion
        self._dt_asked = dt  # None: the default step at each speed (``restart_at``)
        self._fixed_motion = mass is not None or motion is not None  # speed-bound: no restart_at
        self.step_limit = stable_time_step(params, self.speed, flange, self.integrator)
        if dt is None:
            self.dt = self.step_limit.default
        else:
            self.dt = self.step_limit.check(float(dt))
        self._grid, self._polach = fastsim_grid, polach
        self._table = _creep_table() if self.creep_model is CreepModel.TABLE else None
        try:
            self.setup: ContactSetup = build_contact_setup(
                params,
                self.speed,
                self.creep_model,
                self.kinematics,
                flange,
                fastsim_grid,
                frame_speed=frame_speed,
                polach=polach,
                table=self._table,
                user_law=law,
            )
        except ContactInputError as exc:
            raise ScenarioError(str(exc)) from None
        if with_profiles:
            pc = build_profile_contact(
                params, self.speed, CreepModel.LINEAR, fastsim_grid, frame_speed, profiles
            )  # the law's settings and data from self.setup (with_law)
            self.setup = with_law(pc.contact_setup, self.setup)
            self.profile = dataclasses.replace(pc, contact_setup=self.setup)
        self.frame_speed = float(frame_speed)
        self.compiled = compiled
        self.vehicle: VehicleDynamics | None = None
        if mass is not None:  # M per axle [kg]; a vehicle's total below, with its wheelsets
            self.vehicle = VehicleDynamics(mass, self.speed, self.dt)
        install_warning_handler()  # MuJoCo's warnings: no MUJOCO_LOG.TXT (limits.py)
        # A driven [rig] or an axle motor: wheelset_mj.models.rig (rollers on hinges, motor
        # actuator "axle_motor", ctrl = axle torque [N m]); otherwise today's scene unchanged.
        self.rig: DrivenRig | None = None
        self._check_sliding = axle_motor or is_driven(params)  # sim.sliding: status "sliding"
        self.fleet: VehicleRun | None = None  # a vehicle of several bodies
        if self.vehicle_data is not None:
            self.fleet = self._build_vehicle(
                self.vehicle_data, check_rollers, profiles, axle_motor, motion
            )
            self.step_limit = self._step_limit_at(self.speed)  # the whole model's
            self.dt = self.step_limit.default if dt is None else self.step_limit.check(float(dt))
            self.fleet.built.model.opt.timestep = self.dt
            if mass is not None:  # the whole translating mass: M per axle x axles (eq 1)
                n_axles = len(self.fleet.built.wheelsets)
                self.vehicle = VehicleDynamics(mass * n_axles, self.speed, self.dt)
            rig_layout = self.fleet.built.rig
            if rig_layout is not None:
                self.rig = DrivenRig(self.fleet.built.model, rig_layout, self.fleet.n_pairs)
            self.built = BuiltModel(
                model=self.fleet.built.model, spec=self.fleet.built.spec,
                wheelset_body=self.fleet.built.wheelsets[0].body, roller_mocap=-1,
            )  # fmt: skip
        elif axle_motor or is_driven(params):
            table = None if self.profile is None else self.profile.table
            self.built, layout = build_scene(
                params, self.dt, self.setup, self.speed, axle_motor, profile=table, motion=motion
            )
            self.rig = None if layout is None else DrivenRig(self.built.model, layout)
        else:
            profile = None if self.profile is None else self.profile.table
            self.built = _build_with_pairs(params, self.dt, self.setup, profile, motion)
        self.model = self.built.model
        self.model.opt.integrator = self.integrator.mujoco
        self.data = mujoco.MjData(self.model)
        self._warnings = WarningWatch(self.data)  # its instability counters, read per sample
        self._fleet_records = (  # a vehicle's contact records: a live view of data.userdata
            None if self.fleet is None else self.fleet.records_of(self.data.userdata)
        )
        self.n_pairs = 2 if self.fleet is None else self.fleet.n_pairs
        self._pair_contacts = [pair_contact(self.model, k) for k in range(self.n_pairs)]
        self._pair_records = (  # the single wheelset's records: a live view found once
            pair_records(self.data, self.n_pairs) if compiled and self.fleet is None else None
        )
        self.callback = ContactCallback(self.setup)
        if compiled:
            install_native()
        self._busy = threading.Lock()  # one run or step at a time (``_one_at_a_time``)
        self._stop_requested = False
        self._stop_reason = ""
        self.stop_signal: int | None = None  # the signal that stopped the last run, if any
        self.samples: SampleBuffers | RingBuffers | VehicleSamples = self._buffers(1, 0)
        self.current_speed = self.speed  # V [m/s] in use now (differs only with a speed_profile)
        self._travel_offset = 0.0  # support travel minus current_speed * t [m] (roller drawing)
        self._checked_speed = self.speed  # lowest speed whose step limit dt has passed [m/s]
        self.reset()

    def _build_vehicle(
        self,
        vehicle: VehicleData | UserModel,
        check_rollers: bool,
        profiles: ProfileContactSetup | None,
        axle_motor: bool,
        motion: PairMotion | None = None,
    ) -> VehicleRun:
        """Compile ``vehicle`` with this simulation's contact settings on every wheelset (its
        dicone pairs, or its profile pairs with its own static sink)."""
        base = self.setup
        flange = bool(base.contact[ContactParam.FLANGE_ON] != 0.0)
        contacts: dict[int, ProfileContact] = {}

        def setup_for(p: Params) -> tuple[ContactSetup, np.ndarray | None]:
            law = base
            if p is not self.params:
                law = build_contact_setup(
                    p, self.speed, self.creep_model, self.kinematics, flange, self._grid,
                    polach=self._polach, table=self._table, user_law=base.user_law,
                )  # fmt: skip
            if self.profile is None:
                return law, None
            if p is self.params:
                pc = self.profile
            else:
                raw = build_profile_contact(
                    p, self.speed, CreepModel.LINEAR, self._grid, 0.0, profiles
                )
                pc = dataclasses.replace(raw, contact_setup=with_law(raw.contact_setup, law))
            contacts[id(p)] = pc
            return pc.contact_setup, pc.table

        try:
            if isinstance(vehicle, UserModel):
                built = build_user_model(
                    vehicle, self.params, self.dt, setup_for, check_rollers, axle_motor, motion
                )
            else:
                built = build_vehicle(
                    vehicle, self.params, self.dt, setup_for, self.speed, check_rollers,
                    axle_motor, motion,
                )  # fmt: skip
        except ContactInputError as exc:
            raise ScenarioError(str(exc)) from None
        by_name = {w.name: contacts[id(w.params)] for w in built.wheelsets if contacts}
        return VehicleRun(built, self.kinematics, by_name)

    def _buffers(self, n: int, ring: int) -> SampleBuffers | RingBuffers | VehicleSamples:
        """Sample buffers for ``n`` kept samples (``ring`` > 0: a ring of that many)."""
        if self.fleet is not None:
            return VehicleSamples(self.fleet.layout, n, ring)
        return RingBuffers(ring) if ring else SampleBuffers(n)

    @property
    def bytes_per_sample(self) -> int:
        """Peak memory of one kept sample [B] (``sim.ring``, ``sim.vehicle_series``)."""
        return BYTES_PER_SAMPLE if self.fleet is None else bytes_per_sample(self.fleet.layout)

    @property
    def series_layout(self) -> VehicleLayout | None:
        """The column names of a vehicle's series (None: the single wheelset's columns)."""
        return None if self.fleet is None else self.fleet.layout

    @property
    def axle_motors(self) -> tuple[int, ...]:
        """The actuator id of each wheelset's axle motor (``Simulation(axle_motor=True)``;
        ``data.ctrl[id]`` = its torque [N m] about +y, positive driving forward), front first;
        empty without motors."""
        if self.fleet is not None:
            return self.fleet.built.axle_motors
        motor = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, AXLE_MOTOR)
        return () if motor < 0 else (motor,)

    @property
    def vehicle_name(self) -> str:
        """The vehicle's name ("wheelset" for the single wheelset)."""
        return "wheelset" if self.vehicle_data is None else self.vehicle_data.name

    @classmethod
    def from_config(cls, params: Params, config: RunConfig, **options: Any) -> Simulation:
        """The simulation of ``config`` (``wheelset_mj.config.run``) on ``params``; ``options``:
        further constructor arguments (``vehicle``, ``axle_motor``, ...)."""
        return cls(
            params,
            config.speed,
            creep_model=config.creep_model,
            kinematics=config.kinematics,
            dt=config.dt,
            flange=config.flange,
            fastsim_grid=config.fastsim_grid,
            integrator=config.integrator,
            **options,
        )

    def run_config(self, config: RunConfig, **options: Any) -> Result:
        """``run`` with the duration, initial pose and sampling of ``config``; ``options`` as
        ``run``'s (observers, progress, speed_profile, ...)."""
        return self.run(
            config.duration,
            initial_lateral=config.initial_lateral,
            initial_yaw=config.initial_yaw,
            sample_rate=config.sample_rate,
            **options,
        )

    def reset(self, initial_lateral: float = 0.0, initial_yaw: float = 0.0) -> None:
        """Rolling at V from the disturbed pose (v0, psi0) on the rigid-contact constraint
        manifold (w and phi from ``geometry.constrained_pose``, so that neither wheel starts
        out of contact or deep in it), sunk by the static Hertz approach."""
        from wheelset_mj.config.scenario import MAX_INITIAL_LATERAL, MAX_INITIAL_YAW

        for name, value, limit in (
            ("initial_lateral", initial_lateral, MAX_INITIAL_LATERAL),
            ("initial_yaw", initial_yaw, MAX_INITIAL_YAW),
        ):
            if not (math.isfinite(value) and abs(value) <= limit):
                raise ScenarioError(f"{name} = {value!r} must be finite with |{name}| <= {limit:g}")
        d = self.data
        inputs = (d.ctrl.copy(), d.qfrc_applied.copy(), d.xfrc_applied.copy())
        mujoco.mj_resetData(self.model, d)
        d.ctrl[:], d.qfrc_applied[:], d.xfrc_applied[:] = inputs
        self._write_speed(self.speed)
        self.current_speed = self.speed
        self._travel_offset = 0.0
        if self.fleet is not None:
            self.fleet.reset(d, self.speed, initial_lateral, initial_yaw)
            if self.rig is not None:
                self.rig.reset(d, self.params, self.speed)
            if self.vehicle is not None:
                self.vehicle.reset(self.speed)
            self._evaluate_watched()
            return
        if self.profile is not None:  # on the profile manifold, sunk under the axle load
            sunk, roll = initial_pose(self.profile, self.params, initial_lateral, initial_yaw)
        else:
            vertical, roll = constrained_pose(
                self.setup.geometry, initial_lateral, initial_yaw, 0.0, self.kinematics.code
            )
            sunk = vertical + self.setup.static_vertical
        d.qpos[Dof.VERTICAL] = sunk
        d.qpos[Dof.ROLL] = roll
        d.qpos[Dof.LATERAL] = initial_lateral
        d.qpos[Dof.YAW] = initial_yaw
        d.qvel[Dof.SPIN] = self.speed / self.params.wheelset.rolling_radius
        d.qvel[Dof.LONGITUDINAL] = self.frame_speed
        d.xfrc_applied[self.built.wheelset_body, 2] = -self.params.load.extra_axle_load
        if self.rig is not None:
            self.rig.reset(d, self.params, self.speed)
        if self.vehicle is not None:
            self.vehicle.reset(self.speed)
        self.callback.reset()
        self._evaluate_watched()

    def _evaluate_watched(self) -> None:
        """``_evaluate`` with the contact active, a user law's exceptions kept for the next
        run (``reset_raised``) instead of printed."""
        law = None if self.setup.user_law is None else self.setup.user_law.name
        with self._contact_active(), watch_law(law) as raises:
            self._evaluate()
        self.reset_raised = None if raises is None else raises.pop()

    @property
    def law_name(self) -> str:
        """The creep law that runs: ``creep_model``'s name, or ``user:<function name>``."""
        law = self.setup.user_law
        return self.creep_model.value if law is None else f"user:{law.name}"

    def stop(self, reason: str = "stopped on request") -> None:
        """Ask a running ``run`` to stop after the current sample (status "interrupted")."""
        self._stop_reason = reason
        self._stop_requested = True

    @contextmanager
    def _sigint_stops_the_run(self) -> Iterator[None]:
        """SIGINT (Ctrl-C), SIGTERM and SIGHUP stop the run at the next sample (status
        "interrupted", ``stop_signal`` set) instead of raising inside MuJoCo's callback (where
        the exception would be lost) or killing the process with its files open; main thread
        only. The previous handlers are restored afterwards."""

        def handler(signum: int, _frame: object) -> None:
            signals.note(signum)
            signals.consume()  # the run's status reports it
            self._stop_for(signum)

        with signals.handling(signals.STOP_SIGNALS, handler):
            yield

    def _stop_for(self, signum: int) -> None:
        self.stop_signal = signum
        name = signal.Signals(signum).name
        self.stop(f"interrupted ({'Ctrl-C, ' if signum == signal.SIGINT else ''}{name})")

    @_one_at_a_time("run")
    def run(
        self,
        duration: float,
        initial_lateral: float = 0.0,
        initial_yaw: float = 0.0,
        sample_rate: float = 1000.0,
        observers: tuple[RunObserver, ...] = (),
        progress: Callable[[float], None] | None = None,
        speed_profile: Callable[[float], float] | None = None,
        keep_samples: bool = True,
    ) -> Result:
        """Simulate ``duration`` [s] from centred rolling plus (v0 [m], psi0 [rad]). One run
        or step at a time: another thread's call while this one runs raises ``ScenarioError``.

        Samples are kept at ``sample_rate`` [Hz] (rounded to whole steps). ``observers`` see
        every sample (``RunObserver``); ``progress(fraction)`` is called about 100 times.
        ``speed_profile(t)`` [m/s], t [s]: a speed that changes during the run (module
        docstring); the speed of each sample is in ``result.metadata["speed"]`` [m/s]. A speed
        below one at which ``dt`` is stable raises ``ScenarioError``. ``keep_samples=False``:
        streaming, only the last ``RING_SAMPLES`` samples are kept (the Result holds them; the
        observers write the rest); with ``True`` the kept samples must fit ``MEMORY_BUDGET``.
        A run that would take no step, or keep no sample after the first, is refused.
        With a ``vehicle_mass`` the speed of each sample is in ``result.metadata["speed"]`` and
        the impulse sum F_x dt since t = 0 in ``metadata["vehicle_impulse"]`` [N s]; a vehicle
        that slows below a speed at which ``dt`` is stable raises ``ScenarioError``.
        """
        if not (math.isfinite(duration) and duration > 0.0):
            raise ScenarioError(f"duration must be a finite number > 0 [s], got {duration!r}")
        for name, value in (("initial_lateral", initial_lateral), ("initial_yaw", initial_yaw)):
            if not math.isfinite(value):
                raise ScenarioError(f"{name} must be finite, got {value!r}")
        if not (math.isfinite(sample_rate) and sample_rate > 0.0):
            raise ScenarioError(f"sample_rate must be > 0 [Hz], got {sample_rate!r}")
        n_steps = round(duration / self.dt)
        if n_steps > MAX_STEPS:
            raise ScenarioError(
                f"duration / dt = {duration:g} s / {self.dt:g} s = {n_steps:.3g} steps, above "
                f"{MAX_STEPS:.0e} (about 9 h of wall time at ~3e4 steps/s); raise dt (the "
                f"default is {self.step_limit.default:g} s) or shorten the run"
            )
        if self.excitation is not None:
            self.excitation.check_reach(self._pair_x(), duration)
        if speed_profile is not None and self.vehicle is not None:
            raise ScenarioError(
                "speed_profile prescribes V(t) and vehicle_mass makes V follow the forces: "
                "give one of them"
            )
        if n_steps < 1:
            raise ScenarioError(
                f"duration = {duration:g} s is less than one time step (dt = {self.dt:g} s): "
                f"nothing would be simulated; use a duration >= {self.dt:g} s"
            )
        stride = max(1, round(1.0 / (sample_rate * self.dt)))
        if stride > n_steps:
            raise ScenarioError(
                f"sample_rate = {sample_rate:g} Hz keeps no sample after t = 0 in a "
                f"{duration:g} s run; use a sample_rate >= {1.0 / (n_steps * self.dt):.4g} Hz"
            )
        n_samples = n_steps // stride + 1
        per_sample = self.bytes_per_sample
        if keep_samples and n_samples * per_sample > MEMORY_BUDGET:
            raise ScenarioError(
                f"duration x sample_rate = {n_samples} kept samples need "
                f"{n_samples * per_sample / 2**30:.3g} GiB, above the "
                f"{MEMORY_BUDGET / 2**30:g} GiB budget ({per_sample} B per sample); lower "
                "duration or sample_rate, or stream the run (simulate --stream)"
            )
        self.reset(initial_lateral, initial_yaw)
        self._stop_requested = False
        self.stop_signal = None
        d = self.data
        self.samples = self._buffers(n_samples, 0 if keep_samples else RING_SAMPLES)
        speeds: np.ndarray | RingArray | None = None  # V [m/s] per sample, speed_profile only
        if speed_profile is not None:
            speeds = np.full(n_samples, self.speed) if keep_samples else RingArray(RING_SAMPLES)
            speeds[0] = self.speed
            self._set_speed(speed_profile(0.0))
            speeds[0] = self.current_speed
        impulses: np.ndarray | RingArray | None = None  # sum F_x dt [N s], vehicle_mass only
        if self.vehicle is not None:
            speeds = np.full(n_samples, self.speed) if keep_samples else RingArray(RING_SAMPLES)
            impulses = np.zeros(n_samples) if keep_samples else RingArray(RING_SAMPLES)
            speeds[0], impulses[0] = self.speed, 0.0
        self._record(0)
        received = signals.received()
        if signals.pending() and received is not None:  # landed before the run: stop at once
            signals.consume()
            self._stop_for(received)
        watchers = ObserverSet(observers)
        failure = watchers.call("start", self) or watchers.call("sample", self, 0)
        status, message, steps, kept = RunStatus.COMPLETED, "completed", 0, 1
        if failure is not None:
            status, message = RunStatus.FAILED, failure
        law = None if self.setup.user_law is None else self.setup.user_law.name
        raised = getattr(self, "reset_raised", None)
        if failure is None and raised is not None and law is not None:
            failure = raised_message(law, raised, float(d.time))
            status, message = RunStatus.FAILED, failure
        counts = self._warnings.counts()
        progress_every = max(1, (n_samples - 1) // 100)
        derail = self.params.flange.derailment_displacement
        start = time.perf_counter()
        try:
            with self._contact_active(), self._sigint_stops_the_run(), watch_law(law) as raises:
                for index in range(1, n_samples if failure is None else 1):
                    if speed_profile is not None and speeds is not None:
                        self._set_speed(speed_profile(float(d.time)))
                        speeds[index] = self.current_speed
                    t_start = float(d.time)
                    before = None if self.setup.user_law is None else self.state
                    self._advance(stride)
                    steps += stride
                    raised = None if raises is None else raises.pop()
                    if raised is not None and law is not None:
                        status, message = RunStatus.FAILED, raised_message(law, raised, d.time)
                        break
                    warned = check_warnings(d, counts, t_start, self._warnings.counts())
                    if warned is not None:  # MuJoCo reset the state: keep nothing of it
                        status, message = RunStatus.DIVERGED, warned
                        blamed = None if before is None else self._blame_user_law(before, stride)
                        if blamed is not None:  # the law broke, not the dynamics: as a raise
                            status, message = RunStatus.FAILED, blamed
                        break
                    self._evaluate()
                    if impulses is not None and speeds is not None and self.vehicle is not None:
                        speeds[index], impulses[index] = self.current_speed, self.vehicle.impulse
                        self._check_vehicle_speed()
                    self._record(index)
                    kept = index + 1
                    failure = watchers.call("sample", self, index)
                    if failure is not None:
                        status, message = RunStatus.FAILED, failure
                        break
                    verdict = (
                        check_state(d, self.frame_speed, derail)
                        if self.fleet is None
                        else self.fleet.check(d, derail)
                    )
                    if verdict is None and self._check_sliding:
                        labels = ("right", "left") if self.fleet is None else self.fleet.labels
                        verdict = check_sliding(self.wheel_records, float(d.time), labels)
                    if verdict is not None:
                        status, message = verdict
                        if status is RunStatus.DIVERGED and before is not None:
                            blamed = self._blame_user_law(before, stride)
                            if blamed is not None:
                                status, message = RunStatus.FAILED, blamed
                        break
                    if self._stop_requested:
                        status, message = RunStatus.INTERRUPTED, self._stop_reason
                        break
                    if progress is not None and index % progress_every == 0:
                        progress(index / (n_samples - 1))
        except KeyboardInterrupt:
            self._stop_for(signals.consume() or signal.SIGINT)
            status, message = RunStatus.INTERRUPTED, self._stop_reason
        wall = time.perf_counter() - start
        first = 0 if keep_samples else max(0, kept - RING_SAMPLES)
        result = self._result(first, kept, status, message, steps, wall)
        result.metadata["kept_samples"] = kept
        result.metadata["first_sample"] = first
        if self.rig is not None:  # roller_speed (n, 2) [rad/s], roller_torque (n, drives) [N m]
            result.metadata.update(self.rig.series(first, kept))
        if speeds is not None:
            result.metadata["speed"] = np.array(speeds[first:kept])
        if impulses is not None:
            result.metadata["vehicle_impulse"] = np.array(impulses[first:kept])
        failure = watchers.finish_all(self, result)
        if failure is not None and result.status is not RunStatus.FAILED:
            result.status, result.message = RunStatus.FAILED, failure
        return result

    def _advance(self, n: int) -> None:
        """``n`` MuJoCo steps; with a ``vehicle_mass`` each is followed by the speed update
        (``sim.longitudinal``, eq 2)."""
        if self.vehicle is None:
            mujoco.mj_step(self.model, self.data, n)
            return
        self.vehicle.advance(self.model, self.data, n, self._records, self._write_speed)
        self.current_speed = self.vehicle.speed

    def _records(self) -> np.ndarray:
        return self.wheel_records

    def _check_vehicle_speed(self) -> None:
        """A vehicle slowed by its brakes: V must stay > 0 and ``dt`` stable at V (checked
        at 2 % below each new low, so about every 2 % of speed lost)."""
        v = self.current_speed
        if not (math.isfinite(v) and v > 0.0):
            raise ScenarioError(
                f"the vehicle stopped (V = {v:.4g} m/s at t = {self.data.time:.6g} s); shorten "
                "the run or lower the brake torque"
            )
        if v < self._checked_speed:
            self._step_limit_at(0.98 * v).check(self.dt)
            self._checked_speed = 0.98 * v

    def _step_limit_at(self, speed: float) -> StepLimit:
        """The time step's stability limit at speed V [m/s]: the single wheelset's, or for a
        vehicle the whole model's (``timestep.vehicle_time_step``), as at construction."""
        flange = bool(self.setup.contact[ContactParam.FLANGE_ON] != 0.0)
        if self.fleet is None:
            return stable_time_step(self.params, speed, flange, self.integrator)
        built = self.fleet.built
        per_ws = list({id(w.params): w.params for w in built.wheelsets}.values())
        return vehicle_time_step(per_ws, speed, flange, built.model, self.integrator)

    def _set_speed(self, speed: float) -> None:
        """Switch to speed V [m/s] now: contact kernel, wheelset spin, support travel."""
        v = float(speed)
        if not (math.isfinite(v) and v > 0.0):
            raise ScenarioError(f"speed_profile must give a finite speed > 0 [m/s], got {speed!r}")
        if v < self._checked_speed:
            self._step_limit_at(v).check(self.dt)
            self._checked_speed = v
        old = self.current_speed
        if v == old:
            return
        self._travel_offset += (old - v) * self.data.time
        self.current_speed = v
        self._write_speed(v)
        if self.rig is not None:  # the roller loops follow -V/r_r; the rollers carry the wheel
            self.rig.set_speed(self.data, self.params, v)
        elif self.fleet is not None:
            self.fleet.change_speed(self.data, old, v)
        else:
            self.data.qvel[Dof.SPIN] += (v - old) / self.params.wheelset.rolling_radius

    def restart_at(self, speed: float) -> None:
        """The same compiled model at another prescribed speed V [m/s], in the state a new
        ``Simulation`` of the same arguments at V starts from (the linearisations reuse one
        model across speeds). A speed reaches the compiled model only through the contact
        pairs' speed slot, the time step (the default one depends on V; a given ``dt`` is
        checked against V's stability limit, as at construction) and, on a driven rig, each
        loop's set point (written by ``reset``); everything else is cleared by
        ``mj_resetData`` (inputs too) before ``reset()``. Refused with a support motion
        (irregularity, roundness, curve) or ``vehicle_mass``, whose state is built for one
        speed."""
        v = float(speed)
        if not (math.isfinite(v) and 0.0 < v <= MAX_SPEED):
            raise ScenarioError(
                f"restart_at: speed must be in (0, {MAX_SPEED:g}] m/s, got {speed!r}"
            )
        if self._fixed_motion:
            raise ScenarioError(
                "restart_at: this run's support motion or vehicle_mass is built for its speed; "
                "build a new Simulation at the other speed"
            )
        limit = self._step_limit_at(v)
        self.dt = limit.default if self._dt_asked is None else limit.check(float(self._dt_asked))
        self.step_limit, self.speed, self._checked_speed = limit, v, v
        self.model.opt.timestep = self.dt
        mujoco.mj_resetData(self.model, self.data)
        self.reset()

    def _pair_x(self) -> list[float]:
        """Each pair's nominal place along the vehicle (its origin's x) [m]."""
        block = pair_block(self.model)
        stride = int(block[BlockHeader.PAIR_STRIDE])
        start = len(BlockHeader) + PairSlot.ORIGIN
        return [float(block[start + k * stride]) for k in range(self.n_pairs)]

    def _write_speed(self, speed: float) -> None:
        """V [m/s] into the model's contact pairs (the native kernel) and the reference setup;
        moved rails keep each wheel's distance continuous (``track.support.retime``)."""
        if self.excitation is not None or self.roundness is not None:
            old = float(self.setup.contact[ContactParam.SPEED])
            retime(self.model, float(self.data.time), old, speed)
        self.setup.contact[ContactParam.SPEED] = speed
        for contact in self._pair_contacts:
            contact[ContactParam.SPEED] = speed

    @contextmanager
    def _contact_active(self) -> Iterator[None]:
        """The native component (already installed), or the reference Python callback: the
        single wheelset's own (``sim.contact_callback``), or for a vehicle of several bodies
        contact_plugin's independent reference of the kernel (``reference_passive``: every
        pair through MuJoCo's own kinematics and ``mj_applyFT``)."""
        if self.compiled:
            install_native()
            yield
            return
        with installed(self.callback if self.fleet is None else reference_passive):
            yield

    def _evaluate(self) -> None:
        """Bring the derived quantities and the contact records to the current state (after
        ``mj_step`` they describe the state before its last substep); applies no force. Call it
        with the contact active (``_contact_active``)."""
        if self.compiled or self.fleet is not None:
            mujoco.mj_fwdPosition(self.model, self.data)
            mujoco.mj_fwdVelocity(self.model, self.data)
        else:
            self.callback.evaluate(self.data)

    @property
    def wheel_records(self) -> np.ndarray:
        """(pairs, N_WHEEL_OUTPUTS) contact records (per wheelset right, left;
        ``forces.WheelOut`` columns) at the current state."""
        if self._fleet_records is not None:  # a view through the block's offsets found once
            return self._fleet_records
        if self._pair_records is not None:
            return self._pair_records
        return self.callback.wheel_outputs

    @_one_at_a_time("step")
    def step(self, n: int = 1) -> None:
        """Advance ``n`` time steps from the current state with the contact active (no
        sampling, no checks); ``data`` and ``wheel_records`` describe the new state. Actuator
        controls (``data.ctrl``) and applied forces (``data.qfrc_applied``,
        ``data.xfrc_applied``) are honoured; with a ``vehicle_mass`` the speed follows each
        step (``current_speed``). A MuJoCo instability warning in these steps (the
        state was reset: ``limits.check_warnings``) raises ``NumericalError`` naming it."""
        if not (isinstance(n, int) and n >= 1):
            raise ScenarioError(f"step: n must be an integer >= 1, got {n!r}")
        counts, t_start = self._warnings.counts(), float(self.data.time)
        before = None if self.setup.user_law is None else self.state
        law = None if self.setup.user_law is None else self.setup.user_law.name
        with self._contact_active(), watch_law(law) as raises:
            self._advance(n)
            raised = None if raises is None else raises.pop()
            if raised is not None and law is not None:
                raise NumericalError(raised_message(law, raised, float(self.data.time)))
            warned = check_warnings(self.data, counts, t_start, self._warnings.counts())
            if warned is not None:
                if before is not None:
                    warned = self._blame_user_law(before, n) or warned
                raise NumericalError(f"step: {warned}")
            self._evaluate()

    @property
    def state(self) -> np.ndarray:
        """The whole integration state, a copy (MuJoCo's ``mjSTATE_INTEGRATION``: time, qpos,
        qvel, act, the solver's warm start, controls, applied forces, mocap poses and the
        userdata, which holds the contact's warm starts and records). Writing back a state
        read here and stepping repeats the same steps bit for bit. Not in it: a speed changed
        during a run (``current_speed``) and a driven rig's set points (model data)."""
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        out = np.empty(mujoco.mj_stateSize(self.model, spec))
        mujoco.mj_getState(self.model, self.data, out, spec)
        return out

    @state.setter
    def state(self, value: np.ndarray) -> None:
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        size = mujoco.mj_stateSize(self.model, spec)
        arr = np.asarray(value, dtype=float)
        if arr.shape != (size,):
            raise ScenarioError(
                f"state must have shape ({size},) (Simulation.state: mjSTATE_INTEGRATION), "
                f"got {arr.shape}"
            )
        mujoco.mj_setState(self.model, self.data, arr, spec)
        stored = self.data.userdata.copy()
        with self._contact_active():
            self._evaluate()
        # the evaluation re-ran the contact search from the stored warm start: put back the
        # stored one (and the records of the same state) for a bit-exact replay
        self.data.userdata[:] = stored

    def _blame_user_law(self, before: np.ndarray, n: int) -> str | None:
        """After a divergence in ``n`` steps from state ``before`` with a user creep law: replay
        them one at a time and, if the law returned a non-finite Tx, Ty or Mz on the way, the
        message naming it, the first such output and its inputs (None: the law was not the
        cause; an ``rk4`` substep is not looked into). The run then ends "failed", as with a
        law that raises: the law broke, not the dynamics. Run with the contact active."""
        law = self.setup.user_law
        assert law is not None
        self.state = before
        labels = ("right", "left") if self.fleet is None else self.fleet.labels
        forces = (("Tx", WheelOut.TX), ("Ty", WheelOut.TY), ("Mz", WheelOut.MZ))
        for _ in range(n):
            mujoco.mj_forward(self.model, self.data)
            records = self.wheel_records
            for k, row in enumerate(records):
                for name, col in forces:
                    if math.isfinite(row[col]) or not math.isfinite(row[WheelOut.N]):
                        continue
                    return (
                        f"the user creep law '{law.name}' returned a non-finite force "
                        f"({name} = {row[col]}) at t = {self.data.time:.6g} s on wheel "
                        f"{labels[k]}, for vx = {row[WheelOut.VX]:.4g}, vy = "
                        f"{row[WheelOut.VY]:.4g}, spin = {row[WheelOut.SPIN]:.4g} 1/m, N = "
                        f"{row[WheelOut.N]:.4g} N; a creep law must return finite Tx, Ty and "
                        "Mz for every input, so the run stopped"
                    )
            mujoco.mj_step(self.model, self.data)
        return None

    def _record(self, index: int) -> None:
        d = self.data
        b = self.samples
        if self.fleet is not None and isinstance(b, VehicleSamples):
            self.fleet.record(b, index, d, self._fleet_records)
            if self.rig is not None:
                self.rig.record(index, d)
            travel = -self.current_speed * d.time - self._travel_offset
            self.fleet.turn_rollers(d, travel)
            return
        assert not isinstance(b, VehicleSamples)
        b.time[index] = d.time
        b.qpos[index] = d.qpos[:6]
        b.spin_rate[index] = d.qvel[Dof.SPIN]
        b.wheels[index] = self.wheel_records
        if self.rig is not None:
            self.rig.record(index, d)
        if self.built.roller_mocap >= 0:
            r_r = self.params.support.roller_radius
            angle = -self.current_speed / r_r * d.time - self._travel_offset / r_r
            d.mocap_quat[self.built.roller_mocap] = roller_quaternion(angle)

    def _vehicle_result(
        self,
        b: VehicleSamples,
        first: int,
        kept: int,
        status: RunStatus,
        message: str,
        steps: int,
        wall: float,
    ) -> Result:
        """The Result of a vehicle's samples ``first..kept-1`` (``sim.vehicle_series``)."""
        assert self.fleet is not None
        layout = self.fleet.layout
        poses = np.asarray(b.poses[first:kept])
        spins = np.asarray(b.spins[first:kept])
        rows = np.asarray(b.wheels[first:kept])
        channels = ("longitudinal", "lateral", "vertical", "roll", "pitch", "yaw")
        bodies = {
            name: {c: poses[:, k, i].copy() for i, c in enumerate(channels)}
            for k, name in enumerate(layout.bodies)
        }
        lead = layout.bodies.index(layout.wheelsets[0])
        return Result(
            time=np.array(b.time[first:kept]),
            pose=leading_pose_series(poses, lead),
            spin_rate=spins[:, 0].copy(),
            wheels={name: rows[:, :, col].copy() for name, col in WHEEL_SERIES},
            status=status,
            message=message,
            steps=steps,
            wall_time=wall,
            dt=self.dt,
            speed=self.speed,
            support=self.params.support.kind.value,
            creep_model=self.law_name,
            kinematics=self.kinematics.value,
            bodies=bodies,
            vehicle=self.vehicle_name,
            wheel_labels=layout.wheel_labels,
            spin_rates={w: spins[:, k].copy() for k, w in enumerate(layout.wheelsets)},
        )

    def kept_result(self, kept: int, steps: int) -> Result:
        """The Result of the first ``kept`` samples of the run in progress, status
        "completed" with ``steps`` the steps taken to its last sample (an observer's
        ``sample(sim, index)``: ``kept = index + 1``, the verdict of a shorter run of the same
        start, ``wheelset_mj.analysis.hunting.runs``); refused in a streaming run."""
        b = self.samples
        streaming = isinstance(b, RingBuffers) or getattr(b, "ring", False)
        if streaming or not 1 <= kept <= len(b.time):
            raise ScenarioError(
                f"kept_result: kept = {kept} is not 1..{len(b.time)} kept samples of a run "
                "that keeps them (keep_samples=True)"
            )
        return self._result(0, kept, RunStatus.COMPLETED, "completed", steps, 0.0)

    def _result(
        self, first: int, kept: int, status: RunStatus, message: str, steps: int, wall: float
    ) -> Result:
        """The Result of samples ``first..kept-1`` (``first`` > 0 only in a streaming run)."""
        b = self.samples
        if self.fleet is not None and isinstance(b, VehicleSamples):
            return self._vehicle_result(b, first, kept, status, message, steps, wall)
        assert not isinstance(b, VehicleSamples)
        qpos, wheel_rows = np.asarray(b.qpos[first:kept]), np.asarray(b.wheels[first:kept])
        pose = {name: qpos[:, dof].copy() for name, dof in POSE_SERIES}
        wheels = {name: wheel_rows[:, :, col].copy() for name, col in WHEEL_SERIES}
        return Result(
            time=np.array(b.time[first:kept]),
            bodies={
                "wheelset": {
                    "longitudinal": pose["longitudinal"],
                    "lateral": pose["lateral"],
                    "vertical": pose["vertical"],
                    "roll": pose["roll"],
                    "pitch": qpos[:, Dof.SPIN].copy(),
                    "yaw": pose["yaw"],
                }
            },
            pose=pose,
            spin_rate=np.array(b.spin_rate[first:kept]),
            wheels=wheels,
            status=status,
            message=message,
            steps=steps,
            wall_time=wall,
            dt=self.dt,
            speed=self.speed,
            support=self.params.support.kind.value,
            creep_model=self.law_name,
            kinematics=self.kinematics.value,
        )


def _vehicle(vehicle: VehicleData | UserModel | str | None) -> VehicleData | UserModel | None:
    """The vehicle of ``Simulation(vehicle=...)``; None for the single wheelset's scene."""
    if vehicle is None or isinstance(vehicle, UserModel):
        return vehicle
    data = vehicle if isinstance(vehicle, VehicleData) else load_vehicle(vehicle)
    return None if data.is_single_wheelset else data


def _creep_table() -> Any:
    """The shipped table of the table law (``models/tables/creep_table.npz``)."""
    from contact_plugin import load_creep_table
    from wheelset_mj.config.files import data_path

    return load_creep_table(data_path("tables", "creep_table.npz"))


def _user_law(creep_law: object | None) -> UserLaw | None:
    """The user law of ``creep_law`` (checked: a cfunc of ``USER_LAW_SIGNATURE``), or None."""
    if creep_law is None:
        return None
    try:
        return user_law(creep_law)
    except ContactInputError as exc:
        raise ScenarioError(str(exc)) from None


def _check_profile_options(compiled: bool) -> None:
    """Profile parameter sets run the native component (on track, the ideal rollers, a
    driven [rig] and with an axle motor: ``wheelset_mj.models.rig.build_scene``)."""
    if not compiled:
        raise ScenarioError(
            "compiled=False (the dicone's Python reference callback) has no profile contact; "
            "run a [profiles] parameter set with compiled=True"
        )


def _roundness(
    params: Params, speed: float, roundness: OutOfRoundness | None
) -> RoundnessExcitation | None:
    """The out-of-roundness excitation of ``roundness``, or None."""
    if roundness is None:
        return None
    on_rollers = params.support.kind is not SupportKind.TRACK
    return RoundnessExcitation(roundness, speed, on_rollers)


def _excitation(
    params: Params, speed: float, track: TrackIrregularity | None, start: float
) -> RailExcitation | None:
    """The rails (or rollers) of ``track`` under the pairs, checked against the flange
    clearance (lateral) and a roller's radius (vertical), or None without a track."""
    if track is None:
        return None
    if not isinstance(track, TrackIrregularity):
        raise ScenarioError(
            "irregularity must be a wheelset_mj.track.TrackIrregularity, got "
            f"{type(track).__name__}"
        )
    on_track = params.support.kind is SupportKind.TRACK
    try:
        track.require_within(params.flange.clearance, "the flange clearance", ("lateral",))
        if not on_track:
            radius = params.support.roller_radius
            track.require_within(radius, "the roller radius", ("vertical",))
    except ParameterError as exc:
        raise ScenarioError(str(exc)) from None
    b = params.wheelset.contact_half_distance
    return RailExcitation(track, speed, b, float(start), gauge=on_track)


def _build_with_pairs(
    params: Params,
    dt: float,
    setup: ContactSetup,
    profile: np.ndarray | None = None,
    motion: PairMotion | None = None,
) -> BuiltModel:
    """The scene of ``params`` with the wheelset's two contact pairs declared in it
    (``profile``: the packed profile table of profile pairs; ``motion``: their supports moved,
    ``wheelset_mj.track.support``)."""
    spec = build_spec(params, dt)
    pairs = moved_pairs(wheelset_pairs(WHEELSET_BODY, setup, profile=profile), motion)
    model = declare_pairs(spec, pairs)
    body_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, WHEELSET_BODY)
    roller_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, ROLLER_BODY)
    roller_mocap = int(model.body_mocapid[roller_id]) if roller_id >= 0 else -1
    return BuiltModel(model=model, spec=spec, wheelset_body=body_id, roller_mocap=roller_mocap)
