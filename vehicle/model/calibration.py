"""What the ECU is calibrated with, read from the car: its parameters, its MJCF and its tire."""

from __future__ import annotations

import functools

import numpy as np

from stability.measurements import EcuVehicleData
from vehicle.model.physics import VehiclePhysics
from vehicle.model.road import SURFACE_COLUMNS
from vehicle.model.tire import Tire, TireParams
from vehicle.model.understeer import understeer_gradient
from vehicle.model.vehicle_params import VehicleParams


def ecu_vehicle_data(params: VehicleParams, physics: VehiclePhysics, tire: Tire) -> EcuVehicleData:
    """The facts the ECU is calibrated with, from the vehicle parameters, its MJCF and its tire."""
    loads = params.static_wheel_loads()
    tp = params.tire
    deflection = float(loads.mean()) / tp.vertical_stiffness
    spin_dof = physics.model.joint("FL_spin").dofadr[0]
    spin_body = physics.model.dof_bodyid[spin_dof]
    return EcuVehicleData(
        wheelbase=params.chassis.wheelbase,
        track_front=params.chassis.track_front,
        track_rear=params.chassis.track_rear,
        cg_to_front_axle=params.cg_to_front_axle,
        cg_height=params.chassis.cg_height,
        mass=params.chassis.mass,
        yaw_inertia=params.chassis.yaw_inertia,
        rolling_radius=tp.unloaded_radius - tp.rolling_radius_factor * deflection,
        rolling_radius_per_load=tp.rolling_radius_factor / tp.vertical_stiffness,
        wheel_spin_inertia=float(physics.model.body_inertia[spin_body][1] + physics.model.dof_armature[spin_dof]),
        steering_ratio=params.steering.ratio,
        understeer_gradient=_understeer_gradient(params, tire.params, tire.surface_table.tobytes()),
        cornering_stiffness_rear=2.0 * tire.cornering_stiffness(float(loads[2])),
        brake_torque_per_pa=tuple(float(k) for k in params.brake_torque_per_pa),
        static_load=tuple(float(f) for f in loads),
    )


@functools.lru_cache(maxsize=16)
def _understeer_gradient(params: VehicleParams, tire: TireParams, surface_table: bytes) -> float:
    """understeer_gradient of the car of ``params`` on ``tire`` over the surfaces of ``surface_table``
    (vehicle.model.road.Surfaces, as bytes), worked out once a process (~0.7 ms a car)."""
    return understeer_gradient(params, Tire(tire, np.frombuffer(surface_table).reshape(-1, len(SURFACE_COLUMNS))))
