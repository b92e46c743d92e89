"""Degraded base braking when corners report an actuator fault.

A faulted corner keeps its request (whatever the actuator can still do), but its brake force is
taken as its measured pressure's, clipped to [0, request]. Then, on the base brake (before ESC):

1. redistribute: ``redistribution_share`` of the force the faulted corner misses is asked of the
   healthy wheel on the same side, other axle, up to that wheel's grip mu_i F_z,i (estimated);
2. limit the asymmetric yaw moment: with brake forces F_i = G_i p_i / R, the base brake's yaw
   moment is M = sum(side_i (t_i / 2) F_i) (side +1 left); if |M| exceeds
   ``max_asymmetric_yaw_moment``, the healthy wheels of the stronger side are scaled down until
   it does not.

After ABS (:meth:`DegradedMode.limit_command`) the same limit is applied again to the final
commands: ABS may hold the redistributed wheel far below its request (its grip estimate is an
upper bound), which would leave the other side's wheels a larger moment than the base brake
allowed. The limit widens by the ESC's own yaw-moment demand in that demand's direction, so the
degraded mode never undoes a stabilising ESC moment.
"""

from __future__ import annotations

import numpy as np

from stability.ecu_params import DegradedParams
from stability.measurements import CORNER_SIDE, EcuVehicleData

#: the same side's wheel on the other axle, per corner.
_PARTNER = (2, 3, 0, 1)


class DegradedMode:
    """Fault handling of the base brake (arrays (4,), FL FR RL RR)."""

    def __init__(self, params: DegradedParams, vehicle: EcuVehicleData) -> None:
        self.params = params
        self._gain = np.asarray(vehicle.brake_torque_per_pa, dtype=float)
        self._arm = CORNER_SIDE * vehicle.half_track  # m, signed lever of a brake force
        self._radius = vehicle.rolling_radius
        self.degraded = np.zeros(4, dtype=bool)
        self.asymmetric_moment = np.zeros(1)  # N m after the limit
        self.pressure_pa = np.zeros(4)
        self._force = np.zeros(4)

    def update(self, base_pa: np.ndarray, *, fault: np.ndarray, measured_pa: np.ndarray,
               friction: np.ndarray, load_n: np.ndarray) -> np.ndarray:
        """Adjusted base pressures (4,) in Pa; a view. Without faults: ``base_pa`` unchanged.
        friction (4,) and load_n (4,) N: the estimates bounding each wheel's brake force."""
        out = self.pressure_pa
        np.copyto(out, base_pa)
        np.copyto(self.degraded, fault)
        if not (fault[0] or fault[1] or fault[2] or fault[3]):
            self.asymmetric_moment[0] = 0.0
            return out
        p = self.params
        force = self._force
        for i in range(4):
            if fault[i]:
                actual = min(max(float(measured_pa[i]), 0.0), float(base_pa[i]))
                partner = _PARTNER[i]
                if not fault[partner]:
                    missing = (float(base_pa[i]) - actual) * self._gain[i]  # N m of torque
                    grip = float(friction[partner] * load_n[partner]) * self._radius  # N m
                    room = max(grip - float(out[partner]) * self._gain[partner], 0.0)
                    extra = min(p.redistribution_share * missing, room)
                    out[partner] += extra / self._gain[partner]
                force[i] = actual * self._gain[i] / self._radius
        self.asymmetric_moment[0] = self._limit(out, fault=fault, friction=friction, load_n=load_n,
                                                low=-p.max_asymmetric_yaw_moment,
                                                high=p.max_asymmetric_yaw_moment)
        return out

    def limit_command(self, command_pa: np.ndarray, *, fault: np.ndarray, measured_pa: np.ndarray,
                      friction: np.ndarray, load_n: np.ndarray, esc_moment_nm: float) -> None:
        """Scale down, in place, the stronger side's healthy commands (4,) Pa after ABS so the yaw
        moment of all brake forces stays within +-max_asymmetric_yaw_moment, widened by the ESC's
        demand ``esc_moment_nm`` (N m, + counter-clockwise) on its side. No-op without a fault."""
        if not (fault[0] or fault[1] or fault[2] or fault[3]):
            return
        force = self._force
        for i in range(4):
            if fault[i]:  # what its measured pressure gives, at most its grip (a locked wheel slides)
                force[i] = min(max(float(measured_pa[i]), 0.0) * self._gain[i] / self._radius,
                               float(friction[i] * load_n[i]))
        limit = self.params.max_asymmetric_yaw_moment
        self.asymmetric_moment[0] = self._limit(command_pa, fault=fault, friction=friction, load_n=load_n,
                                                low=-limit + min(esc_moment_nm, 0.0),
                                                high=limit + max(esc_moment_nm, 0.0))

    def _limit(self, pressure_pa: np.ndarray, *, fault: np.ndarray, friction: np.ndarray,
               load_n: np.ndarray, low: float, high: float) -> float:
        """Scale the stronger side's healthy pressures (in place) until the yaw moment lies in
        [low, high] N m; faulted corners' forces are already in ``self._force``. Returns the moment."""
        force = self._force
        for i in range(4):
            if not fault[i]:  # what the wheel can give: its pressure, at most its grip
                force[i] = min(float(pressure_pa[i]) * self._gain[i] / self._radius,
                               float(friction[i] * load_n[i]))
        moment = float(np.dot(self._arm, force))
        if low <= moment <= high:
            return moment
        side, excess = (1.0, moment - high) if moment > high else (-1.0, low - moment)
        healthy = (CORNER_SIDE == side) & ~fault
        strong = float(np.dot(self._arm[healthy], force[healthy])) * side
        scale = max(0.0, 1.0 - excess / strong) if strong > 0.0 else 1.0
        pressure_pa[healthy] *= scale
        force[healthy] *= scale
        return float(np.dot(self._arm, force))

    def reset(self) -> None:
        """Back to the state after construction."""
        self.degraded[:] = False
        self.asymmetric_moment[:] = 0.0
        self.pressure_pa[:] = 0.0
        self._force[:] = 0.0
