"""The angular-acceleration term Omega' Ga q of the run-up equations.

Derivation and convention: docs/runup.md, "The Omega' term". The checks are independent of the
implementation: a closed-form element matrix, the Lagrangian consistency condition
G = Ga - Ga^T, a first integral of the free-free rotor under a spin ramp that holds only with the
term, and the compiled Jacobian against central differences on a ramp steep enough for the
term to matter.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from _rhs_fd import rhs_differences

from turbodyn.fe.assemble import assemble_rotor
from turbodyn.fe.timoshenko import (
    Section,
    disk_gyroscopic_acceleration,
    disk_matrices,
    element_gyroscopic_acceleration,
    element_matrices,
)
from turbodyn.model.components import Gravity, LinearBearing
from turbodyn.model.io import load_model
from turbodyn.transient import LinearProfile, run_up
from turbodyn.transient.runup import equilibrium_state
from turbodyn.transient.system import build_system, rotor_jac, rotor_rhs
from turbodyn.units import hz

XZ = [0, 3, 4, 7]   # (x1, beta1, x2, beta2)
YZ = [1, 2, 5, 6]   # (y1, alpha1, y2, alpha2)


@pytest.fixture(scope="module")
def seed():
    return load_model("seed")


def _section(kappa):
    return Section(0.039, 0.011, 0.004, 7860.0, 200e9, 200e9 / 2.6, kappa)


def _rotary_inertia_closed_form(sec):
    """Rotary-inertia matrix of the Timoshenko element in one plane, DOFs (w1, psi1, w2, psi2),
    in closed form (Przemieniecki 1968; Friswell et al. 2010 ch. 5; Nelson 1980)."""
    L, f, rho, I = sec.length_m, sec.shear_parameter, sec.density_kg_m3, sec.second_moment_m4
    a = (3 - 15 * f) * L
    b = (4 + 5 * f + 10 * f * f) * L * L
    c = (-1 - 5 * f + 5 * f * f) * L * L
    return rho * I / (30 * L * (1 + f) ** 2) * np.array([
        [36, a, -36, a], [a, b, -a, c], [-36, -a, 36, -a], [a, c, -a, b]])


@pytest.mark.parametrize("kappa", [0.0, 0.85], ids=["euler_bernoulli", "timoshenko"])
def test_element_ga_is_the_rotary_inertia_integral_and_one_block_of_g(kappa):
    """Ga = -int rho Ip N_beta^T N_alpha dz: rows (x, beta), columns (y, alpha), equal to the
    closed-form rotary-inertia matrix (rho Ip = 2 rho I) with alpha = -dy/dz; G = Ga - Ga^T
    (the condition any spin-angle convention must meet)."""
    sec = _section(kappa)
    assert (sec.shear_parameter > 0.01) == (kappa > 0)
    Ga = element_gyroscopic_acceleration(sec)
    G = element_matrices(sec)[2]
    s = np.diag([1.0, -1.0, 1.0, -1.0])  # (y, alpha) -> (y, dy/dz)
    ref = 2.0 * _rotary_inertia_closed_form(sec) @ s
    scale = np.abs(ref).max()
    np.testing.assert_allclose(Ga[np.ix_(XZ, YZ)], ref, rtol=0, atol=1e-12 * scale)
    mask = np.ones((8, 8), bool)
    mask[np.ix_(XZ, YZ)] = False
    assert np.all(Ga[mask] == 0.0)
    np.testing.assert_allclose(Ga - Ga.T, G, rtol=0, atol=1e-14 * scale)


def test_disk_ga_and_assembled_rotor():
    ip = 81e-6
    Ga = disk_gyroscopic_acceleration(ip)
    G = disk_matrices(0.3, ip, 77e-6)[1]
    expected = np.zeros((4, 4))
    expected[3, 2] = -ip  # beta-row: Id beta'' - Ip Omega alpha' - Ip Omega' alpha
    assert np.array_equal(Ga, expected)
    assert np.array_equal(Ga - Ga.T, G)
    rot = assemble_rotor(load_model("seed"))
    assert rot.Ga.shape == rot.G.shape
    np.testing.assert_allclose(rot.Ga - rot.Ga.T, rot.G, rtol=0, atol=1e-14 * np.abs(rot.G).max())


def _free_rotor(model):
    """The seed's rotor, free-free: bearings without stiffness or damping, no gravity."""
    z = np.zeros((2, 2))
    return dataclasses.replace(
        model, bearings=tuple(LinearBearing(f"free{n}", n, z, z) for n in (2, 3)),
        gravity=Gravity(enabled=False), unbalances=())


def _spin_momentum_y(model, q):
    """sum over disks and shaft of -Ip alpha (Omega times it is the y component of the spin
    angular momentum of the tilted rotor: the body axis tilted by alpha about x points along
    (0, -alpha, 1)), from the kinematics: for a Timoshenko element
    int alpha dz = (y1 - y2 + phi L (alpha1 + alpha2) / 2) / (1 + phi) (integral of its
    rotation shape functions)."""
    from turbodyn.fe.assemble import element_sections
    out = np.zeros(q.shape[0])
    for d in model.disks:
        out -= d.polar_inertia_kg_m2 * q[:, 4 * (d.node - 1) + 2]
    for e, sec in enumerate(element_sections(model)):
        L, f = sec.length_m, sec.shear_parameter
        y1, a1, y2, a2 = (q[:, 4 * e + k] for k in (1, 2, 5, 6))
        int_alpha = (y1 - y2 + 0.5 * f * L * (a1 + a2)) / (1 + f)
        out -= sec.density_kg_m3 * 2 * sec.second_moment_m4 * int_alpha
    return out


def test_free_rotor_spin_ramp_conserves_the_cyclic_momentum(seed):
    """A free-free rotor spun up from 1000 to 3000 Hz in 10 ms (Omega' = 1.26e6 rad/s^2),
    started tilted and whirling with flexible content. With the spin angle prescribed after
    beta (rotation about the fixed y axis), beta is cyclic: its momentum, the inertial y
    component of the angular momentum H_y = r_beta^T M q' - Omega int rho Ip alpha dz (r_beta
    the rigid rotation about y; the spin part from the kinematics, `_spin_momentum_y`, equal
    to Omega r_beta^T Ga q), is conserved exactly. Without the term it drifts by
    int Omega' r_beta^T Ga q dt (measured 2.1 x its initial value); the momentum of the other
    convention (alpha first) is not conserved by these equations (2.2 x).
    Measured with the term: 2-3e-12 relative from rtol 1e-5 to 1e-9 (H_y is linear in the
    state, which the method keeps to round-off); asserted at 1e-3 x rtol."""
    free = _free_rotor(seed)
    rot = assemble_rotor(free)
    n = 4 * free.n_nodes
    z = free.node_positions_m
    r_beta = np.zeros(n)
    r_beta[0::4] = z
    r_beta[3::4] = 1.0
    r_alpha = np.zeros(n)
    r_alpha[1::4] = -z
    r_alpha[2::4] = 1.0
    assert np.abs(rot.K @ r_beta).max() < 1e-12 * np.abs(rot.K).max()
    y0 = np.zeros(2 * n)
    y0[2:n:4], y0[3:n:4] = 1e-3, 0.5e-3          # tilted ...
    y0[1:n:4], y0[0:n:4] = -1e-3 * z, 0.5e-3 * z  # ... rigidly
    y0[n + 2::4], y0[n + 3::4] = 2.0, -1.0        # tilt rates without translation: flexible
    rtol = 1e-5
    drift = {}
    for on in (True, False):
        r = run_up(free, LinearProfile(hz(1000.0), hz(3000.0), 0.01), duration_s=0.01, rtol=rtol,
                   atol=1e-12, initial_state=y0, store_state=True, eccentricity_limit=None,
                   sample_rate_hz=1e5, angular_acceleration_term=on)
        assert r.status == "completed"
        Y = r.dataset.state.values
        q, v = Y[:, :n], Y[:, n:]
        w = 2 * np.pi * r.dataset.speed_hz.values
        spin_y = _spin_momentum_y(free, q)
        np.testing.assert_allclose(q @ rot.Ga.T @ r_beta, spin_y, rtol=1e-10,
                                   atol=1e-10 * np.abs(spin_y).max())
        h_y = v @ rot.M @ r_beta + w * spin_y
        h_x_other = v @ rot.M @ r_alpha + w * (q @ -rot.Ga @ r_alpha)  # alpha-first convention
        drift[on] = (np.ptp(h_y) / abs(h_y[0]), np.ptp(h_x_other) / abs(h_x_other[0]))
    assert drift[True][0] < 1e-3 * rtol, drift
    assert drift[False][0] > 1.0, drift   # without the term: not conserved
    assert drift[True][1] > 1.0, drift    # the other convention's momentum: not conserved


@pytest.mark.parametrize("ramp_s", [0.5, 1e-4], ids=["seed_ramp", "steep_ramp"])
def test_jacobian_with_the_term_matches_central_differences(seed, ramp_s):
    """Full Jacobian and its df/dt row (Omega'' = 0 on a piece: the term adds nothing to it)
    against central differences, on the seed ramp and on 1000 -> 3000 Hz in 0.1 ms, where
    Omega' Ga is up to 1.1 % of the largest entry of a rotor row (the seed's 0.5 s ramp: 2e-6,
    below what central differences resolve), in a tilted, whirling state. Measured: largest
    difference 2.9e-8 of a row's scale."""
    s = build_system(seed, n_knots=3, unbalance_offset_m=5e-6)
    off = build_system(seed, n_knots=3, unbalance_offset_m=5e-6, angular_acceleration_term=False)
    tk, wk, pk = LinearProfile(hz(1000.0), hz(3000.0), ramp_s).arrays(ramp_s)
    s.set_profile(tk, wk, pk)
    off.set_profile(tk, wk, pk)
    y = equilibrium_state(s, wk[0])
    y[2:s.ng:4] += 2e-4    # alpha
    y[3:s.ng:4] -= 1e-4    # beta
    y[s.sl_v] = 1e-3
    n = s.n_state
    t = 0.3 * ramp_s
    J = np.empty((n + 1, n))
    rotor_jac(t, y, s.pf, s.pi, 0, J)
    J_off = np.empty((n + 1, n))
    rotor_jac(t, y, off.pf, off.pi, 0, J_off)
    fd = rhs_differences(rotor_rhs, s, t, y, 1e-7 * ramp_s)
    scale = np.abs(fd[:n]).max(axis=1, keepdims=True) + 1e-300
    assert (np.abs(J[:n] - fd[:n]) / scale).max() < 1e-5
    assert np.abs(J[n] - fd[n]).max() < 1e-6 * np.abs(fd[n]).max()
    assert np.array_equal(J[n], J_off[n])
    term = (np.abs(J[:n] - J_off[:n]) / scale).max()
    if ramp_s < 1e-3:
        assert term > 5e-3, term  # the check above resolves the term to better than 0.2 %
    else:
        assert 0 < term < 1e-5, term


def test_switch_is_recorded_and_off_reproduces_the_old_equations(seed):
    """`angular_acceleration_term=False` packs zeros (the equations without the term); the
    dataset records the setting; at constant speed the term is inactive."""
    on = build_system(seed)
    off = build_system(seed, angular_acceleration_term=False)
    assert on.angular_acceleration_term and not off.angular_acceleration_term
    r = run_up(seed, hz(1500.0), duration_s=2e-4, rtol=1e-6, sample_rate_hz=2e4)
    r_off = run_up(seed, hz(1500.0), duration_s=2e-4, rtol=1e-6, sample_rate_hz=2e4,
                   angular_acceleration_term=False)
    assert r.dataset.attrs["angular_acceleration_term"] == "on"
    assert r_off.dataset.attrs["angular_acceleration_term"] == "off"
    np.testing.assert_array_equal(r.dataset.x_m.values, r_off.dataset.x_m.values)
