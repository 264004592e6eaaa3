"""Regenerate the figure of docs/film_model.md section 7.10 (PNG, 110 dpi) and print its numbers.

    .venv/bin/python docs/figures/make_feed_figures.py [--cavitation mass_conserving]

Model: the built-in seed with its four films ``film_model = "reynolds"``,
``cavitation = "half_sommerfeld"`` on a 48 x 16 mesh, fed two ways: (a) the inner films through 4
holes of 1 mm through the ring, the outer films from a central 1 mm groove in the housing;
(b) no feed (ambient pressure, the film without supply). Supply pressure 0 .. 6 bar, rotor
speeds 50k, 100k, 150k rpm; bearing FRB2 (turbine side). ``--cavitation`` picks another
cavitation model of the fed films (``feed_supply_pressure_seed_<cavitation>.png``); the
unfed comparison uses the same model (for the cavitating models: fed at ambient pressure along
the line of maximum film thickness, docs/film_model.md section 7.3).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import turbodyn as td  # noqa: E402
from turbodyn.bearings.film_table import film_table  # noqa: E402
from turbodyn.model.io import load_model  # noqa: E402

HERE = Path(__file__).resolve().parent
DPI = 110
FILMS = [f"bearings.{b}.{f}" for b in ("FRB1", "FRB2") for f in ("inner", "outer")]


CAVITATION = "half_sommerfeld"
CAVITATION_NAMES = {"half_sommerfeld": "half-Sommerfeld",
                    "reynolds_swift_stieber": "Swift-Stieber",
                    "mass_conserving": "mass-conserving"}


def model(ps_bar: float, fed: bool = True):
    ov = [f"oil.supply_pressure_bar={ps_bar}"]
    for p in FILMS:
        ov += [f'{p}.film_model="reynolds"', f'{p}.cavitation="{CAVITATION}"',
               f"{p}.mesh=[48, 16]"]
        if fed and p.endswith("inner"):
            ov += [f'{p}.feed="holes"', f"{p}.feed_holes=4", f"{p}.feed_hole_diameter_mm=1.0"]
        elif fed:
            ov += [f'{p}.feed="groove"', f"{p}.feed_groove_width_mm=1.0"]
    return load_model("seed", overrides=ov)


def main() -> None:
    global CAVITATION
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cavitation", default="half_sommerfeld", choices=list(CAVITATION_NAMES))
    CAVITATION = parser.parse_args().cavitation
    pressures = np.linspace(0.0, 6.0, 13)
    speeds = (50e3, 100e3, 150e3)
    fig, ax = plt.subplots(2, 2, figsize=(10, 7.5), sharex=True)
    for k, n in enumerate(speeds):
        col = f"C{k}"
        w = td.rpm(n)
        ring, e_in, e_out, flow, power = [], [], [], [], []
        for ps in pressures:
            m = model(ps)
            try:
                eq = td.static_equilibrium(m, w)
            except td.EquilibriumError as err:  # a starved film (no supply) carries no load
                print(f"{n:.0f} rpm, {ps:.1f} bar: no equilibrium ({err})")
                for v in (ring, e_in, e_out, flow, power):
                    v.append(np.nan)
                continue
            b = eq.bearings["FRB2"]
            fields = td.film_pressure_fields(m, w, equilibrium=eq)
            ring.append(b.ring_speed_ratio)
            e_in.append(b.inner.eccentricity_ratio)
            e_out.append(b.outer.eccentricity_ratio)
            flow.append(sum(fields[f"FRB2.{f}"].supply_flow_l_min.item()
                            for f in ("inner", "outer")))
            power.append(b.power_loss_w)
            if ps in (0.5, 3.0):   # the numbers the docs quote at these supply pressures
                feed = film_table(m).film("FRB2", "inner").supply_pressure_at(
                    b.inner.omega_outer_rad_s)
                print(f"{n:.0f} rpm, {ps:.1f} bar: ring ratio {b.ring_speed_ratio:.3f}, e_in "
                      f"{b.inner.eccentricity_ratio:.3f}, e_out {b.outer.eccentricity_ratio:.3f}, "
                      f"power {b.power_loss_w:.1f} W, inner film fed at {float(feed) / 1e5:.2f} "
                      "bar (the ring's centrifugal drop)")
        eq0 = td.static_equilibrium(model(0.0, fed=False), w).bearings["FRB2"]
        print(f"{n:.0f} rpm: ring ratio {ring[0]:.3f} -> {ring[-1]:.3f} (no feed "
              f"{eq0.ring_speed_ratio:.3f}); e_in {e_in[0]:.3f} -> {e_in[-1]:.3f}, e_out "
              f"{e_out[0]:.3f} -> {e_out[-1]:.3f} (no feed {eq0.inner.eccentricity_ratio:.3f}, "
              f"{eq0.outer.eccentricity_ratio:.3f}); supply flow {flow[1]:.3f} .. {flow[-1]:.3f} "
              f"l/min; power {power[0]:.1f} -> {power[-1]:.1f} W")
        lab = f"{n / 1e3:.0f}k rpm"
        ax[0, 0].plot(pressures, ring, color=col, marker="o", ms=3, label=lab)
        ax[0, 0].axhline(eq0.ring_speed_ratio, color=col, ls=":", lw=1)
        ax[0, 1].plot(pressures, e_in, color=col, marker="o", ms=3, label=f"inner, {lab}")
        ax[0, 1].plot(pressures, e_out, color=col, marker="s", ms=3, ls="--",
                      label=f"outer, {lab}")
        ax[1, 0].plot(pressures, flow, color=col, marker="o", ms=3, label=lab)
        ax[1, 1].plot(pressures, power, color=col, marker="o", ms=3, label=lab)
    ax[0, 0].set_ylabel("ring speed ratio [-]")
    ax[0, 0].set_title("FRB2 ring speed (dotted: no feed)")
    ax[0, 1].set_ylabel("eccentricity ratio [-]")
    ax[0, 1].set_title("FRB2 film eccentricities")
    ax[1, 0].set_ylabel("supply flow, both films [l/min]")
    ax[1, 0].set_title("FRB2 supply flow (direct solver)")
    ax[1, 1].set_ylabel("power loss [W]")
    ax[1, 1].set_title("FRB2 power loss")
    for a in ax.ravel():
        a.grid(alpha=0.3)
        wide = a is ax[0, 1]
        a.legend(fontsize=7, loc="center right" if wide else "best", ncol=2 if wide else 1,
                 bbox_to_anchor=(1.0, 0.36) if wide else None)
    for a in ax[1]:
        a.set_xlabel("oil supply pressure [bar] (gauge)")
    fig.suptitle(f"Seed, Reynolds films ({CAVITATION_NAMES[CAVITATION]}), inner: 4 ring holes "
                 "1 mm, outer: central groove 1 mm", fontsize=10)
    fig.tight_layout()
    suffix = "" if CAVITATION == "half_sommerfeld" else f"_{CAVITATION}"
    fig.savefig(HERE / f"feed_supply_pressure_seed{suffix}.png", dpi=DPI)


if __name__ == "__main__":
    main()
