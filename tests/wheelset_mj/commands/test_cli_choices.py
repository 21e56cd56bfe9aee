"""The CLI's choices are the Enums' values: a law, kinematics, support or drive added to its
Enum is offered by every command at once, and no command offers one the code lacks."""

from __future__ import annotations

import argparse

from contact_plugin import CreepModel, GeometryModel, SupportKind
from wheelset_mj.cli import build_parser
from wheelset_mj.config.rig import DriveKind


def _choices(command: str, dest: str) -> set[str]:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    action = next(a for a in sub.choices[command]._actions if a.dest == dest)
    assert action.choices is not None
    return set(action.choices)


def test_choices_are_the_enums_values():
    kinematics = {g.value for g in GeometryModel}
    for command in ("simulate", "bifurcation", "geometry", "scale", "stability"):
        assert _choices(command, "kinematics") == kinematics, command
    for command in ("simulate", "traction", "patch", "stability"):
        assert _choices(command, "support") == {k.value for k in SupportKind}, command
    assert _choices("bifurcation", "creep_model") == {m.value for m in CreepModel}
    simulation_laws = {m.value for m in CreepModel} - {CreepModel.VERMEULEN_JOHNSON.value}
    assert _choices("simulate", "creep_model") == simulation_laws
    assert _choices("traction", "creep_model") == simulation_laws
    assert _choices("traction", "drive") == {d.value for d in DriveKind}
