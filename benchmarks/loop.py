"""Speed and memory of the closed loop against a bare mj_step loop of the same model, as JSON, in one process.

The maneuver: the FMVSS 126 sine with dwell at 80 km/h (ESC working) for 10 s of simulated time,
recording off (signals still buffered), once per actuator kind: ``eccentric`` under sliding-mode
control (the headline figure, ``ratio``) and ``ideal``, ``lag``, ``valve``, ``ball-screw`` with
their presets (``ratio_per_kind``); ``ratio_path_follower``: the eccentric car steered by the
pure-pursuit path follower through ``PATH_MANEUVER``'s lane change for as long. Two bare loops step
the scenario's MuJoCo model in the same process from the same initial state: ``bare``: plain
mj_step, no tire forces (the car falls freely, which costs MuJoCo the same); ``bare_braked``:
mj_step with the brakes' dry friction (dof_frictionloss) active on the four spin joints and the tire
forces of the initial state held (the car stays up), which adds MuJoCo's constraint solve: MuJoCo's
own share of the loop; ``bare_untimed``: ``bare`` with MuJoCo's profiler off, as the loop steps
(vehicle.model.untimed), ``ratio_to_untimed_mj_step`` the loop against it. Each wall time is the
best of ``--repeat`` rounds, the loops interleaved in every round so that a change in machine load
hits all alike.
``parts_us_per_step[kind]`` splits one run by component (each part's function wrapped with a timer,
~0.2 us a call charged to the part): ``setup`` (vehicle.evaluation.simulation.build_parts),
``scoring`` (metrics, verdicts, events), and the loop's parts: the steps run in Python (the car's
and the bank's step), the compiled stretches between Python events (with the ECU ticks they
take), the compiled ECU ticks called from Python (sensors and ECU in one kernel call,
``ecu_tick``), and ``loop_python`` the rest of the loop (its own Python, the checks, the series);
``parts_calls`` each part's calls and us a call; ``..._reference_ecu`` the eccentric run with the
Python reference ECU and sensors (``run(..., compiled_ecu=False)``);
``compiled_kernels_us_per_call`` the sensors' and the ECU's kernels called one at a time from
Python (dispatch included) in the state the maneuver ends in, and ``ecu_tick_us_in_compiled_loop``
the tick's cost where a compiled stretch takes it (no dispatch).
``recording``: the share of a recorded run's wall time spent beyond the unrecorded run's, two ways:
``overhead_fraction`` = write / (run + write), the .rrd written after the run
(vehicle.recording.rrd.write_recording, ``wall_s``: best of ``--repeat``), and
``overhead_fraction_alongside`` = (recorded - run) / recorded, the .rrd written while it runs
(vehicle.recording.alongside.run_recorded, as ``wheelbrake run`` does;
``alongside_wall_s``: the whole recorded run, best of the interleaved rounds); ``long_run``: the
same alongside figure for a run of ``MEMORY_LONG_S`` s, and from the two runs the recording's extra
wall time split into a part per run (``fixed_ms_per_run``: layout, styles, the car's drawing, the
last window, the file's footer) and a part per simulated second (``ms_per_simulated_s``). ``memory``: the peak
resident set growth (ru_maxrss) from the maneuver to a run of ``MEMORY_LONG_S`` s recorded
alongside, per simulated second, and the same for traced allocations (tracemalloc, Python and numpy
only).
Usage: ``python benchmarks/loop.py [--repeat 5] [--profile]``.
"""

from __future__ import annotations

import argparse
import cProfile
import functools
import json
import math
import pstats
import resource
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import mujoco
import numpy as np
from numba import njit

from stability.compiled.step import ecu_step
from stability.supervisor import Supervisor
from vehicle.evaluation import simulation
from vehicle.evaluation.scenario import load_scenario
from vehicle.evaluation.simulation import _actuator_bank, build_parts, run
from vehicle.loop import closed_loop
from vehicle.loop.compiled_sensors import sample_sensors
from vehicle.loop.ecu_tick import TickArrays, ecu_tick
from vehicle.loop.sensors import Sensors
from vehicle.model.physics import VehiclePhysics
from vehicle.model.untimed import untimed
from vehicle.model.vehicle_params import load_vehicle
from vehicle.recording.alongside import run_recorded
from vehicle.recording.rrd import write_recording

#: The maneuver's actuator per kind: the eccentric unit under sliding-mode control, the others their presets.
KINDS = {
    "eccentric": ["actuator.kind=eccentric", "actuator.controller=smc",
                  'actuator.params=["report_design", "report_design_rear"]'],
    **{kind: [f"actuator.kind={kind}", 'actuator.params=["default"]', "actuator.controller=default",
              "actuator.controller_params=default"] for kind in ("ideal", "lag", "valve", "ball-screw")},
}
MEMORY_LONG_S = 60.0  # s; the long run of the memory figure
PATH_MANEUVER = "lane_change_80kmh"  # the path follower's scenario: the same car at the same speed
#: Brake torque (N m) on each wheel in the braked bare loop: a moderate stop's front-axle torque (estimate).
BRAKED_TORQUE_NM = 1000.0


def bare_loops(scenario, steps: int) -> dict[str, object]:
    """The two bare loops (module docstring) on the scenario's car, each a callable running ``steps`` steps."""
    physics = VehiclePhysics(load_vehicle(scenario.vehicle.name), scenario.road, dt=scenario.rates.physics_dt)
    model, data = physics.model, physics.data
    spin = [model.joint(f"{corner}_spin").dofadr[0] for corner in ("FL", "FR", "RL", "RR")]
    speed = scenario.initial.speed

    def bare() -> None:
        physics.reset(speed_mps=speed)
        data.xfrc_applied[:] = 0.0
        for _ in range(steps):
            mujoco.mj_step(model, data)

    def bare_braked() -> None:
        physics.reset(speed_mps=speed)  # leaves the initial state's tire forces in xfrc_applied
        model.dof_frictionloss[spin] = BRAKED_TORQUE_NM
        for _ in range(steps):
            mujoco.mj_step(model, data)

    def bare_untimed() -> None:
        with untimed():
            bare()

    return {"bare": bare, "bare_braked": bare_braked, "bare_untimed": bare_untimed}


def in_loop_us_per_step(scenario, steps: int, *, compiled_ecu: bool = True
                        ) -> tuple[dict[str, float], dict[str, object]]:
    """Where one run's time goes (us per physics step; module docstring), from one run with each
    part's function wrapped with a timer; also each part's calls and us a call."""
    probe = _actuator_bank(scenario)
    loop_targets = {
        "vehicle_physics": (VehiclePhysics, "step"),
        "actuator_bank": (type(probe), "step"),
    }
    if compiled_ecu:
        loop_targets["ecu_tick"] = (closed_loop, "ecu_tick")
    else:
        loop_targets["sensors"] = (Sensors, "sample")
        loop_targets["ecu"] = (Supervisor, "step")
    loop_targets["compiled_stretches"] = (closed_loop, "held_steps")  # bank, brake gain, car and rows between events
    targets = {"setup": (simulation, "build_parts"), "loop": (simulation, "run_loop"),
               "scoring": (simulation, "_finish"), **loop_targets}
    spent = dict.fromkeys(targets, 0.0)
    calls = dict.fromkeys(targets, 0)
    originals = {}

    def timed(name, method):
        def wrapper(*args, **kwargs):
            start = time.perf_counter()
            out = method(*args, **kwargs)
            spent[name] += time.perf_counter() - start
            calls[name] += 1
            return out
        return wrapper

    for name, (owner, attribute) in targets.items():
        originals[name] = getattr(owner, attribute)
        setattr(owner, attribute, timed(name, originals[name]))
    try:
        start = time.perf_counter()
        run(scenario, compiled_ecu=compiled_ecu)
        wall = time.perf_counter() - start
    finally:
        for name, (owner, attribute) in targets.items():
            setattr(owner, attribute, originals[name])
    parts = {name: 1e6 * spent[name] / steps for name in ("setup", "scoring", *loop_targets)}
    parts["loop_python"] = 1e6 * (spent["loop"] - sum(spent[name] for name in loop_targets)) / steps
    parts["rest"] = 1e6 * (wall - spent["setup"] - spent["loop"] - spent["scoring"]) / steps
    per_call = {name: 1e6 * spent[name] / calls[name] for name in spent if calls[name]}
    return parts, {"calls": calls, "us_per_call": per_call}


def kernel_us_per_call(scenario, calls: int = 20000) -> dict[str, float]:
    """The compiled sensors' and ECU's kernels (vehicle.loop.compiled_sensors.sample_sensors,
    stability.compiled.step.ecu_step) called one after the other from Python, each timed alone
    (us a call, its dispatch included), from the state the maneuver ends in (the noise keeps the
    readings moving)."""
    parts = build_parts(scenario)
    closed_loop.run_loop(parts)
    sensors, ecu = parts.sensors, parts.supervisor.kernel_arguments()
    car, pressure, fault = parts.physics.kernel_arrays().state, parts.bank.pressure_pa, parts.bank.fault
    arguments, measured, draws = sensors.kernel_arguments(), sensors.measured, sensors.draws_per_sample
    dt = parts.dt * parts.ecu_every
    first = parts.n_steps // parts.ecu_every + 1  # on from the run's last tick: the sensors sample
    clock = time.perf_counter
    spent = {"sensors": 0.0, "ecu": 0.0}
    for k in range(first, first + calls):
        start = clock()
        low = sample_sensors(k * dt, 0.0, arguments, car, pressure, fault, draws)
        middle = clock()
        ecu_step(0.0, measured, ecu)
        spent["sensors"] += middle - start
        spent["ecu"] += clock() - middle
        if low:
            sensors.refill()
    return {name: 1e6 * t / calls for name, t in spent.items()}


@njit(cache=True)
def _ticks(first, count, dt, tick):
    """ECU ticks ``first`` .. ``first + count`` back to back in one kernel; returns the ticks done
    (fewer where the noise needs a refill)."""
    for k in range(first, first + count):
        if ecu_tick(k * dt, 0.0, 0.0, tick):
            return k + 1 - first
    return count


def tick_us_in_compiled_loop(scenario, ticks: int = 2000, rounds: int = 10) -> float:
    """us a compiled ECU tick costs inside a kernel (as in a compiled stretch), from the state the
    maneuver ends in: the best of ``rounds`` rounds of ``ticks`` ticks."""
    parts = build_parts(scenario)
    closed_loop.run_loop(parts)
    sensors = parts.sensors
    tick = tuple(TickArrays(sensors.kernel_arguments(), parts.supervisor.kernel_arguments(),
                            parts.physics.kernel_arrays().state, parts.bank.pressure_pa, parts.bank.fault, np.zeros(4),
                            sensors.draws_per_sample))
    dt = parts.dt * parts.ecu_every
    first = parts.n_steps // parts.ecu_every + 1  # on from the run's last tick: the sensors sample
    _ticks(first, 1, dt, tick)
    first += 1
    best = math.inf
    for _ in range(rounds):
        done = 0
        start = time.perf_counter()
        while done < ticks:
            done += _ticks(first + done, ticks - done, dt, tick)
            sensors.refill()
        best = min(best, time.perf_counter() - start)
        first += ticks
    return 1e6 * best / ticks


def best_walls(loops: dict[str, object], repeat: int) -> dict[str, float]:
    """Best wall time (s) of each loop over ``repeat`` interleaved rounds."""
    best = dict.fromkeys(loops, math.inf)
    for _ in range(repeat):
        for name, loop in loops.items():
            start = time.perf_counter()
            loop()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


def recording_walls(result, repeat: int) -> float:
    """Best wall time (s) of writing ``result``'s .rrd recording over ``repeat`` rounds."""
    best = math.inf
    with tempfile.TemporaryDirectory() as folder:
        for i in range(repeat):
            start = time.perf_counter()
            write_recording(result, Path(folder) / f"{i}.rrd")
            best = min(best, time.perf_counter() - start)
    return best


def long_run_recording(overrides: list[str], repeat: int) -> dict[str, float]:
    """Best wall times (s) of a sine-steer run of ``MEMORY_LONG_S`` s unrecorded and recorded
    alongside (interleaved rounds), and the recording's share of the latter."""
    scenario = load_scenario("sine_steer_80kmh", [*overrides, f"duration={MEMORY_LONG_S}"])
    with tempfile.TemporaryDirectory() as folder:
        wall = best_walls({"run": functools.partial(run, scenario),
                           "recorded": functools.partial(run_recorded, scenario, Path(folder) / "long.rrd")}, repeat)
    return {"simulated_s": MEMORY_LONG_S, "run_wall_s": wall["run"], "alongside_wall_s": wall["recorded"],
            "overhead_fraction_alongside": (wall["recorded"] - wall["run"]) / wall["recorded"]}


def memory_per_simulated_s(overrides: list[str], short_s: float) -> dict[str, float]:
    """Peak memory growth per simulated second from a run of ``short_s`` s (whose peak the process
    has reached already) to one of ``MEMORY_LONG_S`` s, each recorded: the resident set's high-water
    mark (ru_maxrss) and traced allocations (tracemalloc, Python and numpy only); MB per s."""
    def recorded_run(duration_s: float) -> None:
        with tempfile.TemporaryDirectory() as folder:
            run_recorded(load_scenario("sine_steer_80kmh", [*overrides, f"duration={duration_s}"]),
                         Path(folder) / "run.rrd")

    recorded_run(short_s)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB
    recorded_run(MEMORY_LONG_S)
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    traced = {}
    for duration_s in (short_s, MEMORY_LONG_S):
        tracemalloc.start()
        recorded_run(duration_s)
        traced[duration_s] = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    extra_s = MEMORY_LONG_S - short_s
    return {"peak_rss_mb_per_simulated_s": (after - before) / 1024 / extra_s,
            "traced_peak_mb_per_simulated_s": (traced[MEMORY_LONG_S] - traced[short_s]) / 2**20 / extra_s,
            "peak_rss_mb": after / 1024, "long_run_s": MEMORY_LONG_S}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="interleaved rounds per figure (best taken)")
    parser.add_argument("--profile", action="store_true", help="print the loop's top functions to stderr")
    args = parser.parse_args(argv)
    scenarios = {kind: load_scenario("sine_steer_80kmh", ["duration=10", *overrides])
                 for kind, overrides in KINDS.items()}
    scenario = scenarios["eccentric"]
    steps = int(round(scenario.duration / scenario.rates.physics_dt))
    path_scenario = load_scenario(PATH_MANEUVER, [f"duration={scenario.duration}", *KINDS["eccentric"]])
    result = run(scenario)  # warm-up: numba caches, imports
    run(path_scenario)
    for kind_scenario in scenarios.values():
        run(kind_scenario)
    run(scenario, compiled_ecu=False)
    folder = tempfile.TemporaryDirectory()
    recorded = Path(folder.name) / "run.rrd"
    run_recorded(scenario, recorded)  # warm-up: the recording's imports
    loops = {**{kind: functools.partial(run, sc) for kind, sc in scenarios.items()},
             "recorded_alongside": functools.partial(run_recorded, scenario, recorded),
             "loop_reference_ecu": lambda: run(scenario, compiled_ecu=False),
             "path_follower": functools.partial(run, path_scenario), **bare_loops(scenario, steps)}
    wall = best_walls(loops, args.repeat)
    folder.cleanup()
    if args.profile:
        profiler = cProfile.Profile()
        profiler.runcall(run, scenario)
        pstats.Stats(profiler, stream=sys.stderr).sort_stats("tottime").print_stats(25)
    parts = {kind: in_loop_us_per_step(sc, steps) for kind, sc in scenarios.items()}
    reference = in_loop_us_per_step(scenario, steps, compiled_ecu=False)
    recording = recording_walls(result, args.repeat)
    memory = memory_per_simulated_s(KINDS["eccentric"], scenario.duration)  # before the long runs: their peak
    long_run = long_run_recording(KINDS["eccentric"], args.repeat)
    extra_s = {"short": wall["recorded_alongside"] - wall["eccentric"],
               "long": long_run["alongside_wall_s"] - long_run["run_wall_s"]}
    per_simulated_s = (extra_s["long"] - extra_s["short"]) / (MEMORY_LONG_S - scenario.duration)
    payload = {
        "maneuver": "sine_steer_80kmh, 10 s, recording off; eccentric + smc x 4 unless named",
        "steps": steps,
        "simulated_s": float(result.series["time_s"][-1]),
        "loop_wall_s": wall["eccentric"],
        "bare_mj_step_wall_s": wall["bare"],
        "bare_mj_step_braked_wall_s": wall["bare_braked"],
        "loop_per_step_us": 1e6 * wall["eccentric"] / steps,
        "bare_per_step_us": 1e6 * wall["bare"] / steps,
        "bare_braked_per_step_us": 1e6 * wall["bare_braked"] / steps,
        "ratio": wall["eccentric"] / wall["bare"],
        "ratio_per_kind": {kind: wall[kind] / wall["bare"] for kind in KINDS},
        "ratio_reference_ecu": wall["loop_reference_ecu"] / wall["bare"],
        "ratio_path_follower": wall["path_follower"] / wall["bare"],
        "ratio_to_mj_step_with_brake_frictionloss": wall["eccentric"] / wall["bare_braked"],
        "bare_untimed_per_step_us": 1e6 * wall["bare_untimed"] / steps,
        "ratio_to_untimed_mj_step": wall["eccentric"] / wall["bare_untimed"],
        "parts_us_per_step": {kind: part[0] for kind, part in parts.items()},
        "parts_calls": {kind: part[1] for kind, part in parts.items()},
        "parts_us_per_step_reference_ecu": reference[0],
        "parts_calls_reference_ecu": reference[1],
        "compiled_kernels_us_per_call": kernel_us_per_call(scenario),
        "ecu_tick_us_in_compiled_loop": tick_us_in_compiled_loop(scenario),
        "recording": {"wall_s": recording, "run_wall_s": wall["eccentric"],
                      "overhead_fraction": recording / (recording + wall["eccentric"]),
                      "alongside_wall_s": wall["recorded_alongside"],
                      "overhead_fraction_alongside": extra_s["short"] / wall["recorded_alongside"],
                      "long_run": long_run,
                      "fixed_ms_per_run": 1e3 * (extra_s["short"] - per_simulated_s * scenario.duration),
                      "ms_per_simulated_s": 1e3 * per_simulated_s},
        "memory": memory,
        "target_ratio": 2.5,
        "target_recording_overhead_fraction": 0.1,
    }
    json.dump(payload, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
