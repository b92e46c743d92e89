"""Digital Butterworth low-pass design and forward-backward filtering, without scipy.

:func:`butterworth_sos` gives the same second-order sections as
``scipy.signal.butter(order, cutoff_hz, fs=sample_rate_hz, output="sos")`` and :func:`sosfiltfilt`
the same output as ``scipy.signal.sosfiltfilt(sos, x)`` (odd padding, default pad length) for a 1-D
float64 ``x``, bit for bit: each repeats scipy 1.17's sequence of numpy operations (butter ->
iirfilter -> buttap, lp2lp_zpk, bilinear_zpk, zpk2sos with nearest pairing; sosfilt_zi ->
lfilter_zi; the _sosfilt recursion, compiled here by numba). Importing scipy.signal costs ~60 MB and
~0.6 s, this module nothing beyond numpy and numba. tests/vehicle/evaluation/test_lowpass.py holds
both to scipy's bits.
"""

from __future__ import annotations

import operator

import numpy as np
from numba import njit


def butterworth_sos(order: int, cutoff_hz: float, sample_rate_hz: float) -> np.ndarray:
    """Second-order sections (n_sections, 6) of an ``order``-pole digital Butterworth low-pass with
    its -3 dB point at ``cutoff_hz`` (Hz) for samples taken at ``sample_rate_hz`` (Hz).

    ValueError unless ``order`` is an integer >= 1 and 0 < cutoff_hz < sample_rate_hz / 2.
    """
    try:
        if isinstance(order, bool):
            raise TypeError
        order = operator.index(order)
    except TypeError:
        raise ValueError(f"the filter order must be an integer, not {order!r}") from None
    if order < 1:
        raise ValueError(f"the filter order must be at least 1, not {order}")
    fs = float(sample_rate_hz)
    if not (np.isfinite(fs) and fs > 0.0):
        raise ValueError(f"the sample rate must be a positive number of Hz, not {sample_rate_hz!r}")
    wn = np.asarray(cutoff_hz, dtype=np.float64)
    if wn.ndim != 0:
        raise ValueError("a low-pass takes a single cutoff frequency")
    wn = wn / (fs / 2)
    if not 0.0 < wn < 1.0:
        raise ValueError(f"the cutoff must lie between 0 and the Nyquist frequency {fs / 2:g} Hz, not {cutoff_hz!r} Hz")

    # buttap: the analog prototype's poles on the unit circle (no zeros, gain 1)
    m = np.arange(-order + 1, order, 2, dtype=np.float64)
    p = -np.exp(1j * np.pi * m / (2 * order))
    k = 1.0
    # iirfilter: pre-warp for the bilinear transform at fs = 2 (half-cycles a sample)
    fs = 2.0
    warped = 2 * fs * np.tan(np.pi * wn / fs)
    # lp2lp_zpk
    wo = float(warped)
    p = wo * p
    k = k * wo**order
    # bilinear_zpk: the zeros at infinity move to z = -1
    fs2 = 2.0 * fs
    z = np.empty(0)
    p_z = (fs2 + p) / (fs2 - p)
    z_z = np.concatenate(((fs2 + z) / (fs2 - z), -np.ones(order)))
    k_z = k * np.real(np.prod(fs2 - z) / np.prod(fs2 - p))
    return _zpk2sos_nearest(z_z, p_z, k_z)


def sosfiltfilt(sos: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``x`` (n,), float64, filtered forward then backward by the sections ``sos`` (n_sections, 6)
    from an odd extension of 3 x (2 n_sections + 1 - first-order sections) samples at each end,
    each pass started at its first sample's step-response steady state. Returns (n,).

    ValueError when ``sos`` is not (n_sections, 6) with sos[:, 3] == 1, or ``x`` is not 1-D float64
    and longer than the extension.
    """
    sos = np.asarray(sos)
    if sos.ndim != 2 or sos.shape[1] != 6 or sos.dtype != np.float64:
        raise ValueError(f"sos must be float64 of shape (n_sections, 6), not {sos.dtype} {sos.shape}")
    if not np.all(sos[:, 3] == 1):
        raise ValueError("sos[:, 3] should be all ones")
    x = np.asarray(x)
    if x.ndim != 1 or x.dtype != np.float64:
        raise ValueError(f"x must be a 1-D float64 array, not {x.dtype} of shape {x.shape}")
    n_sections = sos.shape[0]
    ntaps = 2 * n_sections + 1
    ntaps -= min((sos[:, 2] == 0).sum(), (sos[:, 5] == 0).sum())
    edge = ntaps * 3
    if x.shape[0] <= edge:
        raise ValueError(f"The length of the input vector x must be greater than padlen, which is {edge}.")

    # _arraytools.odd_ext
    ext = np.concatenate((2 * x[0:1] - x[edge:0:-1], x, 2 * x[-1:] - x[-2 : -(edge + 2) : -1]))
    zi = _sosfilt_zi(sos)
    coefficients = np.ascontiguousarray(sos).copy()  # writeable and contiguous: one compiled signature
    _sosfilt_inplace(coefficients, ext, zi * ext[0:1], False)
    _sosfilt_inplace(coefficients, ext, zi * ext[-1:], True)
    return ext[edge:-edge]


@njit(cache=True)
def _sosfilt_inplace(sos, x, zi, backward):
    """scipy's _sosfilt recursion (transposed direct form II, section after section) over ``x`` (n,)
    in place, last sample first when ``backward``; ``zi`` (n_sections, 2) is the state, updated."""
    n_samples = x.shape[0]
    n_sections = sos.shape[0]
    for j in range(n_samples):
        n = n_samples - 1 - j if backward else j
        x_cur = x[n]
        for s in range(n_sections):
            x_new = sos[s, 0] * x_cur + zi[s, 0]
            zi[s, 0] = sos[s, 1] * x_cur - sos[s, 4] * x_new + zi[s, 1]
            zi[s, 1] = sos[s, 2] * x_cur - sos[s, 5] * x_new
            x_cur = x_new
        x[n] = x_cur


def _sosfilt_zi(sos: np.ndarray) -> np.ndarray:
    """scipy's sosfilt_zi: each section's state (n_sections, 2) at the cascade's unit-step steady state."""
    zi = np.empty((sos.shape[0], 2), dtype=sos.dtype)
    scale = 1.0
    for section in range(sos.shape[0]):
        b = sos[section, :3]
        a = sos[section, 3:]
        zi[section, ...] = scale * _lfilter_zi(b, a)
        scale *= np.sum(b) / np.sum(a)
    return zi


def _lfilter_zi(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """scipy's lfilter_zi for one section (a[0] == 1): zi = A zi + B with A the companion matrix."""
    n = a.shape[0]
    companion = np.zeros((n - 1, n - 1))
    companion[0, :] = -a[1:] / (1.0 * a[0:1])
    companion[np.arange(1, n - 1), np.arange(0, n - 2)] = 1
    i_minus_a = np.asarray(np.eye(n - 1) - companion.T, dtype=np.result_type(a, b))
    return np.linalg.solve(i_minus_a, b[1:] - a[1:] * b[0])


def _zpk2sos_nearest(z: np.ndarray, p: np.ndarray, k: np.floating) -> np.ndarray:
    """scipy's zpk2sos (digital, pairing "nearest") for as many zeros as poles: the poles closest to
    the unit circle go last, each with its nearest zeros; the gain goes into the first section."""
    n_sections = (len(p) + 1) // 2
    if len(p) % 2 == 1:
        p = np.concatenate((p, [0.0]))
        z = np.concatenate((z, [0.0]))
    z = np.concatenate(_cplxreal(z))
    p = np.concatenate(_cplxreal(p))
    k = np.asarray(k).real

    def idx_worst(p):
        return np.argmin(np.abs(1 - np.abs(p)))

    # The real poles come in twos (an odd order's real pole and the added pole at 0) and the zeros are
    # real (-1, and 0 for an odd order), two a section: scipy's branches for a lone real pole, for
    # complex zeros and for running out of zeros are never taken.
    sos = np.zeros((n_sections, 6))
    for si in range(n_sections - 1, -1, -1):
        p1_idx = idx_worst(p)
        p1 = p[p1_idx]
        p = np.delete(p, p1_idx)
        if np.isreal(p1):
            prealidx = np.flatnonzero(np.isreal(p))
            p2_idx = prealidx[idx_worst(p[prealidx])]
            p2 = p[p2_idx]
            p = np.delete(p, p2_idx)
        else:
            p2 = p1.conj()
        z1_idx = _nearest_real_complex_idx(z, p1, "any")
        z1 = z[z1_idx]
        z = np.delete(z, z1_idx)
        z2_idx = _nearest_real_complex_idx(z, p1, "real")
        z2 = z[z2_idx]
        z = np.delete(z, z2_idx)
        sos[si] = _single_zpksos([z1, z2], [p1, p2])
    sos[0][:3] *= k
    return sos


def _cplxreal(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """scipy's _cplxreal: (one of each complex-conjugate pair, averaged, sorted by real part; the
    real values, sorted). ValueError for a complex value without its conjugate."""
    z = np.atleast_1d(z)
    if z.size == 0:
        return z, z
    tol = 100 * np.finfo((1.0 * z).dtype).eps
    z = z[np.lexsort((abs(z.imag), z.real))]
    real_indices = abs(z.imag) <= tol * abs(z)
    zr = z[real_indices].real
    if len(zr) == len(z):
        return np.array([]), zr
    z = z[~real_indices]
    zp = z[z.imag > 0]
    zn = z[z.imag < 0]
    if len(zp) != len(zn):
        raise ValueError("Array contains complex value with no matching conjugate.")
    # within runs of (about) the same real part, sort by imaginary part
    same_real = np.diff(zp.real) <= tol * abs(zp[:-1])
    diffs = np.diff(np.concatenate(([0], same_real, [0])))
    run_starts = np.nonzero(diffs > 0)[0]
    run_stops = np.nonzero(diffs < 0)[0]
    for i in range(len(run_starts)):
        start = run_starts[i]
        stop = run_stops[i] + 1
        for chunk in (zp[start:stop], zn[start:stop]):
            chunk[...] = chunk[np.lexsort([abs(chunk.imag)])]
    if any(abs(zp - zn.conj()) > tol * abs(zn)):
        raise ValueError("Array contains complex value with no matching conjugate.")
    zc = (zp + zn.conj()) / 2
    return zc, zr


def _nearest_real_complex_idx(fro: np.ndarray, to, which: str):
    """Index in ``fro`` of the element nearest ``to``, among the real ones or any (``which``)."""
    order = np.argsort(np.abs(fro - to))
    if which == "any":
        return order[0]
    return order[np.nonzero(np.isreal(fro[order]))[0][0]]


def _single_zpksos(z: list, p: list) -> np.ndarray:
    """One section (6,) from up to two zeros and two poles, gain 1 (scipy's _single_zpksos)."""
    sos = np.zeros(6)
    b, a = _zpk2tf(z, p)
    sos[3 - len(b) : 3] = b
    sos[6 - len(a) : 6] = a
    return sos


def _zpk2tf(z: list, p: list) -> tuple[np.ndarray, np.ndarray]:
    """scipy's zpk2tf at gain 1: (numerator, denominator) polynomial coefficients, highest power first."""
    z = np.atleast_1d(np.asarray(z))
    p = np.asarray(p)
    k = np.atleast_1d(np.asarray(1, dtype=np.result_type(np.real(z), np.real(p), 1)))
    b = np.multiply(k, _poly(z))
    a = np.atleast_1d(np.asarray(_poly(p)))
    return b, a


def _poly(seq_of_zeros) -> np.ndarray:
    """scipy's _polyutils.poly (1-D np.poly): the monic polynomial with these roots, real when the
    complex roots come in exact conjugate pairs."""
    seq_of_zeros = np.atleast_1d(np.asarray(seq_of_zeros))
    if seq_of_zeros.shape[0] == 0:
        return np.asarray(1.0, dtype=np.real(seq_of_zeros).dtype)
    a = np.ones((1,), dtype=seq_of_zeros.dtype)
    one = np.ones_like(seq_of_zeros[0])
    for zero in seq_of_zeros:
        a = np.convolve(a, np.stack((one, -zero)), mode="full")
    if np.iscomplexobj(a):
        roots = np.asarray(seq_of_zeros, dtype=np.complex128)
        if np.all(np.sort(np.imag(roots), kind="stable") == np.sort(np.imag(np.conj(roots)), kind="stable")):
            a = np.asarray(np.real(a), copy=True)
    return a
