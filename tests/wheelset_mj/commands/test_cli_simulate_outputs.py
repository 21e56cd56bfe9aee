"""``simulate``'s outputs: a missing output folder is created, with a line saying so."""


def test_a_missing_output_folder_is_created_with_a_line_saying_so(run_cli, tmp_path):
    target = tmp_path / "new" / "deeper" / "run.csv"
    run = run_cli(["simulate", "--duration", "0.01", "--csv", target])
    assert run.code == 0, run.err
    assert target.is_file()
    assert f"created folder {target.parent} for --csv" in run.err
