"""Constants of the Reynolds film tables shared by the table builder (`reynolds_table`, numpy,
scipy and numba) and the compiled evaluation (`_reynolds_kernels`), in a module that imports
nothing: the film table and the interpreted kernels (`turbodyn.numerics.jit`) read them without
loading scipy or numba."""
from __future__ import annotations

#: the cavitation models whose film forces reduce to a table of eccentricity and drive direction
TABULATED_CAVITATION = ("half_sommerfeld", "reynolds_swift_stieber", "mass_conserving")
#: ... and those with a table for a film with a feed (groove / holes: the supply ratio s is a
#: third variable; docs/film_model.md sections 7.8 and 7.11): all of them
FED_TABULATED_CAVITATION = ("half_sommerfeld", "reynolds_swift_stieber", "mass_conserving")

# layout of the table block packed after a film's parameter header (film_table.RP_N)
# TB_NS: supply-ratio nodes s (1: no supply variable; else NS value slabs, then NS d/ds slabs)
# TB_FILL: 1.0 when output 3 holds the fill-weighted Couette integral (mass-conserving film),
# 0.0 when the full-arc integral is the closed form 2 pi / sqrt(1 - eps^2) (f = 1 everywhere);
# TB_KAPPA, TB_EMIN: the stretch of the direction coordinate (0: none; the table's second
# variable is sigma(theta; lambda), lambda = kappa max(eps, emin): _reynolds_grid.jfo_sigma);
# TB_HALF: 1.0 when the nodes cover only the drives with a forward Couette part, theta in
# [-pi/2, pi/2] (not periodic: the rest is their mirror image), 0.0 for periodic nodes on [0, 2 pi)
TB_NU, TB_NTH, TB_U0, TB_DU, TB_SINC, TB_M, TB_CHI0, TB_NS, TB_FILL, TB_KAPPA, TB_EMIN, TB_HALF, \
    TB_DATA = range(13)
TB_NOUT = 4         # outputs per node: Re(g), Im(g), k J (pressurised cells), k J (fill-weighted)
TB_NVAL = 4         # per output: value, d/du, d/dtheta, d2/du dtheta
#: the supply ratio's complement 1 - s below which a fed table's drive part H = G / (1 - s) is
#: taken as its limit -dG/ds (G = (1 - s) H vanishes at s = 1; s -> 1 only as the drive
#: |d| -> 0, so the O(1 - s) error of the limit is not seen in the force;
#: `_reynolds_patches._drive_part` and the numpy twin `reynolds_table.table_values`)
S_COMPLEMENT_MIN = 1e-6
