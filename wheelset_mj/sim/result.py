"""What a run gives back: its status and its time series (``Result``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from contact_plugin import WheelOut
from wheelset_mj.atomic import write_with
from wheelset_mj.dofs import Dof
from wheelset_mj.sim.status import RunStatus

WHEEL_SERIES = (
    ("normal_force", WheelOut.N),  # N [N], on the wheel along the contact normal
    ("creep_force_x", WheelOut.TX),  # Tx [N], on the wheel, contact-frame longitudinal
    ("creep_force_y", WheelOut.TY),  # Ty [N], on the wheel, contact-frame lateral
    ("spin_moment", WheelOut.MZ),  # Mz [N m], on the wheel about the contact normal
    ("creepage_x", WheelOut.VX),  # vx [-]
    ("creepage_y", WheelOut.VY),  # vy [-]
    ("spin_creepage", WheelOut.SPIN),  # phi_s [1/m]
    ("contact_x", WheelOut.PX),  # contact point [m], track frame
    ("contact_y", WheelOut.PX + 1),
    ("contact_z", WheelOut.PX + 2),
    ("adhesion_fraction", WheelOut.ADHESION),  # [-], area fraction in adhesion (1 for linear law)
)


POSE_SERIES = (
    ("longitudinal", Dof.LONGITUDINAL),  # u [m]
    ("lateral", Dof.LATERAL),  # v [m]
    ("vertical", Dof.VERTICAL),  # w [m]
    ("roll", Dof.ROLL),  # phi [rad]
    ("yaw", Dof.YAW),  # psi [rad]
)


SERIES_UNITS: dict[str, str] = {
    "time": "s",
    "longitudinal": "m",
    "lateral": "m",
    "vertical": "m",
    "roll": "rad",
    "pitch": "rad",
    "yaw": "rad",
    "spin_rate": "rad/s",
    "normal_force": "N",
    "creep_force_x": "N",
    "creep_force_y": "N",
    "spin_moment": "N m",
    "creepage_x": "-",
    "creepage_y": "-",
    "spin_creepage": "1/m",
    "contact_x": "m",
    "contact_y": "m",
    "contact_z": "m",
    "adhesion_fraction": "-",
}
"""The unit of every series of ``Result`` (SI; "-" dimensionless), by series name."""


def column_unit(column: str) -> str:
    """The unit of a column of ``Result.columns`` (``lateral``, ``normal_force_right``,
    ``axle1/yaw``, ``creepage_x_axle1/left``, ``axle1/spin_rate``)."""
    tail = column.rsplit("/", 1)[-1]  # "<body>/<channel>", "<wheelset>/spin_rate"
    if tail in SERIES_UNITS:
        return SERIES_UNITS[tail]
    for series in sorted(SERIES_UNITS, key=len, reverse=True):  # "<series>_<wheel label>"
        if column.startswith(series + "_"):
            return SERIES_UNITS[series]
    raise KeyError(f"no unit known for column {column!r}")


@dataclass
class Result:
    """Time series of one run (numpy arrays, SI units; per-wheel arrays are (n, 2), column 0 the
    right wheel, column 1 the left) and how it ended."""

    time: np.ndarray  # [s]
    pose: dict[str, np.ndarray]  # longitudinal, lateral, vertical, roll, yaw
    spin_rate: np.ndarray  # wheelset angular velocity about its axle [rad/s]
    wheels: dict[str, np.ndarray]  # see WHEEL_SERIES
    status: RunStatus
    message: str
    steps: int
    wall_time: float  # [s]
    dt: float  # [s]
    speed: float  # V [m/s]
    support: str
    creep_model: str
    kinematics: str
    metadata: dict[str, Any] = field(default_factory=dict)
    # Every body's pose channels by name (longitudinal, lateral, vertical [m], roll, pitch,
    # yaw [rad]; ``wheelset_mj.sim.vehicle_series``): for the single wheelset {"wheelset": ...}
    bodies: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    vehicle: str = "wheelset"  # the vehicle's name
    # The contact pairs' labels, the columns of every ``wheels`` series: ("right", "left")
    # for the single wheelset, ("<wheelset>/right", "<wheelset>/left", ...) for a vehicle
    wheel_labels: tuple[str, ...] = ("right", "left")
    spin_rates: dict[str, np.ndarray] = field(default_factory=dict)  # per wheelset [rad/s]

    @property
    def lateral(self) -> np.ndarray:
        """v [m]."""
        return self.pose["lateral"]

    @property
    def yaw(self) -> np.ndarray:
        """psi [rad]."""
        return self.pose["yaw"]

    @property
    def duration(self) -> float:
        """Simulated time actually covered [s]."""
        return float(self.time[-1]) if self.time.size else 0.0

    @property
    def wheelsets(self) -> tuple[str, ...]:
        """The wheelsets' names, front first (``("wheelset",)`` for the single wheelset)."""
        return tuple(self.spin_rates) if self.spin_rates else ("wheelset",)

    def columns(self) -> dict[str, np.ndarray]:
        """Every series as a flat column. The single wheelset: ``time``, its pose, ``spin_rate``,
        per-wheel series with ``_right`` / ``_left``; a vehicle: ``time``, ``<body>/<channel>``
        for every body, ``<wheelset>/spin_rate``, ``<series>_<wheelset>/<side>``."""
        cols: dict[str, np.ndarray] = {"time": self.time}
        if self.vehicle == "wheelset" and self.wheel_labels == ("right", "left"):
            cols.update(self.pose)
            cols["spin_rate"] = self.spin_rate
            for name, values in self.wheels.items():
                cols[f"{name}_right"] = values[:, 0]
                cols[f"{name}_left"] = values[:, 1]
            return cols
        for body, channels in self.bodies.items():
            for channel, values in channels.items():
                cols[f"{body}/{channel}"] = values
        for name, values in self.spin_rates.items():
            cols[f"{name}/spin_rate"] = values
        for name, values in self.wheels.items():
            for k, label in enumerate(self.wheel_labels):
                cols[f"{name}_{label}"] = values[:, k]
        return cols

    def units(self) -> dict[str, str]:
        """The unit of every column of ``columns`` (SI; "-" dimensionless)."""
        return {name: column_unit(name) for name in self.columns()}

    def to_dataframe(self) -> Any:
        """Every column of ``columns`` in a ``pandas.DataFrame`` (SI units; the unit of each
        column in ``df.attrs["units"]``, the run's status and settings in ``df.attrs``). Needs
        pandas: ``pip install "wheelset-mj[dataframe]"``."""
        try:
            import pandas as pd
        except ImportError:
            from wheelset_mj.errors import ScenarioError

            raise ScenarioError(
                'Result.to_dataframe needs pandas: pip install "wheelset-mj[dataframe]" '
                "(or pandas); Result.columns() gives the same columns as numpy arrays"
            ) from None
        df = pd.DataFrame(self.columns())
        df.attrs["units"] = self.units()
        df.attrs.update(
            status=self.status.value, message=self.message, dt=self.dt, speed=self.speed,
            support=self.support, creep_model=self.creep_model, kinematics=self.kinematics,
            vehicle=self.vehicle,
        )  # fmt: skip
        return df

    def to_parquet(self, path: str | Path) -> Path:
        """Write every column of ``columns`` as Parquet (float64, the column's unit in its field
        metadata ``unit``, the run's status and settings as JSON in the schema metadata under
        ``wheelset_mj``, as ``wheelset-mj export --format parquet`` does); returns the path."""
        import json

        import pyarrow as pa
        import pyarrow.parquet as pq

        cols, units = self.columns(), self.units()
        fields = [pa.field(n, pa.float64(), metadata={b"unit": units[n].encode()}) for n in cols]
        run = {
            "status": self.status.value, "message": self.message, "dt": self.dt,
            "speed": self.speed, "support": self.support, "creep_model": self.creep_model,
            "kinematics": self.kinematics, "vehicle": self.vehicle,
        }  # fmt: skip
        schema = pa.schema(fields, metadata={b"wheelset_mj": json.dumps({"run": run}).encode()})
        arrays = [pa.array(np.asarray(v, dtype=np.float64)) for v in cols.values()]
        pq.write_table(pa.Table.from_arrays(arrays, schema=schema), str(path))
        return Path(path)

    def to_csv(self, path: str | Path) -> Path:
        """Write every column as the one CSV of a run (``wheelset_mj.sim.run_table``: a header
        of ``name [unit]``, every kept sample, ``%.17g``); returns the path."""
        from wheelset_mj.sim.run_table import csv_text

        path = Path(path)
        cols = self.columns()
        data = np.column_stack(list(cols.values())) if self.time.size else np.empty((0, len(cols)))
        text = csv_text(list(cols), data)
        return write_with(path, lambda temp: temp.write_bytes(text.encode("utf-8")))
