"""A recording goes out window by window: every row once, in order, the same recording whatever
the windows, and what the writer allocates stays bounded by a window, however long the run."""

import tracemalloc

import numpy as np
import rerun as rr
from rrd_content import content as _content

import vehicle.recording.rrd as rrd
from vehicle.evaluation.scenario import load_scenario
from vehicle.evaluation.simulation import run


def test_windows_cover_every_row_once_on_both_time_bases(recorded):
    result, _ = recorded["ideal"]
    s = result.series
    parts = list(rrd.windows(s, 200))
    assert len(s["time_s"]) == 1501 and len(parts) == 8  # 7.5 windows' worth
    assert {len(w["time_s"]) for w in parts} == {187, 188}
    for key in ("time_s", "ecu_time_s", "pressure_pa", "ecu_abs_active", "scene_time_s", "scene_wheel_quat"):
        assert np.concatenate([w[key] for w in parts]).tobytes() == s[key].tobytes()
    for w in parts:  # the scene's rows of a window are rows of the window
        assert np.isin(w["scene_time_s"], w["time_s"]).all()
    assert all(w["time_s"][0] <= w["ecu_time_s"][0] + 5e-3 for w in parts)  # the time bases cut alike
    assert len(list(rrd.windows(s, 1400))) == 1 and len(list(rrd.windows(s, 1000))) == 2


def test_a_10_s_run_at_1_khz_is_one_window():
    """10 001 rows (the rows at 0 s and 10 s both): one window of rrd.WINDOW_ROWS, not two of half."""
    s = {"time_s": np.arange(10_001) * 1e-3, "ecu_time_s": np.arange(2000) * 5e-3}
    s["scene_time_s"] = s["time_s"][::10]
    assert [len(w["time_s"]) for w in rrd.windows(s, rrd.WINDOW_ROWS)] == [10_001]


def test_windows_starting_anywhere_give_the_same_recording(recorded, tmp_path, monkeypatch):
    """Windows of 137 rows (none starting on the scene's every 10th row but by chance): the same
    rows of every entity as one window, the scene's at every 10th row of the run."""
    result, one_window = recorded["eccentric"]
    monkeypatch.setattr(rrd, "WINDOW_ROWS", 137)
    path = tmp_path / "windows.rrd"
    rec = rr.RecordingStream("wheelbrake")
    rec.save(path)
    rrd.send_run(rec, result)
    rec.disconnect()
    expected, got = _content(one_window), _content(path)
    assert sorted(got) == sorted(expected)
    for key, rows in expected.items():
        assert got[key] == rows, key
    times = np.array([t for t, _ in expected[("/world/tire_forces", "Arrows3D:vectors")]]) * 1e-9
    np.testing.assert_allclose(times, result.series["time_s"][::10], atol=1e-9)


def _recording_peak(duration_s, tmp_path):
    result = run(load_scenario("abs_dry_100kmh", [f"duration={duration_s}", "stop_at_rest=false"]))
    tracemalloc.start()
    try:
        rrd.write_recording(result, tmp_path / f"{duration_s}.rrd")
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_the_writers_memory_does_not_grow_with_the_run(tmp_path, monkeypatch):
    """Windows of 500 rows: a 4 s run's recording allocates (peak, Python side) little more than a 1 s
    run's, well under the 3 s of series between them (3.3 MB)."""
    monkeypatch.setattr(rrd, "WINDOW_ROWS", 500)
    _recording_peak(0.5, tmp_path)  # imports and styles outside the comparison
    short, long = _recording_peak(1.0, tmp_path), _recording_peak(4.0, tmp_path)
    assert long - short < 0.5e6
