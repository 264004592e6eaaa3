"""Prescribed rotor-speed profiles: piecewise linear in time, held constant after the last knot.

Every profile reduces to knots (t_k [s], Omega_k [rad/s]); the integrator lands exactly on each
knot (the angular acceleration jumps there). The rotor angle phi(t) = integral of Omega is exact
(piecewise quadratic).

Speeds are angular speeds in rad/s (the Python API is SI throughout); from Hz or rpm convert
with `hz(f)` / `rpm(n)`: ``LinearProfile(hz(1000.0), hz(3000.0), 0.5)``. Only `describe()` (a
label) shows Hz.
"""
from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from .._args import as_float, as_float_array
from ..errors import AnalysisInputError

TWO_PI = 2.0 * math.pi


from ..units import hz, rpm, to_hz  # noqa: F401  (re-exported: turbodyn.transient.hz)


class SpeedProfile(ABC):
    """Base class: subclasses provide `knots(duration_s) -> (t [s], omega [rad/s])`."""

    @abstractmethod
    def knots(self, duration_s: float) -> tuple[np.ndarray, np.ndarray]:
        """Knot times [s] and rotor speeds [rad/s] of the piecewise-linear profile."""

    @abstractmethod
    def describe(self) -> str:
        """One line for logs and provenance."""

    # numpy evaluation (post-processing, tests)
    def arrays(self, duration_s: float):
        """Knots with the rotor angle: (t, omega, phi), extended by one constant piece."""
        t, w = self.knots(duration_s)
        t = np.asarray(t, dtype=float)
        w = np.asarray(w, dtype=float)
        t_end = max(t[-1], duration_s)
        t = np.append(t, t_end + max(1.0, 10.0 * t_end))
        w = np.append(w, w[-1])
        phi = np.zeros_like(t)
        phi[1:] = np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))
        return t, w, phi

    def speed_rad_s(self, t, duration_s: float):
        tk, wk, _ = self.arrays(duration_s)
        return np.interp(t, tk, wk)

    def angle_rad(self, t, duration_s: float):
        tk, wk, pk = self.arrays(duration_s)
        t = np.asarray(t, dtype=float)
        s = np.clip(np.searchsorted(tk, t, side="right") - 1, 0, tk.size - 2)
        dt = t - tk[s]
        wd = (wk[s + 1] - wk[s]) / (tk[s + 1] - tk[s])
        return pk[s] + wk[s] * dt + 0.5 * wd * dt * dt

    def acceleration_rad_s2(self, t, duration_s: float):
        tk, wk, _ = self.arrays(duration_s)
        t = np.asarray(t, dtype=float)
        s = np.clip(np.searchsorted(tk, t, side="right") - 1, 0, tk.size - 2)
        return (wk[s + 1] - wk[s]) / (tk[s + 1] - tk[s])


def _check_speed(v, name):
    v = as_float(v, name, "rad/s")
    if not math.isfinite(v) or v < 0:
        raise AnalysisInputError(f"{name}: rotor speed must be finite and >= 0 rad/s (got {v})")
    return v


@dataclass(frozen=True)
class ConstantSpeed(SpeedProfile):
    """Constant rotor speed `omega_rad_s` [rad/s]."""

    omega_rad_s: float

    def __post_init__(self):
        _check_speed(self.omega_rad_s, "omega_rad_s")

    def knots(self, duration_s):
        w = float(self.omega_rad_s)
        return np.array([0.0, max(duration_s, 1e-12)]), np.array([w, w])

    def describe(self):
        return f"constant {to_hz(self.omega_rad_s):g} Hz"


@dataclass(frozen=True)
class LinearProfile(SpeedProfile):
    """Linear run-up (or run-down) from `start_rad_s` to `end_rad_s` [rad/s] over `ramp_s`
    seconds, starting at `t_start_s` (constant before and after)."""

    start_rad_s: float
    end_rad_s: float
    ramp_s: float
    t_start_s: float = 0.0

    def __post_init__(self):
        _check_speed(self.start_rad_s, "start_rad_s")
        _check_speed(self.end_rad_s, "end_rad_s")
        if not (math.isfinite(as_float(self.ramp_s, "ramp_s", "s")) and self.ramp_s > 0):
            raise AnalysisInputError(f"ramp_s: must be finite and > 0 s (got {self.ramp_s})")
        if not (math.isfinite(as_float(self.t_start_s, "t_start_s", "s"))
                and self.t_start_s >= 0):
            raise AnalysisInputError(f"t_start_s: must be finite and >= 0 s (got {self.t_start_s})")

    def knots(self, duration_s):
        t = [0.0]
        w = [float(self.start_rad_s)]
        if self.t_start_s > 0:
            t.append(self.t_start_s)
            w.append(float(self.start_rad_s))
        t.append(self.t_start_s + self.ramp_s)
        w.append(float(self.end_rad_s))
        return np.array(t), np.array(w)

    def describe(self):
        return (f"linear {to_hz(self.start_rad_s):g} Hz -> {to_hz(self.end_rad_s):g} Hz over "
                f"{self.ramp_s:g} s"
                + (f" from t = {self.t_start_s:g} s" if self.t_start_s else ""))


@dataclass(frozen=True)
class TableProfile(SpeedProfile):
    """Piecewise-linear table of (time [s], speed [rad/s]); times strictly increasing from 0."""

    times_s: tuple
    speeds_rad_s: tuple

    def __post_init__(self):
        t = as_float_array(self.times_s, "TableProfile.times_s", "s")
        w = as_float_array(self.speeds_rad_s, "TableProfile.speeds_rad_s", "rad/s")
        if t.ndim != 1 or t.shape != w.shape or t.size < 1:
            raise AnalysisInputError("TableProfile: times_s and speeds_rad_s must be 1-D of equal "
                                     f"length >= 1 (got {t.shape} and {w.shape})")
        if t[0] != 0.0:
            raise AnalysisInputError(f"TableProfile: the first time must be 0 s (got {t[0]})")
        if not np.all(np.isfinite(t)):
            raise AnalysisInputError(f"TableProfile: times_s must be finite (got "
                                     f"{float(t[~np.isfinite(t)][0])!r} s)")
        if np.any(np.diff(t) <= 0):
            raise AnalysisInputError("TableProfile: times_s must be strictly increasing")
        for v in w:
            _check_speed(v, "TableProfile.speeds_rad_s")
        object.__setattr__(self, "times_s", tuple(float(x) for x in t))
        object.__setattr__(self, "speeds_rad_s", tuple(float(x) for x in w))

    def knots(self, duration_s):
        t = np.asarray(self.times_s)
        w = np.asarray(self.speeds_rad_s)
        if t.size == 1:
            return np.array([0.0, max(duration_s, 1e-12)]), np.array([w[0], w[0]])
        return t, w

    def describe(self):
        return "table " + ", ".join(f"({t:g} s, {to_hz(w):g} Hz)"
                                    for t, w in zip(self.times_s, self.speeds_rad_s))
