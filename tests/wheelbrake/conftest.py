"""Shared fixtures: the report's design parameter set and variants of it."""

from __future__ import annotations

import dataclasses

import pytest

from wheelbrake.actuator_params import ActuatorParams, load_actuator_params

BAR = 1e5  # Pa


@pytest.fixture(scope="session")
def design() -> ActuatorParams:
    """models/actuators/report_design.toml."""
    return load_actuator_params("report_design")


def replace(params: ActuatorParams, **sections: dict) -> ActuatorParams:
    """``params`` with fields of sub-tables replaced: replace(p, preload={"force": 0.0})."""
    changes = {name: dataclasses.replace(getattr(params, name), **fields) for name, fields in sections.items()}
    return dataclasses.replace(params, **changes)
