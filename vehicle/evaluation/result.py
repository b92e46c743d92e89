"""One run's outcome: its scenario, buffered series, metrics, verdicts and events, with named
accessors (time, per-corner views), flat tables, CSV / Parquet writers and a plot."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from vehicle.evaluation.scenario import Scenario
from wheelbrake.foundation.atomic import atomic_path
from wheelbrake.foundation.corners import CORNERS
from wheelbrake.foundation.units import display_unit

if TYPE_CHECKING:
    from matplotlib.figure import Figure


@dataclasses.dataclass
class Result:
    """One run.

    ``series``: name -> array over the n recorded samples (row i: the state at ``time_s[i]`` and
    the inputs applied over the step that ended then, the first row the initial state): ``time_s``; the driver's
    ``steer_wheel_angle_rad``, ``brake_demand_pa``; the car's ``speed_mps``, ``yaw_rad``,
    ``yaw_rate_rad_s``, ``sideslip_rad``, ``x_m``, ``y_m``, ``accel_long_mps2``, ``accel_lat_mps2``,
    ``position_m`` (n, 3), ``velocity_body_mps`` (n, 3), ``accel_body_mps2`` (n, 3), ``body_quat``
    (n, 4) w x y z, and per wheel (n, 4) ``wheel_speed_rad_s``, ``wheel_angle_rad``,
    ``road_wheel_angle_rad``, ``slip_ratio``, ``slip_angle_rad``, ``normal_load_n``, ``mu``,
    ``tire_force_n`` (n, 4, 3); the brakes' ``pressure_setpoint_pa``, ``pressure_pa``,
    ``brake_torque_nm``, ``drive_torque_nm``, ``actuator_fault``, ``current_a`` and
    ``actuator_*`` (what the bank exposes); the ECU's ``ecu_*`` signals on their own time base
    ``ecu_time_s``; what the 3D scene draws, ``scene_contact_point_m`` (m, 4, 3),
    ``scene_wheel_pos_m`` (m, 4, 3), ``scene_wheel_quat`` (m, 4, 4) w x y z, at every rates.scene_dt
    (a display rate; its rows are rows of ``time_s``: ``scene_time_s``, m of them). ``metrics``:
    name -> SI value (vehicle.evaluation.metrics, vehicle.evaluation.fmvss126); ``verdicts``: name
    -> {value, min, max, passed}; ``events``: (time s, text); what the recording draws (geometry,
    friction patches, the path follower's target path); ``files``: every data file the scenario and
    the run read (absolute paths, first-read order); ``energy``: the run's energy account, J
    (vehicle.model.energy_account.energy_balance, with ``initial_wheel_spin_j``, the wheels' share
    of the initial kinetic energy), its series ``energy_account_j`` (n, 10).
    """

    scenario: Scenario
    series: dict[str, np.ndarray]
    metrics: dict[str, Any]
    verdicts: dict[str, dict[str, Any]]
    events: list[tuple[float, str]]
    geometry: dict[str, Any]
    road_patches: list[tuple[float, float, float, float, float]]
    target_path: list[tuple[float, float]]
    files: list[Path] = dataclasses.field(default_factory=list)
    energy: dict[str, float] = dataclasses.field(default_factory=dict)

    @property
    def passed(self) -> bool:
        """True when every verdict passed (a run without criteria passes)."""
        return all(v["passed"] for v in self.verdicts.values())

    @property
    def time(self) -> np.ndarray:
        """(n,) s: the time of each recorded sample."""
        return self.series["time_s"]

    @property
    def wheel(self) -> dict[str, Wheel]:
        """Per-corner signals by corner name: ``result.wheel["FL"].slip_ratio`` (n,)."""
        return {corner: Wheel(self.series, i) for i, corner in enumerate(CORNERS)}

    def __getattr__(self, name: str) -> np.ndarray:
        """A series by name as an attribute: ``result.pressure_pa`` (n, 4), ``result.speed_mps`` (n,)."""
        series = self.__dict__.get("series")
        if series is not None and name in series:
            return series[name]
        raise AttributeError(f"{type(self).__name__!s} has no attribute or series {name!r}")

    def table(self) -> dict[str, np.ndarray]:
        """The run as flat columns over the recorded samples: ``time_s``, each scalar series, per-wheel
        series as ``<name>_FL`` ... ``<name>_RR``, vectors with ``_x _y _z`` (quaternions ``_w _x _y
        _z``) suffixes; the ECU's ``ecu_*`` signals, which change only at its ticks, held from each tick
        to the next (as the ECU holds its outputs), booleans as 0/1 integers; not the scene's
        ``scene_*`` poses (a display rate)."""
        s = self.series
        n = s["time_s"].shape[0]
        held = np.searchsorted(s["ecu_time_s"], s["time_s"] + 1e-12, side="right") - 1 if "ecu_time_s" in s else None
        columns: dict[str, np.ndarray] = {"time_s": s["time_s"]}
        for name, values in s.items():
            if name in ("time_s", "ecu_time_s"):
                continue
            if values.shape[:1] != (n,):
                if held is None or not name.startswith("ecu_"):
                    continue
                values = values[np.clip(held, 0, values.shape[0] - 1)]
            if values.dtype == bool:
                values = values.astype(np.int8)
            columns.update(_flat_columns(name, values))
        return columns

    def to_csv(self, path: str | Path) -> Path:
        """Write :meth:`table` as CSV (a header row of column names; SI units as in the names),
        atomically; returns the path."""
        columns = self.table()
        names = list(columns)
        matrix = np.column_stack([columns[k].astype(float) for k in names])
        with atomic_path(path) as tmp:
            np.savetxt(tmp, matrix, delimiter=",", header=",".join(names), comments="", fmt="%.17g")
        return Path(path)

    def to_parquet(self, path: str | Path) -> Path:
        """Write :meth:`table` as a Parquet file (one column per name, the scenario's name, file and
        metrics in the file's metadata), atomically; returns the path."""
        import json

        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.table(self.table())
        meta = {"scenario": self.scenario.name, "scenario_file": str(self.scenario.path),
                "metrics": json.dumps({k: float(v) for k, v in self.metrics.items()})}
        table = table.replace_schema_metadata({k: v.encode() for k, v in meta.items()})
        with atomic_path(path) as tmp:
            pq.write_table(table, tmp)
        return Path(path)

    def plot(self, signals: Sequence[str] = ("slip_ratio", "pressure_pa", "yaw_rate_rad_s")) -> Figure:
        """A matplotlib figure, one axes per series in ``signals`` over time (per-wheel series one line
        per corner), in engineering units (pressures in bar, angles in deg, speeds in km/h)."""
        from matplotlib.figure import Figure

        unknown = [name for name in signals if name not in self.series]
        if unknown:
            raise ValueError(f"signals: no series {', '.join(map(repr, unknown))}; the run has {', '.join(sorted(self.series))}")
        figure = Figure(figsize=(8.0, 2.4 * len(signals)), layout="constrained")
        axes = figure.subplots(len(signals), 1, sharex=True, squeeze=False)[:, 0]
        for ax, name in zip(axes, signals):
            values = self.series[name]
            time = self.series["ecu_time_s"] if name.startswith("ecu_") else self.time
            base, unit, scale = display_unit(name)
            shown = np.asarray(values, dtype=float) * scale
            if shown.ndim == 2 and shown.shape[1] == len(CORNERS):
                for i, corner in enumerate(CORNERS):
                    ax.plot(time[:shown.shape[0]], shown[:, i], label=corner, linewidth=1.0)
                ax.legend(loc="best", fontsize="small", ncols=4)
            else:
                ax.plot(time[:shown.shape[0]], shown.reshape(shown.shape[0], -1), linewidth=1.0)
            ax.set_ylabel(f"{base} ({unit})")
            ax.grid(True, alpha=0.3)
        axes[-1].set_xlabel("time (s)")
        figure.suptitle(self.scenario.name)
        return figure


@dataclasses.dataclass(frozen=True)
class Wheel:
    """One corner's view of a run: ``wheel.slip_ratio`` is column ``index`` of the (n, 4) series."""

    series: dict[str, np.ndarray]
    index: int

    def __getattr__(self, name: str) -> np.ndarray:
        values = self.series.get(name)
        if values is None or values.ndim < 2 or values.shape[1] != len(CORNERS):
            raise AttributeError(f"no per-wheel series {name!r}")
        return values[:, self.index]


def _flat_columns(name: str, values: np.ndarray) -> dict[str, np.ndarray]:
    """One series as flat columns (see :meth:`Result.table`)."""
    if values.ndim == 1:
        return {name: values}
    rows = values.reshape(values.shape[0], -1)
    labels: list[str]
    if values.ndim == 2:
        labels = list(CORNERS) if values.shape[1] == len(CORNERS) else [str(j) for j in range(values.shape[1])]
        if name in ("position_m", "velocity_body_mps", "accel_body_mps2"):
            labels = ["x", "y", "z"]
        if name == "body_quat":
            labels = ["w", "x", "y", "z"]
    else:
        parts = ["w", "x", "y", "z"] if values.shape[2] == 4 else ["x", "y", "z"][:values.shape[2]]
        labels = [f"{c}_{p}" for c in CORNERS[:values.shape[1]] for p in parts]
    return {f"{name}_{label}": rows[:, j] for j, label in enumerate(labels)}
