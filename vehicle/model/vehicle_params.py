"""Vehicle parameters: the vehicle's TOML file (models/vehicles/), the files it names and what follows
from them. The TOML defines the car; its MuJoCo model is generated from it (vehicle.model.mjcf), or,
where the TOML names an MJCF file, read from that file and checked against the TOML at load
(vehicle.model.mjcf_check)."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

from vehicle.model.driveline import AeroParams, DrivelineParams
from vehicle.model.kinematics import KinematicsParams
from vehicle.model.layout import mass_layout
from vehicle.model.mjcf import vehicle_model
from vehicle.model.mjcf_check import check_mjcf
from vehicle.model.steering import SteeringParams
from vehicle.model.suspension import suspension_rates
from vehicle.model.tire import load_tire
from vehicle.model.vehicle_data import (
    BodyData,
    BrakeData,
    ChassisData,
    LimitData,
    SuspensionData,
    UnsprungData,
    VehicleParams,
    WheelData,
)
from wheelbrake.foundation.datafiles import TIRES_DIR, VEHICLES_DIR, model_file, note_read
from wheelbrake.foundation.errors import NO_VALUE
from wheelbrake.foundation.parameters import ParameterError, described, from_table, quantity, read_toml
from wheelbrake.foundation.remembered import remembered


@dataclasses.dataclass(frozen=True)
class VehicleFile:
    """The vehicle TOML file as written."""

    tire: str = quantity("", doc="tire file name in models/tires/")
    gravity: float = quantity("m/s^2", gt=0.0, doc="gravitational acceleration (overrides an MJCF's)")
    chassis: ChassisData = described("mass properties")
    unsprung: UnsprungData = described("unsprung parts besides the wheels")
    wheel: WheelData = described("each wheel with its tire")
    suspension: SuspensionData = described("suspension targets")
    kinematics: KinematicsParams = described("wheel alignment, its change with travel, steering geometry")
    brakes: BrakeData = described("brakes")
    steering: SteeringParams = described("steering")
    driveline: DrivelineParams = described("driveline")
    aero: AeroParams = described("aerodynamic drag")
    limits: LimitData = described("run limits")
    body: BodyData = described("the body as drawn")
    mjcf: str | None = quantity("", default=None, doc="a hand-written MJCF file next to the TOML (else generated)")


def load_vehicle(name_or_path: str | Path = "equinox", *, file: str | Path | None = None,
                 key: str = "") -> VehicleParams:
    """Load a vehicle TOML (a bare name is looked up in models/vehicles/) and the files it names
    (its tire and, if any, its MJCF, relative to the vehicle file; the MJCF is checked against the
    TOML). ``file``, ``key``: where the name was given, for the error when no such vehicle file exists."""
    path = model_file(name_or_path, VEHICLES_DIR)
    if file is not None and not os.path.isfile(path):
        raise ParameterError(file, key, str(name_or_path), "no such vehicle file (beside the scenario, in the working "
                             "directory or in models/vehicles)")
    return _load_vehicle_file(path)


@remembered
def _load_vehicle_file(path: Path) -> VehicleParams:
    """The vehicle of the file at ``path`` (:func:`load_vehicle`), loaded once a process while its files stay."""
    data = from_table(VehicleFile, read_toml(path), file=path)
    suspension = data.suspension
    for axle in ("front", "rear"):
        frequency, rate = getattr(suspension, f"ride_frequency_{axle}"), getattr(suspension, f"spring_rate_{axle}")
        if (frequency is None) == (rate is None):
            raise ParameterError(path, f"suspension.ride_frequency_{axle}", frequency,
                                 f"give exactly one of ride_frequency_{axle} and spring_rate_{axle} (now {rate})")
    mjcf = None
    if data.mjcf is not None:
        mjcf = path.parent / data.mjcf
        if not os.path.isfile(mjcf):
            raise ParameterError(path, "mjcf", data.mjcf, f"no such MJCF file next to the vehicle file ({mjcf})")
        note_read(mjcf)
    tire = model_file(data.tire, TIRES_DIR, relative_to=path)
    if not os.path.isfile(tire):
        raise ParameterError(path, "tire", data.tire, "no such tire file (beside the vehicle file or in models/tires)")
    params = VehicleParams(
        name=path.stem, mjcf_path=mjcf, gravity=data.gravity, chassis=data.chassis, unsprung=data.unsprung,
        wheel=data.wheel, suspension=suspension, kinematics=data.kinematics,
        tire=load_tire(tire),
        brakes=data.brakes, steering=data.steering, driveline=data.driveline, aero=data.aero,
        limits=data.limits, body=data.body,
    )
    try:
        layout = mass_layout(params)
    except ValueError as exc:
        raise ParameterError(path, "unsprung", NO_VALUE, str(exc)) from None
    try:
        suspension_rates(params, layout)
    except ValueError as exc:
        raise ParameterError(path, "suspension", NO_VALUE, str(exc)) from None
    if mjcf is not None:
        check_mjcf(vehicle_model(params), params, vehicle_file=path, mjcf_file=mjcf)
    return params
