"""The report's studies side by side (``wheelset_mj.output.report.study_pool``): the records of
two worker processes are the serial ones, byte for byte; each is kept as it finishes; a study
whose worker dies or which raises is reported by name while the others are kept; an input error
stops the map; a stop signal keeps the finished studies and says how many."""

from __future__ import annotations

import os
import pickle
import signal
import time
from pathlib import Path

import numpy as np
import pytest

from wheelset_mj.errors import ScenarioError
from wheelset_mj.output.report.study_cache import StudyCache
from wheelset_mj.output.report.study_pool import Study, StudyFailure, compute_studies

# ---- toy studies (top level: picklable by reference when the workers are spawned) ------------


def _spectrum(seed: int, n: int) -> dict[str, np.ndarray]:
    """A deterministic record with floating-point work in it: the periodogram of a seeded
    random walk."""
    walk = np.cumsum(np.random.default_rng(seed).standard_normal(n))
    return {"walk": walk, "power": np.abs(np.fft.rfft(walk - walk.mean())) ** 2}


def _logged(seed: int, progress) -> float:  # noqa: ANN001 - the report's progress callback
    if progress is not None:
        progress(f"toy {seed}")
    return float(seed) ** 0.5


def _die(_: int) -> None:
    os.kill(os.getpid(), signal.SIGKILL)  # as the OOM killer would


def _raise(_: int) -> None:
    raise RuntimeError("a bug in the study")


def _refuse(_: int) -> None:
    raise ScenarioError("speed must be > 0")


def _stop_the_parent(_: int) -> None:
    time.sleep(0.5)  # the other study is finished and kept by then
    os.kill(os.getppid(), signal.SIGINT)
    time.sleep(60.0)  # killed by the parent


TOYS = (
    Study("walk", (1, 4096), _spectrum, (1, 4096), cost=1.0),
    Study("longer walk", (2, 8192), _spectrum, (2, 8192), cost=2.0),
    Study("root", 9, _logged, (9,), progress=True),
)


def _finished(lines: list[str]) -> list[str]:
    """The studies of the progress lines "compare: [k/n] name: ...", in their order."""
    return [x.split("] ", 1)[1].split(":")[0] for x in lines if x.startswith("compare: [")]


def _pickled(records: dict[str, object]) -> dict[str, bytes]:
    return {
        name: pickle.dumps(rec, protocol=pickle.HIGHEST_PROTOCOL) for name, rec in records.items()
    }


@pytest.mark.slow  # starts worker processes
def test_two_workers_give_the_serial_records_byte_for_byte_and_keep_each(tmp_path: Path):
    serial = compute_studies(TOYS, StudyCache(tmp_path / "serial"), jobs=1)
    lines: list[str] = []
    cache = StudyCache(tmp_path / "pool")
    pooled = compute_studies(TOYS, cache, jobs=2, progress=lines.append)
    assert _pickled(pooled) == _pickled(serial)
    assert serial["root"] == 3.0
    kept = StudyCache(tmp_path / "pool")
    for study in TOYS:
        record = kept.read(study.name, study.key)
        assert record is not None and pickle.dumps(record[0]) == pickle.dumps(pooled[study.name])
    assert set(kept.timings()) == {s.name for s in TOYS}
    assert lines[0] == "compare: computing 3 studies on 2 processes, the longest first"
    assert sorted(_finished(lines)) == sorted(s.name for s in TOYS)
    assert all("computed in" in x for x in lines if x.startswith("compare: ["))


def test_the_longest_study_starts_first_by_the_last_run_or_its_cost(tmp_path: Path):
    lines: list[str] = []
    compute_studies(TOYS, StudyCache(tmp_path), jobs=1, progress=lines.append)
    assert _finished(lines) == ["longer walk", "walk", "root"]
    lines.clear()
    estimates = {"root": 10.0, "walk": 0.1}
    compute_studies(TOYS, StudyCache(tmp_path), 1, lines.append, estimates)
    assert _finished(lines) == ["root", "longer walk", "walk"]


def test_a_study_that_raises_is_named_and_the_others_are_kept(tmp_path: Path):
    studies = (*TOYS[:2], Study("broken", 0, _raise, (0,)))
    out = compute_studies(studies, StudyCache(tmp_path), jobs=1)
    failure = out.pop("broken")
    assert isinstance(failure, StudyFailure) and failure.name == "broken"
    assert failure.message == "RuntimeError: a bug in the study"
    assert set(out) == {"walk", "longer walk"}
    assert StudyCache(tmp_path).read("broken", 0) is None
    assert StudyCache(tmp_path).read("walk", (1, 4096)) is not None


@pytest.mark.slow  # starts worker processes
def test_a_worker_that_dies_loses_only_its_own_study(tmp_path: Path):
    lines: list[str] = []
    studies = (*TOYS[:2], Study("killed", 0, _die, (0,), cost=5.0))
    out = compute_studies(studies, StudyCache(tmp_path), jobs=2, progress=lines.append)
    failure = out.pop("killed")
    assert isinstance(failure, StudyFailure) and "worker process died" in failure.message
    assert _pickled(out) == _pickled({s.name: s.run(None) for s in TOYS[:2]})
    assert any("killed: FAILED (worker process died" in line for line in lines)


def test_an_input_error_stops_the_map(tmp_path: Path):
    with pytest.raises(ScenarioError, match="speed must be > 0"):
        compute_studies((Study("refused", 0, _refuse, (0,)),), StudyCache(tmp_path), jobs=1)


@pytest.mark.slow  # starts worker processes
def test_a_stop_signal_keeps_the_finished_studies_and_says_how_many(tmp_path: Path):
    lines: list[str] = []
    studies = (Study("stopper", 0, _stop_the_parent, (0,), cost=9.0), TOYS[0])
    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        compute_studies(studies, StudyCache(tmp_path), jobs=2, progress=lines.append)
    assert time.perf_counter() - start < 30.0  # the stopper's worker was killed, not awaited
    assert StudyCache(tmp_path).read("walk", (1, 4096)) is not None
    assert StudyCache(tmp_path).read("stopper", 0) is None
    assert lines[-1].startswith("compare: stopped: 1 of 2 studies finished and kept in ")
