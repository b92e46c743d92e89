"""Parameters of one wheel-brake actuator unit (report Ch. 4, App. D), loaded from TOML.

One frozen dataclass per subsystem, an :class:`ActuatorParams` aggregate and the lumped
quantities derived from it once (:class:`DerivedActuator`, ``params.derived``). A file has one
table per subsystem; ``[mechanism]`` holds either an eccentric (``kind = "eccentric"``) or a
ball screw (``kind = "ball-screw"``), each with its own keys.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path

from wheelbrake.foundation import datafiles as paths
from wheelbrake.foundation.parameters import NO_VALUE, ParameterError, choice, from_table, quantity, read_toml
from wheelbrake.foundation.remembered import remembered

ELECTRICAL_MODES = ("ideal-current", "limited")


@dataclasses.dataclass(frozen=True)
class MotorParams:
    """Brushed PMDC motor."""

    torque_constant: float = quantity("N m/A", gt=0.0, doc="k_t, also back-EMF constant V s/rad")
    inertia: float = quantity("kg m^2", gt=0.0, doc="rotor inertia J_motor")
    viscous: float = quantity("N m s", min=0.0, doc="viscous friction B_motor")


@dataclasses.dataclass(frozen=True)
class GearParams:
    """Planetary gearbox; ``ratio`` is output/input speed (theta = ratio * phi)."""

    ratio: float = quantity("1", gt=0.0, max=1.0, doc="n = output/input")
    inertia: float = quantity("kg m^2", min=0.0, doc="J_gear, motor side")
    viscous: float = quantity("N m s", min=0.0, doc="B_gear, motor side")
    efficiency: float = quantity("1", gt=0.0, max=1.0, doc="divides the reflected load torque")


@dataclasses.dataclass(frozen=True)
class EccentricParams:
    """Crank-slider (eccentric) mechanism, eq. 4.6; theta = rotation from the start angle."""

    kind: str = choice("eccentric")
    inertia: float = quantity("kg m^2", min=0.0, doc="J_exc at the eccentric shaft")
    viscous: float = quantity("N m s", min=0.0, doc="B_exc, added unscaled to B_tot (App. D)")
    start_angle: float = quantity("rad", gt=0.0, max=math.pi, doc="alpha, before top dead centre")
    crank_radius: float = quantity("m", gt=0.0, doc="r, eccentric offset")
    rod_length: float = quantity("m", gt=0.0, doc="l, connecting rod")


@dataclasses.dataclass(frozen=True)
class BallScrewParams:
    """Ball screw on the gearbox output (Sec. 3.1.1, App. B.2): x = lead/(2 pi) * theta."""

    kind: str = choice("ball-screw")
    inertia: float = quantity("kg m^2", min=0.0, doc="screw inertia at the gearbox output")
    viscous: float = quantity("N m s", min=0.0, doc="added unscaled to B_tot, as B_exc")
    lead: float = quantity("m", gt=0.0, doc="travel per screw turn")
    efficiency: float = quantity("1", gt=0.0, max=1.0, doc="eta_screw")


@dataclasses.dataclass(frozen=True)
class PreloadParams:
    """Disc-spring stack pushing the rod: F_spring = force - stiffness * x (eq. 4.7)."""

    force: float = quantity("N", min=0.0, doc="F_pre at x = 0")
    stiffness: float = quantity("N/m", min=0.0, doc="k_s")


@dataclasses.dataclass(frozen=True)
class PistonParams:
    """Master-cylinder (actuator) piston and push rod."""

    mass: float = quantity("kg", min=0.0, doc="m_act")
    diameter: float = quantity("m", gt=0.0, doc="d_act")
    damping: float = quantity("N s/m", min=0.0, doc="D_act")
    initial_displacement: float = quantity("m", min=0.0, doc="x_0 added to x (Ch. 7 'constante_x')")


@dataclasses.dataclass(frozen=True)
class CaliperParams:
    """Caliper piston plus pad."""

    mass: float = quantity("kg", gt=0.0, doc="m_cal")
    diameter: float = quantity("m", gt=0.0, doc="d_cal")
    damping: float = quantity("N s/m", min=0.0, doc="D_cal")


@dataclasses.dataclass(frozen=True)
class FluidParams:
    """Brake fluid and the volumes it fills; V_0 = caliper + hose + actuator volume."""

    bulk_modulus: float = quantity("Pa", gt=0.0, doc="beta")
    caliper_volume: float = quantity("m^3", min=0.0, doc="V_cal")
    hose_diameter: float = quantity("m", min=0.0, doc="D_hose")
    hose_length: float = quantity("m", min=0.0, doc="L_hose")
    actuator_volume: float = quantity("m^3", min=0.0, doc="V_act")


@dataclasses.dataclass(frozen=True)
class PadParams:
    """Brake pads in series with the caliper piston: K_pad = count * modulus * area / thickness."""

    modulus: float = quantity("Pa", gt=0.0, doc="E_pad")
    area: float = quantity("m^2", gt=0.0, doc="A_pad")
    thickness: float = quantity("m", gt=0.0, doc="t_pad")
    count: int = quantity("1", min=1, doc="pads loaded in series by the piston")
    gap: float = quantity("m", min=0.0, doc="x_gap, pad-disc clearance")


@dataclasses.dataclass(frozen=True)
class FrictionParams:
    """Motor-side Coulomb friction with stiction (Sec. 5.3), optional Stribeck (Sec. 8.2)."""

    stick_torque: float = quantity("N m", min=0.0, doc="T_stick")
    slip_torque: float = quantity("N m", min=0.0, doc="T_slip <= T_stick")
    stribeck_speed: float = quantity("rad/s", min=0.0, doc="omega_s; 0 = no Stribeck term")


@dataclasses.dataclass(frozen=True)
class ComplianceParams:
    """Extra volumetric compliance in series with the fluid and pads (hose, caliper; Sec. 8.2).

    Extra volume V_extra(P) = linear * P + curve(P); ``curve`` is piecewise linear through the
    origin and the points (curve_pressure[k], curve_volume[k]), extended with its last slope.
    """

    linear: float = quantity("m^3/Pa", min=0.0, doc="C_extra")
    curve_pressure: tuple[float, ...] = quantity("Pa", doc="P-V curve pressures, increasing")
    curve_volume: tuple[float, ...] = quantity("m^3", doc="P-V curve extra volumes, increasing")


@dataclasses.dataclass(frozen=True)
class ElectricalParams:
    """Motor drive: ideal current source (the report) or limited by current, supply and back-EMF."""

    mode: str = choice(*ELECTRICAL_MODES)
    supply_voltage: float = quantity("V", gt=0.0, doc="V_supply (limited mode)")
    resistance: float = quantity("ohm", gt=0.0, doc="winding resistance R")
    current_limit: float = quantity("A", gt=0.0, doc="driver current limit i_max")
    inductance: float = quantity("H", min=0.0, doc="L; 0 = no inductance")
    current_loop_bandwidth: float = quantity("rad/s", gt=0.0, doc="driver current loop (with L)")
    rated_speed: float = quantity("rad/s", gt=0.0, doc="informative: motor speed rating")


@dataclasses.dataclass(frozen=True)
class LimitParams:
    """Bounds beyond which a run is unphysical (SimulationError)."""

    max_pressure: float = quantity("Pa", gt=0.0)
    max_motor_speed: float = quantity("rad/s", gt=0.0)


@dataclasses.dataclass(frozen=True)
class DerivedActuator:
    """Lumped quantities (SI), computed once from :class:`ActuatorParams`."""

    area_act: float  # m^2, A_act = pi d_act^2 / 4
    area_cal: float  # m^2, A_cal
    pad_stiffness: float  # N/m, K_pad
    volume_0: float  # m^3, V_0
    fluid_compliance: float  # m^3/Pa, V_0 / beta
    compliance: float  # m^3/Pa, C = V_0/beta + A_cal^2/K_pad (quasi-static, no extra)
    inertia_total: float  # kg m^2, J_tot = J_motor + J_gear + J_mech n^2 (eq. 4.22)
    viscous_total: float  # N m s, B_tot = B_motor + B_gear + B_mech (App. D, unscaled)
    gap_offset: float  # m, x_gap A_cal / A_act (dead zone at the actuator piston, eq. 5.5)
    efficiency: float  # 1, gear efficiency x screw efficiency
    lead_per_rad: float  # m/rad, lead / (2 pi) for a ball screw, 0 for an eccentric


@dataclasses.dataclass(frozen=True)
class ActuatorParams:
    """One actuator unit; ``derived`` holds the lumped quantities."""

    motor: MotorParams
    gear: GearParams
    mechanism: EccentricParams | BallScrewParams
    preload: PreloadParams
    piston: PistonParams
    caliper: CaliperParams
    fluid: FluidParams
    pad: PadParams
    friction: FrictionParams
    compliance: ComplianceParams
    electrical: ElectricalParams
    limits: LimitParams
    name: str = "actuator"

    @functools.cached_property
    def derived(self) -> DerivedActuator:
        area_act = math.pi * self.piston.diameter**2 / 4.0
        area_cal = math.pi * self.caliper.diameter**2 / 4.0
        pad = self.pad
        pad_stiffness = pad.count * pad.modulus * pad.area / pad.thickness
        fluid = self.fluid
        hose_volume = fluid.hose_length * math.pi * fluid.hose_diameter**2 / 4.0
        volume_0 = fluid.caliper_volume + hose_volume + fluid.actuator_volume
        fluid_compliance = volume_0 / fluid.bulk_modulus
        mech = self.mechanism
        n = self.gear.ratio
        if isinstance(mech, BallScrewParams):
            efficiency = self.gear.efficiency * mech.efficiency
            lead_per_rad = mech.lead / (2.0 * math.pi)
        else:
            efficiency = self.gear.efficiency
            lead_per_rad = 0.0
        return DerivedActuator(
            area_act=area_act,
            area_cal=area_cal,
            pad_stiffness=pad_stiffness,
            volume_0=volume_0,
            fluid_compliance=fluid_compliance,
            compliance=fluid_compliance + area_cal**2 / pad_stiffness,
            inertia_total=self.motor.inertia + self.gear.inertia + mech.inertia * n**2,
            viscous_total=self.motor.viscous + self.gear.viscous + mech.viscous,
            gap_offset=pad.gap * area_cal / area_act,
            efficiency=efficiency,
            lead_per_rad=lead_per_rad,
        )


_SECTIONS: dict[str, type] = {
    "motor": MotorParams,
    "gear": GearParams,
    "preload": PreloadParams,
    "piston": PistonParams,
    "caliper": CaliperParams,
    "fluid": FluidParams,
    "pad": PadParams,
    "friction": FrictionParams,
    "compliance": ComplianceParams,
    "electrical": ElectricalParams,
    "limits": LimitParams,
}
_MECHANISMS: dict[str, type] = {"eccentric": EccentricParams, "ball-screw": BallScrewParams}


def resolve_actuator_file(path: str | Path) -> Path:
    """A path as given, or a bare name (``report_design``) inside models/actuators/."""
    return paths.model_file(path, paths.ACTUATORS_DIR)


def load_actuator_params(path: str | Path) -> ActuatorParams:
    """Load and validate an actuator parameter file (path or bare name in models/actuators/)."""
    return _load_actuator_file(resolve_actuator_file(path))


@remembered
def _load_actuator_file(file: Path) -> ActuatorParams:
    """The parameters of the actuator file ``file``, loaded once a process while it stays."""
    return actuator_params_from_table(read_toml(file), file=file)


def actuator_params_from_table(table: dict, *, file: str | Path) -> ActuatorParams:
    """Build :class:`ActuatorParams` from a parsed TOML table (see :func:`load_actuator_params`)."""
    allowed = set(_SECTIONS) | {"mechanism", "name"}
    for key in table:
        if key not in allowed:
            raise ParameterError(file, key, table[key], "unknown table; allowed: " + ", ".join(sorted(allowed)))
    values: dict = {}
    for section, cls in _SECTIONS.items():
        if section not in table:
            raise ParameterError(file, section, NO_VALUE, "missing table")
        values[section] = from_table(cls, table[section], file=file, prefix=section)
    mech_table = table.get("mechanism")
    if not isinstance(mech_table, dict):
        raise ParameterError(file, "mechanism", mech_table, "missing table with kind = 'eccentric' or 'ball-screw'")
    kind = mech_table.get("kind")
    if kind not in _MECHANISMS:
        raise ParameterError(file, "mechanism.kind", kind, "one of 'eccentric', 'ball-screw'")
    values["mechanism"] = from_table(_MECHANISMS[kind], mech_table, file=file, prefix="mechanism")
    name = table.get("name", Path(file).stem)
    if not isinstance(name, str):
        raise ParameterError(file, "name", name, "expected a string")
    params = ActuatorParams(name=name, **values)
    _check_consistency(params, file)
    return params


def _check_consistency(p: ActuatorParams, file: str | Path) -> None:
    """Cross-field rules a single field's range cannot express."""
    mech = p.mechanism
    if isinstance(mech, EccentricParams) and not mech.rod_length > mech.crank_radius:
        raise ParameterError(file, "mechanism.rod_length", mech.rod_length,
                             f"must exceed crank_radius ({mech.crank_radius:g} m)")
    if p.friction.slip_torque > p.friction.stick_torque:
        raise ParameterError(file, "friction.slip_torque", p.friction.slip_torque,
                             f"must not exceed stick_torque ({p.friction.stick_torque:g} N m)")
    c = p.compliance
    if len(c.curve_pressure) != len(c.curve_volume):
        raise ParameterError(file, "compliance.curve_volume", list(c.curve_volume),
                             f"needs as many points as curve_pressure ({len(c.curve_pressure)})")
    previous_p, previous_v = 0.0, 0.0
    for k, (pk, vk) in enumerate(zip(c.curve_pressure, c.curve_volume)):
        if not pk > previous_p:
            raise ParameterError(file, f"compliance.curve_pressure[{k}]", pk,
                                 f"must be > {previous_p:g} Pa (strictly increasing from 0)")
        if not vk >= previous_v:
            raise ParameterError(file, f"compliance.curve_volume[{k}]", vk,
                                 f"must be >= {previous_v:g} m^3 (volume grows with pressure)")
        previous_p, previous_v = pk, vk
