"""Backward-compatible names of the bearing kernels, now two modules.

* `turbodyn.bearings._film_kernels`: the film physics (forces, torques, analytic Jacobian,
  squeeze-film coefficients, Ocvirk law);
* `turbodyn.bearings._equilibrium_kernels`: the compiled Newton of the static equilibrium.

New code imports from those modules directly.
"""
from ._equilibrium_kernels import (B_FRB_FULL as B_FRB_FULL, B_FRB_SEMI as B_FRB_SEMI,
                                   B_LINEAR as B_LINEAR, B_PLAIN as B_PLAIN,
                                   ST_LINESEARCH as ST_LINESEARCH, ST_MAXIT as ST_MAXIT,
                                   ST_NO_CAPACITY as ST_NO_CAPACITY, ST_NONFINITE as ST_NONFINITE,
                                   ST_OK as ST_OK, ST_SINGULAR as ST_SINGULAR,
                                   equilibrium_residual as equilibrium_residual,
                                   equilibrium_sweep_kernel as equilibrium_sweep_kernel,
                                   film_coefficients as film_coefficients,
                                   film_states as film_states, initial_guess as initial_guess,
                                   max_eccentricity as max_eccentricity,
                                   newton_equilibrium as newton_equilibrium)
from ._film_kernels import (COUETTE_FULL as COUETTE_FULL,
                            COUETTE_PRESSURISED as COUETTE_PRESSURISED, RADIUS_FILM as RADIUS_FILM,
                            RADIUS_SURFACE as RADIUS_SURFACE, TWO_PI as TWO_PI,
                            film_forces as film_forces, film_jacobian as film_jacobian,
                            ocvirk_eccentricity as ocvirk_eccentricity,
                            ocvirk_load_function as ocvirk_load_function,
                            squeeze_film_coefficients as squeeze_film_coefficients)
