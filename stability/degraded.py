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
        self._force = np.zeros(4)  # N, each wheel's brake force
        # per-sample access as plain floats
        self._gain_list = self._gain.tolist()  # N m/Pa
        self._arm_list = self._arm.tolist()  # m
        self._side = CORNER_SIDE.tolist()
        self._force_out = memoryview(self._force)
        self._strong_arm = np.zeros(4)  # m, the lever of the stronger side's healthy wheels, else 0
        self._strong_arm_out = memoryview(self._strong_arm)

    def update(self, base_pa: np.ndarray, *, fault: np.ndarray, measured_pa: np.ndarray,
               friction: np.ndarray, load_n: np.ndarray) -> np.ndarray:
        """Adjusted base pressures (4,) in Pa; a view. Without faults: ``base_pa`` unchanged.
        friction (4,) and load_n (4,) N: the estimates bounding each wheel's brake force."""
        out = self.pressure_pa
        out[:] = base_pa
        self.degraded[:] = fault
        f0, f1, f2, f3 = fault.tolist()
        if not (f0 or f1 or f2 or f3):
            self.asymmetric_moment[0] = 0.0
            return out
        p = self.params
        force = self._force_out
        gain, radius = self._gain_list, self._radius
        faulted = (f0, f1, f2, f3)
        base, measured = base_pa.tolist(), measured_pa.tolist()
        grip = self._grip(friction, load_n)
        for i in range(4):
            if faulted[i]:
                actual = measured[i]
                if 0.0 > actual:
                    actual = 0.0
                if base[i] < actual:
                    actual = base[i]
                partner = _PARTNER[i]
                if not faulted[partner]:
                    missing = (base[i] - actual) * gain[i]  # N m of torque
                    room = grip[partner] * radius - float(out[partner]) * gain[partner]  # N m
                    if 0.0 > room:
                        room = 0.0
                    extra = p.redistribution_share * missing
                    if room < extra:
                        extra = room
                    out[partner] += extra / gain[partner]
                force[i] = actual * gain[i] / radius
        self.asymmetric_moment[0] = self._limit(out, faulted=faulted, grip=grip,
                                                low=-p.max_asymmetric_yaw_moment,
                                                high=p.max_asymmetric_yaw_moment)
        return out

    def limit_command(self, command_pa: np.ndarray, *, fault: np.ndarray, measured_pa: np.ndarray,
                      friction: np.ndarray, load_n: np.ndarray, esc_moment_nm: float) -> None:
        """Scale down, in place, the stronger side's healthy commands (4,) Pa after ABS so the yaw
        moment of all brake forces stays within +-max_asymmetric_yaw_moment, widened by the ESC's
        demand ``esc_moment_nm`` (N m, + counter-clockwise) on its side. No-op without a fault."""
        faulted = tuple(fault.tolist())
        if not (faulted[0] or faulted[1] or faulted[2] or faulted[3]):
            return
        force = self._force_out
        gain, radius = self._gain_list, self._radius
        grip = self._grip(friction, load_n)
        measured = measured_pa.tolist()
        for i in range(4):
            if faulted[i]:  # what its measured pressure gives, at most its grip (a locked wheel slides)
                pressure = measured[i]
                value = (0.0 if 0.0 > pressure else pressure) * gain[i] / radius
                force[i] = grip[i] if grip[i] < value else value
        limit = self.params.max_asymmetric_yaw_moment
        self.asymmetric_moment[0] = self._limit(
            command_pa, faulted=faulted, grip=grip,
            low=-limit + (0.0 if 0.0 < esc_moment_nm else esc_moment_nm),
            high=limit + (0.0 if 0.0 > esc_moment_nm else esc_moment_nm))

    @staticmethod
    def _grip(friction: np.ndarray, load_n: np.ndarray) -> list[float]:
        """mu_i F_z,i (4 floats, N): the largest brake force each wheel can transmit."""
        return [mu * load for mu, load in zip(friction.tolist(), load_n.tolist())]

    def _limit(self, pressure_pa: np.ndarray, *, faulted: tuple[bool, ...], grip: list[float],
               low: float, high: float) -> float:
        """Scale the stronger side's healthy pressures (in place) until the yaw moment lies in
        [low, high] N m; faulted corners' forces are already in ``self._force``. Returns the moment.

        The moments are ``np.dot`` products (fused multiply-adds in corner order); the stronger
        side's is the dot product with a lever vector zeroed outside that side's healthy wheels,
        which gives the same sum as the dot product over those wheels alone."""
        force = self._force_out
        gain, radius = self._gain_list, self._radius
        pressure = pressure_pa.tolist()
        for i in range(4):
            if not faulted[i]:  # what the wheel can give: its pressure, at most its grip
                value = pressure[i] * gain[i] / radius
                force[i] = grip[i] if grip[i] < value else value
        moment = float(np.dot(self._arm, self._force))
        if low <= moment <= high:
            return moment
        side, excess = (1.0, moment - high) if moment > high else (-1.0, low - moment)
        healthy = [i for i in range(4) if self._side[i] == side and not faulted[i]]
        strong_arm = self._strong_arm_out
        for i in range(4):
            strong_arm[i] = self._arm_list[i] if i in healthy else 0.0
        strong = float(np.dot(self._strong_arm, self._force)) * side
        scale = 1.0
        if strong > 0.0:
            remaining = 1.0 - excess / strong
            scale = remaining if remaining > 0.0 else 0.0
        for i in healthy:
            pressure_pa[i] *= scale
            force[i] *= scale
        return float(np.dot(self._arm, self._force))

    def reset(self) -> None:
        """Back to the state after construction."""
        self.degraded[:] = False
        self.asymmetric_moment[:] = 0.0
        self.pressure_pa[:] = 0.0
        self._force[:] = 0.0
