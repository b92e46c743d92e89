"""The recording read back: the plots hold the run's SI series in engineering units over the whole
run, every line (an instance of its entity, named in its style), lines only where the run has their
series, every ECU signal SI, an instance per element, the chase camera at the display rate."""

import math

import numpy as np
import pytest
from rerun.chunk import RrdReader
from scipy.spatial.transform import Rotation

from vehicle.recording.plots import CORNER_RGB, plot_tabs
from wheelbrake.foundation.corners import CORNERS


def _rows(path, column):
    """entity path -> (times s (n,), values (n, k)), rows sorted by time, of every chunk with
    ``column`` (times NaN for static rows)."""
    rows = {}
    for chunk in RrdReader(path).stream().to_chunks():
        batch = chunk.to_record_batch()
        if column in batch.schema.names:
            times = (batch.column("sim_time").cast("int64").to_numpy(zero_copy_only=False) * 1e-9
                     if "sim_time" in batch.schema.names else np.full(chunk.num_rows, np.nan))
            values = [np.asarray(v, dtype=float).reshape(-1) for v in batch.column(column).to_pylist()]
            rows.setdefault(chunk.entity_path, []).extend(zip(times, values))
    out = {}
    for entity, pairs in rows.items():
        pairs.sort(key=lambda r: r[0])
        out[entity] = (np.array([t for t, _ in pairs]), np.array([v for _, v in pairs]))
    return out


@pytest.fixture(scope="module")
def read_back(recorded):
    """actuator kind -> (series of the run, entity -> (times, values) of its recording)."""
    return {kind: (result.series, _rows(path, "Scalars:scalars")) for kind, (result, path) in recorded.items()}


def _plotted(entities, entity, time_s, instances=1):
    """The values (n,) of a plotted entity of one instance, (n, ``instances``) of one with several,
    checked to lie on ``time_s``."""
    times, values = entities[entity]
    np.testing.assert_allclose(times, time_s, atol=1e-9, err_msg=entity)
    assert values.shape == (len(time_s), instances), entity
    return values[:, 0] if instances == 1 else values


def _styles(path):
    """entity path -> (legend names, colours as RGBA uint32) of its static SeriesLines."""
    styles = {}
    for chunk in RrdReader(path).stream().to_chunks():
        batch = chunk.to_record_batch()
        if "SeriesLines:names" in batch.schema.names:
            styles[chunk.entity_path] = (batch.column("SeriesLines:names").to_pylist()[-1],
                                         batch.column("SeriesLines:colors").to_pylist()[-1])
    return styles


def _rgba(rgb):
    return (rgb[0] << 24) | (rgb[1] << 16) | (rgb[2] << 8) | 0xFF


@pytest.mark.parametrize("kind", ["ideal", "eccentric"])
def test_every_line_is_an_instance_of_its_entity_named_and_coloured(recorded, read_back, kind):
    """Each line of every view: its series times its scale, over its time base, as the instance of
    its entity at its place among the entity's lines, with its legend name and colour."""
    _, path = recorded[kind]
    s, entities = read_back[kind]
    styles = _styles(path)
    by_entity = {}
    for rows in plot_tabs(s).values():
        for line in (ln for row in rows for plot in row for ln in plot.lines):
            by_entity.setdefault(f"/{line.entity}", []).append(line)
    assert len(by_entity) < sum(len(lines) for lines in by_entity.values())  # lines share entities
    for entity, lines in by_entity.items():
        times, values = entities[entity]
        assert values.shape == (len(times), len(lines)), entity
        for j, line in enumerate(lines):
            series = s[line.key].reshape(len(s[line.key]), -1)[:, line.wheel or 0]
            base = s["ecu_time_s" if line.key.startswith("ecu_") else "time_s"]
            np.testing.assert_allclose(times, base, atol=1e-9, err_msg=entity)
            np.testing.assert_allclose(values[:, j], series * line.scale, rtol=1e-12, err_msg=f"{entity} {line.name}")
        assert styles[entity] == ([line.name for line in lines], [_rgba(line.rgb) for line in lines]), entity
    assert len(by_entity["/plots/energy_kj"]) == 7 and len(by_entity["/plots/slip_angle_deg"]) == 4


@pytest.mark.parametrize("kind", ["ideal", "eccentric"])
def test_pressures_are_plotted_in_bar_over_the_whole_run(read_back, kind):
    s, entities = read_back[kind]
    for i, c in enumerate(CORNERS):
        actual = _plotted(entities, f"/plots/pressure_bar/{c}/actual", s["time_s"])
        setpoint = _plotted(entities, f"/plots/pressure_bar/{c}/setpoint", s["time_s"])
        np.testing.assert_allclose(actual, s["pressure_pa"][:, i] / 1e5, rtol=1e-12, err_msg=c)
        np.testing.assert_allclose(setpoint, s["pressure_setpoint_pa"][:, i] / 1e5, rtol=1e-12, err_msg=c)
    front = _plotted(entities, "/plots/pressure_bar/FL/actual", s["time_s"])
    assert 50.0 < front.max() < 250.0  # bar: a full ABS stop, not Pa


def test_angles_in_deg_speeds_in_kmh_slip_in_percent(read_back):
    s, entities = read_back["eccentric"]
    t, t_ecu = s["time_s"], s["ecu_time_s"]
    np.testing.assert_allclose(_plotted(entities, "/plots/steer_wheel_deg", t),
                               np.degrees(s["steer_wheel_angle_rad"]), rtol=1e-12)
    np.testing.assert_allclose(_plotted(entities, "/plots/yaw_rate_deg_s/actual", t),
                               np.degrees(s["yaw_rate_rad_s"]), rtol=1e-12)
    np.testing.assert_allclose(_plotted(entities, "/plots/sideslip_deg/actual", t),
                               s["sideslip_rad"] * 180.0 / math.pi, rtol=1e-12)
    np.testing.assert_allclose(_plotted(entities, "/plots/slip_angle_deg", t, 4),
                               np.degrees(s["slip_angle_rad"]), rtol=1e-12)
    vehicle = _plotted(entities, "/plots/speed_kmh/vehicle", t)
    np.testing.assert_allclose(vehicle, s["speed_mps"] * 3.6, rtol=1e-12)
    assert vehicle[0] == pytest.approx(100.0, rel=0.01)  # the scenario starts at 100 km/h
    np.testing.assert_allclose(_plotted(entities, "/plots/speed_kmh/reference", t_ecu),
                               s["ecu_reference_speed_mps"][:, 0] * 3.6, rtol=1e-12)
    np.testing.assert_allclose(_plotted(entities, "/plots/speed_kmh/wheel", t_ecu, 4),
                               s["ecu_wheel_speed_mps"] * 3.6, rtol=1e-12)
    accel = _plotted(entities, "/plots/accel_mps2", t, 2)
    np.testing.assert_allclose(accel, np.column_stack([s["accel_long_mps2"], s["accel_lat_mps2"]]), rtol=1e-12)
    assert accel[:, 0].min() < -5.0  # m/s²: the longitudinal line first, braking hard
    slip = _plotted(entities, "/plots/slip_pct/FL/actual", t)
    np.testing.assert_allclose(slip, s["slip_ratio"][:, 0] * 100.0, rtol=1e-12)
    assert slip.min() < -5.0  # %: ABS lets the wheel slip several percent
    np.testing.assert_allclose(_plotted(entities, "/plots/slip_pct/FL/abs_target", t_ecu),
                               s["ecu_abs_target_slip"][:, 0] * 100.0, rtol=1e-12)


def test_motor_current_only_for_an_electric_actuator(read_back):
    s, entities = read_back["eccentric"]
    current = _plotted(entities, "/plots/current_a", s["time_s"], 4)
    np.testing.assert_allclose(current, s["current_a"], rtol=1e-12)
    for i, c in enumerate(CORNERS):
        assert np.abs(current[:, i]).max() > 1.0, c  # A; the motor works to build pressure
    ideal_series, ideal_entities = read_back["ideal"]
    assert "current_a" not in ideal_series
    assert not [e for e in ideal_entities if e.startswith("/plots/current")]


def test_ecu_signals_stay_si_at_the_ecu_rate(recorded, read_back):
    """Every ECU signal: one entity, an instance per element, its values as the run has them (flags
    0/1); the per-wheel ones named by corner in the corners' colours."""
    _, path = recorded["ideal"]
    s, entities = read_back["ideal"]
    styles = _styles(path)
    signals = [key for key in s if key.startswith("ecu_") and key != "ecu_time_s"]
    assert len(signals) > 30
    for key in signals:
        entity = "/ecu/" + key[len("ecu_"):]
        times, values = entities[entity]
        np.testing.assert_allclose(times, s["ecu_time_s"], atol=1e-9, err_msg=entity)
        expected = s[key].reshape(len(times), -1).astype(float)
        assert values.shape == expected.shape, entity
        np.testing.assert_array_equal(values, expected, err_msg=entity)
        if expected.shape[1] == len(CORNERS):
            assert styles[entity] == (list(CORNERS), [_rgba(rgb) for rgb in CORNER_RGB]), entity
    assert not [e for e in entities if e.startswith("/ecu/") and e.count("/") > 2]  # no entity per element
    _, speed = entities["/ecu/reference_speed_mps"]
    assert speed[0, 0] == pytest.approx(100 / 3.6, rel=0.02)  # m/s
    _, active = entities["/ecu/abs_active"]
    assert set(np.unique(active[:, 0])) == {0.0, 1.0}


def test_the_chase_camera_follows_the_cg_and_looks_at_it(recorded):
    """What the 3D view's eye tracks: a camera at a fixed world offset from the CG at every sample,
    behind the car and above it, its optical axis (z, RDF) on the CG."""
    result, path = recorded["ideal"]
    s = result.series
    times, translation = _rows(path, "Transform3D:translation")["/world/chase_camera"]
    assert np.array_equal(s["scene_time_s"], s["time_s"][::10])  # 100 Hz of 1 kHz rows
    np.testing.assert_allclose(times, s["scene_time_s"], atol=1e-9)
    offset = translation - s["position_m"][::10]
    np.testing.assert_allclose(offset, np.broadcast_to(offset[0], offset.shape), atol=1e-5)  # m; float32
    assert offset[0, 0] < -5.0 and offset[0, 2] > 2.0  # m: behind the car, above it
    _, quaternion = _rows(path, "Transform3D:quaternion")["/world/chase_camera"]
    axis = Rotation.from_quat(quaternion).apply([0.0, 0.0, 1.0])
    np.testing.assert_allclose(axis, np.broadcast_to(-offset[0] / np.linalg.norm(offset[0]), axis.shape), atol=1e-6)
    assert "Pinhole:image_from_camera" in {name for chunk in RrdReader(path).stream().to_chunks()
                                           if chunk.entity_path == "/world/chase_camera"
                                           for name in chunk.to_record_batch().schema.names}
