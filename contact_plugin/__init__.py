"""The local contact problem (Hertz, Kalker's linear theory, FASTSIM) and the MuJoCo callback.

The modules ``hertz``, ``kalker``, ``fastsim`` and ``creep`` are pure numerics: they import
neither mujoco, rerun nor wheelset_mj (an import-linter contract holds this).
"""
