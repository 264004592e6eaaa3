"""Compiled kernels of the dynamic thermal state of a run-up (lumped thermal model,
``run_up(..., thermal="dynamic")``; docs/thermal.md, "Run-ups").

The film and ring temperatures are states of the run-up, after the mechanical ones
(``y[n - n_T:]``, n = pi[P_NSTATE], n_T = pi[P_NTEMP]: the films in table order, then the
rings). Per film f and ring r::

    C_f dT_f/dt = P_f - G_f (T_f - T_s) - H_in,f (T_f - T_inner body) - H_out,f (T_f - T_outer body)
    C_r dT_r/dt = sum over the films wetting ring r of H (T_f - T_r)

with the terms of the static balance (`bearings.thermal`): G_f = rho(T_f) c_p Q_f, the flow
Q_f from the film's instantaneous eccentricity, surface speeds, hot clearance and viscosity
(its feed part at the feed pressure max(p_s - k omega_outer^2, 0): the inner film of a
full-floating ring is fed through the turning ring, `film_table.centrifugal_head_kg_m`);
H = A / (1/h + C/(2 k)); P_f = -(F . v + T_i w_i + T_o w_o) the power the film takes from the
bodies at this instant (its shear loss; at rest, the static power loss). The heat capacities
C_f, C_r are constants (`transient.thermal.DynamicThermal`). On entry every kernel writes each
film's hot clearance (thermal growth from its bodies' temperatures) and viscosity (Walther and
density at T_f) into the film's parameter block (`dynamic_films`), then runs the isothermal
kernel of `_system_kernels.py` (untouched) and adds the thermal rows.

Jacobian: the mechanical block from `rotor_jac`; the film rows' dependence on the film state
analytic (the film model's analytic Jacobian, `film_model_jacobian`, in the power and the
flow); the temperature columns (of the thermal and of the mechanical rows) by central
differences of the film-level functions (2 film evaluations per temperature a film depends
on), routed to the state columns as `rotor_jac` routes its film derivatives.

Numpy twin: `transient.thermal.DynamicThermal.heat_flows` (the same terms from
`bearings.film.film_model_forces_reference`); tests/test_thermal_dynamic.py.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..bearings._film_kernels import film_model_forces, film_model_jacobian
from ..bearings.film_table import (FI_BEARING, FI_INNER, FI_MODEL, FI_N, FI_OUTER, FI_PAR,
                                   FI_RING, FI_SPEED_INNER, FI_SPEED_OUTER, FI_SPIN)
from ..model.oils import DENSITY_EXPANSION_PER_K, ZERO_CELSIUS_K
from ._system_kernels import (BODY_JOURNAL, BODY_RING, NRPAR, O_FILMS, O_FPAR, O_MTB, O_RING,
                              P_ARC, P_BEARINGS, P_NFILM, P_NG, P_NRING, P_NSTATE, P_RMODE,
                              RP_INV_INERTIA, RP_INV_MASS, SPEED_RING, SPEED_ROTOR, _acc_cols,
                              _film_kinematics, housing_acc, housing_at, profile_at, rotor_jac,
                              rotor_rhs)
from ._thermal_kernels import FP_CLEARANCE, FP_VISCOSITY, O_TH, hot_stop_event
from .term import EVENT_SIG, JAC_SIG, RHS_SIG

# dynamic thermal state: P_NTEMP temperature states (0: none), its block at pf[pi[O_TD]]; the
# last free slots of `_system_kernels`' pi header
P_NTEMP, O_TD = 29, 30
assert O_TH < P_NTEMP < O_TD < P_BEARINGS
# block header: stop limits of the event (< 0: none), temperatures [C], supply pressure [Pa],
# oil density at 15 C, specific heat, conductivity, Walther constants (A, B)
(TD_HMIN, TD_ELIM, TD_TSUP, TD_TSHAFT, TD_THOUS, TD_TREF, TD_PSUP, TD_RHO15, TD_CP, TD_KOIL,
 TD_WA, TD_WB) = range(12)
TD_NH = 12
# then per film (table order) TF_N floats: R, L, cold C, temperature node of the inner / outer
# body (NODE_SHAFT, NODE_HOUSING or the ring's index), heat-transfer coefficients to them,
# expansion coefficients of them, heat capacity [J/K], k [kg/m] of the feed's centrifugal drop
# k omega_outer^2 (0 but for the inner film of a full-floating ring); then per ring its heat
# capacity [J/K]
(TF_R, TF_L, TF_C0, TF_NIN, TF_NOUT, TF_HIN, TF_HOUT, TF_AIN, TF_AOUT, TF_CAP,
 TF_KHEAD) = range(11)
TF_N = 11
NODE_SHAFT, NODE_HOUSING = -1, -2


@njit(cache=True, inline="always")
def _first_temperature(pi):
    return pi[P_NSTATE] - pi[P_NTEMP]


@njit(cache=True, inline="always")
def _node_temperature(pf, o, node, y, t0, nf):
    if node >= 0:
        return y[t0 + nf + node]
    if node == NODE_SHAFT:
        return pf[o + TD_TSHAFT]
    return pf[o + TD_THOUS]


@njit(cache=True, inline="always")
def _density(pf, o, tc):
    return pf[o + TD_RHO15] * (1.0 - DENSITY_EXPANSION_PER_K * (tc - 15.0))


@njit(cache=True)
def oil_viscosity(pf, o, tc):
    """Dynamic viscosity [Pa s] at tc [C]: Walther (ASTM D341) times the density, as
    `model.oils.dynamic_viscosity_pa_s`."""
    nu = 10.0 ** (10.0 ** (pf[o + TD_WA] - pf[o + TD_WB] * math.log10(tc + ZERO_CELSIUS_K))) - 0.7
    return nu * 1e-6 * _density(pf, o, tc)


@njit(cache=True)
def film_properties(pf, pi, m, y):
    """Write film m's hot clearance and viscosity at the temperatures of state y into its
    parameter block (as `bearings.thermal.film_properties`)."""
    o = pi[O_TD]
    nf = pi[P_NFILM]
    t0 = _first_temperature(pi)
    f = o + TD_NH + TF_N * m
    t_in = _node_temperature(pf, o, int(pf[f + TF_NIN]), y, t0, nf)
    t_out = _node_temperature(pf, o, int(pf[f + TF_NOUT]), y, t0, nf)
    t_ref = pf[o + TD_TREF]
    r = pf[f + TF_R]
    c0 = pf[f + TF_C0]
    po = pi[O_FPAR] + pi[pi[O_FILMS] + FI_N * m + FI_PAR]
    pf[po + FP_CLEARANCE] = (c0 + pf[f + TF_AOUT] * (r + c0) * (t_out - t_ref)
                             - pf[f + TF_AIN] * r * (t_in - t_ref))
    pf[po + FP_VISCOSITY] = oil_viscosity(pf, o, y[t0 + m])


@njit(cache=True)
def dynamic_films(pf, pi, y):
    """Every film's clearance and viscosity at the temperatures of y (a pure function of y:
    every kernel calls it on entry)."""
    for m in range(pi[P_NFILM]):
        film_properties(pf, pi, m, y)


@njit(cache=True, inline="always")
def _feed_pressure(pf, o, f, wo):
    """The film's feed pressure [Pa] at its outer surface speed wo: max(p_s - k wo^2, 0), as
    `bearings.film_table.FilmEntry.supply_pressure_at`."""
    p = pf[o + TD_PSUP] - pf[f + TF_KHEAD] * wo * wo
    return p if p > 0.0 else 0.0


@njit(cache=True)
def film_heat(pf, pi, m, y, x, yy, vx, vy, wi, wo, out):
    """Film m at the relative state (x, yy, vx, vy), surface speeds (wi, wo) and the
    temperatures of y, its properties already in its block: out[0:4] = heat generated,
    carried by the oil flow G (T_f - T_s), conducted to the inner and to the outer body [W];
    out[4:8] = the film's forces and torques (fx, fy, t_inner, t_outer)."""
    o = pi[O_TD]
    nf = pi[P_NFILM]
    t0 = _first_temperature(pi)
    f = o + TD_NH + TF_N * m
    r = pi[O_FILMS] + FI_N * m
    po = pi[O_FPAR] + pi[r + FI_PAR]
    c = pf[po + FP_CLEARANCE]
    mu = pf[po + FP_VISCOSITY]
    fx, fy, ti, to = film_model_forces(pi[r + FI_MODEL], pf, po, x, yy, vx, vy, wi, wo,
                                       pi[P_ARC], pi[P_RMODE])
    rad = pf[f + TF_R]
    length = pf[f + TF_L]
    ecc = math.hypot(x, yy) / c
    q = (ecc * rad * abs(wi + wo) * c * length
         + 2.0 * math.pi * rad * c * c * c * (1.0 + 1.5 * ecc * ecc)
         * _feed_pressure(pf, o, f, wo) / (3.0 * mu * length))
    tf = y[t0 + m]
    g = _density(pf, o, tf) * pf[o + TD_CP] * q
    film_r = c / (2.0 * pf[o + TD_KOIL])
    h_in = 2.0 * math.pi * rad * length / (1.0 / pf[f + TF_HIN] + film_r)
    h_out = 2.0 * math.pi * (rad + c) * length / (1.0 / pf[f + TF_HOUT] + film_r)
    t_in = _node_temperature(pf, o, int(pf[f + TF_NIN]), y, t0, nf)
    t_out = _node_temperature(pf, o, int(pf[f + TF_NOUT]), y, t0, nf)
    out[0] = -(fx * vx + fy * vy + ti * wi + to * wo)
    out[1] = g * (tf - pf[o + TD_TSUP])
    out[2] = h_in * (tf - t_in)
    out[3] = h_out * (tf - t_out)
    out[4] = fx
    out[5] = fy
    out[6] = ti
    out[7] = to


@njit(cache=True)
def thermal_rates(pf, pi, y, om, hx, hy, hvx, hvy, out):
    """out[t0:] = dT/dt of the films and rings (the properties already in the blocks)."""
    o = pi[O_TD]
    nf = pi[P_NFILM]
    t0 = _first_temperature(pi)
    nr = pi[P_NTEMP] - nf
    ng = pi[P_NG]
    nring = pi[P_NRING]
    s0 = 2 * ng + 4 * nring
    for k in range(nr):
        out[t0 + nf + k] = 0.0
    h = np.empty(8)
    for m in range(nf):
        x, yy, vx, vy, wi, wo = _film_kinematics(pf, pi, m, y, ng, nring, hx, hy, hvx, hvy,
                                                 om, s0)
        film_heat(pf, pi, m, y, x, yy, vx, vy, wi, wo, h)
        f = o + TD_NH + TF_N * m
        out[t0 + m] = (h[0] - h[1] - h[2] - h[3]) / pf[f + TF_CAP]
        n_in = int(pf[f + TF_NIN])
        n_out = int(pf[f + TF_NOUT])
        if n_in >= 0:
            out[t0 + nf + n_in] += h[2]
        if n_out >= 0:
            out[t0 + nf + n_out] += h[3]
    oc = o + TD_NH + TF_N * nf
    for k in range(nr):
        out[t0 + nf + k] /= pf[oc + k]


@njit(cache=True)
def _heat_slopes(pf, pi, m, y, x, yy, vx, vy, wi, wo, w, dz):
    """dz[0:6] = d(net heat into film m: generated - carried)/d(x, y, vx, vy, w_inner,
    w_outer) (conduction does not depend on them), analytic: the film forces' derivatives
    `film_model_jacobian` (into w (4, 7)) in P = -(F . v + T_i w_i + T_o w_o), and those of
    the flow Q = eps R |w_i + w_o| C L + K (1 + 1.5 eps^2) (K the feed term at eps = 0, at the
    feed pressure max(p_s - k w_o^2, 0): d/dw_o -2 k w_o K / p while that is > 0)."""
    o = pi[O_TD]
    t0 = _first_temperature(pi)
    f = o + TD_NH + TF_N * m
    r = pi[O_FILMS] + FI_N * m
    po = pi[O_FPAR] + pi[r + FI_PAR]
    film_model_jacobian(pi[r + FI_MODEL], pf, po, x, yy, vx, vy, wi, wo, pi[P_ARC],
                        pi[P_RMODE], w)
    for j in range(6):
        dz[j] = -(w[0, 1 + j] * vx + w[1, 1 + j] * vy + w[2, 1 + j] * wi + w[3, 1 + j] * wo)
    for j in range(4):  # P's explicit dependence on vx, vy, w_i, w_o
        dz[2 + j] -= w[j, 0]
    c = pf[po + FP_CLEARANCE]
    mu = pf[po + FP_VISCOSITY]
    rad = pf[f + TF_R]
    length = pf[f + TF_L]
    rr = math.hypot(x, yy)
    ecc = rr / c
    sw = wi + wo
    k_unit = 2.0 * math.pi * rad * c * c * c / (3.0 * mu * length)  # feed flow per pressure
    k_feed = k_unit * _feed_pressure(pf, o, f, wo)
    tf = y[t0 + m]
    g = _density(pf, o, tf) * pf[o + TD_CP] * (tf - pf[o + TD_TSUP])  # carried per flow
    if rr > 0.0:
        dq_de = rad * abs(sw) * c * length + 3.0 * k_feed * ecc
        dz[0] -= g * dq_de * x / (rr * c)
        dz[1] -= g * dq_de * yy / (rr * c)
    sgn = 1.0 if sw > 0.0 else (-1.0 if sw < 0.0 else 0.0)
    dq_dw = ecc * rad * c * length * sgn
    dz[4] -= g * dq_dw
    dz[5] -= g * dq_dw
    if k_feed > 0.0:  # the centrifugal drop of a ring-fed feed (0 where it is clipped)
        dz[5] -= g * k_unit * (1.0 + 1.5 * ecc * ecc) * (-2.0 * pf[f + TF_KHEAD] * wo)


@njit(RHS_SIG, cache=True)
def rotor_rhs_dynamic(t, y, pf, pi, seg, out):
    """`rotor_rhs` with the films at the temperatures of y, plus the temperature rates."""
    dynamic_films(pf, pi, y)
    rotor_rhs(t, y, pf, pi, seg, out)
    om, omd, phi = profile_at(pf, pi, seg, t)
    hx, hy, hvx, hvy = housing_at(pf, pi, t)
    thermal_rates(pf, pi, y, om, hx, hy, hvx, hvy, out)


@njit(cache=True)
def _film_slots(pi, m):
    """Where film m's quantities sit: (rotor DOFs ng, first rotor velocity v0, first ring
    velocity rv0, first spin s0, the film's row r in the film table, its bearing b, ring and
    spin indices) in the state layout of rotor_rhs."""
    ng = pi[P_NG]
    nring = pi[P_NRING]
    r = pi[O_FILMS] + FI_N * m
    return (ng, ng + 2 * nring, 2 * ng + 2 * nring, 2 * ng + 4 * nring, r, pi[r + FI_BEARING],
            pi[r + FI_RING], pi[r + FI_SPIN])


@njit(cache=True)
def _kin_columns(J, row, dz, pf, pi, m, n, want_dt, omd, hvx, hvy, uax, uay):
    """J[row, :] += dz . d(kinematics of film m)/d(state) (dz: d(row quantity)/d(x, y, vx, vy,
    w_inner, w_outer)); the rotor speed and the housing motion through the df/dt row J[n]."""
    ng, v0, rv0, s0, r, b, ring, spin = _film_slots(pi, m)
    for side in range(2):
        kind = pi[r + FI_INNER] if side == 0 else pi[r + FI_OUTER]
        sgn = 1.0 if side == 0 else -1.0
        if kind == BODY_JOURNAL:
            _acc_cols(J, row, sgn, pf, pi, b, ng, 0, v0, dz[0], dz[1], dz[2], dz[3])
        elif kind == BODY_RING:
            c = ng + 2 * ring
            cv = rv0 + 2 * ring
            J[row, c] += sgn * dz[0]
            J[row, c + 1] += sgn * dz[1]
            J[row, cv] += sgn * dz[2]
            J[row, cv + 1] += sgn * dz[3]
        elif want_dt:  # the housing: its motion is a function of time
            J[n, row] += sgn * (dz[0] * hvx + dz[1] * hvy + dz[2] * uax + dz[3] * uay)
    for sp in range(2):
        src = pi[r + FI_SPEED_INNER] if sp == 0 else pi[r + FI_SPEED_OUTER]
        if src == SPEED_RING:
            J[row, s0 + spin] += dz[4 + sp]
        elif src == SPEED_ROTOR and want_dt:
            J[n, row] += dz[4 + sp] * omd


@njit(cache=True)
def _force_column(J, col, wf, pf, pi, m):
    """J[:, col] += d(rotor, ring and spin accelerations)/d(film m's force and torques) . wf
    (wf = d(fx, fy, t_inner, t_outer)/d(the column's temperature)), routed as in rotor_rhs."""
    ng, v0, rv0, s0, r, b, ring, spin = _film_slots(pi, m)
    orp = pi[O_RING]
    for side in range(2):
        kind = pi[r + FI_INNER] if side == 0 else pi[r + FI_OUTER]
        sgn = 1.0 if side == 0 else -1.0
        if kind == BODY_JOURNAL:
            omt = pi[O_MTB] + 2 * ng * b
            for i in range(ng):
                J[v0 + i, col] += sgn * (pf[omt + 2 * i] * wf[0] + pf[omt + 2 * i + 1] * wf[1])
        elif kind == BODY_RING:
            inv_m = pf[orp + NRPAR * ring + RP_INV_MASS]
            J[rv0 + 2 * ring, col] += sgn * inv_m * wf[0]
            J[rv0 + 2 * ring + 1, col] += sgn * inv_m * wf[1]
            if spin >= 0:
                J[s0 + spin, col] += (pf[orp + NRPAR * ring + RP_INV_INERTIA]
                                      * wf[2 if side == 0 else 3])


@njit(JAC_SIG, cache=True)
def rotor_jac_dynamic(t, y, pf, pi, seg, J):
    """`rotor_jac` with the films at the temperatures of y, plus the thermal rows and the
    temperature columns (central differences of the film-level functions)."""
    dynamic_films(pf, pi, y)
    rotor_jac(t, y, pf, pi, seg, J)
    n = pi[P_NSTATE]
    want_dt = J.shape[0] > n
    om, omd, phi = profile_at(pf, pi, seg, t)
    hx, hy, hvx, hvy = housing_at(pf, pi, t)
    uax, uay = housing_acc(pf, pi, t)
    ng = pi[P_NG]
    nring = pi[P_NRING]
    s0 = 2 * ng + 4 * nring
    o = pi[O_TD]
    nf = pi[P_NFILM]
    t0 = _first_temperature(pi)
    oc = o + TD_NH + TF_N * nf
    hp = np.empty(8)
    hm = np.empty(8)
    wj = np.empty((4, 7))
    dz = np.empty(6)
    wf = np.empty(4)
    yt = y.copy()
    for m in range(nf):
        f = o + TD_NH + TF_N * m
        cap = pf[f + TF_CAP]
        n_in = int(pf[f + TF_NIN])
        n_out = int(pf[f + TF_NOUT])
        x, yy, vx, vy, wi, wo = _film_kinematics(pf, pi, m, y, ng, nring, hx, hy, hvx, hvy,
                                                 om, s0)
        # the film's row: d(net heat)/d(its film state), analytic; the rings' rows (heat
        # conducted from the film) do not depend on the film state
        _heat_slopes(pf, pi, m, y, x, yy, vx, vy, wi, wo, wj, dz)
        for j in range(6):
            dz[j] /= cap
        _kin_columns(J, t0 + m, dz, pf, pi, m, n, want_dt, omd, hvx, hvy, uax, uay)
        # temperature columns: the film's own temperature and those of its ring(s)
        for which in range(3):
            if which == 0:
                col = t0 + m
            elif which == 1:
                if n_in < 0:
                    continue
                col = t0 + nf + n_in
            else:
                if n_out < 0 or n_out == n_in:
                    continue
                col = t0 + nf + n_out
            h = 1e-3  # K
            yt[col] = y[col] + h
            film_properties(pf, pi, m, yt)
            film_heat(pf, pi, m, yt, x, yy, vx, vy, wi, wo, hp)
            yt[col] = y[col] - h
            film_properties(pf, pi, m, yt)
            film_heat(pf, pi, m, yt, x, yy, vx, vy, wi, wo, hm)
            yt[col] = y[col]
            film_properties(pf, pi, m, y)
            s = 0.5 / h
            J[t0 + m, col] += (hp[0] - hp[1] - hp[2] - hp[3] - hm[0] + hm[1] + hm[2]
                               + hm[3]) * s / cap
            if n_in >= 0:
                J[t0 + nf + n_in, col] += (hp[2] - hm[2]) * s / pf[oc + n_in]
            if n_out >= 0:
                J[t0 + nf + n_out, col] += (hp[3] - hm[3]) * s / pf[oc + n_out]
            for i in range(4):
                wf[i] = (hp[4 + i] - hm[4 + i]) * s
            _force_column(J, col, wf, pf, pi, m)


@njit(EVENT_SIG, cache=True)
def eccentricity_event_dynamic(t, y, pf, pi, seg):
    """`_system_kernels.eccentricity_event` with the stop radius of every film at its hot
    clearance C(T) of the temperatures of y: min(C - h_min, e_lim C) (the limits at TD_HMIN,
    TD_ELIM; < 0: none)."""
    dynamic_films(pf, pi, y)
    return hot_stop_event(t, y, pf, pi, pf[pi[O_TD] + TD_HMIN], pf[pi[O_TD] + TD_ELIM])
