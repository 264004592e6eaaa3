"""Once-per-revolution (Poincare) sampling and bifurcation diagrams.

The section samples the motion at the instants where the unwrapped rotor angle reaches
theta_k = 2 pi k + phase0. The instants come from inverting theta(t) by linear interpolation
(theta is smooth; the error is alpha dt^2 / 8 for an angular acceleration alpha), the motion at
those instants from 4-point (cubic Lagrange) interpolation of the uniformly sampled signal, whose
error is O((w dt)^4): < 6e-6 of the amplitude at 50 samples per period, so a synchronous orbit
collapses to one point and a quasi-periodic one to a closed curve.

A period-1 (synchronous) response gives one point, period-n gives n points, quasi-periodic
motion (two incommensurate frequencies, e.g. 1X plus film whirl) a closed curve, chaos a
scattered set (Adiletta, Guido & Rossi 1996 use exactly these maps for floating ring bearings).
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from ..errors import AnalysisInputError
from . import _dataset as _d

DIRECTIONS = ("x", "y", "r")


def _cubic_interp(tq: np.ndarray, t0: float, dt: float, y: np.ndarray) -> np.ndarray:
    """4-point Lagrange interpolation of uniformly sampled y (t_n = t0 + n dt) at tq."""
    n = y.size
    if n < 4:
        return np.interp(tq, t0 + dt * np.arange(n), y)
    s = (np.asarray(tq) - t0) / dt
    i = np.clip(np.floor(s).astype(int), 1, n - 3)
    u = s - i
    w_m1 = -u * (u - 1.0) * (u - 2.0) / 6.0
    w_0 = (u + 1.0) * (u - 1.0) * (u - 2.0) / 2.0
    w_1 = -(u + 1.0) * u * (u - 2.0) / 2.0
    w_2 = (u + 1.0) * u * (u - 1.0) / 6.0
    return w_m1 * y[i - 1] + w_0 * y[i] + w_1 * y[i + 1] + w_2 * y[i + 2]


def _derivative(v: np.ndarray, dt: float) -> np.ndarray:
    """dv/dt of uniform samples: 5-point central differences (error (w dt)^4 / 30), 2nd-order
    one-sided ones at the two ends of each side."""
    if v.size < 3:
        return np.zeros_like(v)
    d = np.gradient(v, dt, edge_order=2)
    if v.size >= 5:
        d[2:-2] = (v[:-4] - 8.0 * v[1:-3] + 8.0 * v[3:-1] - v[4:]) / (12.0 * dt)
    return d


def poincare_section(ds: xr.Dataset, node: int | None = None, direction: str = "x", *,
                     signal: str = "rotor", bearing=None, phase0_rad: float = 0.0,
                     t0: float | None = None, t1: float | None = None) -> xr.Dataset:
    """Once-per-revolution samples of a node (or film) motion.

    Parameters
    ----------
    ds : xarray.Dataset
        Run-up or constant-speed run with ``rotor_angle_rad`` (else the angle is integrated from
        ``speed_hz``), uniformly sampled, rotor angle increasing.
    node : int, optional
        Rotor node (1..N) for ``signal='rotor'``.
    direction : {'x', 'y', 'r'}
        Coordinate reported as ``value_m`` / ``velocity_m_s``: x, y, or r = distance from the
        mean position of the window.
    signal : {'rotor', 'inner_film', 'outer_film'}
        As in `turbodyn.post.waterfall.waterfall`.
    bearing : str or int, optional
        Bearing of a film signal.
    phase0_rad : float
        Section phase: samples at rotor angle 2 pi k + phase0_rad [rad].
    t0, t1 : float, optional
        Time window [s]; None: the whole run.

    Returns
    -------
    xarray.Dataset
        dim ``revolution`` (coordinate k); coords ``time_s`` [s], ``speed_hz`` [Hz],
        ``rotor_angle_rad``; variables ``x_m``, ``y_m`` [m], ``value_m`` [m] (the chosen
        direction) and ``velocity_m_s`` [m/s] (its time derivative, from 5-point central
        differences);
        attrs ``orbit_size_m`` (largest distance of the window's samples from their mean, the
        scale for `poincare_period`), ``direction``, ``phase0_rad``, ``where``.
    """
    if direction not in DIRECTIONS:
        raise AnalysisInputError(
            f"unknown direction {direction!r}: expected one of {', '.join(map(repr, DIRECTIONS))}")
    ds = _d.uniform(ds)
    fs = _d.sample_rate_hz(ds)
    x, y, where = _d.signal_xy(ds, signal, node, bearing)
    s = _d.time_window(ds, t0, t1)
    t = _d.time_s(ds)[s]
    th = _d.rotor_angle_rad(ds)[s]
    x, y = x[s], y[s]
    if np.any(np.diff(th) <= 0):
        raise AnalysisInputError("a Poincare section needs a strictly increasing rotor angle "
                                 "(positive rotor speed) over the window")
    dt = 1.0 / fs
    two_pi = 2.0 * np.pi
    k = np.arange(np.ceil((th[0] - phase0_rad) / two_pi),
                  np.floor((th[-1] - phase0_rad) / two_pi) + 1).astype(int)
    th_k = two_pi * k + phase0_rad
    t_k = np.interp(th_k, th, t)
    xc, yc = x.mean(), y.mean()
    r = np.hypot(x - xc, y - yc)
    v = {"x": x, "y": y, "r": r}[direction]
    dv = _derivative(v, dt)
    sp = _d.speed_hz(ds)[s] if "speed_hz" in ds.variables else np.gradient(th, dt) / two_pi
    xk = _cubic_interp(t_k, t[0], dt, x)
    yk = _cubic_interp(t_k, t[0], dt, y)
    vk = (np.hypot(xk - xc, yk - yc) if direction == "r"
          else _cubic_interp(t_k, t[0], dt, v))
    return xr.Dataset(
        {"x_m": ("revolution", xk, {"units": "m"}),
         "y_m": ("revolution", yk, {"units": "m"}),
         "value_m": ("revolution", vk, {"units": "m", "long_name": f"{direction} at section"}),
         "velocity_m_s": ("revolution", _cubic_interp(t_k, t[0], dt, dv), {"units": "m/s"})},
        coords={"revolution": k,
                "time_s": ("revolution", t_k, {"units": "s"}),
                "speed_hz": ("revolution", np.interp(t_k, t, sp), {"units": "Hz"}),
                "rotor_angle_rad": ("revolution", th_k, {"units": "rad"})},
        attrs={"where": where, "direction": direction, "phase0_rad": float(phase0_rad),
               "orbit_size_m": float(r.max()) if r.size else 0.0},
    )


def poincare_period(section: xr.Dataset, rtol: float = 1e-3, max_period: int = 16) -> int | None:
    """Smallest n such that the section repeats every n revolutions, or None.

    Parameters
    ----------
    section : xarray.Dataset
        Output of `poincare_section` (needs at least 2 max_period points to decide).
    rtol : float
        Points k and k + n coincide if their (x, y) distance is at most rtol x orbit_size_m.
    max_period : int
        Largest period tried.

    Returns
    -------
    int or None
        1 for a synchronous (period-1) response, n for period-n, None if no period up to
        `max_period` fits (quasi-periodic or chaotic motion, or too few points).
    """
    p = np.stack([section["x_m"].values, section["y_m"].values], axis=1)
    tol = rtol * float(section.attrs.get("orbit_size_m", 0.0) or np.ptp(p, axis=0).max())
    for n in range(1, max_period + 1):
        if p.shape[0] < 2 * n:
            return None
        if np.max(np.linalg.norm(p[n:] - p[:-n], axis=1)) <= tol:
            return n
    return None


def bifurcation_diagram(source: xr.Dataset | Sequence[xr.Dataset], node: int | None = None,
                        direction: str = "x", *, signal: str = "rotor", bearing=None,
                        phase0_rad: float = 0.0,
                        discard_fraction: float | None = None) -> xr.Dataset:
    """Poincare points vs rotor speed, from one run-up or from constant-speed runs.

    Parameters
    ----------
    source : xarray.Dataset or sequence of xarray.Dataset
        One run-up (each once-per-revolution point is placed at the instantaneous rotor speed)
        or a list of constant-speed runs (each run's points at their own speed).
    node, direction, signal, bearing, phase0_rad
        As in `poincare_section`.
    discard_fraction : float, optional
        Leading fraction of each run dropped as transient: default 0 for a single run-up,
        0.5 for a list of constant-speed runs.

    Returns
    -------
    xarray.Dataset
        dim ``point``; coords ``speed_hz`` [Hz], ``time_s`` [s], ``run`` (index of the source
        run); variables ``value_m`` [m] (the chosen direction), ``x_m``, ``y_m`` [m].
    """
    runs = [source] if isinstance(source, xr.Dataset) else list(source)
    if not runs:
        raise AnalysisInputError("bifurcation_diagram needs at least one dataset")
    if discard_fraction is None:
        discard_fraction = 0.0 if isinstance(source, xr.Dataset) else 0.5
    if not 0.0 <= discard_fraction < 1.0:
        raise AnalysisInputError(
            f"discard_fraction must satisfy 0 <= discard_fraction < 1 (got {discard_fraction!r})")
    parts = []
    for i, ds in enumerate(runs):
        t = _d.time_s(ds)
        t0 = t[0] + discard_fraction * (t[-1] - t[0])
        sec = poincare_section(ds, node, direction, signal=signal, bearing=bearing,
                               phase0_rad=phase0_rad, t0=t0)
        parts.append((i, sec))
    cat = lambda name: np.concatenate([sec[name].values for _, sec in parts])  # noqa: E731
    run = np.concatenate([np.full(sec.sizes["revolution"], i) for i, sec in parts])
    return xr.Dataset(
        {"value_m": ("point", cat("value_m"), {"units": "m"}),
         "x_m": ("point", cat("x_m"), {"units": "m"}),
         "y_m": ("point", cat("y_m"), {"units": "m"})},
        coords={"speed_hz": ("point", cat("speed_hz"), {"units": "Hz"}),
                "time_s": ("point", cat("time_s"), {"units": "s"}),
                "run": ("point", run)},
        attrs={"direction": direction, "phase0_rad": float(phase0_rad),
               "discard_fraction": float(discard_fraction),
               "where": parts[0][1].attrs["where"]},
    )
