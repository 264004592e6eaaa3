"""House style of turbodyn figures: fonts, colours, figure factory, unit helpers, saving.

Every plotting function is wrapped in `styled`, which applies `RC` through
`matplotlib.rc_context`, so the user's global rcParams are never changed. Figures are built as
`matplotlib.figure.Figure` objects (no pyplot state, no backend side effects); `save_figure`
writes them to files.
"""
from __future__ import annotations

import functools
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any, TypeVar

import matplotlib as mpl
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..units import RPM_PER_HZ, RPM_PER_RAD_S

# Okabe & Ito (2008) colour-blind-safe palette.
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}

#: colour of a whirl direction (mode or node): forward, backward, mixed
WHIRL_COLORS = {
    "forward": OKABE_ITO["blue"],
    "backward": OKABE_ITO["vermillion"],
    "mixed": OKABE_ITO["bluish_green"],
}
UNKNOWN_WHIRL_COLOR = "#7F7F7F"

#: series colours (nodes, bearings, harmonics), in order; yellow left out (poor on white)
SERIES_COLORS = (
    OKABE_ITO["blue"], OKABE_ITO["vermillion"], OKABE_ITO["bluish_green"],
    OKABE_ITO["reddish_purple"], OKABE_ITO["orange"], OKABE_ITO["sky_blue"],
    OKABE_ITO["black"],
)
#: marker style of unstable points
UNSTABLE_STYLE = dict(marker="x", color="black", markersize=5.5, markeredgewidth=1.2,
                      linestyle="none")
#: translucent band under the unstable stretches of a curve (keeps the whirl colour visible)
UNSTABLE_BAND_STYLE = dict(color="black", alpha=0.17, linewidth=7.0, solid_capstyle="butt",
                           solid_joinstyle="round")
#: colour of small explanatory notes in a figure ("3 modes above 4.2 kHz out of view")
NOTE_COLOR = "#555555"
#: marker style of critical speeds
CRITICAL_STYLE = dict(marker="o", markerfacecolor="white", markeredgecolor="black",
                      markersize=6.5, markeredgewidth=1.3, linestyle="none")
#: a backward-whirl crossing of an nX line: not excited by unbalance (square, backward colour)
BACKWARD_CRITICAL_STYLE = dict(marker="s", markerfacecolor="white",
                               markeredgecolor=OKABE_ITO["vermillion"], markersize=6.0,
                               markeredgewidth=1.3, linestyle="none")
HARMONIC_COLOR = "#555555"
UNSTABLE_FILL = OKABE_ITO["vermillion"]  # shading of log dec < 0
ONSET_COLOR = OKABE_ITO["black"]

BASE_FONT_PT = 10.0
RC: dict[str, Any] = {
    "font.size": BASE_FONT_PT,
    "axes.titlesize": 11.0,
    "axes.labelsize": 11.0,
    "xtick.labelsize": 10.0,
    "ytick.labelsize": 10.0,
    "legend.fontsize": 10.0,
    "legend.title_fontsize": 10.0,
    "figure.titlesize": 12.0,
    "axes.titleweight": "normal",
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.grid": True,
    "grid.color": "#B0B0B0",
    "grid.linewidth": 0.5,
    "grid.alpha": 0.6,
    "lines.linewidth": 1.6,
    "legend.frameon": False,
    "axes.prop_cycle": mpl.cycler(color=list(SERIES_COLORS)),
    "image.cmap": "cividis",
    "svg.fonttype": "none",  # text stays text in SVG (small, editable)
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.05,
    "mathtext.default": "regular",
}

F = TypeVar("F", bound=Callable[..., Any])


def styled(func: F) -> F:
    """Run a figure-building function under the house rcParams."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with mpl.rc_context(RC):
            return func(*args, **kwargs)

    return wrapper  # type: ignore[return-value]


def new_figure(width_in: float = 7.0, height_in: float = 4.5) -> Figure:
    """A Figure with constrained layout and an Agg canvas (not registered with pyplot)."""
    fig = Figure(figsize=(width_in, height_in), layout="constrained")
    FigureCanvasAgg(fig)  # a renderer for text extents; savefig picks the format's canvas
    return fig


def save_figure(fig: Figure, path_without_suffix: str | Path,
                formats: Sequence[str] = ("png", "svg"), dpi: float = 150) -> list[Path]:
    """Write `fig` as `<path_without_suffix>.<fmt>` for each format; return the paths written.

    Parent folders are created. The suffix is appended (not substituted), so names with dots,
    e.g. ``campbell_visc6.4``, are kept whole.
    """
    base = Path(path_without_suffix)
    base.parent.mkdir(parents=True, exist_ok=True)
    written = []
    with mpl.rc_context(RC):
        for fmt in formats:
            fmt = fmt.lstrip(".").lower()
            path = base.with_name(f"{base.name}.{fmt}")
            fig.savefig(path, format=fmt, dpi=dpi)
            written.append(path)
    return written


# ---- colours ------------------------------------------------------------------------------

def whirl_color(whirl: str) -> str:
    return WHIRL_COLORS.get(str(whirl), UNKNOWN_WHIRL_COLOR)


def series_colors(n: int) -> list:
    """`n` distinguishable colours: the Okabe-Ito series, then cividis samples beyond 7."""
    if n <= len(SERIES_COLORS):
        return list(SERIES_COLORS[:n])
    return list(mpl.colormaps["viridis"](np.linspace(0.0, 0.92, n)))


def whirl_handles(whirls: Iterable[str], suffix: str = " whirl") -> list[Line2D]:
    """Legend proxies, in the order forward, backward, mixed, for the whirls present."""
    present = {str(w) for w in whirls}
    return [Line2D([], [], color=c, lw=2.2, label=f"{w}{suffix}")
            for w, c in WHIRL_COLORS.items() if w in present]


# ---- unit helpers (presentation only) --------------------------------------------------------


def speed_rpm_of(obj, dim: str | None = None) -> np.ndarray:
    """Rotor speed [rpm] along a dataset's speed dimension, from whichever coordinate exists.

    Looks for `speed_rpm`, then `speed_hz` (x 60), then `speed` or `speed_rad_s` (rad/s).
    """
    for name, factor in (("speed_rpm", 1.0), ("speed_hz", RPM_PER_HZ), ("speed", RPM_PER_RAD_S),
                         ("speed_rad_s", RPM_PER_RAD_S)):
        if name in obj.coords or name in getattr(obj, "data_vars", {}):
            return np.asarray(obj[name].values, dtype=float) * factor
    raise KeyError("dataset has no rotor speed coordinate (speed_rpm, speed_hz, speed [rad/s])")


def speed_scale(max_rpm: float, unit: str = "auto") -> tuple[float, str]:
    """(divisor, label) for a rotor speed axis: rpm, or krpm for large speeds (> 20 000 rpm)."""
    if unit == "auto":
        unit = "krpm" if max_rpm > 20_000 else "rpm"
    if unit == "krpm":
        return 1e3, "Rotor speed [krpm]"
    if unit == "rpm":
        return 1.0, "Rotor speed [rpm]"
    if unit == "hz":
        return 60.0, "Rotor speed [Hz]"
    raise ValueError(f"speed unit must be 'auto', 'rpm', 'krpm' or 'hz' (got {unit!r})")


def fmt_speed(rpm: float, divisor: float) -> str:
    """A speed as text in the axis unit: '1 234 rpm' or '123.4 krpm'."""
    if divisor == 1e3:
        return f"{rpm / 1e3:.1f} krpm"
    if divisor == 60.0:
        return f"{rpm / RPM_PER_HZ:.1f} Hz"
    return f"{rpm:,.0f} rpm".replace(",", "\u2009")


LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "nm": 1e-9}


def length_scale(unit: str) -> tuple[float, str]:
    """(divisor, printed unit) for lengths in metres."""
    if unit not in LENGTH_UNITS:
        raise ValueError(f"length unit must be one of {sorted(LENGTH_UNITS)} (got {unit!r})")
    return LENGTH_UNITS[unit], ("µm" if unit == "um" else unit)


def square_axes(ax, lim: float) -> None:
    """An orbit panel: equal axes over [-lim, lim], thin zero lines, no grid."""
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal", adjustable="box")
    ax.axhline(0.0, color="#999999", lw=0.6, zorder=0)
    ax.axvline(0.0, color="#999999", lw=0.6, zorder=0)
    ax.grid(False)


def as_list(x) -> list:
    if x is None:
        return []
    if isinstance(x, (str, bytes)) or np.ndim(x) == 0:
        return [x]
    return list(x)
