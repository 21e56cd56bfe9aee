"""When a run must stop: a non-finite or runaway state ("diverged"), an instability MuJoCo
itself detected and reset ("diverged", the warning named), or a wheelset off its track
("derailed"). The checks run after every step batch; a compiled fast path passes the usual
case, the slow path names what went wrong.

MuJoCo's instability warnings (``mjData.warning[mjtWarning]``, counters that ``mj_step``
raises when it finds a NaN, inf or huge value in qpos, qvel, qacc or ctrl and then RESETS the
state to the model's initial pose, ``mj_resetData``): a run that keeps stepping after one goes
on from the reset state, its time column stuck near one step; every such counter rising is a
divergence (``check_warnings``).

MuJoCo's own warning text (``mju_warning``) would go to stdout and to ``MUJOCO_LOG.TXT`` in the
working directory; ``install_warning_handler`` (called by every ``Simulation``) routes it to
``MUJOCO_WARNINGS`` instead (the last 20 texts, quoted in ``check_warnings``' message), so no
log file is written anywhere.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import mujoco
import numpy as np
from numba import njit

from wheelset_mj.dofs import Dof
from wheelset_mj.sim.result import RunStatus

RUNAWAY_VELOCITY = 100.0  # [m/s or rad/s] beyond this in any pose rate the run has diverged


RUNAWAY_VERTICAL = 0.01  # [m] |w| beyond this: lifted off or sunk through the support


RUNAWAY_ROLL = 0.1  # [rad] |phi| beyond this: the contact model no longer applies


# MuJoCo warnings that mean the state was unstable and reset (name, what the user can do).
INSTABILITY_WARNINGS: tuple[tuple[int, str], ...] = (
    (int(mujoco.mjtWarning.mjWARN_BADQACC), "mjWARN_BADQACC (NaN, inf or huge acceleration)"),
    (int(mujoco.mjtWarning.mjWARN_BADQVEL), "mjWARN_BADQVEL (NaN, inf or huge velocity)"),
    (int(mujoco.mjtWarning.mjWARN_BADQPOS), "mjWARN_BADQPOS (NaN, inf or huge position)"),
    (int(mujoco.mjtWarning.mjWARN_BADCTRL), "mjWARN_BADCTRL (NaN, inf or huge control)"),
)


MUJOCO_WARNINGS: deque[str] = deque(maxlen=20)  # MuJoCo's last warning texts, newest last


def _keep_warning(text: str) -> None:
    MUJOCO_WARNINGS.append(str(text).strip())


def install_warning_handler() -> None:
    """Route MuJoCo's warnings to ``MUJOCO_WARNINGS`` (no stdout line, no MUJOCO_LOG.TXT)."""
    if mujoco.get_mju_user_warning() is not _keep_warning:
        mujoco.set_mju_user_warning(_keep_warning)


def warning_counts(d: Any) -> tuple[int, ...]:
    """The counters of ``INSTABILITY_WARNINGS`` in ``d`` (an ``MjData``), in that order."""
    return tuple(int(d.warning[code].number) for code, _ in INSTABILITY_WARNINGS)


class WarningWatch:
    """``warning_counts`` of one ``MjData`` through its counters' wrappers made once: each
    ``d.warning[code]`` builds a new wrapper (about 3 us, four per call), while a kept one
    reads the live counter (``mj_resetData`` clears it in place)."""

    def __init__(self, d: Any) -> None:
        self._stats = tuple(d.warning[code] for code, _ in INSTABILITY_WARNINGS)

    def counts(self) -> tuple[int, ...]:
        """The counters now, as ``warning_counts``."""
        return tuple(int(stat.number) for stat in self._stats)


def check_warnings(
    d: Any, before: tuple[int, ...], t_start: float, now: tuple[int, ...] | None = None
) -> str | None:
    """``None`` if no instability counter of ``d`` rose since ``before`` (``warning_counts``,
    taken at time ``t_start`` [s] before the step batch), else a one-line message naming the
    warning, the DOF MuJoCo reported and what to change (``d.time`` is meaningless after the
    reset, so the message names ``t_start``); ``now``: the counters now, if already read
    (``WarningWatch.counts``)."""
    if now is None:
        now = warning_counts(d)
    elif now == before:
        return None
    for (code, name), old, new in zip(INSTABILITY_WARNINGS, before, now, strict=True):
        if new > old:
            info = int(d.warning[code].lastinfo)
            return (
                f"MuJoCo reported {name} at DOF {info} ({new - old} time(s)) in the steps "
                f"after t = {t_start:.6g} s and reset the state: the model is unstable; check "
                "stiffnesses, masses and dt"
                + (f" (MuJoCo: {MUJOCO_WARNINGS[-1]})" if MUJOCO_WARNINGS else "")
            )
    return None


@njit(cache=True)
def _state_within_limits_nb(
    qpos, qvel, time, frame_speed, derail, max_rate, max_vertical, max_roll
):
    """True when every check of ``Simulation._check_state`` passes (its fast path)."""
    for k in range(6):
        if not (math.isfinite(qpos[k]) and math.isfinite(qvel[k])):
            return False
    for k in range(5):
        if abs(qvel[k]) > max_rate:
            return False
    return (
        abs(qpos[0] - frame_speed * time) <= derail
        and abs(qpos[1]) <= derail
        and abs(qpos[2]) <= max_vertical
        and abs(qpos[4]) <= max_roll
    )


def check_state(d: Any, frame_speed: float, derail: float) -> tuple[RunStatus, str] | None:
    """``None`` while the state ``d`` (an ``MjData`` of the wheelset model) is within every
    limit, else the status and a message naming the limit crossed and the time."""
    if _state_within_limits_nb(
        d.qpos,
        d.qvel,
        d.time,
        frame_speed,
        derail,
        RUNAWAY_VELOCITY,
        RUNAWAY_VERTICAL,
        RUNAWAY_ROLL,
    ):
        return None
    if not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))):
        return RunStatus.DIVERGED, f"state became non-finite at t = {d.time:.6g} s"
    pose_rates = np.abs(d.qvel[: Dof.SPIN])
    if float(pose_rates.max()) > RUNAWAY_VELOCITY:
        return (
            RunStatus.DIVERGED,
            f"pose rate exceeded {RUNAWAY_VELOCITY:g} at t = {d.time:.6g} s",
        )
    longitudinal = float(d.qpos[Dof.LONGITUDINAL]) - frame_speed * d.time
    if abs(longitudinal) > derail:
        return (
            RunStatus.DERAILED,
            f"|longitudinal| = {abs(longitudinal):.4g} m exceeded "
            f"flange.derailment_displacement = {derail:g} m at t = {d.time:.6g} s "
            "(the wheelset rolled off its nominal position; on rollers it is only held "
            "longitudinally by the suspension)",
        )
    vertical, roll = float(d.qpos[Dof.VERTICAL]), float(d.qpos[Dof.ROLL])
    if abs(vertical) > RUNAWAY_VERTICAL or abs(roll) > RUNAWAY_ROLL:
        return (
            RunStatus.DIVERGED,
            f"vertical {vertical:.3g} m / roll {roll:.3g} rad left the contact's range "
            f"(|w| <= {RUNAWAY_VERTICAL:g} m, |phi| <= {RUNAWAY_ROLL:g} rad) at "
            f"t = {d.time:.6g} s; a smaller dt may help",
        )
    lateral = float(d.qpos[Dof.LATERAL])
    if abs(lateral) > derail:
        return (
            RunStatus.DERAILED,
            f"|lateral| = {abs(lateral):.4g} m exceeded flange.derailment_displacement = "
            f"{derail:g} m at t = {d.time:.6g} s",
        )
    return None
