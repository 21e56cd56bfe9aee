"""A parameter file's relative profile paths resolve against the file's own folder (as an
include would), not the working folder: the set works from wherever it is run."""

from __future__ import annotations

import shutil

from tests.paths import ROOT
from wheelset_mj.config.params import load_params
from wheelset_mj.sim.profile_contact import profile_setup_of, resolve_profile


def test_relative_profile_paths_resolve_beside_the_parameter_file(tmp_path, monkeypatch):
    folder = tmp_path / "sets"
    folder.mkdir()
    shutil.copy(ROOT / "models" / "profiles" / "MBench_S1002_v3.prw", folder / "my_wheel.prw")
    shutil.copy(ROOT / "models" / "profiles" / "MBench_UIC60_v3.prr", folder / "my_rail.prr")
    text = (ROOT / "models" / "params" / "s1002_uic60.toml").read_text(encoding="utf-8")
    text = text.replace('"MBench_S1002_v3.prw"', '"my_wheel.prw"')
    text = text.replace('"MBench_UIC60_v3.prr"', '"my_rail.prr"')
    assert '"my_wheel.prw"' in text and '"my_rail.prr"' in text
    (folder / "mine.toml").write_text(text, encoding="utf-8")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    params = load_params(folder / "mine.toml").with_overrides(["material.friction_coefficient=0.3"])
    assert resolve_profile("my_wheel.prw", params.source) == folder / "my_wheel.prw"
    mine, shipped = profile_setup_of(params), profile_setup_of(load_params("s1002_uic60"))
    for name in ("rolling_radius", "wheel_offset", "rail_offset"):  # the same profiles' geometry
        assert getattr(mine, name) == getattr(shipped, name)
