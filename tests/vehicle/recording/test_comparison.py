"""One recording holding every variant of a comparison, read back: each kind's entities under its
prefix, the overlay views naming every kind's line, the 3D scenes side by side."""

import numpy as np
import pytest
import rerun as rr
import rerun.blueprint as rrb
from rerun.chunk import RrdReader

import wheelbrake as wb
from vehicle.recording.comparison import comparison_blueprint


@pytest.fixture(scope="module")
def comparison():
    return wb.compare("abs_dry_100kmh", actuators=["ideal", "eccentric"], duration=1.0)


def _scalars(path, entity):
    values = [np.concatenate([np.asarray(v, dtype=float) for v in chunk.to_record_batch().column("Scalars:scalars")
                              .to_pylist()])
              for chunk in RrdReader(path).stream().to_chunks() if chunk.entity_path == entity
              and "Scalars:scalars" in chunk.to_record_batch().schema.names]
    return np.concatenate(values)


def test_every_variant_is_recorded_under_its_kind(comparison, tmp_path):
    rr.set_strict_mode(True)
    path = wb.record(comparison, tmp_path / "both.rrd")
    entities = {chunk.entity_path for chunk in RrdReader(path).stream().to_chunks()}
    for kind, result in comparison.results.items():
        assert f"/{kind}/world/vehicle" in entities and f"/{kind}/events" in entities
        pressure = _scalars(path, f"/{kind}/plots/pressure_bar/FL/actual")
        assert np.allclose(pressure, result.pressure_pa[:, 0] / 1e5)
    current = _scalars(path, "/eccentric/plots/current_a").reshape(-1, 4)  # an instance per corner
    assert np.allclose(current, comparison.results["eccentric"].series["current_a"])
    assert "/ideal/plots/current_a" not in entities


def test_the_blueprint_overlays_the_kinds_and_puts_the_scenes_side_by_side(comparison):
    blueprint = comparison_blueprint(comparison.results)
    views = []

    def walk(node):
        if isinstance(node, (rrb.TimeSeriesView, rrb.Spatial3DView)):
            views.append(node)
        for child in getattr(node, "contents", None) or []:
            if not isinstance(child, str):
                walk(child)

    walk(blueprint.root_container)
    scenes = [v for v in views if isinstance(v, rrb.Spatial3DView)]
    assert [str(v.origin) for v in scenes] == ["ideal/world", "eccentric/world"]
    overlay = next(v for v in views if v.name == "FL caliper pressure (bar)")
    assert [str(c) for c in overlay.contents] == ["ideal/plots/pressure_bar/FL/actual",
                                                  "eccentric/plots/pressure_bar/FL/actual"]
