"""Nonlinear run-up vs the linear model (issue 4, validation (d)), and the analytic df/dt."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from turbodyn.analysis.unbalance import unbalance_response
from turbodyn.model.components import Unbalance
from turbodyn.model.io import load_model
from turbodyn.transient import ConstantSpeed, HousingExcitation, LinearProfile, run_up
from turbodyn.transient.runup import equilibrium_state
from turbodyn.transient.system import build_system, rotor_jac, rotor_rhs


def _harmonic_fit(t, phi, x):
    """Least-squares x = a cos(phi) + b sin(phi) + c: the complex amplitude a - i b."""
    A = np.column_stack([np.cos(phi), np.sin(phi), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(A, x, rcond=None)
    return coef[0] - 1j * coef[1]


def test_steady_unbalance_response_matches_linear_model():
    """(d)(i) Linear bearings (damped so that transients decay within ~1 s): the synchronous
    amplitude of the time integration after the transients equals unbalance_response to 1 %."""
    m = load_model("friswell_5_9_1")
    brs = tuple(dataclasses.replace(b, damping_n_s_m=np.diag([1e4, 1e4]),
                                    stiffness_n_m=np.array([[1e6, 0.0], [0.0, 1.5e6]]))
                for b in m.bearings)
    unb = (Unbalance("u1", m.disks[0].name, 1e-4, 0.0),
           Unbalance("u2", m.disks[1].name, 1e-4, 1.0))
    m = dataclasses.replace(m, bearings=brs, unbalances=unb)
    f = 25.0
    T = 1.2  # slowest mode decays at 7.8 1/s: exp(-7.8 * 1.0) = 4e-4
    res = run_up(m, ConstantSpeed(f), duration_s=T, rtol=1e-7, atol=1e-12,
                 sample_rate_hz=2000.0, eccentricity_limit=None)
    assert res.status == "completed"
    ds = res.dataset
    win = ds.time_s.values >= T - 0.2  # the last 5 revolutions
    t = ds.time_s.values[win]
    phi = ds.rotor_angle_rad.values[win]
    lin = unbalance_response(m, [2 * math.pi * f])
    resp = lin.response.isel(speed=0)
    nodes = sorted({d.node for d in m.disks} | {b.node for b in m.bearings})
    for node in nodes:
        for k, var in enumerate(("x_m", "y_m")):
            z = _harmonic_fit(t, phi, ds[var].sel(node=node).values[win])
            ref = complex(resp.sel(node=node).isel(direction=k).values)
            assert abs(z) == pytest.approx(abs(ref), rel=1e-2), (node, var, abs(z), abs(ref))


@pytest.mark.parametrize("housing", [None, HousingExcitation(2e-6, 1e-6, frequency_hz=700.0,
                                                             phase_y_rad=0.3)])
def test_analytic_time_derivative_matches_finite_differences(housing):
    seed = load_model("seed")
    s = build_system(seed, n_knots=3, unbalance_offset_m=5e-6, housing=housing)
    tk, wk, pk = LinearProfile(1000.0, 3000.0, 0.5).arrays(0.5)
    s.set_profile(tk, wk, pk)
    y = equilibrium_state(s, wk[0])
    y[s.sl_v] = 1e-3
    n = s.n_state
    J = np.empty((n + 1, n))
    t = 0.01
    rotor_jac(t, y, s.pf, s.pi, 0, J)
    Jn = np.empty((n, n))
    rotor_jac(t, y, s.pf, s.pi, 0, Jn)
    assert np.array_equal(J[:n], Jn)
    fp, fm = np.empty(n), np.empty(n)
    dt = 1e-7
    rotor_rhs(t + dt, y, s.pf, s.pi, 0, fp)
    rotor_rhs(t - dt, y, s.pf, s.pi, 0, fm)
    fd = (fp - fm) / (2 * dt)
    scale = np.abs(fd).max()
    assert np.abs(J[n] - fd).max() < 1e-6 * scale
    for sl in (s.sl_v, slice(s.n_positions + s.ng, n)):
        assert np.abs(J[n, sl] - fd[sl]).max() <= 1e-5 * np.abs(fd[sl]).max() + 1e-300
