"""The settings of one simulation run, shared by scenarios, sweeps and ``Simulation``.

A ``RunConfig`` is what a run needs beyond the parameter set: the speed, the creep law and
kinematics, the time step and sampling, and the initial disturbance. A scenario and a sweep run
HOLD one (``Scenario.run``, ``RunSpec.run``; frozen, changed only by ``dataclasses.replace``);
``Simulation.from_config(params, config)`` builds the simulation and
``Simulation.run_config(config)`` runs it, so every entry point passes the same record.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class RunConfig:
    """One run's settings (SI units; y left, so v0 > 0 displaces the wheelset to the left)."""

    speed: float  # V [m/s], > 0
    duration: float = 2.0  # [s], > 0
    initial_lateral: float = 0.0  # v(0) [m]
    initial_yaw: float = 0.0  # psi(0) [rad]
    creep_model: str = "linear"  # "linear" | "fastsim" | "saturated" | ...
    kinematics: str = "exact"  # "exact" | "paper"
    dt: float | None = None  # time step [s]; None: a safe default
    sample_rate: float = 1000.0  # kept samples per second [Hz]
    flange: bool = True  # flange contact on/off
    fastsim_grid: tuple[int, int] = (20, 20)  # FASTSIM elements (x, y)
    integrator: str = "implicitfast"  # MuJoCo's integrator: "implicitfast" | "euler" | "rk4" ...
