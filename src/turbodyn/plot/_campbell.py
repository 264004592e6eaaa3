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
from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

from ..units import RPM_PER_HZ
from ._style import (BACKWARD_CRITICAL_STYLE, CRITICAL_STYLE, HARMONIC_COLOR, NOTE_COLOR,
                     ONSET_COLOR,
                     UNSTABLE_BAND_STYLE, UNSTABLE_FILL, fmt_speed, new_figure, speed_rpm_of,
                     speed_scale, styled, whirl_color, whirl_handles)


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


#: default top of the frequency view: this factor times the highest harmonic line (nX) at the
#: top speed, so every critical speed is in view (never above the highest mode, never below the
#: lowest pair of modes)
HARMONIC_HEADROOM = 1.25
#: default log-decrement view: up to 1.15 x this percentile of the values (robust to a few
#: heavily damped stretches), down to the lowest value but not below -LOG_DECREMENT_CLIP
LOG_DECREMENT_PERCENTILE = 98.0
LOG_DECREMENT_CLIP = 5.0
#: symlog log-decrement axis: linear within +-this (the stability band), logarithmic beyond
LOG_DECREMENT_LINTHRESH = 1.0
#: mode labels by default up to this many branches (the end labels trim where they crowd)
MAX_LABELLED_MODES = 24
MODE_LABEL_FONT_PT = 10.0


def default_max_frequency_hz(freq_hz, speed_rpm, harmonics: Sequence[float] = (1,),
                             headroom: float = HARMONIC_HEADROOM) -> float:
    """Top of the default frequency view [Hz] for modes `freq_hz` (speed, mode).

    `headroom` x the highest harmonic line at the top speed (n max(rpm) / 60), but not above
    1.08 x the highest mode frequency (no empty band on top) and not below 1.08 x the top of the
    second-lowest mode (a subcritical sweep still shows its lowest pair of modes). Without
    harmonics: 1.08 x the highest mode frequency.
    """
    freq = np.asarray(freq_hz, float).reshape(np.shape(freq_hz)[0], -1)
    fin = np.isfinite(freq)
    if not fin.any():
        return 1.0
    top = 1.08 * float(freq[fin].max())
    h = [float(n) for n in harmonics if np.isfinite(n) and n > 0]
    rpm = np.asarray(speed_rpm, float)
    if h and np.isfinite(rpm).any():
        line = headroom * max(h) * float(np.nanmax(rpm)) / RPM_PER_HZ
        per_mode = np.sort([freq[fin[:, k], k].max() for k in range(freq.shape[1])
                            if fin[:, k].any()])
        floor = 1.08 * float(per_mode[min(1, per_mode.size - 1)])
        top = min(top, max(line, floor))
    return top if top > 0 else 1.0


def default_log_decrement_limits(logdec, percentile: float = LOG_DECREMENT_PERCENTILE,
                                 lowest: float = -LOG_DECREMENT_CLIP
                                 ) -> tuple[tuple[float, float], str]:
    """((lo, hi), note): a robust log-decrement view, padded by 6 %.

    Top: the largest value, but at most 1.15 x its `percentile` (and not below 1), so a few
    heavily damped stretches (log dec 10 and more, typically at low speed) do not squash the
    region around zero where stability is decided. Bottom: the smallest value (0 always in
    view), but not below `lowest`. `note` says what was clipped ('' if nothing).
    """
    ld = np.asarray(logdec, float)
    fin = ld[np.isfinite(ld)]
    if not fin.size:
        return (-0.06, 1.06), ""
    d_lo, d_hi = min(float(fin.min()), 0.0), max(float(fin.max()), 0.0)
    hi = min(d_hi, max(1.0, 1.15 * float(np.percentile(fin, percentile))))
    lo = max(d_lo, lowest)
    pad = 0.06 * ((hi - lo) or 1.0)
    clipped = []
    if d_lo < lo:
        clipped.append((f"{lo:.2g}", f"min {d_lo:.1f}"))
    if d_hi > hi:
        clipped.append((f"{hi:.2g}", f"max {d_hi:.1f}"))
    note = ""
    if clipped:
        note = ("log dec view clipped at " + " and ".join(c[0] for c in clipped)
                + " (" + ", ".join(c[1] for c in clipped) + ")").replace("-", "\u2212")
    return (lo - pad, hi + pad), note


def symlog_log_decrement_limits(logdec) -> tuple[float, float]:
    """Limits of a symlog log-decrement axis: the whole finite range, at least +-1 (the linear
    band), with a margin of 1/20 of the drawn span at each end."""
    v = np.asarray(logdec, float)
    v = v[np.isfinite(v)]
    lo = min(float(v.min()) if v.size else 0.0, -LOG_DECREMENT_LINTHRESH)
    hi = max(float(v.max()) if v.size else 0.0, LOG_DECREMENT_LINTHRESH)

    def t(x):  # symlog transform with linthresh 1
        return np.sign(x) * np.log10(1.0 + np.abs(x))

    def ti(y):
        return np.sign(y) * (10.0 ** np.abs(y) - 1.0)
    pad = 0.05 * (t(hi) - t(lo))
    return float(ti(t(lo) - pad)), float(ti(t(hi) + pad))


def _fmt_hz(f: float) -> str:
    return f"{f / 1e3:.1f} kHz" if f >= 1e3 else f"{f:.0f} Hz"


def _mode_list(names: list) -> str:
    """'M10–M12' for a run of consecutive integers, else 'M3, M7' (at most 4 named)."""
    try:
        ints = [int(n) for n in names]
        if len(ints) > 1 and ints == list(range(ints[0], ints[0] + len(ints))):
            return f"M{ints[0]}\u2013M{ints[-1]}"
    except (TypeError, ValueError):
        pass
    return ", ".join(f"M{n}" for n in names[:4]) + (", ..." if len(names) > 4 else "")


@styled
def plot_campbell(ds, *, harmonics: Sequence[float] = (1,), modes=None,
                  log_decrement: bool = True, speed_unit: str = "auto",
                  max_frequency_hz: float | None = None,
                  log_decrement_limits: tuple[float, float] | None = None,
                  log_decrement_scale: str = "symlog",
                  label_modes: bool | None = None, label_criticals: bool = True,
                  title: str | None = None, figsize: tuple[float, float] | None = None) -> Figure:
    """Campbell diagram of a campbell dataset; returns the Figure.

    Top panel: frequency [Hz] of each tracked mode against rotor speed, its segments coloured
    by whirl; unstable stretches (log dec < 0) under a translucent grey band; the `harmonics`
    lines (1X, 2X ...); critical speeds (from the dataset, for the harmonics drawn) as circles
    with their speeds; instability onset as a vertical dashed line. Bottom panel
    (`log_decrement=True`): logarithmic decrement of the same modes, the unstable half-plane
    shaded.

    modes: None (all), an int (the first n) or a sequence of mode labels.
    speed_unit: 'auto' (krpm above 20 000 rpm), 'rpm', 'krpm' or 'hz'.
    max_frequency_hz: top of the frequency axis; default `default_max_frequency_hz`
        (1.25 x the highest harmonic line at the top speed). Modes entirely above it are named
        in a note above the panel (their log decrement is still drawn).
    log_decrement_scale: 'symlog' (default: linear within +-1, logarithmic beyond, every value
        in view, limits from `symlog_log_decrement_limits`) or 'linear' (limits from
        `default_log_decrement_limits`: top at most 1.15 x the 98th percentile, bottom not below
        -5; a note above the panel when clipped).
    log_decrement_limits: explicit limits (linear unless the scale is 'symlog').
    label_modes: write the mode number (in its whirl colour) and the nX of each harmonic line
        at the right end of every line that ends in view, in a strip right of the data inside
        the axes, spread apart with leader lines (default: up to `MAX_LABELLED_MODES`). In the log-decrement
        panel, where the ends crowd, the least damped modes (lowest log dec over the sweep)
        are labelled first and a label that would land far from its line's end is left out.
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
        label_modes = len(sel) <= MAX_LABELLED_MODES
    two = bool(log_decrement and have_ld)

    if figsize is None:
        figsize = (7.5, 7.2) if two else (7.5, 4.8)
    fig = new_figure(*figsize)
    if two:
        ax, axl = fig.subplots(2, 1, sharex=True, height_ratios=(2.2, 1.0))
    else:
        ax, axl = fig.subplots(1, 1), None

    ytop = (float(max_frequency_hz) if max_frequency_hz is not None
            else default_max_frequency_hz(freq[:, sel], rpm, harmonics) if sel else 1.0)
    xlo, xhi = float(np.nanmin(xs)), float(np.nanmax(xs))

    whirls: set[str] = set()
    any_unstable = False
    for k in sel:
        whirls |= _add_whirl_lines(ax, xs, freq[:, k], whirl[:, k])
        if axl is not None:
            _add_whirl_lines(axl, xs, logdec[:, k], whirl[:, k])
        u = unstable[:, k] & np.isfinite(freq[:, k])
        if u.any():
            any_unstable = True
            segs, flags = whirl_segments(xs, freq[:, k], np.where(u, "u", "s"))
            for seg in (sg for sg, fl in zip(segs, flags) if fl == "u"):
                ax.plot(seg[:, 0], seg[:, 1], zorder=1.5, **UNSTABLE_BAND_STYLE)

    # nX lines (frequency = n * rotor speed in Hz)
    harm_handles, harm_texts, harm_ends = [], [], []
    for n in harmonics:
        fy = n * rpm / RPM_PER_HZ
        ax.plot(xs, fy, color=HARMONIC_COLOR, lw=1.0, ls=(0, (5, 3)), zorder=1)
        if fy[-1] <= ytop and label_modes:  # labelled with the modes, right of the line's end
            harm_ends.append((f"{n:g}X", float(fy[-1]), HARMONIC_COLOR, -np.inf))
            continue
        if fy[-1] <= ytop:
            xa, ya = xs[-1], fy[-1]
        else:  # where the line leaves the top of the axes
            xa, ya = float(np.interp(0.97 * ytop, fy, xs)), 0.97 * ytop
        harm_texts.append(ax.annotate(f"{n:g}X", (xa, ya), xytext=(-4, 0),
                                      textcoords="offset points", ha="right", va="top",
                                      color=HARMONIC_COLOR, fontsize=10,
                                      bbox=dict(fc="white", ec="none", pad=0.5, alpha=0.8)))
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
        cf = np.where(np.isfinite(cf), cf, ch * cs / RPM_PER_HZ)
        keep = (np.isfinite(cs) & np.isin(ch, np.asarray(harmonics, float)) & (cf <= ytop)
                & (cs / div >= xlo) & (cs / div <= xhi))
        cw = (np.atleast_1d(ds["critical_whirl"].values).astype(str) if "critical_whirl" in ds
              else np.full(cs.shape, "forward"))
        back = keep & (cw == "backward")
        fwd = keep & ~back
        if fwd.any():  # forward (and mixed) whirl crossings: the ones unbalance excites
            ax.plot(cs[fwd] / div, cf[fwd], zorder=5, **CRITICAL_STYLE)
            kinds = "forward or mixed" if np.any(cw[fwd] == "mixed") else "forward"
            crit_handle.append(Line2D([], [], label=f"critical speed ({kinds} whirl)",
                                      **CRITICAL_STYLE))
        if back.any():  # backward whirl crossings: excited by asymmetry, not by unbalance
            ax.plot(cs[back] / div, cf[back], zorder=5, **BACKWARD_CRITICAL_STYLE)
            crit_handle.append(Line2D([], [], label="backward whirl crossing",
                                      **BACKWARD_CRITICAL_STYLE))
        if keep.any() and label_criticals:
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
    above = [mode_labels[k] for k in sel
             if np.isfinite(freq[:, k]).any() and np.nanmin(freq[:, k]) > ytop]
    if above:
        ax.set_title(f"{len(above)} mode{'s' if len(above) > 1 else ''} above "
                     f"{_fmt_hz(ytop)} out of view ({_mode_list(above)})", loc="right",
                     fontsize=9, color=NOTE_COLOR)
    if axl is not None:
        axl.axhline(0.0, color="black", lw=0.8, zorder=1)
        if log_decrement_limits is None and log_decrement_scale == "symlog":
            # linear within +-1 (the stability band, where the decisions are made), logarithmic
            # beyond: every value in view, the band near zero never flattened
            axl.set_yscale("symlog", linthresh=LOG_DECREMENT_LINTHRESH, linscale=1.5)
            log_decrement_limits = symlog_log_decrement_limits(logdec[:, sel])
            lo_l, hi_l = log_decrement_limits
            ticks = [v for v in (-1000, -100, -10, -1, -0.5, 0, 0.5, 1, 10, 100, 1000, 1e4)
                     if lo_l <= v <= hi_l]
            axl.yaxis.set_major_locator(FixedLocator(ticks))
            axl.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}".replace("-", "\u2212")))
            axl.yaxis.set_minor_locator(NullLocator())
        elif log_decrement_limits is None:
            log_decrement_limits, ld_note = default_log_decrement_limits(logdec[:, sel])
            if ld_note:
                axl.set_title(ld_note, loc="right", fontsize=9, color=NOTE_COLOR)
        axl.set_ylim(*log_decrement_limits)
        axl.axhspan(min(log_decrement_limits[0], 0.0), 0.0, color=UNSTABLE_FILL, alpha=0.10,
                    lw=0, zorder=0)
        axl.set_ylabel("Log decrement [–]")
        axl.set_xlabel(xlabel)
        axl.set_xlim(xlo, xhi)
    else:
        ax.set_xlabel(xlabel)

    handles = whirl_handles(whirls)
    if any_unstable:
        handles.append(Line2D([], [], label="unstable (log dec < 0)", **UNSTABLE_BAND_STYLE))
    handles += harm_handles + crit_handle + onset_handle
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 3))
    name = ds.attrs.get("model", None) or ds.attrs.get("model_name", None)
    if title is None and name:
        title = f"Campbell diagram: {name}"
    if title:
        fig.suptitle(title)
    end_texts = []
    if label_modes and (sel or harm_ends):
        def ends(yy):  # (text, y at the last speed, colour, rank: lowest log dec first)
            return [(f"M{mode_labels[k]}", float(yy[-1, k]), whirl_color(whirl[-1, k]),
                     float(np.nanmin(logdec[:, k])) if have_ld and np.isfinite(logdec[:, k]).any()
                     else 0.0)
                    for k in sel if np.isfinite(yy[-1, k])]
        panels = [(ax, ends(freq) + harm_ends, False)]
        if axl is not None:
            panels.append((axl, ends(logdec), True))
        end_texts = label_curve_ends(fig, panels, xs[-1], (xlo, xhi))
    if pending is not None:
        curves = [(xs, freq[:, k], 1.0) for k in sel]
        curves += [(xs, n * rpm / RPM_PER_HZ, 3.0) for n in harmonics]
        place_labels(fig, ax, *pending, curves,
                     obstacles=harm_texts + [t for t in end_texts if t.axes is ax])
    return fig


def label_curve_ends(fig, panels, x_end: float, xlim: tuple[float, float],
                     fontsize: float = MODE_LABEL_FONT_PT, max_shift: float = 1.6) -> list:
    """Labels at the right ends of curves, inside the axes, in a strip right of the data (the
    shared x limit is widened for it); returns the annotations.

    panels: (axes, entries, trim) per axes sharing x; entries: (text, y at `x_end`, colour,
    rank). Only ends within the y limits are labelled. Labels are spread vertically (`spread`,
    kept within the axes); a label moved off its curve's end gets a leader line. With `trim`,
    entries are taken by rank (lowest first) and one is left out when it would push a label
    more than `max_shift` label heights off its end; without, labels that do not fit are
    squeezed together.
    """
    gap_pt, lead_pt, margin_pt = 3.0, 13.0, 2.0
    scale = fig.dpi / 72.0

    def plan():
        fig.draw_without_rendering()
        renderer = fig.canvas.get_renderer()
        out = []
        for a, entries, trim in panels:
            lo, hi = a.get_ylim()
            tf = a.yaxis.get_transform()  # linear or symlog: fractions in the drawn scale

            def frac(y, lo=lo, hi=hi, tf=tf):
                t0, t1, ty = (float(v) for v in tf.transform(np.array([lo, hi, y])))
                return (ty - t0) / (t1 - t0)
            h_ax = a.get_window_extent(renderer).height / scale
            entries = [e for e in entries if lo <= e[1] <= hi]
            sizes = {}
            for text in {e[0] for e in entries}:  # label extents [pt]
                t = a.text(0, 0, text, fontsize=fontsize)
                ext = t.get_window_extent(renderer)
                sizes[text] = (ext.width / scale, ext.height / scale)
                t.remove()
            if not entries:
                continue
            h_lab = max(h for _, h in sizes.values())
            sep = (h_lab + 1.5) / h_ax
            lo_b = (0.5 * h_lab + margin_pt) / h_ax
            hi_b = 1.0 - lo_b
            if trim:  # lowest rank first; skip a label that would push any too far off its end
                kept: list = []
                for e in sorted(entries, key=lambda e: e[3]):
                    trial = kept + [e]
                    y0 = np.array([frac(t[1]) for t in trial])
                    if (len(trial) - 1) * sep <= hi_b - lo_b and np.all(
                            np.abs(spread(y0, sep, lo_b, hi_b) - y0) * h_ax
                            <= max_shift * h_lab):
                        kept = trial
                entries = kept
            if (len(entries) - 1) * sep > hi_b - lo_b:  # squeeze
                sep = (hi_b - lo_b) / max(len(entries) - 1, 1)
            y0 = np.array([frac(e[1]) for e in entries])
            yf = spread(y0, sep, lo_b, hi_b)
            moved = np.abs(yf - y0) * h_ax > 2.5
            out.append((a, entries, yf, moved, max(sizes[e[0]][0] for e in entries)))
        return out

    plans = plan()
    if not plans:
        return []
    leaders = any(p[3].any() for p in plans)
    strip_pt = (lead_pt if leaders else gap_pt) + max(p[4] for p in plans) + margin_pt + 1.0
    width_pt = panels[0][0].get_window_extent(fig.canvas.get_renderer()).width / scale
    xlo, xhi = xlim
    frac = min(strip_pt / width_pt, 0.3)
    panels[0][0].set_xlim(xlo, xhi + (xhi - xlo) * frac / (1.0 - frac))  # shared x
    plans = plan()  # again: the new limits may have moved the layout a little
    out = []
    for a, entries, yf, moved, w_pt in plans:
        x_off = lead_pt if moved.any() else gap_pt
        x_off = min(x_off, max(strip_pt - w_pt - margin_pt - 1.0, gap_pt))
        for (text, y, colour, _), f, mv in zip(entries, yf, moved):
            lead = (dict(arrowstyle="-", color="#8C8C8C", lw=0.6, shrinkA=0.5, shrinkB=1.5,
                         relpos=(0.0, 0.5)) if mv else None)
            out.append(a.annotate(text, (x_end, y), xytext=(x_off, float(f)),
                                  textcoords=("offset points", "axes fraction"), va="center",
                                  ha="left", fontsize=fontsize, color=colour,
                                  annotation_clip=False, arrowprops=lead, zorder=6))
    return out


#: candidate label offsets [points] around a point: (dx, dy, ha, va), tried in this order
_OFFSETS = [(-7, 5, "right", "bottom"), (7, -5, "left", "top"), (7, 5, "left", "bottom"),
            (-7, -5, "right", "top")]


def place_labels(fig, ax, x, y, texts, curves, pad_pt: float = 2.0, obstacles=()) -> None:
    """Annotate points (data coords) greedily where the label box hits the fewest obstacles.

    Obstacles: the axes edges, labels already placed, `obstacles` (artists such as other
    labels), the points themselves and `curves` ((x, y, weight) polylines, sampled densely).
    Candidates are the four diagonal offsets, then the same pushed out by one to four steps
    (with a leader line). Coincident points with the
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
    for art in obstacles:
        e = art.get_window_extent(renderer)
        placed_boxes.append((e.x0, e.y0, e.x1, e.y1))
    done: list[tuple[float, float, str]] = []
    for i in np.argsort(x):
        if any(t == texts[i] and np.hypot(*(pts_px[i] - pts_px[j])) < 6 * scale
               for j, (_, _, t) in zip([d[0] for d in done], done)):
            continue
        best = None
        for level in range(5):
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


def spread(values, min_sep: float, lo: float | None = None,
           hi: float | None = None) -> np.ndarray:
    """Positions as close as possible (least squares) to `values` with neighbours at least
    `min_sep` apart and all within [lo, hi] (label repel); unbounded, the mean is kept.

    Sorted, y_i - i min_sep must be non-decreasing: an isotonic regression (pool adjacent
    violators), then clipped to the bounds (which is still optimal, the bounds being the same
    for every shifted position). If the labels do not fit, the bounds win over `min_sep`.
    """
    v = np.asarray(values, float)
    n = v.size
    if n == 0:
        return v.copy()
    order = np.argsort(v, kind="stable")
    z = v[order] - min_sep * np.arange(n)
    blocks: list[list[float]] = []  # [mean, count]
    for val in z:
        blocks.append([val, 1.0])
        while len(blocks) > 1 and blocks[-2][0] > blocks[-1][0]:
            m2, c2 = blocks.pop()
            m1, c1 = blocks.pop()
            blocks.append([(m1 * c1 + m2 * c2) / (c1 + c2), c1 + c2])
    z = np.concatenate([np.full(int(c), m) for m, c in blocks])
    z_lo = -np.inf if lo is None else lo
    z_hi = np.inf if hi is None else hi - min_sep * (n - 1)
    if z_hi < z_lo:  # does not fit: spread evenly over [lo, hi]
        y = np.linspace(lo, hi, n) if n > 1 else np.array([0.5 * (lo + hi)])
    else:
        y = np.clip(z, z_lo, z_hi) + min_sep * np.arange(n)
    out = np.empty_like(y)
    out[order] = y
    return out
