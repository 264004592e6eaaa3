"""The node data of the mass-conserving (JFO) film's table with its band about pure squeeze
optionally regularised, and their numpy evaluation (docs/film_model.md section 7.11, "What
the run-up pays for it, and a regularisation that is not the default").

`jfo_node_data(table, z_reg)`: value, d/du, d/dsigma and d2/(du dsigma) of every output at
every node of a half table (`reynolds_table.ReynoldsTable` with `half`), the packed data of the
compiled bicubic Hermite patches (`_reynolds_patches`); `_hermite_values`: those patches in
numpy (the twin's evaluation); `_spline_data`: the tensor cubic spline's node data of any
table (not-a-knot in u; periodic in theta, or not-a-knot on the half table's [-pi/2, pi/2]).
Without regularisation (`JFO_Z_REG` = 0, the default) the node data are the tensor spline's.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicSpline

from ._reynolds_grid import JFO_EPS_MIN, JFO_KAPPA, JFO_Z_MIN, jfo_sigma, jfo_theta_of_sigma

#: half-width of the optionally regularised band about pure squeeze of a mass-conserving
#: table, in z = a / (eps |b|) (`jfo_node_data`; docs/film_model.md section 7.11, "The layer
#: about pure squeeze, and a fold"). 0 (the default): the quasi-static film everywhere. A
#: band of 3 cuts the seed run-up's steps by 18 % but changes the force inside it by 20-130 %
#: (pure squeeze included), so it is not the model's default.
JFO_Z_REG = 0.0


def _spline_data(t, outs: np.ndarray) -> np.ndarray:
    """Node value and derivatives (N_U, N_THETA, TB_NOUT, TB_NVAL) of the tensor cubic spline
    through the node values `outs` (N_U, N_THETA, TB_NOUT): not-a-knot in u; in theta
    periodic, or not-a-knot on the half table's [-pi/2, pi/2]."""
    th = np.append(t.theta, 2.0 * math.pi)

    def d_theta(v):
        if t.half:
            return CubicSpline(t.theta, v, axis=1)(t.theta, 1)
        return CubicSpline(th, np.concatenate([v, v[:, :1]], axis=1), axis=1,
                           bc_type="periodic")(t.theta, 1)

    def d_u(v):
        return CubicSpline(t.u, v, axis=0)(t.u, 1)

    f_t = d_theta(outs)
    return np.stack([outs, d_u(outs), f_t, d_u(f_t)], axis=-1)


def _jfo_row_directions(t, i: int):
    """Row i of a mass-conserving table: eps, eps for the direction map (>= JFO_EPS_MIN), the
    node directions as built (the pure-squeeze ends at their limit) and exact."""
    chi = math.exp(t.u[i])
    eps = 0.0 if i == t.u.size - 1 else math.cos(chi)
    ee = max(eps, JFO_EPS_MIN)
    exact = jfo_theta_of_sigma(eps, t.theta)
    exact[t.theta.size // 2] = 0.0
    exact[0], exact[-1] = -0.5 * math.pi, 0.5 * math.pi
    cap = 0.5 * math.pi - JFO_Z_MIN * ee
    built = np.clip(exact, -cap, cap)
    return eps, ee, built, exact


def _jfo_bridge(t, outs: np.ndarray, z_reg: float):
    """The node values of a mass-conserving table with its band |z| < z_reg about pure
    squeeze (z = a / (eps |b|) = cot|theta| / eps) replaced, on each side (theta > 0:
    receding, b < 0; theta < 0: approaching), by the C1 continuation of the film outside it:
    in the frame of the line of centres (Phi = e^{-i theta} Psi, force per |d|) the radial
    part and the Couette integrals even in z, the tangential part odd (the mirror symmetry
    about pure squeeze, section 7.11), each the lowest polynomial with the value and slope
    in z of the spline through the nodes outside the band at its edge. Returns (values,
    mask of the replaced nodes)."""
    nu, nth = outs.shape[:2]
    new = outs.copy()
    mask = np.zeros((nu, nth), dtype=bool)
    if z_reg <= 0.0:
        return new, mask
    for i in range(nu):
        eps, ee, built, exact = _jfo_row_directions(t, i)
        phi = np.exp(-1j * built) * (outs[i, :, 0] + 1j * outs[i, :, 1])   # k^M Phi
        rows = np.stack([phi.real, phi.imag, outs[i, :, 2], outs[i, :, 3]])
        with np.errstate(divide="ignore"):
            z = np.abs(1.0 / (ee * np.tan(exact)))
        band = {side: (side * exact > 0.0) & (z < z_reg) for side in (1, -1)}
        outer = ~(band[1] | band[-1])
        if outer.sum() < 4:
            raise ValueError(f"z_reg = {z_reg}: the band about pure squeeze leaves fewer than "
                             f"4 direction nodes outside it at eps = {eps:.3g}")
        lam = JFO_KAPPA * ee
        phi_new = rows.copy()
        for side in (1, -1):
            inside = band[side]
            if not inside.any():
                continue
            th_r = side * math.atan(1.0 / (ee * z_reg))
            sg_r = float(jfo_sigma(eps, th_r))
            c, s_ = math.cos(th_r), math.sin(th_r)
            dsg_dth = 0.5 * (1.0 + lam / (c * c + lam * lam * s_ * s_))
            dth_dz = -side * ee / (1.0 + (ee * z_reg) ** 2)
            cs = CubicSpline(t.theta[outer], rows[:, outer], axis=1)
            v_r = cs(sg_r)
            dv_r = cs(sg_r, 1) * dsg_dth * dth_dz
            zi = z[inside]
            for q, odd in enumerate((False, True, False, False)):
                if odd:
                    c3 = (dv_r[q] * z_reg - v_r[q]) / (2.0 * z_reg ** 3)
                    c1 = (3.0 * v_r[q] - dv_r[q] * z_reg) / (2.0 * z_reg)
                    phi_new[q, inside] = c1 * zi + c3 * zi ** 3
                else:
                    phi_new[q, inside] = v_r[q] + dv_r[q] * (zi * zi - z_reg ** 2) / (2.0 * z_reg)
            mask[i] |= inside
        gi = np.exp(1j * exact) * (phi_new[0] + 1j * phi_new[1])
        m = mask[i]
        new[i, m, 0], new[i, m, 1] = gi.real[m], gi.imag[m]
        new[i, m, 2], new[i, m, 3] = phi_new[2, m], phi_new[3, m]
        for j in (0, nth - 1):       # pure squeeze: on the mirror line (Re Psi = 0 there)
            if m[j]:
                new[i, j, 0] = 0.0
    return new, mask


def jfo_node_data(t, z_reg: float | None = None) -> np.ndarray:
    """Node data (as `_node_data`) of a mass-conserving table with its band about pure
    squeeze regularised (`_jfo_bridge`, half-width `z_reg`, default `JFO_Z_REG`): at the
    nodes outside the band the quasi-static table's own values and spline derivatives (the
    Hermite patches whose corners all lie outside are those of the quasi-static table), at
    the nodes inside the bridged values with the derivatives of the spline through them;
    at the pure-squeeze ends the derivatives the mirror symmetry asks for (Im Psi, J and
    J_fill stationary in theta), so the film is C1 across pure squeeze."""
    z_reg = JFO_Z_REG if z_reg is None else float(z_reg)
    cache = getattr(t, "_jfo_data", None)
    if cache is not None and cache[0] == z_reg:
        return cache[1]
    outs = np.stack([t.g.real, t.g.imag, t.kj, t.kjf], axis=-1)
    data = _spline_data(t, outs)
    new, mask = _jfo_bridge(t, outs, z_reg)
    if mask.any():
        reg = _spline_data(t, new)
        for j in (0, t.theta.size - 1):
            reg[:, j, 1:, 2:] = np.where(mask[:, j, None, None], 0.0, reg[:, j, 1:, 2:])
        data = np.where(mask[:, :, None, None], reg, data)
    object.__setattr__(t, "_jfo_data", (z_reg, data))
    return data


def _hermite_values(t, data: np.ndarray, u, sigma):
    """The four outputs at (u, sigma) of a half table's bicubic Hermite patches with the node
    data `data` (N_U, N_THETA, TB_NOUT, TB_NVAL), as the compiled `_table_patch_at` evaluates
    them (numpy, broadcasting over the points); below the first u node linear in u."""
    nu, nth = data.shape[:2]
    u0 = t.u[0]
    u = np.asarray(u, dtype=float)
    u = np.where(np.isfinite(u), u, u0)          # eps >= 1: the caller makes these NaN
    sigma = np.asarray(sigma, dtype=float)
    sigma = np.where(np.isfinite(sigma), sigma, 0.0)
    du = (t.u[-1] - t.u[0]) / (nu - 1)
    dth = math.pi / (nth - 1)
    extra = np.minimum(u - u0, 0.0)
    su = (np.maximum(u, u0) - u0) / du
    i = np.minimum(su.astype(np.int64), nu - 2)
    s = su - i
    tt = (sigma + 0.5 * math.pi) / dth
    fj = np.clip(np.floor(tt), 0.0, nth - 2.0)
    tq = tt - fj
    j = fj.astype(np.int64)
    hs = ((2.0 * s - 3.0) * s * s + 1.0, (3.0 - 2.0 * s) * s * s, ((s - 2.0) * s + 1.0) * s,
          (s - 1.0) * s * s)
    dhs = (6.0 * s * (s - 1.0), -6.0 * s * (s - 1.0), (3.0 * s - 4.0) * s + 1.0,
           (3.0 * s - 2.0) * s)
    ht = ((2.0 * tq - 3.0) * tq * tq + 1.0, (3.0 - 2.0 * tq) * tq * tq,
          ((tq - 2.0) * tq + 1.0) * tq, (tq - 1.0) * tq * tq)
    out = []
    for q in range(data.shape[2]):
        v = 0.0
        vs = 0.0
        for a in range(2):
            for b in range(2):
                c = data[i + a, j + b, q]                      # (npts, TB_NVAL)
                f, fu, ft, fut = c[..., 0], c[..., 1] * du, c[..., 2] * dth, c[..., 3] * du * dth
                v = v + f * hs[a] * ht[b] + fu * hs[2 + a] * ht[b] + ft * hs[a] * ht[2 + b] \
                    + fut * hs[2 + a] * ht[2 + b]
                vs = vs + f * dhs[a] * ht[b] + fu * dhs[2 + a] * ht[b] \
                    + ft * dhs[a] * ht[2 + b] + fut * dhs[2 + a] * ht[2 + b]
        out.append(v + vs / du * extra)
    return out
