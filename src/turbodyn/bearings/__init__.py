"""Film physics of floating ring and plain journal bearings.

| module            | responsibility                                                          |
|-------------------|-------------------------------------------------------------------------|
| `film_table`      | the film table: bodies, surface speeds, geometry, viscosity of each film |
| `_film_kernels`   | numba kernels of the film physics: force/torque, analytic Jacobian,      |
|                   | squeeze-film coefficients, Ocvirk law                                    |
| `_equilibrium_kernels` | compiled static-equilibrium Newton solver, coefficients over speeds |
| `_kernels`        | backward-compatible alias of both kernel modules                        |
| `coefficients`    | FilmCoefficients, BearingCoefficients (linearised K, C)                 |
| `film`            | Python API of one film, numpy reference twin, Ocvirk closed forms       |
| `ring`            | ring speed from the torque balance; Petroff limit                       |
| `equilibrium`     | static equilibrium of the whole rotor (condensed FE + films + rings)    |
| `_equilibrium_model` | its condensed model (`_Prepared`, cached) and raw solver output (`_Raw`) |
| `_equilibrium_errors` | its error messages: bearing, film, speed, remedy, starvation hint   |
| `equilibrium_results` | its results: FilmState, BearingState, Equilibrium, EquilibriumSweep |
| `linearize`       | film stiffness and damping at the equilibrium, one speed or a sweep     |
| `thermal`         | lumped thermal model of the films (docs/thermal.md)                     |
| `reynolds`        | finite-length film: the Reynolds equation, direct (reference) solver    |
| `reynolds_table`  | its interpolation tables (build, cache, numpy twin): every analysis'    |
|                   | fast path                                                               |
| `_reynolds_table_file` | a table's disk cache file (read, atomic write)                      |
| `reynolds_fields` | per-film pressure fields at the static equilibrium                      |
| `reynolds_transient` | the mass-conserving film with its fill as a state, along a motion |
| `_reynolds_grid`  | the finite-volume grid shared by the solver and the tables              |
| `_reynolds_kernels`, `_reynolds_patches` | compiled table evaluation: forces, Jacobian; |
|                   | the bicubic Hermite patches                                              |
| `_reynolds_layout` | constants shared by the table builder and the kernels                  |
| `_reynolds_fed`, `_reynolds_fed_nodes` | tables of fed films: feed, supply-ratio nodes, |
|                   | node solves                                                              |
| `_reynolds_jfo`   | compiled node solvers: Swift-Stieber active set, mass-conserving Newton |
| `_reynolds_band_lu` | the Newton's banded LU and its restarts from checkpoints              |
| `_reynolds_jfo_band` | the mass-conserving table's node data, optional band regularisation |

Derivation and modelling choices: ``docs/film_model.md``.
"""
from __future__ import annotations

from .coefficients import BearingCoefficients, FilmCoefficients
from .equilibrium import (BearingState, Equilibrium, EquilibriumSweep, FilmState,
                          equilibrium_sweep, static_equilibrium)
from .film import (CouetteArc, FilmForces, FilmGeometry, FilmOptions, TorqueRadius, bearing_films,
                   film_forces, film_forces_reference, film_jacobian, ocvirk_attitude_angle,
                   ocvirk_eccentricity, ocvirk_load, squeeze_film_coefficients)
from .linearize import CoefficientSweep, bearing_coefficients, bearing_coefficients_sweep
from .ring import petroff_ring_speed_ratio, ring_speed, ring_torque

__all__ = [
    "BearingCoefficients", "FilmCoefficients",
    "BearingState", "Equilibrium", "EquilibriumSweep", "FilmState", "equilibrium_sweep",
    "static_equilibrium", "CouetteArc", "FilmForces", "FilmGeometry", "FilmOptions",
    "TorqueRadius", "bearing_films", "film_forces", "film_forces_reference", "film_jacobian",
    "ocvirk_attitude_angle", "ocvirk_eccentricity", "ocvirk_load", "squeeze_film_coefficients",
    "CoefficientSweep",
    "bearing_coefficients", "bearing_coefficients_sweep", "petroff_ring_speed_ratio",
    "ring_speed", "ring_torque",
]
