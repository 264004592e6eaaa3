"""The nonlinear rotor-bearing equations packed into flat arrays, with compiled RHS and Jacobian.

State vector y (n = 2 np + n_spin, np = ng + 2 n_ring positions):

    y = [ q (ng) | ring X, Y (2 per ring) | q' (ng) | ring X', Y' (2 per ring) | Omega_r (1 per full-floating ring) ]

positions first, then their velocities in the same order (P' = V exactly, which the integrator
uses to condense its linear systems), then the ring spin speeds.

q are the rotor generalized coordinates: all 4N FE DOFs (T = I), or mass-normalised free-free
modal coordinates (rotor DOFs = T q, T the kept modes). With Mg = T^T M T, Kg = T^T K T,
Gg = T^T G T, Gag = T^T Ga T:

    Mg q'' + Omega(t) Gg q' + (Kg + Omega'(t) Gag) q = T^T (f_gravity + f_unbalance(t) + sum_b f_b)
    m_r R''        = -F_inner + F_outer + m_r g
    I_r Omega_r'   = torque_outer(inner film, on the ring) + torque_inner(outer film, on the ring)

A floating ring bearing b at node n: the journal (x, y) = rows of T of node n; the inner film is
the journal relative to the ring with surface speeds (Omega, Omega_r); the outer film is the ring
relative to the housing u_h(t) with speeds (Omega_r, 0); semi-floating rings have Omega_r = 0 and
no spin state. A plain bearing is one film, journal relative to the housing, speeds (Omega, 0).
A linear bearing is F = -K(Omega)(x - u_h) - C(Omega)(x' - u_h').

The rotor speed Omega(t) is a prescribed piecewise-linear profile (knots t_k, Omega_k, with the
rotor angle phi_k at the knots); `seg` selects the piece (the integrator guarantees no step
straddles a knot). Ga is the angular-acceleration matrix of `fe.timoshenko`
(docs/runup.md, "The Omega' term"); `angular_acceleration_term=False` packs zeros in its place
(the equations without it, for comparisons). Unbalance (dissertation eq. 2.2), per unbalance
m e at phase delta: Fx = m e (phi'^2 cos(phi+delta) + phi'' sin(phi+delta)),
Fy = m e (phi'^2 sin(phi+delta) - phi'' cos(phi+delta)). Housing (engine) excitation: u_h = (ax cos(w t + px), ay cos(w t + py)),
the same for every bearing housing.

All film forces/torques come from `turbodyn.bearings._kernels.film_forces` (and its analytic
derivatives `film_jacobian`): the product has one film kernel.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..bearings import _kernels as fk
from .rosenbrock import EVENT_SIG, JAC_SIG, RHS_SIG

# --- layout of the int parameter array pi -------------------------------------------------
P_NG, P_NB, P_NRING, P_NSPIN, P_NUNB, P_NKNOT, P_HOUSING, P_ARC, P_RMODE, P_NSTATE = range(10)
(O_AK, O_AG, O_AGRAV, O_TB, O_MTB, O_BPAR, O_UNB, O_KNOT, O_HOUS, O_GRAV, O_EVT,
 O_AGA) = range(10, 22)
P_BEARINGS = 32  # then 5 ints per bearing: type, ring index, spin index, table offset, table n
BI = 5
NBPAR = 18  # floats per bearing: inner film R L C mu, outer film R L C mu, m_r, I_r, K(4), C(4)

BT_LINEAR, BT_PLAIN, BT_FRB_FULL, BT_FRB_SEMI = 0, 1, 2, 3


@njit(cache=True)
def profile_at(pf, pi, seg, t):
    """(Omega, Omega', phi) of the speed profile on piece `seg` (extrapolated linearly)."""
    nk = pi[P_NKNOT]
    o = pi[O_KNOT]
    s = seg
    if s > nk - 2:
        s = nk - 2
    if s < 0:
        s = 0
    t0 = pf[o + s]
    t1 = pf[o + s + 1]
    w0 = pf[o + nk + s]
    w1 = pf[o + nk + s + 1]
    ph0 = pf[o + 2 * nk + s]
    wd = (w1 - w0) / (t1 - t0)
    dt = t - t0
    return w0 + wd * dt, wd, ph0 + w0 * dt + 0.5 * wd * dt * dt


@njit(cache=True)
def housing_at(pf, pi, t):
    """Housing displacement and velocity (ux, uy, vx, vy)."""
    if pi[P_HOUSING] == 0:
        return 0.0, 0.0, 0.0, 0.0
    o = pi[O_HOUS]
    ax, ay, px, py, w = pf[o], pf[o + 1], pf[o + 2], pf[o + 3], pf[o + 4]
    return (ax * math.cos(w * t + px), ay * math.cos(w * t + py),
            -ax * w * math.sin(w * t + px), -ay * w * math.sin(w * t + py))


@njit(cache=True)
def housing_acc(pf, pi, t):
    """Housing acceleration (ax, ay)."""
    if pi[P_HOUSING] == 0:
        return 0.0, 0.0
    o = pi[O_HOUS]
    ax, ay, px, py, w = pf[o], pf[o + 1], pf[o + 2], pf[o + 3], pf[o + 4]
    return -ax * w * w * math.cos(w * t + px), -ay * w * w * math.cos(w * t + py)


@njit(cache=True)
def _linear_slopes(pf, pi, b, omega, dkc):
    """dkc[0:8] = d(K, C)/d(omega) of linear bearing b (0 outside its table or without one);
    the same table interval as `_linear_coefficients`."""
    for i in range(8):
        dkc[i] = 0.0
    ns = pi[P_BEARINGS + BI * b + 4]
    if ns == 0:
        return
    ot = pi[P_BEARINGS + BI * b + 3]
    if omega <= pf[ot] or omega >= pf[ot + ns - 1]:
        return
    j = 0
    while pf[ot + j + 1] < omega:
        j += 1
    ds = pf[ot + j + 1] - pf[ot + j]
    for i in range(8):
        dkc[i] = (pf[ot + ns + 8 * (j + 1) + i] - pf[ot + ns + 8 * j + i]) / ds


@njit(cache=True)
def _linear_coefficients(pf, pi, b, omega, kc):
    """kc[0:4] = K (row-major), kc[4:8] = C of linear bearing b at rotor speed omega."""
    ob = pi[O_BPAR] + NBPAR * b
    ns = pi[P_BEARINGS + BI * b + 4]
    if ns == 0:
        for i in range(8):
            kc[i] = pf[ob + 10 + i]
        return
    ot = pi[P_BEARINGS + BI * b + 3]
    # table: speeds (ns), then ns rows of 8 coefficients
    if omega <= pf[ot]:
        for i in range(8):
            kc[i] = pf[ot + ns + i]
        return
    if omega >= pf[ot + ns - 1]:
        for i in range(8):
            kc[i] = pf[ot + ns + 8 * (ns - 1) + i]
        return
    j = 0
    while pf[ot + j + 1] < omega:
        j += 1
    s = (omega - pf[ot + j]) / (pf[ot + j + 1] - pf[ot + j])
    for i in range(8):
        kc[i] = (1.0 - s) * pf[ot + ns + 8 * j + i] + s * pf[ot + ns + 8 * (j + 1) + i]


@njit(cache=True)
def _journal(pf, pi, b, y, ng):
    """Journal (x, y, vx, vy) of bearing b from the rotor coordinates."""
    o = np.uint64(pi[O_TB] + 2 * ng * b)
    v0 = np.uint64(ng + 2 * pi[P_NRING])
    ung = np.uint64(ng)
    x = 0.0
    yy = 0.0
    vx = 0.0
    vy = 0.0
    for j in range(ung):
        tx = pf[o + j]
        ty = pf[o + ung + j]
        x += tx * y[j]
        yy += ty * y[j]
        vx += tx * y[v0 + j]
        vy += ty * y[v0 + j]
    return x, yy, vx, vy


@njit(RHS_SIG, cache=True, fastmath={"reassoc", "contract"})
def rotor_rhs(t, y, pf, pi, seg, out):
    ng = pi[P_NG]
    nb = pi[P_NB]
    nring = pi[P_NRING]
    arc = pi[P_ARC]
    rmode = pi[P_RMODE]
    om, omd, phi = profile_at(pf, pi, seg, t)
    ux, uy, uvx, uvy = housing_at(pf, pi, t)
    oak = pi[O_AK]
    oag = pi[O_AG]
    ogr = pi[O_AGRAV]
    v0 = ng + 2 * nring  # first velocity state
    # rotor: q' = v ; v' = -(AK + Omega' AGA) q - Omega AG v + a_grav + ...
    # (unsigned indices: no negative-index wrap-around, so LLVM vectorises the matvecs; the
    # Omega' AGA q term is folded into the stiffness product's loop)
    ung = np.uint64(ng)
    uv0 = np.uint64(v0)
    uak = np.uint64(oak)
    uag = np.uint64(oag)
    uaa = np.uint64(pi[O_AGA])
    ugr = np.uint64(ogr)
    for i in range(ung):
        out[i] = y[uv0 + i]
        sk = 0.0
        sg = 0.0
        rk = uak + i * ung
        ra = uaa + i * ung
        rg = uag + i * ung
        for j in range(ung):
            sk += (pf[rk + j] + omd * pf[ra + j]) * y[j]
            sg += pf[rg + j] * y[uv0 + j]
        out[uv0 + i] = pf[ugr + i] - sk - om * sg
    # unbalances
    ou = pi[O_UNB]
    for u in range(pi[P_NUNB]):
        base = ou + u * (2 + 2 * ng)
        me = pf[base]
        ang = phi + pf[base + 1]
        ca = math.cos(ang)
        sa = math.sin(ang)
        fx = me * (om * om * ca + omd * sa)
        fy = me * (om * om * sa - omd * ca)
        ub = np.uint64(base + 2)
        for i in range(ung):
            out[uv0 + i] += pf[ub + 2 * i] * fx + pf[ub + 1 + 2 * i] * fy
    gx = pf[pi[O_GRAV]]
    gy = pf[pi[O_GRAV] + 1]
    r0 = ng
    rv0 = 2 * ng + 2 * nring
    s0 = 2 * ng + 4 * nring
    for b in range(nb):
        bt = pi[P_BEARINGS + BI * b]
        ri = pi[P_BEARINGS + BI * b + 1]
        si = pi[P_BEARINGS + BI * b + 2]
        ob = pi[O_BPAR] + NBPAR * b
        xj, yj, vxj, vyj = _journal(pf, pi, b, y, ng)
        if bt == BT_LINEAR:
            kc = np.empty(8)
            _linear_coefficients(pf, pi, b, om, kc)
            dx = xj - ux
            dy = yj - uy
            dvx = vxj - uvx
            dvy = vyj - uvy
            fx = -(kc[0] * dx + kc[1] * dy) - (kc[4] * dvx + kc[5] * dvy)
            fy = -(kc[2] * dx + kc[3] * dy) - (kc[6] * dvx + kc[7] * dvy)
        elif bt == BT_PLAIN:
            fx, fy, ti, to = fk.film_forces(xj - ux, yj - uy, vxj - uvx, vyj - uvy, om, 0.0,
                                            pf[ob], pf[ob + 1], pf[ob + 2], pf[ob + 3], arc, rmode)
        else:
            xr = y[r0 + 2 * ri]
            yr = y[r0 + 2 * ri + 1]
            vxr = y[rv0 + 2 * ri]
            vyr = y[rv0 + 2 * ri + 1]
            wr = y[s0 + si] if si >= 0 else 0.0
            fx, fy, ti_i, to_i = fk.film_forces(xj - xr, yj - yr, vxj - vxr, vyj - vyr, om, wr,
                                                pf[ob], pf[ob + 1], pf[ob + 2], pf[ob + 3],
                                                arc, rmode)
            gox, goy, ti_o, to_o = fk.film_forces(xr - ux, yr - uy, vxr - uvx, vyr - uvy, wr, 0.0,
                                                  pf[ob + 4], pf[ob + 5], pf[ob + 6], pf[ob + 7],
                                                  arc, rmode)
            mr = pf[ob + 8]
            out[r0 + 2 * ri] = vxr
            out[r0 + 2 * ri + 1] = vyr
            out[rv0 + 2 * ri] = (-fx + gox) / mr + gx
            out[rv0 + 2 * ri + 1] = (-fy + goy) / mr + gy
            if si >= 0:
                out[s0 + si] = (to_i + ti_o) / pf[ob + 9]
        om_ = np.uint64(pi[O_MTB] + 2 * ng * b)
        for i in range(ung):
            out[uv0 + i] += pf[om_ + 2 * i] * fx + pf[om_ + 2 * i + 1] * fy


@njit(cache=True)
def _acc_cols(J, row, coef, pf, pi, b, ng, col_q, col_v, cx, cy, cvx, cvy):
    """J[row, :] += coef * d(relative journal quantities)/d(rotor coords) for bearing b.

    cx, cy: derivative of the row quantity w.r.t. the journal x, y; cvx, cvy: w.r.t. vx, vy.
    """
    o = pi[O_TB] + 2 * ng * b
    for j in range(ng):
        tx = pf[o + j]
        ty = pf[o + ng + j]
        if tx == 0.0 and ty == 0.0:
            continue
        J[row, col_q + j] += coef * (cx * tx + cy * ty)
        J[row, col_v + j] += coef * (cvx * tx + cvy * ty)


@njit(JAC_SIG, cache=True)
def rotor_jac(t, y, pf, pi, seg, J):
    ng = pi[P_NG]
    nb = pi[P_NB]
    nring = pi[P_NRING]
    n = pi[P_NSTATE]
    arc = pi[P_ARC]
    rmode = pi[P_RMODE]
    om, omd, phi = profile_at(pf, pi, seg, t)
    ux, uy, uvx, uvy = housing_at(pf, pi, t)
    uax, uay = housing_acc(pf, pi, t)
    # J has n + 1 rows when the integrator asks for the time derivative df/dt (row n)
    want_dt = J.shape[0] > n
    # unsigned indices in the dense loops (no negative-index wrap-around: vectorised)
    un = np.uint64(n)
    for i in range(np.uint64(J.shape[0])):
        for j in range(un):
            J[i, j] = 0.0
    oak = pi[O_AK]
    oag = pi[O_AG]
    v0 = ng + 2 * nring
    ung = np.uint64(ng)
    uv0 = np.uint64(v0)
    uak = np.uint64(oak)
    uag = np.uint64(oag)
    uaa = np.uint64(pi[O_AGA])
    for i in range(ung):
        J[i, uv0 + i] = 1.0
        rk = uak + i * ung
        ra = uaa + i * ung
        rg = uag + i * ung
        for j in range(ung):
            J[uv0 + i, j] = -pf[rk + j] - omd * pf[ra + j]
            J[uv0 + i, uv0 + j] = -om * pf[rg + j]
    if want_dt:
        # gyroscopic term -Omega AG v and the unbalance forces (phi' = Omega, Omega'' = 0 on a
        # piece; so the angular-acceleration term -Omega' AGA q has no time derivative either)
        for i in range(ung):
            sg = 0.0
            rg = uag + i * ung
            for j in range(ung):
                sg -= pf[rg + j] * y[uv0 + j]
            J[un, uv0 + i] = omd * sg
        ou = pi[O_UNB]
        for u in range(pi[P_NUNB]):
            base = ou + u * (2 + 2 * ng)
            me = pf[base]
            ang = phi + pf[base + 1]
            ca = math.cos(ang)
            sa = math.sin(ang)
            dfx = me * (3.0 * om * omd * ca - om * om * om * sa)
            dfy = me * (3.0 * om * omd * sa + om * om * om * ca)
            for i in range(ng):
                J[n, v0 + i] += pf[base + 2 + 2 * i] * dfx + pf[base + 3 + 2 * i] * dfy
    r0 = ng
    rv0 = 2 * ng + 2 * nring
    s0 = 2 * ng + 4 * nring
    kc = np.empty(8)
    dkc = np.empty(8)
    wi = np.empty((4, 7))
    wo = np.empty((4, 7))
    dfj = np.empty((2, 4))  # d(journal force)/d(journal x, y, vx, vy)
    for b in range(nb):
        dfx_t = 0.0  # d(journal force)/dt at fixed state
        dfy_t = 0.0
        bt = pi[P_BEARINGS + BI * b]
        ri = pi[P_BEARINGS + BI * b + 1]
        si = pi[P_BEARINGS + BI * b + 2]
        ob = pi[O_BPAR] + NBPAR * b
        omt = pi[O_MTB] + 2 * ng * b
        otb = pi[O_TB] + 2 * ng * b
        xj, yj, vxj, vyj = _journal(pf, pi, b, y, ng)
        if bt == BT_LINEAR:
            _linear_coefficients(pf, pi, b, om, kc)
            for r in range(2):
                dfj[r, 0] = -kc[2 * r]
                dfj[r, 1] = -kc[2 * r + 1]
                dfj[r, 2] = -kc[4 + 2 * r]
                dfj[r, 3] = -kc[4 + 2 * r + 1]
            if want_dt:
                _linear_slopes(pf, pi, b, om, dkc)
                dx = xj - ux
                dy = yj - uy
                dvx = vxj - uvx
                dvy = vyj - uvy
                dfx_t = (-omd * (dkc[0] * dx + dkc[1] * dy + dkc[4] * dvx + dkc[5] * dvy)
                         + kc[0] * uvx + kc[1] * uvy + kc[4] * uax + kc[5] * uay)
                dfy_t = (-omd * (dkc[2] * dx + dkc[3] * dy + dkc[6] * dvx + dkc[7] * dvy)
                         + kc[2] * uvx + kc[3] * uvy + kc[6] * uax + kc[7] * uay)
        elif bt == BT_PLAIN:
            fk.film_jacobian(xj - ux, yj - uy, vxj - uvx, vyj - uvy, om, 0.0, pf[ob], pf[ob + 1],
                             pf[ob + 2], pf[ob + 3], arc, rmode, wi)
            for r in range(2):
                for c in range(4):
                    dfj[r, c] = wi[r, 1 + c]
            if want_dt:
                dfx_t = wi[0, 5] * omd - (wi[0, 1] * uvx + wi[0, 2] * uvy + wi[0, 3] * uax
                                          + wi[0, 4] * uay)
                dfy_t = wi[1, 5] * omd - (wi[1, 1] * uvx + wi[1, 2] * uvy + wi[1, 3] * uax
                                          + wi[1, 4] * uay)
        else:
            xr = y[r0 + 2 * ri]
            yr = y[r0 + 2 * ri + 1]
            vxr = y[rv0 + 2 * ri]
            vyr = y[rv0 + 2 * ri + 1]
            wr = y[s0 + si] if si >= 0 else 0.0
            fk.film_jacobian(xj - xr, yj - yr, vxj - vxr, vyj - vyr, om, wr, pf[ob], pf[ob + 1],
                             pf[ob + 2], pf[ob + 3], arc, rmode, wi)
            fk.film_jacobian(xr - ux, yr - uy, vxr - uvx, vyr - uvy, wr, 0.0, pf[ob + 4],
                             pf[ob + 5], pf[ob + 6], pf[ob + 7], arc, rmode, wo)
            for r in range(2):
                for c in range(4):
                    dfj[r, c] = wi[r, 1 + c]
            mr = pf[ob + 8]
            cR = r0 + 2 * ri   # ring position columns
            cV = rv0 + 2 * ri  # ring velocity columns
            # rotor rows: force Fi(journal - ring, Omega, wr) -> columns of ring and spin
            for i in range(ng):
                mx = pf[omt + 2 * i]
                my = pf[omt + 2 * i + 1]
                for c in range(2):
                    J[v0 + i, cR + c] -= mx * wi[0, 1 + c] + my * wi[1, 1 + c]
                    J[v0 + i, cV + c] -= mx * wi[0, 3 + c] + my * wi[1, 3 + c]
                if si >= 0:
                    J[v0 + i, s0 + si] += mx * wi[0, 6] + my * wi[1, 6]
            # ring rows
            J[cR, cV] = 1.0
            J[cR + 1, cV + 1] = 1.0
            for r in range(2):
                row = cV + r
                # -Fi/m: journal columns
                _acc_cols(J, row, -1.0 / mr, pf, pi, b, ng, 0, v0, wi[r, 1], wi[r, 2], wi[r, 3],
                          wi[r, 4])
                for c in range(2):
                    J[row, cR + c] += (wi[r, 1 + c] + wo[r, 1 + c]) / mr
                    J[row, cV + c] += (wi[r, 3 + c] + wo[r, 3 + c]) / mr
                if si >= 0:
                    J[row, s0 + si] += (-wi[r, 6] + wo[r, 5]) / mr
            if si >= 0:
                row = s0 + si
                ir = pf[ob + 9]
                # inner film torque on the ring (row 3 of wi), outer film torque on the ring (row 2 of wo)
                _acc_cols(J, row, 1.0 / ir, pf, pi, b, ng, 0, v0, wi[3, 1], wi[3, 2], wi[3, 3],
                          wi[3, 4])
                for c in range(2):
                    J[row, cR + c] += (-wi[3, 1 + c] + wo[2, 1 + c]) / ir
                    J[row, cV + c] += (-wi[3, 3 + c] + wo[2, 3 + c]) / ir
                J[row, row] += (wi[3, 6] + wo[2, 5]) / ir
            if want_dt:
                # inner film: through Omega only; outer film: through the housing motion only
                dfx_t = wi[0, 5] * omd
                dfy_t = wi[1, 5] * omd
                for r in range(2):
                    dgo = -(wo[r, 1] * uvx + wo[r, 2] * uvy + wo[r, 3] * uax + wo[r, 4] * uay)
                    J[n, cV + r] = (-wi[r, 5] * omd + dgo) / mr
                if si >= 0:
                    dto = -(wo[2, 1] * uvx + wo[2, 2] * uvy + wo[2, 3] * uax + wo[2, 4] * uay)
                    J[n, s0 + si] = (wi[3, 5] * omd + dto) / pf[ob + 9]
        # rotor rows: d(journal force)/d(rotor coordinates) = MTB dfj TB, a rank-2 update;
        # with all FE DOFs (T = I) a TB row has 2 non-zeros, so zero columns are skipped
        for j in range(ng):
            tx = pf[otb + j]
            ty = pf[otb + ng + j]
            if tx == 0.0 and ty == 0.0:
                continue
            aq0 = dfj[0, 0] * tx + dfj[0, 1] * ty
            aq1 = dfj[1, 0] * tx + dfj[1, 1] * ty
            av0 = dfj[0, 2] * tx + dfj[0, 3] * ty
            av1 = dfj[1, 2] * tx + dfj[1, 3] * ty
            uj = np.uint64(j)
            uomt = np.uint64(omt)
            for i in range(ung):
                mx = pf[uomt + 2 * i]
                my = pf[uomt + 2 * i + 1]
                J[uv0 + i, uj] += mx * aq0 + my * aq1
                J[uv0 + i, uv0 + uj] += mx * av0 + my * av1
        if want_dt:
            for i in range(ng):
                J[n, v0 + i] += pf[omt + 2 * i] * dfx_t + pf[omt + 2 * i + 1] * dfy_t


@njit(cache=True)
def max_eccentricity_ratio(y, pf, pi, t):
    """(largest film eccentricity ratio, bearing index, film 0 inner / 1 outer)."""
    ng = pi[P_NG]
    ux, uy, uvx, uvy = housing_at(pf, pi, t)
    worst = -1.0
    wb = -1
    wf = -1
    for b in range(pi[P_NB]):
        bt = pi[P_BEARINGS + BI * b]
        if bt == BT_LINEAR:
            continue
        ob = pi[O_BPAR] + NBPAR * b
        xj, yj, vxj, vyj = _journal(pf, pi, b, y, ng)
        if bt == BT_PLAIN:
            e = math.sqrt((xj - ux) ** 2 + (yj - uy) ** 2) / pf[ob + 2]
            if not e <= worst:
                worst, wb, wf = e, b, 0
        else:
            ri = pi[P_BEARINGS + BI * b + 1]
            xr = y[ng + 2 * ri]
            yr = y[ng + 2 * ri + 1]
            e = math.sqrt((xj - xr) ** 2 + (yj - yr) ** 2) / pf[ob + 2]
            if not e <= worst:
                worst, wb, wf = e, b, 0
            e = math.sqrt((xr - ux) ** 2 + (yr - uy) ** 2) / pf[ob + 6]
            if not e <= worst:
                worst, wb, wf = e, b, 1
    return worst, wb, wf


@njit(EVENT_SIG, cache=True)
def eccentricity_event(t, y, pf, pi, seg):
    worst, wb, wf = max_eccentricity_ratio(y, pf, pi, t)
    return worst - pf[pi[O_EVT]]


# ============================================================================================
# Python side: build the arrays from a Model
# ============================================================================================
from dataclasses import dataclass, field  # noqa: E402

from ..errors import AnalysisInputError  # noqa: E402
from ..fe.assemble import DOFS_PER_NODE, assemble_rotor, gravity_load  # noqa: E402
from ..model.components import (FloatingRingBearing, LinearBearing, Model,  # noqa: E402
                                PlainJournalBearing)


@dataclass(frozen=True)
class HousingExcitation:
    """Harmonic base motion of every bearing housing (engine excitation).

    u_x = amplitude_x cos(w t + phase_x), u_y = amplitude_y cos(w t + phase_y), with
    w = 2 pi frequency_hz, or w = 2 pi engine_order * engine_speed_hz.
    """

    amplitude_x_m: float = 0.0
    amplitude_y_m: float = 0.0
    frequency_hz: float | None = None
    engine_order: float | None = None
    engine_speed_hz: float | None = None
    phase_x_rad: float = 0.0
    phase_y_rad: float = 0.0

    @property
    def omega_rad_s(self) -> float:
        if self.frequency_hz is not None:
            if self.engine_order is not None:
                raise AnalysisInputError("housing_excitation: give frequency_hz or engine_order "
                                         "with engine_speed_hz, not both")
            return 2.0 * math.pi * float(self.frequency_hz)
        if self.engine_order is None or self.engine_speed_hz is None:
            raise AnalysisInputError("housing_excitation: frequency_hz, or engine_order and "
                                     "engine_speed_hz, are required")
        return 2.0 * math.pi * float(self.engine_order) * float(self.engine_speed_hz)


@dataclass
class RotorSystem:
    """The packed equations of one model (see the module docstring)."""

    model: Model
    pf: np.ndarray
    pi: np.ndarray
    T: np.ndarray                 # rotor DOFs = T q   (4N x ng)
    n_state: int
    ng: int
    ring_bearings: tuple[int, ...]   # bearing index of each ring
    spin_bearings: tuple[int, ...]   # bearing index of each spin state
    bearing_types: tuple[int, ...]
    modal_cutoff_hz: float | None = None
    modal_frequencies_hz: np.ndarray | None = None
    unbalance_info: list = field(default_factory=list)
    angular_acceleration_term: bool = True  # the Omega' Ga q term is in the equations

    # slices of the state
    @property
    def sl_q(self):
        return slice(0, self.ng)

    @property
    def n_positions(self) -> int:
        return self.ng + 2 * len(self.ring_bearings)

    @property
    def sl_v(self):
        return slice(self.n_positions, self.n_positions + self.ng)

    def ring_index(self, b: int) -> int:
        return self.ring_bearings.index(b)

    def ring_pos_cols(self, k: int) -> tuple[int, int]:
        c = self.ng + 2 * k
        return c, c + 1

    def ring_vel_cols(self, k: int) -> tuple[int, int]:
        c = self.n_positions + self.ng + 2 * k
        return c, c + 1

    def spin_col(self, s: int) -> int:
        return 2 * self.ng + 4 * len(self.ring_bearings) + s

    def set_profile(self, t_knots, w_knots, phi_knots):
        o = int(self.pi[O_KNOT])
        nk = int(self.pi[P_NKNOT])
        if len(t_knots) != nk:
            raise ValueError("profile knots changed in number")
        self.pf[o:o + nk] = t_knots
        self.pf[o + nk:o + 2 * nk] = w_knots
        self.pf[o + 2 * nk:o + 3 * nk] = phi_knots

    def set_event_limit(self, limit: float):
        self.pf[int(self.pi[O_EVT])] = float(limit)


def free_free_modes(model: Model, cutoff_hz: float):
    """Mass-normalised free-free rotor modes with f <= cutoff_hz (rigid modes included)."""
    import scipy.linalg as sla
    rot = assemble_rotor(model)
    w2, phi = sla.eigh(rot.K, rot.M)
    w2 = np.clip(w2, 0.0, None)
    f = np.sqrt(w2) / (2.0 * math.pi)
    keep = f <= cutoff_hz * (1.0 + 1e-9)
    # keep degenerate pairs together: include a mode within 1e-6 relative of a kept one
    if keep.any():
        fmax = f[keep].max()
        keep |= np.abs(f - fmax) <= 1e-6 * max(fmax, 1.0)
    return f[keep], phi[:, keep]


def resolve_unbalances(model: Model, unbalance_offset_m: float | None):
    """List of (node, m e [kg m], phase [rad], label) used by the run."""
    out = []
    if unbalance_offset_m is None:
        for u in model.unbalances:
            d = model.disk(u.disk)
            out.append((d.node, float(u.magnitude_kg_m), float(u.phase_rad), u.name))
        return out
    e = float(unbalance_offset_m)
    if not math.isfinite(e) or e < 0:
        raise AnalysisInputError(f"unbalance_offset_m: must be finite and >= 0 (got {e})")
    phases = {u.disk: u.phase_rad for u in model.unbalances}
    for d in model.disks:
        if e > 0:
            out.append((d.node, d.mass_kg * e, float(phases.get(d.name, 0.0)), d.name))
    return out


def build_system(model: Model, *, modal_cutoff_hz: float | None = None,
                 unbalance_offset_m: float | None = None,
                 housing: HousingExcitation | None = None, n_knots: int = 2,
                 film_options=None, eccentricity_limit: float = 0.95,
                 angular_acceleration_term: bool = True) -> RotorSystem:
    """Pack `model` into the arrays of the compiled right-hand side.

    `angular_acceleration_term=False` leaves out the Omega' Ga q term (zeros in its block;
    for comparisons with the equations without it)."""
    from ..bearings.film import FilmOptions
    film_options = film_options or FilmOptions()
    if not model.bearings:
        raise AnalysisInputError(f"model {model.name!r} has no bearings: a run-up needs support")
    rot = assemble_rotor(model)
    nr = rot.M.shape[0]
    modal_f = None
    if modal_cutoff_hz is None:
        T = np.eye(nr)
    else:
        if not (math.isfinite(modal_cutoff_hz) and modal_cutoff_hz > 0):
            raise AnalysisInputError(f"modal_reduction: cut-off must be > 0 Hz (got {modal_cutoff_hz})")
        modal_f, T = free_free_modes(model, modal_cutoff_hz)
        if T.shape[1] < 4:
            raise AnalysisInputError(
                f"modal_reduction: {modal_cutoff_hz:g} Hz keeps {T.shape[1]} modes; at least the "
                "4 rigid-body modes are needed")
    ng = T.shape[1]
    Mg = T.T @ rot.M @ T
    Kg = T.T @ rot.K @ T
    Gg = T.T @ rot.G @ T
    Minv = np.linalg.inv(Mg)
    AK = Minv @ Kg
    AG = Minv @ Gg
    AGA = Minv @ (T.T @ rot.Ga @ T) if angular_acceleration_term else np.zeros_like(AK)
    agrav = Minv @ (T.T @ gravity_load(model, rot.M))
    g = model.gravity.vector_m_s2

    nb = len(model.bearings)
    btypes, ring_b, spin_b = [], [], []
    TB = np.zeros((nb, 2, ng))
    MTB = np.zeros((nb, ng, 2))
    BP = np.zeros((nb, NBPAR))
    tables = []
    bints = np.zeros((nb, BI), dtype=np.int64)
    for b, br in enumerate(model.bearings):
        row = DOFS_PER_NODE * (br.node - 1)
        TB[b, 0] = T[row]
        TB[b, 1] = T[row + 1]
        MTB[b] = Minv @ TB[b].T
        ri = si = -1
        if isinstance(br, LinearBearing):
            bt = BT_LINEAR
            if br.speeds_rad_s is None:
                BP[b, 10:14] = np.asarray(br.stiffness_n_m, float).ravel()
                BP[b, 14:18] = np.asarray(br.damping_n_s_m, float).ravel()
            else:
                s = np.asarray(br.speeds_rad_s, float)
                kt = np.asarray(br.stiffness_n_m, float).reshape(s.size, 4)
                ct = np.asarray(br.damping_n_s_m, float).reshape(s.size, 4)
                tables.append((b, np.concatenate([s, np.hstack([kt, ct]).ravel()]), s.size))
        elif isinstance(br, PlainJournalBearing):
            bt = BT_PLAIN
            f = br.film
            BP[b, 0:4] = (br.journal_radius_m, f.length_m, f.clearance_m, f.viscosity_pa_s)
        elif isinstance(br, FloatingRingBearing):
            bt = BT_FRB_FULL if br.kind == "full_floating" else BT_FRB_SEMI
            BP[b, 0:4] = (br.journal_radius_m, br.inner.length_m, br.inner.clearance_m,
                          br.inner.viscosity_pa_s)
            BP[b, 4:8] = (br.ring_outer_radius_m, br.outer.length_m, br.outer.clearance_m,
                          br.outer.viscosity_pa_s)
            BP[b, 8] = br.ring_mass_kg
            BP[b, 9] = br.ring_polar_inertia_kg_m2
            ri = len(ring_b)
            ring_b.append(b)
            if bt == BT_FRB_FULL:
                si = len(spin_b)
                spin_b.append(b)
        else:  # pragma: no cover
            raise TypeError(type(br).__name__)
        btypes.append(bt)
        bints[b, :3] = (bt, ri, si)

    unb = resolve_unbalances(model, unbalance_offset_m)
    UNB = np.zeros((len(unb), 2 + 2 * ng))
    for k, (node, me, ph, _) in enumerate(unb):
        row = DOFS_PER_NODE * (node - 1)
        UNB[k, 0] = me
        UNB[k, 1] = ph
        UNB[k, 2:] = (Minv @ T[row:row + 2].T).ravel()  # (ng, 2) row-major

    hous = np.zeros(5)
    if housing is not None:
        hous[:] = (housing.amplitude_x_m, housing.amplitude_y_m, housing.phase_x_rad,
                   housing.phase_y_rad, housing.omega_rad_s)

    blocks = [("AK", AK.ravel()), ("AG", AG.ravel()), ("AGRAV", agrav), ("TB", TB.ravel()),
              ("MTB", MTB.ravel()), ("BPAR", BP.ravel()), ("UNB", UNB.ravel()),
              ("KNOT", np.zeros(3 * n_knots)), ("HOUS", hous), ("GRAV", np.asarray(g, float)),
              ("EVT", np.array([eccentricity_limit])), ("AGA", AGA.ravel())]
    offs = {}
    parts = []
    pos = 0
    for name, arr in blocks:
        offs[name] = pos
        parts.append(arr)
        pos += arr.size
    for b, arr, ns in tables:
        bints[b, 3] = pos
        bints[b, 4] = ns
        parts.append(arr)
        pos += arr.size
    pf = np.concatenate(parts) if parts else np.zeros(1)
    n_state = 2 * ng + 4 * len(ring_b) + len(spin_b)
    pi = np.zeros(P_BEARINGS + BI * nb, dtype=np.int64)
    pi[:10] = (ng, nb, len(ring_b), len(spin_b), len(unb), n_knots, int(housing is not None),
               int(film_options.couette_arc), int(film_options.torque_radius), n_state)
    for k, name in enumerate(("AK", "AG", "AGRAV", "TB", "MTB", "BPAR", "UNB", "KNOT", "HOUS",
                              "GRAV", "EVT", "AGA")):
        pi[10 + k] = offs[name]
    pi[P_BEARINGS:] = bints.ravel()
    return RotorSystem(model, pf, pi, T, n_state, ng, tuple(ring_b), tuple(spin_b),
                       tuple(btypes), modal_cutoff_hz, modal_f,
                       [dict(node=n, magnitude_kg_m=me, phase_rad=ph, name=lab)
                        for n, me, ph, lab in unb], bool(angular_acceleration_term))
