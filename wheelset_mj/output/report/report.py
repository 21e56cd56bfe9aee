"""The track-vs-rollers report: ``wheelset-mj compare``.

Everything the project can say about how far the roller rig lies, on one parameter set, written
to ``DIR/report.md`` with its figures (PNG) and recordings (.rrd): the paper's results
(sections 1-6) and the tool's (7-15: real profiles, driven rollers linear and nonlinear, creep
laws against the exact theory, the bogie, scaled rigs, the full car, curves, an irregular track
on track and rigs; each in its own ``section_*`` module). Three
stages, one module each: the computed record (``record``: the numbers), the figures
(``wheelset_mj.output.figures``) and the rendered sections (``sections``: markdown). Every
number is computed when the report is made: the linear stability first (the hunting runs'
speed is taken from it), then every other study side by side on worker processes
(``study_pool``), each section's figures and text made as soon as its study is there.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wheelset_mj.atomic import write_text
from wheelset_mj.config.params import Params
from wheelset_mj.output.report import record as rc
from wheelset_mj.output.report import sections
from wheelset_mj.output.report.record import BOGIE_LOAD
from wheelset_mj.output.report.section_cache import SectionCache, drawn_section, section_key
from wheelset_mj.output.report.study_cache import StudyCache, study_key
from wheelset_mj.output.report.study_pool import (
    Study,
    StudyFailure,
    compute_studies,
    default_workers,
)


@dataclass(frozen=True)
class ExtraSection:
    """A section with its own module: ``compute(params, progress)`` -> record,
    ``render(record, figure_names)`` -> markdown starting ``## title``, and ``plot(record,
    path)`` writing its figure ``figure`` (PNG file name; key ``key`` in ``figure_names``), if
    it has one. ``cost``: about the study's wall time on a quiet machine, computed in one
    process [s] (the order in which the report starts its studies when no former run timed
    them)."""

    name: str
    compute: Callable[..., Any]
    render: Callable[[Any, dict[str, str]], str]
    plot: Callable[[Any, str], Any] | None = None
    key: str = ""
    figure: str = ""
    cost: float = 0.0


EXTRA_NAMES = (
    "real profiles",
    "driven rollers",
    "driven rollers, nonlinear critical speeds",
    "creep laws vs the exact theory",
    "the bogie on track and rollers",
    "scaled rigs and roller radius",
    "the full car on track and on an eight-roller rig",
    "curves on track and their emulation on a rig",
    "one irregular track, on track and on a rig playing it back",
)  # the names of ``EXTRA_SECTIONS``, in their order, known without importing their modules

EXTRA_SECTIONS: tuple[ExtraSection, ...]  # built on first use (``__getattr__``)


def _build_extra_sections() -> tuple[ExtraSection, ...]:
    """Sections 7-15 (``EXTRA_SECTIONS``). Their modules import the simulation (MuJoCo, numba,
    scipy), so they load only when a section is computed or drawn, not when every section is
    kept as drawn (``section_cache``)."""
    from wheelset_mj.output.figures_bogie_section import plot_bogie_section
    from wheelset_mj.output.figures_creep_laws import plot_creep_laws
    from wheelset_mj.output.figures_curves import plot_curves
    from wheelset_mj.output.figures_driven import plot_driven
    from wheelset_mj.output.figures_ride import plot_ride
    from wheelset_mj.output.figures_rig_section import plot_rig_design_section
    from wheelset_mj.output.figures_vehicles import plot_vehicles
    from wheelset_mj.output.report import (
        section_bogie,
        section_creep_laws,
        section_curves,
        section_driven,
        section_driven_nonlinear,
        section_profiles,
        section_ride,
        section_rig_design,
        section_vehicles,
    )

    extras = (
        ExtraSection(
            EXTRA_NAMES[0],
            section_profiles.compute,
            section_profiles.render,
            section_profiles.write_figure,
            section_profiles.FIGURE,
            "profiles_conicity.png",
            cost=3.0,
        ),
        ExtraSection(
            EXTRA_NAMES[1],
            section_driven.compute,
            section_driven.render,
            plot_driven,
            section_driven.FIGURE,
            "driven_rollers.png",
            cost=13.0,
        ),
        ExtraSection(
            EXTRA_NAMES[2],
            section_driven_nonlinear.compute,
            section_driven_nonlinear.render,
            cost=27.0,
        ),
        ExtraSection(
            EXTRA_NAMES[3],
            section_creep_laws.compute,
            section_creep_laws.render,
            plot_creep_laws,
            "creep_laws",
            "creep_laws.png",
            cost=11.0,
        ),
        ExtraSection(
            EXTRA_NAMES[4],
            section_bogie.compute,
            section_bogie.render,
            plot_bogie_section,
            section_bogie.FIGURE,
            "bogie.png",
            cost=60.0,
        ),
        ExtraSection(
            EXTRA_NAMES[5],
            section_rig_design.compute,
            section_rig_design.render,
            plot_rig_design_section,
            section_rig_design.FIGURE,
            "rig_design.png",
            cost=12.0,
        ),
        ExtraSection(
            EXTRA_NAMES[6],
            section_vehicles.compute,
            section_vehicles.render,
            plot_vehicles,
            section_vehicles.FIGURE,
            "vehicles.png",
            cost=8.0,
        ),
        ExtraSection(
            EXTRA_NAMES[7],
            section_curves.compute,
            section_curves.render,
            plot_curves,
            section_curves.FIGURE,
            "curves.png",
            cost=9.0,
        ),
        ExtraSection(
            EXTRA_NAMES[8],
            section_ride.compute,
            section_ride.render,
            plot_ride,
            section_ride.FIGURE,
            "ride.png",
            cost=27.0,
        ),
    )
    return extras


def _extra_sections() -> tuple[ExtraSection, ...]:
    """``EXTRA_SECTIONS`` as it is now (a test may have substituted its own), built if not yet."""
    if "EXTRA_SECTIONS" not in globals():
        globals()["EXTRA_SECTIONS"] = _build_extra_sections()
    return globals()["EXTRA_SECTIONS"]


def _extra_names() -> tuple[str, ...]:
    """The names of ``EXTRA_SECTIONS`` without building it (a substituted tuple's own)."""
    built = globals().get("EXTRA_SECTIONS")
    return EXTRA_NAMES if built is None else tuple(x.name for x in built)


def __getattr__(name: str) -> Any:
    """``EXTRA_SECTIONS`` built on first use (PEP 562)."""
    if name == "EXTRA_SECTIONS":
        return _extra_sections()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def numbered(markdown: str, number: int) -> str:
    """``markdown`` with its leading ``## title`` numbered ``## number. title``."""
    head, _, rest = markdown.partition("\n")
    if not head.startswith("## "):
        raise ValueError(f"a report section must start with '## ', got {head[:40]!r}")
    return f"## {number}. {head[3:]}\n{rest}"


@dataclass
class Report:
    """The report's sections (markdown), the files written and the headline numbers."""

    out_dir: Path
    sections: list[str] = field(default_factory=list)
    figures: list[Path] = field(default_factory=list)
    recordings: list[Path] = field(default_factory=list)
    numbers: dict[str, Any] = field(default_factory=dict)
    reused: list[str] = field(default_factory=list)  # studies read back (``study_cache``)
    failed: list[StudyFailure] = field(default_factory=list)  # studies that gave no record

    def markdown(self) -> str:
        """The whole report as markdown."""
        return "\n\n".join(self.sections) + "\n"

    def figure(self, name: str) -> str:
        """The path of figure ``name`` in the report folder, listed; returned as a string."""
        path = self.out_dir / name
        self.figures.append(path)
        return str(path)


FIRST_NAMES = (
    "Tables 1-4",
    "geometry and creepages",
    "linear stability",
    "hunting simulations",
    "contact patches",
    "nonlinear hunting",
)  # the studies of sections 1-6, in their order

# about the wall time of each of the first six studies in one process, quiet machine [s]
COSTS = {
    "Tables 1-4": 0.5,
    "geometry and creepages": 0.1,
    "linear stability": 0.1,
    "hunting simulations": 2.0,
    "contact patches": 0.1,
    "nonlinear hunting": 53.0,
}


def make_report(
    params: Params,
    out_dir: str | Path,
    record: bool = True,
    progress: Callable[[str], None] | None = None,
    reuse: bool = True,
    jobs: int | None = None,
) -> Report:
    """Run every section and write ``out_dir/report.md``; returns the ``Report``.

    ``reuse``: keep the sections a former run in ``out_dir`` drew for the same study, drawing
    code and options (``section_cache``: nothing drawn, no study read), and read back the
    studies it kept for the same parameters, code and data (``study_cache``; only their figures
    and text are made again); False computes every study and draws every section. ``jobs``:
    worker processes computing the studies side by side (``study_pool``; None: one per core; 1:
    one after another in this process); the numbers do not depend on it. A study that gave no
    record (its worker died, it raised) is a section saying so, listed in ``failed``; the
    others are complete.

    ``numbers``: ``creepage_factor`` {paper, exact} [-], ``critical_speeds_kmh`` {case: per
    load [km/h]}, ``hunting_indices`` {run: wheelset_mj.analysis.indices summary}.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    report = Report(out_dir=out)
    studies = StudyCache(out, enabled=reuse)
    drawn = SectionCache(out, enabled=reuse)
    start = time.perf_counter()
    estimates = studies.timings()
    number = {name: k for k, name in enumerate((*FIRST_NAMES, *_extra_names()), 1)}
    made: dict[int, _Section] = {}
    keys: dict[str, str] = {}  # {section name: its key in ``drawn``}
    render_seconds = 0.0

    def kept(name: str, key: Any) -> _Section | None:
        """Section ``name`` as a former run drew it from study key ``key``, if it is kept."""
        keys[name] = section_key(name, study_key(name, key), (number[name],))
        found = drawn.read(name, keys[name])
        if found is None:
            return None
        made[number[name]] = _Section(
            found.text, [out / f for f, _ in found.figures], list(found.recordings), found.numbers
        )
        return made[number[name]]

    stability = Study("linear stability", params, rc.compute_stability, (params,))
    later: dict[str, Any] = {}
    section = kept(stability.name, stability.key)
    if section is not None:
        table = section.numbers["critical_speeds_kmh"]
    else:
        later = _records([stability], studies, 1, progress, estimates, None)  # the hunting
        rec = later[stability.name]  # runs' speed is taken from it
        table = {} if isinstance(rec, StudyFailure) else rec.table()
    speed = rc.hunting_speed(table)
    first = [
        Study("Tables 1-4", params, rc.compute_tables, (params,)),
        Study("geometry and creepages", params, rc.compute_geometry, (params,)),
        Study(
            "hunting simulations",
            (params, speed, record),
            rc.compute_hunting,
            (params, speed, out, record),
            progress=True,
        ),
        Study("contact patches", params, rc.compute_patches, (params,)),
        Study("nonlinear hunting", params, rc.compute_bifurcation, (params,), progress=True),
    ]
    first = [s for s in first if kept(s.name, s.key) is None]
    extra_names = [x for x in _extra_names() if kept(x, params) is None]
    extras = _extra_sections() if extra_names else ()  # their modules: only to draw one
    plan = [dataclasses.replace(s, cost=COSTS.get(s.name, 0.0)) for s in first]
    plan += [
        Study(x.name, params, x.compute, (params,), True, x.cost)
        for x in extras
        if x.name in extra_names
    ]

    def make(name: str, rec: Any) -> None:
        """Section ``name``'s figures and text, kept in ``drawn`` unless its study failed."""
        k = number[name]
        extra = extras[k - len(FIRST_NAMES) - 1] if k > len(FIRST_NAMES) else None
        made[k] = section = _make_section(_SectionTask(out, k, rec, extra))
        if not isinstance(rec, StudyFailure):
            drawing = drawn_section(
                section.text, section.figures, section.recordings, section.numbers
            )
            drawn.keep(name, keys[name], drawing)

    def render(name: str, rec: Any) -> None:
        """Section ``name``'s figures and text, as soon as its study is there."""
        nonlocal render_seconds
        begin = time.perf_counter()
        if isinstance(rec, StudyFailure):
            report.failed.append(rec)
        make(name, rec)
        render_seconds += time.perf_counter() - begin

    workers = (default_workers() if jobs is None else jobs) if plan else 1
    later.update(_records(plan, studies, workers, progress, estimates, render))
    begin = time.perf_counter()
    report.failed.extend(r for r in later.values() if isinstance(r, StudyFailure))
    for name, rec in later.items():  # the studies read back: made here (on two workers their
        make(name, rec)  # start-up cost what they saved)
    render_seconds += time.perf_counter() - begin
    order = [made[k] for k in sorted(made)]
    report.failed.sort(key=lambda f: number[f.name])
    report.reused = [*drawn.hits, *studies.hits]
    report.figures = [f for m in order for f in m.figures]
    report.recordings = [r for m in order for r in m.recordings]
    for m in order:
        report.numbers.update(m.numbers)
    report.sections = [sections.title(params), sections.summary(report.numbers)]  # the answer
    report.sections += [m.text for m in order]  # first, then the sections in their order
    path = out / "report.md"
    write_text(path, report.markdown(), "--out")
    reused = f", {len(report.reused)} studies reused" if report.reused else ""
    if drawn.hits:
        n = len(drawn.restored)
        restored = f", {n} figure{'s' * (n != 1)} copied back" if n else ""
        reused += f" ({len(drawn.hits)} sections kept as drawn{restored})"
    failed = f", {len(report.failed)} FAILED" if report.failed else ""
    rc.log(
        f"compare: wrote {path} in {time.perf_counter() - start:.1f} s (figures and text "
        f"{render_seconds:.1f} s){reused}{failed}",
        progress,
    )
    return report


def _records(
    plan: list[Study],
    cache: StudyCache,
    jobs: int,
    progress: Callable[[str], None] | None,
    estimates: dict[str, float],
    on_record: Callable[[str, Any], None] | None,
) -> dict[str, Any]:
    """Every study of ``plan``: the ones kept in ``cache`` read back (the hunting runs' only
    while their recordings are there) and returned {name: record}; the others computed and
    handed to ``on_record(name, record or StudyFailure)`` as each finishes (returned too when
    ``on_record`` is None)."""
    records: dict[str, Any] = {}
    missing = []
    for study in plan:
        kept = cache.read(study.name, study.key)
        if kept is not None and study.name == "hunting simulations" and not _recorded(kept[0]):
            cache.hits.remove(study.name)
            kept = None  # a recording is gone: computed again
        if kept is None:
            missing.append(study)
        else:
            records[study.name] = kept[0]
    computed = compute_studies(missing, cache, jobs, progress, estimates, on_record)
    if on_record is None:
        records.update(computed)
    return records


@dataclass(frozen=True)
class _SectionTask:
    """One section to make: its number, its study's record (or ``StudyFailure``) and its
    ``ExtraSection`` (None for sections 1-6)."""

    out_dir: Path
    number: int
    record: Any
    extra: ExtraSection | None


@dataclass(frozen=True)
class _Section:
    """A section made: its markdown, the files it wrote and the numbers it gives."""

    text: str
    figures: list[Path]
    recordings: list[Path]
    numbers: dict[str, Any]


def _make_section(task: _SectionTask) -> _Section:
    """The figures and markdown of one section."""
    scratch = Report(out_dir=task.out_dir)
    if isinstance(task.record, StudyFailure):
        text = _failed_section(task.number, task.record)
    elif task.extra is None:
        text = FIRST_SECTIONS[task.number - 1](scratch, task.record)
    else:
        text = _extra_section(scratch, task.extra, task.record, task.number)
    return _Section(text, scratch.figures, scratch.recordings, scratch.numbers)


def _recorded(rec: rc.HuntingRecord) -> bool:
    return all(r.recording is None or r.recording.is_file() for r in rec.runs)


def _failed_section(number: int, failure: StudyFailure) -> str:
    return (
        f"## {number}. {failure.name[0].upper()}{failure.name[1:]}: not computed\n\n"
        f"This study gave no result: {failure.message}. The other sections are complete; "
        "the next `wheelset-mj compare` into this folder computes it again and reuses the rest."
    )


def _tables(report: Report, rec: rc.TablesRecord) -> str:
    return sections.section_tables(rec)


def _geometry(report: Report, rec: rc.GeometryRecord) -> str:
    report.numbers["creepage_factor"] = {"paper": rec.factor_paper, "exact": rec.factor_exact}
    return sections.section_geometry(rec)


def _stability(report: Report, rec: rc.StabilityRecord) -> str:
    from wheelset_mj.output import figures

    report.numbers["critical_speeds_kmh"] = rec.table()
    figures.plot_stability(rec.plotted, report.figure("stability.png"))
    return sections.section_stability(rec, "stability.png")


def _hunting(report: Report, rec: rc.HuntingRecord) -> str:
    from wheelset_mj.output import figures

    report.recordings.extend(r.recording for r in rec.runs if r.recording is not None)
    report.numbers["hunting_indices"] = {r.label: r.indices for r in rec.runs}
    figures.plot_hunting(rec.runs, rec.speed, report.figure("hunting.png"))
    return sections.section_hunting(rec, "hunting.png")


def _patches(report: Report, rec: rc.PatchesRecord) -> str:
    from wheelset_mj.output import figures

    figures.plot_contact_patches(rec.cases, report.figure("contact_patches.png"))
    return sections.section_patches(rec, "contact_patches.png")


def _bifurcation(report: Report, rec: rc.BifurcationRecord) -> str:
    from wheelset_mj.output import figures

    names = {}
    for kinematics, results in rec.results.items():
        names[kinematics] = f"bifurcation_{kinematics}.png"
        figures.plot_bifurcation(results, report.figure(names[kinematics]))
    return sections.section_bifurcation(rec, names)


FIRST_SECTIONS: tuple[Callable[[Report, Any], str], ...] = (
    _tables,
    _geometry,
    _stability,
    _hunting,
    _patches,
    _bifurcation,
)  # sections 1-6, in their order (``record``)


def _extra_section(report: Report, section: ExtraSection, rec: Any, number: int) -> str:
    names = {}
    if section.plot is not None:
        section.plot(rec, report.figure(section.figure))
        names[section.key] = section.figure
    return numbered(section.render(rec, names), number)


def stderr_progress(message: str) -> None:
    """Progress lines on the terminal (stderr)."""
    print(message, file=sys.stderr, flush=True)


__all__ = [
    "BOGIE_LOAD",
    "COSTS",
    "EXTRA_SECTIONS",
    "Report",
    "make_report",
    "numbered",
    "stderr_progress",
]
