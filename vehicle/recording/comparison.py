"""One recording holding every variant of a comparison (e.g. each actuator kind on one maneuver),
viewable side by side: each variant's recording under its own entity prefix (``<kind>/world/...``,
``<kind>/plots/...``, ``<kind>/ecu/...``, ``<kind>/events``), and a blueprint with the variants' 3D
scenes next to each other above views that overlay the variants' lines (pressure and slip per
corner, speed, yaw rate), one colour per variant.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

import rerun as rr
import rerun.blueprint as rrb

from vehicle.recording.blueprint import eye_controls
from vehicle.recording.plots import plot_tabs, series_style
from vehicle.recording.rrd import APPLICATION_ID, send_run
from vehicle.recording.scene import CHASE_CAMERA_ENTITY
from wheelbrake.foundation.atomic import atomic_path
from wheelbrake.foundation.corners import CORNERS

if TYPE_CHECKING:
    from vehicle.evaluation.result import Result

#: A colour per variant in the overlaid views (display only), in the order the variants come.
VARIANT_RGB = ((31, 119, 180), (214, 39, 40), (44, 160, 44), (148, 103, 189), (255, 127, 14), (23, 190, 207))
#: The overlaid views: (title, the line's entity under a variant's prefix), for lines every run has.
_OVERLAID = (
    *((f"{c} caliper pressure (bar)", f"plots/pressure_bar/{c}/actual") for c in CORNERS),
    *((f"{c} wheel slip (%)", f"plots/slip_pct/{c}/actual") for c in CORNERS),
    ("vehicle speed (km/h)", "plots/speed_kmh/vehicle"),
    ("yaw rate (deg/s)", "plots/yaw_rate_deg_s/actual"),
)


class _Prefixed:
    """A recording stream that logs every entity under ``prefix/``."""

    def __init__(self, rec: Any, prefix: str) -> None:
        self._rec, self._prefix = rec, prefix

    def log(self, entity: str, *args: Any, **kwargs: Any) -> None:
        self._rec.log(f"{self._prefix}/{entity}", *args, **kwargs)

    def send_columns(self, entity: str, *args: Any, **kwargs: Any) -> None:
        self._rec.send_columns(f"{self._prefix}/{entity}", *args, **kwargs)

    def flush(self) -> None:
        self._rec.flush()


def write_comparison(results: Mapping[str, Result], path: str | Path) -> Path:
    """Write the runs ``results`` (variant name -> Result, e.g. actuator kind -> its run) as one
    ``.rrd`` file at ``path`` (atomically); returns the path."""
    if not results:
        raise ValueError("results: a comparison recording needs at least one run")
    path = Path(path)
    first = next(iter(results.values())).scenario
    with atomic_path(path) as tmp:
        rec = rr.RecordingStream(APPLICATION_ID, recording_id=f"{first.name}-comparison-{first.seed}")
        rec.save(tmp)
        for i, (variant, result) in enumerate(results.items()):
            send_run(_Prefixed(rec, variant), result)
            rgb = VARIANT_RGB[i % len(VARIANT_RGB)]
            for _, entity in _OVERLAID:
                rec.log(f"{variant}/{entity}", series_style((variant,), (rgb,)), static=True)
        # after the data (the stream encodes it meanwhile), so active as well as default
        rec.send_blueprint(comparison_blueprint(results), make_active=True, make_default=True)
        rec.disconnect()
    return path


def comparison_blueprint(results: Mapping[str, Result]) -> rrb.Blueprint:
    """The variants' 3D scenes side by side above tabs of overlaid views ("overlay") and, per
    variant, its own plots as in a single run's recording."""
    scenes = [rrb.Spatial3DView(origin=f"{v}/world", name=f"{v}: scene",
                                eye_controls=eye_controls(r.series["position_m"][0], f"{v}/{CHASE_CAMERA_ENTITY}"))
              for v, r in results.items()]
    overlay = [rrb.TimeSeriesView(origin="/", name=title, contents=[f"{v}/{entity}" for v in results])
               for title, entity in _OVERLAID]
    rows = [rrb.Horizontal(*overlay[j:j + 2]) for j in range(0, len(overlay), 2)]
    tabs = [rrb.Vertical(*rows, name="overlay")]
    for v, r in results.items():
        own = [rrb.TimeSeriesView(origin=f"{v}/{p.origin}", name=f"{v}: {p.title}")
               for rows_ in plot_tabs(r.series).values() for row in rows_ for p in row]
        tabs.append(rrb.Vertical(*own, name=v))
    return rrb.Blueprint(rrb.Vertical(rrb.Horizontal(*scenes), rrb.Tabs(*tabs), row_shares=[2, 3]),
                         collapse_panels=True)
