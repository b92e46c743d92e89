"""The car in one object: the vehicle's MuJoCo model with its tires, brakes, steering and aerodynamic drag.

One step (dt, default 1 ms):
    brake torques -> the wheel spin joints' dry friction (dof_frictionloss), steering -> servo targets
    and the steering damper's share of the target rate; mj_step1 (kinematics at t); each wheel's camber
    and toe from its travel and steer angle (vehicle.model.kinematics) -> its spin axis; tires: contact
    patch, inclination (from that axis), slip and its relaxation, Magic Formula forces and aligning
    moment, radial spring-damper load, rolling resistance -> xfrc_applied on each wheel (force at the
    COM + torque (p - xipos) x F + the aligning moment about the road normal), the kingpin moment (the
    aligning moment among its terms) -> the steer joints, drive torque -> the spin joints; aerodynamic
    drag -> the chassis; the energy account's snapshot and the step's world-space works
    (vehicle.model.energy_account); mj_step2 (integrate to t + dt); the account's joint-space works;
    state.

Steering compliance: each front wheel's steer joint is held by a position servo of the steering's
stiffness k at the commanded angle and damped by c relative to it, and carries the kingpin moment M_k,
so it settles M_k / k off its command (vehicle.model.steering).

Wheel-spin slip dynamics are stiff near rest (dT/domega = r R_e dFx/dkappa / max(|v_x|, v_low), a rate of
~1e4 1/s on a 1.2 kg m^2 wheel at walking speed; r the loaded radius): the step integrates them linearly
implicitly. Each spin joint gets the damping b = r R_e max(dFx/dkappa', 0) w / max(|v_x|, v_low), where
w is the share of a change in the kinematic slip that the slip the tire follows takes within the step
(vehicle/model/tire.py: 1 at rest; at speed the tire damper's share and the spring's relaxation over the
step), which MuJoCo's Euler integrator treats implicitly (M + dt D), and an applied torque +b' omega
cancels the damping force -b' omega that mj_step1 computed with the previous step's b', so the forces
stay the explicit tire forces and only the integration becomes implicit in the slip. Measured: a wheel rolling
at 1.6 m/s with a light brake chatters without it (slip ratio std 0.18) and is steady with it (2e-5).

State (read-only arrays, refreshed in place each step, corner order FL FR RL RR): the kinematic
quantities (positions, velocities, wheel speeds and angles, acceleration) are those at ``time`` (the end of
the step); tire quantities (slip, loads, forces, moments, mu, contact points) and the wheel poses are those
of the step just taken (computed from the kinematics at its start).

Speed: numba's dispatcher costs ~0.1 us per array argument, more than the tire physics itself when a
kernel takes MuJoCo's dozen arrays one by one. The kernels therefore read and write MuJoCo's arrays
through views built from their addresses (``_ADDRESS_FIELDS``; MjData and MjModel never move their
buffers), and this module's constants and state live in one packed vector each. A step is one compiled
call (``_step``): it calls MuJoCo's C functions mj_step1 and mj_step2 itself, through their addresses in
the shared library the bindings load (the same code, so bit-identical to mujoco.mj_step1/2), and reads
MuJoCo's warning counters, as the bindings would report them, after mj_step2. Measured on the project's
2-core machine, braking at 25 m/s: 8.2 us a step from Python (MuJoCo 5.4, tires 1.3, the rest of the
kernel 0.4, the Python call 1.1), against 9.7 us with three kernels around the bindings' two calls.
The kinematic wheels (camber, toe, pose, kingpin and spin-axis moments) add ~0.1 us of arithmetic for
four corners and ~0.5 us a step in all (benchmarks/vehicle_step.py, best of alternated runs: 7.95 us
before, 8.41 us with them).
The tire's camber, aligning moment and relaxation added ~0.65 us before the kinematics (7.9 -> 8.6 us
measured side by side).
"""

from __future__ import annotations

import copy
import ctypes
import functools
import math
import platform
from pathlib import Path
from typing import NamedTuple

import mujoco
import numba
import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

from vehicle.model.driveline import aero_drag_n
from vehicle.model.energy_account import (
    QVEL_BEFORE,
    ROLLING_TORQUE,
    STEER_TIRE_MOMENT,
    account_after_step2,
    account_before_step2,
    new_account,
)
from vehicle.model.kinematics import (
    KINEMATICS_SIZE,
    SIDE_SIGN,
    TOE,
    TOE_GAIN,
    corner_kinematics,
    kingpin_moment,
    wheel_axis,
    wheel_quat,
)
from vehicle.model.mjcf import vehicle_model
from vehicle.model.road import Road, layer_at
from vehicle.model.steering import LEFT, RIGHT, Steering, steer_toward
from vehicle.model.tire import (
    C_FX,
    C_FY,
    K_FX,
    N_COEFFICIENTS,
    coefficient_vector,
    magic_formula,
    relax_slip,
    relaxation_share,
    slip_slopes,
)
from vehicle.model.vehicle_params import VehicleParams
from wheelbrake.foundation.corners import CORNERS
from wheelbrake.foundation.errors import SimulationError

# MuJoCo arrays the kernels use, in the order of the address vector: (object, field)
_ADDRESS_FIELDS = (
    ("data", "xpos"), ("data", "xmat"), ("data", "xquat"), ("data", "cvel"), ("data", "subtree_com"),
    ("data", "qpos"), ("data", "qvel"), ("model", "dof_damping"), ("model", "dof_frictionloss"),
    ("data", "qfrc_applied"), ("data", "xfrc_applied"), ("data", "ctrl"),
    ("data", "xipos"), ("data", "qfrc_damper"), ("data", "qfrc_constraint"), ("data", "qfrc_actuator"),
    ("data", "energy"),
)
_XPOS, _XMAT, _XQUAT, _CVEL, _SUBTREE_COM, _QPOS, _QVEL, _DAMPING, _FRICTIONLOSS, _QFRC, _XFRC, _CTRL = range(12)
_XIPOS, _QFRC_DAMPER, _QFRC_CONSTRAINT, _QFRC_ACTUATOR, _ENERGY = range(12, 17)
# then: mjModel*, mjData*, MuJoCo's mj_step1, mj_step2, mj_energyPos and mj_energyVel, and the first
# warning counter (int32)
_MODEL, _DATA, _MJ_STEP1, _MJ_STEP2, _MJ_ENERGY_POS, _MJ_ENERGY_VEL, _WARNINGS = range(17, 24)
#: MuJoCo's functions the kernel calls, in the order of the address vector.
_MUJOCO_FUNCTIONS = ("mj_step1", "mj_step2", "mj_energyPos", "mj_energyVel")

# integer layout: sizes and indices into MuJoCo's arrays
_NBODY, _NQ, _NV, _NU, _CHASSIS, _CTRL_LEFT, _CTRL_RIGHT = range(7)
_WHEEL_BODY, _HUB_BODY, _SPIN_DOF, _SPIN_QPOS, _STEER_QPOS = 7, 11, 15, 19, 23
# where the road table and the surface table sit in the constant vector, and their row counts
_ROAD_START, _ROAD_ROWS, _SURFACE_START, _SURFACE_ROWS = 25, 26, 27, 28
# MuJoCo's warning counters: how many, and the distance between two of them in int32 units
_N_WARNINGS, _WARNING_STRIDE = 29, 30
# the chassis free joint's first qpos (position, then quaternion) and first dof (linear, then angular)
_FREE_QPOS, _FREE_DOF = 31, 32
# the suspension joints' qpos, the steer joints' dofs, and where the per-corner kinematics sit in the
# constant vector (4, KINEMATICS_SIZE)
_SUSPENSION_QPOS, _STEER_DOF, _KINEMATICS_START = 33, 37, 39
_LAYOUT_SIZE = 40

# constant vector: scalar parameters, the Magic Formula coefficients from _COEFFICIENTS on, then the
# road table (P, 6), the surface table (S, 8) and the corners' kinematics (4, KINEMATICS_SIZE), flattened
_R0, _KZ, _CZ, _RE_FACTOR, _F_RR, _V_RR, _V_LOW, _MU_REF, _DRAG, _DT, _STANDSTILL, _MAX_SPEED, _MAX_WHEEL = range(13)
_V_FADE = 13  # the tire's relaxation_fade_speed
_COEFFICIENTS = 14

# state vector: the per-corner block (4, _CORNER_SIZE), then the vehicle block (_VEHICLE_SIZE,)
# columns of the per-corner block
_KAPPA, _ALPHA, _FZ, _MU, _SURFACE, _RE, _FORCE, _CONTACT, _WHEEL_POS, _WHEEL_QUAT = 0, 1, 2, 3, 4, 5, 6, 9, 12, 15
_OMEGA, _SPIN_ANGLE, _STEER_ANGLE, _KINGPIN = 19, 20, 21, 22
# the tire's relaxed slips and their relaxation lengths for the next step (its relaxation state),
# inclination and aligning moment
_KAPPA_RELAXED, _ALPHA_RELAXED, _SIGMA_KAPPA, _SIGMA_ALPHA, _CAMBER, _MZ = 23, 24, 25, 26, 27, 28
_CORNER_SIZE = 29

# entries of the vehicle block
_POS, _QUAT, _YAW, _VEL, _YAW_RATE, _ACC, _SIDESLIP, _SPEED, _VEL_PREV = 0, 3, 7, 8, 11, 12, 15, 16, 17
_VEHICLE_SIZE = 20
#: Floats in the state vector (every one of them recorded each sample by the closed loop).
STATE_SIZE = 4 * _CORNER_SIZE + _VEHICLE_SIZE

# kernel status codes; a MuJoCo warning j reports _WARNING + j
_OK, _BAD_SHAPE, _BAD_BRAKE, _BAD_TIRE, _NOT_FINITE, _TOO_FAST, _WHEEL_TOO_FAST, _WARNING = range(8)


@intrinsic
def _float_pointer(typingctx, address):
    """An int64 address as a float64 pointer (for numba.carray views of MuJoCo's arrays)."""
    signature = types.CPointer(types.float64)(types.int64)

    def codegen(context, builder, sig, args):
        return builder.inttoptr(args[0], context.get_value_type(types.CPointer(types.float64)))

    return signature, codegen


@intrinsic
def _int32_pointer(typingctx, address):
    """An int64 address as an int32 pointer (for MuJoCo's warning counters)."""
    signature = types.CPointer(types.int32)(types.int64)

    def codegen(context, builder, sig, args):
        return builder.inttoptr(args[0], context.get_value_type(types.CPointer(types.int32)))

    return signature, codegen


@intrinsic
def _call_mujoco(typingctx, function, model, data):
    """Call the MuJoCo function at address ``function``, ``void f(const mjModel*, mjData*)``."""
    signature = types.void(types.int64, types.int64, types.int64)

    def codegen(context, builder, sig, args):
        pointer = ir.IntType(8).as_pointer()
        callee = builder.inttoptr(args[0], ir.FunctionType(ir.VoidType(), [pointer, pointer]).as_pointer())
        builder.call(callee, [builder.inttoptr(args[1], pointer), builder.inttoptr(args[2], pointer)])
        return context.get_dummy_value()

    return signature, codegen


def _mujoco_library() -> ctypes.CDLL:
    """The MuJoCo shared library the Python bindings load, from the mujoco package's own folder, by
    the file name it has on each platform the package ships for (opening it again returns the
    loaded library)."""
    folder = Path(mujoco.__file__).parent
    version = mujoco.__version__
    names = {"Windows": ["mujoco.dll"], "Darwin": [f"libmujoco.{version}.dylib", "libmujoco.dylib"]}
    candidates = names.get(platform.system(), [f"libmujoco.so.{version}", "libmujoco.so"])
    for name in candidates:
        if (folder / name).is_file():
            return ctypes.CDLL(str(folder / name))
    raise ImportError(f"the MuJoCo library ({' or '.join(candidates)}) is not in the mujoco package at {folder}")


def _mujoco_function_address(name: str) -> int:
    """Address of one of MuJoCo's C functions in the library the bindings load."""
    return ctypes.cast(getattr(_mujoco_library(), name), ctypes.c_void_p).value


@njit(cache=True, inline="always")
def _view(address, index, rows, columns):
    return numba.carray(_float_pointer(address[index]), (rows, columns))


@njit(cache=True, inline="always")
def _block(vector, layout, start, rows, columns):
    first = layout[start]
    return vector[first:first + layout[rows] * columns].reshape((layout[rows], columns))


@njit(cache=True)
def _pre_step(address, layout, brake, drive, steer_state, steer_geometry, steer_demand, dt):
    """Brake torques (4,) N m -> dof_frictionloss; steering toward the demand (rad) -> servo targets, and
    each steer joint's damping times its target's rate -> qfrc_applied (the damper acts between the
    commanded angle and the wheel: MuJoCo's joint damping -c omega, implicit, plus c omega_target)."""
    if brake.shape[0] != 4 or drive.shape[0] != 4:
        return _BAD_SHAPE
    nv = layout[_NV]
    frictionloss = _view(address, _FRICTIONLOSS, nv, 1)
    damping = _view(address, _DAMPING, nv, 1)
    qfrc = _view(address, _QFRC, nv, 1)
    ctrl = _view(address, _CTRL, layout[_NU], 1)
    for i in range(4):
        b = brake[i]
        if not (b >= 0.0 and b < math.inf):
            return _BAD_BRAKE
        frictionloss[layout[_SPIN_DOF + i], 0] = b
    left, right = steer_state[LEFT], steer_state[RIGHT]
    steer_toward(steer_state, steer_geometry, steer_demand, dt)
    ctrl[layout[_CTRL_LEFT], 0] = steer_state[LEFT]
    ctrl[layout[_CTRL_RIGHT], 0] = steer_state[RIGHT]
    d_left, d_right = layout[_STEER_DOF], layout[_STEER_DOF + 1]
    qfrc[d_left, 0] = damping[d_left, 0] * (steer_state[LEFT] - left) / dt
    qfrc[d_right, 0] = damping[d_right, 0] * (steer_state[RIGHT] - right) / dt
    return _OK


@njit(cache=True, inline="always")
def _steer_tire_moment(kingpin, hub, xfrc, wheel):
    """What the tire puts on a steer joint (N m) besides the force on the wheel: the kingpin moment in
    place of the moment about the joint's own (hub z) axis that MuJoCo takes from that force."""
    return kingpin - (hub[2] * xfrc[wheel, 3] + hub[5] * xfrc[wheel, 4] + hub[8] * xfrc[wheel, 5])


@njit(cache=True, inline="always")
def _rolling_torque(fz, rolling_radius, omega, prm):
    """Rolling-resistance torque (N m) on a spin joint: -f_rr Fz R_e, ramped in over |omega R_e| < v_rr."""
    ramp = min(max(omega * rolling_radius / prm[_V_RR], -1.0), 1.0)
    return -prm[_F_RR] * fz * rolling_radius * ramp


@njit(cache=True)
def _tire_forces(address, layout, drive, prm, state, relax):
    """Tire, drive and aerodynamic forces from the kinematics of mj_step1 (module docstring); the kingpin
    moments on the steer joints (vehicle.model.kinematics).

    prm: the constant vector, holding the road's table (P, 6) (vehicle.model.road.layer_at), the surface
    table (S, 8) (vehicle.model.road.Surfaces) and the corners' kinematics; state: the state vector;
    relax: the tire's relaxed slips relax toward the kinematic ones over one step (False: they are set
    to them, the tire settled).
    """
    road = _block(prm, layout, _ROAD_START, _ROAD_ROWS, 6)
    surface_table = _block(prm, layout, _SURFACE_START, _SURFACE_ROWS, 8)
    start = layout[_KINEMATICS_START]
    kinematics = prm[start:start + 4 * KINEMATICS_SIZE].reshape((4, KINEMATICS_SIZE))
    corner = state[:4 * _CORNER_SIZE].reshape((4, _CORNER_SIZE))
    nbody, nv = layout[_NBODY], layout[_NV]
    xpos = _view(address, _XPOS, nbody, 3)
    xmat = _view(address, _XMAT, nbody, 9)
    xquat = _view(address, _XQUAT, nbody, 4)
    cvel = _view(address, _CVEL, nbody, 6)
    xfrc = _view(address, _XFRC, nbody, 6)
    subtree_com = _view(address, _SUBTREE_COM, nbody, 3)
    qpos = _view(address, _QPOS, layout[_NQ], 1)
    qvel = _view(address, _QVEL, nv, 1)
    damping = _view(address, _DAMPING, nv, 1)
    qfrc = _view(address, _QFRC, nv, 1)
    coefficients = prm[_COEFFICIENTS:_COEFFICIENTS + N_COEFFICIENTS]
    chassis = layout[_CHASSIS]
    com = subtree_com[chassis]
    body = xmat[chassis]
    for i in range(4):
        b = layout[_WHEEL_BODY + i]
        h = layout[_HUB_BODY + i]
        d = layout[_SPIN_DOF + i]
        kin = kinematics[i]
        cx, cy, cz = xpos[b, 0], xpos[b, 1], xpos[b, 2]
        # the kinematic wheel's spin axis in world (camber and toe from the travel and the road-wheel
        # angle, whose cos and sin are the hub's x axis in the chassis frame); its road frame on z = 0
        hub = xmat[h]
        cos_steer = body[0] * hub[0] + body[3] * hub[3] + body[6] * hub[6]
        sin_steer = body[1] * hub[0] + body[4] * hub[3] + body[7] * hub[6]
        ct, st, cc, sc, ax, ay, az = wheel_axis(kin, qpos[layout[_SUSPENSION_QPOS + i], 0], cos_steer, sin_steer, hub)
        ah = math.sqrt(ax * ax + ay * ay)
        exx, exy = ay / ah, -ax / ah
        eyx, eyy = -exy, exx
        # radial direction a x e_x (down) and distance from the wheel centre to the road along it
        rx, ry, rz = az * ax / ah, az * ay / ah, -ah
        reach = cz / ah
        lx, ly, lz = reach * rx, reach * ry, reach * rz
        px, py, pz = cx + lx, cy + ly, cz + lz
        # hub (non-spinning) velocity at the contact point and at the wheel centre
        wx, wy, wz = cvel[h, 0], cvel[h, 1], cvel[h, 2]
        dx, dy, dz = px - com[0], py - com[1], pz - com[2]
        vpx = cvel[h, 3] + wy * dz - wz * dy
        vpy = cvel[h, 4] + wz * dx - wx * dz
        vcz = cvel[h, 5] + wx * (cy - com[1]) - wy * (cx - com[0])
        v_long = vpx * exx + vpy * exy
        v_lat = vpx * eyx + vpy * eyy
        # vertical load: radial spring-damper, never pulling
        deflection = prm[_R0] - reach
        fz = 0.0
        if deflection > 0.0:
            fz = max(prm[_KZ] * deflection - prm[_CZ] * vcz / ah, 0.0)
        rolling_radius = prm[_R0] - prm[_RE_FACTOR] * max(deflection, 0.0)
        omega = qvel[d, 0]
        v_den = max(abs(v_long), prm[_V_LOW])
        kappa = (omega * rolling_radius - v_long) / v_den
        alpha = math.atan(v_lat / v_den)
        # inclination of the spin axis (pointing left) to the road normal z (vehicle/model/tire.py)
        gamma = math.asin(min(max(az, -1.0), 1.0))
        # road friction under the contact point
        k = layer_at(px, py, road)
        mu = road[k, 4]
        s = int(road[k, 5])
        lam = mu / prm[_MU_REF]
        sr = surface_table[s]
        lam_y = lam * sr[1]
        # the forces follow the contact patch's slips, which relax toward the kinematic ones, and are
        # blended with these at low speed; the relaxation lengths over the step: the mean of the last
        # step's and those a first pass ends at (vehicle/model/tire.py)
        row = corner[i]
        speed = abs(v_long)
        share = relaxation_share(speed, prm[_V_FADE])
        gamma_t = share * gamma  # the inclination's forces fade at low speed as the relaxation does
        kappa_t, alpha_t, kappa_relaxed, alpha_relaxed = kappa, alpha, kappa, alpha  # settled
        w_kappa = 1.0
        if relax:
            dt, v_low = prm[_DT], prm[_V_LOW]
            kappa_0, alpha_0 = row[_KAPPA_RELAXED], row[_ALPHA_RELAXED]
            sigma_kappa, sigma_alpha = row[_SIGMA_KAPPA], row[_SIGMA_ALPHA]
            for first in (True, False):
                kappa_p, kappa_relaxed, w_kappa = relax_slip(kappa, kappa_0, sigma_kappa, coefficients[K_FX],
                                                             coefficients[C_FX], speed, dt, v_low)
                alpha_p, alpha_relaxed, _ = relax_slip(alpha, alpha_0, sigma_alpha, 0.0, coefficients[C_FY], speed, dt,
                                                       v_low)
                kappa_t = kappa + share * (kappa_p - kappa)
                alpha_t = alpha + share * (alpha_p - alpha)
                if first:
                    slope_x, slope_y = slip_slopes(kappa_t, alpha_t, gamma_t, fz, lam, lam_y, sr[2], sr[3], sr[4], sr[5],
                                                   sr[6], sr[7], coefficients)
                    sigma_kappa = 0.5 * (sigma_kappa + max(slope_x, 0.0) / coefficients[C_FX])
                    sigma_alpha = 0.5 * (sigma_alpha + max(-slope_y, 0.0) / coefficients[C_FY])
            w_kappa = 1.0 - share + share * w_kappa
        fx, fy, mz, slope_x, slope_y = magic_formula(kappa_t, alpha_t, gamma_t, fz, lam, lam_y, sr[2], sr[3], sr[4],
                                                     sr[5], sr[6], sr[7], coefficients)
        slope = max(slope_x, 0.0)
        # force on the wheel at the contact point: world components, torque (p - xipos) x F about the COM,
        # and the aligning moment about the road normal
        fwx = fx * exx + fy * eyx
        fwy = fx * exy + fy * eyy
        xfrc[b, 0] = fwx
        xfrc[b, 1] = fwy
        xfrc[b, 2] = fz
        xfrc[b, 3] = ly * fz - lz * fwy
        xfrc[b, 4] = lz * fwx - lx * fz
        xfrc[b, 5] = lx * fwy - ly * fwx + mz
        # steer joint: the kingpin moment (the aligning moment one of its terms) in place of the moment
        # about its own vertical axis (through the wheel centre, the wheel's centre of mass) that MuJoCo
        # takes from the force and moment above, so M_z turns the wheel once; spin joint: the moment about
        # the kinematic spin axis in place of that about the hub's y axis
        kingpin = 0.0
        if i < 2:
            kingpin = kingpin_moment(kin, fx, fy, mz)
            qfrc[layout[_STEER_DOF + i], 0] += _steer_tire_moment(kingpin, hub, xfrc, b)
        spin_axis_moment = (ax - hub[1]) * xfrc[b, 3] + (ay - hub[4]) * xfrc[b, 4] + (az - hub[7]) * xfrc[b, 5]
        # spin joint: drive, rolling resistance, implicit slip damping (module docstring); the force
        # answers a change of wheel speed within the step through the share w_kappa of it kappa_t takes
        rolling = _rolling_torque(fz, rolling_radius, omega, prm)
        qfrc[d, 0] = drive[i] + rolling + damping[d, 0] * omega + spin_axis_moment
        damping[d, 0] = reach * rolling_radius * slope * w_kappa / v_den
        if not (math.isfinite(fx) and math.isfinite(fy) and math.isfinite(mz) and math.isfinite(fz)
                and math.isfinite(qfrc[d, 0])):
            return _BAD_TIRE
        row[_KAPPA] = kappa
        row[_ALPHA] = alpha
        row[_KAPPA_RELAXED] = kappa_relaxed
        row[_ALPHA_RELAXED] = alpha_relaxed
        row[_SIGMA_KAPPA] = slope / coefficients[C_FX]
        row[_SIGMA_ALPHA] = max(-slope_y, 0.0) / coefficients[C_FY]
        row[_CAMBER] = gamma
        row[_MZ] = mz
        row[_FZ] = fz
        row[_MU] = mu
        row[_SURFACE] = s
        row[_RE] = rolling_radius
        row[_FORCE], row[_FORCE + 1], row[_FORCE + 2] = fx, fy, fz
        row[_CONTACT], row[_CONTACT + 1], row[_CONTACT + 2] = px, py, pz
        row[_WHEEL_POS], row[_WHEEL_POS + 1], row[_WHEEL_POS + 2] = cx, cy, cz
        row[_KINGPIN] = kingpin
        wheel_quat(xquat[h], xquat[b], ct, st, cc, sc, row[_WHEEL_QUAT:_WHEEL_QUAT + 4])
    # aerodynamic drag at the chassis against its horizontal velocity
    vx, vy = cvel[chassis, 3], cvel[chassis, 4]
    speed = math.sqrt(vx * vx + vy * vy)
    drag_per_speed = aero_drag_n(speed, prm[_DRAG], 1.0) / speed if speed > 0.0 else 0.0
    xfrc[chassis, 0] = -drag_per_speed * vx
    xfrc[chassis, 1] = -drag_per_speed * vy
    return _OK


@njit(cache=True)
def _read_state(address, layout, prm, state):
    """Chassis and wheel state at the end of the step into the state vector; a status code."""
    corner = state[:4 * _CORNER_SIZE].reshape((4, _CORNER_SIZE))
    vehicle = state[4 * _CORNER_SIZE:]
    start = layout[_KINEMATICS_START]
    kinematics = prm[start:start + 4 * KINEMATICS_SIZE].reshape((4, KINEMATICS_SIZE))
    warnings = _int32_pointer(address[_WARNINGS])
    for j in range(layout[_N_WARNINGS]):
        if warnings[j * layout[_WARNING_STRIDE]] > 0:
            return _WARNING + j
    nq, nv = layout[_NQ], layout[_NV]
    qpos = _view(address, _QPOS, nq, 1)
    qvel = _view(address, _QVEL, nv, 1)
    total = 0.0
    for j in range(nq):
        total += qpos[j, 0]
    for j in range(nv):
        total += qvel[j, 0]
    if not math.isfinite(total):
        return _NOT_FINITE
    fq, fd = layout[_FREE_QPOS], layout[_FREE_DOF]
    w, x, y, z = qpos[fq + 3, 0], qpos[fq + 4, 0], qpos[fq + 5, 0], qpos[fq + 6, 0]
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    cos_yaw, sin_yaw = math.cos(yaw), math.sin(yaw)
    vwx, vwy, vwz = qvel[fd, 0], qvel[fd + 1, 0], qvel[fd + 2, 0]
    # chassis rotation matrix (body -> world)
    r00 = 1.0 - 2.0 * (y * y + z * z)
    r01 = 2.0 * (x * y - w * z)
    r02 = 2.0 * (x * z + w * y)
    r10 = 2.0 * (x * y + w * z)
    r11 = 1.0 - 2.0 * (x * x + z * z)
    r12 = 2.0 * (y * z - w * x)
    r20 = 2.0 * (x * z - w * y)
    r21 = 2.0 * (y * z + w * x)
    r22 = 1.0 - 2.0 * (x * x + y * y)
    dt = prm[_DT]
    awx = (vwx - vehicle[_VEL_PREV]) / dt
    awy = (vwy - vehicle[_VEL_PREV + 1]) / dt
    awz = (vwz - vehicle[_VEL_PREV + 2]) / dt
    vehicle[_VEL_PREV], vehicle[_VEL_PREV + 1], vehicle[_VEL_PREV + 2] = vwx, vwy, vwz
    for j in range(7):
        vehicle[_POS + j] = qpos[fq + j, 0]  # position, then quaternion
    vehicle[_YAW] = yaw
    vx = cos_yaw * vwx + sin_yaw * vwy
    vy = -sin_yaw * vwx + cos_yaw * vwy
    vehicle[_VEL], vehicle[_VEL + 1], vehicle[_VEL + 2] = vx, vy, vwz
    vehicle[_YAW_RATE] = r20 * qvel[fd + 3, 0] + r21 * qvel[fd + 4, 0] + r22 * qvel[fd + 5, 0]
    vehicle[_ACC] = r00 * awx + r10 * awy + r20 * awz
    vehicle[_ACC + 1] = r01 * awx + r11 * awy + r21 * awz
    vehicle[_ACC + 2] = r02 * awx + r12 * awy + r22 * awz
    speed = math.sqrt(vx * vx + vy * vy)
    vehicle[_SIDESLIP] = math.atan2(vy, vx) if speed > prm[_STANDSTILL] else 0.0
    vehicle[_SPEED] = speed
    status = _TOO_FAST if speed > prm[_MAX_SPEED] else _OK
    for i in range(4):
        omega = qvel[layout[_SPIN_DOF + i], 0]
        corner[i, _OMEGA] = omega
        corner[i, _SPIN_ANGLE] = qpos[layout[_SPIN_QPOS + i], 0]
        kin = kinematics[i]
        toe = -kin[SIDE_SIGN] * (kin[TOE] + kin[TOE_GAIN] * qpos[layout[_SUSPENSION_QPOS + i], 0])
        corner[i, _STEER_ANGLE] = toe + (qpos[layout[_STEER_QPOS + i], 0] if i < 2 else 0.0)
        if abs(omega) > prm[_MAX_WHEEL]:
            status = _WHEEL_TOO_FAST
    return status


@njit(cache=True)
def _account_before_step2(address, layout, prm, state, account, scratch):
    """The energy account's snapshot and world-space works after the tire forces (vehicle.model.energy_account)."""
    _call_mujoco(address[_MJ_ENERGY_POS], address[_MODEL], address[_DATA])
    _call_mujoco(address[_MJ_ENERGY_VEL], address[_MODEL], address[_DATA])
    nbody = layout[_NBODY]
    corner = state[:4 * _CORNER_SIZE].reshape((4, _CORNER_SIZE))
    account_before_step2(
        account, scratch, _view(address, _ENERGY, 2, 1)[:, 0], _view(address, _CVEL, nbody, 6),
        _view(address, _XPOS, nbody, 3), _view(address, _XIPOS, nbody, 3), _view(address, _XFRC, nbody, 6),
        _view(address, _SUBTREE_COM, nbody, 3)[layout[_CHASSIS]], _view(address, _QVEL, layout[_NV], 1),
        layout[_WHEEL_BODY:_WHEEL_BODY + 4], layout[_CHASSIS], corner[:, _CONTACT:_CONTACT + 3],
        corner[:, _WHEEL_POS:_WHEEL_POS + 3], corner[:, _FZ], prm[_R0], prm[_KZ], prm[_DT])


@njit(cache=True)
def _account_after_step2(address, layout, prm, state, drive, scratch):
    """The energy account's joint-space works of the step (vehicle.model.energy_account)."""
    nv, nbody = layout[_NV], layout[_NBODY]
    corner = state[:4 * _CORNER_SIZE].reshape((4, _CORNER_SIZE))
    xmat = _view(address, _XMAT, nbody, 9)
    xfrc = _view(address, _XFRC, nbody, 6)
    for i in range(4):  # from the wheel speeds the step's tire forces were computed from
        omega = scratch[QVEL_BEFORE + layout[_SPIN_DOF + i]]
        scratch[ROLLING_TORQUE + i] = _rolling_torque(corner[i, _FZ], corner[i, _RE], omega, prm)
    for i in range(2):
        scratch[STEER_TIRE_MOMENT + i] = _steer_tire_moment(corner[i, _KINGPIN], xmat[layout[_HUB_BODY + i]], xfrc,
                                                            layout[_WHEEL_BODY + i])
    account_after_step2(
        scratch, _view(address, _QVEL, nv, 1), _view(address, _DAMPING, nv, 1), _view(address, _QFRC, nv, 1),
        _view(address, _QFRC_DAMPER, nv, 1), _view(address, _QFRC_CONSTRAINT, nv, 1),
        _view(address, _QFRC_ACTUATOR, nv, 1), drive, layout[_SPIN_DOF:_SPIN_DOF + 4],
        layout[_STEER_DOF:_STEER_DOF + 2], prm[_DT])


@njit(cache=True)
def _step(address, layout, prm, state, brake, drive, steer_state, steer_geometry, steer_demand, account, scratch):
    """One physics step in one call: brakes and steering, mj_step1, tire forces, the energy account's
    snapshot, mj_step2, the account's joint-space works, state.

    Returns a status code; on an error the step stops where it was found (before mj_step1 for bad
    inputs, before mj_step2 for a bad tire force)."""
    status = _pre_step(address, layout, brake, drive, steer_state, steer_geometry, steer_demand, prm[_DT])
    if status != _OK:
        return status
    _call_mujoco(address[_MJ_STEP1], address[_MODEL], address[_DATA])
    status = _tire_forces(address, layout, drive, prm, state, True)
    if status != _OK:
        return status
    _account_before_step2(address, layout, prm, state, account, scratch)
    _call_mujoco(address[_MJ_STEP2], address[_MODEL], address[_DATA])
    _account_after_step2(address, layout, prm, state, drive, scratch)
    return _read_state(address, layout, prm, state)


class CarArrays(NamedTuple):
    """What the car's step kernel (``_step``) works on besides the torques and the steering demand; a
    compiled loop takes it as a plain tuple (numba types a plain tuple on its fast path) and calls
    :func:`step_car` with it."""

    address: np.ndarray  # int64: MuJoCo's arrays and functions (_ADDRESS_FIELDS, then _MODEL ...)
    layout: np.ndarray  # int64: sizes and indices into MuJoCo's arrays (_NBODY ...)
    constants: np.ndarray  # float64: parameters, Magic Formula coefficients, road and surface tables
    state: np.ndarray  # float64: the per-corner block, then the vehicle block
    steer_state: np.ndarray  # the steering's state (vehicle.model.steering)
    steer_geometry: np.ndarray  # the steering's geometry
    energy_account: np.ndarray  # float64: the energy account's recorded block (vehicle.model.energy_account)
    energy_scratch: np.ndarray  # float64: the energy account's running works and saved forces


@njit(cache=True)
def step_car(car, brake, drive, steer_demand):
    """``_step`` on :class:`CarArrays` given as a tuple; returns its status code (``_OK`` for a good step)."""
    c = CarArrays(*car)
    return _step(c.address, c.layout, c.constants, c.state, brake, drive, c.steer_state, c.steer_geometry, steer_demand,
                 c.energy_account, c.energy_scratch)


#: VehiclePhysics's state arrays (views of its state vector)
_STATE_ARRAYS = ("slip_ratio", "slip_angle_rad", "relaxed_slip_ratio", "relaxed_slip_angle_rad", "camber_rad",
                 "aligning_moment_nm", "normal_load_n", "mu", "rolling_radius_m", "tire_force_n",
                 "contact_point_m", "wheel_pos_m", "wheel_quat", "wheel_speed_rad_s", "wheel_angle_rad",
                 "road_wheel_angle_rad", "kingpin_moment_nm", "surface_index", "position_m", "body_quat", "velocity_body_mps",
                 "accel_body_mps2")


def _name_id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
    index = mujoco.mj_name2id(model, kind, name)
    if index < 0:
        raise ValueError(f"the MJCF has no {kind.name.removeprefix('mjOBJ_').lower()} named '{name}'")
    return index


def _model_of(params: VehicleParams) -> mujoco.MjModel:
    """A model of its own for a car of ``params`` (the run changes some of its arrays): a copy of the
    one compiled for them before in this process (a sweep builds the same car run after run;
    compiling it costs ~1.4 ms, copying it ~0.03 ms), its MJCF file's bytes part of the key."""
    mjcf = None if params.mjcf_path is None else Path(params.mjcf_path).read_bytes()
    return copy.copy(_compiled_model(params, mjcf))


@functools.lru_cache(maxsize=8)
def _compiled_model(params: VehicleParams, mjcf: bytes | None) -> mujoco.MjModel:
    """The compiled model of ``params`` (whose MJCF file holds ``mjcf``), never stepped itself."""
    return vehicle_model(params)


class VehiclePhysics:
    """The car on a road: owns the MuJoCo model and data and steps them with tires, brakes and steering.

    params: vehicle data (vehicle.model.vehicle_params.load_vehicle); road: friction map; dt: step (s).

    State after each step (read-only views, refreshed in place; corner order FL FR RL RR):
    wheel_speed_rad_s (4,), wheel_angle_rad (4,) spin angle, road_wheel_angle_rad (4,) each wheel's
    heading to the chassis (steer and toe), kingpin_moment_nm (4,) (rear 0),
    slip_ratio (4,), slip_angle_rad (4,) the kinematic slips, relaxed_slip_ratio (4,),
    relaxed_slip_angle_rad (4,) the tire's relaxation state (vehicle/model/tire.py: the forces follow the
    contact patch's slips, between these and the kinematic ones), camber_rad (4,) the tire's inclination
    (from the kinematic wheel's spin axis), normal_load_n (4,), rolling_radius_m (4,),
    tire_force_n (4, 3) (Fx, Fy, Fz) in each wheel's road frame, aligning_moment_nm (4,) the tire's Mz
    about the road normal, mu (4,), contact_point_m (4, 3) world,
    wheel_pos_m (4, 3), wheel_quat (4, 4) (w, x, y, z) the kinematic wheel's pose, surface_index (4,) the
    row of road.surfaces under each wheel (stored as float); position_m (3,) the vehicle CG at design ride
    height (chassis frame origin) in world, body_quat (4,) (w, x, y, z), velocity_body_mps (3,) in the
    heading frame, accel_body_mps2 (3,) as a body-fixed accelerometer reads it without gravity;
    yaw_rad, yaw_rate_rad_s, sideslip_rad, speed_mps, steer_wheel_angle_rad; time (s).
    """

    def __init__(self, params: VehicleParams, road: Road, *, dt: float = 1e-3) -> None:
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f"dt must be a positive number of seconds, got {dt!r}")
        self.params = params
        self.road = road
        self.dt = float(dt)
        self.model = _model_of(params)
        self.data = mujoco.MjData(self.model)
        m = self.model
        m.opt.timestep = self.dt
        m.opt.gravity[:] = (0.0, 0.0, -params.gravity)
        m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT  # tires are computed forces; the
        # MJCF's tire-ground contacts exist only so the file stands on its wheels in a viewer
        body, joint = mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_JOINT
        self._chassis = _name_id(m, body, "chassis")
        free_joint = m.body_jntadr[self._chassis]
        if free_joint < 0 or m.jnt_type[free_joint] != mujoco.mjtJoint.mjJNT_FREE:
            raise ValueError("the chassis body must carry a free joint as its first joint")
        self._free_qpos, self._free_dof = int(m.jnt_qposadr[free_joint]), int(m.jnt_dofadr[free_joint])
        self._carriers = np.array([_name_id(m, body, f"{c}_carrier") for c in CORNERS])
        hubs = [_name_id(m, body, name) for name in ("FL_knuckle", "FR_knuckle", "RL_carrier", "RR_carrier")]
        wheels = [_name_id(m, body, f"{c}_wheel") for c in CORNERS]
        spin = [_name_id(m, joint, f"{c}_spin") for c in CORNERS]
        steer = [_name_id(m, joint, f"{c}_steer") for c in CORNERS[:2]]
        suspension = [_name_id(m, joint, f"{c}_suspension") for c in CORNERS]
        self._spin_dof = m.jnt_dofadr[spin].copy()
        self._suspension_joint = np.array(suspension)
        self._steer_dof = m.jnt_dofadr[steer].copy()
        actuator = mujoco.mjtObj.mjOBJ_ACTUATOR
        self._ctrl_left, self._ctrl_right = (_name_id(m, actuator, f"{c}_steer") for c in CORNERS[:2])
        layout = np.zeros(_LAYOUT_SIZE, dtype=np.int64)
        layout[[_NBODY, _NQ, _NV, _NU]] = (m.nbody, m.nq, m.nv, m.nu)
        layout[[_CHASSIS, _CTRL_LEFT, _CTRL_RIGHT]] = (self._chassis, self._ctrl_left, self._ctrl_right)
        layout[_WHEEL_BODY:_WHEEL_BODY + 4] = wheels
        layout[_HUB_BODY:_HUB_BODY + 4] = hubs
        layout[_SPIN_DOF:_SPIN_DOF + 4] = self._spin_dof
        layout[_SPIN_QPOS:_SPIN_QPOS + 4] = m.jnt_qposadr[spin]
        layout[_STEER_QPOS:_STEER_QPOS + 2] = m.jnt_qposadr[steer]
        layout[[_FREE_QPOS, _FREE_DOF]] = (self._free_qpos, self._free_dof)
        layout[_SUSPENSION_QPOS:_SUSPENSION_QPOS + 4] = m.jnt_qposadr[suspension]
        layout[_STEER_DOF:_STEER_DOF + 2] = self._steer_dof
        self._layout = layout
        owners = {"model": self.model, "data": self.data}
        for owner, name in _ADDRESS_FIELDS:
            array = getattr(owners[owner], name)
            if array.dtype != np.float64 or not array.flags.c_contiguous:
                raise TypeError(f"MuJoCo's {owner}.{name} is not a contiguous float64 array")
        warnings = self.data.warning.number  # a strided view of MuJoCo's warning counters
        if warnings.dtype != np.int32 or warnings.strides[0] % warnings.itemsize:
            raise TypeError("MuJoCo's data.warning.number is not an int32 array")
        layout[_N_WARNINGS] = warnings.shape[0]
        layout[_WARNING_STRIDE] = warnings.strides[0] // warnings.itemsize
        self._address = np.array(
            [getattr(owners[owner], name).ctypes.data for owner, name in _ADDRESS_FIELDS]
            + [self.model._address, self.data._address]  # mjModel*, mjData*
            + [_mujoco_function_address(name) for name in _MUJOCO_FUNCTIONS] + [warnings.ctypes.data],
            dtype=np.int64,
        )

        tire, limits = params.tire, params.limits
        scalars = np.zeros(_COEFFICIENTS)
        scalars[[_R0, _KZ, _CZ, _RE_FACTOR, _F_RR, _V_RR, _V_LOW, _MU_REF, _V_FADE]] = (
            tire.unloaded_radius, tire.vertical_stiffness, tire.vertical_damping, tire.rolling_radius_factor,
            tire.rolling_resistance, tire.rolling_resistance_speed, tire.slip_speed_floor, tire.mu_reference,
            tire.relaxation_fade_speed,
        )
        scalars[_DRAG] = params.aero.air_density * params.aero.drag_area
        scalars[[_DT, _STANDSTILL, _MAX_SPEED, _MAX_WHEEL]] = (
            self.dt, limits.standstill_speed, limits.max_speed, limits.max_wheel_speed,
        )
        coefficients = coefficient_vector(tire)
        layout[_ROAD_START] = _COEFFICIENTS + coefficients.size
        layout[_ROAD_ROWS] = road.table.shape[0]
        layout[_SURFACE_START] = layout[_ROAD_START] + road.table.size
        layout[_SURFACE_ROWS] = road.surfaces.table.shape[0]
        layout[_KINEMATICS_START] = layout[_SURFACE_START] + road.surfaces.table.size
        self._prm = np.concatenate([scalars, coefficients, road.table.ravel(), road.surfaces.table.ravel(),
                                    corner_kinematics(params.kinematics).ravel()])

        self.steering = Steering(
            params.steering, wheelbase_m=params.chassis.wheelbase, track_m=params.chassis.track_front
        )
        self.brake_torque_per_pa = params.brake_torque_per_pa
        self.brake_torque_per_pa.flags.writeable = False
        self._set_static_spring_preload()

        self._state = np.zeros(STATE_SIZE)
        self._account, self._scratch = new_account(m.nv)
        self.energy_account_j = self._account.view()
        self.energy_account_j.flags.writeable = False
        self._vehicle = self._state[4 * _CORNER_SIZE:]
        self._drive = np.zeros(4)
        c, v = self._state[:4 * _CORNER_SIZE].reshape(4, _CORNER_SIZE), self._vehicle
        self.slip_ratio = c[:, _KAPPA]
        self.slip_angle_rad = c[:, _ALPHA]
        self.relaxed_slip_ratio = c[:, _KAPPA_RELAXED]
        self.relaxed_slip_angle_rad = c[:, _ALPHA_RELAXED]
        self.camber_rad = c[:, _CAMBER]
        self.aligning_moment_nm = c[:, _MZ]
        self.normal_load_n = c[:, _FZ]
        self.mu = c[:, _MU]
        self.rolling_radius_m = c[:, _RE]
        self.tire_force_n = c[:, _FORCE:_FORCE + 3]
        self.contact_point_m = c[:, _CONTACT:_CONTACT + 3]
        self.wheel_pos_m = c[:, _WHEEL_POS:_WHEEL_POS + 3]
        self.wheel_quat = c[:, _WHEEL_QUAT:_WHEEL_QUAT + 4]
        self.wheel_speed_rad_s = c[:, _OMEGA]
        self.wheel_angle_rad = c[:, _SPIN_ANGLE]
        self.road_wheel_angle_rad = c[:, _STEER_ANGLE]
        self.kingpin_moment_nm = c[:, _KINGPIN]
        self.surface_index = c[:, _SURFACE]
        self.position_m = v[_POS:_POS + 3]
        self.body_quat = v[_QUAT:_QUAT + 4]
        self.velocity_body_mps = v[_VEL:_VEL + 3]
        self.accel_body_mps2 = v[_ACC:_ACC + 3]
        for name in _STATE_ARRAYS:
            getattr(self, name).flags.writeable = False
        self._views = {name: getattr(self, name) for name in _STATE_ARRAYS}
        self._views["energy_account_j"] = self.energy_account_j
        for name, index in (("speed_mps", _SPEED), ("yaw_rad", _YAW), ("yaw_rate_rad_s", _YAW_RATE),
                            ("sideslip_rad", _SIDESLIP)):
            self._views[name] = v[index:index + 1].reshape(())
            self._views[name].flags.writeable = False
        self._steer_state, self._steer_geometry = self.steering.state, self.steering.geometry
        self.reset(speed_mps=0.0)

    # --- scalar state -------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time (s) of the state."""
        return float(self.data.time)

    @property
    def yaw_rad(self) -> float:
        """Heading (rad), positive counter-clockwise from the world x axis."""
        return float(self._vehicle[_YAW])

    @property
    def yaw_rate_rad_s(self) -> float:
        """Yaw rate (rad/s), positive counter-clockwise seen from above."""
        return float(self._vehicle[_YAW_RATE])

    @property
    def sideslip_rad(self) -> float:
        """Vehicle sideslip atan2(v_y, v_x) (rad) in the heading frame; 0 at standstill."""
        return float(self._vehicle[_SIDESLIP])

    @property
    def speed_mps(self) -> float:
        """Horizontal speed of the CG (m/s)."""
        return float(self._vehicle[_SPEED])

    @property
    def steer_wheel_angle_rad(self) -> float:
        """Steering-wheel angle after the steering's rate limit (rad, positive left)."""
        return self.steering.wheel_angle_rad

    def state_views(self) -> dict[str, np.ndarray]:
        """Name -> read-only view of the state vector, refreshed in place each step: the state arrays and
        the scalars speed_mps, yaw_rad, yaw_rate_rad_s, sideslip_rad as 0-d views (for recording by copy)."""
        return self._views

    def brake_gain(self, corner: int) -> float:
        """Brake torque per caliper pressure 2 mu_pad A_cal r_eff (N m/Pa) of one corner (0..3)."""
        return float(self.brake_torque_per_pa[corner])

    # --- setup --------------------------------------------------------------------------------------
    def _corner_static_loads(self) -> tuple[np.ndarray, np.ndarray]:
        """Static load (4,) N on each suspension spring and on each tire, from the model's masses."""
        m = self.model
        g = -m.opt.gravity[2]
        unsprung = m.body_subtreemass[self._carriers]
        sprung = m.body_subtreemass[self._chassis] - unsprung.sum()
        x_front, x_rear = m.body_pos[self._carriers[0], 0], m.body_pos[self._carriers[2], 0]
        front_share = (m.body_ipos[self._chassis, 0] - x_rear) / (x_front - x_rear)
        axle = np.array([front_share, front_share, 1.0 - front_share, 1.0 - front_share])
        spring = 0.5 * sprung * g * axle
        return spring, spring + unsprung * g

    def _set_static_spring_preload(self) -> None:
        """Spring references so the car rests at suspension position 0 under its static loads."""
        m = self.model
        spring, _ = self._corner_static_loads()
        qpos = m.jnt_qposadr[self._suspension_joint]
        m.qpos_spring[qpos] = -spring / m.jnt_stiffness[self._suspension_joint]

    def static_wheel_loads(self) -> np.ndarray:
        """Static tire loads (4,) in N that the model's masses give (they sum to m g)."""
        return self._corner_static_loads()[1]

    def reset(self, *, speed_mps: float, x: float = 0.0, y: float = 0.0, yaw: float = 0.0) -> None:
        """Put the car at (x, y) m heading ``yaw`` rad, settled on its suspension under the static loads,
        moving straight ahead at ``speed_mps`` with the wheels rolling at v / R_e; steering centred."""
        limit = self.params.limits.max_speed
        if not (math.isfinite(speed_mps) and 0.0 <= speed_mps <= limit):
            raise ValueError(f"speed_mps must be in [0, {limit}] m/s, got {speed_mps!r}")
        m, d, tire = self.model, self.data, self.params.tire
        mujoco.mj_resetData(m, d)
        m.dof_frictionloss[self._spin_dof] = 0.0
        m.dof_damping[self._spin_dof] = 0.0
        _, loads = self._corner_static_loads()
        deflection = loads / tire.vertical_stiffness
        height = tire.unloaded_radius - deflection  # wheel-centre heights (4,)
        local = m.body_pos[self._carriers]  # wheel centres in the chassis frame at suspension position 0
        (x_front, _, z_front), (x_rear, _, z_rear) = local[0], local[2]
        pitch = 0.0
        for _ in range(4):  # fixed point; exact in one pass when both axles sit at the same height
            rise = (height[2] - height[0]) + (z_front - z_rear) * math.cos(pitch)
            pitch = math.asin(rise / (x_front - x_rear))
        quat = np.empty(4)
        mujoco.mju_mulQuat(
            quat,
            np.array([math.cos(0.5 * yaw), 0.0, 0.0, math.sin(0.5 * yaw)]),
            np.array([math.cos(0.5 * pitch), 0.0, math.sin(0.5 * pitch), 0.0]),
        )
        q, v = self._free_qpos, self._free_dof
        d.qpos[q:q + 3] = (x, y, height[0] + x_front * math.sin(pitch) - z_front * math.cos(pitch))
        d.qpos[q + 3:q + 7] = quat
        d.qvel[v:v + 3] = (speed_mps * math.cos(yaw), speed_mps * math.sin(yaw), 0.0)
        self.steering.reset()
        d.ctrl[self._ctrl_left] = self.steering.left_rad
        d.ctrl[self._ctrl_right] = self.steering.right_rad
        self._drive[:] = 0.0
        mujoco.mj_forward(m, d)
        # the wheels rolling at v / R_e: a first tire pass gives the pose's rolling radii (camber and
        # toe tilt the wheels), then the slip damping and applied forces it set are cleared again
        self._check(_tire_forces(self._address, self._layout, self._drive, self._prm, self._state, False))
        d.qvel[self._spin_dof] = speed_mps / self.rolling_radius_m
        m.dof_damping[self._spin_dof] = 0.0
        d.qfrc_applied[:] = 0.0
        mujoco.mj_forward(m, d)
        self._vehicle[_VEL_PREV:_VEL_PREV + 3] = d.qvel[v:v + 3]
        self._check(_tire_forces(self._address, self._layout, self._drive, self._prm, self._state, False))
        self._check(_read_state(self._address, self._layout, self._prm, self._state))
        self._open_energy_account()

    def _open_energy_account(self) -> None:
        """The energy account at rest of every work: the snapshot of the reset state, nothing paid yet, and
        the wheels' spin energy 1/2 sum I omega^2 (J) as ``initial_wheel_spin_energy_j``."""
        m, d = self.model, self.data
        self._scratch[:] = 0.0
        _account_before_step2(self._address, self._layout, self._prm, self._state, self._account, self._scratch)
        self._scratch[:] = 0.0
        inertia = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, inertia)
        omega = d.qvel[self._spin_dof]
        self.initial_wheel_spin_energy_j = float(0.5 * np.sum(inertia[self._spin_dof, self._spin_dof] * omega ** 2))

    # --- stepping -----------------------------------------------------------------------------------
    def step(self, *, brake_torque_nm: np.ndarray, drive_torque_nm: np.ndarray, steer_wheel_angle_rad: float) -> None:
        """Advance one dt: brake torques (4,) N m >= 0 and drive torques (4,) N m on the wheel spin joints,
        steering-wheel angle (rad, positive left). Raises SimulationError if the run goes unphysical."""
        status = _step(self._address, self._layout, self._prm, self._state, brake_torque_nm, drive_torque_nm,
                       self._steer_state, self._steer_geometry, steer_wheel_angle_rad, self._account, self._scratch)
        if status != _OK:
            self._check(status, (brake_torque_nm, drive_torque_nm))

    def kernel_arrays(self) -> CarArrays:
        """The arrays the car's step kernel works on, for compiled loops that call it (:class:`CarArrays`)."""
        return CarArrays(self._address, self._layout, self._prm, self._state, self._steer_state, self._steer_geometry,
                         self._account, self._scratch)

    def raise_status(self, status: int, *, brake_torque_nm: np.ndarray, drive_torque_nm: np.ndarray) -> None:
        """Raise the error of a ``_step`` status code, as :meth:`step` does (nothing for a good step)."""
        self._check(status, (brake_torque_nm, drive_torque_nm))

    def _check(self, status: int, value: object = ()) -> None:
        """Raise the SimulationError a kernel's status code stands for (nothing for _OK)."""
        if status == _OK:
            return
        t = float(self.data.time)
        if status == _BAD_SHAPE:
            raise ValueError(f"brake and drive torques must have shape (4,), got {value}")
        if status == _BAD_BRAKE:
            raise SimulationError(t, "brake_torque_nm", f"must be finite and >= 0, got {value[0]}")
        if status == _BAD_TIRE:
            raise SimulationError(t, "tire_force_n", f"a tire force is not finite (drive torque {value[1]})")
        if status == _NOT_FINITE:
            raise SimulationError(t, "qpos/qvel", "the state is not finite")
        if status == _TOO_FAST:
            limit = self.params.limits.max_speed
            raise SimulationError(t, "speed_mps", f"{self.speed_mps:.1f} m/s exceeds {limit} m/s")
        if status == _WHEEL_TOO_FAST:
            raise SimulationError(t, "wheel_speed_rad_s",
                                  f"{self.wheel_speed_rad_s} exceeds +-{self.params.limits.max_wheel_speed} rad/s")
        warning = mujoco.mjtWarning(status - _WARNING)
        raise SimulationError(t, "mujoco", f"MuJoCo warning {warning.name}")
