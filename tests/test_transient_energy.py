"""(c) Energy balance of a run-up (turbodyn.transient.energy; derivation in docs/runup.md)."""
from __future__ import annotations

import pytest

from turbodyn.model.io import load_model
from turbodyn.transient import ConstantSpeed, LinearProfile, run_up
from turbodyn.transient.energy import energy_balance
from turbodyn.units import hz


@pytest.fixture(scope="module")
def seed():
    return load_model("seed")


@pytest.mark.parametrize("profile", [ConstantSpeed(hz(1500.0)),
                                     LinearProfile(hz(1000.0), hz(3000.0), 0.5)],
                         ids=["constant", "ramp"])
def test_energy_balance_closes_and_shrinks_with_tolerance(seed, profile):
    """Seed, 2 ms from the static equilibrium with 5 um unbalance (a transient: every term
    non-zero): drive + unbalance work = change of lateral kinetic + strain + gravity + ring spin
    + rotor spin + spin-tilt coupling energy + film dissipation; the drive work includes the
    work of the Omega' Ga q term on the ramp. The residual is < 1e-5 of the non-trivial exchanged
    energy and falls with the tolerance (measured, rtol 1e-3 -> 1e-6: 6e-7 -> 3e-10 at constant
    speed, 3e-7 -> 1.5e-10 on the ramp with the Omega' term; 9e-8 -> 2e-9 without it)."""
    res = {}
    for rtol, atol in ((1e-3, 1e-10), (1e-5, 1e-12)):
        r = run_up(seed, profile, duration_s=2e-3, rtol=rtol, atol=atol, unbalance_offset_m=5e-6,
                   sample_rate_hz=1e6, store_state=True, eccentricity_limit=None)
        assert r.status == "completed"
        e = energy_balance(r)
        res[rtol] = abs(e["residual_j"])
        assert res[rtol] < 1e-5 * e["net_exchanged_j"], (rtol, e)
        # every term matters at this level (a dropped or mis-signed term would show)
        for k in ("unbalance_work_j", "lateral_kinetic_strain_j", "gravity_potential_j",
                  "ring_spin_j"):
            assert abs(e[k]) > 1e3 * res[rtol], (k, e)
        assert e["film_dissipation_j"] > 0
        assert e["film_dissipation_j"] - e["journal_shear_work_j"] > 0  # ring and squeeze parts
        assert abs(e["gyroscopic_work_j"]) < 1e-12 * e["exchanged_j"]
        if isinstance(profile, LinearProfile):
            # the Omega' Ga q term: its work is resolved by the balance (a run balanced without
            # it leaves that work as the residual); measured 5.4e-8 J against residuals of
            # 3.6e-10 (rtol 1e-3) and 2.3e-12 J (rtol 1e-5)
            w_acc = e["angular_acceleration_work_j"]
            assert abs(w_acc) > (1e2 if rtol == 1e-3 else 1e3) * res[rtol], (rtol, e)
            e_without = energy_balance(r, angular_acceleration_term=False)
            assert e_without["residual_j"] == pytest.approx(-w_acc, rel=0.05)
        else:
            assert abs(e["angular_acceleration_work_j"]) < 1e-12 * e["exchanged_j"]  # Omega' = 0
    assert res[1e-5] < 0.2 * res[1e-3], res


def test_energy_balance_needs_stored_state(seed):
    r = run_up(seed, ConstantSpeed(hz(1500.0)), duration_s=1e-4, rtol=1e-3,
               unbalance_offset_m=5e-6, eccentricity_limit=None)
    with pytest.raises(ValueError, match="store_state=True"):
        energy_balance(r)
