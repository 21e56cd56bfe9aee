"""One compiled model per linearisation factory (``any_model.reused_simulation``,
``Simulation.restart_at``): the model moved to a speed equals a fresh build at that speed in
every array of ``MjModel`` (its options too), in the integration state after the settling and
in the eigenvalues, for the wheelset, a driven rig, profile pairs, the bogie and the car on
track and rollers."""

from collections.abc import Callable

import mujoco
import numpy as np
import pytest

from wheelset_mj.analysis.profile_dynamics import profile_factory
from wheelset_mj.analysis.stability import any_model as am
from wheelset_mj.analysis.stability.driven import driven_factory, rig_params
from wheelset_mj.analysis.stability.rig_vs_track import linear_factory
from wheelset_mj.config.params import load_params
from wheelset_mj.errors import ScenarioError
from wheelset_mj.vehicles.data import load_vehicle

Factory = Callable[[bool], Callable[[float], am.RollingState]]


def model_differences(a: mujoco.MjModel, b: mujoco.MjModel) -> list[str]:
    """The names of the model arrays and options in which ``a`` and ``b`` differ."""
    out = []
    for name in dir(a):
        x = getattr(a, name) if not name.startswith("_") else None
        if isinstance(x, np.ndarray):
            y = getattr(b, name)
            floating = x.dtype.kind == "f"
            if x.shape != y.shape or not np.array_equal(x, y, equal_nan=floating):
                out.append(name)
    for name in dir(a.opt):
        x = getattr(a.opt, name) if not name.startswith("_") else None
        same = not isinstance(x, int | float | np.ndarray) or np.array_equal(
            np.asarray(x), np.asarray(getattr(b.opt, name))
        )
        if not same:
            out.append(f"opt.{name}")
    return out


def integration_state(state: am.RollingState) -> np.ndarray:
    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    out = np.empty(mujoco.mj_stateSize(state.model, kind))
    mujoco.mj_getState(state.model, state.data, out, kind)
    return out


def _cases() -> dict[str, Factory]:
    p = load_params()
    bogie_set = load_params("cooperrider_bogie")
    bogie = load_vehicle("bogie")
    profiles = load_params("s1002_uic60")
    return {
        "wheelset-track": lambda r: am.wheelset_factory(p.with_support("track"), "paper", reuse=r),
        "wheelset-rollers": lambda r: am.wheelset_factory(
            p.with_support("rollers"), "exact", reuse=r
        ),
        "driven-rig": lambda r: driven_factory(rig_params(p, "independent"), reuse=r),
        "profiles-rollers": lambda r: profile_factory(profiles.with_support("rollers"), reuse=r),
        "bogie-track": lambda r: linear_factory(
            bogie_set.with_support("track"), bogie, "exact", "vermeulen-johnson", reuse=r
        ),
        "bogie-rollers": lambda r: linear_factory(
            bogie_set.with_support("rollers"), bogie, "paper", reuse=r
        ),
        "car-track": lambda r: am.vehicle_factory(
            bogie_set.with_support("track"), "car", "exact", reuse=r
        ),
        "car-rollers": lambda r: am.vehicle_factory(
            bogie_set.with_support("rollers"), "car", "exact", reuse=r
        ),
    }


CASES = _cases()
# [m/s]; at 3 m/s the default time step is below its cap (it changes with V); the bogie's
# and car's given steps are refused there (``test_a_refused_step_is_refused_as_fresh``)
SPEEDS = (70.0, 3.0, 45.0)
VEHICLE_SPEEDS = (70.0, 25.0, 45.0)


@pytest.mark.parametrize("name", list(CASES))
def test_reused_model_equals_fresh_build(name: str) -> None:
    """At each speed after the first, the reused model, its settled state and its eigenvalues
    equal a fresh build's (the eigenvalues to 1e-12 of the largest; measured: bit for bit)."""
    make = CASES[name]
    speeds = VEHICLE_SPEEDS if name.startswith(("bogie", "car")) else SPEEDS
    reused = make(True)
    model = reused(speeds[0]).model
    for speed in speeds[1:]:
        moved = reused(speed)
        fresh = make(False)(speed)
        assert moved.model is model  # compiled once
        assert model_differences(moved.model, fresh.model) == []
        assert np.array_equal(integration_state(moved), integration_state(fresh))
        ours = np.sort_complex(am.eigen(moved)[0])
        theirs = np.sort_complex(am.eigen(fresh)[0])
        scale = float(np.max(np.abs(theirs)))
        assert np.max(np.abs(ours - theirs)) <= 1e-12 * scale


def test_speed_reaches_the_model_only_through_the_contact_block_and_time_step() -> None:
    """Two fresh builds at different speeds differ in the contact block (``numeric_data``: the
    pairs' speed, a driven rig's set points) and, where the default step depends on V, the
    time step: what ``restart_at`` rewrites. (The comparison is not blind to speed.)"""
    make = CASES["driven-rig"]
    a, b = make(False)(40.0), make(False)(3.0)
    assert model_differences(a.model, b.model) == ["numeric_data", "opt.timestep"]
    car = CASES["car-track"]
    assert model_differences(car(False)(40.0).model, car(False)(70.0).model) == ["numeric_data"]


def test_a_refused_step_is_refused_as_fresh() -> None:
    """The bogie's given step (``LINEAR_TIMESTEP``) is unstable at 3 m/s: the reused model
    refuses the speed with the fresh build's one-line error."""
    make = CASES["bogie-track"]
    with pytest.raises(ScenarioError) as fresh:
        make(False)(3.0)
    reused = make(True)
    reused(70.0)
    with pytest.raises(ScenarioError) as moved:
        reused(3.0)
    assert str(moved.value) == str(fresh.value)


def test_critical_speed_is_the_same_with_and_without_reuse() -> None:
    """The wheelset's linear critical speed (grid, brentq) from one model equals the one from
    a fresh model per speed to the last digit."""
    grid = [40.0, 60.0, 80.0, 100.0, 120.0]
    p = load_params()
    one = am.critical_speed(am.wheelset_factory(p, "paper"), grid)
    fresh = am.critical_speed(am.wheelset_factory(p, "paper", reuse=False), grid)
    assert one.speed is not None and one.speed == fresh.speed
    assert np.array_equal(one.growth_rates, fresh.growth_rates)
