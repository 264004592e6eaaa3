"""Regenerate the example figures of the plotting package in docs/figures/ (PNG, 110 dpi).

    .venv/bin/python docs/figures/make_plot_examples.py

Models: Friswell et al. Example 5.9.5 (damped isotropic bearings) and the seed turbocharger
with its floating ring bearings replaced by linear bearings whose cross-coupled stiffness grows
with speed, k_xy = c Omega / 2 (a plain-journal-like film, so the rotor goes unstable near twice
its first forward frequency). The equilibrium figure uses the real floating ring bearings.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from turbodyn.analysis.campbell import campbell  # noqa: E402
from turbodyn.analysis.modal import modes  # noqa: E402
from turbodyn.analysis.unbalance import unbalance_response  # noqa: E402
from turbodyn.model.components import LinearBearing  # noqa: E402
from turbodyn.model.io import load_model  # noqa: E402
from turbodyn import plot as tp  # noqa: E402

HERE = Path(__file__).resolve().parent
RAD_S_PER_RPM = 2 * np.pi / 60
DPI = 110


def seed_linear():
    """The seed rotor on linear bearings k = 1 MN/m, c = 150 N s/m, k_xy = c Omega / 2."""
    s = load_model("seed")
    w = np.linspace(0.0, 220e3, 45) * RAD_S_PER_RPM
    k, c = 1.0e6, 150.0
    K = np.array([[[k, c * o / 2], [-c * o / 2, k]] for o in w])
    C = np.array([[[c, 0.0], [0.0, c]] for _ in w])
    bearings = tuple(LinearBearing(b.name, b.node, K, C, speeds_rad_s=w) for b in s.bearings)
    return dataclasses.replace(s, name="seed rotor on linear bearings", bearings=bearings)


def save(fig, name):
    print(tp.save_figure(fig, HERE / name, formats=("png",), dpi=DPI)[0])


def main():
    fr = load_model("friswell_5_9_5")
    save(tp.plot_rotor(fr), "rotor_friswell_5_9_5")
    save(tp.plot_campbell(campbell(fr, np.linspace(0, 10e3, 101) * RAD_S_PER_RPM, n_modes=6)),
         "campbell_friswell_5_9_5")
    md = modes(fr, 4000 * RAD_S_PER_RPM, n_modes=4)
    save(tp.plot_mode_shapes(md), "mode_shapes_friswell_5_9_5")

    seed = load_model("seed")
    save(tp.plot_rotor(seed), "rotor_seed")
    sl = seed_linear()
    cd = campbell(sl, np.linspace(2e3, 200e3, 100) * RAD_S_PER_RPM, n_modes=6)
    save(tp.plot_campbell(cd, max_frequency_hz=1500), "campbell_seed_linear")
    save(tp.plot_mode_orbits(modes(sl, 60e3 * RAD_S_PER_RPM, n_modes=4)),
         "mode_orbits_seed_linear")
    ub = unbalance_response(sl, np.linspace(2e3, 200e3, 400) * RAD_S_PER_RPM)
    crit = cd["critical_speeds_rpm"].values
    save(tp.plot_bode(ub, critical_speeds_rpm=crit[np.isfinite(crit)]), "bode_seed_linear")

    try:
        from turbodyn.bearings.equilibrium import equilibrium_sweep
        sweep = equilibrium_sweep(seed, np.linspace(20e3, 200e3, 40) * RAD_S_PER_RPM,
                                  on_error="nan")
        save(tp.plot_equilibrium(sweep), "equilibrium_seed")
    except ImportError as exc:  # pragma: no cover - film physics not installed
        print("equilibrium skipped:", exc)


if __name__ == "__main__":
    main()
