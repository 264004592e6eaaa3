"""Figures of turbodyn results (matplotlib). Imported only by the user, never by the core.

Every function takes a result (an xarray.Dataset of an analysis, or a Model for the
schematic) and returns a `matplotlib.figure.Figure`; none computes physics (only unit
conversion and selection). Figures are built without pyplot, so no backend is touched and
nothing is shown; write them with `save_figure`.

House style (`turbodyn.plot._style`): fonts >= 10 pt, the Okabe-Ito colour-blind-safe palette,
whirl colours `WHIRL_COLORS` (forward blue, backward vermillion, mixed bluish green), speeds in
rpm or krpm (above 20 000 rpm), lengths in mm / µm, constrained layout.

    ds = turbodyn.analysis.campbell.campbell(model, speeds)
    fig = plot_campbell(ds)
    save_figure(fig, "out/campbell")          # out/campbell.png, out/campbell.svg

Functions
---------
plot_campbell(campbell_ds)                   Campbell diagram (+ log decrement panel)
plot_mode_shapes(modes_ds)                   3-D mode shapes with node orbits
plot_mode_orbits(modes_ds)                   grid of mode orbits (mode x node)
plot_response_orbits(unbalance_ds, speeds)   unbalance-response orbits [µm]
plot_bode(unbalance_ds)                      magnitude [µm] and phase [deg] vs speed
plot_response_amplitude(unbalance_ds)        orbit semi-major axis vs speed
plot_rotor(model)                            to-scale schematic of the model
plot_spectrum_map(waterfall_ds)              waterfall as a speed-frequency colour map
plot_waterfall(waterfall_ds)                 classic 3-D waterfall
plot_runup(runup_ds)                         ring speed ratio, film eccentricities vs speed
plot_journal_orbits(runup_ds)                film orbits at several speeds of a run-up
plot_equilibrium(equilibrium_ds | sweep)     eccentricities, ring speed, power loss vs speed
plot_critical_map(critical_map_ds)           undamped critical speeds vs bearing stiffness
"""
from __future__ import annotations

from ._style import RC as RC
from ._style import SERIES_COLORS as SERIES_COLORS
from ._style import WHIRL_COLORS as WHIRL_COLORS
from ._style import save_figure as save_figure
from ._style import styled as styled
from .bode import plot_bode as plot_bode
from .bode import plot_response_amplitude as plot_response_amplitude
from .campbell import plot_campbell as plot_campbell
from .critical_map import plot_critical_map as plot_critical_map
from .equilibrium import equilibrium_dataset as equilibrium_dataset
from .equilibrium import plot_equilibrium as plot_equilibrium
from .modes import plot_mode_shapes as plot_mode_shapes
from .orbits import plot_mode_orbits as plot_mode_orbits
from .orbits import plot_response_orbits as plot_response_orbits
from .rotor import plot_rotor as plot_rotor
from .runup import plot_journal_orbits as plot_journal_orbits
from .runup import plot_runup as plot_runup
from .waterfall import plot_spectrum_map as plot_spectrum_map
from .waterfall import plot_waterfall as plot_waterfall

__all__ = [
    "RC", "SERIES_COLORS", "WHIRL_COLORS", "save_figure", "styled",
    "plot_bode", "plot_response_amplitude", "plot_campbell", "equilibrium_dataset",
    "plot_equilibrium", "plot_mode_shapes", "plot_mode_orbits", "plot_response_orbits",
    "plot_rotor", "plot_journal_orbits", "plot_runup", "plot_spectrum_map", "plot_waterfall",
]
