"""Sub-commands of ``wheelset-mj``; each module defines ``register(subparsers, parent)``, which
adds its parser with ``handler=run``. Add a module's name here to expose it."""

COMMAND_MODULES: tuple[str, ...] = (
    "params",
    "patch",
    "creep_curve",
    "tables",
    "geometry",
    "conicity",
    "simulate",
    "stability",
    "bifurcation",
    "compare",
    "view",
    "scale",
    "rig_design",
    "export",
    "traction",
    "spectrum",
    "curve",
)
