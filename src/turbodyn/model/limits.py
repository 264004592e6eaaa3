"""Limits of model values (errors) and plausible ranges (warnings); README "Model files" explains
each. Used by `turbodyn.model.schema` (ranges of single fields) and `turbodyn.model.checks`
(rules across tables, plausibility warnings).
"""
from __future__ import annotations

MIN_SIZE_MM = 1e-3
"""Smallest length, diameter, width, radius or wall thickness [mm] (1 um): far below any real
rotor part, and far enough above 0 that the element formulas (L^2 in the shear parameter, 1/L^3
in the stiffness) stay finite."""
MAX_SIZE_MM = 1e5
"""Largest length, diameter, width or radius [mm] (100 m): far above any rotor; keeps D^4 and
L^3 finite."""
MIN_CLEARANCE_UM = 1.0
"""Smallest film clearance [um]: an oil film thinner than 1 um is no hydrodynamic film."""
MAX_CLEARANCE_UM = 1e5
"""Largest film clearance [um] (100 mm); a clearance must also be below its radius."""
MAX_ELEMENTS = 500
"""Most finite elements of the whole shaft. Every analysis works with dense matrices of
4 DOFs per node (the complex eigenproblem has 8 (N + 1) unknowns): 500 elements give a
4 000-unknown eigenproblem, 0.25 GB per complex matrix and about a minute per speed; far more
than a turbocharger rotor needs (the seed model has 3)."""
MAX_MODULUS_GPA = 1e15
"""Hard limit of Young's and shear moduli [GPa]; values outside `PLAUSIBLE_MODULUS_GPA` warn."""
MAX_DENSITY_KG_M3 = 1e9
"""Hard limit of material and oil densities [kg/m^3]."""
MAX_OFFSET_UM = 1e6
"""Largest unbalance offset [um] (1 m)."""
MAX_UNBALANCE_G_MM = 1e9
"""Largest unbalance magnitude [g mm] (1 kg m)."""
MAX_MASS_KG = 1e9
"""Hard limit of masses [kg] and inertias [kg m^2]: an overflow guard (no rotor part is near)."""
MAX_VISCOSITY_PA_S = 1e6
"""Hard limit of viscosities [Pa s]; values outside `PLAUSIBLE_VISCOSITY_PA_S` warn."""
MAX_COEFFICIENT = 1e20
"""Hard limit of |linear bearing coefficients| [N/m, N s/m]: an overflow guard."""


# plausibility: outside these ranges a model loads, with a warning (an error with --strict)
PLAUSIBLE_MODULUS_GPA = (1.0, 1000.0)
PLAUSIBLE_DENSITY_KG_M3 = (500.0, 25_000.0)
PLAUSIBLE_VISCOSITY_PA_S = (1e-4, 1.0)
"""Oil viscosities (engine oils at operating temperature: a few mPa s)."""
PLAUSIBLE_STIFFNESS_N_M = 1e13
PLAUSIBLE_DAMPING_N_S_M = 1e9
"""|Linear bearing coefficients| above these warn (stiffer than any bearing: a unit mistake?);
negative direct (xx, yy) coefficients warn too (an active or unstable support?)."""
PLAUSIBLE_CLEARANCE_RATIO = (1e-4, 2e-2)
"""Radial clearance / radius C/R of a film (bearings are typically 1e-3..3e-3)."""
JOURNAL_RADIUS_TOLERANCE = 0.02
"""A journal radius more than 2 % above the shaft radius at its node warns (a sleeve, or a
typo); one below the shaft radius is an error (that shaft does not fit the bearing)."""
MIN_PLAUSIBLE_ROTOR_LENGTH_MM = 10.0
"""A whole rotor shorter than this warns: most likely lengths in m typed into _mm fields."""

MAX_TABLE = 10_000
"""Most entries of a table column (``speeds_rpm`` and the coefficients tabulated against it)."""
