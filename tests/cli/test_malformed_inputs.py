"""A corpus of malformed inputs, one table: every case runs the real command on real files and must be
refused before any run with exit status 2 and one line on stderr (``wheelbrake: error: ...``) that names
the file or argument and the key path, with no traceback and nothing written.

A case writes its files under the test's folder (``{tmp}`` in a case's argv, files and names), mostly a
shipped file with one line changed, and runs from that folder, so that a stray file (a recording, a
MuJoCo log) shows in the folder's listing.

The cases behind a folder of mode 000 are skipped where permissions do not bite (root); to run them as
root, drop the capability that lets root through:
``setpriv --inh-caps=-dac_override,-dac_read_search --bounding-set=-dac_override,-dac_read_search --
python -m pytest tests/cli/test_malformed_inputs.py``.
"""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import pytest
from stderr_lines import without_compile_notice

from wheelbrake.cli.main import main
from wheelbrake.foundation.datafiles import (
    ACTUATORS_DIR,
    CONTROLLERS_DIR,
    ECU_DIR,
    SCENARIOS_DIR,
    TIRES_DIR,
    VEHICLES_DIR,
)

DATA = Path(__file__).resolve().parents[1] / "data"

SCENARIO = (SCENARIOS_DIR / "straight_brake_dry_100kmh.toml").read_text()
VEHICLE = (VEHICLES_DIR / "equinox.toml").read_text()
TIRE = (TIRES_DIR / "suv_225_65r17.toml").read_text()
ACTUATOR = (ACTUATORS_DIR / "report_design.toml").read_text()
SMC = (CONTROLLERS_DIR / "smc_tuned.toml").read_text()
ECU = (ECU_DIR / "default.toml").read_text()
SENSORS = (ECU_DIR / "sensors.toml").read_text()
BENCH = (DATA / "bench_motor.csv").read_text()
STEER = "time_s,steer_deg\n0.0,0.0\n1.0,10.0\n2.0,0.0\n"

#: An eccentric actuator table to append to SCENARIO, its controller file ``{ctl}`` and parameter
#: files ``{act}`` filled in (a file beside the scenario, or a shipped name).
ELECTRIC = '\n[actuator]\nkind = "eccentric"\ncontroller = "smc"\ncontroller_params = "{ctl}"\nparams = [{act}]\n'


@dataclasses.dataclass(frozen=True)
class Case:
    """``argv`` run in the folder holding ``files`` (name -> text or bytes); the error line must
    contain every one of ``names``."""

    id: str
    argv: tuple[str, ...]
    names: tuple[str, ...]
    files: dict[str, str | bytes] = dataclasses.field(default_factory=dict)
    needs_permissions: bool = False  # relies on a folder it may not write (meaningless for root)


def edited(text: str, old: str, new: str) -> str:
    """``text`` with its first ``old`` replaced by ``new`` (which must be there)."""
    assert old in text, old
    return text.replace(old, new, 1)


RUN = ("run", "{tmp}/s.toml", "--rrd", "{tmp}/out.rrd")
CAR = '\n[vehicle]\nname = "car/equinox.toml"\n'


def scenario(id: str, old: str, new: str, key: str, *more: str, extra: str = "") -> Case:
    """The dry stop (s.toml) with one line changed and ``extra`` appended; the error names the file and
    then ``key`` (and ``more``)."""
    return Case(id, RUN, (f"{{tmp}}/s.toml: {key}", *more), {"s.toml": edited(SCENARIO, old, new) + extra})


def beside(id: str, extra: str, where: str, files: dict[str, str | bytes], *more: str) -> Case:
    """The dry stop with ``extra`` appended, naming ``files`` written beside it; ``where`` is what the
    error names first (``file: key``)."""
    return Case(id, RUN, (where, *more), {"s.toml": SCENARIO + extra, **files})


def vehicle(id: str, old: str, new: str, key: str) -> Case:
    """The scenario on a copy of the Equinox (car/equinox.toml) with one line changed."""
    return beside(id, CAR, f"{{tmp}}/car/equinox.toml: {key}", {"car/equinox.toml": edited(VEHICLE, old, new)})


def tire(id: str, old: str, new: str, key: str) -> Case:
    """The scenario on a car whose tire file (car/tire.toml) has one line changed."""
    car = edited(VEHICLE, 'tire = "suv_225_65r17"', 'tire = "tire.toml"')
    return beside(id, CAR, f"{{tmp}}/car/tire.toml: {key}",
                  {"car/equinox.toml": car, "car/tire.toml": edited(TIRE, old, new)})


def actuator(id: str, old: str, new: str, key: str) -> Case:
    """An eccentric scenario whose front actuator file (act.toml) has one line changed."""
    extra = ELECTRIC.format(ctl="smc_tuned", act='"act.toml", "report_design_rear"')
    return beside(id, extra, f"{{tmp}}/act.toml: {key}", {"act.toml": edited(ACTUATOR, old, new)})


def controller(id: str, old: str, new: str, key: str) -> Case:
    """An eccentric scenario whose controller file (ctl.toml) has one line changed."""
    extra = ELECTRIC.format(ctl="ctl.toml", act='"report_design", "report_design_rear"')
    return beside(id, extra, f"{{tmp}}/ctl.toml: {key}", {"ctl.toml": edited(SMC, old, new)})


def ecu(id: str, old: str, new: str, key: str) -> Case:
    """The scenario on an ECU file (ecu.toml) with one line changed."""
    return beside(id, '\n[ecu]\nfile = "ecu.toml"\n', f"{{tmp}}/ecu.toml: {key}", {"ecu.toml": edited(ECU, old, new)})


def sensors(id: str, old: str, new: str, key: str) -> Case:
    """The scenario on a sensors file (sens.toml) with one line changed."""
    return beside(id, '\n[sensors]\nfile = "sens.toml"\n', f"{{tmp}}/sens.toml: {key}",
                  {"sens.toml": edited(SENSORS, old, new)})


def steering(id: str, table: str | bytes, key: str) -> Case:
    """The scenario steered by the CSV table steer.csv."""
    return beside(id, '\n[driver.steering]\nkind = "table"\nfile = "steer.csv"\n', f"{{tmp}}/steer.csv: {key}",
                  {"steer.csv": table})


def identify(id: str, record: str | bytes, key: str, *more: str, fit: str = "motor") -> Case:
    """``actuator identify`` on the bench record bench.csv."""
    argv = ("actuator", "identify", "--params", "high_fidelity", "--data", "{tmp}/bench.csv", "--fit", fit)
    return Case(id, argv, (f"{{tmp}}/bench.csv: {key}", *more), {"bench.csv": record})


def without_column(text: str, column: int) -> str:
    """A CSV text with one column taken out."""
    return "".join(",".join(c for k, c in enumerate(line.split(",")) if k != column) + "\n"
                   for line in text.splitlines())


STEP = ("actuator", "step", "--params", "report_design", "--controller", "pid")


def step(id: str, *args: str, names: tuple[str, ...], files: dict | None = None, **flags) -> Case:
    """``actuator step`` with ``args`` (a setpoint of 100 bar unless they give one)."""
    setpoint = () if "--setpoint-bar" in args else ("--setpoint-bar", "100")
    return Case(id, (*STEP, *setpoint, *args), names, files or {}, **flags)


def run(id: str, *args: str, names: tuple[str, ...], files: dict | None = None, **flags) -> Case:
    """``run`` of the shipped dry stop with ``args``."""
    return Case(id, ("run", "straight_brake_dry_100kmh", *args), names, files or {}, **flags)


PLAIN = {"plain": "not a folder\n"}  # a file where a folder would have to be
LOCKED = {"locked/": ""}  # a folder this process may not write (made with mode 000)
HUGE = "x" * 10_000_000
FAULT = '[[faults]]\ncorner = "{}"\nkind = "{}"\nonset = {}\n[pass]'
ELECTRIC_FILES = ELECTRIC.format(ctl="smc_tuned", act='"report_design", "report_design_rear"')

CASES = [
    # --- scenario files
    Case("scenario-not-utf8", RUN, ("{tmp}/s.toml: not UTF-8",),
         {"s.toml": edited(SCENARIO, "dry asphalt, straight", "dry asphalt \xe9").encode("latin-1")}),
    scenario("scenario-not-toml", "duration = 6.0", "duration = = 6.0", "not valid TOML"),
    scenario("scenario-unknown-key", "duration = 6.0", "durration = 6.0", "durration = 6.0", "unknown key"),
    scenario("scenario-unknown-nested-key", "speed_kmh = 100.0", "sped_kmh = 100.0", "initial.sped_kmh = 100.0"),
    scenario("scenario-unknown-table", "[road]", "[roadway]", "roadway", "unknown key"),
    scenario("scenario-wrong-type", "duration = 6.0", 'duration = "six"', "duration = 'six'", "number"),
    scenario("scenario-out-of-range", "speed_kmh = 100.0", "speed_kmh = -100.0", "initial.speed_kmh = -100.0"),
    scenario("scenario-nan", "duration = 6.0", "duration = nan", "duration = nan", "finite"),
    scenario("scenario-inf", "pressure_bar = 120.0", "pressure_bar = inf", "driver.brake.pressure_bar = inf"),
    scenario("scenario-missing-table", '[road]\nsurface = "dry"', "", "road", "missing"),
    scenario("scenario-unit-suffix-mismatch", "duration = 6.0", "duration_kmh = 6.0", "duration_kmh",
             "unit suffix"),
    scenario("scenario-key-twice", "speed_kmh = 100.0", "speed_kmh = 100.0\nspeed = 27.0", "initial.speed",
             "twice"),
    scenario("scenario-duration-beyond-memory", "duration = 6.0", "duration = 1e9", "duration = 1000000000.0",
             "memory", "available"),
    scenario("scenario-pedal-above-max-pressure", "pressure_bar = 120.0", "pressure_bar = 1e6",
             "driver.brake.pressure_bar = 1000000.0", "checks.max_pressure"),
    Case("scenario-ramp-above-max-pressure", RUN, ("{tmp}/s.toml: driver.brake.pressure_bar = 120.0",
                                                   "checks.max_pressure_bar = 100 bar"),
         {"s.toml": edited(edited(SCENARIO, '"pressure-step"', '"pressure-ramp"'), "rise_time = 0.15",
                           "rate_bar_s = 1e3") + "\n[checks]\nmax_pressure_bar = 100.0\n"}),
    scenario("scenario-fault-corner", "[pass]", FAULT.format("FX", "stuck", 1.0), "faults[0].corner = 'FX'"),
    scenario("scenario-fault-kind", "[pass]", FAULT.format("FL", "melted", 1.0), "faults[0].kind = 'melted'"),
    scenario("scenario-fault-onset", "[pass]", FAULT.format("FL", "stuck", -1.0), "faults[0].onset = -1.0"),
    scenario("scenario-faults-not-array", "duration = 6.0", 'duration = 6.0\nfaults = "FL"', "faults = 'FL'"),
    scenario("scenario-pass-unknown-metric", "stopping_distance_m = {", "stoping_distance_m = {",
             "pass.stoping_distance_m", "unknown metric"),
    scenario("scenario-pass-bound-type", "{ max = 43.7 }", '{ max = "far" }', "pass.stopping_distance_m.max = 'far'"),
    scenario("scenario-pass-bounds-crossed", "{ max = 43.7 }", "{ min = 50.0, max = 43.7 }",
             "pass.stopping_distance_m", "min <= max"),
    scenario("scenario-pass-fmvss126-needs-sine-dwell", "[pass]", "[pass]\nfmvss126 = true", "pass.fmvss126",
             "sine-dwell"),
    scenario("scenario-rate-not-multiple", "[pass]", "[rates]\ncontroller_dt_ms = 2.5\n[pass]",
             "rates.controller_dt", "whole multiple"),
    scenario("scenario-scene-rate-not-multiple", "[pass]", "[rates]\nscene_dt_ms = 2.5\n[pass]",
             "rates.scene_dt", "record_dt"),
    scenario("scenario-ecu-rate-not-multiple", "[pass]", "[ecu]\nsample_time_ms = 2.5\n[pass]", "ecu.sample_time"),
    scenario("scenario-sensor-rate-off-ecu-ticks", "[pass]", "[sensors.yaw_rate]\nsample_time_ms = 7.0\n[pass]",
             "sensors.yaw_rate.sample_time"),
    scenario("scenario-unknown-surface", 'surface = "dry"', 'surface = "lava"', "road.surface = 'lava'"),
    scenario("scenario-patch-crossed", "[initial]", '[[road.patches]]\nsurface = "ice"\nx_min = 5.0\nx_max = 1.0\n'
             "[initial]", "road.patches[0]", "x_min < x_max"),
    scenario("scenario-steering-kind", "[pass]", '[driver.steering]\nkind = "wiggle"\n[pass]',
             "driver.steering.kind = 'wiggle'"),
    scenario("scenario-actuator-kind", "[pass]", '[actuator]\nkind = "hydraulic"\n[pass]',
             "actuator.kind = 'hydraulic'"),
    scenario("scenario-actuator-three-files", "[pass]", '[actuator]\nkind = "lag"\nparams = ["lag", "lag", "lag"]\n'
             "[pass]", "actuator", "actuator.params must name 1, 2 or 4 files"),
    scenario("scenario-actuator-mechanism", "[pass]", ELECTRIC_FILES.replace("eccentric", "ball-screw") + "[pass]",
             "actuator.params = ['report_design', 'report_design_rear']", "ball-screw"),
    scenario("scenario-controller-for-ideal", "[pass]", '[actuator]\ncontroller = "pid"\n[pass]', "actuator",
             "takes no controller"),
    # --- vehicle files named by the scenario
    vehicle("vehicle-bad-mass", "mass = 1918.0", "mass = -1918.0", "chassis.mass = -1918.0"),
    vehicle("vehicle-missing-mjcf", 'tire = "suv_225_65r17"', 'mjcf = "none.xml"\ntire = "suv_225_65r17"',
            "mjcf = 'none.xml'"),
    vehicle("vehicle-unknown-key", "mass = 1918.0", "masss = 1918.0", "chassis.masss"),
    vehicle("vehicle-bad-tire-name", 'tire = "suv_225_65r17"', 'tire = "slick_999"', "tire = 'slick_999'"),
    beside("vehicle-mjcf-not-a-model", CAR, "{tmp}/car/broken.xml: not a MuJoCo model",
           {"car/equinox.toml": edited(VEHICLE, 'tire = "suv_225_65r17"', 'mjcf = "broken.xml"\ntire = "suv_225_65r17"'),
            "car/broken.xml": "<mujoco>"}),
    scenario("vehicle-no-such-file", "[pass]", '[vehicle]\nname = "no_such_car"\n[pass]',
             "vehicle.name = 'no_such_car'"),
    # --- tire files named by the vehicle
    tire("tire-coefficient-type", "pdx1 = 1.10 ", 'pdx1 = "grippy"', "tire.longitudinal.pdx1 = 'grippy'"),
    tire("tire-coefficient-range", "pdx1 = 1.10 ", "pdx1 = -1.10 ", "tire.longitudinal.pdx1 = -1.1"),
    tire("tire-unknown-key", "pdx1 = 1.10 ", "pdx9 = 1.10 ", "tire.longitudinal.pdx9"),
    # --- actuator files named by actuator.params
    actuator("actuator-unknown-key", "torque_constant = 4.449e-2", "torque_constnt = 4.449e-2",
             "motor.torque_constnt"),
    actuator("actuator-negative-stiffness", "stiffness = 1.0e5", "stiffness = -1.0e5", "preload.stiffness"),
    Case("actuator-caliper-mismatch", RUN, ("{tmp}/s.toml: actuator.params = ['report_design']", "RL", "45 mm"),
         {"s.toml": SCENARIO + ELECTRIC.format(ctl="smc_tuned", act='"report_design"')}),
    # --- controller files named by actuator.controller_params
    controller("controller-wrong-kind", 'kind = "smc"', 'kind = "pid"', "kind = 'pid'"),
    controller("controller-bad-gain", "k = 200.0", "k = -200.0", "k = -200.0"),
    # --- ECU and sensor files
    ecu("ecu-bad-abs-mode", 'abs = "slip"', 'abs = "fuzzy"', "abs = 'fuzzy'"),
    ecu("ecu-threshold-range", "braking_threshold_bar = 1.0", "braking_threshold_bar = -1.0",
        "distribution.braking_threshold_bar = -1.0"),
    scenario("ecu-override-mode", "[pass]", '[ecu]\nabs = "fuzzy"\n[pass]', "ecu.abs = 'fuzzy'"),
    sensors("sensors-negative-noise", "noise_std = 0.05  #", "noise_std = -0.05  #", "wheel_speed.noise_std = -0.05"),
    scenario("sensors-override-range", "[pass]", "[sensors.pressure]\nquantum_bar = -1.0\n[pass]",
             "sensors.pressure.quantum_bar = -1.0"),
    # --- steering tables (CSV)
    steering("steer-nan", STEER.replace("1.0,10.0", "1.0,nan"), "line 3 = '1.0,nan'"),
    steering("steer-bad-header", STEER.replace("steer_deg", "angle"), "header = 'time_s,angle'"),
    steering("steer-time-not-increasing", STEER.replace("2.0,0.0", "0.5,0.0"), "line 4"),
    steering("steer-not-utf8", STEER.encode() + b"3.0,\xff\n", "not UTF-8"),
    steering("steer-three-columns", STEER.replace("1.0,10.0", "1.0,10.0,3"), "line 3 = '1.0,10.0,3'"),
    beside("steer-no-such-file", '\n[driver.steering]\nkind = "table"\nfile = "none.csv"\n',
           "{tmp}/s.toml: driver.steering.file = 'none.csv'", {}),
    # --- bench records (CSV) for actuator identify
    identify("bench-missing-column", without_column(BENCH, 1), "header", "'current_a'"),
    identify("bench-unknown-column", BENCH.replace("current_a", "current", 1), "header", "'current'"),
    identify("bench-not-numeric", BENCH.replace("0.005,", "0.00five,", 1), "line 3", "numbers"),
    identify("bench-nan", BENCH.replace("0.005,", "nan,", 1), "line 3", "finite"),
    identify("bench-not-utf8", BENCH.encode() + b"\xff\n", "not UTF-8"),
    identify("bench-full-fit-without-pressure", BENCH, "pressure_bar", "missing column", fit="full"),
    Case("bench-no-such-file", ("actuator", "identify", "--params", "high_fidelity", "--data", "{tmp}/none.csv",
                                "--fit", "motor"), ("--data '{tmp}/none.csv'", "no such file")),
    # --- command-line arguments
    Case("arg-unknown-actuator-kind", ("compare", "straight_brake_dry_100kmh", "--actuators", "ideal,warp"),
         ("--actuators 'ideal,warp'", "'warp'")),
    Case("arg-repeated-actuator-kind", ("compare", "straight_brake_dry_100kmh", "--actuators", "lag,lag"),
         ("--actuators 'lag,lag'", "repeated")),
    Case("arg-compare-sets-actuator", ("compare", "straight_brake_dry_100kmh", "--set", "actuator.kind=lag"),
         ("--set: actuator.kind = 'lag'",)),
    run("arg-set-without-equals", "--set", "duration", names=("--set: duration", "key.path=value")),
    run("arg-set-empty-key", "--set", "=5", names=("--set = '=5'", "key path")),
    run("arg-set-unknown-key", "--set", "initial.sped_kmh=50", names=("--set: initial.sped_kmh = 50", "unknown key")),
    run("arg-set-wrong-value", "--set", "duration=abc", names=("--set: duration = 'abc'",)),
    run("arg-set-huge-value", "--set", f'duration="{HUGE}"', names=("--set: duration = 'xxx", "10000002 characters")),
    run("arg-set-duration-beyond-memory", "--set", "duration=1e9", names=("--set: duration = 1000000000.0", "memory")),
    run("arg-set-pedal-above-max-pressure", "--set", "driver.brake.pressure_bar=1e6",
        names=("--set: driver.brake.pressure_bar = 1000000.0", "checks.max_pressure")),
    Case("arg-unknown-scenario", ("run", "no_such_scenario"), ("no_such_scenario: no such scenario",)),
    Case("arg-unknown-command", ("runn", "straight_brake_dry_100kmh"), ("invalid choice: 'runn'",)),
    Case("arg-replay-no-such-file", ("replay", "{tmp}/none.rrd"), ("{tmp}/none.rrd",)),
    step("arg-setpoint-negative", "--setpoint-bar", "-5", names=("--setpoint-bar", "'-5'")),
    step("arg-setpoint-nan", "--setpoint-bar", "nan", names=("--setpoint-bar", "'nan'")),
    step("arg-setpoint-inf", "--setpoint-bar", "inf", names=("--setpoint-bar", "'inf'")),
    step("arg-setpoint-beyond-actuator", "--setpoint-bar", "1e6",
         names=("--setpoint-bar 1e+06", "limits.max_pressure = 500 bar")),
    step("arg-duration-zero", "--duration", "0", names=("--duration", "'0'")),
    step("arg-step-duration-beyond-memory", "--duration", "1e9", names=("--duration 1e+09", "memory")),
    Case("arg-open-loop-duration-beyond-memory", ("actuator", "open-loop", "--params", "report_design", "--current",
                                                  "10", "--duration", "1e9"), ("--duration 1e+09", "memory")),
    Case("arg-missing-option", ("actuator", "step", "--params", "report_design", "--setpoint-bar", "10"),
         ("required: --controller",)),
    Case("arg-tune-setpoint-beyond-actuator", ("actuator", "tune", "--params", "report_design", "--method",
                                               "cohen-coon", "--setpoint-bar", "1e6"),
         ("--setpoint-bar 1e+06", "limits.max_pressure")),
    Case("arg-tune-setpoint-beyond-stroke", ("actuator", "tune", "--params", "report_design", "--method",
                                             "cohen-coon", "--setpoint-bar", "250"), ("--setpoint-bar 250", "stroke")),
    Case("arg-params-unreadable", ("actuator", "static", "--params", "{tmp}/locked/act.toml", "--pressure-bar", "60"),
         ("{tmp}/locked/act.toml", "permission denied"), {"locked/act.toml": ACTUATOR}, needs_permissions=True),
    Case("scenario-unreadable", ("run", "{tmp}/locked/s.toml", "--rrd", "{tmp}/out.rrd"),
         ("{tmp}/locked/s.toml", "permission denied"), {"locked/s.toml": SCENARIO}, needs_permissions=True),
    Case("bench-unreadable", ("actuator", "identify", "--params", "high_fidelity", "--data", "{tmp}/locked/b.csv",
                              "--fit", "motor"), ("{tmp}/locked/b.csv", "permission denied"),
         {"locked/b.csv": BENCH}, needs_permissions=True),
    Case("arg-no-such-params", ("actuator", "static", "--params", "{tmp}/none.toml", "--pressure-bar", "60"),
         ("{tmp}/none.toml: file not found",)),
    # --- output paths
    run("out-rrd-folder", "--rrd", "{tmp}/rec.rrd", names=("--rrd '{tmp}/rec.rrd'", "is a folder"),
        files={"rec.rrd/": ""}),
    run("out-rrd-under-file", "--rrd", "{tmp}/plain/run.rrd", names=("--rrd '{tmp}/plain/run.rrd'", "is a file"),
        files=PLAIN),
    run("out-rrd-suffix", "--rrd", "{tmp}/run.txt", names=("--rrd '{tmp}/run.txt'", ".rrd")),
    run("out-rrd-unwritable", "--rrd", "{tmp}/locked/run.rrd", names=("--rrd", "permission denied"), files=LOCKED,
        needs_permissions=True),
    *([run("out-rrd-on-proc", "--rrd", "/proc/none/run.rrd",  # a folder root may write, in which nothing can be made
           names=("--rrd '/proc/none/run.rrd'", "cannot write under '/proc'"))] if os.path.isdir("/proc") else []),
    step("out-csv-under-file", "--csv", "{tmp}/plain/sub/step.csv", names=("--csv '{tmp}/plain/sub/step.csv'",
                                                                          "is a file"), files=PLAIN),
    step("out-csv-unwritable", "--csv", "{tmp}/locked/sub/step.csv", names=("--csv", "permission denied"),
         files=LOCKED, needs_permissions=True),
    Case("out-open-loop-csv-folder", ("actuator", "open-loop", "--params", "report_design", "--current", "10",
                                      "--duration", "0.1", "--csv", "{tmp}/folder"),
         ("--csv '{tmp}/folder'", "is a folder"), {"folder/": ""}),
    Case("out-figures-file", ("actuator", "figures", "--out", "{tmp}/plain"), ("--out '{tmp}/plain'", "not a folder"),
         PLAIN),
    Case("out-figures-unwritable", ("actuator", "figures", "--out", "{tmp}/locked/figures"),
         ("--out", "permission denied"), LOCKED, needs_permissions=True),
    Case("out-rrd-dir-file", ("compare", "straight_brake_dry_100kmh", "--rrd-dir", "{tmp}/plain"),
         ("--rrd-dir '{tmp}/plain'", "not a folder"), PLAIN),
]

#: Cases also run as a separate process: no traceback reaches the terminal there either.
IN_A_PROCESS = ("scenario-not-utf8", "scenario-duration-beyond-memory", "arg-missing-option", "out-csv-under-file")


def _permissions_bite(tmp: Path) -> bool:
    """Whether this process is kept out of a folder of mode 000 (not so for root, which passes every
    permission check)."""
    probe = tmp / "probe"
    probe.mkdir(mode=0o000)
    try:
        return not os.access(probe, os.W_OK)
    finally:
        probe.rmdir()


def _prepare(case: Case, tmp: Path) -> tuple[list[str], list[str]]:
    """Write the case's files under ``tmp``; return its argv and the fragments its error must name."""
    if case.needs_permissions and not _permissions_bite(tmp):
        pytest.skip(f"euid {os.geteuid()} passes every permission check (root): a folder of mode 000 keeps it "
                    "out of nothing")
    for name, content in case.files.items():
        path = tmp / name
        if name.endswith("/"):
            path.mkdir(parents=True)
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content.replace("{tmp}", str(tmp)))
    if any(name.startswith("locked/") for name in case.files):
        (tmp / "locked").chmod(0o000)
    return [a.replace("{tmp}", str(tmp)) for a in case.argv], [n.replace("{tmp}", str(tmp)) for n in case.names]


def _listing(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def _check_line(err: str, names: list[str]) -> None:
    err = without_compile_notice(err)
    assert err.startswith("wheelbrake: error: "), err[:2000]
    assert err.count("\n") == 1 and err.endswith("\n"), err[:2000]
    assert "Traceback" not in err and "<missing>" not in err
    assert len(err) < 1000, f"{len(err)} characters"
    for name in names:
        assert name in err, f"{name!r} not in {err!r}"


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_malformed_input_is_refused_before_the_run(case, tmp_path, monkeypatch, capsys):
    tmp = tmp_path.resolve()
    argv, names = _prepare(case, tmp)
    monkeypatch.chdir(tmp)
    before = _listing(tmp)
    assert main(argv) == 2
    out, err = capsys.readouterr()
    _check_line(err, names)
    assert out == ""
    assert _listing(tmp) == before  # no output, no temporary file, no MUJOCO_LOG.TXT


@pytest.fixture(scope="module")
def processes(tmp_path_factory):
    """The IN_A_PROCESS cases, all started at once, each in a process of its own from its own folder:
    id -> (exit status, stdout, stderr, the fragments its error must name, the folder's listing before
    and after)."""
    started = {}
    for case in (c for c in CASES if c.id in IN_A_PROCESS):
        tmp = tmp_path_factory.mktemp(case.id).resolve()
        argv, names = _prepare(case, tmp)
        before = _listing(tmp)
        process = subprocess.Popen([sys.executable, "-m", "wheelbrake.cli.main", *argv], cwd=tmp, text=True,
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        started[case.id] = (process, names, tmp, before)
    done = {}
    for key, (process, names, tmp, before) in started.items():
        out, err = process.communicate(timeout=120)
        done[key] = (process.returncode, out, err, names, before, _listing(tmp))
    return done


@pytest.mark.parametrize("case_id", IN_A_PROCESS)
def test_malformed_input_through_the_console_script(processes, case_id):
    status, out, err, names, before, after = processes[case_id]
    assert status == 2, err[-2000:]
    _check_line(err, names)
    assert out == "" and after == before


def test_the_corpus_is_whole():
    """Ids are unique and every group the corpus stands for is there."""
    ids = [c.id for c in CASES]
    assert len(set(ids)) == len(ids) and len(ids) >= 60
    for group in ("scenario", "vehicle", "tire", "actuator", "controller", "ecu", "sensors", "steer", "bench",
                  "arg", "out"):
        assert any(i.startswith(group + "-") for i in ids), group
    assert set(IN_A_PROCESS) <= set(ids)
