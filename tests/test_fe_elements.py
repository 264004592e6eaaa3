"""Properties of the Timoshenko rotor matrices, checked against hand calculations.

References: rigid-body kinematics (a free rotor's stiffness does no work on rigid motions),
the mass and polar inertia of cylinders, and the Timoshenko cantilever under a tip load,
w = P L^3 / (3 E I) + P L / (kappa G A), psi = P L^2 / (2 E I) (exact: the element stiffness
is exact for a uniform beam without distributed load, so any mesh reproduces it).
"""
from __future__ import annotations

import numpy as np
import pytest

from turbodyn.fe.assemble import (DOFS_PER_NODE, assemble_rotor, element_sections,
                                  rotor_mass_properties)
from turbodyn.fe.timoshenko import cowper_shear_coefficient, element_matrices
from turbodyn.model.components import Disk, Material, Model, PointMass, ShaftSection

STEEL = Material("steel", 7810.0, 211e9, 81.2e9)
ALU = Material("alu", 2700.0, 70e9, 26e9)


def free_rotor() -> Model:
    """Stepped, partly hollow, two materials, disks and a point mass; no bearings."""
    sections = (ShaftSection(0.12, 0.04, 0.0, STEEL, 3),
                ShaftSection(0.20, 0.06, 0.02, STEEL, 4),
                ShaftSection(0.08, 0.03, 0.01, ALU, 2))
    disks = (Disk("a", 1, 1.3, 0.004, 0.0025), Disk("b", 6, 2.1, 0.011, 0.006))
    return Model("free", sections, disks=disks, point_masses=(PointMass("p", 10, 0.4),))


def rigid_motions(model: Model) -> np.ndarray:
    """Columns: translation x, translation y, rotation in the x-z plane (x = z, beta = 1),
    rotation in the y-z plane (y = z, alpha = -dy/dz = -1)."""
    z = model.node_positions_m
    n = model.n_nodes
    R = np.zeros((DOFS_PER_NODE * n, 4))
    R[0::4, 0] = 1.0
    R[1::4, 1] = 1.0
    R[0::4, 2] = z
    R[3::4, 2] = 1.0
    R[1::4, 3] = z
    R[2::4, 3] = -1.0
    return R


def test_element_matrix_symmetries():
    for sec in element_sections(free_rotor()):
        M, K, G = element_matrices(sec)
        np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-12 * np.abs(M).max())
        np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-12 * np.abs(K).max())
        np.testing.assert_allclose(G, -G.T, rtol=0, atol=1e-12 * np.abs(G).max())
        assert np.linalg.eigvalsh(M).min() > 0


def test_free_rotor_has_exactly_four_rigid_modes():
    model = free_rotor()
    r = assemble_rotor(model)
    np.testing.assert_allclose(r.M, r.M.T, atol=1e-12 * np.abs(r.M).max())
    np.testing.assert_allclose(r.K, r.K.T, atol=1e-12 * np.abs(r.K).max())
    np.testing.assert_allclose(r.G, -r.G.T, atol=1e-12 * np.abs(r.G).max())
    assert np.linalg.eigvalsh(r.M).min() > 0
    R = rigid_motions(model)
    # the stiffness does no work on rigid motions: K R = 0 (relative to the size of K)
    assert np.abs(r.K @ R).max() <= 1e-9 * np.abs(r.K).max()
    # and these are the only ones: 4 zero eigenvalues, all others clearly positive
    lam = np.linalg.eigvalsh(r.K)
    scale = lam.max()
    assert np.sum(np.abs(lam) < 1e-10 * scale) == 4
    assert lam.min() > -1e-10 * scale
    assert np.sort(lam)[4] > 1e-6 * scale


def test_total_mass_and_polar_inertia_by_hand():
    model = free_rotor()
    r = assemble_rotor(model)
    R = rigid_motions(model)
    mass = 0.0
    ip = 0.0
    for s in model.sections:
        mass += s.material.density_kg_m3 * np.pi / 4 * (s.outer_diameter_m**2
                                                        - s.inner_diameter_m**2) * s.length_m
        ip += s.material.density_kg_m3 * np.pi / 32 * (s.outer_diameter_m**4
                                                       - s.inner_diameter_m**4) * s.length_m
    mass += 1.3 + 2.1 + 0.4
    ip += 0.004 + 0.011
    # kinetic energy of a rigid translation: r^T M r = total mass, in both planes
    assert R[:, 0] @ r.M @ R[:, 0] == pytest.approx(mass, rel=1e-12)
    assert R[:, 1] @ r.M @ R[:, 1] == pytest.approx(mass, rel=1e-12)
    # gyroscopic coupling of the two rigid rotations: (alpha = 1, y = -z)^T G (beta = 1, x = z)
    ra, rb = -R[:, 3], R[:, 2]
    assert ra @ r.G @ rb == pytest.approx(ip, rel=1e-12)
    props = rotor_mass_properties(model)
    assert props["mass_kg"] == pytest.approx(mass, rel=1e-12)
    assert props["polar_inertia_kg_m2"] == pytest.approx(ip, rel=1e-12)


@pytest.mark.parametrize("elements", [1, 5])
@pytest.mark.parametrize("inner_diameter", [0.0, 0.03])
def test_cantilever_tip_deflection_and_rotation(elements, inner_diameter):
    L, do, P = 0.4, 0.05, 1000.0
    model = Model("cantilever", (ShaftSection(L, do, inner_diameter, STEEL, elements),))
    r = assemble_rotor(model)
    free = np.arange(DOFS_PER_NODE, r.K.shape[0])  # clamp node 1: drop its 4 DOFs
    K = r.K[np.ix_(free, free)]
    A = np.pi / 4 * (do**2 - inner_diameter**2)
    I = np.pi / 64 * (do**4 - inner_diameter**4)
    kappa = cowper_shear_coefficient(STEEL.poisson_ratio, do, inner_diameter)
    E, G = STEEL.youngs_modulus_pa, STEEL.shear_modulus_pa
    w = P * L**3 / (3 * E * I) + P * L / (kappa * G * A)
    psi = P * L**2 / (2 * E * I)
    tip = DOFS_PER_NODE * (model.n_nodes - 1) - DOFS_PER_NODE  # first DOF of the tip node
    for direction, rot, sign in ((0, 3, 1.0), (1, 2, -1.0)):  # x -> beta = +dx/dz; y -> alpha
        f = np.zeros(K.shape[0])
        f[tip + direction] = P
        q = np.linalg.solve(K, f)
        assert q[tip + direction] == pytest.approx(w, rel=1e-10)
        assert q[tip + rot] == pytest.approx(sign * psi, rel=1e-10)
        # the other plane stays at rest
        other = 1 - direction
        assert abs(q[tip + other]) <= 1e-12 * w


def test_static_deflection_of_a_simply_supported_beam_under_gravity():
    """Uniform load w = rho A g on supports of stiffness k: at midspan
    y = -(5 w L^4 / (384 E I) + w L^2 / (8 kappa G A) + w L / (2 k)), at the ends the section
    rotation alpha = -dy/dz = +w L^3 / (24 E I); each bearing pushes up with w L / 2. The
    interdependent Timoshenko element with the consistent load is nodally exact (its shape
    functions solve the homogeneous beam equations)."""
    from turbodyn.analysis.static import static_deflection
    from turbodyn.model.components import Gravity, LinearBearing

    L, d, k = 1.2, 0.04, 1e8
    model = Model("ss", (ShaftSection(L, d, 0.0, STEEL, 8),),
                  bearings=tuple(LinearBearing(f"b{n}", n, k * np.eye(2), np.zeros((2, 2)))
                                 for n in (1, 9)), gravity=Gravity(True, 9.81, (0.0, -1.0)))
    ds = static_deflection(model)
    A, I = np.pi / 4 * d**2, np.pi / 64 * d**4
    kappa = cowper_shear_coefficient(STEEL.poisson_ratio, d, 0.0)
    E, G = STEEL.youngs_modulus_pa, STEEL.shear_modulus_pa
    w = STEEL.density_kg_m3 * A * 9.81
    mid = 5 * w * L**4 / (384 * E * I) + w * L**2 / (8 * kappa * G * A) + w * L / (2 * k)
    y = ds["displacement_m"].sel(direction="y").values
    assert y[4] == pytest.approx(-mid, rel=1e-10)
    assert ds["rotation_rad"].sel(node=1, rotation="alpha").item() == pytest.approx(
        w * L**3 / (24 * E * I), rel=1e-10)
    np.testing.assert_allclose(ds["displacement_m"].sel(direction="x"), 0.0, atol=1e-20)
    np.testing.assert_allclose(ds["bearing_force_n"].sel(direction="y"), [w * L / 2] * 2,
                               rtol=1e-10)
    assert ds["bearing_force_n"].sum().item() == pytest.approx(ds.attrs["weight_n"], rel=1e-10)
    for v in ds.variables.values():
        assert v.dtype.kind in "OU" or "units" in v.attrs


def test_static_deflection_input_errors():
    from turbodyn.analysis.static import static_deflection
    from turbodyn.errors import AnalysisInputError
    from turbodyn.model.io import load_model

    with pytest.raises(AnalysisInputError) as exc:
        static_deflection(free_rotor())
    assert str(exc.value) == ("model 'free': has no bearings; a static deflection needs the "
                              "rotor supported")
    with pytest.raises(AnalysisInputError) as exc:
        static_deflection(load_model("seed"), 0.0)
    assert str(exc.value) == ("speed_rad_s: model 'seed' has film bearings, which carry no load "
                              "at standstill; give a rotor speed > 0 rad/s (got 0.0)")


def test_film_bearing_static_equilibrium_is_delegated_and_balances_the_weight():
    from turbodyn.analysis.static import static_deflection
    from turbodyn.model.io import load_model

    ds = static_deflection(load_model("seed"), 100000 * np.pi / 30)
    force = ds["bearing_force_n"].sum("bearing").values
    assert force[1] == pytest.approx(ds.attrs["weight_n"], rel=1e-8)  # rings carry their own
    assert abs(force[0]) < 1e-8 * ds.attrs["weight_n"]
    assert ds["eccentricity_ratio"].dims == ("bearing", "film")
    assert np.all((ds["ring_speed_ratio"].values > 0.2) & (ds["ring_speed_ratio"].values < 0.5))
    assert np.isnan(ds["pin_reaction_n"].values).all()  # full-floating rings: no pin


def test_semi_floating_static_deflection_reports_the_pin_reaction():
    """Pinned rings: the pins carry the bearing loads plus the ring weights (the outer squeeze
    films carry nothing statically), so the pin reactions sum to the rotor + ring weight."""
    from dataclasses import replace

    from turbodyn.analysis.static import static_deflection
    from turbodyn.model.io import load_model

    seed = load_model("seed")
    semi = replace(seed, bearings=tuple(replace(b, kind="semi_floating") for b in seed.bearings))
    ds = static_deflection(semi, 100000 * np.pi / 30)
    pin = ds["pin_reaction_n"].values
    rings = sum(b.ring_mass_kg for b in semi.bearings) * 9.80665
    assert pin.sum(axis=0) == pytest.approx([0.0, ds.attrs["weight_n"] + rings], rel=1e-8,
                                            abs=1e-12)
    assert np.all(ds["ring_speed_ratio"].values == 0.0)
    assert np.all(ds["eccentricity_ratio"].sel(film="outer").values == 0.0)
