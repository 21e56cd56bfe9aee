"""The report's sections kept as drawn (``wheelset_mj.output.report.section_cache``): a rerun
with nothing changed draws nothing and leaves every file as it was; a changed study key or
drawing digest draws again; a figure that is gone is copied back; a full disk keeps nothing
half written."""

from __future__ import annotations

import errno
import os
import shutil
from pathlib import Path
from typing import Any

import pytest

from tests.paths import ROOT
from wheelset_mj.output.report import section_cache
from wheelset_mj.output.report.section_cache import (
    COPIES,
    FOLDER,
    Drawn,
    SectionCache,
    drawn_section,
    section_key,
)

HEAVY = (
    "mujoco",
    "matplotlib",
    "scipy.optimize",
    "scipy.signal",
    "scipy.stats",
    "contact_plugin.component",
    "wheelset_mj.sim.simulation",
    "wheelset_mj.analysis.hunting",
    *(
        f"wheelset_mj.output.report.{path.stem}"
        for path in sorted((ROOT / "wheelset_mj" / "output" / "report").glob("section_*.py"))
        if path.stem != "section_cache"
    ),
)  # what a rerun with every section kept has no use for (every section module)
PNG = b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 8  # any bytes: the cache never parses them


def _drawn(out: Path, name: str = "a.png", data: bytes = PNG) -> Drawn:
    """A section drawn into ``out``: one figure, its text and a number."""
    (out / name).write_bytes(data)
    return drawn_section("## 7. A section\n\ntext", [out / name], [], {"factor": [1.5, None]})


def test_a_kept_section_is_read_back_and_its_figure_left_untouched(tmp_path: Path):
    drawn = _drawn(tmp_path)
    SectionCache(tmp_path).keep("a section", "k1", drawn)
    figure = tmp_path / "a.png"
    before = figure.stat().st_mtime_ns
    again = SectionCache(tmp_path)
    assert again.read("a section", "k1") == drawn
    assert again.hits == ["a section"] and again.restored == []
    assert figure.read_bytes() == PNG and figure.stat().st_mtime_ns == before  # not rewritten
    assert again.read("a section", "k2") is None  # another key: drawn
    assert SectionCache(tmp_path, enabled=False).read("a section", "k1") is None  # --recompute


def test_a_deleted_or_edited_figure_is_copied_back(tmp_path: Path):
    SectionCache(tmp_path).keep("a section", "k", _drawn(tmp_path))
    figure = tmp_path / "a.png"
    figure.unlink()
    cache = SectionCache(tmp_path)
    assert cache.read("a section", "k") is not None
    assert figure.read_bytes() == PNG and cache.restored == [figure]
    figure.write_bytes(b"edited by hand")
    assert SectionCache(tmp_path).read("a section", "k") is not None
    assert figure.read_bytes() == PNG
    assert [p.name for p in tmp_path.iterdir() if ".tmp" in p.name] == []


def test_a_figure_without_a_sound_copy_or_a_gone_recording_is_drawn_again(tmp_path: Path):
    drawn = _drawn(tmp_path)
    SectionCache(tmp_path).keep("a section", "k", drawn)
    (tmp_path / "a.png").unlink()
    copy = tmp_path / FOLDER / COPIES / f"{drawn.figures[0][1]}.png"
    copy.write_bytes(PNG[:100])  # cut short (a crash before the bytes reached the disk)
    assert SectionCache(tmp_path).read("a section", "k") is None
    assert not (tmp_path / "a.png").exists()
    recording = tmp_path / "run.rrd"
    recording.write_bytes(b"rrd")
    listed = drawn_section("## 4. Hunting", [], [recording], {})
    SectionCache(tmp_path).keep("hunting", "k", listed)
    assert SectionCache(tmp_path).read("hunting", "k") == listed
    recording.unlink()
    assert SectionCache(tmp_path).read("hunting", "k") is None


def test_an_unreadable_entry_is_a_miss(tmp_path: Path):
    cache = SectionCache(tmp_path)
    cache.keep("a section", "k", _drawn(tmp_path))
    cache.path("a section", "k").write_bytes(b"\x80\x05truncated")
    assert SectionCache(tmp_path).read("a section", "k") is None


def test_a_full_disk_keeps_no_part_of_a_section(tmp_path: Path, monkeypatch):
    """Every write refused where the bytes reach the disk: nothing kept, no temporary file
    left, the next run draws the section; a figure that cannot be copied back is the
    report's own one-line error."""
    from wheelset_mj.errors import WheelsetError

    drawn = _drawn(tmp_path)
    real = os.fsync

    def no_space(_fd: int) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "fsync", no_space)
    SectionCache(tmp_path).keep("a section", "k", drawn)
    monkeypatch.setattr(os, "fsync", real)
    assert SectionCache(tmp_path).read("a section", "k") is None
    kept = [p for p in (tmp_path / FOLDER).rglob("*") if p.is_file()]
    assert kept == []
    SectionCache(tmp_path).keep("a section", "k", drawn)
    (tmp_path / "a.png").unlink()
    monkeypatch.setattr(os, "fsync", no_space)
    with pytest.raises(WheelsetError, match=r"--out .*a\.png: cannot write .*No space left"):
        SectionCache(tmp_path).read("a section", "k")
    assert sorted(p.name for p in tmp_path.iterdir()) == [FOLDER]


def test_the_key_covers_study_options_and_drawing(tmp_path: Path, monkeypatch):
    key = section_key("contact patches", "study-key", (5,))
    assert section_key("contact patches", "other study key", (5,)) != key
    assert section_key("contact patches", "study-key", (6,)) != key
    assert section_key("geometry and creepages", "study-key", (5,)) != key
    monkeypatch.setattr(section_cache, "drawing_digest", lambda: "edited drawing code")
    assert section_key("contact patches", "study-key", (5,)) != key


def test_the_drawing_digest_covers_code_libraries_and_matplotlib_configuration(
    tmp_path: Path, monkeypatch
):
    """An edited figure module, another matplotlib, a matplotlibrc or a backend chosen by the
    environment: each gives another digest."""
    code = tmp_path / "output"
    shutil.copytree(ROOT / "wheelset_mj" / "output", code)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("MPLBACKEND", raising=False)
    monkeypatch.setenv("MPLCONFIGDIR", str(tmp_path / "mplconfig"))
    digest = section_cache._drawing_digest  # noqa: SLF001 - the digest of a chosen folder
    before = digest(code)
    style = code / "figure_style.py"
    style.write_text(
        style.read_text().replace("COINCIDE_FRACTION = 2e-3", "COINCIDE_FRACTION = 3e-3")
    )
    edited = digest(code)
    assert edited != before
    versions: dict[str, Any] = {"matplotlib": "0.1"}
    real_version = section_cache._version  # noqa: SLF001
    monkeypatch.setattr(
        section_cache, "_version", lambda lib: versions.get(lib) or real_version(lib)
    )
    other_matplotlib = digest(code)
    monkeypatch.setattr(section_cache, "_version", real_version)
    assert other_matplotlib != edited and digest(code) == edited
    (tmp_path / "matplotlibrc").write_text("lines.linewidth: 3\n")
    assert digest(code) != edited
    (tmp_path / "matplotlibrc").unlink()
    monkeypatch.setenv("MPLBACKEND", "svg")
    assert digest(code) != edited


def _sections_made(monkeypatch) -> list[int]:  # type: ignore[no-untyped-def]
    """The numbers of the sections ``make_report`` draws from here on."""
    from wheelset_mj.output.report import report as report_module

    drawn: list[int] = []
    make = report_module._make_section  # noqa: SLF001

    def counting(task):  # type: ignore[no-untyped-def]
        drawn.append(task.number)
        return make(task)

    monkeypatch.setattr(report_module, "_make_section", counting)
    return drawn


def _files(folder: Path) -> dict[str, tuple[bytes, int]]:
    """{figure: (bytes, modification time [ns])} of a report folder."""
    return {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in folder.glob("*.png")}


def _bytes(folder: Path) -> dict[str, bytes]:
    """{figure: bytes} of a report folder."""
    return {p.name: p.read_bytes() for p in folder.glob("*.png")}


@pytest.mark.slow
def test_a_rerun_with_nothing_changed_draws_nothing(
    compare_run, study_params, tmp_path, monkeypatch
):
    """The session's report folder copied and made again: every section kept as drawn (no
    study read), every figure left as it was, the same text and numbers; then a deleted and
    an edited figure are copied back, and a changed study key draws exactly its section
    again."""
    from wheelset_mj.output.report import report as report_module
    from wheelset_mj.output.report import study_cache

    out = tmp_path / "r"
    shutil.copytree(compare_run.out_dir, out)
    first = compare_run.report
    before = _files(out)
    drawn = _sections_made(monkeypatch)
    again = report_module.make_report(study_params, out, record=False, jobs=2)
    assert drawn == [] and len(again.reused) == len(again.sections) - 2
    assert again.sections[1:] == first.sections[1:]  # the title holds the time of writing
    assert [p.name for p in again.figures] == [p.name for p in first.figures]
    assert repr(again.numbers) == repr(first.numbers)
    assert _files(out) == before  # not one figure rewritten

    (out / "contact_patches.png").unlink()
    (out / "stability.png").write_bytes(b"edited")
    again = report_module.make_report(study_params, out, record=False, jobs=2)
    assert drawn == [] and again.sections[1:] == first.sections[1:]
    assert _bytes(out) == _bytes(compare_run.out_dir)

    real = study_cache.study_key

    def edited(name: str, params: Any) -> str:
        return real(name, params) + ("-edited" if name == "contact patches" else "")

    monkeypatch.setattr(study_cache, "study_key", edited)
    monkeypatch.setattr(report_module, "study_key", edited)
    again = report_module.make_report(study_params, out, record=False, jobs=1)
    assert drawn == [5] and again.sections[1:] == first.sections[1:]
    assert _bytes(out) == _bytes(compare_run.out_dir)


@pytest.mark.slow
def test_changed_drawing_code_draws_every_section_again_the_same(
    compare_run, study_params, tmp_path, monkeypatch
):
    """Another drawing digest (an edited figure module, another matplotlib): every section is
    drawn again from its study, read back (none computed), byte for byte the same figures."""
    from wheelset_mj.output.report import report as report_module

    out = tmp_path / "r"
    shutil.copytree(compare_run.out_dir, out)
    drawn = _sections_made(monkeypatch)
    monkeypatch.setattr(section_cache, "drawing_digest", lambda: "edited drawing code")
    again = report_module.make_report(study_params, out, record=False, jobs=1)
    assert sorted(drawn) == list(range(1, len(again.sections) - 1))
    assert len(again.reused) == len(drawn)  # every study read back, not computed
    assert again.sections[1:] == compare_run.report.sections[1:]
    assert _bytes(out) == _bytes(compare_run.out_dir)


@pytest.mark.slow
def test_a_rerun_with_nothing_changed_imports_no_simulation_and_no_matplotlib(
    compare_run, tmp_path
):
    """``compare`` into the session's report folder (copied), in a process of its own: every
    section kept, and none of MuJoCo, matplotlib, scipy's solvers and filters, the contact
    kernels, the simulation or the section modules imported (the command's stop-signal guard
    still loads numba's event module, ``wheelset_mj.sim.signals``)."""
    import subprocess
    import sys

    out = tmp_path / "r"
    shutil.copytree(compare_run.out_dir, out)
    script = (
        "import sys\n"
        "from wheelset_mj.cli import main\n"
        f"code = main(['compare', '--out', {str(out)!r}, '--no-recordings'])\n"
        f"heavy = sorted(m for m in sys.modules if m.startswith({HEAVY!r}))\n"
        "print(code, heavy)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert done.stdout.splitlines()[-1] == "0 []", done.stdout + done.stderr
    assert "15 studies reused (15 sections kept as drawn)" in done.stderr
