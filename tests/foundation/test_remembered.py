"""Loaders remembered by the bytes of the files they read: the same object while the files stay,
a fresh load (and its error) once one changes, and the files noted as read either way."""

import os
import shutil

import pytest

from vehicle.model.vehicle_params import load_vehicle
from wheelbrake.actuator.plant.params import load_actuator_params
from wheelbrake.foundation.datafiles import ACTUATORS_DIR, VEHICLES_DIR, files_read
from wheelbrake.foundation.parameters import ParameterError


def test_a_file_loaded_again_is_the_same_object_and_counts_as_read(tmp_path):
    file = shutil.copy(ACTUATORS_DIR / "report_design.toml", tmp_path / "unit.toml")
    first = load_actuator_params(file)
    with files_read() as files:
        again = load_actuator_params(file)
    assert again is first and files == [file.absolute()]


def test_a_changed_file_loads_afresh_and_its_error_is_not_remembered(tmp_path):
    file = shutil.copy(ACTUATORS_DIR / "report_design.toml", tmp_path / "unit.toml")
    text = file.read_text()
    first = load_actuator_params(file)
    assert "ratio = " in text
    file.write_text(text.replace("ratio = ", "ratio = 2 * ", 1))  # not TOML any more
    with pytest.raises(ParameterError, match="unit.toml"):
        load_actuator_params(file)
    file.write_text(text)
    assert load_actuator_params(file) == first


def test_a_vehicle_is_remembered_by_its_tire_file_too(tmp_path):
    tire = next(p for p in _read_by(load_vehicle, "equinox") if p.parent.name == "tires")
    local_tire = shutil.copy(tire, tmp_path / "suv_tire.toml")
    vehicle = tmp_path / "car.toml"
    vehicle.write_text((VEHICLES_DIR / "equinox.toml").read_text().replace(f'tire = "{tire.stem}"',
                                                                           'tire = "suv_tire.toml"', 1))
    first = load_vehicle(vehicle)
    assert load_vehicle(vehicle) is first
    local_tire.write_text(local_tire.read_text() + "# edited\n")
    with files_read() as files:
        second = load_vehicle(vehicle)
    assert second is not first and second == first and local_tire.absolute() in files


def test_a_relative_name_is_resolved_in_the_folder_it_is_used_from(tmp_path):
    for folder, mass in (("a", "1500.0"), ("b", "1600.0")):
        (tmp_path / folder).mkdir()
        text = (VEHICLES_DIR / "equinox.toml").read_text()
        (tmp_path / folder / "car.toml").write_text(text.replace("mass = 1918.0", f"mass = {mass}", 1))
    here = os.getcwd()
    try:
        masses = []
        for folder in ("a", "b"):
            os.chdir(tmp_path / folder)
            masses.append(load_vehicle("car.toml").chassis.mass)
    finally:
        os.chdir(here)
    assert masses == [1500.0, 1600.0]


def _read_by(loader, *args):
    with files_read() as files:
        loader(*args)
    return list(files)
