"""Windowed amplitude spectra with amplitude-true scaling, spectral peaks and their refinement.

Scaling. For a window w[n] (n = 0..N-1) the DFT of w[n] A cos(2 pi f t_n) at the bin of f is
A sum(w) / 2; the amplitude spectrum is therefore

    one-sided (real signal):   A_k = 2 |X_k| / sum(w)   (k = 0 and Nyquist: |X_k| / sum(w))
    full (complex x + i y):    A_k = |Z_k| / sum(w),   k over negative and positive frequencies

so that a sine of amplitude A whose frequency lies on a bin reads A exactly, whatever the window
(this is the coherent-gain correction: sum(w) = N CG, CG = 0.5 for the Hann window). For
z = x + i y a forward circular whirl r exp(+i w t) shows r at +w/(2 pi), a backward one at
-w/(2 pi); an ellipse is the sum of one forward and one backward circle, and its semi-major axis
is |Z(+f)| + |Z(-f)| / sum(w), which is the ``'r'`` spectrum of `amplitude_spectrum`.

Off-bin tones lose up to 15 % with the Hann window (scalloping); zero-padding the DFT by a
factor p samples the same window transform p times more densely and `spectral_peaks` then
interpolates the peak on log amplitude (error < 0.2 % for p = 2, < 0.01 % for p = 4).
`refine_peak` goes further: it maximises the windowed DTFT itself, which is exact for an isolated
tone.
"""
from __future__ import annotations

import numpy as np
from scipy import fft as _fft
from scipy import optimize as _optimize
from scipy import signal as _signal

from ..errors import AnalysisInputError

WINDOWS = ("hann", "rect")
DETRENDS = ("mean", "linear", None)


def window_values(name: str, n: int) -> np.ndarray:
    """Window of length `n`: periodic ('DFT-even') Hann, or rectangular.

    Parameters
    ----------
    name : {'hann', 'rect'}
    n : int
        Number of samples.

    Returns
    -------
    numpy.ndarray
        Window values, shape (n,); the Hann window is 0.5 - 0.5 cos(2 pi k / n).
    """
    if name == "hann":
        return 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(n) / n)
    if name == "rect":
        return np.ones(n)
    raise AnalysisInputError(f"unknown window {name!r}: expected one of {', '.join(WINDOWS)}")


def coherent_gain(name: str, n: int) -> float:
    """Coherent gain sum(w) / n of a window (0.5 for Hann, 1 for rectangular)."""
    return float(np.sum(window_values(name, n)) / n)


def _detrend(x: np.ndarray, how: str | None) -> np.ndarray:
    if how is None:
        return x
    if how == "mean":
        return x - x.mean(axis=-1, keepdims=True)
    if how == "linear":
        if np.iscomplexobj(x):
            return (_signal.detrend(x.real, axis=-1, type="linear")
                    + 1j * _signal.detrend(x.imag, axis=-1, type="linear"))
        return _signal.detrend(x, axis=-1, type="linear")
    raise AnalysisInputError(f"unknown detrend {how!r}: expected 'mean', 'linear' or None")


def _check_zero_pad(zero_pad) -> int:
    if not isinstance(zero_pad, (int, np.integer)) or zero_pad < 1:
        raise AnalysisInputError(f"zero_pad must be an integer >= 1 (got {zero_pad!r})")
    return int(zero_pad)


def amplitude_spectrum(signal, sample_rate_hz: float, *, kind: str = "auto",
                       window: str = "hann", zero_pad: int = 1,
                       detrend: str | None = "mean") -> tuple[np.ndarray, np.ndarray]:
    """Windowed FFT amplitude spectrum along the last axis.

    Parameters
    ----------
    signal : array_like, shape (..., N)
        Real samples [any unit, e.g. m], or complex samples z = x + i y.
    sample_rate_hz : float
        Sample rate [Hz].
    kind : {'auto', 'onesided', 'full', 'r'}
        'onesided': real signal, frequencies 0..fs/2, A = 2 |X| / sum(w).
        'full': two-sided spectrum of a complex (or real) signal, frequencies -fs/2..fs/2 in
        ascending order, A = |X| / sum(w); for z = x + i y positive frequencies are forward
        whirl, negative ones backward whirl.
        'r': for z = x + i y, frequencies 0..fs/2, A(f) = (|Z(f)| + |Z(-f)|) / sum(w), the
        semi-major axis of the elliptic orbit component at f (a circle of radius r reads r, a
        straight-line motion of amplitude a reads a).
        'auto': 'onesided' for real input, 'full' for complex input.
    window : {'hann', 'rect'}
        Window applied to each record; the scaling divides by sum(w) (coherent-gain correction).
    zero_pad : int
        The DFT length is ``zero_pad * N``; the bin spacing becomes fs / (zero_pad N) while the
        resolution (main-lobe width) stays set by N.
    detrend : {'mean', 'linear', None}
        Removed from each record before windowing.

    Returns
    -------
    frequency_hz : numpy.ndarray
        Frequencies [Hz] (ascending; negative for the full spectrum).
    amplitude : numpy.ndarray, shape (..., n_freq)
        Amplitude in the unit of `signal`.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(1000) / 1000.0
    >>> f, a = amplitude_spectrum(2.5 * np.sin(2 * np.pi * 50 * t), 1000.0)
    >>> round(float(a.max()), 6), float(f[a.argmax()])
    (2.5, 50.0)
    """
    x = np.asarray(signal)
    if x.ndim == 0 or x.shape[-1] < 2:
        raise AnalysisInputError(f"a spectrum needs at least 2 samples (got shape {x.shape})")
    if not sample_rate_hz > 0:
        raise AnalysisInputError(f"sample_rate_hz must be > 0 (got {sample_rate_hz!r})")
    if kind == "auto":
        kind = "full" if np.iscomplexobj(x) else "onesided"
    if kind not in ("onesided", "full", "r"):
        raise AnalysisInputError(
            f"unknown spectrum kind {kind!r}: expected 'auto', 'onesided', 'full' or 'r'")
    if kind == "onesided" and np.iscomplexobj(x):
        raise AnalysisInputError("a one-sided spectrum needs a real signal; use kind='full' or "
                                 "'r' for complex x + i y")
    pad = _check_zero_pad(zero_pad)
    n = x.shape[-1]
    nfft = pad * n
    w = window_values(window, n)
    xw = _detrend(x.astype(complex if np.iscomplexobj(x) else float), detrend) * w
    norm = np.sum(w)
    if kind == "onesided":
        spec = np.abs(_fft.rfft(xw, nfft, axis=-1)) / norm
        spec[..., 1:] *= 2.0
        if nfft % 2 == 0:
            spec[..., -1] /= 2.0
        return _fft.rfftfreq(nfft, 1.0 / sample_rate_hz), spec
    z = np.abs(_fft.fft(xw, nfft, axis=-1)) / norm
    freq = _fft.fftfreq(nfft, 1.0 / sample_rate_hz)
    if kind == "full":
        return _fft.fftshift(freq), _fft.fftshift(z, axes=-1)
    # 'r': forward + backward at each |f|
    m = nfft // 2 + 1
    out = z[..., :m].copy()
    neg = z[..., (nfft - np.arange(1, m)) % nfft]
    out[..., 1:] += neg
    if nfft % 2 == 0:
        out[..., -1] = z[..., nfft // 2]
    return np.abs(freq[:m]), out


def spectral_peaks(frequency_hz, amplitude, *, f_min: float = -np.inf, f_max: float = np.inf,
                   prominence: float = 0.0, height: float = 0.0, interpolate: bool = True,
                   max_peaks: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Local maxima of an amplitude spectrum inside a frequency band, largest first.

    Parameters
    ----------
    frequency_hz, amplitude : array_like, shape (n,)
        Uniform ascending frequency grid [Hz] and amplitudes (e.g. from `amplitude_spectrum`).
    f_min, f_max : float
        Band [Hz]; a peak is kept if its grid frequency lies in [f_min, f_max]. Peaks are found
        on the whole spectrum, so a maximum at the band edge counts if it is a local maximum.
    prominence : float
        Minimum prominence (`scipy.signal.find_peaks`), in the unit of `amplitude`.
    height : float
        Minimum amplitude.
    interpolate : bool
        Refine each peak by fitting a parabola to log amplitude through the peak bin and its two
        neighbours (Gaussian interpolation): exact for a Gaussian lobe, error < 0.2 % in
        amplitude for the Hann window with zero_pad >= 2 (< 4 % without padding). Next to a
        null (side lobes) a parabola in amplitude is used instead.
    max_peaks : int, optional
        Keep at most this many (the largest).

    Returns
    -------
    frequency_hz, amplitude : numpy.ndarray
        Peak frequencies [Hz] and amplitudes, sorted by decreasing amplitude.
    """
    f = np.asarray(frequency_hz, dtype=float)
    a = np.asarray(amplitude, dtype=float)
    if f.shape != a.shape or f.ndim != 1:
        raise AnalysisInputError(
            f"frequency_hz and amplitude must be 1-D of equal length (got {f.shape}, {a.shape})")
    idx, _ = _signal.find_peaks(a, prominence=prominence if prominence > 0 else None,
                                height=height if height > 0 else None)
    idx = idx[(f[idx] >= f_min) & (f[idx] <= f_max)]
    pf = f[idx].copy()
    pa = a[idx].copy()
    if interpolate and idx.size:
        df = f[1] - f[0]
        lo, mid, hi = a[idx - 1], a[idx], a[idx + 1]
        ok = (lo > 0) & (mid > 0) & (hi > 0)
        la = np.log(np.where(ok, lo, 1.0))
        lb = np.log(np.where(ok, mid, 1.0))
        lc = np.log(np.where(ok, hi, 1.0))
        den = la - 2.0 * lb + lc
        p = np.where(ok & (den < 0), 0.5 * (la - lc) / np.where(den < 0, den, -1.0), 0.0)
        p = np.clip(p, -0.5, 0.5)
        a_log = np.exp(lb - 0.25 * (la - lc) * p)
        # next to a null of the window transform (side lobes) log amplitude is far from a
        # parabola: there, fall back to a parabola in amplitude (its vertex is <= 1.125 x peak)
        den_lin = lo - 2.0 * mid + hi
        p_lin = np.clip(np.where(den_lin < 0, 0.5 * (lo - hi) / np.where(den_lin < 0, den_lin,
                                                                          -1.0), 0.0), -0.5, 0.5)
        a_lin = mid - 0.25 * (lo - hi) * p_lin
        use_log = ok & (den < 0) & (a_log <= 1.2 * mid)
        pf = pf + np.where(use_log, p, p_lin) * df
        pa = np.where(use_log, a_log, a_lin)
    order = np.argsort(-pa, kind="stable")
    if max_peaks is not None:
        order = order[:max_peaks]
    return pf[order], pa[order]


def refine_peak(signal, sample_rate_hz: float, frequency_hz: float, *, kind: str = "auto",
                search_hz: float | None = None, window: str = "hann",
                detrend: str | None = "mean") -> tuple[float, float]:
    """Frequency and amplitude of a spectral peak from the windowed DTFT maximum.

    Maximises |sum_n w[n] x[n] exp(-2 pi i f t_n)| over f in
    [frequency_hz - search_hz, frequency_hz + search_hz] (bounded Brent search). For an
    isolated tone this is exact (no scalloping, no grid); nearby components bias it by their
    window leakage (< 3 % of their amplitude beyond 2 bins for the Hann window).

    Parameters
    ----------
    signal : array_like, shape (N,)
        Real, or complex z = x + i y (then `frequency_hz` is signed: forward > 0).
    sample_rate_hz : float
        Sample rate [Hz].
    frequency_hz : float
        Starting estimate [Hz], e.g. a grid peak from `spectral_peaks`.
    kind : {'auto', 'onesided', 'full', 'r'}
        As in `amplitude_spectrum`: the quantity maximised is the amplitude that spectrum
        shows ('r': |Z(f)| + |Z(-f)|, f >= 0).
    search_hz : float, optional
        Half-width of the search interval [Hz]; default one bin, fs / N.
    window, detrend
        As in `amplitude_spectrum`.

    Returns
    -------
    frequency_hz : float
        Refined frequency [Hz].
    amplitude : float
        Amplitude (2 |X| / sum(w) for a real signal, |X| / sum(w) for a complex one).
    """
    x = np.asarray(signal)
    if kind == "auto":
        kind = "full" if np.iscomplexobj(x) else "onesided"
    if kind not in ("onesided", "full", "r"):
        raise AnalysisInputError(
            f"unknown spectrum kind {kind!r}: expected 'auto', 'onesided', 'full' or 'r'")
    n = x.shape[-1]
    w = window_values(window, n)
    xw = _detrend(x.astype(complex if np.iscomplexobj(x) else float), detrend) * w
    t = np.arange(n) / sample_rate_hz
    scale = (2.0 if kind == "onesided" else 1.0) / np.sum(w)
    half = sample_rate_hz / n if search_hz is None else float(search_hz)

    def neg_amp(f: float) -> float:
        e = np.exp(-2j * np.pi * f * t)
        a = abs(np.dot(xw, e))
        if kind == "r":
            a += abs(np.dot(xw, np.conj(e)))
        return -a * scale

    res = _optimize.minimize_scalar(neg_amp, bounds=(frequency_hz - half, frequency_hz + half),
                                    method="bounded",
                                    options={"xatol": 1e-9 * max(1.0, sample_rate_hz)})
    f_best = float(res.x)
    a_best = -float(res.fun)
    a_start = -neg_amp(frequency_hz)
    if a_start > a_best:  # the bounded search cannot do worse than its start
        return float(frequency_hz), a_start
    return f_best, a_best


def synchronous_component(signal, rotor_angle_rad, *, order: float = 1.0, window: str = "hann",
                          detrend: str | None = "mean") -> tuple[complex, complex]:
    """Amplitude of the component locked to the rotor angle (order tracking).

    Demodulates with the measured angle instead of a fixed frequency, so the 1X of a run-up
    (whose frequency drifts within the record) is captured without smearing:
    X_+ = sum w z exp(-i k theta) / sum(w), X_- = sum w z exp(+i k theta) / sum(w).

    Parameters
    ----------
    signal : array_like, shape (..., N)
        Real samples, or complex z = x + i y.
    rotor_angle_rad : array_like, shape (N,)
        Unwrapped rotor angle [rad] at the same samples.
    order : float
        Engine order k (1 for 1X).
    window, detrend
        As in `amplitude_spectrum`.

    Returns
    -------
    forward, backward : complex
        Complex amplitudes: for a real signal x = A cos(k theta + phi), ``2 * forward`` is
        A exp(i phi) and ``backward`` = conj(forward); for z = x + i y, |forward| is the
        forward circle radius, |backward| the backward one.
    """
    x = np.asarray(signal)
    th = np.asarray(rotor_angle_rad, dtype=float)
    n = x.shape[-1]
    w = window_values(window, n)
    xw = _detrend(x.astype(complex), detrend) * w
    e = np.exp(-1j * order * th)
    norm = np.sum(w)
    return (xw @ e) / norm, (xw @ np.conj(e)) / norm
