"""A run's recording: :class:`vehicle.evaluation.result.Result` -> a rerun 0.41 ``.rrd`` file.

Every time series goes out in one ``send_columns`` call per entity on the ``sim_time`` timeline
(a duration, s), never per-step logging. Entities:

    world/...                        the 3D scene (vehicle.recording.scene), SI; what moves at the
                                     scene's rows (scene_time_s, every rates.scene_dt: a display rate)
    plots/<quantity>_<unit>/...      what the views plot, in engineering units (vehicle.recording.plots):
                                     plots/pressure_bar/{FL..RR}/{actual,setpoint}, plots/slip_pct/{FL..RR}/
                                     {actual,abs_target}, plots/speed_kmh/{vehicle,reference,wheel},
                                     plots/current_a, plots/steer_wheel_deg, plots/yaw_rate_deg_s/
                                     {actual,reference}, plots/sideslip_deg/{actual,estimate},
                                     plots/slip_angle_deg, plots/accel_mps2, plots/energy_kj; an entity
                                     holds one line per instance: wheel, current_a, slip_angle_deg FL FR
                                     RL RR; accel_mps2 longitudinal, lateral; energy_kj kinetic, brakes,
                                     tire slip, rolling resistance, aerodynamic drag, dampers, drive (in)
                                     (the energy account, vehicle.model.energy_account)
    ecu/<signal>                     every signal of the ECU (stability.Supervisor.signals()) at its
                                     rate, SI as its name says: estimates, targets, active flags (0/1),
                                     arbitration; one instance per element (per-wheel: FL FR RL RR)
    events                           text: brake onset, ABS/ESC activity, verdicts

The file carries the default blueprint of vehicle.recording.blueprint and is written atomically.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Iterator, Mapping

import numpy as np
import rerun as rr

from vehicle.recording.blueprint import blueprint
from vehicle.recording.columns import ScalarColumn
from vehicle.recording.plots import CORNER_RGB, send_plot_styles, send_plots, series_style
from vehicle.recording.scene import send_motion, send_scene
from wheelbrake.foundation.atomic import atomic_path
from wheelbrake.foundation.corners import CORNERS

if TYPE_CHECKING:
    from vehicle.evaluation.result import Result

APPLICATION_ID = "wheelbrake"


#: Rows of the physics time base sent between two flushes, give or take half of it (the ECU's rows
#: in proportion): a long run goes to the file window by window, so what the stream holds stays
#: bounded (the converted copies and the chunks of a window), and a short run is one window, one
#: flush (10 s at 1 kHz, 10 001 rows, too: every window costs a chunk per entity).
WINDOW_ROWS = 10_000


def write_recording(result: Result, path: str | Path) -> Path:
    """Write ``result`` as an ``.rrd`` file at ``path`` (atomically); returns the path."""
    path = Path(path)
    with atomic_path(path) as tmp:
        rec = rr.RecordingStream(APPLICATION_ID, recording_id=f"{result.scenario.name}-{result.scenario.seed}")
        rec.save(tmp)
        send_run(rec, result)
        # after the data (the stream encodes it meanwhile), so active as well as default
        rec.send_blueprint(blueprint(result), make_active=True, make_default=True)
        rec.disconnect()
    return path


def send_run(rec: rr.RecordingStream, result: Result) -> None:
    """Log every entity of ``result``'s recording on ``rec`` (module docstring): the series window
    by window (:data:`WINDOW_ROWS`), each but the last flushed, then what is static and the events
    (built while the stream encodes the last window); the caller flushes."""
    s = result.series
    for i, window in enumerate(windows(s, WINDOW_ROWS)):
        if i:
            rec.flush()
        send_window(rec, window)
    send_scene(rec, s, result.geometry, result.road_patches, result.target_path)
    send_styles(rec, s)
    send_events(rec, result.events)


def send_styles(rec: rr.RecordingStream, series: Mapping[str, np.ndarray]) -> None:
    """The lines' styles of a run with ``series`` (static, once a run; only its keys and the
    signals' widths matter, so the series may hold no row yet)."""
    send_plot_styles(rec, series)
    _send_ecu_styles(rec, series)


def send_window(rec: rr.RecordingStream, window: Mapping[str, np.ndarray]) -> None:
    """Every series entity over the rows of ``window`` (a run's series, or a window of its rows,
    :func:`window_of`; a time base without rows in the window sends nothing of its entities)."""
    time = rr.TimeColumn("sim_time", duration=window["time_s"])
    ecu_time = rr.TimeColumn("sim_time", duration=window["ecu_time_s"])
    if len(window["scene_time_s"]):
        send_motion(rec, window)
    send_plots(rec, window, time, ecu_time)
    if len(window["ecu_time_s"]):
        _send_ecu(rec, window, ecu_time)


def send_events(rec: rr.RecordingStream, events: list[tuple[float, str]]) -> None:
    """The run's events, (time s, text) each, as text log rows (none: nothing sent)."""
    if events:
        times, texts = zip(*events)
        rec.send_columns(
            "events",
            indexes=[rr.TimeColumn("sim_time", duration=np.asarray(times, dtype=float))],
            columns=rr.TextLog.columns(text=list(texts)),
        )


def windows(s: Mapping[str, np.ndarray], rows: int) -> Iterator[dict[str, np.ndarray]]:
    """The series ``s`` cut into windows of ``rows`` rows of ``time_s`` each, give or take half of
    it (as many as ``rows`` goes into the rows, rounded; one at least), ``ecu_time_s`` cut in the
    same proportion (:func:`window_of`); views, in order, every row once."""
    count = max(1, (len(s["time_s"]) + rows // 2) // rows)
    n, n_ecu = len(s["time_s"]), len(s["ecu_time_s"])
    for i in range(count):
        yield window_of(s, n * i // count, n * (i + 1) // count, n_ecu * i // count, n_ecu * (i + 1) // count)


def window_of(s: Mapping[str, np.ndarray], start: int, stop: int, ecu_start: int, ecu_stop: int
              ) -> dict[str, np.ndarray]:
    """Rows ``start`` .. ``stop`` of the series ``s`` on ``time_s``, rows ``ecu_start`` .. ``ecu_stop``
    of those on ``ecu_time_s`` (``ecu_*``), and the scene's rows (``scene_*``) among the former (its
    times are times of ``time_s``); views."""
    times, scene = s["time_s"], s["scene_time_s"]
    first = int(np.searchsorted(scene, times[start])) if start < stop else len(scene)
    last = int(np.searchsorted(scene, times[stop - 1], side="right")) if start < stop else len(scene)
    cut = {"ecu_": slice(ecu_start, ecu_stop), "scene_": slice(first, last)}
    return {key: values[cut.get(key[:key.find("_") + 1], slice(start, stop))] for key, values in s.items()}


def _ecu_entities(s: Mapping[str, np.ndarray]) -> Iterator[tuple[str, str, int]]:
    """(series key, entity, its instances) of every ECU signal (:func:`_send_ecu`)."""
    for key, values in s.items():
        if key.startswith("ecu_") and key != "ecu_time_s":
            yield key, "ecu/" + key[len("ecu_"):], int(np.prod(values.shape[1:], dtype=int))


def _send_ecu(rec: rr.RecordingStream, s: Mapping[str, np.ndarray], ecu_time: rr.TimeColumn) -> None:
    """Every ECU signal (series ``ecu_<name>``, on the ECU's time base) as ``ecu/<name>``, one
    instance per element (per-wheel signals FL FR RL RR); flags as 0/1."""
    rows = len(s["ecu_time_s"])
    for key, entity, _ in _ecu_entities(s):
        rec.send_columns(entity, indexes=[ecu_time], columns=[ScalarColumn(np.reshape(s[key], (rows, -1)))])


def _send_ecu_styles(rec: rr.RecordingStream, s: Mapping[str, np.ndarray]) -> None:
    """The per-wheel ECU signals' instances named FL FR RL RR, in the corners' colours (static, once a run)."""
    for _, entity, width in _ecu_entities(s):
        if width == len(CORNERS):
            rec.log(entity, series_style(CORNERS, CORNER_RGB), static=True)
