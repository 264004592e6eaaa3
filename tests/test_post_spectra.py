"""Amplitude spectra: scaling against sines of known amplitude, peaks, full spectrum, order
tracking. Every expected value is the closed-form amplitude of the synthesised signal."""
from __future__ import annotations

import numpy as np
import pytest

from turbodyn.errors import AnalysisInputError
from turbodyn.post.spectra import (amplitude_spectrum, coherent_gain, refine_peak,
                                   spectral_peaks, synchronous_component)

FS = 1000.0
N = 1000
T = np.arange(N) / FS


@pytest.mark.parametrize("window", ["hann", "rect"])
def test_on_bin_sine_reads_its_amplitude(window):
    x = 2.5e-6 * np.sin(2 * np.pi * 50.0 * T + 0.3) + 1e-6  # offset removed by detrend
    f, a = amplitude_spectrum(x, FS, window=window)
    k = np.argmax(a)
    assert f[k] == 50.0
    assert a[k] == pytest.approx(2.5e-6, rel=1e-12)


def test_coherent_gain():
    assert coherent_gain("hann", 1024) == pytest.approx(0.5, abs=1e-12)  # a 1024-term sum: its rounding depends on the SIMD path
    assert coherent_gain("rect", 7) == 1.0


@pytest.mark.parametrize("offset_bins", [0.0, 0.13, 0.25, 0.37, 0.5, 0.71, 0.9])
def test_off_bin_sine_with_zero_padding_and_interpolation(offset_bins):
    f_true = 123.0 + offset_bins  # bin spacing 1 Hz
    x = 3e-5 * np.cos(2 * np.pi * f_true * T)
    f, a = amplitude_spectrum(x, FS, zero_pad=4)
    pf, pa = spectral_peaks(f, a, f_min=100, f_max=150)
    assert pa[0] == pytest.approx(3e-5, rel=0.01)       # amplitude within 1 %
    assert abs(pf[0] - f_true) < FS / N                 # frequency within the bin
    assert pa[0] == pytest.approx(3e-5, rel=1e-3)       # (in fact within 0.1 %)


def test_scalloping_without_padding_is_the_hann_value():
    # half a bin off: Hann kernel |W(1/2)| / |W(0)| = sinc(1/2) / (1 - 1/4) = 0.8488
    x = np.cos(2 * np.pi * 100.5 * T)
    _, a = amplitude_spectrum(x, FS)
    assert a.max() == pytest.approx(np.sinc(0.5) / 0.75, rel=2e-3)


def test_refine_peak_is_exact_for_an_isolated_tone():
    f_true = 77.377
    x = 1.7 * np.sin(2 * np.pi * f_true * T)
    f, a = refine_peak(x, FS, 77.0)
    assert f == pytest.approx(f_true, abs=1e-4)
    assert a == pytest.approx(1.7, rel=1e-4)


def test_full_spectrum_separates_forward_and_backward_whirl():
    w = 2 * np.pi * 40.0
    z = 3e-6 * np.exp(1j * w * T) + 1e-6 * np.exp(-1j * w * T)  # ellipse, axes 4 and 2 um
    f, a = amplitude_spectrum(z, FS, kind="full")
    assert a[np.searchsorted(f, 40.0)] == pytest.approx(3e-6, rel=1e-12)
    assert a[np.searchsorted(f, -40.0)] == pytest.approx(1e-6, rel=1e-12)
    fr, ar = amplitude_spectrum(z, FS, kind="r")
    assert ar[np.searchsorted(fr, 40.0)] == pytest.approx(4e-6, rel=1e-12)  # semi-major axis


def test_r_spectrum_of_a_line_motion_is_its_amplitude():
    x = 5e-6 * np.cos(2 * np.pi * 60.0 * T)
    f, a = amplitude_spectrum(x + 0j, FS, kind="r")
    assert a[np.searchsorted(f, 60.0)] == pytest.approx(5e-6, rel=1e-12)


def test_order_tracking_captures_a_chirp():
    # 1X of a run-up 30 -> 60 Hz over the record: the fixed-frequency spectrum smears it,
    # demodulation with the rotor angle does not
    a_rate = 30.0
    theta = 2 * np.pi * (30.0 * T + 0.5 * a_rate * T ** 2)
    x = 4e-6 * np.cos(theta + 0.4)
    fwd, bwd = synchronous_component(x, theta)
    assert 2 * abs(fwd) == pytest.approx(4e-6, rel=1e-3)
    assert np.angle(fwd) == pytest.approx(0.4, abs=1e-3)
    assert bwd == pytest.approx(np.conj(fwd), rel=1e-2)
    _, a = amplitude_spectrum(x, FS)
    assert a.max() < 0.5 * 4e-6


def test_spectrum_errors():
    x = np.ones(16)
    with pytest.raises(AnalysisInputError, match="zero_pad must be an integer >= 1"):
        amplitude_spectrum(x, FS, zero_pad=0)
    with pytest.raises(AnalysisInputError, match="unknown window 'kaiser'"):
        amplitude_spectrum(x, FS, window="kaiser")
    with pytest.raises(AnalysisInputError, match="one-sided spectrum needs a real signal"):
        amplitude_spectrum(x + 1j, FS, kind="onesided")
    with pytest.raises(AnalysisInputError, match="unknown spectrum kind 'half'"):
        amplitude_spectrum(x, FS, kind="half")
    with pytest.raises(AnalysisInputError, match="at least 2 samples"):
        amplitude_spectrum(np.ones(1), FS)
    with pytest.raises(AnalysisInputError, match="sample_rate_hz must be > 0"):
        amplitude_spectrum(x, 0.0)
    with pytest.raises(AnalysisInputError, match="unknown detrend 'quadratic'"):
        amplitude_spectrum(x, FS, detrend="quadratic")
    with pytest.raises(AnalysisInputError, match="1-D of equal length"):
        spectral_peaks(np.arange(3.0), np.arange(4.0))
    with pytest.raises(AnalysisInputError, match="unknown spectrum kind 'x'"):
        refine_peak(x, FS, 1.0, kind="x")
