"""Compare computed natural frequencies with a published table whose rotor speed is unknown.

For every rotor speed of a sweep each tabled frequency is matched to the computed mode nearest
to it (on a log-frequency scale, so that a 0.4 Hz value is not 'near' a 40 Hz mode merely because
both are small); the score of a speed is the median of the absolute relative differences over
the tabled modes. The best-matching speed minimises the score. Nothing here knows about rotors:
it takes arrays.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TableMatch:
    """Result of `match_table` for one table against one frequency sweep.

    Attributes
    ----------
    speeds_rpm : (S,) rotor speeds of the sweep
    table_hz : (T,) the tabled frequencies
    matched_hz : (S, T) our frequency nearest to each tabled value at each speed (NaN if none)
    matched_mode : (S, T) its column index in the sweep (-1 if none)
    rel_diff : (S, T) signed relative difference (ours - table) / table
    score : (S,) median of |rel_diff| over the tabled modes (the matching metric)
    best : index of the best-matching speed (minimum score)
    """

    speeds_rpm: np.ndarray
    table_hz: np.ndarray
    matched_hz: np.ndarray
    matched_mode: np.ndarray
    rel_diff: np.ndarray
    score: np.ndarray
    best: int

    @property
    def best_speed_rpm(self) -> float:
        return float(self.speeds_rpm[self.best])

    @property
    def best_score(self) -> float:
        return float(self.score[self.best])

    @property
    def best_rel_diff(self) -> np.ndarray:
        return self.rel_diff[self.best]

    @property
    def best_matched_hz(self) -> np.ndarray:
        return self.matched_hz[self.best]

    @property
    def best_matched_mode(self) -> np.ndarray:
        return self.matched_mode[self.best]

    def near_best(self, factor: float = 1.1) -> tuple[float, float]:
        """Speed range [rpm] whose score is within `factor` x the best score (contiguous)."""
        ok = self.score <= factor * self.best_score + 1e-15
        i = j = self.best
        while i > 0 and ok[i - 1]:
            i -= 1
        while j < ok.size - 1 and ok[j + 1]:
            j += 1
        return float(self.speeds_rpm[i]), float(self.speeds_rpm[j])

    def shared_modes(self) -> list[tuple[int, ...]]:
        """Groups of table rows matched to the same computed mode at the best speed."""
        m = self.best_matched_mode
        groups = []
        for k in np.unique(m[m >= 0]):
            rows = tuple(int(i) for i in np.flatnonzero(m == k))
            if len(rows) > 1:
                groups.append(rows)
        return groups


def nearest_modes(freqs_hz: np.ndarray, table_hz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For every speed (row of `freqs_hz`, shape (S, m)) the mode nearest to each table value.

    Nearness is measured as |log(f / t)|; non-positive or NaN frequencies are ignored.
    Returns (matched frequency (S, T), matched column (S, T)); NaN / -1 where a row is empty.
    """
    f = np.atleast_2d(np.asarray(freqs_hz, dtype=float))
    t = np.asarray(table_hz, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.abs(np.log(f[:, None, :] / t[None, :, None]))  # (S, T, m)
    d = np.where(np.isfinite(d), d, np.inf)
    k = np.argmin(d, axis=-1)
    have = np.isfinite(np.take_along_axis(d, k[..., None], axis=-1)[..., 0])
    matched = np.where(have, np.take_along_axis(f[:, None, :].repeat(t.size, 1), k[..., None],
                                                axis=-1)[..., 0], np.nan)
    return matched, np.where(have, k, -1)


def match_table(speeds_rpm, freqs_hz, table_hz) -> TableMatch:
    """Match a table of frequencies to a frequency sweep; see the module docstring.

    Parameters
    ----------
    speeds_rpm : (S,) rotor speeds
    freqs_hz : (S, m) computed frequencies per speed (NaN for absent modes)
    table_hz : (T,) tabled frequencies (> 0)
    """
    s = np.asarray(speeds_rpm, dtype=float)
    t = np.asarray(table_hz, dtype=float)
    matched, mode = nearest_modes(freqs_hz, t)
    rel = (matched - t) / t
    with np.errstate(invalid="ignore"):
        score = np.nanmedian(np.abs(rel), axis=-1) if np.isfinite(rel).any() else np.full(
            s.size, np.nan)
    score = np.where(np.isfinite(score), score, np.inf)
    best = int(np.argmin(score))
    return TableMatch(s, t, matched, mode, rel, score, best)
