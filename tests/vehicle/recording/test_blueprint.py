"""The shipped layout: views named with their units, only for what the run has, and the 3D view's
eye following the car; read from the recording's own blueprint and from the blueprint object."""

import dataclasses

import numpy as np
import pytest
import rerun.blueprint as rrb
from rerun.chunk import RrdReader

from vehicle.recording.blueprint import blueprint
from vehicle.recording.scene import CHASE_CAMERA_ENTITY, CHASE_OFFSET_M
from wheelbrake.foundation.corners import CORNERS


def _stored_views(path):
    """The recording's blueprint: view title -> {"class": ..., "origin": ..., "eye": {field: value}}."""
    reader = RrdReader(path)
    (store,) = reader.blueprints()
    views, eyes = {}, {}
    for chunk in reader.stream(store=store).to_chunks():
        batch = chunk.to_record_batch()
        row = {name.split(":", 1)[1]: batch.column(name).to_pylist()[-1] for name in batch.schema.names if ":" in name}
        if chunk.entity_path.endswith("/EyeControls3D"):
            eyes[chunk.entity_path.rsplit("/", 1)[0]] = row
        elif "display_name" in row and "class_identifier" in row:
            views[chunk.entity_path] = row
    return {row["display_name"][0]: {"class": row["class_identifier"][0], "origin": row["space_origin"][0],
                                     "eye": eyes.get(view_id)} for view_id, row in views.items()}


def _object_views(container):
    """Every view of a blueprint object: title -> view."""
    if isinstance(container, rrb.Blueprint):
        container = container.root_container
    if isinstance(container, rrb.View):
        return {str(container.name): container}
    return {name: view for item in container.contents for name, view in _object_views(item).items()}


def test_the_recordings_views_name_their_units(recorded):
    views = _stored_views(recorded["eccentric"][1])
    for c in CORNERS:
        assert views[f"{c} caliper pressure (bar)"] == {"class": "TimeSeries", "origin": f"plots/pressure_bar/{c}",
                                                        "eye": None}
        assert views[f"{c} wheel slip (%)"]["origin"] == f"plots/slip_pct/{c}"
    for title, origin in [("wheel and vehicle speed (km/h)", "plots/speed_kmh"),
                          ("steering-wheel angle (deg)", "plots/steer_wheel_deg"),
                          ("yaw rate (deg/s)", "plots/yaw_rate_deg_s"), ("sideslip (deg)", "plots/sideslip_deg"),
                          ("tire slip angle (deg)", "plots/slip_angle_deg"),
                          ("motor current (A)", "plots/current_a"), ("ABS active (0/1)", "ecu/abs_active")]:
        assert views[title]["origin"] == origin, title
    assert views["events"]["class"] == "TextLog"


@pytest.mark.parametrize("kind", ["ideal", "eccentric"])
def test_every_plot_view_shows_the_entities_under_its_origin(recorded, kind):
    """A view shows its origin's subtree: each time-series view's origin is a plotted entity or has
    some under it, and every plotted entity lies under some view's origin."""
    path = recorded[kind][1]
    views = _stored_views(path)
    plotted = {chunk.entity_path.lstrip("/") for chunk in RrdReader(path).stream().to_chunks()
               if "Scalars:scalars" in chunk.to_record_batch().schema.names}
    origins = [v["origin"] for v in views.values() if v["class"] == "TimeSeries"]
    assert len(origins) > 15
    for origin in origins:
        assert any(e == origin or e.startswith(origin + "/") for e in plotted), origin
    for entity in (e for e in plotted if e.startswith("plots/")):
        assert any(entity == o or entity.startswith(o + "/") for o in origins), entity
    assert views["motor current (A)" if kind == "eccentric" else "tire slip angle (deg)"]["origin"] in plotted


@pytest.mark.parametrize("kind, has_current", [("ideal", False), ("eccentric", True)])
def test_a_current_view_only_with_an_electric_actuator(recorded, kind, has_current):
    assert ("motor current (A)" in _stored_views(recorded[kind][1])) is has_current


def test_the_3d_view_follows_the_car_from_behind_and_above(recorded):
    """The eye tracks the chase camera; until its pose loads, it looks at the car's start from the
    same place."""
    result, path = recorded["ideal"]
    scene = _stored_views(path)["scene"]
    assert scene["class"] == "3D" and scene["origin"] == "world"
    eye = scene["eye"]
    assert eye["tracking_entity"] == [CHASE_CAMERA_ENTITY]
    start = result.series["position_m"][0]
    np.testing.assert_allclose(eye["look_target"][0], start, atol=1e-6)
    np.testing.assert_allclose(np.subtract(eye["position"][0], start), CHASE_OFFSET_M, atol=1e-6)
    assert CHASE_OFFSET_M[0] < 0.0 and CHASE_OFFSET_M[2] > 0.0  # behind the car, above it
    assert 5.0 < np.linalg.norm(CHASE_OFFSET_M) < 20.0  # m: the car and a few metres of road


def test_views_follow_the_signals_a_run_has(recorded):
    """A run without ECU signals and without events: no ECU tab, no set-value lines, no events view."""
    result, _ = recorded["ideal"]
    bare = dataclasses.replace(result, series={k: v for k, v in result.series.items() if not k.startswith("ecu_")},
                               events=[])
    full, trimmed = _object_views(blueprint(result)), _object_views(blueprint(bare))
    assert {"ABS active (0/1)", "events", "FL wheel slip (%)", "yaw rate (deg/s)"} <= set(full)
    assert "ABS active (0/1)" not in trimmed and "events" not in trimmed
    assert {"FL caliper pressure (bar)", "FL wheel slip (%)", "yaw rate (deg/s)", "scene"} <= set(trimmed)
    eye = trimmed["scene"].properties["EyeControls3D"]
    assert eye.tracking_entity.as_arrow_array().to_pylist() == [CHASE_CAMERA_ENTITY]
