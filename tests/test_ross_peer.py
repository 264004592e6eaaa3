"""turbodyn against the ROSS peer library (ross-rotordynamics 2.3), same rotors, same formulation.

Optional: needs the 'ross' extra, deselected by default (marker `ross`). Run with

    .venv-ross/bin/python -m pytest -m ross tests/test_ross_peer.py

The rotors and the comparison machinery live in benchmarks/peer_models.py and
benchmarks/ross_peer.py (docs/ross_comparison.md). Same Timoshenko element, same Cowper shear
coefficient, same disk and bearing matrices: matrices agree to round-off and the damped natural
frequencies and log decrements to 1e-6 relative (the observed differences are ~1e-12).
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

RTOL = ross_peer.TOLERANCE  # 1e-6
RPM = np.pi / 30.0
CASE_SPEEDS = [(c, s) for c, speeds in ross_peer.SPEEDS_RPM.items() for s in speeds]


@pytest.fixture(scope="module")
def built():
    """(turbodyn model, ROSS rotor) per case, built once."""
    return {c: (ft(), fr()) for c, (ft, fr) in peer_models.CASES.items()}


@pytest.mark.parametrize("case,rpm", CASE_SPEEDS)
def test_lateral_matrices_agree(built, case, rpm):
    model, rotor = built[case]
    d = ross_peer.matrix_diffs(model, rotor, rpm * RPM)
    assert max(d.values()) < 1e-12, d


@pytest.mark.parametrize("case", list(peer_models.CASES))
def test_shear_coefficient_is_cowper_in_both(built, case):
    model, rotor = built[case]
    assert all(sh.shear_method_calc == "cowper" for sh in rotor.shaft_elements)
    assert model.shear_coefficient == "cowper"
    kappa, dk = ross_peer.shear_coefficients(model, rotor)
    assert dk < 1e-14
    nu = 0.3 if case == "seed" else 211e9 / (2 * 81.2e9) - 1
    assert kappa == pytest.approx(6 * (1 + nu) / (7 + 6 * nu), rel=1e-14)


@pytest.mark.parametrize("case,rpm", CASE_SPEEDS)
def test_modes_agree_with_ross(built, case, rpm):
    """turbodyn.analysis.modal.modes: wd and log dec of every lateral mode within 1e-6."""
    pytest.importorskip("turbodyn.analysis.modal")
    model, rotor = built[case]
    ref = ross_peer.ross_modes(rotor, rpm * RPM)
    td = ross_peer.turbodyn_modes(model, rpm * RPM)
    n_lateral = 2 * 4 * model.n_nodes  # state-space eigenvalues, one of each conjugate pair kept
    assert len(ref.wd) == len(td.wd) == n_lateral // 2
    np.testing.assert_allclose(td.wd, ref.wd, rtol=RTOL, atol=0)
    assert np.max(ross_peer.logdec_diff(td.log_dec, ref.log_dec)) < RTOL


@pytest.mark.parametrize("case,rpm", CASE_SPEEDS)
def test_linear_system_eigenvalues_agree_with_ross(built, case, rpm):
    """The plain state-space solution of `linear_system` (independent of analysis.modal)."""
    model, rotor = built[case]
    ref = ross_peer.ross_modes(rotor, rpm * RPM)
    td = ross_peer.statespace_modes(model, rpm * RPM)
    np.testing.assert_allclose(td.wd, ref.wd, rtol=RTOL, atol=0)
    assert np.max(ross_peer.logdec_diff(td.log_dec, ref.log_dec)) < RTOL


def test_rebuilt_rotor_example_is_ross_rotor_example(built):
    """Our data for `ross.rotor_example()` rebuild it exactly in ROSS itself."""
    a = rs.rotor_example()
    b = peer_models._ross_example(peer_models.EX_K, peer_models.EX_C)
    for m in ("M", "K", "C"):
        fa, fb = getattr(a, m), getattr(b, m)
        args = () if m == "M" else (100.0,)
        ref = fa(*args)
        np.testing.assert_allclose(fb(*args), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    np.testing.assert_allclose(b.G(), a.G(), rtol=0, atol=1e-12 * np.abs(a.G()).max())


def test_rotor_example_docstring_values():
    """ROSS's own doctest of rotor_example: wd[:2] = 91.79655318, 96.28899977 rad/s at 0 rpm."""
    pytest.importorskip("turbodyn.analysis.modal")
    td = ross_peer.turbodyn_modes(peer_models.turbodyn_ross_example(), 0.0)
    np.testing.assert_allclose(td.wd[:2], [91.79655318, 96.28899977], rtol=1e-9)


def test_seed_toml_is_the_peer_seed():
    """benchmarks/seed_linear.toml (used by the benchmarks) holds the same model as the builder."""
    io = pytest.importorskip("turbodyn.model.io")
    a = io.load_model(os.path.join(ROOT, "benchmarks", "seed_linear.toml"))
    b = peer_models.turbodyn_seed()
    for f in ("sections", "disks", "point_masses", "bearings", "unbalances", "gravity",
              "shear_coefficient"):
        assert getattr(a, f) == getattr(b, f), f


def test_seed_rotor_matches_builtin_seed():
    """The peer seed is the built-in seed's rotor (only the bearings differ)."""
    io = pytest.importorskip("turbodyn.model.io")
    seed = io.load_model("seed")
    b = peer_models.turbodyn_seed()
    assert seed.sections == b.sections
    assert seed.disks == b.disks
    assert [x.node for x in seed.bearings] == list(peer_models.SEED_BEARING_NODES)
    assert seed.unbalances == b.unbalances


@pytest.mark.parametrize("case", list(peer_models.CASES))
def test_unbalance_response_agrees_with_ross(case):
    """Steady unbalance response: complex node translations within 1e-6 of ROSS's."""
    pytest.importorskip("turbodyn.analysis.unbalance")
    d = ross_peer.unbalance_diffs(case)
    assert d["max_rel"] < RTOL, d
