"""The 3D scene of a recording: road, car, tire forces and paths, in the world frame (ISO 8855: x
forward, z up; m). Entities:

    world/road                       friction patches (boxes coloured by mu), static
    world/vehicle                    Transform3D of the body over time
    world/vehicle/body               the body boxes of the MJCF, static
    world/vehicle/wheel/{FL..RR}     Transform3D of each wheel relative to the body (steer + spin)
    world/vehicle/wheel/{FL..RR}/tire   cylinder with a spoke, static
    world/tire_forces                tire force arrows at the contact patches over time
    world/target_path                the path follower's target path, static
    world/trajectory                 the CG path, static
    world/chase_camera               a camera following the CG: the 3D view's eye tracks it

What moves (the body, the wheels, the tire forces, the chase camera) goes out at the scene's rows
(the run's ``scene_time_s``, every rates.scene_dt: a display rate), not at every recorded row.
"""

from __future__ import annotations

import functools
from typing import Any, Mapping

import mujoco
import numpy as np
import rerun as rr

from vehicle.recording.columns import VectorColumn
from wheelbrake.foundation.corners import CORNERS

#: Colour ramp of the friction map: mu = 0 (ice, pale blue) .. mu >= 1.2 (dry asphalt, dark grey).
_LOW_MU_RGB = np.array([200, 225, 255])
_HIGH_MU_RGB = np.array([70, 70, 75])
_MU_FULL_SCALE = 1.2  # 1; dry asphalt peak friction, VEHICLE.md (colour scale only)
_ROAD_MARGIN_M = 15.0  # m; road drawn this far around the driven path (display only)
_ROAD_LAYER_M = 0.004  # m; drawn thickness of a friction patch (display only)
_FORCE_SCALE_M_PER_N = 1.0 / 5000.0  # m/N; tire-force arrows 1 m per 5 kN (display only)
#: The 3D view's eye tracks a pinhole camera (a tracked camera gives the eye its pose): it follows
#: the CG at a fixed offset in the world frame, looking at it, so the car stays in frame and keeps
#: its heading on screen. (Tracking one of the car's own entities instead, the viewer sets the
#: eye's distance from that entity's bounding box as tracking begins, and that came out once or
#: twice the intended distance, depending on how much of the recording had streamed in.)
CHASE_CAMERA_ENTITY = "world/chase_camera"
CHASE_OFFSET_M = (-9.0, 5.5, 4.5)  # m; from the CG to the camera, world x y z: behind, left, above (display only)
_CHASE_FOV_Y_RAD = 0.9  # rad; vertical field of view (display only)
_CHASE_ASPECT = 1.6  # 1; width / height of its image, for its frustum only (display only)


def mu_colour(mu: np.ndarray) -> np.ndarray:
    """RGB (n, 3) uint8 for friction values (n,): pale blue at 0 to dark grey at 1.2."""
    w = np.clip(np.asarray(mu, dtype=float) / _MU_FULL_SCALE, 0.0, 1.0)[:, None]
    return ((1.0 - w) * _LOW_MU_RGB + w * _HIGH_MU_RGB).astype(np.uint8)


def _xyzw(wxyz: np.ndarray) -> np.ndarray:
    """MuJoCo (w, x, y, z) quaternions (..., 4) -> rerun / scipy (x, y, z, w)."""
    return np.concatenate([wxyz[..., 1:], wxyz[..., :1]], axis=-1)


def _send_road(rec: rr.RecordingStream, patches: list[tuple[float, float, float, float, float]],
               path: np.ndarray) -> None:
    """Friction patches as flat boxes, unbounded sides cut at the driven area plus a margin; later
    patches drawn a little higher so they show over the base."""
    low = path[:, :2].min(axis=0) - _ROAD_MARGIN_M
    high = path[:, :2].max(axis=0) + _ROAD_MARGIN_M
    rows = []
    for layer, (x0, x1, y0, y1, mu) in enumerate(patches):
        x0, x1 = max(x0, low[0]), min(x1, high[0])
        y0, y1 = max(y0, low[1]), min(y1, high[1])
        if x0 < x1 and y0 < y1:
            rows.append(((x0 + x1) / 2, (y0 + y1) / 2, layer * _ROAD_LAYER_M, (x1 - x0) / 2, (y1 - y0) / 2, mu))
    if not rows:
        return
    table = np.array(rows)
    rec.log("world/road", rr.Boxes3D(centers=table[:, :3], half_sizes=np.column_stack(
        [table[:, 3:5], np.full(len(rows), _ROAD_LAYER_M / 2)]), colors=mu_colour(table[:, 5]),
        fill_mode="solid", labels=[f"mu {m:.2f}" for m in table[:, 5]]), static=True)


def _send_tire_forces(rec: rr.RecordingStream, s: Mapping[str, np.ndarray], rows: np.ndarray,
                      time: rr.TimeColumn) -> None:
    """Tire forces as arrows from the contact points, in the world frame (wheel frame: x along
    the wheel's heading yaw + road-wheel angle, z up), ``_FORCE_SCALE_M_PER_N`` long per newton;
    at the scene's rows of ``s``, the ``rows`` of its other series."""
    heading = s["yaw_rad"][rows, None] + s["road_wheel_angle_rad"][rows]
    force = s["tire_force_n"][rows]
    cos, sin = np.cos(heading), np.sin(heading)
    world = np.stack([cos * force[..., 0] - sin * force[..., 1], sin * force[..., 0] + cos * force[..., 1],
                      force[..., 2]], axis=-1) * _FORCE_SCALE_M_PER_N
    rec.send_columns("world/tire_forces", indexes=[time],
                     columns=[VectorColumn(rr.Arrows3D, "origins", s["scene_contact_point_m"]),
                              VectorColumn(rr.Arrows3D, "vectors", world)])


def send_scene(rec: rr.RecordingStream, series: Mapping[str, np.ndarray], geometry: Mapping[str, Any],
               road_patches: list[tuple[float, float, float, float, float]],
               target_path: list[tuple[float, float]]) -> None:
    """Log what does not move of a run's scene, once (static): :func:`send_car` and
    :func:`send_surroundings`; :func:`send_motion` logs the rest."""
    send_car(rec, geometry)
    send_surroundings(rec, series, road_patches, target_path)


def send_car(rec: rr.RecordingStream, geometry: Mapping[str, Any]) -> None:
    """Log what of the scene is known before the run (static): the world's axes, the car
    (``geometry``: vehicle.model.geometry.drawing_geometry) and the chase camera's lens."""
    g = geometry
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)  # ISO 8855: x forward, z up
    rec.log("world/vehicle/body", rr.Boxes3D(half_sizes=g["body_half_sizes_m"], centers=g["body_centers_m"],
                                             colors=g["body_colors"], fill_mode="solid"), static=True)
    radius, width = g["wheel_radius_m"], g["wheel_width_m"]
    # cylinders run along z: turn them onto the wheel's spin axis (y)
    axis_to_y = [np.sin(np.pi / 4), 0.0, 0.0, np.cos(np.pi / 4)]  # (x, y, z, w): a quarter turn about x
    tire = rr.Cylinders3D(lengths=[width], radii=[radius], quaternions=[axis_to_y], colors=[[30, 30, 30]])
    spoke = rr.LineStrips3D([[[0.0, -width / 2 - 0.01, 0.0], [radius, -width / 2 - 0.01, 0.0]],
                             [[0.0, width / 2 + 0.01, 0.0], [radius, width / 2 + 0.01, 0.0]]],
                            colors=[[240, 200, 40]], radii=[0.02])
    for c in CORNERS:  # each wheel's own frame: the same drawing
        rec.log(f"world/vehicle/wheel/{c}/tire", tire, static=True)
        rec.log(f"world/vehicle/wheel/{c}/spoke", spoke, static=True)
    rec.log(CHASE_CAMERA_ENTITY, rr.Pinhole(fov_y=_CHASE_FOV_Y_RAD, aspect_ratio=_CHASE_ASPECT,
                                            camera_xyz=rr.ViewCoordinates.RDF, color=[0, 0, 0, 0], line_width=0.0),
            static=True)


def send_surroundings(rec: rr.RecordingStream, series: Mapping[str, np.ndarray],
                      road_patches: list[tuple[float, float, float, float, float]],
                      target_path: list[tuple[float, float]]) -> None:
    """Log what of the scene spans the path driven (static; ``series``: the whole run's): the road
    (friction patches: x0, x1, y0, y1 m, mu) around it, the target path (x, y m; none: not drawn)
    and the path driven."""
    body_pos = series["position_m"]
    _send_road(rec, road_patches, body_pos)
    if target_path:
        path = np.array([[x, y, _ROAD_LAYER_M * (len(road_patches) + 1)] for x, y in target_path])
        low, high = body_pos[:, 0].min() - _ROAD_MARGIN_M, body_pos[:, 0].max() + _ROAD_MARGIN_M
        path[:, 0] = np.clip(path[:, 0], low, high)
        rec.log("world/target_path", rr.LineStrips3D([path], colors=[[250, 250, 250]], radii=[0.05]), static=True)
    stride = max(1, body_pos.shape[0] // 2000)
    rec.log("world/trajectory", rr.LineStrips3D([body_pos[::stride]], colors=[[40, 120, 220]], radii=[0.03]),
            static=True)


def send_motion(rec: rr.RecordingStream, s: Mapping[str, np.ndarray]) -> None:
    """Log the scene's motion over the scene's rows of ``s`` (a run's series, or a window of its
    rows: ``scene_*`` over the scene's rows within those of ``time_s``) as columns on ``sim_time``:
    the body, each wheel relative to it, the tire forces, the chase camera. Nothing if it has no
    scene row."""
    times = s["scene_time_s"]
    if not len(times):
        return
    rows = np.searchsorted(s["time_s"], times)  # the scene's rows are rows of time_s: the same times
    time = rr.TimeColumn("sim_time", duration=times)
    body_pos = s["position_m"][rows]
    body_quat = _xyzw(s["body_quat"][rows])
    _send_pose(rec, "world/vehicle", time, body_pos, body_quat)
    body_inverse = (_unit(body_quat) * np.array([-1.0, -1.0, -1.0, 1.0]))[:, None]  # (n, 1, 4): each wheel
    local_pos = _rotate(body_inverse, s["scene_wheel_pos_m"] - body_pos[:, None])
    local_quat = _product(body_inverse, _unit(_xyzw(s["scene_wheel_quat"])))
    for i, c in enumerate(CORNERS):
        _send_pose(rec, f"world/vehicle/wheel/{c}", time, local_pos[:, i], local_quat[:, i])
    _send_tire_forces(rec, s, rows, time)
    _send_pose(rec, CHASE_CAMERA_ENTITY, time, body_pos + np.asarray(CHASE_OFFSET_M),
               np.broadcast_to(_chase_camera_quaternion(), (body_pos.shape[0], 4)))


def _send_pose(rec: rr.RecordingStream, entity: str, time: rr.TimeColumn, translation: np.ndarray,
               quaternion: np.ndarray) -> None:
    """A Transform3D over ``time``: translations (n, 3) m, (x, y, z, w) quaternions (n, 4)."""
    rec.send_columns(entity, indexes=[time], columns=[VectorColumn(rr.Transform3D, "translation", translation),
                                                      VectorColumn(rr.Transform3D, "quaternion", quaternion)])


def _unit(q: np.ndarray) -> np.ndarray:
    """Quaternions (..., 4) scaled to unit length."""
    return q / np.sqrt(np.sum(q * q, axis=-1, keepdims=True))


def _product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton products a b of (x, y, z, w) quaternions (..., 4) (broadcast): the rotation b, then a."""
    av, aw, bv, bw = a[..., :3], a[..., 3:], b[..., :3], b[..., 3:]
    return np.concatenate([aw * bv + bw * av + np.cross(av, bv), aw * bw - np.sum(av * bv, axis=-1, keepdims=True)],
                          axis=-1)


def _rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Vectors (..., 3) turned by unit (x, y, z, w) quaternions (..., 4) (broadcast)."""
    u, w = q[..., :3], q[..., 3:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


@functools.cache
def _chase_camera_quaternion() -> np.ndarray:
    """The chase camera's orientation, an (x, y, z, w) quaternion: camera frame RDF (x right, y
    down, z forward) -> world, its z axis from the camera toward the CG."""
    forward = -np.asarray(CHASE_OFFSET_M) / np.linalg.norm(CHASE_OFFSET_M)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    wxyz = np.empty(4)
    mujoco.mju_mat2Quat(wxyz, np.column_stack([right, np.cross(forward, right), forward]).ravel())
    return _xyzw(wxyz)
