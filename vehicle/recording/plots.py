"""What the replay plots: a run's series in the units a brake engineer reads.

The run's series stay SI (``Result.series``); each plotted line is a converted copy logged once, as
columns, under an entity path that names its unit (``plots/pressure_bar/FL/actual``), and each view's
title names the unit too. Pressures in bar, angles in deg, yaw rate in deg/s, speeds in km/h, slip in
%. A line exists only where the run has its series, and a view only where it has a line: no
motor-current view without ``current_a``, no ABS-target line without ``ecu_abs_target_slip``.

Lines of one view on one time base that plot one quantity share an entity, one instance a line
(``plots/current_a``: FL FR RL RR), and their legend names and colours go as one static style: a
recording costs per entity more than per value. A view that shows one corner has an entity per line.

Per-wheel lines keep one colour per corner in every view; a line's set value (setpoint, reference,
target) is drawn grey beside it.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping

import numpy as np
import rerun as rr

from vehicle.model.energy_account import AERO, BRAKE, DAMPING, DRIVE, KINETIC, ROLLING, SLIP
from vehicle.recording.columns import ScalarColumn
from wheelbrake.foundation.corners import CORNERS
from wheelbrake.foundation.parameters import UNIT_SUFFIXES

# display unit per SI unit, from the file-key unit suffixes the entity paths use too
BAR_PER_PA = 1.0 / UNIT_SUFFIXES["bar"][1]  # bar/Pa
DEG_PER_RAD = 1.0 / UNIT_SUFFIXES["deg"][1]  # deg/rad, and (deg/s)/(rad/s)
KMH_PER_MPS = 1.0 / UNIT_SUFFIXES["kmh"][1]  # (km/h)/(m/s)
PCT_PER_1 = 1.0 / UNIT_SUFFIXES["pct"][1]  # %/1

#: Line colours, RGB (display only): one per corner FL FR RL RR, then set values and vehicle signals.
CORNER_RGB = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40))
SET_VALUE_RGB = (140, 140, 140)
VEHICLE_RGB = (20, 20, 20)
SECOND_RGB = (148, 103, 189)  # a second vehicle signal in one view (lateral acceleration)
_LINE_WIDTH = 1.5  # UI points (display only)


@dataclasses.dataclass(frozen=True)
class Line:
    """One plotted line: ``series[key]`` (its column ``wheel`` for a per-wheel series) times
    ``scale`` (display unit per SI unit), logged at ``entity`` with legend ``name`` (``wheel``: the
    column of a series with several, a corner's or another's). A key starting
    ``ecu_`` is on the ECU's time base ``ecu_time_s``. Lines with one entity are its instances,
    in the order of the catalogue; they share a time base."""

    entity: str
    key: str
    scale: float
    name: str
    rgb: tuple[int, int, int]
    wheel: int | None = None


@dataclasses.dataclass(frozen=True)
class Plot:
    """A time-series view: its title (naming the unit), the entity whose subtree it shows, its lines."""

    title: str
    origin: str
    lines: tuple[Line, ...]


def _wheel_line(entity: str, key: str, scale: float, i: int, name: str, *, set_value: bool = False) -> Line:
    return Line(entity, key, scale, name, SET_VALUE_RGB if set_value else CORNER_RGB[i], i)


def _per_corner(title: str, origin: str, actual: str, set_value: tuple[str, str, str], scale: float
                ) -> list[list[Plot]]:
    """Rows front, rear of one view per corner: the actual value and the value it was set to
    (``set_value``: series key, entity leaf, legend name)."""
    key, leaf, name = set_value
    plots = [Plot(f"{c} {title}", f"{origin}/{c}", (_wheel_line(f"{origin}/{c}/actual", actual, scale, i, "actual"),
                                                     _wheel_line(f"{origin}/{c}/{leaf}", key, scale, i, name,
                                                                 set_value=True)))
             for i, c in enumerate(CORNERS)]
    return [plots[:2], plots[2:]]


def _wheels(title: str, origin: str, key: str, scale: float) -> Plot:
    """One view of a per-wheel series, a line per corner: one entity (``origin``), four instances."""
    return Plot(title, origin, tuple(_wheel_line(origin, key, scale, i, c) for i, c in enumerate(CORNERS)))


@functools.cache
def _catalogue() -> dict[str, list[list[Plot]]]:
    """Every plot the replay knows, as tab title -> rows -> views side by side (built once; not to
    be changed)."""
    speed = Plot("wheel and vehicle speed (km/h)", "plots/speed_kmh", (
        Line("plots/speed_kmh/vehicle", "speed_mps", KMH_PER_MPS, "vehicle", VEHICLE_RGB),
        Line("plots/speed_kmh/reference", "ecu_reference_speed_mps", KMH_PER_MPS, "ECU reference", SET_VALUE_RGB),
        *(_wheel_line("plots/speed_kmh/wheel", "ecu_wheel_speed_mps", KMH_PER_MPS, i, f"{c} wheel")
          for i, c in enumerate(CORNERS))))
    brakes = [
        *_per_corner("caliper pressure (bar)", "plots/pressure_bar", "pressure_pa",
                     ("pressure_setpoint_pa", "setpoint", "setpoint"), BAR_PER_PA),
        *_per_corner("wheel slip (%)", "plots/slip_pct", "slip_ratio",
                     ("ecu_abs_target_slip", "abs_target", "ABS target"), PCT_PER_1),
        [speed],
        [_wheels("motor current (A)", "plots/current_a", "current_a", 1.0)],
    ]
    vehicle = [
        [Plot("steering-wheel angle (deg)", "plots/steer_wheel_deg", (
            Line("plots/steer_wheel_deg", "steer_wheel_angle_rad", DEG_PER_RAD, "steering wheel", VEHICLE_RGB),)),
         Plot("yaw rate (deg/s)", "plots/yaw_rate_deg_s", (
             Line("plots/yaw_rate_deg_s/actual", "yaw_rate_rad_s", DEG_PER_RAD, "actual", VEHICLE_RGB),
             Line("plots/yaw_rate_deg_s/reference", "ecu_yaw_rate_reference_rad_s", DEG_PER_RAD, "ESC reference",
                  SET_VALUE_RGB)))],
        [Plot("sideslip (deg)", "plots/sideslip_deg", (
            Line("plots/sideslip_deg/actual", "sideslip_rad", DEG_PER_RAD, "actual", VEHICLE_RGB),
            Line("plots/sideslip_deg/estimate", "ecu_sideslip_rad", DEG_PER_RAD, "ECU estimate", SET_VALUE_RGB))),
         _wheels("tire slip angle (deg)", "plots/slip_angle_deg", "slip_angle_rad", DEG_PER_RAD)],
        [Plot("acceleration (m/s²)", "plots/accel_mps2", (
            Line("plots/accel_mps2", "accel_long_mps2", 1.0, "longitudinal", VEHICLE_RGB),
            Line("plots/accel_mps2", "accel_lat_mps2", 1.0, "lateral", SECOND_RGB)))],
    ]
    account = [
        (KINETIC, "kinetic", VEHICLE_RGB), (BRAKE, "brakes", CORNER_RGB[3]), (SLIP, "tire slip", CORNER_RGB[1]),
        (ROLLING, "rolling resistance", CORNER_RGB[2]), (AERO, "aerodynamic drag", CORNER_RGB[0]),
        (DAMPING, "dampers", SECOND_RGB), (DRIVE, "drive (in)", SET_VALUE_RGB),
    ]
    energy = [[Plot("energy: kinetic, and the work done since the start (kJ)", "plots/energy_kj", tuple(
        Line("plots/energy_kj", "energy_account_j", 1e-3, name, rgb, k) for k, name, rgb in account))]]
    return {"brakes": brakes, "vehicle": vehicle, "energy": energy}


def plot_tabs(series: Mapping[str, np.ndarray]) -> dict[str, list[list[Plot]]]:
    """The plots of a run with ``series``: tab title -> rows -> views, each view holding only the
    lines whose series the run has; views without a line, rows and tabs without a view left out."""
    tabs = {}
    for tab, rows in _catalogue().items():
        kept_rows = []
        for row in rows:
            kept = [dataclasses.replace(p, lines=tuple(ln for ln in p.lines if ln.key in series)) for p in row]
            kept = [p for p in kept if p.lines]
            if kept:
                kept_rows.append(kept)
        if kept_rows:
            tabs[tab] = kept_rows
    return tabs


def line_values(series: Mapping[str, np.ndarray], line: Line) -> np.ndarray:
    """The values (n,) of ``line`` in its display unit."""
    values = np.asarray(series[line.key], dtype=float)
    values = values.reshape(values.shape[0], -1)[:, 0 if line.wheel is None else line.wheel]
    return values * line.scale


def entity_values(series: Mapping[str, np.ndarray], lines: tuple[Line, ...]) -> np.ndarray:
    """The values (n, k) of an entity's ``k`` lines (its instances, in order) in their display unit."""
    first = lines[0]
    if any(line.key != first.key or line.scale != first.scale for line in lines):
        return np.column_stack([line_values(series, line) for line in lines])
    values = np.asarray(series[first.key], dtype=float)
    values = values.reshape(values.shape[0], -1)
    columns = [0 if line.wheel is None else line.wheel for line in lines]
    if columns != list(range(values.shape[1])):
        values = values[:, columns]
    return values * first.scale


@functools.cache
def series_style(names: tuple[str, ...], rgbs: tuple[tuple[int, int, int], ...]) -> rr.SeriesLines:
    """How an entity's lines look in a view (display only): each instance's legend name and colour
    (built once per entity's lines: logging it is cheap, building it is not)."""
    return rr.SeriesLines(names=list(names), colors=list(rgbs), widths=[_LINE_WIDTH] * len(names))


def send_plots(rec: rr.RecordingStream, series: Mapping[str, np.ndarray], time: rr.TimeColumn,
               ecu_time: rr.TimeColumn) -> None:
    """Log every line of :func:`plot_tabs` over the rows of ``series`` (a run's, or a window of its
    rows; one ``send_columns`` an entity, its lines as instances)."""
    for entity, lines in plotted_entities(series).items():
        on_ecu = lines[0].key.startswith("ecu_")
        if not len(series["ecu_time_s" if on_ecu else "time_s"]):
            continue
        rec.send_columns(entity, indexes=[ecu_time if on_ecu else time],
                         columns=[ScalarColumn(entity_values(series, lines))])


def send_plot_styles(rec: rr.RecordingStream, series: Mapping[str, np.ndarray]) -> None:
    """Log each entity's style, its lines' names and colours (static, once a run)."""
    for entity, lines in plotted_entities(series).items():
        rec.log(entity, series_style(tuple(ln.name for ln in lines), tuple(ln.rgb for ln in lines)), static=True)


def plotted_entities(series: Mapping[str, np.ndarray]) -> dict[str, tuple[Line, ...]]:
    """Entity -> its lines (its instances, in order) of every line of :func:`plot_tabs` (built once
    per set of keys; not to be changed)."""
    return _grouped(frozenset(series))


@functools.lru_cache(maxsize=8)
def _grouped(keys: frozenset[str]) -> dict[str, tuple[Line, ...]]:
    entities: dict[str, list[Line]] = {}
    for rows in plot_tabs(dict.fromkeys(keys)).values():
        for line in (ln for row in rows for plot in row for ln in plot.lines):
            entities.setdefault(line.entity, []).append(line)
    return {entity: tuple(lines) for entity, lines in entities.items()}
