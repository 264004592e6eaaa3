"""Undamped critical speed map: 1X critical speeds against the bearing stiffness.

Input: the dataset of `turbodyn.analysis.critical_map.critical_speed_map` (dims stiffness
[N/m], mode; variables forward_critical_speed_rpm, backward_critical_speed_rpm and/or
critical_speed_rpm). Log-log axes, forward criticals solid, backward dashed, one colour per
mode; the rigid-support asymptotes show where the curves flatten.
"""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ._style import new_figure, series_colors, styled


@styled
def plot_critical_map(ds, *, title: str | None = None, figsize=(7.0, 5.0)) -> Figure:
    """Critical speeds [rpm] against isotropic bearing stiffness [N/m] on log-log axes."""
    fig = new_figure(*figsize)
    ax = fig.add_subplot()
    k = np.asarray(ds["stiffness"].values, float)
    modes = np.asarray(ds["mode"].values)
    colors = series_colors(len(modes))
    have_fb = "forward_critical_speed_rpm" in ds and "backward_critical_speed_rpm" in ds
    for i, m in enumerate(modes):
        if have_fb:
            f = np.asarray(ds["forward_critical_speed_rpm"].isel(mode=i).values, float)
            b = np.asarray(ds["backward_critical_speed_rpm"].isel(mode=i).values, float)
            ax.plot(k, f, color=colors[i], lw=2.0, label=f"mode {int(m)}")
            ax.plot(k, b, color=colors[i], lw=1.5, ls="--")
        else:
            c = np.asarray(ds["critical_speed_rpm"].isel(mode=i).values, float)
            ax.plot(k, c, color=colors[i], lw=2.0, label=f"mode {int(m)}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Bearing stiffness (isotropic, every bearing) [N/m]")
    ax.set_ylabel("Critical speed [rpm]")
    ax.grid(True, which="major", alpha=0.5)
    ax.grid(True, which="minor", alpha=0.15)
    handles, labels = ax.get_legend_handles_labels()
    if have_fb:
        handles += [Line2D([], [], color="0.3", lw=2.0),
                    Line2D([], [], color="0.3", lw=1.5, ls="--")]
        labels += ["forward whirl", "backward whirl"]
    ax.legend(handles, labels, loc="upper left", fontsize=10, ncols=2, frameon=True)
    name = ds.attrs.get("model_name", "")
    ax.set_title(title or f"Undamped critical speed map{': ' + name if name else ''}")
    return fig
