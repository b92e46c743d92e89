"""Memory of a run: the loop keeps each recorded signal once (the series are the signal buffer's own
arrays), so what a run holds grows by the series' own bytes per simulated second and no more."""

import tracemalloc

from vehicle.evaluation.scenario import load_scenario
from vehicle.evaluation.simulation import run


def _peak_and_series_bytes(duration_s):
    """(peak traced bytes of one run, bytes of its distinct series arrays)."""
    scenario = load_scenario("sine_steer_80kmh", [f"duration={duration_s}"])
    run(load_scenario("sine_steer_80kmh", ["duration=0.1"]))  # kernels and imports loaded outside the trace
    tracemalloc.start()
    try:
        result = run(scenario)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    return peak, sum(a.nbytes for a in result.series.values() if a.flags.c_contiguous)  # x_m & co. are views


def test_a_run_holds_its_series_once():
    """From 1 s to 3 s of simulated time the run's peak grows by at most 1.2 times the series'
    growth (a copy of the rows, as the series once were, would make it 2)."""
    short_peak, short_series = _peak_and_series_bytes(1.0)
    long_peak, long_series = _peak_and_series_bytes(3.0)
    assert long_series - short_series > 2e6  # about 1.0 MB per simulated second
    assert long_peak - short_peak < 1.2 * (long_series - short_series)


def test_a_600_s_run_fits_in_1_gb():
    """The series of the sine-steer maneuver take at most 1.1 MB per simulated second (at 1 kHz,
    the scene's poses at 100 Hz): 660 MB in 600 s, which leaves the imports, kernels and a
    recording ~340 MB below 1 GB (benchmarks/long_run.py measures the whole process: 924 MB)."""
    _, short_series = _peak_and_series_bytes(1.0)
    _, long_series = _peak_and_series_bytes(3.0)
    assert (long_series - short_series) / 2.0 < 1.1e6
