"""Static equilibrium of the bearings against rotor speed.

Input: a dataset with dims (speed, bearing), a speed coordinate (`speed_rpm`, `speed_hz` or
`speed` [rad/s]) and any of the variables

    inner_eccentricity_ratio, outer_eccentricity_ratio   [-]
    ring_speed_ratio                                      [-]  (NaN for bearings without ring)
    power_loss_w                                          [W]  (whole bearing)
    inner_power_loss_w, outer_power_loss_w                [W]  (per film, optional)
    inner_min_film_thickness_m, outer_min_film_thickness_m  [m] (optional)

or a `turbodyn.bearings.equilibrium.EquilibriumSweep`, which is rearranged into that dataset
(`turbodyn.analysis.equilibrium.equilibrium_dataset`; speeds that did not converge become
NaN).
"""
from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..analysis.equilibrium import equilibrium_dataset
from ._style import new_figure, series_colors, speed_rpm_of, speed_scale, styled

FILM_LS = {"inner": "-", "outer": (0, (5, 2.5))}


def _as_dataset(obj) -> xr.Dataset:
    if isinstance(obj, xr.Dataset):
        return obj
    if hasattr(obj, "eccentricity_ratio") and hasattr(obj, "speeds_rad_s"):
        return equilibrium_dataset(obj)
    raise TypeError(f"expected an xarray.Dataset or an EquilibriumSweep (got {type(obj).__name__})")


def _has(ds, name) -> bool:
    return name in ds and bool(np.any(np.isfinite(np.asarray(ds[name].values, float))))


@styled
def plot_equilibrium(ds, *, speed_unit: str = "auto", title: str | None = None,
                     figsize: tuple[float, float] | None = None) -> Figure:
    """Eccentricity ratios (inner, outer), ring speed ratio, power loss and (when present) the
    minimum film thickness of every bearing against rotor speed; returns the Figure.

    Colour per bearing; inner film solid, outer film dashed.
    """
    ds = _as_dataset(ds)
    rpm = speed_rpm_of(ds)
    div, xlabel = speed_scale(np.nanmax(rpm), speed_unit)
    xs = rpm / div
    names = [str(b) for b in ds["bearing"].values]
    colors = series_colors(len(names))

    panels = []
    if _has(ds, "inner_eccentricity_ratio") or _has(ds, "outer_eccentricity_ratio"):
        panels.append("ecc")
    if _has(ds, "ring_speed_ratio"):
        panels.append("ratio")
    if _has(ds, "power_loss_w") or _has(ds, "inner_power_loss_w"):
        panels.append("power")
    if _has(ds, "inner_min_film_thickness_m") or _has(ds, "outer_min_film_thickness_m"):
        panels.append("hmin")
    if not panels:
        raise ValueError("the dataset has none of the equilibrium variables "
                         "(inner/outer_eccentricity_ratio, ring_speed_ratio, power_loss_w)")
    ncols = 2 if len(panels) > 1 else 1
    nrows = int(np.ceil(len(panels) / ncols))
    fig = new_figure(*(figsize or (9.0, 3.3 * nrows + 0.8)))
    axes = np.atleast_1d(fig.subplots(nrows, ncols, sharex=True, squeeze=False)).ravel()
    films_seen: set[str] = set()

    def lines(ax, var, film, scale=1.0):
        if var not in ds:
            return
        da = ds[var].transpose("speed", "bearing")
        for j in range(len(names)):
            y = np.asarray(da.values[:, j], float) / scale
            if np.any(np.isfinite(y)):
                ax.plot(xs, y, color=colors[j], ls=FILM_LS.get(film, "-"))
                if film in FILM_LS:
                    films_seen.add(film)

    for ax, p in zip(axes, panels):
        if p == "ecc":
            lines(ax, "inner_eccentricity_ratio", "inner")
            lines(ax, "outer_eccentricity_ratio", "outer")
            ax.set_ylim(0.0, 1.0)
            ax.set_ylabel("Eccentricity ratio [–]")
            ax.set_title("Film eccentricity")
        elif p == "ratio":
            lines(ax, "ring_speed_ratio", "")
            top = float(np.nanmax(ds["ring_speed_ratio"].values))
            ax.set_ylim(0.0, max(0.5, 1.1 * top))
            ax.set_ylabel("Ring speed ratio [–]")
            ax.set_title(r"Ring speed ratio $\Omega_\mathrm{ring}/\Omega$")
        elif p == "power":
            if _has(ds, "inner_power_loss_w"):
                lines(ax, "inner_power_loss_w", "inner")
                lines(ax, "outer_power_loss_w", "outer")
                if _has(ds, "power_loss_w"):
                    lines(ax, "power_loss_w", "total")
                    for ln in ax.lines[-len(names):]:
                        ln.set_linewidth(2.4)
                        ln.set_alpha(0.55)
                    films_seen.add("total")
            else:
                lines(ax, "power_loss_w", "")
            ax.set_ylim(bottom=0.0)
            ax.set_ylabel("Power loss [W]")
            ax.set_title("Friction power loss")
        elif p == "hmin":
            lines(ax, "inner_min_film_thickness_m", "inner", 1e-6)
            lines(ax, "outer_min_film_thickness_m", "outer", 1e-6)
            ax.set_ylim(bottom=0.0)
            ax.set_ylabel("Minimum film thickness [µm]")
            ax.set_title("Minimum film thickness")
        ax.set_xlim(np.nanmin(xs), np.nanmax(xs))
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    for i, ax in enumerate(axes[:len(panels)]):
        if i >= len(panels) - ncols:
            ax.set_xlabel(xlabel)
            ax.tick_params(labelbottom=True)

    handles = [Line2D([], [], color=c, lw=2.0, label=n) for n, c in zip(names, colors)]
    for film, lab in (("inner", "inner film"), ("outer", "outer film")):
        if film in films_seen:
            handles.append(Line2D([], [], color="#333333", ls=FILM_LS[film], label=lab))
    if "total" in films_seen:
        handles.append(Line2D([], [], color="#333333", lw=2.4, alpha=0.55,
                              label="bearing total"))
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 5))
    name = ds.attrs.get("model_name", "")
    fig.suptitle(title if title is not None
                 else "Static equilibrium of the bearings" + (f": {name}" if name else ""))
    return fig
