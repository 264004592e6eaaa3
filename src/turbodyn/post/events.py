"""Events in a run-up: frequency jumps of the sub-synchronous whirl and 'Total Instability'.

Jumps. The dominant sub-synchronous component of a floating-ring-bearing rotor switches between
the inner-film whirl (~0.5 (1 + rho) x) and the outer-film whirl (~0.5 rho x), or between rotor
modes, at distinct speeds; the switch is sudden (a jump of the dominant fraction of speed
between consecutive waterfall slices), while a whirl that is locked to a rotor mode drifts
slowly in fraction (Delta fraction = fraction x Delta speed / speed per slice, typically
< 0.03). `detect_jumps` reports changes larger than `threshold` (default 0.1).

Total Instability (Schweizer 2009, J. Sound Vib. 328:156-190): the inner- and outer-film whirls
synchronise, i.e. lock to one common frequency that excites a rotor mode, and both films run at
very large eccentricity. `detect_total_instability` tests, per waterfall slice and bearing,

1. lock: the dominant sub-synchronous frequency of the journal-relative-to-ring motion (inner
   film) and of the ring-relative-to-housing motion (outer film) agree within
   max(lock_tolerance x their mean, one frequency resolution 1 / window_s);
2. large eccentricity: the `eccentricity_quantile` (default the median) over the slice of both
   the inner and the outer eccentricity ratio is >= `eccentricity_threshold` (default 0.9);

and reports the first slice of the first uninterrupted run of slices meeting both conditions
that lasts at least `min_duration_s` (default two slice lengths, i.e. at least two independent
windows' worth of evidence).
"""
from __future__ import annotations

import numpy as np
import xarray as xr
from numpy.lib.stride_tricks import sliding_window_view

from ..errors import AnalysisInputError
from . import _dataset as _d
from .waterfall import subsynchronous_components, waterfall


def detect_jumps(source: xr.Dataset, *, threshold: float = 0.1, min_persist_slices: int = 1,
                 **component_kwargs) -> list[dict]:
    """Sudden changes of the dominant sub-synchronous fraction between consecutive slices.

    Parameters
    ----------
    source : xarray.Dataset
        Output of `subsynchronous_components` (tracks), or a waterfall (then
        `subsynchronous_components(source, **component_kwargs)` is computed first).
    threshold : float
        Smallest change of the dominant fraction of rotor speed counted as a jump.
    min_persist_slices : int
        Both the state before and the state after a jump must last this many slices (a state:
        consecutive slices whose dominant fraction changes by less than `threshold` from one to
        the next); shorter episodes are ignored, so a brief flicker A -> B -> A is no jump.
        1: every change between consecutive slices counts. Slices without a sub-synchronous
        peak are skipped (a jump across them is reported at the first slice after the gap).
    **component_kwargs
        Passed to `subsynchronous_components` when `source` is a waterfall.

    Returns
    -------
    list of dict
        One per jump, in time order: ``speed_hz`` (mean speed of the first slice after the
        jump [Hz]), ``speed_before_hz`` (of the last slice before it), ``time_s``, ``slice``
        (first slice after the jump),
        ``from_fraction``, ``to_fraction``, ``from_frequency_hz``, ``to_frequency_hz``,
        ``from_label``, ``to_label`` and ``kind`` ('up' or 'down': direction of the change of
        fraction).
    """
    if "dominant_fraction" in source:
        comps = source
    elif "amplitude_m" in source and "frequency_hz" in source.dims:
        comps = subsynchronous_components(source, **component_kwargs)
    else:
        raise AnalysisInputError("detect_jumps needs a waterfall or the output of "
                                 "subsynchronous_components")
    if not threshold > 0:
        raise AnalysisInputError(f"threshold must be > 0 (got {threshold!r})")
    if int(min_persist_slices) < 1:
        raise AnalysisInputError(f"min_persist_slices must be >= 1 (got {min_persist_slices!r})")
    frac = np.asarray(comps["dominant_fraction"].values, dtype=float)
    freq = np.asarray(comps["dominant_frequency_hz"].values, dtype=float)
    label = np.asarray(comps["dominant_label"].values).astype(str)
    speed = np.asarray(comps["speed_hz"].values, dtype=float)
    time = np.asarray(comps["time_s"].values, dtype=float)
    # segments of one state: consecutive (valid) slices whose fraction changes by < threshold
    valid = np.flatnonzero(np.isfinite(frac))
    segments: list[list[int]] = []
    for i in valid:
        if segments and abs(frac[i] - frac[segments[-1][-1]]) < threshold:
            segments[-1].append(int(i))
        else:
            segments.append([int(i)])
    kept = [g for g in segments if len(g) >= int(min_persist_slices)]
    jumps = []
    for prev, nxt in zip(kept[:-1], kept[1:]):
        i0, i = prev[-1], nxt[0]
        a, b = frac[i0], frac[i]
        if abs(b - a) < threshold:  # a short episode between two equal states
            continue
        jumps.append({"speed_hz": float(speed[i]), "speed_before_hz": float(speed[i0]),
                      "time_s": float(time[i]), "slice": int(i),
                      "from_fraction": float(a), "to_fraction": float(b),
                      "from_frequency_hz": float(freq[i0]), "to_frequency_hz": float(freq[i]),
                      "from_label": str(label[i0]), "to_label": str(label[i]),
                      "kind": "up" if b > a else "down"})
    return jumps


def detect_total_instability(ds: xr.Dataset, wf: xr.Dataset | None = None, *,
                             eccentricity_threshold: float = 0.9, lock_tolerance: float = 0.02,
                             min_duration_s: float | None = None,
                             eccentricity_quantile: float = 0.5, bearing=None,
                             window_s: float | None = None, overlap: float | None = None,
                             zero_pad: int | None = None, min_fraction: float = 0.05,
                             max_fraction: float = 0.95, prominence: float = 0.05,
                             film_source=None) -> dict:
    """Onset of Total Instability: locked inner/outer whirl with both films near the wall.

    Parameters
    ----------
    ds : xarray.Dataset
        Run-up with ``journal_rel_x_m``, ``journal_rel_y_m``, ``ring_x_m``, ``ring_y_m``,
        ``inner_eccentricity_ratio``, ``outer_eccentricity_ratio`` (time, bearing).
    wf : xarray.Dataset, optional
        A rotor waterfall of the same run: its slicing (window_s, overlap, zero_pad) is used
        for the film spectra, so slices coincide, and its amplitude at the locked frequency is
        reported as evidence that a rotor mode is excited.
    eccentricity_threshold : float
        Both films' eccentricity ratios must reach this (0.9: 'very large').
    lock_tolerance : float
        Relative frequency tolerance of the lock (at least one resolution 1 / window_s).
    min_duration_s : float, optional
        Minimum duration [s] of the run of qualifying slices, from the start of its first slice
        to the end of its last one; default 2 x window_s.
    eccentricity_quantile : float
        Quantile of each film's eccentricity ratio within a slice that is compared with the
        threshold (0.5: median, the film spends half the slice above it; 1.0: maximum).
    bearing : str or int, optional
        Only this bearing; default all bearings.
    window_s, overlap, zero_pad : optional
        Slicing of the film waterfalls when `wf` is not given (default 0.05 s, 0.5, 4).
    min_fraction, max_fraction, prominence
        Sub-synchronous band and peak significance, as in `subsynchronous_components`.
    film_source : optional
        Where the per-slice film data come from, for runs too long to hold in memory: an
        object with ``bearings_with_ring()`` (labels of the bearings with finite ring data)
        and ``film_slices(bearing, waterfall_kwargs, quantile)`` -> (inner-film waterfall,
        outer-film waterfall, per-slice inner and outer eccentricity quantiles), equal to what
        `ds` gives (`turbodyn.cli.runup_streamed` reads them from the file in batches). `ds`
        then only supplies the bearing labels and the variable names. Default: `ds` itself.

    Returns
    -------
    dict
        ``detected`` (bool); ``onset_hz`` (mean rotor speed of the first qualifying slice [Hz],
        None if not detected); ``onset_time_s`` (its centre [s]); ``bearing`` (where it starts
        first); ``locked_frequency_hz`` and ``locked_fraction`` (mean of the two film whirl
        frequencies at the onset slice, and over rotor speed); ``duration_s`` (length of the
        qualifying run); ``rotor_amplitude_m`` (amplitude of `wf` at the locked frequency at
        onset, NaN without `wf`); ``per_bearing`` (dict bearing -> onset_hz or None);
        ``per_slice`` (xarray.Dataset (slice, bearing): ``inner_frequency_hz``,
        ``outer_frequency_hz``, ``locked``, ``inner_eccentricity``, ``outer_eccentricity``,
        ``large_eccentricity``, ``condition``); ``criterion`` (text with the parameters).
    """
    _d.require(ds, "journal_rel_x_m", "journal_rel_y_m", "ring_x_m", "ring_y_m",
               "inner_eccentricity_ratio", "outer_eccentricity_ratio",
               purpose="detect_total_instability")
    if not 0 < eccentricity_threshold <= 1:
        raise AnalysisInputError(
            f"eccentricity_threshold must satisfy 0 < threshold <= 1 (got "
            f"{eccentricity_threshold!r})")
    if not 0 <= eccentricity_quantile <= 1:
        raise AnalysisInputError(
            f"eccentricity_quantile must be in [0, 1] (got {eccentricity_quantile!r})")
    if wf is not None:
        window_s = float(wf.attrs["window_s"]) if window_s is None else window_s
        overlap = float(wf.attrs["overlap"]) if overlap is None else overlap
        zero_pad = int(wf.attrs["zero_pad"]) if zero_pad is None else zero_pad
    window_s = 0.05 if window_s is None else window_s
    overlap = 0.5 if overlap is None else overlap
    zero_pad = 4 if zero_pad is None else zero_pad
    labels = _d.bearing_labels(ds)
    source = film_source if film_source is not None else _InMemoryFilms(ds)
    if bearing is not None:
        if bearing not in labels:
            raise AnalysisInputError(f"unknown bearing {bearing!r}: the dataset has bearings "
                                     f"{', '.join(map(repr, labels))}")
        chosen = [bearing]
    else:  # every bearing with a floating ring
        chosen = source.bearings_with_ring()
    if not chosen:
        raise AnalysisInputError("detect_total_instability needs a floating ring bearing; the "
                                 f"dataset has bearings {', '.join(map(repr, labels)) or 'none'}")
    kw = dict(direction="r", window_s=window_s, overlap=overlap, zero_pad=zero_pad,
              max_order=1.0)
    ck = dict(min_fraction=min_fraction, max_fraction=max_fraction, prominence=prominence,
              max_peaks=1)
    f_in, f_out, e_in, e_out = [], [], [], []
    base = None
    for b in chosen:
        wi, wo, qi, qo = source.film_slices(b, kw, eccentricity_quantile)
        base = wi
        f_in.append(subsynchronous_components(wi, **ck)["dominant_frequency_hz"].values)
        f_out.append(subsynchronous_components(wo, **ck)["dominant_frequency_hz"].values)
        e_in.append(qi)
        e_out.append(qo)
    f_in, f_out = np.array(f_in).T, np.array(f_out).T  # (slice, bearing)
    e_in, e_out = np.array(e_in).T, np.array(e_out).T
    res = float(base.attrs["resolution_hz"])
    f_mean = 0.5 * (f_in + f_out)
    with np.errstate(invalid="ignore"):
        locked = np.abs(f_in - f_out) <= np.maximum(lock_tolerance * f_mean, res)
    locked &= np.isfinite(f_in) & np.isfinite(f_out)
    large = (e_in >= eccentricity_threshold) & (e_out >= eccentricity_threshold)
    cond = locked & large
    t_start = base["time_start_s"].values
    t_end = base["time_end_s"].values
    dt = 1.0 / float(base.attrs["sample_rate_hz"])
    min_dur = 2.0 * float(base.attrs["window_s"]) if min_duration_s is None else min_duration_s
    speed = base["speed_hz"].values

    per_bearing: dict = {}
    best = None  # (slice, bearing column, duration)
    for j, b in enumerate(chosen):
        per_bearing[b] = None
        i = 0
        n = cond.shape[0]
        while i < n:
            if not cond[i, j]:
                i += 1
                continue
            k = i
            while k + 1 < n and cond[k + 1, j]:
                k += 1
            dur = t_end[k] - t_start[i] + dt
            if dur >= min_dur - 0.5 * dt:
                per_bearing[b] = float(speed[i])
                if best is None or t_start[i] < t_start[best[0]]:
                    best = (i, j, float(dur))
                break
            i = k + 1
    per_slice = xr.Dataset(
        {"inner_frequency_hz": (("slice", "bearing"), f_in, {"units": "Hz"}),
         "outer_frequency_hz": (("slice", "bearing"), f_out, {"units": "Hz"}),
         "locked": (("slice", "bearing"), locked),
         "inner_eccentricity": (("slice", "bearing"), e_in, {"units": "1"}),
         "outer_eccentricity": (("slice", "bearing"), e_out, {"units": "1"}),
         "large_eccentricity": (("slice", "bearing"), large),
         "condition": (("slice", "bearing"), cond)},
        coords={"slice": base["slice"].values, "bearing": chosen,
                "speed_hz": ("slice", speed, {"units": "Hz"}),
                "time_s": ("slice", base["time_s"].values, {"units": "s"})})
    criterion = (f"inner/outer dominant sub-synchronous frequency within "
                 f"max({lock_tolerance:g} x f, {res:.4g} Hz) AND q{eccentricity_quantile:g} of "
                 f"both eccentricity ratios >= {eccentricity_threshold:g}, for >= "
                 f"{min_dur:.4g} s (slices {window_s:g} s, overlap {overlap:g})")
    out = {"detected": best is not None, "onset_hz": None, "onset_time_s": None,
           "bearing": None, "locked_frequency_hz": None, "locked_fraction": None,
           "duration_s": None, "rotor_amplitude_m": float("nan"),
           "per_bearing": per_bearing, "per_slice": per_slice, "criterion": criterion}
    if best is not None:
        i, j, dur = best
        f_lock = float(f_mean[i, j])
        out.update(onset_hz=float(speed[i]), onset_time_s=float(base["time_s"].values[i]),
                   bearing=chosen[j], locked_frequency_hz=f_lock,
                   locked_fraction=f_lock / float(speed[i]), duration_s=dur)
        if wf is not None and i < wf.sizes["slice"]:
            out["rotor_amplitude_m"] = float(
                wf["amplitude_m"].isel(slice=i).sel(frequency_hz=f_lock, method="nearest"))
    return out


def eccentricity_quantiles(e: np.ndarray, n_win: int, starts: np.ndarray,
                           quantile: float) -> np.ndarray:
    """`quantile` of the eccentricity ratios `e` in each slice [start, start + n_win)."""
    return np.quantile(sliding_window_view(e, n_win)[starts], quantile, axis=1)


class _InMemoryFilms:
    """The per-slice film data of `detect_total_instability` from a Dataset in memory."""

    def __init__(self, ds: xr.Dataset):
        self.ds = ds
        self.uniform = _d.uniform(ds)

    def bearings_with_ring(self) -> list:
        ring = _d.per_bearing(self.ds, "ring_x_m")
        return [b for i, b in enumerate(_d.bearing_labels(self.ds))
                if np.any(np.isfinite(ring[:, i]))]

    def film_slices(self, bearing, kw: dict, quantile: float):
        ds = self.uniform
        wi = waterfall(ds, signal="inner_film", bearing=bearing, **kw)
        wo = waterfall(ds, signal="outer_film", bearing=bearing, **kw)
        n_win, hop = int(wi.attrs["samples_per_slice"]), int(wi.attrs["hop_samples"])
        starts = np.arange(wi.sizes["slice"]) * hop
        j = _d.bearing_labels(ds).index(bearing)
        q = [eccentricity_quantiles(_d.per_bearing(ds, f"{film}_eccentricity_ratio")[:, j],
                                    n_win, starts, quantile) for film in ("inner", "outer")]
        return wi, wo, q[0], q[1]
