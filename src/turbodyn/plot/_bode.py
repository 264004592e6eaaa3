"""Bode plots of the unbalance response: magnitude [µm] and phase [deg] against rotor speed.

Input: the dataset of `turbodyn.analysis.unbalance` (docs/datasets.md): dims (speed, node,
direction), `amplitude_m`, `phase_deg` (speed, node, direction), optionally `semi_major_m`
(speed, node).
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ._style import (HARMONIC_COLOR, length_scale, new_figure, series_colors, speed_rpm_of,
                     speed_scale, styled)

DIRECTION_STYLE = {"x": "-", "y": (0, (5, 2.5))}
DIRECTION_LABEL = {"x": "x (horizontal)", "y": "y (vertical)"}


def _nodes(ds, nodes) -> tuple[list[int], list[int]]:
    labels = [int(n) for n in ds["node"].values]
    if nodes is None:
        return list(range(len(labels))), labels
    return [labels.index(int(n)) for n in np.atleast_1d(nodes)], labels


def wrapped_phase(deg: np.ndarray) -> np.ndarray:
    """Phase wrapped to (-180, 180] with NaN inserted at the jumps (so lines break there)."""
    p = (np.asarray(deg, float) + 180.0) % 360.0 - 180.0
    p = np.where(p == -180.0, 180.0, p)
    out = p.copy()
    jump = np.abs(np.diff(p)) > 180.0
    out[1:][jump] = np.nan  # the sample after a jump starts a new piece; keep the lines short
    return out


def _node_label(ds, i: int, labels) -> str:
    z = None
    for name in ("z_m", "node_z_m"):
        if name in ds.coords:
            z = float(ds[name].values[i])
    return f"node {labels[i]}" + (f" (z = {z * 1e3:.4g} mm)" if z is not None else "")


def _title(ds, what: str) -> str:
    name = ds.attrs.get("model_name", "")
    return f"{what}: {name}" if name else what


def _limit_decades(ax, decades: float | None) -> None:
    """Lower the log axis' bottom to at most `decades` below the largest plotted value."""
    if decades is None:
        return
    top = max((np.nanmax(ln.get_ydata()) for ln in ax.lines
               if np.any(np.isfinite(ln.get_ydata()))), default=np.nan)
    if np.isfinite(top) and top > 0:
        lo, _ = ax.get_ylim()
        ax.set_ylim(max(lo, top * 10.0 ** (-decades)), top * 1.6)


def _mark_speeds(axes, speeds_rpm, div):
    for s in np.atleast_1d(speeds_rpm if speeds_rpm is not None else []):
        for a in axes:
            a.axvline(float(s) / div, color=HARMONIC_COLOR, lw=0.9, ls=":", zorder=1)


def _axes(ds, speed_unit, amplitude_unit, nodes):
    """The speed divisor, axis values and label, the length scale and its label, the nodes
    shown, their labels and colours: shared by both response figures."""
    rpm = speed_rpm_of(ds)
    div, xlabel = speed_scale(np.nanmax(rpm), speed_unit)
    ldiv, lunit = length_scale(amplitude_unit)
    sel, labels = _nodes(ds, nodes)
    return div, rpm / div, xlabel, ldiv, lunit, sel, labels, series_colors(len(labels))


@styled
def plot_bode(ds, nodes=None, *, directions: Sequence[str] = ("x", "y"),
              speed_unit: str = "auto", amplitude_unit: str = "um", unwrap: bool = False,
              critical_speeds_rpm=None, decades: float | None = 4.0,
              title: str | None = None,
              figsize: tuple[float, float] = (7.5, 6.8)) -> Figure:
    """Magnitude (log scale) and phase of the unbalance response per node and direction.

    Colour per node; x solid, y dashed. `unwrap=True` unwraps the phase along speed instead of
    wrapping it into (-180, 180]. `critical_speeds_rpm` (optional) are drawn as dotted lines.
    `decades` limits the magnitude axis to that many decades below the largest amplitude
    (None: all).
    """
    div, xs, xlabel, ldiv, lunit, sel, labels, colors = _axes(ds, speed_unit, amplitude_unit,
                                                              nodes)
    amp = ds["amplitude_m"].transpose("speed", "node", "direction")
    ph = ds["phase_deg"].transpose("speed", "node", "direction")
    dirs = [str(d) for d in ds["direction"].values]

    fig = new_figure(*figsize)
    axm, axp = fig.subplots(2, 1, sharex=True, height_ratios=(1.6, 1.0))
    for i in sel:
        for d in directions:
            j = dirs.index(d)
            a = amp.values[:, i, j] / ldiv
            a = np.where(a > 0, a, np.nan)
            p = ph.values[:, i, j]
            p = np.degrees(np.unwrap(np.radians(p))) if unwrap else wrapped_phase(p)
            kw = dict(color=colors[i], ls=DIRECTION_STYLE.get(d, ":"), lw=1.5)
            axm.plot(xs, a, **kw)
            axp.plot(xs, p, **kw)
    axm.set_yscale("log")
    _limit_decades(axm, decades)
    axm.set_ylabel(f"Amplitude [{lunit}]")
    axm.grid(True, which="minor", alpha=0.25)
    axp.set_ylabel("Phase [deg]")
    if not unwrap:
        axp.set_ylim(-185, 185)
        axp.set_yticks([-180, -90, 0, 90, 180])
    axp.set_xlabel(xlabel)
    axp.set_xlim(np.nanmin(xs), np.nanmax(xs))
    _mark_speeds((axm, axp), critical_speeds_rpm, div)
    handles = [Line2D([], [], color=colors[i], lw=2.0, label=_node_label(ds, i, labels))
               for i in sel]
    handles += [Line2D([], [], color="#333333", lw=1.5, ls=DIRECTION_STYLE.get(d, ":"),
                       label=DIRECTION_LABEL.get(d, d)) for d in directions]
    if critical_speeds_rpm is not None and np.size(critical_speeds_rpm):
        handles.append(Line2D([], [], color=HARMONIC_COLOR, lw=0.9, ls=":",
                              label="critical speed"))
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 4))
    fig.suptitle(title if title is not None else _title(ds, "Unbalance response"))
    return fig


@styled
def plot_response_amplitude(ds, nodes=None, *, speed_unit: str = "auto", unit: str = "um",
                            log: bool = True, critical_speeds_rpm=None,
                            title: str | None = None,
                            figsize: tuple[float, float] = (7.5, 4.6)) -> Figure:
    """Orbit semi-major axis of the unbalance response against speed, one line per node."""
    div, xs, xlabel, ldiv, lunit, sel, labels, colors = _axes(ds, speed_unit, unit, nodes)
    smaj = ds["semi_major_m"].transpose("speed", "node").values
    fig = new_figure(*figsize)
    ax = fig.subplots()
    for i in sel:
        ax.plot(xs, smaj[:, i] / ldiv, color=colors[i], label=_node_label(ds, i, labels))
    if log:
        ax.set_yscale("log")
        _limit_decades(ax, 4.0)
        ax.grid(True, which="minor", alpha=0.25)
    _mark_speeds((ax,), critical_speeds_rpm, div)
    ax.set_xlim(np.nanmin(xs), np.nanmax(xs))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"Orbit semi-major axis [{lunit}]")
    fig.legend(loc="outside lower center", ncols=min(len(sel), 4))
    fig.suptitle(title if title is not None else _title(ds, "Unbalance response amplitude"))
    return fig
