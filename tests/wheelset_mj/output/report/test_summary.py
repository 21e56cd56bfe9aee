"""The report's summary from its numbers alone (fast: no study): five rows, formatted as the
sections format them, and the relative differences the stability section quotes."""

from wheelset_mj.config.params import reference_params
from wheelset_mj.output.report import sections

NUMBERS = {
    "critical_speeds_kmh": {
        "track": [277.04, 400.0],
        "rollers, exact kinematics": [265.96, 380.0],
        "rollers, paper's kinematics": [222.41, 330.0],
    },
    "creepage_factor": {"paper": 1.51111111, "exact": 1.0123456},
}


def test_summary_rows_are_formatted_as_their_sections():
    text = sections.summary(NUMBERS)
    assert text.startswith("## Summary")
    for cell in ("| 277.0 | 3 |", "| 266.0 | 3 |", "| 222.4 | 3 |", "| 1.5111 | 2 |"):
        assert cell in text
    assert "| 1.0123 | 2 |" in text
    assert "by -4.0 % with the exact kinematics and by -19.7 % with the paper's" in text


def test_summary_without_a_critical_speed_says_so():
    numbers = {**NUMBERS, "critical_speeds_kmh": {"track": [None, None]}}
    assert "| none in range | 3 |" in sections.summary(numbers)


def test_title_names_the_set_without_a_path():
    text = sections.title(reference_params())
    assert "`paper_dicone` (shipped)" in text and "/" not in text.split("Generated")[0][2:]
