"""Scenario files: one maneuver as a frozen, validated dataclass.

A scenario TOML file is laid over the shipped defaults (``scenarios/common/defaults.toml``: rates,
metric thresholds, FMVSS 126 constants, a hands-off driver, an ideal actuator), then the command
line's ``key.path=value`` overrides are applied, then the whole table is validated: unknown keys,
wrong types and out-of-range values raise ParameterError naming the scenario file, the key path and
the value. Tables:

    description, duration (s), seed, stop_at_rest
    [vehicle]    name                      vehicle parameter set (models/vehicles)
    [road]       the road's friction map   (vehicle.model.road)
    [initial]    speed, x, y, yaw
    [driver]     steering {kind, ...}, brake {kind, ...}, speed {mode, until, throttle}
    [actuator]   kind, params (1, 2 = per axle, or 4 = per corner), controller, controller_params, limits;
                 params = ["default"] and controller = "default" take the kind's preset
                 (models/actuators/presets.toml)
    [ecu]        file (models/ecu) + any ECU parameter, overriding that file
    [sensors]    file (models/ecu) + any sensor parameter, overriding that file
    [[faults]]   corner, kind, onset, value
    [rates]      physics_dt, controller_dt, driver_dt, record_dt (each a whole multiple of physics_dt;
                 the ECU period is ecu.sample_time, the sensors' periods are in [sensors]), scene_dt
                 (a whole multiple of record_dt: the 3D scene's poses, display only)
    [metrics]    thresholds of vehicle.evaluation.metrics
    [fmvss126]   processing constants of vehicle.evaluation.fmvss126, check_lateral
    [handling]   definitions of the handling metrics (vehicle.evaluation.handling)
    [checks]     max_pressure: above it a run is unphysical (SimulationError)
    [pass]       metric = {min = .., max = ..}; fmvss126 = true to require a sine-with-dwell pass

The parameter files the run will read (vehicle, tire, actuator, controller, ECU, sensors, steering
table) are read and validated here too, each error naming that file (the vehicle's MJCF is compiled
when the run is built). Refused here as well: a pressure pedal that would demand more than
checks.max_pressure, and a run whose recorded signals need more memory than the machine has available.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import os
import re
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

from stability.ecu_params import EcuParams
from vehicle.evaluation.fmvss126 import Fmvss126Params
from vehicle.evaluation.handling import HandlingParams
from vehicle.evaluation.metrics import METRIC_NAMES, Bound, MetricParams
from vehicle.loop import driver
from vehicle.loop.closed_loop import least_memory
from vehicle.loop.sensors import SensorParams
from vehicle.model.road import Road, load_surfaces
from vehicle.model.vehicle_params import VehicleParams, load_vehicle
from wheelbrake.actuator.control.params import default_controller_file, load_controller_params, load_release_params
from wheelbrake.actuator.control.reference_filter import load_filter_params
from wheelbrake.actuator.control.stroke_guard import load_stroke_guard_params
from wheelbrake.actuator.factory import parameter_sets
from wheelbrake.actuator.faults import FAULT_KINDS, FaultSpec, load_monitor_params
from wheelbrake.actuator.kinds import ACTUATOR_KINDS, CONTROLLER_KINDS, ELECTRIC_KINDS, LIMIT_MODES, check_controller
from wheelbrake.foundation.corners import CORNERS
from wheelbrake.foundation.datafiles import (
    ACTUATORS_DIR,
    CONTROLLERS_DIR,
    ECU_DIR,
    SCENARIOS_DIR,
    files_read,
    model_file,
)
from wheelbrake.foundation.memory import shortfall
from wheelbrake.foundation.parameters import (
    NO_VALUE,
    PA_PER_BAR,
    UNIT_SUFFIXES,
    ParameterError,
    choice,
    described,
    from_table,
    nest,
    parse_override,
    quantity,
    read_toml,
)
from wheelbrake.foundation.rates import check_read_at_ticks, step_count, steps_per_period
from wheelbrake.foundation.version import version

DEFAULTS_FILE = SCENARIOS_DIR / "common" / "defaults.toml"
PRESETS_FILE = ACTUATORS_DIR / "presets.toml"


@dataclasses.dataclass(frozen=True)
class Header:
    description: str = dataclasses.field(metadata={"doc": "one line, shown by `wheelbrake scenarios`"})
    duration: float = quantity("s", gt=0.0, doc="simulated time")
    seed: int = quantity("1", min=0, doc="seed of the sensor noise")
    stop_at_rest: bool = dataclasses.field(metadata={"doc": "end the run at rest after braking"})


_HEADER_KEYS = tuple(f.name for f in dataclasses.fields(Header))


@dataclasses.dataclass(frozen=True)
class VehicleChoice:
    name: str = dataclasses.field(metadata={"doc": "vehicle parameter set (bare name in models/vehicles)"})


@dataclasses.dataclass(frozen=True)
class Initial:
    speed: float = quantity("m/s", min=0.0, doc="initial forward speed")
    x: float = quantity("m", doc="initial CG x")
    y: float = quantity("m", doc="initial CG y")
    yaw: float = quantity("rad", doc="initial heading")


@dataclasses.dataclass(frozen=True)
class DriverParams:
    steering: Any  # one of driver.STEERING_KINDS, chosen by its ``kind`` key
    brake: Any  # one of driver.BRAKE_KINDS
    speed: driver.SpeedControl


@dataclasses.dataclass(frozen=True)
class ActuatorChoice:
    kind: str = choice(*ACTUATOR_KINDS)
    params: tuple[str, ...] = dataclasses.field(
        metadata={"doc": "parameter files: 1 for all, 2 per axle (front, rear) or 4 per corner"}
    )
    controller: str = choice("none", *CONTROLLER_KINDS, doc="pressure controller (electric kinds)")
    controller_params: str = dataclasses.field(
        metadata={"doc": "controller parameter file, or 'default' for the controller's own"}
    )
    limits: str = choice(*LIMIT_MODES, doc="ideal current source or supply/current limits")
    fault_monitor: str = described("fault monitor file (models/controllers), every kind")
    release: str = described("release-law file (models/controllers), electric kinds")
    stroke_guard: str = described("stroke-guard file (models/controllers), electric kinds")
    reference_filter: str = described("reference-filter file (models/controllers), electric kinds")

    def __post_init__(self) -> None:
        if len(self.params) not in (1, 2, 4):
            raise ValueError(f"actuator.params must name 1, 2 or 4 files, got {len(self.params)}")
        check_controller(self.kind, self.controller, label="actuator.kind")
        for name in self.params:
            if not os.path.isfile(model_file(name, ACTUATORS_DIR)):
                raise ValueError(f"actuator.params: no parameter file {name!r} (beside the scenario, in the working "
                                 "directory or in models/actuators)")
        named = {"controller_params": self.controller_params, "fault_monitor": self.fault_monitor,
                 "release": self.release, "stroke_guard": self.stroke_guard, "reference_filter": self.reference_filter}
        for key, name in named.items():
            if name != "default" and not os.path.isfile(model_file(name, CONTROLLERS_DIR)):
                raise ValueError(f"actuator.{key}: no file {name!r} (beside the scenario, in the working directory "
                                 "or in models/controllers)")

    @property
    def corner_params(self) -> list[str]:
        """The parameter file of each corner (FL FR RL RR)."""
        if len(self.params) == 2:
            return [self.params[0], self.params[0], self.params[1], self.params[1]]
        return list(self.params) if len(self.params) == 4 else [self.params[0]]


@dataclasses.dataclass(frozen=True)
class FaultEntry:
    corner: str = choice(*CORNERS)
    kind: str = choice(*FAULT_KINDS)
    onset: float = quantity("s", min=0.0, doc="fault onset time")
    value: float = quantity("Pa", default=0.0, doc="sensor bias (sensor-bias only)")

    def spec(self) -> FaultSpec:
        return FaultSpec(corner=CORNERS.index(self.corner), kind=self.kind, onset_s=self.onset,
                         value=self.value)


@dataclasses.dataclass(frozen=True)
class Rates:
    physics_dt: float = quantity("s", gt=0.0, doc="physics step")
    controller_dt: float = quantity("s", gt=0.0, doc="actuator pressure-controller period")
    driver_dt: float = quantity("s", gt=0.0, doc="driver (steering, pedal, speed hold) period")
    record_dt: float = quantity("s", gt=0.0, doc="buffered sample period of the time series")
    scene_dt: float = quantity("s", gt=0.0, doc="sample period of the 3D scene's poses (the scene_* series; "
                               "display only), a whole multiple of record_dt")


@dataclasses.dataclass(frozen=True)
class Checks:
    max_pressure: float = quantity("Pa", gt=0.0, doc="a pressure or setpoint above this is unphysical")


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A validated maneuver (all SI). ``name`` is the file stem, ``path`` the file."""

    name: str
    path: Path
    description: str
    duration: float
    seed: int
    stop_at_rest: bool
    vehicle: VehicleChoice
    road: Road
    initial: Initial
    driver: DriverParams
    actuator: ActuatorChoice
    ecu: EcuParams
    sensors: SensorParams
    faults: tuple[FaultEntry, ...]
    rates: Rates
    metrics: MetricParams
    fmvss126: Fmvss126Params
    handling: HandlingParams
    checks: Checks
    bounds: dict[str, Bound]
    require_fmvss126: bool
    files: tuple[Path, ...] = ()  # every data file the scenario read, in first-read order
    table: dict[str, Any] = dataclasses.field(default_factory=dict, repr=False, compare=False)
    """The merged table it was validated from (defaults, file, overrides)."""

    def summary(self, overrides: Sequence[str] = ()) -> dict[str, Any]:
        """What runs, JSON-ready: version, scenario name and file, description, actuator (kind, files,
        controller, limits), ECU functions, the ``overrides`` given, seed."""
        a = self.actuator
        return {
            "version": version(),
            "scenario": self.name,
            "scenario_file": str(self.path),
            "description": self.description,
            "actuator": {"kind": a.kind, "params": list(a.params), "controller": a.controller,
                         "controller_params": a.controller_params, "limits": a.limits},
            "ecu": {"abs": self.ecu.abs, "esc": self.ecu.esc},
            "overrides": list(overrides),
            "seed": self.seed,
        }


#: Longest variant name derived from overrides before it is cut (characters).
_VARIANT_NAME_LIMIT = 120


def variant_name(name: str, overrides: Sequence[str]) -> str:
    """A file-name stem for a scenario run with ``overrides``: the name alone without overrides, else
    the name and the overrides (``abs_dry_100kmh--actuator.kind-eccentric``), so that a variant never
    takes the plain run's name; cut with a digest of the overrides when long."""
    if not overrides:
        return name
    slug = "--".join(re.sub(r"[^A-Za-z0-9._-]+", "-", item).strip("-") for item in overrides)
    stem = f"{name}--{slug}"
    if len(stem) > _VARIANT_NAME_LIMIT:
        digest = hashlib.sha256("\n".join(overrides).encode()).hexdigest()[:12]
        stem = f"{stem[:_VARIANT_NAME_LIMIT - 14]}--{digest}"
    return stem


_TOP_KEYS = ("description", "duration", "seed", "stop_at_rest", "vehicle", "road", "initial", "driver",
             "actuator", "ecu", "sensors", "faults", "rates", "metrics", "fmvss126", "handling", "checks", "pass")


def scenario_file(name_or_path: str | Path) -> Path:
    """A scenario path as given, or a bare name in the shipped scenarios/ folder."""
    return model_file(name_or_path, SCENARIOS_DIR)


def shipped_scenarios() -> dict[str, str]:
    """Shipped scenario name -> its one-line description."""
    out: dict[str, str] = {}
    for path in sorted(SCENARIOS_DIR.glob("*.toml")):
        description = read_toml(path).get("description", "")
        out[path.stem] = description if isinstance(description, str) else ""
    return out


Overrides = Mapping[str, Any] | Iterable[str]


def load_scenario(path: str | Path, overrides: Overrides = (), *, source: str = "override") -> Scenario:
    """Read a scenario file (a path, or a bare name in the shipped scenarios/), lay it over the
    defaults, lay ``overrides`` over that, and validate the whole.

    ``overrides``: a mapping of key paths or tables (``{"ecu.abs": "rule", "initial": {"speed_kmh":
    60}}``) or ``"key.path=value"`` strings (values in TOML syntax, as ``--set`` takes them); they
    merge like a scenario file over the defaults (a driver profile whose ``kind`` changes starts
    afresh). A mistake in an override is reported with ``source`` (e.g. ``--set``) in place of the
    file name.
    """
    path = scenario_file(path)
    if not os.path.isfile(path) and not path.suffix and not path.parent.name:
        raise ParameterError(path, "", NO_VALUE, "no such scenario file, nor a shipped scenario of that name "
                             "(see `wheelbrake scenarios`)")
    changes = _with_preset_reset(override_tables(overrides, source))
    with files_read() as files:
        table = _merge(read_toml(DEFAULTS_FILE), read_toml(path))
        table = _merge(table, changes)
        try:
            scenario = scenario_from_table(table, file=path)
        except ParameterError as exc:
            if exc.file == str(path) and _set_by(exc.key, changes):
                raise ParameterError(source, exc.key, exc.value, exc.expected) from None
            raise
    return dataclasses.replace(scenario, files=tuple(files), table=table)


def override_tables(overrides: Overrides, source: str = "override") -> dict[str, Any]:
    """Overrides (see :func:`load_scenario`) as nested tables."""
    if isinstance(overrides, Mapping):
        return nest(dict(overrides))
    if isinstance(overrides, str):
        raise TypeError("overrides must be a mapping or a sequence of 'key.path=value' strings, not one string")
    pairs: dict[str, Any] = {}
    for item in overrides:
        key, value = parse_override(item, source=source)
        pairs[key] = value
    return nest(pairs)


#: The [actuator] keys a kind's preset fills (models/actuators/presets.toml).
_PRESET_KEYS = ("params", "controller", "controller_params")


def _with_preset_reset(changes: dict[str, Any]) -> dict[str, Any]:
    """An override of ``actuator.kind`` takes that kind's preset for the files and controller it does
    not name itself (a scenario's own actuator files belong to its own kind)."""
    actuator = changes.get("actuator")
    if isinstance(actuator, dict) and "kind" in actuator:
        changes = {**changes, "actuator": {**dict.fromkeys(_PRESET_KEYS, "default"), **actuator}}
        if changes["actuator"]["params"] == "default":
            changes["actuator"]["params"] = ["default"]
    return changes


def _set_by(key: str, changes: dict[str, Any]) -> bool:
    """True when the (dotted, maybe indexed) key path ``key`` lies in or above a table ``changes`` sets."""
    node: Any = changes
    for part in key.split("."):
        if not isinstance(node, dict):
            return isinstance(node, list)  # the override set the whole array
        name = part.split("[", 1)[0]
        given = [k for k in node if _names(k, name)]
        if not given:
            return False
        node = node[given[0]]
    return True


def _names(key: str, name: str) -> bool:
    """Whether a file's ``key`` gives the field ``name``: as it is, or with a unit suffix."""
    return key == name or key.startswith(name + "_") and key[len(name) + 1:] in UNIT_SUFFIXES


def _given(table: dict[str, Any], name: str) -> str:
    """The key of ``table`` that gives the field ``name`` (maybe with a unit suffix)."""
    return next(k for k in table if _names(k, name))


_TAGGED_TABLES = (("driver", "steering"), ("driver", "brake"))


def scenario_from_table(table: dict[str, Any], *, file: Path) -> Scenario:
    """Validate a merged scenario table (see the module docstring)."""
    header_table = {k: v for k, v in table.items() if any(_names(k, name) for name in _HEADER_KEYS)}
    for key in table:
        if key not in _TOP_KEYS and key not in header_table:
            raise ParameterError(file, key, table[key], "unknown key; allowed keys: " + ", ".join(_TOP_KEYS))
    for key in _TOP_KEYS:
        if key not in _HEADER_KEYS and key not in table and key not in ("faults", "pass"):
            raise ParameterError(file, key, NO_VALUE, "missing")

    header = from_table(Header, header_table, file=file)

    rates = from_table(Rates, table["rates"], file=file, prefix="rates")
    for key in ("controller_dt", "driver_dt", "record_dt"):
        try:
            steps_per_period(getattr(rates, key), rates.physics_dt, name=f"rates.{key}")
        except ValueError as exc:
            raise ParameterError(file, f"rates.{key}", getattr(rates, key), str(exc)) from None
    try:
        steps_per_period(rates.scene_dt, rates.record_dt, name="rates.scene_dt",
                         step_name="the recorded sample period record_dt")
    except ValueError as exc:
        raise ParameterError(file, "rates.scene_dt", rates.scene_dt,
                             f"{exc} (set rates.scene_dt_ms to a whole multiple of rates.record_dt_ms)") from None
    _check_memory(header, rates, table, file)

    faults_raw = table.get("faults", [])
    if not isinstance(faults_raw, list):
        raise ParameterError(file, "faults", faults_raw, "expected an array of tables ([[faults]])")
    faults = tuple(from_table(FaultEntry, f, file=file, prefix=f"faults[{i}]") for i, f in enumerate(faults_raw))

    bounds, require_fmvss126 = _pass_criteria(table.get("pass", {}), file)
    driver_params = _driver(table["driver"], file)
    if require_fmvss126 and not isinstance(driver_params.steering, driver.SineDwellSteer):
        raise ParameterError(file, "pass.fmvss126", True, "needs driver.steering.kind = 'sine-dwell'")
    vehicle = from_table(VehicleChoice, _named_files(table["vehicle"], ("name",), file), file=file, prefix="vehicle")
    vehicle_params = load_vehicle(vehicle.name, file=file, key="vehicle.name")
    actuator_table = _named_files(_with_preset(table["actuator"], file), _ACTUATOR_FILES, file)
    actuator = _checked(ActuatorChoice, actuator_table, file, "actuator")
    _check_actuator_files(actuator, vehicle_params, file)
    ecu = _with_file(EcuParams, table["ecu"], file, "ecu")
    try:
        steps_per_period(ecu.sample_time, rates.physics_dt, name="ecu.sample_time")
    except ValueError as exc:
        raise ParameterError(file, "ecu.sample_time", ecu.sample_time, str(exc)) from None
    sensors = _with_file(SensorParams, table["sensors"], file, "sensors")
    for channel, period in sensors.sample_times().items():
        try:
            check_read_at_ticks(period, ecu.sample_time, rates.physics_dt, name=f"sensors.{channel}.sample_time",
                                tick_name="the ECU period ecu.sample_time (sensors are read at ECU ticks)")
        except ValueError as exc:
            raise ParameterError(file, f"sensors.{channel}.sample_time", period, str(exc)) from None
    checks = from_table(Checks, table["checks"], file=file, prefix="checks")
    _check_pedal(driver_params.brake, checks, table, file)
    return Scenario(
        name=file.stem,
        path=file,
        description=header.description,
        duration=header.duration,
        seed=header.seed,
        stop_at_rest=header.stop_at_rest,
        vehicle=vehicle,
        road=Road.from_table(table["road"], file=file, surfaces=load_surfaces()),
        initial=from_table(Initial, table["initial"], file=file, prefix="initial"),
        driver=driver_params,
        actuator=actuator,
        ecu=ecu,
        sensors=sensors,
        faults=faults,
        rates=rates,
        metrics=from_table(MetricParams, table["metrics"], file=file, prefix="metrics"),
        fmvss126=from_table(Fmvss126Params, table["fmvss126"], file=file, prefix="fmvss126"),
        handling=from_table(HandlingParams, table["handling"], file=file, prefix="handling"),
        checks=checks,
        bounds=bounds,
        require_fmvss126=require_fmvss126,
    )


def _with_preset(table: Any, file: Path) -> Any:
    """The [actuator] table with ``params = ["default"]`` and ``controller = "default"`` replaced by the
    kind's preset (models/actuators/presets.toml); a preset controller brings its parameter file."""
    if not isinstance(table, dict):
        return table
    presets = read_toml(PRESETS_FILE)
    kind = table.get("kind")
    if kind not in presets:
        return table  # from_table names the bad kind
    preset = presets[kind]
    out = dict(table)
    if out.get("params") == ["default"]:
        out["params"] = preset["params"]
    if out.get("controller") == "default":
        out["controller"] = preset["controller"]
        if out.get("controller_params") == "default":
            out["controller_params"] = preset["controller_params"]
    return out


def _check_actuator_files(actuator: ActuatorChoice, vehicle: VehicleParams, file: Path) -> None:
    """Load every file the actuator bank will read, so that a bad one is refused here, before a run:
    the parameter sets (of the kind's mechanism), the controller's file (of the controller chosen),
    the fault monitor and, for the electric kinds, the release law, stroke guard and reference filter.
    An electric actuator's caliper must also be the one the vehicle's brake gain assumes, corner by
    corner (pressure and brake torque must describe the same piston)."""
    try:
        sets = parameter_sets(actuator.kind, actuator.corner_params, n_corners=4)
    except ParameterError:
        raise
    except ValueError as exc:
        raise ParameterError(file, "actuator.params", list(actuator.params), str(exc)) from None
    load_monitor_params(actuator.fault_monitor)
    if actuator.kind not in ELECTRIC_KINDS:
        return
    controller_file = (default_controller_file(actuator.controller) if actuator.controller_params == "default"
                       else actuator.controller_params)
    load_controller_params(controller_file, kind=actuator.controller)
    load_release_params(actuator.release)
    load_stroke_guard_params(actuator.stroke_guard)
    load_filter_params(actuator.reference_filter)
    brakes = vehicle.brakes
    expected = (brakes.piston_diameter_front,) * 2 + (brakes.piston_diameter_rear,) * 2
    names = actuator.corner_params * (4 // len(actuator.corner_params))
    for corner, (name, params, diameter) in enumerate(zip(names, sets, expected)):
        caliper = params.caliper.diameter
        if abs(caliper - diameter) > 1e-9:
            raise ParameterError(
                file, "actuator.params", list(actuator.params),
                f"{CORNERS[corner]} uses {name!r} with a {caliper * 1e3:g} mm caliper piston, but "
                f"vehicle {vehicle.name!r} brakes that corner with a {diameter * 1e3:g} mm piston",
            )


def _check_memory(header: Header, rates: Rates, table: dict[str, Any], file: Path) -> None:
    """Refuse a run whose preallocated signal buffers (vehicle.loop.closed_loop) cannot fit in the memory
    this machine has available."""
    n_steps = step_count(header.duration, rates.physics_dt)
    need = least_memory(n_steps, steps_per_period(rates.record_dt, rates.physics_dt, name="rates.record_dt"))
    short = shortfall(need)
    if short is not None:
        key = _given(table, "duration")
        raise ParameterError(file, key, table[key], f"{n_steps:.3g} steps of rates.physics_dt = "
                             f"{rates.physics_dt * 1e3:g} ms, recorded every rates.record_dt = "
                             f"{rates.record_dt * 1e3:g} ms: the run {short}")


def _check_pedal(pedal: Any, checks: Checks, table: dict[str, Any], file: Path) -> None:
    """A pressure pedal's largest demand must not exceed checks.max_pressure (above it a pressure is
    unphysical)."""
    if isinstance(pedal, (driver.PressureStep, driver.PressureRamp)) and pedal.pressure > checks.max_pressure:
        brake = table["driver"]["brake"]
        key = _given(brake, "pressure")
        limit = _given(table["checks"], "max_pressure")
        raise ParameterError(file, f"driver.brake.{key}", brake[key],
                             f"the pedal would demand more than checks.{limit} = "
                             f"{checks.max_pressure / PA_PER_BAR:g} bar, where a pressure is unphysical")


def _merge(base: dict[str, Any], top: dict[str, Any], path: tuple[str, ...] = ()) -> dict[str, Any]:
    """Deep merge: tables merge key by key; a driver profile (:data:`_TAGGED_TABLES`) whose ``kind``
    changes, and any other value, is replaced by ``top``'s. (The actuator's ``kind`` merges like any
    key: its files and controller stay "default", the new kind's preset.)"""
    out = copy.deepcopy(base)
    for key, value in top.items():
        old = out.get(key)
        here = (*path, key)
        switched = (here in _TAGGED_TABLES and isinstance(old, dict) and isinstance(value, dict)
                    and "kind" in value and old.get("kind") != value["kind"])
        if isinstance(old, dict) and isinstance(value, dict) and not switched:
            out[key] = _merge(old, value, here)
        else:
            out[key] = copy.deepcopy(value)
    return out


#: The [actuator] keys that name files.
_ACTUATOR_FILES = ("params", "controller_params", "fault_monitor", "release", "stroke_guard", "reference_filter")


def _named_files(table: Any, keys: tuple[str, ...], file: Path) -> Any:
    """``table`` with the files its ``keys`` name resolved for the scenario ``file``: a name that is a
    file beside the scenario, or else in the working directory, becomes that file's absolute path; any
    other name (a shipped set such as ``report_design``, or ``default``) stays as it is."""
    if not isinstance(table, dict):
        return table
    out = dict(table)
    for key in keys:
        value = out.get(key)
        if isinstance(value, str):
            out[key] = _named_file(value, file)
        elif isinstance(value, list):
            out[key] = [_named_file(v, file) if isinstance(v, str) else v for v in value]
    return out


def _named_file(name: str, file: Path) -> str:
    for candidate in (file.parent / name, Path(name)):
        if os.path.isfile(candidate):
            return str(candidate.resolve())
    return name


def _checked(cls: type, table: Any, file: Path, prefix: str) -> Any:
    """from_table, with a dataclass's own consistency check (ValueError) named like a key error."""
    try:
        return from_table(cls, table, file=file, prefix=prefix)
    except ParameterError:
        raise
    except ValueError as exc:
        raise ParameterError(file, prefix, NO_VALUE, str(exc)) from None


def _tagged(kinds: dict[str, type], table: Any, file: Path, prefix: str) -> Any:
    """A table whose ``kind`` key picks the dataclass for the other keys."""
    if not isinstance(table, dict):
        raise ParameterError(file, prefix, table, "expected a table")
    kind = table.get("kind")
    if kind not in kinds:
        raise ParameterError(file, f"{prefix}.kind", kind if kind is not None else NO_VALUE,
                             "expected one of " + ", ".join(repr(k) for k in kinds))
    rest = {k: v for k, v in table.items() if k != "kind"}
    if kinds[kind] is driver.TableSteer and "file" in rest:
        if set(rest) != {"file"}:
            extra = sorted(set(rest) - {"file"})[0]
            raise ParameterError(file, f"{prefix}.{extra}", rest[extra], "a table steering file takes no other key")
        name = rest["file"]
        if not isinstance(name, str) or not os.path.isfile(file.parent / name):
            raise ParameterError(file, f"{prefix}.file", name, "expected the name of a CSV file beside the scenario "
                                 "(header time_s,steer_deg)")
        return driver.read_steer_table(file.parent / name)
    return _checked(kinds[kind], rest, file, prefix)


def _driver(table: Any, file: Path) -> DriverParams:
    if not isinstance(table, dict):
        raise ParameterError(file, "driver", table, "expected a table")
    for key in table:
        if key not in ("steering", "brake", "speed"):
            raise ParameterError(file, f"driver.{key}", table[key], "unknown key; allowed keys: brake, speed, steering")
    return DriverParams(
        steering=_tagged(driver.STEERING_KINDS, table.get("steering"), file, "driver.steering"),
        brake=_tagged(driver.BRAKE_KINDS, table.get("brake"), file, "driver.brake"),
        speed=from_table(driver.SpeedControl, table.get("speed"), file=file, prefix="driver.speed"),
    )


def _with_file(cls: type, table: Any, file: Path, prefix: str) -> Any:
    """A parameter set from ``table['file']`` (bare names in models/ecu) with the table's other keys
    laid over it; a mistake in a value the table does not set is the parameter file's, and named so."""
    if not isinstance(table, dict) or not isinstance(table.get("file"), str):
        raise ParameterError(file, f"{prefix}.file", table.get("file", NO_VALUE) if isinstance(table, dict)
                             else table, "expected the name of a parameter file in models/ecu")
    base_path = model_file(_named_file(table["file"], file), ECU_DIR)
    base = read_toml(base_path)
    changes = {k: v for k, v in table.items() if k != "file"}
    try:
        return _checked(cls, _merge(base, changes), file, prefix)
    except ParameterError as exc:
        key = exc.key[len(prefix) + 1:] if exc.key.startswith(prefix + ".") else ""
        if exc.file != str(file) or changes and (not key or _set_by(key, changes)):
            raise
        raise ParameterError(base_path, key, exc.value, exc.expected) from None  # the file's own value


def _pass_criteria(table: Any, file: Path) -> tuple[dict[str, Bound], bool]:
    if not isinstance(table, dict):
        raise ParameterError(file, "pass", table, "expected a table of metric = {min, max}")
    bounds: dict[str, Bound] = {}
    require = False
    for key, value in table.items():
        if key == "fmvss126":
            if not isinstance(value, bool):
                raise ParameterError(file, "pass.fmvss126", value, "expected true or false")
            require = value
        elif key in METRIC_NAMES:
            bounds[key] = from_table(Bound, value, file=file, prefix=f"pass.{key}")
            if bounds[key].min > bounds[key].max:
                raise ParameterError(file, f"pass.{key}", value, "expected min <= max: no value could pass")
        else:
            raise ParameterError(file, f"pass.{key}", value,
                                 "unknown metric; expected fmvss126 or one of " + ", ".join(METRIC_NAMES))
    return bounds, require
