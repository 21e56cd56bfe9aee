"""``wheelset-mj compare`` writes the report with every section, its figures, and numbers that
equal the library's own results.

One in-process ``compare`` per session (``compare_run`` of this folder's conftest), with the
extra sections' records shared with the section tests."""

from wheelset_mj.analysis.stability.sweep import analyse


def test_report_sections_figures_and_numbers(compare_run, study_params):
    params = study_params
    report = compare_run.report
    text = (compare_run.out_dir / "report.md").read_text()
    for heading in (
        "## 1. Tables 1-4",
        "## 2. Contact geometry",
        "## 3. Linear stability",
        "## 4. Hunting",
        "## 5. Contact patches",
        "## 6. Nonlinear hunting",
        "## 7. Real profiles",
        "## 8. Driven rollers",
        "## 9. Driven rollers: nonlinear critical speeds",
        "## 10. Creep-force laws against Kalker's exact theory",
        "## 11. The bogie on track and on the four-roller rig",
        "## 12. Scaled rigs",
    ):
        assert heading in text
    for figure in report.figures:
        assert figure.is_file() and figure.stat().st_size > 10_000
    speeds = report.numbers["critical_speeds_kmh"]
    track = analyse(params.with_support("track"), "exact").critical.speed
    rollers_paper = analyse(params.with_support("rollers"), "paper").critical.speed
    assert abs(speeds["track"][0] - 3.6 * track) < 0.05
    assert abs(speeds["rollers, paper's kinematics"][0] - 3.6 * rollers_paper) < 0.05
    assert f"{speeds['track'][0]:.1f}" in text
    factor = report.numbers["creepage_factor"]
    r0, rr = params.wheelset.rolling_radius, params.support.roller_radius
    assert abs(factor["paper"] - (r0 + rr) / rr) < 1e-6  # the paper's eq 78


def test_compare_command_prints_where_it_wrote(compare_run):
    """Exit code 0, the report's path on stdout, each of the 15 studies on stderr as it
    finishes (the linear stability first: the hunting runs' speed is taken from it)."""
    from wheelset_mj.output.report.report import EXTRA_SECTIONS

    code, out, err = compare_run.cli
    assert code == 0, err
    assert "report.md" in out
    finished = [x for x in err.splitlines() if x.startswith("compare: [")]
    assert finished[0].startswith("compare: [1/1] linear stability: computed in ")
    first = ("Tables 1-4", "geometry and creepages", "hunting simulations", "contact patches")
    for name in (*first, "nonlinear hunting", *(x.name for x in EXTRA_SECTIONS)):
        assert sum(1 for x in finished if f"] {name}: computed in " in x) == 1, name
    assert len(finished) == 15
    assert err.splitlines()[-1].startswith("compare: wrote ")


def _summary_rows(text: str) -> list[tuple[str, str, int]]:
    block = text.split("## Summary", 1)[1].split("\n## ", 1)[0]
    rows = [line.split("|")[1:4] for line in block.splitlines() if line.startswith("| ")]
    return [(w.strip(), v.strip(), int(s)) for w, v, s in rows[1:]]


def _section(text: str, number: int) -> str:
    return text.split(f"\n## {number}. ", 1)[1].split("\n## ", 1)[0]


def test_the_summary_comes_first_and_its_numbers_are_the_sections(compare_run):
    """The report opens with five numbers; each is printed, digit for digit, in the section
    the summary names (a test reads both); the parameter set is named, not a path."""
    text = (compare_run.out_dir / "report.md").read_text()
    assert text.index("## Summary") < text.index("## 1. Tables 1-4")
    rows = _summary_rows(text)
    assert len(rows) == 5
    numbers = compare_run.report.numbers
    for what, value, section in rows:
        assert value in _section(text, section), (what, value, section)
    assert rows[0][1] == f"{numbers['critical_speeds_kmh']['track'][0]:.1f}"
    assert rows[3][1] == f"{numbers['creepage_factor']['paper']:.4f}"
    assert str(compare_run.out_dir) not in text and "/models/params/" not in text


def _broken(params, progress=None):  # noqa: ANN001, ARG001 - an ExtraSection's compute
    raise RuntimeError("a bug in the study")


def test_a_failed_study_is_a_section_saying_so_and_the_exit_code_is_1(
    compare_run, tmp_path, monkeypatch, run_cli
):
    """The session's report folder copied (every study kept) with the last section's study
    replaced by one that raises: the report is written with that section saying why, every
    other section as before, and ``compare`` exits 1 naming the study."""
    import dataclasses
    import shutil

    from wheelset_mj.output.report import report as report_module

    out = tmp_path / "r"
    shutil.copytree(compare_run.out_dir, out)
    *kept, last = report_module.EXTRA_SECTIONS
    broken = dataclasses.replace(last, name="a broken study", compute=_broken)
    monkeypatch.setattr(report_module, "EXTRA_SECTIONS", (*kept, broken))
    code, _, err = run_cli(["compare", "--out", out, "--no-recordings", "--jobs", "1"])
    assert code == 1
    assert (
        "wheelset-mj: error: study 'a broken study' not computed: RuntimeError: a bug in the "
        "study" in err
    )
    text = (out / "report.md").read_text()
    assert "## 15. A broken study: not computed\n\nThis study gave no result: RuntimeError" in text
    sections = text.split("\n## ")
    assert sections[2:-1] == (compare_run.out_dir / "report.md").read_text().split("\n## ")[2:-1]


def test_jobs_must_be_at_least_one(run_cli, tmp_path):
    code, _, err = run_cli(["compare", "--out", tmp_path, "--jobs", "0"])
    assert code == 2 and "--jobs must be >= 1, got 0" in err
