"""vehicle.evaluation.lowpass against scipy.signal, bit for bit: the Butterworth design and the
forward-backward filter, and the FMVSS 126 path running without scipy.signal."""

import subprocess
import sys

import numpy as np
import pytest
from scipy import signal

from vehicle.evaluation.lowpass import butterworth_sos, sosfiltfilt

ORDERS = range(1, 9)
# (cutoff Hz, sample rate Hz): the shipped FMVSS 126 filters (6 and 10 Hz at 1000 Hz) and others
# from near 0 to near Nyquist
FILTERS = [(6.0, 1000.0), (10.0, 1000.0), (0.05, 1000.0), (249.0, 500.0), (20.0, 500.0), (1.5, 100.0),
           (12.0, 100.0), (45.0, 100.0), (49.9, 100.0), (6.0, 200.0), (33.3, 200.0), (99.0, 200.0), (7.0, 44100.0)]


def default_padlen(sos: np.ndarray) -> int:
    return 3 * (2 * len(sos) + 1 - min((sos[:, 2] == 0).sum(), (sos[:, 5] == 0).sum()))


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize(("cutoff_hz", "sample_rate_hz"), FILTERS)
def test_the_design_is_scipys_bit_for_bit(order, cutoff_hz, sample_rate_hz):
    ours = butterworth_sos(order, cutoff_hz, sample_rate_hz)
    assert same_bits(ours, signal.butter(order, cutoff_hz, fs=sample_rate_hz, output="sos"))
    assert ours.shape == ((order + 1) // 2, 6)


def test_integer_and_numpy_arguments_design_the_same_filter():
    sos = signal.butter(4, 6, fs=1000, output="sos")
    assert same_bits(butterworth_sos(4, 6, 1000), sos)
    assert same_bits(butterworth_sos(np.int64(4), np.float64(6.0), np.float32(1000.0)), sos)


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize(("cutoff_hz", "sample_rate_hz"), [(6.0, 1000.0), (10.0, 1000.0), (20.0, 100.0),
                                                           (60.0, 200.0), (100.0, 500.0)])
def test_the_forward_backward_filter_is_scipys_bit_for_bit(order, cutoff_hz, sample_rate_hz):
    sos = signal.butter(order, cutoff_hz, fs=sample_rate_hz, output="sos")
    rng = np.random.default_rng(order)
    edge = default_padlen(sos)
    # just past the padding length, a little more, and longer runs; noise and a drifting offset
    for n in (edge + 1, edge + 2, edge + 5, 2 * edge, 257, 10_000):
        for x in (rng.standard_normal(n), 1e3 * np.cumsum(rng.standard_normal(n)) - 40.0):
            assert same_bits(sosfiltfilt(sos, x), signal.sosfiltfilt(sos, x)), n


@pytest.mark.parametrize("order", [1, 5, 6])
def test_a_600_s_record_at_1_khz_filters_to_scipys_bits(order):
    x = np.random.default_rng(600).standard_normal(600_000).cumsum()
    sos = butterworth_sos(order, 6.0, 1000.0)
    out = sosfiltfilt(sos, x)
    assert same_bits(out, signal.sosfiltfilt(sos, x))
    assert out.shape == x.shape


def test_the_input_and_the_sections_are_left_as_they_were():
    sos = butterworth_sos(6, 10.0, 1000.0)
    sos.flags.writeable = False
    x = np.random.default_rng(3).standard_normal(500)
    before = x.copy()
    sosfiltfilt(sos, x)
    assert same_bits(x, before)


def test_a_non_contiguous_input_filters_like_its_copy():
    x = np.random.default_rng(4).standard_normal(2000)[::2]
    sos = butterworth_sos(3, 20.0, 1000.0)
    assert same_bits(sosfiltfilt(sos, x), signal.sosfiltfilt(sos, np.ascontiguousarray(x)))


@pytest.mark.parametrize(("order", "cutoff_hz", "sample_rate_hz", "message"), [
    (0, 6.0, 1000.0, "at least 1"),
    (-2, 6.0, 1000.0, "at least 1"),
    (2.5, 6.0, 1000.0, "integer"),
    (True, 6.0, 1000.0, "integer"),
    (4, 0.0, 1000.0, "Nyquist"),
    (4, -6.0, 1000.0, "Nyquist"),
    (4, 500.0, 1000.0, "Nyquist"),
    (4, 700.0, 1000.0, "Nyquist"),
    (4, float("nan"), 1000.0, "Nyquist"),
    (4, 6.0, 0.0, "sample rate"),
    (4, 6.0, -1000.0, "sample rate"),
    (4, 6.0, float("inf"), "sample rate"),
    (4, [6.0, 10.0], 1000.0, "single cutoff"),
])
def test_a_filter_that_is_not_a_digital_low_pass_is_refused(order, cutoff_hz, sample_rate_hz, message):
    with pytest.raises(ValueError, match=message):
        butterworth_sos(order, cutoff_hz, sample_rate_hz)


def test_signals_and_sections_it_cannot_filter_are_refused():
    sos = butterworth_sos(2, 6.0, 1000.0)
    edge = default_padlen(sos)
    with pytest.raises(ValueError, match=f"greater than padlen, which is {edge}"):
        sosfiltfilt(sos, np.zeros(edge))
    with pytest.raises(ValueError, match=f"greater than padlen, which is {edge}"):
        signal.sosfiltfilt(sos, np.zeros(edge))  # where scipy draws the line too
    sosfiltfilt(sos, np.zeros(edge + 1))
    with pytest.raises(ValueError, match="1-D float64"):
        sosfiltfilt(sos, np.zeros((2, 100)))
    with pytest.raises(ValueError, match="1-D float64"):
        sosfiltfilt(sos, np.zeros(100, dtype=np.float32))
    with pytest.raises(ValueError, match="shape"):
        sosfiltfilt(sos[:, :5], np.zeros(100))
    unnormalised = sos.copy()
    unnormalised[0, 3] = 2.0
    with pytest.raises(ValueError, match="all ones"):
        sosfiltfilt(unnormalised, np.zeros(100))


def test_a_sine_with_dwell_run_is_scored_without_scipy_signal():
    code = ("import sys, wheelbrake as wb\n"
            "result = wb.simulate('sine_steer_80kmh')\n"
            "assert any(k.startswith('fmvss126_') for k in result.metrics), sorted(result.metrics)\n"
            "print(sorted(m for m in sys.modules if m.startswith('scipy.signal')))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
