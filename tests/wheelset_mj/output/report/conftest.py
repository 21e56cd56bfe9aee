"""The report's studies, each computed once per test session and shared by the report's tests
(``wheelset-mj compare``) and the section tests.

A section's record is a deterministic function of the parameter set, so the report made with
the session's record of each extra section (``report.EXTRA_SECTIONS``, substituted only for the
parameter set the studies were computed on) is the report ``compare`` writes; the section tests
hold each record against the library's own results.

Every test that uses a study (directly or through another fixture) is marked ``slow`` and put
in the xdist group ``report`` here (``pytest_collection_modifyitems``); this folder's other
tests stay in the fast tier. Under pytest-xdist every worker is a session of its own;
``scripts/test.sh`` runs with ``--dist loadgroup``, so one worker runs the whole group and
computes each study once: no study is duplicated across workers, and no record is pickled to a
file cache or guarded by a lock. The group is one large unit of work, so it is moved to the
front of the run (longest job first) and the other worker runs the rest of the tier meanwhile.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import pytest

from tests.conftest import CliRun, run_cli_in_process
from wheelset_mj.config.params import Params, reference_params
from wheelset_mj.output.report import report as report_module
from wheelset_mj.output.report import (
    section_bogie,
    section_creep_laws,
    section_curves,
    section_driven,
    section_profiles,
    section_ride,
    section_rig_design,
    section_vehicles,
)

GROUP = "report"  # the xdist group of this folder's tests


class Study(NamedTuple):
    """One section's record and the progress messages its ``compute`` logged."""

    record: Any
    messages: tuple[str, ...]


class CompareRun(NamedTuple):
    """One in-process ``wheelset-mj compare --no-recordings --jobs 1``: exit code and streams, the
    ``Report`` that ``make_report`` returned, the output folder."""

    cli: CliRun
    report: report_module.Report
    out_dir: Path


STUDIES = frozenset(
    {
        "profiles_study",
        "driven_study",
        "creep_laws_study",
        "bogie_study",
        "rig_design_study",
        "vehicles_study",
        "curves_study",
        "ride_study",
        "section_studies",
        "compare_run",
    }
)  # the session fixtures below that compute a study


@pytest.hookimpl(tryfirst=True)  # before -m deselects and xdist reads the groups
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Tests using a study: marked ``slow`` and grouped, and moved to the front of the run.

    The reordering is the same in every worker (xdist requires identical collections)."""
    grouped = [i for i in items if STUDIES & set(getattr(i, "fixturenames", ()))]
    for item in grouped:
        item.add_marker(pytest.mark.slow)
        item.add_marker(pytest.mark.xdist_group(GROUP))
    if grouped:
        ids = {id(i) for i in grouped}
        items[:] = grouped + [i for i in items if id(i) not in ids]


def _study(compute: Callable[..., Any]) -> Study:
    messages: list[str] = []
    record = compute(reference_params(), messages.append)
    return Study(record, tuple(messages))


@pytest.fixture(scope="session")
def study_params() -> Params:
    """The parameter set of every study: the shipped reference set (``compare``'s default)."""
    return reference_params()


@pytest.fixture(scope="session")
def profiles_study() -> Study:
    """Section 7, real profiles (the reference set has no [profiles]: S1002 on UIC60)."""
    return _study(section_profiles.compute)


@pytest.fixture(scope="session")
def driven_study() -> Study:
    """Section 8, driven rollers."""
    return _study(section_driven.compute)


@pytest.fixture(scope="session")
def creep_laws_study() -> Study:
    """Section 10, creep laws against Kalker's exact theory."""
    return _study(section_creep_laws.compute)


@pytest.fixture(scope="session")
def bogie_study() -> Study:
    """Section 11, the bogie (the reference set has no [bogie]: the shipped Cooperrider set)."""
    return _study(section_bogie.compute)


@pytest.fixture(scope="session")
def rig_design_study() -> Study:
    """Section 12, scaled rigs and the roller radius."""
    return _study(section_rig_design.compute)


@pytest.fixture(scope="session")
def vehicles_study() -> Study:
    """Section 13, the full car on track and on an eight-roller rig (its own Cooperrider set)."""
    return _study(section_vehicles.compute)


@pytest.fixture(scope="session")
def curves_study() -> Study:
    """Section 14, curves on track and their emulation on a rig."""
    return _study(section_curves.compute)


@pytest.fixture(scope="session")
def ride_study() -> Study:
    """Section 15, one irregular track on track and on rigs playing it back."""
    return _study(section_ride.compute)


@pytest.fixture(scope="session")
def section_studies(
    profiles_study: Study,
    driven_study: Study,
    creep_laws_study: Study,
    bogie_study: Study,
    rig_design_study: Study,
    vehicles_study: Study,
    curves_study: Study,
    ride_study: Study,
) -> dict[str, Study]:
    """The studies by the name of their ``report.EXTRA_SECTIONS`` entry (the nonlinear
    driven-rollers section has no study here: only the report computes it)."""
    modules = {
        section_profiles.compute: profiles_study,
        section_driven.compute: driven_study,
        section_creep_laws.compute: creep_laws_study,
        section_bogie.compute: bogie_study,
        section_rig_design.compute: rig_design_study,
        section_vehicles.compute: vehicles_study,
        section_curves.compute: curves_study,
        section_ride.compute: ride_study,
    }
    extras = report_module.EXTRA_SECTIONS
    return {x.name: modules[x.compute] for x in extras if x.compute in modules}


def _reusing(
    compute: Callable[..., Any], study: Study, params: Params, reused: list[Any]
) -> Callable[..., Any]:
    """``compute`` that returns the study's record for the study's parameter set (and notes it
    in ``reused``)."""

    def reuse(p: Params, progress: Callable[[str], None] | None = None) -> Any:
        if p != params:
            return compute(p, progress)
        reused.append(study.record)
        return study.record

    return reuse


@pytest.fixture(scope="session")
def compare_run(
    tmp_path_factory: pytest.TempPathFactory,
    section_studies: dict[str, Study],
    study_params: Params,
) -> CompareRun:
    """``wheelset-mj compare --out DIR --no-recordings --jobs 1`` in this process, once per
    session, with the session's section studies (computed here: the studies of worker
    processes are ``study_pool``'s tests)."""
    out = tmp_path_factory.mktemp("compare") / "r"
    made: list[report_module.Report] = []
    reused: list[Any] = []
    make_report = report_module.make_report

    def recording_make_report(*args: Any, **kwargs: Any) -> report_module.Report:
        made.append(make_report(*args, **kwargs))
        return made[-1]

    extras = tuple(
        dataclasses.replace(
            x, compute=_reusing(x.compute, section_studies[x.name], study_params, reused)
        )
        if x.name in section_studies
        else x
        for x in report_module.EXTRA_SECTIONS
    )
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(report_module, "EXTRA_SECTIONS", extras)
        patch.setattr(report_module, "make_report", recording_make_report)
        cli = run_cli_in_process(["compare", "--out", str(out), "--no-recordings", "--jobs", "1"])
    assert cli.code == 0, cli.err[-2000:]
    assert len(made) == 1
    assert len(reused) == len(section_studies)  # compare's set is the studies': each one shared
    return CompareRun(cli, made[0], out)
