"""Package data of ``wheelset_mj`` (installed as ``wheelset_mj.scenarios``): the shipped
scenario files of ``wheelset-mj simulate``, found by name (``simulate hunting_rollers``) through
``wheelset_mj.config.files.scenario_path``. No code lives here."""
