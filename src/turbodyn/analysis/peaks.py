"""Resonance peaks of an unbalance response, with the API 684 verdict, and the film-relative
response (journal in its ring, ring in its housing) as a fraction of the clearance.

Pure post-processing of an `unbalance_response` dataset: nothing here solves physics.

Peaks. A peak is a local maximum over speed of the orbit's semi-major axis (zero-to-peak
amplitude) at one location, strictly above both neighbours, not at the ends of the sweep. Its
amplification factor is the half-power estimate AF = N_c / (N_2 - N_1), N_1 < N_c < N_2 the
speeds where the amplitude falls to peak / sqrt(2) on each side (linear interpolation between
sweep speeds; None when the curve does not fall that far inside the sweep).

Separation margin (API 684, 2nd ed. 2005, sec. 2.6; API 617, 8th ed., 2.6.2.10), with the
operating speed range [N_min, N_max]:
- a peak below the range: SM = 100 (N_min - N_c) / N_min;
  required SM = 17 (1 - 1 / (AF - 1.5)) %,
- a peak above the range: SM = 100 (N_c - N_max) / N_max;
  required SM = 10 + 17 (1 - 1 / (AF - 1.5)) %,
- a peak inside the range: SM = minus the distance to the nearer end in % of that end's
  speed (any required margin then fails),
- AF < 2.5: critically damped, no margin required (0 %, met wherever the peak lies).
"""
from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..model.components import FloatingRingBearing, Model, PlainJournalBearing
from .whirl import orbit_ellipse

__all__ = ["find_peaks", "half_power_amplification", "api684_required_margin_pct",
           "separation_margin_pct", "film_relative_response", "unbalance_peaks"]

#: API 684: below this amplification factor a resonance is critically damped (no margin)
AF_CRITICALLY_DAMPED = 2.5


def find_peaks(y) -> np.ndarray:
    """Indices of the interior local maxima of `y` (strictly above both neighbours; a flat top
    of equal values counts once, at its middle). NaN never peaks."""
    y = np.asarray(y, dtype=float)
    out = []
    i = 1
    n = y.size
    while i < n - 1:
        if not np.isfinite(y[i]) or not (y[i] > y[i - 1]):
            i += 1
            continue
        j = i
        while j + 1 < n and y[j + 1] == y[i]:
            j += 1
        if j + 1 < n and np.isfinite(y[j + 1]) and y[j + 1] < y[i]:
            out.append((i + j) // 2)
        i = j + 1
    return np.asarray(out, dtype=int)


def _crossing(x, y, level, i0, step) -> float | None:
    """x where y falls to `level`, walking from index i0 by step (+1 / -1); None if never."""
    i = i0
    while 0 <= i + step < y.size:
        a, b = y[i], y[i + step]
        if not (np.isfinite(a) and np.isfinite(b)):
            return None
        if b <= level:
            t = (a - level) / (a - b)
            return float(x[i] + t * (x[i + step] - x[i]))
        if b > y[i0]:  # climbing a higher peak before falling to the half-power level
            return None
        i += step
    return None


def half_power_amplification(speed, amplitude, i_peak: int):
    """(AF, N_1, N_2) of the peak at index `i_peak` by the half-power method, or
    (None, N_1, N_2) with the missing side None."""
    x = np.asarray(speed, dtype=float)
    y = np.asarray(amplitude, dtype=float)
    level = y[i_peak] / math.sqrt(2.0)
    lo = _crossing(x, y, level, i_peak, -1)
    hi = _crossing(x, y, level, i_peak, +1)
    if lo is None or hi is None or not hi > lo:
        return None, lo, hi
    return float(x[i_peak] / (hi - lo)), lo, hi


def api684_required_margin_pct(af: float | None, above: bool) -> float | None:
    """Required separation margin [%] of API 684 for amplification factor `af`: 0 below 2.5;
    17 (1 - 1/(AF - 1.5)) below the operating range, 10 more above it. None without an AF."""
    if af is None or not math.isfinite(af):
        return None
    if af < AF_CRITICALLY_DAMPED:
        return 0.0
    return (10.0 if above else 0.0) + 17.0 * (1.0 - 1.0 / (af - 1.5))


def separation_margin_pct(speed: float, operating_range) -> tuple[float, str]:
    """(margin [%], where) of a resonance at `speed` from the operating range [lo, hi]:
    'below' / 'above' the range (positive margin, % of the nearer end), or 'inside' it
    (negative: minus the distance to the nearer end in % of that end)."""
    lo, hi = (float(v) for v in operating_range)
    if speed < lo:
        return 100.0 * (lo - speed) / lo, "below"
    if speed > hi:
        return 100.0 * (speed - hi) / hi, "above"
    d_lo, d_hi = speed - lo, hi - speed
    return (-100.0 * d_lo / lo if d_lo <= d_hi else -100.0 * d_hi / hi), "inside"


def film_relative_response(model: Model, ds: xr.Dataset) -> xr.Dataset:
    """Orbit of each film's inner body relative to its outer body, and its share of the
    clearance: journal - ring (inner film) and ring - housing (outer film) of a floating ring
    bearing, journal - housing of a plain bearing (its 'inner' film).

    Returns a dataset with dims (speed, bearing, film): `semi_major_m` [m] (zero-to-peak) and
    `fraction_of_clearance` (semi-major / radial clearance; 1 = the clearance circle)."""
    bearings = [b for b in model.bearings
                if isinstance(b, (FloatingRingBearing, PlainJournalBearing))]
    S = ds.sizes["speed"]
    semi = np.full((S, len(bearings), 2), np.nan)
    frac = np.full_like(semi, np.nan)
    for k, b in enumerate(bearings):
        journal = ds["response"].sel(node=b.node).transpose("speed", "direction").values
        if isinstance(b, FloatingRingBearing):
            ring = ds["ring_response"].sel(ring=b.name).transpose("speed", "direction").values
            pairs = ((0, journal - ring, b.inner.clearance_m), (1, ring, b.outer.clearance_m))
        else:
            pairs = ((0, journal, b.film.clearance_m),)
        for f, rel, c in pairs:
            smaj = orbit_ellipse(rel[:, 0], rel[:, 1])[0]
            semi[:, k, f] = smaj
            frac[:, k, f] = smaj / c
    return xr.Dataset(
        {"semi_major_m": (("speed", "bearing", "film"), semi,
                          {"units": "m", "long_name": "relative orbit semi-major axis"}),
         "fraction_of_clearance": (("speed", "bearing", "film"), frac, {"units": "1"})},
        coords={"speed": ds["speed"], "speed_rpm": ds["speed_rpm"],
                "bearing": [b.name for b in bearings], "film": ["inner", "outer"]})


def _peaks_of(location: dict, rpm, amp, frac, operating_range, stable) -> list[dict]:
    out = []
    for i in find_peaks(amp):
        af, _, _ = half_power_amplification(rpm, amp, int(i))
        peak = dict(location)
        peak |= {"speed_rpm": float(rpm[i]), "amplitude_um": float(amp[i]) * 1e6,
                 "fraction_of_clearance": None if frac is None else float(frac[i]),
                 "amplification_factor": af}
        if operating_range is not None:
            sm, where = separation_margin_pct(float(rpm[i]), operating_range)
            req = api684_required_margin_pct(af, above=where == "above")
            peak |= {"separation_margin_pct": sm, "position": where,
                     "required_separation_margin_pct": req,
                     # critically damped (no margin required) or far enough from the range
                     "meets_api684": None if req is None else bool(req == 0.0 or sm >= req)}
        if stable is not None:
            peak["linear_system_stable"] = bool(stable[i])
        out.append(peak)
    return out


def unbalance_peaks(model: Model, ds: xr.Dataset, operating_range_rpm=None,
                    stable=None) -> list[dict]:
    """Every resonance peak of the unbalance response `ds` at every location.

    Locations: every rotor node (absolute orbit, `fraction_of_clearance` None) and every film
    (relative orbit, as `film_relative_response`). Each peak: `location`, `node` or
    `bearing` + `film`, `speed_rpm`, `amplitude_um` (zero-to-peak semi-major axis),
    `fraction_of_clearance`, `amplification_factor` (half-power; None when the sweep does not
    hold both half-power points), and with `operating_range_rpm` = (min, max):
    `separation_margin_pct`, `position` ('below' | 'inside' | 'above'),
    `required_separation_margin_pct` (API 684) and `meets_api684`. With `stable` (bool per
    speed), `linear_system_stable` at the peak speed: False means the linearised system is
    unstable there and the steady-state response is formal (the rotor whirls; see a run-up).
    """
    rpm = ds["speed_rpm"].values
    peaks = []
    for i, node in enumerate(ds["node"].values):
        amp = ds["semi_major_m"].values[:, i]
        peaks += _peaks_of({"location": f"node {int(node)}", "node": int(node)}, rpm, amp,
                           None, operating_range_rpm, stable)
    rel = film_relative_response(model, ds)
    for k, b in enumerate(rel["bearing"].values):
        for f, film in enumerate(("inner", "outer")):
            amp = rel["semi_major_m"].values[:, k, f]
            if not np.isfinite(amp).any():
                continue
            peaks += _peaks_of({"location": f"{b} {film} film", "bearing": str(b), "film": film},
                               rpm, amp, rel["fraction_of_clearance"].values[:, k, f],
                               operating_range_rpm, stable)
    return peaks
