"""`wheelbrake run` end to end: JSON output, the recording read back, and bad input (exit 2)."""

import json
import subprocess
import sys

import numpy as np
import pytest
import rerun as rr
from rerun.chunk import RrdReader
from scipy.spatial.transform import Rotation

from vehicle.model.vehicle_params import load_vehicle
from wheelbrake.cli.main import main

CORNERS = ("FL", "FR", "RL", "RR")


@pytest.fixture(autouse=True)
def strict_rerun():
    rr.set_strict_mode(True)


def _times_by_entity(path):
    out = {}
    for chunk in RrdReader(path).stream().to_chunks():
        batch = chunk.to_record_batch()
        if "sim_time" in batch.schema.names:
            times = batch.column("sim_time").cast("int64").to_numpy() * 1e-9
            out.setdefault(chunk.entity_path, []).append(times)
    return {k: np.sort(np.concatenate(v)) for k, v in out.items()}


def _scalars(path, entity):
    """The values (n, k) of an entity's ``k`` instances, rows in the order they were sent."""
    values = []
    for chunk in RrdReader(path).stream().to_chunks():
        batch = chunk.to_record_batch()
        if chunk.entity_path == entity and "Scalars:scalars" in batch.schema.names:  # not the line style
            values.append(np.array([np.asarray(v, dtype=float) for v in batch.column("Scalars:scalars").to_pylist()]))
    return np.concatenate(values)


def _column(path, entity, column):
    rows = []
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path == entity:
            batch = chunk.to_record_batch()
            times = batch.column("sim_time").cast("int64").to_numpy()
            values = [np.asarray(v[0], dtype=float) for v in batch.column(column).to_pylist()]
            rows.extend(zip(times, values))
    return [v for _, v in sorted(rows, key=lambda r: r[0])]


def test_run_json_and_recording_hold_every_wheel_over_the_whole_run(tmp_path, capsys):
    rrd = tmp_path / "dry.rrd"
    code = main(["run", "straight_brake_dry_100kmh", "--set", "duration=1.5", "--rrd", str(rrd), "--json"])
    assert code == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["scenario"] == "straight_brake_dry_100kmh" and payload["recording"] == str(rrd)
    assert payload["metrics"]["end_time_s"] == pytest.approx(1.5)
    assert payload["verdicts"]["stopping_distance_m"]["passed"] is False  # 1.5 s: not stopped yet
    assert payload["passed"] is False
    assert payload["events"][0] == [pytest.approx(0.5, abs=3e-3), "brake onset"]
    n = round(1.5 / 1e-3) + 1
    times = _times_by_entity(rrd)
    entities = [f"/plots/slip_pct/{c}/actual" for c in CORNERS] + [f"/plots/pressure_bar/{c}/actual" for c in CORNERS]
    entities += [f"/plots/pressure_bar/{c}/setpoint" for c in CORNERS] + ["/plots/yaw_rate_deg_s/actual",
                                                                           "/plots/slip_angle_deg"]
    for entity in entities:
        t = times[entity]
        assert t.size == n and t[0] == 0.0 and t[-1] == pytest.approx(1.5), entity
    # the scene moves at 100 Hz (display only): every 10th row
    for entity in ["/world/vehicle", "/world/tire_forces", "/world/chase_camera",
                   *(f"/world/vehicle/wheel/{c}" for c in CORNERS)]:
        t = times[entity]
        assert t.size == 151 and t[0] == 0.0 and t[-1] == pytest.approx(1.5), entity
        np.testing.assert_allclose(np.diff(t), 0.01, atol=1e-9)
    # braking from 0.5 s: pressure rises to the full front demand, slips go negative
    front = _scalars(rrd, "/plots/pressure_bar/FL/actual")
    assert front.shape == (n, 1) and front[0, 0] == 0.0 and front.max() > 50.0  # bar
    assert _scalars(rrd, "/plots/slip_pct/FR/actual").min() < -2.0  # %
    assert not list(tmp_path.glob(".*.tmp"))  # atomic write left no temporary file
    # the body moves forward and the wheels spin (their quaternion relative to the body changes)
    translation = _column(rrd, "/world/vehicle", "Transform3D:translation")
    assert translation[0][0] == pytest.approx(0.0, abs=1e-6) and translation[-1][0] > 30.0
    wheel = _column(rrd, "/world/vehicle/wheel/FL", "Transform3D:quaternion")
    assert not np.allclose(wheel[0], wheel[len(wheel) // 2])
    # straight ahead, a wheel turns about its axle: the body's y axis tilted by the camber and toe
    # (models/vehicles/equinox.toml: 0.5 deg static, ~0.7 deg more as the front dives ~5 cm under braking)
    axle = Rotation.from_quat(np.array(wheel)).apply([0.0, 1.0, 0.0])
    tilt = np.degrees(np.arccos(axle[:, 1]))
    assert tilt[0] == pytest.approx(0.5, abs=0.05) and tilt.max() < 2.0
    # the front-left wheel sits ahead of the CG and to the left, half a track out
    hub = _column(rrd, "/world/vehicle/wheel/FL", "Transform3D:translation")[0]
    vehicle = load_vehicle("equinox")
    assert hub[0] == pytest.approx(vehicle.cg_to_front_axle, abs=0.01)
    assert hub[1] == pytest.approx(vehicle.chassis.track_front / 2, abs=0.01)
    # a default blueprint travels with the recording
    reader = RrdReader(rrd)
    (blueprint,) = reader.blueprints()
    views = {c.entity_path for c in reader.stream(store=blueprint).to_chunks() if c.entity_path.startswith("/view/")}
    assert len(views) >= 8


def test_default_recording_path_header_and_table(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "step_steer_80kmh", "--set", "duration=0.3"]) == 0
    out = capsys.readouterr().out
    for fragment in ("scenario     step_steer_80kmh (", "actuator     ideal: ideal; limits ideal", "overrides    duration=0.3",
                     "seed         1", "max_yaw_rate", "deg/s", "recording  out/step_steer_80kmh--duration-0.3.rrd (new"):
        assert fragment in out
    assert (tmp_path / "out" / "step_steer_80kmh--duration-0.3.rrd").is_file()
    assert main(["run", "step_steer_80kmh", "--set", "duration=0.3", "--no-record", "--quiet"]) == 0
    assert capsys.readouterr().out == ""


def test_running_twice_replaces_the_recording(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    rrd = tmp_path / "out" / "abs_dry_100kmh.rrd"
    for state in ("new", "replaced the previous recording"):
        assert main(["run", "abs_dry_100kmh"]) == 0
        assert f"recording  out/abs_dry_100kmh.rrd ({state}" in capsys.readouterr().out
    assert rrd.is_file() and sorted(p.name for p in rrd.parent.iterdir()) == ["abs_dry_100kmh.rrd"]
    assert main(["run", "abs_dry_100kmh", "--set", "ecu.esc=off"]) == 0  # a variant gets its own name
    assert (tmp_path / "out" / "abs_dry_100kmh--ecu.esc-off.rrd").is_file()


@pytest.mark.parametrize(
    "args, fragments",
    [
        (["--set", "initial.sped_kmh=50"], ["--set: initial.sped_kmh = 50", "unknown key"]),
        (["--set", "duration"], ["duration", "key.path=value"]),
        (["--set", "rates.driver_dt_ms=1.5"], ["rates.driver_dt", "physics_dt = 1 ms"]),
        (["--rrd", "{tmp}/run.txt"], ["--rrd", ".rrd"]),
        (["--rrd", "{tmp}/file/run.rrd"], ["--rrd", "is a file, not a folder"]),
    ],
)
def test_bad_input_exits_2_naming_the_problem_and_writes_nothing(tmp_path, capsys, args, fragments):
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    blocker = tmp_path / "file"  # a plain file where a folder would have to be
    blocker.write_text("")
    if "--rrd" not in args:
        args += ["--rrd", str(tmp_path / "run.rrd")]
    assert main(["run", "straight_brake_dry_100kmh", *args]) == 2
    err = capsys.readouterr().err
    for fragment in fragments:
        assert fragment in err
    assert list(tmp_path.iterdir()) == [blocker]


def test_bad_scenario_file_through_the_console_script(tmp_path):
    scenario = tmp_path / "typo.toml"
    scenario.write_text('description = "typo"\nduration = 1.0\n[road]\nsurface = "dry"\n'
                        '[initial]\nspeed_kmh = 50.0\n[driver.brake]\nkind = "pressure-step"\n'
                        'start = 0.1\npressure_bar = 50.0\nrise_tme = 0.1\n')
    rrd = tmp_path / "typo.rrd"
    done = subprocess.run([sys.executable, "-m", "wheelbrake.cli.main", "run", str(scenario), "--rrd", str(rrd)],
                          check=False, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert str(scenario) in done.stderr and "driver.brake.rise_tme" in done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["typo.toml"]


def test_scenarios_listing(capsys):
    assert main(["scenarios", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    for name in ("straight_brake_dry_100kmh", "straight_brake_ice", "split_mu_brake", "step_steer_80kmh",
                 "sine_steer_80kmh", "lane_change_80kmh"):
        assert listing[name]


def test_replay_refuses_a_missing_file(tmp_path, capsys):
    assert main(["replay", str(tmp_path / "none.rrd")]) == 2
    assert "no such recording" in capsys.readouterr().err


def test_unphysical_run_exits_1_and_writes_nothing(tmp_path, capsys):
    rrd = tmp_path / "run.rrd"
    # a pedal above checks.max_pressure is refused at load: this one stays below, and the ECU doubles it at the front
    limits = ["checks.max_pressure_bar=100", "driver.brake.pressure_bar=90", "ecu.distribution.front_pressure_ratio=2"]
    assert main(["run", "straight_brake_dry_100kmh", *(f"--set={item}" for item in limits), "--rrd", str(rrd)]) == 1
    assert "simulation stopped" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_electric_actuators_record_their_motor_current(tmp_path, capsys):
    rrd = tmp_path / "ecc.rrd"
    args = ["run", "straight_brake_dry_100kmh", "--set", "duration=1.0", "--set", "actuator.kind=eccentric",
            "--set", "actuator.controller=smc", "--set", 'actuator.params=["report_design", "report_design_rear"]',
            "--rrd", str(rrd),
            "--quiet"]
    assert main(args) == 0
    currents = _scalars(rrd, "/plots/current_a")
    assert currents.shape == (1001, 4)  # an instance per corner
    for c, current in zip(CORNERS, currents.T):
        assert np.abs(current).max() > 1.0, c  # the motors work to build pressure


def test_recording_holds_the_ecus_signals_at_its_rate(tmp_path):
    """ABS stop: the ECU's reference speed, slip estimates and targets, active flags and ESC state are
    recorded at the ECU rate (5 ms) over the whole run; ABS is seen active on the front wheels."""
    rrd = tmp_path / "abs.rrd"
    assert main(["run", "abs_dry_100kmh", "--set", "duration=1.5", "--rrd", str(rrd), "--quiet"]) == 0
    times = _times_by_entity(rrd)
    n_ecu = round(1.5 / 5e-3)
    entities = ["/ecu/reference_speed_mps", "/ecu/yaw_rate_reference_rad_s", "/ecu/esc_active",
                "/ecu/yaw_moment_demand_nm"]
    entities += [f"/ecu/{name}" for name in ("slip", "abs_target_slip", "abs_active", "friction")]
    entities += [f"/plots/slip_pct/{c}/abs_target" for c in CORNERS] + ["/plots/speed_kmh/wheel"]
    for entity in entities:
        t = times[entity]
        assert t.size >= n_ecu and t[0] == 0.0 and t[-1] == pytest.approx(1.5, abs=5e-3), entity
    for name in ("slip", "abs_target_slip", "abs_active", "friction"):  # per wheel: an instance per corner
        assert _scalars(rrd, f"/ecu/{name}").shape == (times[f"/ecu/{name}"].size, 4), name
    assert _scalars(rrd, "/ecu/abs_active")[:, 0].max() == 1.0  # FL
    assert _scalars(rrd, "/ecu/abs_target_slip")[:, 0].min() < -0.03
    assert _scalars(rrd, "/ecu/reference_speed_mps")[0, 0] == pytest.approx(100 / 3.6, rel=0.02)
