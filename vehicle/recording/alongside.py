"""A run's recording written while the run goes on, on a thread of its own.

The loop's signal buffers are preallocated, one array per signal, filled row by row, and the rows
it has checked are final (vehicle.loop.closed_loop.run_loop's ``follow``). :class:`RecordingAlongside`
is that ``follow``: its thread opens the file while the loop starts, sends what is known from the
first ``follow`` call on (the lines' styles, the car's drawing, the layout) and, once the loop has
checked :data:`WINDOW_ROWS` rows more than went out, sends them (and the ECU's rows up to where
the loop is) as one window, the same entities as the recording written after the run
(vehicle.recording.rrd), while the loop steps on. Once the loop has ended
(:meth:`RecordingAlongside.loop_ended`) the thread sends the last rows and the rest of the scene,
which spans the whole path, and has the stream write out what it holds, while the run is scored;
:meth:`RecordingAlongside.finish` sends the events and verdicts and puts the file in place
(wheelbrake.foundation.atomic). The blueprint shows the events view only if there are events:
where that is known at the start (a run with pass bounds has its verdicts) it goes out at the first
``follow`` call, else after the events; either way after some data (the recording's properties at
least), so it is sent active as well as default, and a viewer that has laid the recording out by
then takes it. An error or an interrupt before
:meth:`RecordingAlongside.finish` leaves no file: leaving the context manager stops the thread and
removes the temporary file. :func:`run_recorded` runs a scenario so.

Sharing the GIL: the loop calls ``follow`` between two compiled stretches, which do not hold the
GIL (vehicle.loop.held_steps), and a thread that wants the GIL from a running one waits the
interpreter's switch interval (5 ms) before it may take it. So the thread sends only in the time
just after a ``follow`` call, while the loop is in its next stretch: at most :data:`PACE` of the
time between the last two calls, then it waits for the next call (a send is one rerun call, a
fraction of a millisecond). The loop, back from the stretch, finds the GIL free; a ``follow`` call
wakes the thread only where it has something to send. After the loop has ended the thread sends
the rest unpaced.
"""

from __future__ import annotations

import contextlib
import threading
import time
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Any, Callable, Mapping

import numpy as np
import rerun as rr

from vehicle.evaluation import simulation
from vehicle.evaluation.scenario import Scenario
from vehicle.loop.closed_loop import run_loop, runs_stretches
from vehicle.recording.blueprint import blueprint, layout
from vehicle.recording.rrd import APPLICATION_ID, send_events, send_styles, send_window, window_of, write_recording
from vehicle.recording.scene import send_car, send_surroundings
from wheelbrake.foundation.atomic import atomic_path

if TYPE_CHECKING:
    from vehicle.evaluation.result import Result

#: Rows of the physics time base in a window sent alongside, at the least (a window costs ~5 ms
#: of CPU whatever its length, a chunk per entity, and ~2.5 us a row more, most of it in rerun).
WINDOW_ROWS = 4000
#: Share of the time between two ``follow`` calls that the thread may send in, after the later one.
PACE = 0.6

SeriesOf = Callable[[int, int], dict[str, np.ndarray]]


def run_recorded(scenario: Scenario, path: str | Path, *, progress: bool = False, compiled_loop: bool = True,
                 compiled_ecu: bool = True) -> Result:
    """vehicle.evaluation.simulation.run of ``scenario`` (the same arguments, the same run bit for
    bit) with its ``.rrd`` recording written at ``path``: alongside the run where the loop takes the
    compiled stretches, else after it (a loop in Python throughout holds the GIL, and a thread
    beside it would slow it down more than writing after it takes); the same recording as
    vehicle.recording.rrd.write_recording of the Result either way, renamed into place once the run
    is scored. An error or interrupt leaves no file."""
    parts, files = simulation.prepare(scenario, compiled_ecu=compiled_ecu)
    if not runs_stretches(parts, compiled_loop):
        result = simulation.score(scenario, run_loop(parts, progress=progress, compiled=compiled_loop), parts, files)
        write_recording(result, path)
        return result
    with RecordingAlongside(path, f"{scenario.name}-{scenario.seed}", simulation.drawing(scenario, parts.physics),
                            events=simulation.checked(scenario) or None) as recorder:
        series = run_loop(parts, progress=progress, compiled=compiled_loop, follow=recorder)
        recorder.loop_ended()  # the last rows and the scene go out while the run is scored
        result = simulation.score(scenario, series, parts, files)
        recorder.finish(result)
    return result


class RecordingAlongside:
    """The ``.rrd`` recording at ``path`` of a run, written while it runs (module docstring).

    Use as a context manager around the run; pass the instance as the loop's ``follow``; call
    :meth:`finish` with the run's Result inside the ``with``. Leaving it without :meth:`finish`
    (an exception) discards the recording.
    """

    def __init__(self, path: str | Path, recording_id: str, drawing: Mapping[str, Any], *,
                 events: bool | None) -> None:
        """``drawing``: the scene's geometry, road_patches and target_path (as Result has them);
        ``events``: whether the run will have events, None if that is known only at its end."""
        self.path = Path(path)
        self._recording_id = recording_id
        self._drawing = drawing
        self._events = events
        self._laid_out = False  # the blueprint went out
        self._files = contextlib.ExitStack()
        self._tmp: Path | None = None  # the file being written
        self._rec: rr.RecordingStream | None = None  # its stream, opened by the thread
        self._ready = threading.Condition()
        self._series_of: SeriesOf | None = None
        self._rows = (0, 0)  # rows, ECU rows the loop has checked
        self._sent = (0, 0)  # rows, ECU rows sent
        self._called = -1.0  # s (perf_counter); the last follow call
        self._wake_at = 1  # rows checked from which a follow call wakes the thread (0: any call)
        self._until = 0.0  # s (perf_counter); the thread may send until then
        self._ended = False  # the loop has ended: send what is left, unpaced
        self._stopped = False  # the run failed: send nothing more
        self._failure: BaseException | None = None
        self._finished = False
        self._thread = threading.Thread(target=self._send_windows, name="recording alongside", daemon=True)

    def __enter__(self) -> RecordingAlongside:
        self._tmp = self._files.enter_context(atomic_path(self.path))
        self._thread.start()
        return self

    def __call__(self, series_of: SeriesOf, rows: int, ecu_rows: int) -> None:
        """The loop's ``follow``: rows 0..``rows`` and ECU rows 0..``ecu_rows`` are final."""
        now = time.perf_counter()
        with self._ready:
            if self._called >= 0.0:
                self._until = now + PACE * (now - self._called)
            self._called = now
            self._series_of, self._rows = series_of, (rows, ecu_rows)
            if rows >= self._wake_at:
                self._ready.notify()

    def loop_ended(self) -> None:
        """The loop has ended (its last ``follow`` call made): the thread sends the rows not yet
        sent and the scene, unpaced."""
        with self._ready:
            self._ended = True
            self._ready.notify()

    def finish(self, result: Result) -> Path:
        """Send the rest of ``result``'s recording (its rows not yet sent and the scene, if the
        thread has not, the events, the blueprint if it has not gone out), close the file and
        rename it into place; returns the path."""
        self.loop_ended()
        self._thread.join()
        if self._failure is not None:
            raise self._failure
        rec = self._rec
        send_events(rec, result.events)
        if not self._laid_out:
            rec.send_blueprint(blueprint(result), make_active=True, make_default=True)
        rec.flush()
        rec.disconnect()
        self._rec = None
        self._files.close()  # renames the file into place
        self._finished = True
        return self.path

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 trace: TracebackType | None) -> None:
        if self._thread.is_alive():
            with self._ready:
                self._stopped = True
                self._ready.notify()
            self._thread.join()
        if self._rec is not None:
            self._rec.disconnect()
            self._rec = None
        if error is not None:
            self._files.__exit__(kind, error, trace)  # removes the temporary file
        elif not self._finished:
            error = RuntimeError(f"the recording {self.path} was left unfinished")
            self._files.__exit__(type(error), error, None)
            raise error

    def _pace(self) -> bool:
        """Wait, if the loop is out of its stretch by now, for its next ``follow`` call; False if
        the run failed meanwhile (send nothing more)."""
        with self._ready:
            self._wake_at = 0
            while not (self._stopped or self._ended) and time.perf_counter() > self._until:
                self._ready.wait()
            return not self._stopped

    def _send_windows(self) -> None:
        """The thread: open the stream, send what is known once the loop has started, each window
        once the loop has checked it, the rest once it has ended."""
        try:
            self._rec = rr.RecordingStream(APPLICATION_ID, recording_id=self._recording_id)
            self._rec.save(self._tmp)
            paced = _Paced(self._rec, self._pace)
            started = False
            while True:
                with self._ready:
                    self._wake_at = self._sent[0] + WINDOW_ROWS if started else 1
                    while not (self._stopped or self._ended or self._series_of is not None and (
                            not started or self._rows[0] - self._sent[0] >= WINDOW_ROWS)):
                        self._ready.wait()
                    if self._stopped or self._series_of is None:
                        return
                    series_of, (rows, ecu_rows), ended = self._series_of, self._rows, self._ended
                series = series_of(rows, ecu_rows)
                if not started:
                    self._send_known(paced, series)
                    started = True
                    if not ended:
                        continue
                start, ecu_start = self._sent
                if rows > start or ecu_rows > ecu_start:  # the last stretch may add ECU ticks but no row
                    send_window(paced, window_of(series, start, rows, ecu_start, ecu_rows))
                    self._sent = (rows, ecu_rows)
                if ended:
                    send_surroundings(self._rec, series, self._drawing["road_patches"], self._drawing["target_path"])
                    self._rec.flush()
                    return
        except _Stopped:
            return
        except BaseException as error:  # raised in finish(), on the run's thread
            self._failure = error

    def _send_known(self, rec: _Paced, series: Mapping[str, np.ndarray]) -> None:
        """What is known once the loop has started (``series``: its first rows): the layout where
        it is known to have events or not, the lines' styles, the car's drawing."""
        if self._events is not None:  # active too: the file holds the recording's properties by now
            rec.send_blueprint(layout(series, events=self._events), make_active=True, make_default=True)
            self._laid_out = True
        send_styles(rec, series)
        send_car(rec, self._drawing["geometry"])


class _Stopped(Exception):
    """The run failed while a window was being sent."""


class _Paced:
    """A RecordingStream whose every call waits for the thread's turn (``pace()``) first."""

    def __init__(self, rec: rr.RecordingStream, pace: Callable[[], bool]) -> None:
        self._rec, self._pace = rec, pace

    def log(self, *args: Any, **kwargs: Any) -> None:
        self._turn()
        self._rec.log(*args, **kwargs)

    def send_columns(self, *args: Any, **kwargs: Any) -> None:
        self._turn()
        self._rec.send_columns(*args, **kwargs)

    def send_blueprint(self, *args: Any, **kwargs: Any) -> None:
        self._turn()
        self._rec.send_blueprint(*args, **kwargs)

    def _turn(self) -> None:
        if not self._pace():
            raise _Stopped
