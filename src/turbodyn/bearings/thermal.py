"""Lumped thermal model of the oil films (``thermal.model = "lumped"``; docs/thermal.md).

In the spirit of San Andres & Kerth (2004, Proc. IMechE J 218, 437-450): every film has one
effective (bulk) temperature T_f, every ring one temperature T_r; shaft and housing are held
at given temperatures. Per film, steady state::

    P_f = G_f (T_f - T_s) + H_in (T_f - T_inner body) + H_out (T_f - T_outer body)

* P_f: the film's shear power loss at the static equilibrium (torques x surface speeds);
* G_f = rho(T_f) c_p Q_f: the heat carried by the oil flowing through the film. The film is a
  well-mixed control volume: fresh supply oil Q_f enters at T_s and the same flow leaves at
  T_f through the film ends; the oil recirculated past the minimum film thickness stays inside
  the control volume (the inlet mix of supply and recirculated oil,
  T_in = (Q_f T_s + Q_rec T_f) / (Q_f + Q_rec), carries (Q_f + Q_rec)(T_f - T_in) = Q_f (T_f - T_s)).
  Q_f = Q_side + Q_feed: the short-bearing side leakage of the full film,
  Q_side = eps R |w_i + w_o| C L (the circumferential Couette flow entering at h_max minus the one
  leaving at h_min), plus the pressure-fed flow from a circumferential supply groove at
  mid-length, Q_feed = 2 pi R C^3 (1 + 1.5 eps^2) p_f / (3 mu L) (both halves), at the feed
  pressure p_f = max(p_s - k omega_ring^2, 0): the supply pressure p_s, less, for the inner film
  of a full-floating ring (fed through the turning ring), the centrifugal drop across the ring's
  wall at the current ring speed (`film_table.centrifugal_head_kg_m`,
  `FilmEntry.supply_pressure_at`; k = 0 for every other film);
* H = A / (1/h + C/(2 k)): the conductance from the film's middle to a body, the film's own
  conduction over half its thickness in series with the heat-transfer coefficient h of that
  body (A = 2 pi R L at the film's inner surface, 2 pi (R + C) L at its outer one).

Per ring: the heat it takes from its inner film leaves through its outer film,
H_i,ring (T_i - T_r) = H_o,ring (T_r - T_o). For fixed P_f and Q_f these equations are linear in
the temperatures (`solve_network`).

Thermal growth (radii and lengths stay cold: their relative change is alpha dT ~ 1e-3)::

    C_hot = C + alpha_out (R + C) (T_outer body - T_ref) - alpha_in R (T_inner body - T_ref)

Viscosity: mu_f = mu_0(T_f) (Walther, `turbodyn.model.oils`), times the Cross factor at the
film's mean shear rate R |w_i - w_o| / C_hot when ``oil.shear_thinning``.

The coupled problem (rotor, rings, ring speeds and temperatures) is solved by an outer Newton
iteration on the temperatures around the unchanged isothermal equilibrium solver:
T -> (C_hot, mu) -> static equilibrium (compiled Newton) -> (P, Q) -> network temperatures
G(T); Newton on F(T) = G(T) - T with a forward-difference Jacobian (one equilibrium per
temperature unknown: 3 per floating ring bearing), a backtracking line search on |F|, and a
damped fixed point as a fallback. Why not one coupled Newton system: the compiled equilibrium
kernels and their analytic Jacobians stay as they are (other film models plug into them), and
the temperature unknowns are few, so the finite-difference Jacobian costs a few equilibria per
iteration; a plain fixed point would not do: dG/dT ~ -(d ln mu / dT) dT_rise, about -0.03/K
times the temperature rise, exceeds 1 in size for rises above ~30 K and the iteration diverges.

This module is pure numpy: `bearings.equilibrium` passes it the equilibrium solve as a function.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from ..errors import EquilibriumError
from ..model import oils
from ..model.components import Model
from .film_table import Body, FilmEntry, FilmTable, centrifugal_head_kg_m

__all__ = ["ThermalNetwork", "ThermalResult", "network", "film_properties", "film_flows",
           "solve_network", "solve_thermal", "DEFAULT_THERMAL_TOL_K"]

DEFAULT_THERMAL_TOL_K = 1e-6
_FD_STEP_K = 1e-3
_MAX_NEWTON = 30
_MAX_SHEAR_PASSES = 30


@dataclass(frozen=True)
class ThermalNetwork:
    """Constants of the thermal balance of one model, per film of its film table (table
    order) and per ring (`table.rings` order)."""

    table: FilmTable
    nf: int
    nr: int
    radius: np.ndarray       # (nf,) R [m]
    length: np.ndarray       # (nf,) L [m]
    clearance: np.ndarray    # (nf,) cold C [m]
    node_in: np.ndarray      # (nf,) temperature node of the inner body: -1 shaft, -2 housing, r >= 0 ring
    node_out: np.ndarray
    h_in: np.ndarray         # (nf,) heat-transfer coefficient to the inner / outer body [W/(m^2 K)]
    h_out: np.ndarray
    alpha_in: np.ndarray     # (nf,) expansion coefficient of the inner / outer body [1/K]
    alpha_out: np.ndarray
    t_supply: float
    t_shaft: float
    t_housing: float
    t_ref: float
    p_supply: float
    rho15: float
    cp: float
    k_oil: float
    walther: tuple[float, float]
    cross_r: float | None    # None: no shear thinning
    # (nf,) every film's feed as this model sees it: fed at p_supply (supply_pressure_pa), the
    # inner film of a full-floating ring less the drop k omega_ring^2 (centrifugal_head_kg_m)
    feeds: tuple[FilmEntry, ...]

    @property
    def n_unknowns(self) -> int:
        return self.nf + self.nr

    @property
    def feed_head_kg_m(self) -> np.ndarray:
        """(nf,) k [kg/m] of every film's feed (0: fed at the supply pressure itself)."""
        return np.array([f.centrifugal_head_kg_m for f in self.feeds], dtype=float)

    def feed_pressure(self, m: int, omega_outer_rad_s: float) -> float:
        """The feed pressure [Pa] of film m when its outer surface turns at omega_outer_rad_s
        (for the inner film of a full-floating ring: the ring speed)."""
        return float(self.feeds[m].supply_pressure_at(omega_outer_rad_s))


_SHAFT, _HOUSING = -1, -2


def network(model: Model, table: FilmTable) -> ThermalNetwork:
    """The thermal network of `model` (lumped thermal model) over its cold film table."""
    th, oil = model.thermal, model.oil
    if not oil.has_viscosity_law:  # the reader refuses this; a guard for code paths
        raise EquilibriumError('thermal.model = "lumped" needs the oil viscosity law '
                               "(oil.grade or the two kinematic viscosities)")
    ring_of_bearing = {r.bearing_index: k for k, r in enumerate(table.rings)}
    h = {Body.JOURNAL: th.shaft_heat_transfer_w_m2_k, Body.RING: th.ring_heat_transfer_w_m2_k,
         Body.HOUSING: th.housing_heat_transfer_w_m2_k}
    a = {Body.JOURNAL: th.shaft_expansion_per_k, Body.RING: th.ring_expansion_per_k,
         Body.HOUSING: th.housing_expansion_per_k}

    def node(body, b):
        return {Body.JOURNAL: _SHAFT, Body.HOUSING: _HOUSING}.get(body, ring_of_bearing.get(b, 0))

    fs = table.films
    walther = oils.walther_constants(oil.kinematic_viscosity_40c_m2_s * 1e6,
                                     oil.kinematic_viscosity_100c_m2_s * 1e6)
    cross = (oils.cross_ratio(oil.hths_viscosity_pa_s, *walther, oil.density_kg_m3)
             if oil.shear_thinning else None)
    t_s = float(oil.supply_temperature_c)
    p_s = float(oil.supply_pressure_pa)
    # every film is fed from a groove at p_s (whether or not its film model has a feed)
    feeds = tuple(replace(f, supply_pressure_pa=p_s,
                          centrifugal_head_kg_m=centrifugal_head_kg_m(model, f.bearing_index,
                                                                      f.slot))
                  for f in fs)
    return ThermalNetwork(
        table=table, nf=len(fs), nr=len(table.rings),
        radius=np.array([f.radius_m for f in fs]), length=np.array([f.length_m for f in fs]),
        clearance=np.array([f.clearance_m for f in fs]),
        node_in=np.array([node(f.inner_body, f.bearing_index) for f in fs], dtype=np.int64),
        node_out=np.array([node(f.outer_body, f.bearing_index) for f in fs], dtype=np.int64),
        h_in=np.array([h[f.inner_body] for f in fs]), h_out=np.array([h[f.outer_body] for f in fs]),
        alpha_in=np.array([a[f.inner_body] for f in fs]),
        alpha_out=np.array([a[f.outer_body] for f in fs]),
        t_supply=t_s,
        t_shaft=t_s if th.shaft_temperature_c is None else float(th.shaft_temperature_c),
        t_housing=t_s if th.housing_temperature_c is None else float(th.housing_temperature_c),
        t_ref=float(th.reference_temperature_c), p_supply=p_s,
        rho15=float(oil.density_kg_m3), cp=float(oil.specific_heat_j_kg_k),
        k_oil=float(oil.thermal_conductivity_w_m_k), walther=walther, cross_r=cross,
        feeds=feeds)


def _body_temperature(net: ThermalNetwork, nodes: np.ndarray, t: np.ndarray) -> np.ndarray:
    out = np.where(nodes == _SHAFT, net.t_shaft, net.t_housing)
    ring = nodes >= 0
    out[ring] = t[net.nf + nodes[ring]]
    return out


def hot_clearance(net: ThermalNetwork, t: np.ndarray) -> np.ndarray:
    """(nf,) clearances [m] at the temperatures t (films then rings)."""
    t_in = _body_temperature(net, net.node_in, t)
    t_out = _body_temperature(net, net.node_out, t)
    return (net.clearance + net.alpha_out * (net.radius + net.clearance) * (t_out - net.t_ref)
            - net.alpha_in * net.radius * (t_in - net.t_ref))


def film_properties(net: ThermalNetwork, t: np.ndarray, shear_rate: np.ndarray | None
                    ) -> tuple[np.ndarray, np.ndarray]:
    """(clearance [m], viscosity [Pa s]) of every film at temperatures t and shear rates."""
    c = hot_clearance(net, t)
    mu = np.array([oils.dynamic_viscosity_pa_s(float(tf), *net.walther, net.rho15)
                   for tf in t[:net.nf]])
    if net.cross_r is not None and shear_rate is not None:
        mu = mu * np.array([oils.shear_thinning_factor(float(g), net.cross_r)
                            for g in shear_rate])
    return c, mu


def film_flows(net: ThermalNetwork, states: np.ndarray, clearance: np.ndarray,
               viscosity: np.ndarray) -> dict[str, np.ndarray]:
    """Per film: power loss, side-leakage and pressure-fed flows [m^3/s], feed pressure [Pa]
    (the ring-fed inner film's at the state's ring speed, its outer surface speed), shear rate
    [1/s], eccentricity ratio, from the equilibrium film states (nb, 2, 8)."""
    nf = net.nf
    power, q_side, q_feed, p_feed, shear, ecc = (np.zeros(nf) for _ in range(6))
    for m, f in enumerate(net.table.films):
        s = states[f.bearing_index, f.slot]
        wi, wo = s[6], s[7]
        power[m] = -(s[4] * wi + s[5] * wo)
        c = clearance[m]
        r, length = net.radius[m], net.length[m]
        ecc[m] = math.hypot(s[0], s[1]) / c
        q_side[m] = ecc[m] * r * abs(wi + wo) * c * length
        p_feed[m] = net.feed_pressure(m, wo)
        q_feed[m] = (2.0 * math.pi * r * c**3 * (1.0 + 1.5 * ecc[m] ** 2) * p_feed[m]
                     / (3.0 * viscosity[m] * length))
        shear[m] = r * abs(wi - wo) / c
    return {"power_loss_w": power, "side_flow_m3_s": q_side, "feed_flow_m3_s": q_feed,
            "feed_pressure_pa": p_feed, "shear_rate_1_s": shear, "eccentricity_ratio": ecc}


def _conductances(net: ThermalNetwork, t: np.ndarray, clearance: np.ndarray, flow: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(G, H_in, H_out) per film [W/K] at the film temperatures t[:nf]."""
    rho = np.array([oils.density_kg_m3(float(tf), net.rho15) for tf in t[:net.nf]])
    g = rho * net.cp * flow
    film_r = clearance / (2.0 * net.k_oil)  # half the film's conduction resistance [m^2 K/W]
    a_in = 2.0 * math.pi * net.radius * net.length
    a_out = 2.0 * math.pi * (net.radius + clearance) * net.length
    return g, a_in / (1.0 / net.h_in + film_r), a_out / (1.0 / net.h_out + film_r)


def solve_network(net: ThermalNetwork, power: np.ndarray, g: np.ndarray, h_in: np.ndarray,
                  h_out: np.ndarray) -> np.ndarray:
    """Temperatures (films, then rings) [C] of the linear balance for given P, G, H."""
    n = net.n_unknowns
    A = np.zeros((n, n))
    rhs = np.zeros(n)
    for m in range(net.nf):
        A[m, m] = g[m] + h_in[m] + h_out[m]
        rhs[m] = power[m] + g[m] * net.t_supply
        for node, hh in ((net.node_in[m], h_in[m]), (net.node_out[m], h_out[m])):
            if node >= 0:  # a ring: unknown
                A[m, net.nf + node] -= hh
                A[net.nf + node, net.nf + node] += hh
                A[net.nf + node, m] -= hh
            else:
                rhs[m] += hh * (net.t_shaft if node == _SHAFT else net.t_housing)
    return np.linalg.solve(A, rhs)


@dataclass(frozen=True)
class ThermalResult:
    """The converged thermal state at one speed (per film of the table / per ring)."""

    temperature_c: np.ndarray        # (nf + nr,) films then rings
    clearance_m: np.ndarray          # (nf,) hot
    viscosity_pa_s: np.ndarray       # (nf,) effective
    power_loss_w: np.ndarray         # (nf,)
    heat_to_oil_w: np.ndarray        # (nf,) G (T_f - T_s)
    heat_conducted_w: np.ndarray     # (nf,) H_in (T_f - T_in body) + H_out (T_f - T_out body)
    oil_flow_m3_s: np.ndarray        # (nf,) Q_side + Q_feed
    iterations: int
    residual_k: float
    solution: object                 # what `evaluate` returned at the converged temperatures
    jacobian: np.ndarray | None = None  # dF/dT of the last iteration (continuation)


def _evaluate_map(net, evaluate, t, shear, start):
    """G(T): the temperatures of the network for the equilibrium at film properties of t."""
    sol = None
    for _ in range(_MAX_SHEAR_PASSES):
        c, mu = film_properties(net, t, shear)
        if np.any(c <= 0):
            m = int(np.argmin(c))
            f = net.table.films[m]
            raise EquilibriumError(
                f"thermal growth closes the {f.film} film clearance of bearing {f.bearing!r} "
                f"(hot clearance {c[m] * 1e6:.4g} um at the temperatures "
                f"{', '.join(f'{x:.1f}' for x in t)} C): check the [thermal] expansion "
                f"coefficients and temperatures", bearing=f.bearing, film=f.film)
        sol, states = evaluate(c, mu, start)
        fl = film_flows(net, states, c, mu)
        if net.cross_r is None:
            break
        if shear is not None and np.allclose(fl["shear_rate_1_s"], shear, rtol=1e-12, atol=0):
            break
        shear = fl["shear_rate_1_s"]
        start = sol
    flow = fl["side_flow_m3_s"] + fl["feed_flow_m3_s"]
    g, hi, ho = _conductances(net, t, c, flow)
    t_new = solve_network(net, fl["power_loss_w"], g, hi, ho)
    return t_new, dict(clearance=c, viscosity=mu, flow=flow, g=g, h_in=hi, h_out=ho,
                       power=fl["power_loss_w"], shear=fl["shear_rate_1_s"], solution=sol)


def _fd_jacobian(net, evaluate, t, f, shear, base):
    n = t.size
    J = np.empty((n, n))
    for j in range(n):
        tp = t.copy()
        tp[j] += _FD_STEP_K
        gp, _ = _evaluate_map(net, evaluate, tp, shear, base)
        J[:, j] = ((gp - tp) - f) / _FD_STEP_K
    return J


def solve_thermal(net: ThermalNetwork, evaluate: Callable, t0: np.ndarray | None = None,
                  start=None, tol_k: float = DEFAULT_THERMAL_TOL_K,
                  jacobian: np.ndarray | None = None) -> ThermalResult:
    """Temperatures, film properties and the equilibrium at one speed, solved together.

    Parameters
    ----------
    net : ThermalNetwork
    evaluate : callable (clearance (nf,), viscosity (nf,), start) -> (solution, states)
        The static equilibrium with these film properties (started from `start`, a previous
        solution or None); states (nb, 2, 8) as `_equilibrium_kernels.film_states`. Raises
        EquilibriumError when there is none.
    t0 : (nf + nr,) starting temperatures [C]; default: all at the supply temperature.
    tol_k : convergence tolerance on max |G(T) - T| [K].
    jacobian : (n, n), optional
        dF/dT to start from (e.g. the previous speed's); updated by Broyden's rule and
        recomputed by forward differences whenever a step fails to reduce |F|.
    """
    n = net.n_unknowns
    t = np.full(n, net.t_supply) if t0 is None else np.array(t0, dtype=float)
    g_t, aux = _evaluate_map(net, evaluate, t, None, start)
    f = g_t - t
    J = None if jacobian is None else np.array(jacobian, dtype=float)
    fresh = False
    it = 0
    while np.max(np.abs(f)) > tol_k and it < _MAX_NEWTON:
        it += 1
        shear = aux["shear"] if net.cross_r is not None else None
        base = aux["solution"]
        if J is None:
            J, fresh = _fd_jacobian(net, evaluate, t, f, shear, base), True
        try:
            step = np.linalg.solve(J, -f)
        except np.linalg.LinAlgError:
            step = 0.5 * f  # damped fixed point
        lim = np.max(np.abs(step))
        if lim > 50.0:
            step *= 50.0 / lim
        norm0 = np.max(np.abs(f))
        lam = 1.0
        accepted = False
        for _ in range(6):
            t_try = t + lam * step
            try:
                g_try, aux_try = _evaluate_map(net, evaluate, t_try, shear, base)
            except EquilibriumError:
                lam *= 0.5
                continue
            f_try = g_try - t_try
            if np.max(np.abs(f_try)) < (1.0 - 1e-4 * lam) * norm0:
                accepted = True
                break
            lam *= 0.5
        if not accepted:
            if not fresh:  # an old or updated Jacobian: recompute it and try again
                J, fresh = None, False
                continue
            t_try = t + 0.5 * f  # a damped fixed-point step
            g_try, aux_try = _evaluate_map(net, evaluate, t_try, shear, base)
            f_try = g_try - t_try
        dt, df = t_try - t, f_try - f
        denom = float(dt @ dt)
        if denom > 0:  # Broyden's ("good") update of the Jacobian
            J = J + np.outer(df - J @ dt, dt) / denom
        fresh = False
        t, f, aux = t_try, f_try, aux_try
    res = float(np.max(np.abs(f)))
    if res > tol_k:
        raise EquilibriumError(
            f"the lumped thermal balance did not converge in {it} Newton iterations (largest "
            f"temperature change {res:.3g} K, tolerance {tol_k:g} K)",
            diagnostics={"status": "thermal", "residual_k": res})
    # the state at the final temperatures t: film properties, flows and heat flows of t itself
    c = aux["clearance"]
    tf = t[:net.nf]
    t_in = _body_temperature(net, net.node_in, t)
    t_out = _body_temperature(net, net.node_out, t)
    return ThermalResult(
        temperature_c=t.copy(), clearance_m=c, viscosity_pa_s=aux["viscosity"],
        power_loss_w=aux["power"], heat_to_oil_w=aux["g"] * (tf - net.t_supply),
        heat_conducted_w=aux["h_in"] * (tf - t_in) + aux["h_out"] * (tf - t_out),
        oil_flow_m3_s=aux["flow"], iterations=it, residual_k=res, solution=aux["solution"],
        jacobian=J)


def with_film_properties(model: Model, table: FilmTable, clearance: np.ndarray,
                         viscosity: np.ndarray) -> Model:
    """`model` as an isothermal model whose films have the given clearances [m] and
    viscosities [Pa s] (per film of `table`, table order): the hot model of a thermal state.
    Built without validation (the values come from a solved state)."""
    from ..model.components import (FloatingRingBearing, PlainJournalBearing, Thermal,
                                    trusted_construction)

    by = {(f.bearing_index, f.slot): (float(c), float(mu))
          for f, c, mu in zip(table.films, clearance, viscosity)}
    bearings = []
    for b, br in enumerate(model.bearings):
        if isinstance(br, FloatingRingBearing):
            ci, mi = by[(b, 0)]
            co, mo = by[(b, 1)]
            br = replace(br, inner=replace(br.inner, clearance_m=ci, viscosity_pa_s=mi),
                         outer=replace(br.outer, clearance_m=co, viscosity_pa_s=mo))
        elif isinstance(br, PlainJournalBearing):
            c, mu = by[(b, 0)]
            br = replace(br, film=replace(br.film, clearance_m=c, viscosity_pa_s=mu))
        bearings.append(br)
    with trusted_construction():
        return replace(model, bearings=tuple(bearings), thermal=Thermal())
