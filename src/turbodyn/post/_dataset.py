"""Access to the run-up Dataset schema, shared by the post-processing modules.

The run-up Dataset (written by `turbodyn.transient`, documented in docs/runup.md) has one
dimension ``time`` with the coordinates ``time_s``, ``speed_hz`` (rotor speed [Hz]) and
``rotor_angle_rad`` (unwrapped rotor angle [rad]); rotor displacements ``x_m``, ``y_m``
(time, node); per bearing ``ring_x_m``, ``ring_y_m`` (ring centre),
``journal_rel_x_m``, ``journal_rel_y_m`` (journal relative to the ring), ``ring_speed_ratio``,
``housing_x_m``, ``housing_y_m`` (time; optional),
``inner_eccentricity_ratio``, ``outer_eccentricity_ratio`` (time, bearing); attribute
``sample_rate_hz``.

Everything here reads; nothing writes or computes physics. Errors a user can provoke (unknown
node or bearing, a missing variable, non-uniform sampling) raise `AnalysisInputError` with the
name, the value and the rule.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..errors import AnalysisInputError

TIME_DIM = "time"

SIGNALS = {
    # signal name: (x variable, y variable, index dimension, meaning)
    "rotor": ("x_m", "y_m", "node", "rotor node displacement"),
    "ring": ("ring_x_m", "ring_y_m", "bearing", "ring centre (absolute)"),
    "outer_film": ("ring_x_m", "ring_y_m", "bearing", "ring relative to the housing (outer film)"),
    "inner_film": ("journal_rel_x_m", "journal_rel_y_m", "bearing",
                   "journal relative to the ring (inner film)"),
    "journal_rel": ("journal_rel_x_m", "journal_rel_y_m", "bearing",
                    "journal relative to the ring (inner film)"),
}

_UNIFORM_RTOL = 1e-3


def require(ds: xr.Dataset, *names: str, purpose: str) -> None:
    """Raise `AnalysisInputError` naming every variable of `names` that `ds` lacks."""
    missing = [n for n in names if n not in ds.variables]
    if missing:
        raise AnalysisInputError(
            f"{purpose} needs the run-up variable(s) {', '.join(missing)}; the dataset has "
            f"{', '.join(sorted(map(str, ds.variables))) or 'none'}")


def time_s(ds: xr.Dataset) -> np.ndarray:
    """Sample times [s] of a run-up Dataset (coordinate ``time_s``, else ``time``)."""
    for name in ("time_s", TIME_DIM):
        if name in ds.variables:
            t = np.asarray(ds[name].values, dtype=float)
            if t.ndim != 1:
                raise AnalysisInputError(f"{name} must be one-dimensional (got shape {t.shape})")
            return t
    raise AnalysisInputError("the dataset has no time axis: expected a coordinate 'time_s' "
                             "(or 'time') along the dimension 'time'")


def uniform(ds: xr.Dataset) -> xr.Dataset:
    """`ds` without an irregular last sample (a run that stops early ends with a sample at the
    stop time, off the uniform grid, docs/runup.md); unchanged otherwise."""
    t = time_s(ds)
    if t.size >= 3:
        dt = np.diff(t)
        step = (t[-2] - t[0]) / (t.size - 2)
        if (step > 0 and abs(dt[-1] - step) > _UNIFORM_RTOL * step
                and np.max(np.abs(dt[:-1] - step)) <= _UNIFORM_RTOL * step):
            return ds.isel({TIME_DIM: slice(0, t.size - 1)})
    return ds


def sample_rate_hz(ds: xr.Dataset) -> float:
    """Uniform sample rate [Hz]; checks that the time axis is uniform.

    Raises
    ------
    AnalysisInputError
        If fewer than 2 samples, if the time step varies by more than 0.1 %, or if the attribute
        ``sample_rate_hz`` disagrees with the time axis by more than 0.1 %.
    """
    t = time_s(ds)
    if t.size < 2:
        raise AnalysisInputError(f"the run-up needs at least 2 samples (got {t.size})")
    dt = np.diff(t)
    step = (t[-1] - t[0]) / (t.size - 1)
    if step <= 0 or np.max(np.abs(dt - step)) > _UNIFORM_RTOL * step:
        raise AnalysisInputError(
            "spectral post-processing needs uniformly sampled, increasing time_s (time steps "
            f"range {dt.min():.6g} .. {dt.max():.6g} s); resample the run-up first")
    fs = 1.0 / step
    attr = ds.attrs.get("sample_rate_hz")
    if attr is not None and abs(float(attr) - fs) > _UNIFORM_RTOL * fs:
        raise AnalysisInputError(
            f"attribute sample_rate_hz = {float(attr):.6g} Hz disagrees with the time axis "
            f"({fs:.6g} Hz)")
    return fs


def speed_hz(ds: xr.Dataset) -> np.ndarray:
    """Rotor speed [Hz] at every sample."""
    require(ds, "speed_hz", purpose="post-processing")
    return np.asarray(ds["speed_hz"].values, dtype=float)


def rotor_angle_rad(ds: xr.Dataset) -> np.ndarray:
    """Unwrapped rotor angle [rad] at every sample.

    Uses ``rotor_angle_rad`` (unwrapped with `numpy.unwrap` in case it was stored modulo
    2 pi); without it, integrates ``speed_hz`` with the trapezoidal rule from angle 0 at the
    first sample.
    """
    if "rotor_angle_rad" in ds.variables:
        return np.unwrap(np.asarray(ds["rotor_angle_rad"].values, dtype=float))
    t = time_s(ds)
    f = speed_hz(ds)
    inc = 0.5 * (f[1:] + f[:-1]) * np.diff(t)
    return 2.0 * np.pi * np.concatenate([[0.0], np.cumsum(inc)])


def bearing_labels(ds: xr.Dataset) -> list:
    """Labels of the bearings (coordinate ``bearing``, else 0..n-1); [] if there is none."""
    if "bearing" in ds.coords:
        return list(ds["bearing"].values.tolist())
    if "bearing" in ds.sizes:
        return list(range(ds.sizes["bearing"]))
    return []


def _select(da: xr.DataArray, dim: str, label) -> xr.DataArray:
    if dim in da.coords:
        values = da[dim].values.tolist()
        if label not in values:
            raise AnalysisInputError(
                f"unknown {dim} {label!r}: the dataset has {dim} {', '.join(map(repr, values))}")
        return da.sel({dim: label})
    n = da.sizes[dim]
    if not isinstance(label, (int, np.integer)) or not 0 <= label < n:
        raise AnalysisInputError(f"unknown {dim} {label!r}: expected an index 0..{n - 1}")
    return da.isel({dim: int(label)})


def signal_xy(ds: xr.Dataset, signal: str = "rotor", node=None, bearing=None
              ) -> tuple[np.ndarray, np.ndarray, str]:
    """The (x, y) motion [m] of one rotor node or of one bearing film.

    Parameters
    ----------
    ds : xarray.Dataset
        Run-up dataset.
    signal : {'rotor', 'inner_film', 'outer_film', 'ring'}
        'rotor': displacement of rotor node `node` (variables x_m, y_m);
        'inner_film' (alias 'journal_rel'): journal relative to the ring of `bearing`;
        'outer_film': ring relative to the housing (housing_x_m, housing_y_m subtracted when
        present); 'ring': the ring centre itself.
    node : int, optional
        Rotor node number (1..N from the compressor end) for ``signal='rotor'``.
    bearing : str or int, optional
        Bearing label for the film signals; may be omitted if the dataset has one bearing.

    Returns
    -------
    x, y : numpy.ndarray
        Displacements [m], one value per time sample.
    where : str
        Description, e.g. ``"rotor node 3"``.
    """
    if signal not in SIGNALS:
        raise AnalysisInputError(
            f"unknown signal {signal!r}: expected one of {', '.join(map(repr, SIGNALS))}")
    xname, yname, dim, meaning = SIGNALS[signal]
    require(ds, xname, yname, purpose=f"signal {signal!r} ({meaning})")
    label = node if dim == "node" else bearing
    if label is None:
        if dim == "node":
            raise AnalysisInputError("signal 'rotor' needs a node number (node=1..N)")
        labels = bearing_labels(ds)
        if len(labels) != 1:
            raise AnalysisInputError(
                f"signal {signal!r} needs bearing=...: the dataset has bearings "
                f"{', '.join(map(repr, labels))}")
        label = labels[0]
    if dim == "bearing" and node is not None:
        raise AnalysisInputError(f"signal {signal!r} is selected by bearing, not by node "
                                 f"(got node={node!r})")
    x = np.asarray(_select(ds[xname], dim, label).values, dtype=float)
    y = np.asarray(_select(ds[yname], dim, label).values, dtype=float)
    if signal in ("outer_film", "ring") and "housing_x_m" in ds.variables:
        if signal == "outer_film":  # the outer film lies between ring and (moving) housing
            x = x - np.asarray(ds["housing_x_m"].values, dtype=float)
            y = y - np.asarray(ds["housing_y_m"].values, dtype=float)
    if dim == "bearing" and not np.any(np.isfinite(x)):
        raise AnalysisInputError(
            f"bearing {label!r} has no {meaning} (all NaN: no floating ring?)")
    where = f"rotor node {label}" if dim == "node" else f"{meaning}, bearing {label}"
    return x, y, where


def per_bearing(ds: xr.Dataset, name: str) -> np.ndarray | None:
    """Variable `name` as a (time, bearing) array, or None if absent."""
    if name not in ds.variables:
        return None
    da = ds[name]
    if "bearing" not in da.dims:
        return np.asarray(da.values, dtype=float)[:, None]
    return np.asarray(da.transpose(TIME_DIM, "bearing").values, dtype=float)


def time_window(ds: xr.Dataset, t0: float | None, t1: float | None) -> slice:
    """Index slice of the samples with t0 <= time_s <= t1 (None: open end)."""
    t = time_s(ds)
    lo = 0 if t0 is None else int(np.searchsorted(t, t0 - 1e-12 * max(1.0, abs(t0)), "left"))
    hi = t.size if t1 is None else int(np.searchsorted(t, t1 + 1e-12 * max(1.0, abs(t1)), "right"))
    if hi - lo < 2:
        raise AnalysisInputError(
            f"the time window [{t0}, {t1}] s holds {max(hi - lo, 0)} sample(s); the run spans "
            f"{t[0]:.6g} .. {t[-1]:.6g} s")
    return slice(lo, hi)
