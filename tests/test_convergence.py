"""Mesh convergence of the bending frequencies of a simply supported, non-rotating beam.

Reference: the exact frequencies of a simply supported Timoshenko beam. With w = W sin(k z),
psi = Psi cos(k z), k = n pi / L, the two Timoshenko equations give

    (kappa G A k^2 - rho A w^2) (E I k^2 + kappa G A - rho I w^2) - (kappa G A k)^2 = 0,

a quadratic in w^2 whose smaller root is the n-th bending frequency. Without shear deformation
(shear_coefficient = "none", i.e. phi = 0: a Rayleigh beam) it reduces to
w^2 = E I k^4 / (rho A + rho I k^2).

Expected rates (Rayleigh-Ritz: the eigenvalue error is of the order of the squared energy-norm
error of the element space):
* Euler-Bernoulli/Rayleigh element (cubic w): O(h^4);
* Timoshenko interdependent-interpolation element: the shear strain w' - psi is constant in
  each element, so its energy-norm error is O(h) and the frequency error tends to O(h^2) - with a
  small constant, the shear energy being a small part of the total (about 1e-5 at 32 elements).
The FE problem keeps the x-z plane (x, beta) with x = 0 at both ends (beta free).
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import eigh

from turbodyn.fe.assemble import assemble_rotor
from turbodyn.fe.timoshenko import cowper_shear_coefficient
from turbodyn.model.components import Material, Model, ShaftSection

STEEL = Material("steel", 7810.0, 211e9, 81.2e9)
L, D = 0.5, 0.05
A, I = np.pi / 4 * D**2, np.pi / 64 * D**4
E, G, RHO = STEEL.youngs_modulus_pa, STEEL.shear_modulus_pa, STEEL.density_kg_m3
MESHES = (4, 8, 16, 32)


def exact_timoshenko(n: int, kappa: float) -> float:
    k = n * np.pi / L
    kga = kappa * G * A
    c2 = RHO * A * RHO * I
    c1 = -(kga * k**2 * RHO * I + RHO * A * (E * I * k**2 + kga))
    c0 = kga * k**2 * (E * I * k**2 + kga) - (kga * k) ** 2
    return float(np.sqrt(np.min(np.roots([c2, c1, c0]).real)))


def exact_rayleigh(n: int) -> float:
    k = n * np.pi / L
    return float(np.sqrt(E * I * k**4 / (RHO * A + RHO * I * k**2)))


def fe_frequencies(elements: int, shear_coefficient, count: int = 3) -> np.ndarray:
    model = Model("beam", (ShaftSection(L, D, 0.0, STEEL, elements),),
                  shear_coefficient=shear_coefficient)
    r = assemble_rotor(model)
    n = model.n_nodes
    plane = np.sort(np.r_[0:4 * n:4, 3:4 * n:4])  # x and beta of every node
    keep = [i for i in plane if i not in (0, 4 * (n - 1))]  # pinned: x = 0 at both ends
    lam = eigh(r.K[np.ix_(keep, keep)], r.M[np.ix_(keep, keep)], eigvals_only=True)
    return np.sqrt(lam[:count])


def observed_orders(errors: np.ndarray) -> np.ndarray:
    return np.log2(errors[:-1] / errors[1:])


def test_rayleigh_beam_converges_at_fourth_order():
    exact = np.array([exact_rayleigh(n) for n in (1, 2, 3)])
    err = np.array([np.abs(fe_frequencies(ne, "none") - exact) / exact for ne in MESHES])
    assert np.all(np.diff(err, axis=0) < 0)
    orders = observed_orders(err)
    np.testing.assert_allclose(orders[-1], 4.0, atol=0.05)  # 16 -> 32 elements
    assert err[-1, 0] < 1e-7


def test_timoshenko_beam_converges_to_exact_frequencies():
    kappa = cowper_shear_coefficient(STEEL.poisson_ratio, D, 0.0)
    exact = np.array([exact_timoshenko(n, kappa) for n in (1, 2, 3)])
    # shear matters here: the Timoshenko values are 0.9 %, 3.3 %, 6.6 % below the Rayleigh ones
    assert exact[2] < 0.94 * exact_rayleigh(3)
    err = np.array([np.abs(fe_frequencies(ne, "cowper") - exact) / exact for ne in MESHES])
    assert np.all(np.diff(err, axis=0) < 0)
    orders = observed_orders(err)
    np.testing.assert_allclose(orders[-1], 2.0, atol=0.1)  # asymptotic O(h^2), see docstring
    assert np.all(orders > 1.9)
    assert err[-1, 0] < 1e-5 and err[-1, 2] < 1e-3


@pytest.mark.parametrize("n", [1, 2, 3])
def test_fe_frequencies_approach_from_above(n):
    """Rayleigh-Ritz bound: consistent-mass FE frequencies are upper bounds of the exact ones."""
    kappa = cowper_shear_coefficient(STEEL.poisson_ratio, D, 0.0)
    for ne in MESHES:
        assert fe_frequencies(ne, "cowper")[n - 1] > exact_timoshenko(n, kappa)
