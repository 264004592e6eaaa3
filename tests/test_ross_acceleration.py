"""turbodyn's angular-acceleration matrix Ga against ROSS's `Ksdt` (shaft `Kst` + disk `Kdt`).

Optional, marker `ross` (run: `.venv-ross/bin/python -m pytest -m ross
tests/test_ross_acceleration.py`; docs/ross_comparison.md). ROSS 2.3 writes the run-up equation
as M q'' + (C + Omega G) q' + (K + Omega' Ksdt) q = F. Findings (docs/runup.md, "The Omega'
term"):

* same structure: non-zero only in (x, beta)-rows and (y, alpha)-columns, i.e. the spin angle is
  prescribed after beta (rotation about the fixed y axis), then alpha; turbodyn follows it;
* opposite sign: Ksdt = -Ga. With ROSS's sign Ksdt - Ksdt^T = -G, which no kinetic energy
  gives (Lagrange: G = Ga - Ga^T for every spin-angle convention), and the cyclic momentum of
  a free rotor is not conserved; turbodyn keeps the sign of the derivation;
* ROSS's `Kst` is the Euler-Bernoulli rotary-inertia matrix even for its Timoshenko element
  (no shear parameter), while its G uses the Timoshenko shape functions; turbodyn's Ga is the
  block of its own (Timoshenko) G. With shear off the two agree to round-off.
"""
from __future__ import annotations

import os
import sys

import numpy as np
import pytest

pytestmark = pytest.mark.ross

rs = pytest.importorskip("ross")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "benchmarks"))

import peer_models
import ross_peer

from turbodyn.fe.assemble import assemble_rotor, element_sections


def _ross_seed(shear: bool):
    steel = rs.Material(name="seed_steel", rho=peer_models.SEED_STEEL["rho"],
                        E=peer_models.SEED_STEEL["E"], G_s=peer_models.SEED_STEEL["G"])
    shafts = [rs.ShaftElement(L=L, idl=0.0, odl=peer_models.SEED_D_M, material=steel,
                              shear_effects=shear, rotary_inertia=True, gyroscopic=True)
              for L in peer_models.SEED_LENGTHS_M]
    disks = [rs.DiskElement(n=node - 1, m=m, Id=it, Ip=ip, tag=n)
             for n, node, m, ip, it in peer_models.SEED_DISKS]
    k = peer_models._iso(peer_models.SEED_K_N_M)
    c = peer_models._iso(peer_models.SEED_C_N_S_M)
    bearings = [peer_models._ross_bearing(rs, node, k, c)
                for node in peer_models.SEED_BEARING_NODES]
    return rs.Rotor(shafts, disks, bearings)


def _lateral(rotor, mat):
    lat = ross_peer.ross_lateral_dofs(rotor)
    return mat[np.ix_(lat, lat)]


def test_euler_bernoulli_ga_is_minus_ross_ksdt():
    """Shear off in both: turbodyn Ga = -ROSS Ksdt to round-off (same structure, opposite
    sign), G equal; ROSS's Ksdt - Ksdt^T = -G, turbodyn's Ga - Ga^T = +G."""
    rotor = _ross_seed(shear=False)
    model = peer_models.turbodyn_seed(shear_coefficient="none")
    rm = assemble_rotor(model)
    ksdt = _lateral(rotor, rotor.Ksdt())
    g = _lateral(rotor, rotor.G())
    sc = np.abs(rm.Ga).max()
    np.testing.assert_allclose(g, rm.G, rtol=0, atol=1e-12 * np.abs(rm.G).max())
    np.testing.assert_allclose(-ksdt, rm.Ga, rtol=0, atol=1e-12 * sc)
    np.testing.assert_allclose(ksdt - ksdt.T, -g, rtol=0, atol=1e-12 * np.abs(g).max())
    np.testing.assert_allclose(rm.Ga - rm.Ga.T, rm.G, rtol=0, atol=1e-14 * np.abs(rm.G).max())


@pytest.mark.parametrize("case", list(peer_models.CASES))
def test_timoshenko_ga_differs_from_ross_kst_by_the_shear_correction(case):
    """ROSS's Timoshenko rotors: -Ksdt has Ga's structure; the shaft entries
    differ by the shear correction ROSS's Kst leaves out (relative to max |Ga|: 0.47 on the
    seed, phi = 0.24; 0.022 on rotor_example, phi = 0.088)."""
    model, rotor = peer_models.CASES[case][0](), peer_models.CASES[case][1]()
    rm = assemble_rotor(model)
    ksdt = _lateral(rotor, rotor.Ksdt())
    assert np.all(ksdt[rm.Ga == 0.0] == 0.0)
    phi = max(s.shear_parameter for s in element_sections(model))
    diff = np.abs(rm.Ga + ksdt).max() / np.abs(rm.Ga).max()
    assert 0.1 * phi < diff < 3.0 * phi, (diff, phi)


def test_disk_kdt_is_minus_ga():
    ip = 81e-6
    kdt = rs.DiskElement(n=0, m=0.3, Id=77e-6, Ip=ip).Kdt()
    lat = [0, 1, 3, 4]  # ROSS local (x, y, z, alpha, beta, theta) -> (x, y, alpha, beta)
    from turbodyn.fe.timoshenko import disk_gyroscopic_acceleration
    np.testing.assert_array_equal(-kdt[np.ix_(lat, lat)], disk_gyroscopic_acceleration(ip))
