"""The report's studies kept on disk (``wheelset_mj.output.report.study_cache``): read back
only for the same name, parameters, code and data; anything else computes again."""

from __future__ import annotations

from pathlib import Path

import pytest

from wheelset_mj.config.params import reference_params
from wheelset_mj.output.report import study_cache
from wheelset_mj.output.report.study_cache import StudyCache, study_key


def _counting(value: object, calls: list[int]):
    def compute() -> object:
        calls.append(1)
        return value

    return compute


def test_a_kept_study_is_read_back_and_not_computed(tmp_path: Path):
    calls: list[int] = []
    params = reference_params()
    first = StudyCache(tmp_path).get("tables", params, _counting({"v": [1.5, 2.5]}, calls))
    again = StudyCache(tmp_path)
    second = again.get("tables", params, _counting({"v": "other"}, calls))
    assert second == first == {"v": [1.5, 2.5]} and len(calls) == 1
    assert again.hits == ["tables"]
    assert "tables" in again.timings()


def test_other_parameters_name_or_code_compute_again(tmp_path: Path, monkeypatch):
    calls: list[int] = []
    params = reference_params()
    cache = StudyCache(tmp_path)
    cache.get("tables", params, _counting(1, calls))
    heavier = params.with_support("rollers")
    assert cache.get("tables", heavier, _counting(2, calls)) == 2
    assert cache.get("geometry", params, _counting(3, calls)) == 3
    key = study_key("tables", params)
    monkeypatch.setattr(study_cache, "code_digest", lambda: "edited")
    assert study_key("tables", params) != key
    assert cache.get("tables", params, _counting(4, calls)) == 4
    assert len(calls) == 4


def test_reuse_off_computes_and_an_unreadable_record_computes_again(tmp_path: Path):
    calls: list[int] = []
    params = reference_params()
    StudyCache(tmp_path).get("tables", params, _counting(1, calls))
    assert StudyCache(tmp_path, enabled=False).get("tables", params, _counting(2, calls)) == 2
    path = StudyCache(tmp_path).path("tables", params)
    path.write_bytes(b"\x80\x05truncated")
    assert StudyCache(tmp_path).get("tables", params, _counting(3, calls)) == 3
    assert StudyCache(tmp_path).get("tables", params, _counting(4, calls)) == 3
    assert len(calls) == 3
    assert not list(path.parent.glob("*.tmp"))


def test_the_code_digest_covers_code_and_data(tmp_path: Path, monkeypatch):
    """A changed data file changes the digest (the data folder is part of it)."""
    import shutil

    from wheelset_mj.config import files

    data = tmp_path / "data"
    shutil.copytree(files.data_path(), data)
    monkeypatch.setattr(study_cache, "data_path", lambda: data)
    study_cache.code_digest.cache_clear()
    try:
        before = study_cache.code_digest()
        target = data / "params" / "paper_dicone.toml"
        target.write_text(target.read_text() + "\n# edited\n")
        study_cache.code_digest.cache_clear()
        assert study_cache.code_digest() != before
    finally:
        study_cache.code_digest.cache_clear()


@pytest.mark.slow
def test_a_rerun_with_nothing_changed_reuses_every_study(compare_run, study_params):
    """The session's report folder made again (two workers asked for, none needed): every
    study read back, the same sections and the same figures, byte for byte, as the session's
    report."""
    from wheelset_mj.output.report.report import make_report

    first = compare_run.report
    figures = {path: path.read_bytes() for path in first.figures}
    again = make_report(study_params, compare_run.out_dir, record=False, jobs=2)
    assert again.sections[1:] == first.sections[1:]  # the title holds the time of writing
    assert len(again.reused) == len(again.sections) - 2  # every study (not the title, summary)
    assert first.reused == []
    assert again.figures == first.figures and repr(again.numbers) == repr(first.numbers)
    assert all(path.read_bytes() == figures[path] for path in again.figures)
