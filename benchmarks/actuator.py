"""Speed of the actuator fast path: 4 corners x 10 s on a 1 ms step (prints JSON).

Real-time factor = simulated time / wall time; per-step cost in microseconds includes the Python
call into the numba kernel. The kernel is compiled (or loaded from cache) before timing.
"""

from __future__ import annotations

import json
import time

import numpy as np

from wheelbrake.actuator_params import load_actuator_params
from wheelbrake.plant import PlantBank

CORNERS = 4
DURATION_S = 10.0
DT_S = 1e-3
REPEATS = 3


def main() -> None:
    params = load_actuator_params("report_design")
    bank = PlantBank(params, n_corners=CORNERS)
    steps = int(round(DURATION_S / DT_S))
    # a current pattern that keeps all branches busy: rises, holds, releases, per corner offset
    t = np.arange(steps) * DT_S
    phase = np.arange(CORNERS) * 0.25
    commands = 6.0 * np.sign(np.sin(2.0 * np.pi * 0.5 * (t[:, None] + phase[None, :]))) + 2.0
    commands = np.ascontiguousarray(commands)
    bank.step(commands[0], DT_S)  # compile / load the kernel
    best = np.inf
    for _ in range(REPEATS):
        bank.reset()
        start = time.perf_counter()
        for k in range(steps):
            bank.step(commands[k], DT_S)
        best = min(best, time.perf_counter() - start)
    print(json.dumps({
        "corners": CORNERS,
        "simulated_s": DURATION_S,
        "dt_s": DT_S,
        "wall_s": best,
        "real_time_factor": DURATION_S / best,
        "per_step_us": best / steps * 1e6,
    }, indent=2))


if __name__ == "__main__":
    main()
