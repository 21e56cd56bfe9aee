"""The exit codes of ``wheelset-mj simulate`` as ``--help`` prints them (a module of its own, so
that ``wheelset-mj --help`` shows them without importing the simulation)."""

EXIT_CODES_HELP = """exit codes (simulate):
  0    the run completed
  2    bad input: one line 'wheelset-mj: error: ...' names the field and the fix
  3    the run diverged (non-finite or runaway state, or a MuJoCo instability warning)
  4    the wheelset derailed
  5    an output could not be written (disk full, ...): the run was stopped as 'failed'
  6    a wheel slid (gross sliding: axle or roller torque beyond the adhesion limit)
  130  interrupted by SIGINT (Ctrl-C); 143 by SIGTERM, 129 by SIGHUP
  files written up to the stop are complete and readable in every case"""
