"""The Cooperrider bogie benchmark (Kaas-Petersen's form) checked by an independent model.

The seven-freedom linear model of ``wheelset_mj.analysis.stability.cooperrider_reference``
(numpy, the benchmark's equations typed in by hand: no parameter file, no contact kernel, no
MuJoCo) against the MuJoCo bogie (``vehicle = "bogie"``, knife-edge kinematics,
Vermeulen-Johnson law with the set's prescribed coefficients, linearised by finite differences
of the whole model): they must agree within 0.5 % in the Hopf speed and the hunting frequency,
and in the mode (absolute freedoms relative to the front wheelset's lateral); both within
0.3 % of the published Hopf point, 68.66 m/s (Hassard's worksheet, the medium axle distance).
"""

from __future__ import annotations

import numpy as np
import pytest

from wheelset_mj.analysis.stability.cooperrider_reference import FREEDOMS, PUBLISHED_HOPF, hopf


def test_independent_model_has_the_published_hopf_point() -> None:
    speed, frequency, _ = hopf()
    assert speed == pytest.approx(PUBLISHED_HOPF, rel=3e-3)
    assert 3.0 < frequency < 5.0


@pytest.fixture(scope="module")
def mujoco_hopf():
    from wheelset_mj.analysis.stability.benchmark import benchmark_point
    from wheelset_mj.analysis.stability.rig_vs_track import linear_factory
    from wheelset_mj.config.params import load_params
    from wheelset_mj.vehicles.data import load_vehicle

    bogie = load_vehicle("bogie")
    factory = linear_factory(
        load_params("cooperrider_bogie"), bogie, "knife-edge", "vermeulen-johnson"
    )
    return benchmark_point(factory, bogie, "knife-edge")


@pytest.mark.slow
def test_mujoco_bogie_agrees_with_the_independent_model(mujoco_hopf) -> None:
    """Hopf speed and frequency within 0.5 %; the mode (absolute freedoms, relative to the
    front wheelset's lateral) within 2 % in amplitude and 2 degrees in phase."""
    speed, frequency, shape = hopf()
    assert mujoco_hopf.speed == pytest.approx(speed, rel=5e-3)
    assert mujoco_hopf.speed == pytest.approx(PUBLISHED_HOPF, rel=3e-3)
    assert mujoco_hopf.frequency == pytest.approx(frequency, rel=5e-3)
    for name, joint in zip(FREEDOMS, BENCHMARK_JOINTS, strict=True):
        z = shape[FREEDOMS.index(name)]
        amplitude, phase = mujoco_hopf.mode[joint]
        assert amplitude == pytest.approx(abs(z), rel=2e-2, abs=2e-3), name
        assert phase == pytest.approx(np.degrees(np.angle(z)), abs=2.0), name


BENCHMARK_JOINTS = (
    "axle1/lateral",
    "axle1/yaw",
    "axle2/lateral",
    "axle2/yaw",
    "frame/lateral",
    "frame/yaw",
    "frame/roll",
)
