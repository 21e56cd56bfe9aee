"""Options that would change nothing are refused in one line naming the option and what it is
for (``commands.common.INEFFECTIVE_OPTIONS``): ``export`` and ``spectrum`` read their numbers
from the run file (``--params``, ``--set``, ``--support``: six options that were silently
ignored), ``tables`` shows both supports, ``--ramp-rate`` needs ``--method ramp``,
``--polach-set`` the Polach law, ``--seed`` a synthesised irregularity. Where the option does
act, it is accepted."""

from __future__ import annotations

import pytest

from tests.faults.helpers import one_line_error
from wheelset_mj.cli import main

REFUSED = [
    (["export", "run.rrd", "--out", "x.csv", "--params", "paper_dicone"], "export --params"),
    (["export", "run.rrd", "--out", "x.csv", "--set", "wheelset.mass=1"], "export --set"),
    (["export", "run.rrd", "--out", "x.csv", "--support", "rollers"], "export --support"),
    (["spectrum", "run.csv", "--params", "s1002_uic60"], "spectrum --params"),
    (["spectrum", "run.csv", "--set=wheelset.mass=1"], "spectrum --set"),
    (["spectrum", "run.csv", "--support", "track"], "spectrum --support"),
    (["tables", "--support", "rollers"], "tables --support"),
    (["compare", "--vehicle", "bogie", "--recompute"], "compare --recompute"),
    (["bifurcation", "--speeds", "10:20:5", "--ramp-rate", "2"], "bifurcation --ramp-rate"),
    (["patch", "--polach-set", "wet"], "patch --polach-set"),
    (["creep-curve", "--creep-model", "fastsim", "--polach-set", "wet"], "--polach-set"),
    (["simulate", "--creep-model", "linear", "--polach-set", "wet"], "simulate --polach-set"),
    (["simulate", "--seed", "3", "--duration", "0.01"], "simulate --seed"),
]


@pytest.mark.parametrize(("argv", "needle"), REFUSED, ids=[c[1] for c in REFUSED])
def test_an_option_without_effect_is_one_line(argv, needle, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    captured = capsys.readouterr()
    line = one_line_error(captured.err)
    assert needle in line and "no effect" in line and "drop it" in line
    assert captured.out == "" and list(tmp_path.iterdir()) == []


def test_the_same_options_where_they_act_are_accepted(capsys):
    assert main(["patch", "--creep-model", "polach", "--polach-set", "wet", "--json"]) == 0
    assert "no effect" not in capsys.readouterr().err
