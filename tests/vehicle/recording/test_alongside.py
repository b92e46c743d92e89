"""A recording written while the run goes on (vehicle.recording.alongside) holds what the recording
written after it holds, leaves the run bit for bit as it is unrecorded, and leaves no file when
the run fails."""

import numpy as np
import pytest
import rerun as rr
from rerun.chunk import RrdReader
from rrd_content import content as _content

import vehicle.recording.alongside as alongside
from vehicle.evaluation.scenario import load_scenario
from vehicle.recording.alongside import run_recorded
from vehicle.recording.rrd import send_window, window_of, write_recording
from wheelbrake.foundation.errors import SimulationError


@pytest.fixture(scope="module")
def alongside_run(recorded, tmp_path_factory):
    """The eccentric ABS stop of ``recorded`` run again with its recording written alongside, in
    windows of 300 rows (the run has 1501), and that recording's path."""
    scenario = recorded["eccentric"][0].scenario
    path = tmp_path_factory.mktemp("alongside") / "eccentric.rrd"
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(alongside, "WINDOW_ROWS", 300)
        result = run_recorded(scenario, path)
    return result, path


def _same_content(after, along):
    """The recordings at ``after`` and ``along`` hold the same rows of every entity's columns."""
    expected, got = _content(after), _content(along)
    assert sorted(got) == sorted(expected)
    for key, rows in expected.items():
        assert got[key] == rows, key
    assert len(RrdReader(along).blueprints()) == 1 and len(RrdReader(after).blueprints()) == 1
    return expected


def test_the_recording_alongside_holds_every_entity_as_the_one_written_after(recorded, alongside_run):
    _, after = recorded["eccentric"]
    _, along = alongside_run
    expected = _same_content(after, along)
    s = recorded["eccentric"][0].series
    entities = {entity for entity, _ in expected}
    assert {"/world/vehicle", "/world/tire_forces", "/plots/speed_kmh/wheel", "/plots/energy_kj", "/events"} <= entities
    assert {f"/ecu/{key[len('ecu_'):]}" for key in s if key.startswith("ecu_") and key != "ecu_time_s"} <= entities
    steer = expected[("/plots/steer_wheel_deg", "Scalars:scalars")]
    assert len(steer) == round(recorded["eccentric"][0].scenario.duration / 1e-3) + 1  # every row once, in both
    # the scene at every 10th row in both, though the windows alongside start anywhere
    pose = expected[("/world/vehicle", "Transform3D:translation")]
    np.testing.assert_allclose(np.array([t for t, _ in pose]) * 1e-9, s["time_s"][::10], atol=1e-9)


def test_a_run_without_pass_bounds_is_recorded_alike_too(tmp_path, monkeypatch):
    """The slowly increasing steer has no pass bounds: whether it has events is known only at its end,
    and its layout goes out last."""
    scenario = load_scenario("slowly_increasing_steer_80kmh", ["duration=1.0"])
    assert not scenario.bounds
    monkeypatch.setattr(alongside, "WINDOW_ROWS", 200)
    result = run_recorded(scenario, tmp_path / "along.rrd")
    expected = _same_content(write_recording(result, tmp_path / "after.rrd"), tmp_path / "along.rrd")
    assert len(expected[("/world/vehicle", "Transform3D:translation")]) == len(result.series["time_s"][::10])


def test_a_run_recorded_alongside_is_the_run_unrecorded(recorded, alongside_run):
    plain, _ = recorded["eccentric"]
    result, _ = alongside_run
    assert sorted(result.series) == sorted(plain.series)
    for key, values in plain.series.items():
        assert result.series[key].tobytes() == values.tobytes(), key
    assert result.metrics == plain.metrics and result.events == plain.events


def test_a_failing_run_raises_its_error_and_leaves_the_previous_recording(tmp_path):
    duration_s = 1.5  # s
    """A pedal of 90 bar that the ECU doubles at the front, pressures unphysical above 100 bar: the
    first setpoint beyond it ends the run; the file that was there stays as it was, and no
    temporary file is left."""
    path = tmp_path / "stop.rrd"
    path.write_bytes(b"an earlier recording")
    scenario = load_scenario("abs_dry_100kmh", [f"duration={duration_s}", "driver.brake.pressure_bar=90",
                                                  "ecu.distribution.front_pressure_ratio=2.0",
                                                  "checks.max_pressure_bar=100"])
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(alongside, "WINDOW_ROWS", 100)  # windows went out before the failure
        with pytest.raises(SimulationError) as failure:
            run_recorded(scenario, path)
    assert failure.value.signal.startswith("pressure")
    assert 0.5 < failure.value.time_s < duration_s  # the brake goes on at 0.5 s
    assert path.read_bytes() == b"an earlier recording"
    assert [p.name for p in tmp_path.iterdir()] == ["stop.rrd"]


def test_a_window_with_rows_of_one_time_base_only_sends_them(recorded, tmp_path):
    """The loop's last stretch may add ECU ticks but no recorded row (and a window may hold rows but
    no tick): each goes out alone, every one of its rows; the scene at those of its rows that are
    the run's every 10th (rows 1492..1500 of 1501: 1500; 1491..1499: none)."""
    s = recorded["eccentric"][0].series
    n, n_ecu = len(s["time_s"]), len(s["ecu_time_s"])
    assert n == 1501 and np.array_equal(s["scene_time_s"], s["time_s"][::10])
    cases = {"ecu": (0, 3, 0), "rows": (9, 0, 0), "rows without a scene row": (9, 0, 1)}
    for name, (rows, ecu_rows, short) in cases.items():
        window = window_of(s, n - short - rows, n - short, n_ecu - short - ecu_rows, n_ecu - short)
        assert len(window["time_s"]) == rows and len(window["ecu_time_s"]) == ecu_rows and n_ecu > 3
        path = tmp_path / f"{name}.rrd"
        rec = rr.RecordingStream("wheelbrake")
        rec.save(path)
        send_window(rec, window)
        rec.disconnect()
        content = _content(path)
        ecu = [pairs for (entity, _), pairs in content.items() if entity.startswith("/ecu/")]
        plots = [pairs for (entity, _), pairs in content.items() if entity.startswith("/plots/")]
        world = [pairs for (entity, _), pairs in content.items() if entity.startswith("/world/")]
        assert (len(ecu[0]) if ecu else 0) == ecu_rows, name
        assert max(map(len, plots)) == max(rows, ecu_rows), name
        assert {len(pairs) for pairs in world} == ({1} if rows and not short else set()), name
