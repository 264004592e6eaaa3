"""Regenerate docs/figures/jfo_transient_fold.png (docs/film_model.md section 7.12): the
mass-conserving film through the fold of its quasi-static solution near pure receding squeeze,
quasi-static (the direct solver), tabulated and transient (the fill as a state).

    .venv/bin/python docs/figures/make_transient_fold_figure.py

Film: R 5.5 mm, L 6.5 mm, C 34 um, 6.4 mPa s, fed at h_max (the classic convention), 64 x 16.
Motion: the journal moves straight towards the centre along +x (no whirl), eps 0.35 -> 0.10 in
1 ms, while its speed falls so that z = a / (eps |b|), the ratio of the Couette transport to
the squeeze, goes from 1.0 to 0.02 (a = eps omega s_d, b = 2 v_r / C). About 40 s.
"""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from turbodyn.bearings.film import FilmGeometry  # noqa: E402
from turbodyn.bearings.reynolds_table import reynolds_table, table_forces_reference  # noqa: E402
from turbodyn.bearings.reynolds_transient import film_transient  # noqa: E402

HERE = Path(__file__).resolve().parent
FILM = FilmGeometry(radius_m=0.0055, length_m=0.0065, clearance_m=34e-6, viscosity_pa_s=6.4e-3)
MESH = (64, 16)


def main() -> None:
    C, nt = FILM.clearance_m, MESH[0]
    sd = math.sin(math.pi / nt) / (math.pi / nt)
    T, n = 1e-3, 400
    t = np.linspace(0.0, T, n + 1)
    eps = 0.35 - 0.25 * t / T
    z = 1.0 - 0.98 * t / T
    eps_rate = -0.25 / T
    w = 2 * z * abs(eps_rate) / sd                  # journal speed giving that z [rad/s]
    x, vx, zero = eps * C, np.full_like(t, eps_rate * C), np.zeros_like(t)
    ds = film_transient(FILM, t, x, zero, vx, zero, w, zero, mesh=MESH, quasi_static=True)
    tab = reynolds_table(FILM.length_m / (2 * FILM.radius_m), "mass_conserving", MESH)
    tfx, tfy, _, _ = table_forces_reference(tab, x, zero, vx, zero, w, zero, FILM.radius_m,
                                            FILM.length_m, C, FILM.viscosity_pa_s)
    fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.2), sharex=True)
    for ax, (name, tr, qs, tb) in zip(axes, (
            ("radial force $F_r$ (along the line of centres, outwards > 0)", ds.force_x_n,
             ds.quasi_static_force_x_n, tfx),
            ("tangential force $F_t$ (in the direction of rotation > 0)", ds.force_y_n,
             ds.quasi_static_force_y_n, tfy))):
        ax.plot(z, tr, color="#D55E00", lw=3.2, alpha=0.8, label="transient (fill as a state)")
        ax.plot(z, qs, color="#0072B2", lw=1.4, label="quasi-static (direct solver)")
        ax.plot(z, tb, color="#009E73", lw=1.4, ls="--", label="quasi-static table (64 x 16)")
        ax.set_title(name, fontsize=10)
        ax.set_xlabel("z = a / (eps |b|): Couette transport over squeeze  [-]")
        ax.set_ylabel("force on the journal [N]")
        ax.invert_xaxis()
        ax.grid(alpha=0.3)
    for zz in (0.95, 0.6, 0.24):
        k = int(np.argmin(np.abs(z - zz)))
        axes[1].annotate(f"eps {eps[k]:.2f}", (z[k], 0.05), fontsize=8, ha="center",
                         color="0.35", xycoords=("data", "axes fraction"))
    axes[0].legend(fontsize=8, loc="best")
    fig.suptitle("Mass-conserving film through the fold of its quasi-static solution\n"
                 "the journal moves towards the centre (eps 0.35 -> 0.10 in 1 ms) while its "
                 "speed falls; time runs left to right", fontsize=10)
    fig.tight_layout()
    out = HERE / "jfo_transient_fold.png"
    fig.savefig(out, dpi=110)
    F = ds.force_x_n.values + 1j * ds.force_y_n.values
    Q = ds.quasi_static_force_x_n.values + 1j * ds.quasi_static_force_y_n.values
    Tb = tfx + 1j * tfy
    for zz in (0.5, 0.3, 0.2, 0.1, 0.02):
        k = int(np.argmin(np.abs(z - zz)))
        print(f"z {z[k]:.2f} eps {eps[k]:.3f}: transient {abs(F[k]):.4g} N, quasi-static "
              f"{abs(Q[k]):.4g} N ({100 * abs(Q[k] - F[k]) / abs(F[k]):.0f} % off), table "
              f"{abs(Tb[k]):.4g} N ({100 * abs(Tb[k] - F[k]) / abs(F[k]):.0f} % off)")
    for z0 in (0.25, 0.4, 0.5):
        above = z > z0
        print(f"z > {z0}: table within "
              f"{100 * np.max(np.abs(Tb - Q)[above] / np.abs(Q[above])):.1f} % of the "
              f"quasi-static film, quasi-static within "
              f"{100 * np.max(np.abs(Q - F)[above] / np.abs(F[above])):.2g} % of the transient")
    print(out)


if __name__ == "__main__":
    main()
