"""The fault campaign's areas (``scripts/fault_campaign.py``): each test module of
``tests/faults`` by the area it exercises, and each failure class found by the campaign with
the test that holds it at zero failures (``test_campaign_areas`` checks both lists)."""

from __future__ import annotations

AREAS: dict[str, str] = {
    "test_misc_faults": "CLI bad input",
    "test_ineffective_options_faults": "CLI bad input",
    "test_input_files_faults": "CLI bad input",
    "test_profile_paths_faults": "CLI bad input",
    "test_bounds_faults": "bounds",
    "test_field_bounds_faults": "bounds",
    "test_option_bounds_faults": "bounds",
    "test_en14363_frequency_faults": "bounds",
    "test_friction_limit_faults": "bounds",
    "test_signal_faults": "signals",
    "test_atomic_output_faults": "full disk",
    "test_recording_disk_faults": "full disk",
    "test_writer_faults": "full disk",
    "test_report_sweep_disk_faults": "full disk",
    "test_sweep_faults": "killed workers",
    "test_stability_resume_faults": "killed workers",
    "test_creep_extremes": "numerics",
    "test_status_faults": "numerics",
    "test_profile_timestep": "numerics",
    "test_scaled_profiles_faults": "numerics",
    "test_thread_faults": "Python API",
    "test_user_law_faults": "Python API",
    "test_memory_faults": "Python API",
    "test_crafted_block": "model-file security",
    "test_output_faults": "outputs",
    "test_confined_faults": "outputs",
}
"""Test module (stem) -> area."""

ORDER = (
    "CLI bad input",
    "bounds",
    "signals",
    "full disk",
    "killed workers",
    "numerics",
    "Python API",
    "model-file security",
    "outputs",
)

FAILURE_CLASSES: dict[str, str] = {
    "unstable models reported fine (--speed 1e300, 1e300 stiffness)": (
        "test_field_bounds_faults::test_every_vehicle_number_refuses_absurd_values"
    ),
    "MuJoCo warnings on stdout, MUJOCO_LOG.TXT": (
        "test_status_faults::test_no_mujoco_log_in_the_working_directory"
    ),
    "a pairs block with a pointer, bad ids or offsets": (
        "test_crafted_block::test_crafted_blocks_are_refused_in_one_line_in_a_fresh_process"
    ),
    "a user-law model saved in another process": (
        "test_crafted_block::test_a_user_law_of_this_process_is_accepted_and_a_foreign_address_refused"
    ),
    "a signal during numba's compile swallowed": (
        "test_signal_faults::test_a_stop_signal_anywhere_in_start_up_and_run_stops_cleanly"
    ),
    "the linear law without a friction limit in traction / --axle-torque": (
        "test_friction_limit_faults::test_the_linear_law_stops_as_sliding_where_it_would_pass_mu_n"
    ),
    "one Simulation from two threads": (
        "test_thread_faults::test_a_second_thread_running_the_same_simulation_is_refused"
    ),
    "two outputs on one path": (
        "test_atomic_output_faults::test_two_outputs_on_one_path_are_refused"
    ),
    "export's input as its output": (
        "test_atomic_output_faults::test_export_never_overwrites_its_recording"
    ),
    "writers overwriting without --force": (
        "test_atomic_output_faults::test_an_existing_output_needs_force"
    ),
    "--resume truncating a foreign file": (
        "test_atomic_output_faults::test_resume_refuses_a_foreign_file_and_leaves_it_whole"
    ),
    "--plot DIR writing DIR.png": (
        "test_atomic_output_faults::test_a_plot_folder_gets_a_file_inside_it"
    ),
    "writers on a full disk (tables, --plot, scale, spectrum)": (
        "test_writer_faults::test_a_writer_on_a_full_disk_keeps_the_old_file"
    ),
    "writers into an unwritable folder": (
        "test_writer_faults::test_a_writer_into_an_unwritable_folder_is_one_line_before_computing"
    ),
    "compare and bifurcation --out on a full disk": (
        "test_report_sweep_disk_faults::test_bifurcation_out_on_a_full_disk_keeps_every_finished_run"
    ),
    "export on a full disk": (
        "test_atomic_output_faults::test_export_needs_force_and_survives_a_full_disk"
    ),
    "the free-wheeling rig": "test_misc_faults::test_the_free_wheeling_rig_runs",
    "sweeps exiting 0 when runs failed": (
        "test_misc_faults::test_a_sweep_whose_runs_all_fail_exits_5_with_the_count"
    ),
    "a refused sweep leaving a results file": (
        "test_misc_faults::test_a_refused_sweep_leaves_no_results_file"
    ),
    "bad --scheduler values": (
        "test_misc_faults::test_a_scheduler_that_is_no_address_is_one_line_and_leaves_nothing"
    ),
    "scale's 1:5 S1002 set unusable": (
        "test_scaled_profiles_faults::test_a_short_run_of_the_scaled_set_does_not_derail"
    ),
    "relative profile paths against the working folder": (
        "test_profile_paths_faults::test_relative_profile_paths_resolve_beside_the_parameter_file"
    ),
    "--set bogie.* refused without a way out": (
        "test_field_bounds_faults::test_set_on_a_vehicle_key_says_to_use_a_vehicle_file"
    ),
    "absurd parameter values accepted": (
        "test_field_bounds_faults::test_every_parameter_refuses_absurd_values"
    ),
    "absurd option values accepted": (
        "test_option_bounds_faults::test_absurd_physical_options_are_one_line_errors"
    ),
    "non-UTF-8 TOML": "test_misc_faults::test_a_toml_file_that_is_not_utf8_is_one_line",
    "crafted .rrd files": "test_input_files_faults::test_a_crafted_recording_is_one_line",
    "broken pipes": "test_input_files_faults::test_a_closed_stdout_is_141_on_every_printer",
    "options silently ignored": (
        "test_ineffective_options_faults::test_an_option_without_effect_is_one_line"
    ),
    "a user creep law that raises still completed": (
        "test_user_law_faults::test_a_raising_user_law_fails_the_run_naming_law_and_exception"
    ),
}
"""Failure class -> ``module::test`` (parametrised tests count all their cases)."""
