"""``compare --out`` and ``bifurcation --out`` on a full disk: the command stops in one line
naming the file the disk refused, exit 2, and no finished work is lost: the report's studies
computed before it stay in its study cache (the next run reuses them), the sweep's finished
runs stay in its results file (``--resume`` finishes the sweep and draws the diagram without
running them again); an old file is left as it was and no temporary file is left behind.

A full disk is ENOSPC where the bytes reach the disk (``os.fsync``: every atomic write and
every line of a results file goes through it), raised here for chosen files only, so a sweep
can fill its disk part way."""

from __future__ import annotations

import errno
import json
import os
import pickle
from pathlib import Path

import pytest

from tests.faults.helpers import leftovers, one_line_error
from wheelset_mj.cli import main

OLD = "the old file, which must survive\n"


def _refuse_fsync(monkeypatch: pytest.MonkeyPatch, refuse) -> None:  # type: ignore[no-untyped-def]
    """``os.fsync`` raises ENOSPC for a file when ``refuse(path)`` says so (else syncs)."""
    real = os.fsync

    def fsync(fd: int) -> None:
        if refuse(os.readlink(f"/proc/self/fd/{fd}")):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(fd)

    monkeypatch.setattr(os, "fsync", fsync)


SWEEP = ["bifurcation", "--speeds", "60:70:10", "--duration", "0.5", "--jobs", "1"]
SWEEP += ["--method", "sweep", "--creep-model", "saturated"]


def _runs(path: Path) -> list[dict]:
    """The run lines of a results file, each a whole JSON record (the header dropped)."""
    lines = path.read_text().splitlines()
    assert json.loads(lines[0])["format"] == "wheelset-mj hunting runs"
    return [json.loads(line) for line in lines[1:]]


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/fd").is_dir(), reason="reads /proc/self/fd")
def test_bifurcation_out_on_a_full_disk_keeps_every_finished_run(tmp_path, capsys, monkeypatch):
    out = tmp_path / "bif"
    out.mkdir()
    png = out / "bifurcation_track_exact_saturated_sweep.png"
    jsonl = png.with_suffix(".jsonl")
    png.write_text(OLD)
    synced = {"lines": 0}

    def mid_sweep(name: str) -> bool:  # the header and two runs fit, the third does not
        if name.endswith(".jsonl"):
            synced["lines"] += 1
            return synced["lines"] > 3
        return False

    _refuse_fsync(monkeypatch, mid_sweep)
    code = main([*SWEEP, "--out", str(out)])
    line = one_line_error(capsys.readouterr().err)
    assert code == 2 and str(jsonl) in line and "No space left" in line, line
    assert "2 finished run(s) kept" in line and "--resume" in line
    assert len(_runs(jsonl)) >= 2 and png.read_text() == OLD and leftovers(out) == []
    monkeypatch.undo()

    _refuse_fsync(monkeypatch, lambda name: name.endswith(".png"))  # now the diagram does not fit
    code = main([*SWEEP, "--out", str(out), "--resume"])
    line = one_line_error(capsys.readouterr().err)
    assert code == 2 and line.startswith(f"wheelset-mj: error: --out {png}: cannot write")
    assert f"every run is kept in {jsonl}" in line
    runs = _runs(jsonl)
    assert len(runs) == 4 and len({r["key"] for r in runs}) == 4  # none run twice
    assert all(r["outcome"]["status"] != "failed" for r in runs)
    assert png.read_text() == OLD and leftovers(out) == []
    monkeypatch.undo()

    code = main([*SWEEP, "--out", str(out), "--resume", "--json"])
    assert code == 0, capsys.readouterr().err
    assert len(_runs(jsonl)) == 4  # the diagram drawn from the kept runs alone
    assert png.read_bytes().startswith(b"\x89PNG")


@pytest.mark.slow
def test_compare_out_on_a_full_disk_keeps_the_finished_studies(tmp_path, capsys, full_disk):
    """Every atomic write refused: the report stops at the first figure it draws (the linear
    stability is computed first, then the longest study), in one line naming it and the
    studies kept; those are kept whole and read back without being computed; an old
    report.md is untouched."""
    import re

    from wheelset_mj.config.params import REFERENCE_PARAMS, load_params
    from wheelset_mj.output.report.study_cache import FOLDER, StudyCache

    out = tmp_path / "report"
    out.mkdir()
    (out / "report.md").write_text(OLD)
    code = main(["compare", "--out", str(out), "--no-recordings", "--jobs", "1"])
    line = one_line_error(capsys.readouterr().err)
    assert code == 2, line
    refused = re.match(
        rf"wheelset-mj: error: compare --out {re.escape(str(out))}: (\S+\.png): ", line
    )
    assert refused is not None, line
    assert "cannot write" in line and "No space left" in line
    kept = re.search(rf"(\d+) finished studies are kept in {re.escape(str(out / FOLDER))}", line)
    assert kept is not None and int(kept.group(1)) >= 1, line
    assert len(list((out / FOLDER).glob("*.pkl"))) == int(kept.group(1))
    assert (out / "report.md").read_text() == OLD and not Path(refused.group(1)).exists()
    assert leftovers(out) == [] and leftovers(out / FOLDER) == []
    cache, params = StudyCache(out), load_params(REFERENCE_PARAMS)

    def computed() -> None:
        pytest.fail("a kept study was computed again")

    assert cache.get("linear stability", params, computed) is not None
    assert cache.hits == ["linear stability"]


def test_a_study_the_disk_refuses_leaves_no_partial_file(tmp_path, monkeypatch):
    """A study's record that does not fit is not kept and leaves no part behind; the study's
    result is still returned."""
    from wheelset_mj.output.report import study_cache

    def dump(record, handle, protocol=None):  # type: ignore[no-untyped-def]
        handle.write(b"part of a record")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(study_cache.pickle, "dump", dump)
    cache = study_cache.StudyCache(tmp_path)
    assert cache.get("a study", 1, lambda: {"answer": 42}) == {"answer": 42}
    monkeypatch.setattr(study_cache.pickle, "dump", pickle.dump)
    assert sorted(p.name for p in cache.folder.iterdir()) == ["timings.json"]
