"""Campbell diagram: damped natural frequencies against rotor speed, coloured by whirl.

Input: the dataset of `turbodyn.analysis.campbell` (docs/datasets.md): dims (speed, mode),
`frequency_hz`, `log_decrement`, `whirl` ('forward' | 'backward' | 'mixed'), `stable`;
optionally `critical_speeds_rpm` (critical) with `critical_frequency_hz` and
`critical_harmonic` (or `harmonic`), and `instability_onset_rpm` (attribute or variable; NaN
or absent when the rotor stays stable).
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ._style import (CRITICAL_STYLE, HARMONIC_COLOR, ONSET_COLOR, UNSTABLE_FILL, UNSTABLE_STYLE,
                     fmt_speed, new_figure, speed_rpm_of, speed_scale, styled, whirl_color,
                     whirl_handles)


def whirl_segments(x: np.ndarray, y: np.ndarray, whirl: np.ndarray) -> tuple[list, list]:
    """Split a polyline into runs of equal whirl; a change of whirl falls halfway between points.

    Returns (segments, whirls): each segment an (n, 2) array for a LineCollection.
    """
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    whirl = np.asarray(whirl).astype(str)
    ok = np.isfinite(x) & np.isfinite(y)
    segments, labels = [], []
    i, n = 0, len(x)
    while i < n:
        if not ok[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and ok[j + 1] and whirl[j + 1] == whirl[i]:
            j += 1
        pts = [(x[k], y[k]) for k in range(i, j + 1)]
        if i > 0 and ok[i - 1]:  # start halfway from the previous point
            pts.insert(0, (0.5 * (x[i - 1] + x[i]), 0.5 * (y[i - 1] + y[i])))
        if j + 1 < n and ok[j + 1]:  # end halfway to the next point
            pts.append((0.5 * (x[j] + x[j + 1]), 0.5 * (y[j] + y[j + 1])))
        if len(pts) >= 2:
            segments.append(np.asarray(pts))
            labels.append(whirl[i])
        i = j + 1
    return segments, labels


def _add_whirl_lines(ax, x, y, whirl, lw=1.8) -> set[str]:
    segs, labels = whirl_segments(x, y, whirl)
    if segs:
        ax.add_collection(LineCollection(segs, colors=[whirl_color(w) for w in labels],
                                         linewidths=lw, capstyle="round", joinstyle="round",
                                         zorder=2))
    return set(labels)


def _select_modes(ds, modes) -> list[int]:
    """Positions along `mode`: None = all, int = the first n, sequence = those mode labels."""
    n = ds.sizes["mode"]
    if modes is None:
        return list(range(n))
    if np.ndim(modes) == 0:
        return list(range(min(int(modes), n)))
    labels = list(ds["mode"].values) if "mode" in ds.coords else list(range(n))
    return [labels.index(m) for m in modes]


def instability_onset_rpm(ds) -> float:
    """The onset speed [rpm] stored in the dataset (attribute or variable), NaN if none."""
    val = ds.attrs.get("instability_onset_rpm", None)
    if val is None and "instability_onset_rpm" in ds:
        val = ds["instability_onset_rpm"].values
    try:
        return float(np.asarray(val, dtype=float).reshape(-1)[0])
    except (TypeError, ValueError, IndexError):
        return float("nan")


@styled
def plot_campbell(ds, *, harmonics: Sequence[float] = (1,), modes=None,
                  log_decrement: bool = True, speed_unit: str = "auto",
                  max_frequency_hz: float | None = None,
                  log_decrement_limits: tuple[float, float] | None = None,
                  label_modes: bool | None = None, label_criticals: bool = True,
                  title: str | None = None, figsize: tuple[float, float] | None = None) -> Figure:
    """Campbell diagram of a campbell dataset; returns the Figure.

    Top panel: frequency [Hz] of each tracked mode against rotor speed, its segments coloured
    by whirl; unstable points (log dec < 0) crossed; the `harmonics` lines (1X, 2X ...);
    critical speeds (from the dataset, for the harmonics drawn) as circles with their speeds;
    instability onset as a vertical dashed line. Bottom panel (`log_decrement=True`):
    logarithmic decrement of the same modes, the unstable half-plane shaded.

    modes: None (all), an int (the first n) or a sequence of mode labels.
    speed_unit: 'auto' (krpm above 20 000 rpm), 'rpm', 'krpm' or 'hz'.
    label_modes: write the mode number at the right end of each line (default: <= 12 modes).
    """
    rpm = speed_rpm_of(ds)
    div, xlabel = speed_scale(np.nanmax(rpm), speed_unit)
    xs = rpm / div
    sel = _select_modes(ds, modes)
    mode_labels = list(ds["mode"].values) if "mode" in ds.coords else list(range(ds.sizes["mode"]))
    freq = ds["frequency_hz"].transpose("speed", "mode").values
    whirl = (ds["whirl"].transpose("speed", "mode").values.astype(str) if "whirl" in ds
             else np.full(freq.shape, "unknown"))
    have_ld = "log_decrement" in ds
    logdec = ds["log_decrement"].transpose("speed", "mode").values if have_ld else None
    if "stable" in ds:
        unstable = ~ds["stable"].transpose("speed", "mode").values.astype(bool)
    elif have_ld:
        unstable = logdec < 0
    else:
        unstable = np.zeros(freq.shape, bool)
    if label_modes is None:
        label_modes = len(sel) <= 12
    two = bool(log_decrement and have_ld)

    if figsize is None:
        figsize = (7.5, 7.2) if two else (7.5, 4.8)
    fig = new_figure(*figsize)
    if two:
        ax, axl = fig.subplots(2, 1, sharex=True, height_ratios=(2.2, 1.0))
    else:
        ax, axl = fig.subplots(1, 1), None

    fmax = float(np.nanmax(freq[:, sel])) if sel else 1.0
    ytop = max_frequency_hz if max_frequency_hz is not None else 1.08 * fmax
    xlo, xhi = float(np.nanmin(xs)), float(np.nanmax(xs))

    whirls: set[str] = set()
    any_unstable = False
    stride = max(1, len(xs) // 40)  # thin dense runs of unstable crosses
    for k in sel:
        whirls |= _add_whirl_lines(ax, xs, freq[:, k], whirl[:, k])
        if axl is not None:
            _add_whirl_lines(axl, xs, logdec[:, k], whirl[:, k])
        u = np.flatnonzero(unstable[:, k] & np.isfinite(freq[:, k]))
        if u.size:
            any_unstable = True
            u = u[::stride]
            ax.plot(xs[u], freq[u, k], zorder=4, **UNSTABLE_STYLE)
            if axl is not None:
                axl.plot(xs[u], logdec[u, k], zorder=4, **UNSTABLE_STYLE)

    # nX lines (frequency = n * rotor speed in Hz)
    harm_handles = []
    for n in harmonics:
        fy = n * rpm / 60.0
        ax.plot(xs, fy, color=HARMONIC_COLOR, lw=1.0, ls=(0, (5, 3)), zorder=1)
        if fy[-1] <= ytop:
            xa, ya = xs[-1], fy[-1]
        else:  # where the line leaves the top of the axes
            xa, ya = float(np.interp(0.97 * ytop, fy, xs)), 0.97 * ytop
        ax.annotate(f"{n:g}X", (xa, ya), xytext=(-4, 0), textcoords="offset points",
                    ha="right", va="top", color=HARMONIC_COLOR, fontsize=10,
                    bbox=dict(fc="white", ec="none", pad=0.5, alpha=0.8))
    if harmonics:
        harm_handles.append(Line2D([], [], color=HARMONIC_COLOR, lw=1.0, ls=(0, (5, 3)),
                                   label=", ".join(f"{n:g}X" for n in harmonics)
                                   + " excitation"))

    # critical speeds
    crit_handle = []
    pending = None  # critical-speed labels, placed once the layout is final
    if "critical_speeds_rpm" in ds and ds["critical_speeds_rpm"].size:
        cs = np.atleast_1d(ds["critical_speeds_rpm"].values).astype(float)
        cf = (np.atleast_1d(ds["critical_frequency_hz"].values).astype(float)
              if "critical_frequency_hz" in ds else np.nan * cs)
        hname = next((n for n in ("critical_harmonic", "harmonic") if n in ds), None)
        ch = (np.atleast_1d(ds[hname].values).astype(float) if hname else np.ones_like(cs))
        cf = np.where(np.isfinite(cf), cf, ch * cs / 60.0)
        keep = (np.isfinite(cs) & np.isin(ch, np.asarray(harmonics, float)) & (cf <= ytop)
                & (cs / div >= xlo) & (cs / div <= xhi))
        if keep.any():
            ax.plot(cs[keep] / div, cf[keep], zorder=5, **CRITICAL_STYLE)
            crit_handle.append(Line2D([], [], label="critical speed", **CRITICAL_STYLE))
            if label_criticals:
                pending = (cs[keep] / div, cf[keep], [fmt_speed(v, div) for v in cs[keep]])

    onset = instability_onset_rpm(ds)
    onset_handle = []
    if np.isfinite(onset) and xlo <= onset / div <= xhi:
        for a in (ax, axl):
            if a is not None:
                a.axvline(onset / div, color=ONSET_COLOR, ls="--", lw=1.2, zorder=3)
        at_start = onset <= float(np.nanmin(rpm)) * (1 + 1e-9)
        text = (f"unstable from the first speed ({fmt_speed(onset, div)})" if at_start
                else f"instability onset ({fmt_speed(onset, div)})")
        onset_handle.append(Line2D([], [], color=ONSET_COLOR, ls="--", lw=1.2, label=text))

    ax.set_xlim(xlo, xhi)
    ax.set_ylim(0.0, ytop)
    ax.set_ylabel("Frequency [Hz]")
    if axl is not None:
        axl.axhline(0.0, color="black", lw=0.8, zorder=1)
        if log_decrement_limits is None:
            ld = logdec[:, sel]
            fin = ld[np.isfinite(ld)]
            lo = min(float(fin.min()) if fin.size else 0.0, 0.0)
            hi = max(float(fin.max()) if fin.size else 1.0, 0.0)
            pad = 0.06 * ((hi - lo) or 1.0)
            log_decrement_limits = (lo - pad, hi + pad)
        axl.set_ylim(*log_decrement_limits)
        axl.axhspan(min(log_decrement_limits[0], 0.0), 0.0, color=UNSTABLE_FILL, alpha=0.10,
                    lw=0, zorder=0)
        axl.set_ylabel("Log decrement [–]")
        axl.set_xlabel(xlabel)
        axl.set_xlim(xlo, xhi)
    else:
        ax.set_xlabel(xlabel)

    if label_modes:  # mode numbers in the right margin, at each line's last visible point
        for a, yy in ((ax, freq), (axl, logdec)):
            if a is None:
                continue
            lo, hi = a.get_ylim()
            ks = [k for k in sel if np.isfinite(yy[-1, k]) and lo <= yy[-1, k] <= hi]
            if not ks:
                continue
            h_pt = a.get_position().height * fig.get_figheight() * 72.0
            yf = spread([(yy[-1, k] - lo) / (hi - lo) for k in ks], 11.0 / h_pt)
            for k, f in zip(ks, yf):
                a.annotate(f"M{mode_labels[k]}", (xs[-1], yy[-1, k]),
                           xytext=(4.0, f), textcoords=("offset points", "axes fraction"),
                           va="center", ha="left", fontsize=10, color="#333333",
                           annotation_clip=False)

    handles = whirl_handles(whirls)
    if any_unstable:
        handles.append(Line2D([], [], label="unstable (log dec < 0)", **UNSTABLE_STYLE))
    handles += harm_handles + crit_handle + onset_handle
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 3))
    name = ds.attrs.get("model", None) or ds.attrs.get("model_name", None)
    if title is None and name:
        title = f"Campbell diagram: {name}"
    if title:
        fig.suptitle(title)
    if pending is not None:
        curves = [(xs, freq[:, k], 1.0) for k in sel]
        curves += [(xs, n * rpm / 60.0, 3.0) for n in harmonics]
        place_labels(fig, ax, *pending, curves)
    return fig


#: candidate label offsets [points] around a point: (dx, dy, ha, va), tried in this order
_OFFSETS = [(-7, 5, "right", "bottom"), (7, -5, "left", "top"), (7, 5, "left", "bottom"),
            (-7, -5, "right", "top")]


def place_labels(fig, ax, x, y, texts, curves, pad_pt: float = 2.0) -> None:
    """Annotate points (data coords) greedily where the label box hits the fewest obstacles.

    Obstacles: the axes edges, labels already placed, the points themselves and `curves`
    ((x, y, weight) polylines, sampled densely). Candidates are the four diagonal offsets, then
    the same pushed out by one and two steps (with a leader line). Coincident points with the
    same text get one label. Runs one layout pass (draw_without_rendering) first so the
    geometry is final.
    """
    fig.draw_without_rendering()
    renderer = fig.canvas.get_renderer()
    to_px = ax.transData.transform
    box = ax.get_window_extent(renderer)
    pts_px = to_px(np.column_stack([x, y]))
    samples = []
    for cx, cy, w in curves:
        cx, cy = np.asarray(cx, float), np.asarray(cy, float)
        ok = np.isfinite(cx) & np.isfinite(cy)
        if ok.sum() < 2:
            continue
        t = np.linspace(0, 1, 600)
        u = np.linspace(0, 1, ok.sum())
        px = to_px(np.column_stack([np.interp(t, u, cx[ok]), np.interp(t, u, cy[ok])]))
        samples.append((px, w))
    scale = fig.dpi / 72.0
    placed_boxes: list = []
    done: list[tuple[float, float, str]] = []
    for i in np.argsort(x):
        if any(t == texts[i] and np.hypot(*(pts_px[i] - pts_px[j])) < 6 * scale
               for j, (_, _, t) in zip([d[0] for d in done], done)):
            continue
        best = None
        for level in (0, 1, 2):
            for dx, dy, ha, va in _OFFSETS:
                off = (dx * (1 + 1.2 * level), dy + np.sign(dy) * 13 * level)
                ann = ax.annotate(texts[i], (x[i], y[i]), xytext=off,
                                  textcoords="offset points", ha=ha, va=va, fontsize=10,
                                  zorder=6, bbox=dict(fc="white", ec="none", pad=0.25,
                                                      alpha=0.8))
                bb = ann.get_window_extent(renderer).expanded(1.0, 1.0)
                x0, y0 = bb.x0 - pad_pt * scale, bb.y0 - pad_pt * scale
                x1, y1 = bb.x1 + pad_pt * scale, bb.y1 + pad_pt * scale
                cost = 0.0
                if bb.x0 < box.x0 or bb.x1 > box.x1 or bb.y0 < box.y0 or bb.y1 > box.y1:
                    cost += 1e4
                for (a0, b0, a1, b1) in placed_boxes:
                    if x0 < a1 and a0 < x1 and y0 < b1 and b0 < y1:
                        cost += 1e3
                inside = ((pts_px[:, 0] > x0) & (pts_px[:, 0] < x1)
                          & (pts_px[:, 1] > y0) & (pts_px[:, 1] < y1))
                cost += 200.0 * np.count_nonzero(inside)
                for px, w in samples:
                    cost += w * np.count_nonzero((px[:, 0] > x0) & (px[:, 0] < x1)
                                                 & (px[:, 1] > y0) & (px[:, 1] < y1))
                cost += 5.0 * level
                ann.remove()
                if best is None or cost < best[0]:
                    best = (cost, off, ha, va, (x0, y0, x1, y1), level)
            if best[0] < 1.0 + 5.0 * level:
                break
        _, off, ha, va, bbox, level = best
        ax.annotate(texts[i], (x[i], y[i]), xytext=off, textcoords="offset points", ha=ha,
                    va=va, fontsize=10, zorder=6,
                    bbox=dict(fc="white", ec="none", pad=0.25, alpha=0.8),
                    arrowprops=(dict(arrowstyle="-", color="#666666", lw=0.6, shrinkA=0,
                                     shrinkB=3) if level else None))
        placed_boxes.append(bbox)
        done.append((i, y[i], texts[i]))


def spread(values, min_sep: float) -> np.ndarray:
    """Nudge sorted positions apart to at least `min_sep`, keeping their mean (label repel)."""
    v = np.asarray(values, float)
    order = np.argsort(v)
    y = v[order].copy()
    for _ in range(50):
        moved = False
        for i in range(1, len(y)):
            gap = y[i] - y[i - 1]
            if gap < min_sep - 1e-12:
                d = 0.5 * (min_sep - gap)
                y[i - 1] -= d
                y[i] += d
                moved = True
        if not moved:
            break
    out = np.empty_like(y)
    out[order] = y
    return out
