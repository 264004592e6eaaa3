"""The starvation hint of the static equilibrium's errors (`bearings.equilibrium._starved`) for
a fed mass-conserving inner film of a full-floating ring: it is fed through the turning ring, so
its feed pressure is the supply pressure less the centrifugal drop k w_r^2,
k = rho (r_o^2 - r_b^2) / 2, at least 0 (docs/film_model.md section 7.3); above
w* = sqrt(p_s / k) its feed is at ambient pressure and the film starves. Coarse mesh, so that
the table builds in seconds."""
from __future__ import annotations

import dataclasses
import math
import re

import pytest

import turbodyn as td
from _feeds import feed_overrides
from turbodyn.bearings import equilibrium as eqm
from turbodyn.model.io import load_model
from turbodyn.units import RPM_PER_RAD_S

MESH = (32, 8)
RING_FED = feed_overrides(["bearings.FRB2.inner"], "groove", "mass_conserving", MESH)


@pytest.fixture(scope="module")
def seed_ring_groove():
    """The seed with FRB2's inner film mass-conserving, fed by a groove in the ring's bore."""
    return load_model("seed", overrides=RING_FED)


def _head(model, name="FRB2"):
    br = model.bearing(name)
    r_b = br.journal_radius_m + br.inner.clearance_m
    return 0.5 * model.oil.density_kg_m3 * (br.ring_outer_radius_m ** 2 - r_b ** 2)


def test_a_ring_fed_film_starved_by_the_centrifugal_drop_is_named(seed_ring_groove):
    """At 150 krpm the FRB2 ring turns above w* (43.9 krpm of the ring at 3 bar): the groove
    in its bore is at ambient pressure, the mass-conserving inner film starves and there is no
    equilibrium. The error names that film (not the most eccentric one), the centrifugal drop,
    the ring speed and the feed pressure, and the drop it prints is the closed form k w_r^2 at
    the ring speed it prints. At 100 krpm (the ring below w*) the same films carry."""
    m = seed_ring_groove
    p_s = m.oil.supply_pressure_pa
    k = _head(m)
    w_star = math.sqrt(p_s / k)
    with pytest.raises(td.EquilibriumError) as info:
        td.static_equilibrium(m, td.rpm(150e3))
    msg = str(info.value)
    assert "bearing 'FRB2', inner film" in msg and "centrifugal drop" in msg, msg
    num = r"([0-9.]+(?:e[+-]?[0-9]+)?)"
    w_ring = float(re.search(rf"ring speed of {num} rpm", msg).group(1)) / RPM_PER_RAD_S
    drop_bar = float(re.search(rf"k omega_ring\^2 = {num} bar", msg).group(1))
    feed_bar = float(re.search(rf"feed pressure of {num} bar", msg).group(1))
    assert drop_bar == pytest.approx(k * w_ring ** 2 / 1e5, rel=5e-3)  # 3 digits printed
    assert w_ring > w_star and feed_bar == 0.0
    assert "oil.supply_pressure_bar" in msg and "bearings.FRB2.inner.feed" in msg
    eq = td.static_equilibrium(m, td.rpm(100e3))
    assert 0.0 < eq.bearings["FRB2"].ring_speed_rad_s < w_star


def test_the_hint_follows_the_feed_pressure_at_the_ring_speed(seed_ring_groove):
    """The hint at given ring speeds: none while the feed keeps at least
    `STARVED_SUPPLY_PA` (0.2 bar), the feed pressure p_s - k w_r^2 named below it; none for
    the films without a ring feed (the unfed outer film, a semi-floating ring's inner film)."""
    m = seed_ring_groove
    p_s = m.oil.supply_pressure_pa
    k = _head(m)
    w_star = math.sqrt(p_s / k)
    prep = eqm._prepare(m)
    b = [br.name for br in m.bearings].index("FRB2")
    assert eqm._starved(prep, b, 0, 0.9 * w_star) == ""          # 0.57 bar left
    w = math.sqrt((p_s - 0.1e5) / k)                               # 0.1 bar left
    hint = eqm._starved(prep, b, 0, w)
    assert "centrifugal drop" in hint and "feed pressure of 0.1 bar" in hint, hint
    assert f"{w * RPM_PER_RAD_S:.6g} rpm" in hint
    hint = eqm._starved(prep, b, 0, 1.1 * w_star)
    assert "feed pressure of 0 bar" in hint and f"of the {p_s / 1e5:.3g} bar supply" in hint
    assert eqm._starved(prep, b, 0, None) == ""
    assert eqm._starved(prep, b, 1, 1.1 * w_star) == ""
    semi = load_model("seed", overrides=RING_FED + ['bearings.FRB2.kind="semi_floating"'])
    assert eqm._starved(eqm._prepare(semi), b, 0, 1.1 * w_star) == ""
    # at a supply near ambient the supply pressure itself is named, as before
    low = dataclasses.replace(m, oil=dataclasses.replace(m.oil, supply_pressure_pa=0.1e5))
    hint = eqm._starved(eqm._prepare(low), b, 0, 0.0)
    assert "at a supply pressure of 0.1 bar" in hint and "centrifugal" not in hint
