"""Figures of the study summary that compare the cases (the per-case figures are in `plot`).

Each function takes the datasets of the cases (label -> dataset) and returns a Figure; nothing
here computes physics. House style from `turbodyn.plot._style`.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import FuncFormatter

from ..plot._style import (UNSTABLE_FILL, new_figure, series_colors, speed_rpm_of, speed_scale,
                           styled)
from .compare import TableMatch

BEARING_STYLE = ("-", (0, (5, 2.5)), ":", "-.")


def _case_colors(n: int) -> list:
    return series_colors(n)


@styled
def plot_campbell_overlay(cases: Mapping[str, object], *, max_frequency_hz: float = 700.0,
                          title: str | None = None) -> Figure:
    """Low-frequency Campbell branches of every case on one diagram, and the least damped mode.

    Top: damped frequency of every tracked branch that stays below `max_frequency_hz`, one
    colour per case; unstable stretches (log dec < 0) drawn thick. Bottom: the smallest
    logarithmic decrement over the tracked modes at each speed (below 0: unstable).
    """
    colors = _case_colors(len(cases))
    fig = new_figure(7.6, 7.0)
    ax, axl = fig.subplots(2, 1, sharex=True, height_ratios=(2.0, 1.0))
    rpm_max = max(float(np.nanmax(speed_rpm_of(ds))) for ds in cases.values())
    div, xlabel = speed_scale(rpm_max)
    handles = []
    ld_lo, ld_hi = 0.0, 0.0
    widths = _widths(len(cases))
    for (label, ds), col, lw in zip(cases.items(), colors, widths):
        xs = speed_rpm_of(ds) / div
        f = ds["frequency_hz"].transpose("speed", "mode").values
        ld = ds["log_decrement"].transpose("speed", "mode").values
        unstable = ld < 0
        for k in range(f.shape[1]):
            if not np.any(np.isfinite(f[:, k])) or np.nanmin(f[:, k]) > max_frequency_hz:
                continue
            ax.plot(xs, f[:, k], color=col, lw=0.45 * lw, alpha=0.9)
            fu = np.where(unstable[:, k], f[:, k], np.nan)
            ax.plot(xs, fu, color=col, lw=1.3 * lw, alpha=0.5, solid_capstyle="butt")
        with np.errstate(invalid="ignore"):
            mind = np.nanmin(np.where(np.isfinite(ld), ld, np.nan), axis=1)
        axl.plot(xs, mind, color=col, lw=0.7 * lw)
        fin = mind[np.isfinite(mind)]
        if fin.size:
            ld_lo, ld_hi = min(ld_lo, float(fin.min())), max(ld_hi, float(fin.max()))
        handles.append(Line2D([], [], color=col, lw=1.8, label=label))
    xx = np.linspace(0, rpm_max, 50)
    ax.plot(xx / div, xx / 60.0, color="#555555", lw=1.0, ls=(0, (5, 3)))
    ax.set_ylim(0, max_frequency_hz)
    ax.set_xlim(0, rpm_max / div)
    ax.set_ylabel("Frequency [Hz]")
    pad = 0.08 * ((ld_hi - ld_lo) or 1.0)
    axl.set_ylim(ld_lo - pad, ld_hi + pad)
    axl.axhspan(ld_lo - pad, 0.0, color=UNSTABLE_FILL, alpha=0.10, lw=0)
    axl.axhline(0.0, color="black", lw=0.8)
    axl.set_ylabel("Smallest log dec [–]")
    axl.set_xlabel(xlabel)
    handles += [Line2D([], [], color="#777777", lw=3.2, alpha=0.55, label="unstable (log dec < 0)"),
                Line2D([], [], color="#555555", lw=1.0, ls=(0, (5, 3)), label="1X")]
    fig.legend(handles=handles, loc="outside lower center", ncols=3)
    fig.suptitle(title or f"Campbell diagrams of the four cases (branches below "
                          f"{max_frequency_hz:g} Hz)")
    return fig


@styled
def plot_equilibrium_overlay(cases: Mapping[str, object], *, petroff_ratio: float | None = None,
                             curve_labels: Mapping[tuple[str, str], str] | None = None,
                             color_keys: Mapping[tuple[str, str], str] | None = None,
                             title: str | None = None) -> Figure:
    """Inner / outer eccentricity ratio, ring speed ratio and power loss of every case.

    One curve per bearing and distinct result: where several cases give the same curves for a
    bearing (e.g. the bearing has the same oil in both) it is drawn once and labelled by
    `curve_labels[(case, bearing)]` (default 'bearing: case, case'). Line style per bearing.
    `color_keys[(case, bearing)]`: curves with the same key share a colour (default: one
    colour per curve). `petroff_ratio`: the concentric (Petroff) ring speed ratio (dotted).
    """
    panels = (("inner_eccentricity_ratio", "Inner-film eccentricity ratio [–]"),
              ("outer_eccentricity_ratio", "Outer-film eccentricity ratio [–]"),
              ("ring_speed_ratio", "Ring speed ratio Ω_r / Ω_j [–]"),
              ("power_loss_w", "Power loss per bearing [W]"))
    names = [v for v, _ in panels]
    curves: list[dict] = []  # {bearing, x, values (4, S), cases}
    for label, ds in cases.items():
        x = speed_rpm_of(ds)
        for j, b in enumerate(str(v) for v in ds["bearing"].values):
            vals = np.stack([ds[v].transpose("speed", "bearing").values[:, j] if v in ds
                             else np.full(x.size, np.nan) for v in names])
            for c in curves:
                if (c["bearing"] == b and c["x"].shape == x.shape and np.allclose(c["x"], x)
                        and np.allclose(c["values"], vals, rtol=1e-9, atol=0, equal_nan=True)):
                    c["cases"].append(label)
                    break
            else:
                curves.append({"bearing": b, "x": x, "values": vals, "cases": [label]})
    bearings = list(dict.fromkeys(c["bearing"] for c in curves))
    if color_keys is not None:
        keys = [color_keys.get((c["cases"][0], c["bearing"]), str(i)) for i, c in enumerate(curves)]
        uniq = list(dict.fromkeys(keys))
        pal = series_colors(len(uniq))
        colors = [pal[uniq.index(k)] for k in keys]
    else:
        colors = series_colors(len(curves))
    fig = new_figure(9.0, 6.6)
    axes = fig.subplots(2, 2, sharex=True)
    rpm_max = max(float(np.nanmax(c["x"])) for c in curves)
    div, xlabel = speed_scale(rpm_max)
    handles = []
    for c, col in zip(curves, colors):
        ls = BEARING_STYLE[bearings.index(c["bearing"]) % len(BEARING_STYLE)]
        for k, (ax, (_, ylabel)) in enumerate(zip(axes.flat, panels)):
            ax.plot(c["x"] / div, c["values"][k], color=col, lw=1.8, ls=ls)
            ax.set_ylabel(ylabel)
        if curve_labels is not None:
            lab = curve_labels.get((c["cases"][0], c["bearing"]), c["bearing"])
        else:
            lab = f"{c['bearing']}: " + ", ".join(c["cases"])
        handles.append(Line2D([], [], color=col, lw=1.8, ls=ls, label=lab))
    if petroff_ratio is not None:
        axes[1, 0].axhline(petroff_ratio, color="#555555", lw=1.0, ls=":")
        axes[1, 0].annotate(f"dotted: Petroff (concentric) ratio {petroff_ratio:.3f}",
                            (0.97, 0.05), xycoords="axes fraction", ha="right", va="bottom",
                            fontsize=9, color="#555555")
    for ax in axes[1]:
        ax.set_xlabel(xlabel)
    for ax in axes.flat:
        ax.set_xlim(0, rpm_max / div)
    for ax in axes[0]:
        ax.set_ylim(0, 1)
    axes[1, 1].set_ylim(bottom=0)
    fig.legend(handles=handles, loc="outside lower center", ncols=2)
    fig.suptitle(title or "Static equilibrium of the floating ring bearings")
    return fig


@styled
def plot_table_match(matches: Mapping[str, TableMatch], *, title: str | None = None) -> Figure:
    """Left: matching score against rotor speed per case (best speed marked). Right: our
    frequency / tabled frequency for each tabled mode at each case's best speed (log scale)."""
    colors = _case_colors(len(matches))
    fig = new_figure(10.0, 4.6)
    ax, axr = fig.subplots(1, 2, width_ratios=(1.15, 1.0))
    rpm_max = max(float(np.nanmax(m.speeds_rpm)) for m in matches.values())
    div, xlabel = speed_scale(rpm_max)
    n_rows = max(m.table_hz.size for m in matches.values())
    width = 0.8 / max(len(matches), 1)
    for i, ((label, m), col) in enumerate(zip(matches.items(), colors)):
        sc = np.where(np.isfinite(m.score), m.score, np.nan)
        ax.plot(m.speeds_rpm / div, 100 * sc, color=col, lw=1.5, label=label)
        ax.plot([m.best_speed_rpm / div], [100 * m.best_score], "o", color=col, ms=7,
                mec="black", mew=0.8, zorder=5)
        ratio = m.best_matched_hz / m.table_hz
        x = np.arange(1, m.table_hz.size + 1) + (i - (len(matches) - 1) / 2) * width
        axr.plot(x, ratio, "o", color=col, ms=6, mec="black", mew=0.5,
                 label=f"{label} @ {m.best_speed_rpm / 1e3:.0f} krpm")
    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(FuncFormatter(_pct_label))
    ax.yaxis.set_minor_formatter(FuncFormatter(lambda v, _: ""))
    ax.set_xlabel(xlabel)
    ax.set_ylabel("Median |relative difference| [%]")
    ax.set_title("Match to the dissertation tables vs rotor speed", fontsize=10.5)
    ax.set_xlim(0, rpm_max / div)
    axr.axhline(1.0, color="black", lw=0.9)
    axr.axhspan(0.9, 1.1, color="#009E73", alpha=0.10, lw=0)
    axr.set_yscale("log")
    axr.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axr.set_xticks(np.arange(1, n_rows + 1))
    axr.set_xlabel("Tabled mode (Tables 4-1..4-4, row)")
    axr.set_ylabel("Ours / dissertation [–]")
    axr.set_title("At each case's best-matching speed (band: ±10 %)", fontsize=10.5)
    handles = [Line2D([], [], color=c, lw=1.8, label=l) for l, c in zip(matches, colors)]
    handles.append(Line2D([], [], color="#777777", marker="o", mec="black", ls="none",
                          label="best-matching speed"))
    fig.legend(handles=handles, loc="outside lower center", ncols=3)
    fig.suptitle(title or "Our natural frequencies against the dissertation's Tables 4-1..4-4")
    return fig


def _pct_label(v, _pos) -> str:
    return f"{v:g} %"


def _widths(n: int) -> list[float]:
    """Line widths that decrease case by case, so that coinciding curves stay visible."""
    return list(np.linspace(3.4, 1.2, n)) if n > 1 else [1.6]


def speeds_label(speeds_rpm: Sequence[float]) -> str:
    return ", ".join(f"{s / 1e3:g} krpm" for s in speeds_rpm)
