"""Scaling a set with real profiles: ``scale`` writes the wheel and rail profiles
divided by the length factor beside ``--out``, and the rig's profile contact is exactly similar:
at lateral v / phi its rolling radius difference is Delta_r / phi, its contact angles and roll
are the full set's, and its equivalent conicity at amplitude A / phi (tabulated at step / phi)
is the full set's at A. Scaling by phi and back by 1 / phi returns the profiles to 1e-12."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from contact_plugin.geometry.profiles.reader import ProfileKind, read_profile
from wheelset_mj.analysis.profile_geometry import (
    equivalent_conicity,
    geometry_table,
    profile_setup,
)
from wheelset_mj.analysis.scaling.profiles import LENGTH_FIELDS, NO_TRIM
from wheelset_mj.analysis.scaling.strategies import scale_params
from wheelset_mj.cli import main
from wheelset_mj.config.params import Params, load_params
from wheelset_mj.sim.profile_contact import resolve_profile

PHI = 5.0


@pytest.fixture(scope="module")
def full() -> Params:
    return load_params("s1002_uic60")


@pytest.fixture(scope="module")
def rig_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("scaled") / "s1002_1to5.toml"
    assert main(["scale", "--params", "s1002_uic60", "--factor", "5", "--out", str(out)]) == 0
    return out


def _points(name: str, kind: ProfileKind) -> np.ndarray:
    data = read_profile(resolve_profile(name), kind=kind, max_slope=NO_TRIM)
    return np.column_stack([data.y, data.z])


def test_the_written_set_has_scaled_profiles(full: Params, rig_file: Path) -> None:
    rig = load_params(str(rig_file))
    assert full.profiles is not None and rig.profiles is not None
    for name in LENGTH_FIELDS:
        assert getattr(rig.profiles, name) == pytest.approx(
            getattr(full.profiles, name) / PHI, rel=1e-15
        )
    assert rig.profiles.rail_inclination == full.profiles.rail_inclination
    assert rig.profiles.rail_profile_canted is full.profiles.rail_profile_canted
    for attr, kind in (("wheel_profile", ProfileKind.WHEEL), ("rail_profile", ProfileKind.RAIL)):
        named = getattr(rig.profiles, attr)  # relative to the file: the folder can be moved
        assert named == f"{rig_file.stem}_{kind.value}.txt"
        written = resolve_profile(named, rig.source)
        assert written.parent == rig_file.parent and written.is_file()
        np.testing.assert_allclose(
            _points(str(written), kind),
            _points(getattr(full.profiles, attr), kind) / PHI,
            rtol=1e-15,
            atol=0.0,
        )
    assert "Profiles: wheel and rail profiles divided by" in rig_file.read_text()


@pytest.mark.slow
def test_the_rig_contact_is_similar(full: Params, rig_file: Path) -> None:
    rig = load_params(str(rig_file))
    s_full, s_rig = profile_setup(full), profile_setup(rig)
    lat = np.linspace(-0.006, 0.006, 13)
    g_full, g_rig = geometry_table(s_full, lat), geometry_table(s_rig, lat / PHI)
    dr = g_full.rolling_radius_difference
    np.testing.assert_allclose(
        PHI * g_rig.rolling_radius_difference, dr, rtol=0.0, atol=1e-9 * np.max(np.abs(dr))
    )
    for name in ("angle_right", "angle_left", "roll"):
        np.testing.assert_allclose(getattr(g_rig, name), getattr(g_full, name), atol=1e-9)
    np.testing.assert_allclose(PHI * g_rig.vertical, g_full.vertical, atol=1e-12)
    amps = np.array([0.001, 0.003, 0.005])
    c_full = equivalent_conicity(s_full, amps, step=2e-4)
    c_rig = equivalent_conicity(s_rig, amps / PHI, step=2e-4 / PHI)
    np.testing.assert_allclose(c_rig.equivalent_conicity, c_full.equivalent_conicity, rtol=1e-9)


def test_a_moved_folder_keeps_its_scaled_profiles(rig_file: Path, tmp_path: Path) -> None:
    """The set names its profiles relative to itself: copied with them to another folder, it
    loads the same profiles from there, not from where they were written."""
    moved = tmp_path / "elsewhere"
    moved.mkdir()
    for path in rig_file.parent.glob(f"{rig_file.stem}*"):
        (moved / path.name).write_bytes(path.read_bytes())
    text = (moved / rig_file.name).read_text()
    assert str(rig_file.parent) not in text.split("[profiles]", 1)[1]  # no absolute path
    here, there = load_params(str(rig_file)), load_params(str(moved / rig_file.name))
    assert here.profiles is not None and there.profiles is not None
    for attr, kind in (("wheel_profile", ProfileKind.WHEEL), ("rail_profile", ProfileKind.RAIL)):
        found = resolve_profile(getattr(there.profiles, attr), there.source)
        assert found.parent == moved
        np.testing.assert_array_equal(
            _points(str(found), kind),
            _points(str(resolve_profile(getattr(here.profiles, attr), here.source)), kind),
        )


def test_round_trip(full: Params, tmp_path: Path) -> None:
    rig = scale_params(full, PHI, "inrets", tmp_path, "rig")
    back = scale_params(rig, 1.0 / PHI, "inrets", tmp_path, "back")
    assert full.profiles is not None and back.profiles is not None
    for name in LENGTH_FIELDS:
        assert getattr(back.profiles, name) == pytest.approx(
            getattr(full.profiles, name), rel=1e-12
        )
    for attr, kind in (("wheel_profile", ProfileKind.WHEEL), ("rail_profile", ProfileKind.RAIL)):
        np.testing.assert_allclose(
            _points(getattr(back.profiles, attr), kind),
            _points(getattr(full.profiles, attr), kind),
            rtol=1e-12,
        )


def test_a_profile_set_needs_out(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scale", "--params", "s1002_uic60", "--factor", "5"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--out" in err and "[profiles]" in err
