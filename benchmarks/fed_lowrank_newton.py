"""A measured alternative to the banded LU restart of the fed mass-conserving node solves, not
adopted (docs/benchmarks.md, "Low-rank (Woodbury) updates instead of the restart"): the later
steps of each node's semismooth Newton solved with the node's first factor and a rank-k
correction (one substitution per switched column, kept for the node, and a k x k capacitance
solve), refactored with the restart only where more than k_max columns differ. Records every
third Newton solve of the given rows of the seed FRB1 inner film's fed table (96 x 32) and times
both solvers on them, alternated, with the largest relative difference of their solutions::

    python benchmarks/fed_lowrank_newton.py holes 16,28 24
    python benchmarks/fed_lowrank_newton.py holes 16,28 4

Arguments: feed (holes: 4 of 1 mm
groove: 1 mm), table rows, k_max.
"""
import math
import sys
import time

import numpy as np
from numba import njit

from turbodyn.bearings import _reynolds_jfo as rj
from turbodyn.numerics.lu import lu_factor, lu_solve
from turbodyn.bearings._reynolds_band_lu import (band_lu_factor, band_lu_substitute,
                                                 checkpoint_interval, restart_step)

@njit(cache=True, nogil=True)
def substitute_from(W, piv, ext, x, k_first):
    n = x.size
    bw = (W.shape[1] - 1) // 3
    for k in range(k_first, n):
        p = piv[k]
        if p != k:
            t = x[k]
            x[k] = x[p]
            x[p] = t
        xk = x[k]
        if xk != 0.0:
            for i in range(k + 1, min(k + bw, n - 1) + 1):
                x[i] -= W[i, k - i + bw] * xk
    for i in range(n - 1, -1, -1):
        s = x[i]
        for j in range(i + 1, ext[i] + 1):
            s -= W[i, j - i + bw] * x[j]
        x[i] = s / W[i, bw]

@njit(cache=True, nogil=True)
def newton_lowrank(D, E, c, u, tol, max_iter, W, piv, ext, vec, pat, ck, ck_ext, Z, slot, kmax,
                   stats):
    """`jfo_newton_banded` with the later steps of a node solved by the first factor and a
    rank-k correction (Woodbury; at most kmax changed columns, else refactored with the
    restart). stats: factorisations, correction columns, first-factor solves, rows refactored."""
    n = u.size
    r = vec[0]
    du = vec[1]
    bw = (D.shape[1] - 1) // 2
    K = checkpoint_interval(bw)
    n_fact = 0
    nz = 0                      # Z columns in use
    cols = np.empty(kmax, np.int64)
    C = np.empty((kmax, kmax))
    cpiv = np.empty(kmax, dtype=np.int64)
    w = np.empty(kmax)
    S = np.empty(kmax, np.int64)
    for j in range(n):
        slot[j] = -1
    norm = rj._residual(D, E, c, u, r)
    for it in range(max_iter + 1):
        if norm <= tol:
            return it
        if it == max_iter or not math.isfinite(norm):
            break
        for i in range(n):
            r[i] = -r[i]
        done = False
        if n_fact > 0:
            # changed set against the factor's pattern
            k = 0
            over = False
            for j in range(n):
                pj = 1 if u[j] > 0.0 else 0
                if pj != pat[j]:
                    if k == kmax:
                        over = True
                        break
                    S[k] = j
                    k += 1
            if not over:
                ok = True
                for m in range(k):
                    j = S[m]
                    if slot[j] < 0:
                        if nz == kmax:
                            ok = False
                            break
                        z = Z[nz]
                        for i in range(n):
                            z[i] = 0.0
                        # column difference new - old: new pattern = not pat[j]
                        sg = 1.0 if pat[j] == 0 else -1.0   # pat 0 (E) -> new D: D - E
                        lo = max(0, j - bw)
                        hi = min(n - 1, j + bw)
                        for i in range(lo, hi + 1):
                            kk = j - i + bw
                            z[i] = sg * (D[i, kk] - E[i, kk])
                        substitute_from(W, piv, ext, z, max(0, lo - bw))
                        stats[1] += 1
                        slot[j] = nz
                        cols[nz] = j
                        nz += 1
                if ok:
                    # y = J_b^-1 r
                    for i in range(n):
                        du[i] = r[i]
                    substitute_from(W, piv, ext, du, 0)
                    stats[2] += 1
                    if k > 0:
                        for a in range(k):
                            for b in range(k):
                                C[a, b] = Z[slot[S[b]], S[a]]
                            C[a, a] += 1.0
                            w[a] = du[S[a]]
                        if lu_factor(C[:k, :k], cpiv[:k]):
                            lu_solve(C[:k, :k], cpiv[:k], w[:k])
                            for b in range(k):
                                z = Z[slot[S[b]]]
                                wb = w[b]
                                for i in range(n):
                                    du[i] -= z[i] * wb
                            done = True
                    else:
                        done = True
        if not done:
            k0 = restart_step(u, pat, n_fact, bw, K)
            if k0 < n:
                if not band_lu_factor(D, E, u, W, piv, ext, k0, ck, ck_ext, K):
                    return -1
                stats[0] += 1
                stats[3] += n - k0
            n_fact += 1
            for m in range(nz):
                slot[cols[m]] = -1
            nz = 0
            band_lu_substitute(W, piv, ext, r, du)
        for i in range(n):
            u[i] += du[i]
        norm = rj._residual(D, E, c, u, r)
    return -1


def record(feed_kind: str, rows: list[int]) -> list:
    """Every third Newton solve (up to 400) of the given rows of the seed FRB1 inner film's
    fed mass-conserving table (96 x 32): (film operators, E, c, start, tol, max_iter)."""
    from turbodyn.bearings import _reynolds_fed as rf
    from turbodyn.bearings import _reynolds_fed_nodes as fn
    from turbodyn.bearings import reynolds_table as rt
    from turbodyn.model.components import Feed

    R, L = 0.0055, 0.0065
    ld, nt, nz = L / (2 * R), 96, 32
    feed = (Feed("holes", 0.0, None, 4, 1.0e-3, 0.0) if feed_kind == "holes"
            else Feed("groove", 0.0, 1e-3))
    f = rt.nondimensional_feed(feed, R)
    n_theta = rt.N_THETA // 2 + 1
    sig = math.pi * (np.arange(n_theta) - n_theta // 2) / (n_theta - 1)
    sig[n_theta // 2] = 0.0
    s_nodes = rf.s_nodes_cav(rf.N_S_CAV)
    uu = np.linspace(math.log(math.acos(rt.EPS_MAX)), math.log(0.5 * math.pi), rt.N_U)
    rec, count = [], [0]
    newton = fn.FedFoldedJFO._newton

    def counting(self, E, c, u0, tol, mi):
        if count[0] % 3 == 0 and len(rec) < 400:
            rec.append((self, E.copy(), c.copy(), u0.copy(), tol, mi))
        count[0] += 1
        return newton(self, E, c, u0, tol, mi)

    fn.FedFoldedJFO._newton = counting
    try:
        for i in rows:
            eps = math.cos(math.exp(uu[i]))
            cap = 0.5 * math.pi - rt.JFO_Z_MIN * max(eps, rt.JFO_EPS_MIN)
            th = np.clip(rt.jfo_theta_of_sigma(eps, sig), -cap, cap)
            th[n_theta // 2] = 0.0
            rf._fed_row((ld, eps, nt, nz, th, s_nodes, f, "mass_conserving",
                         rf.N_HOLE_AVG_CAV))
    finally:
        fn.FedFoldedJFO._newton = newton
    return rec


def main() -> None:
    feed_kind = sys.argv[1] if len(sys.argv) > 1 else "holes"
    rows = [int(a) for a in (sys.argv[2] if len(sys.argv) > 2 else "16,28").split(",")]
    kmax = int(sys.argv[3]) if len(sys.argv) > 3 else 24
    rec = record(feed_kind, rows)
    print(len(rec), "recorded Newton solves")
    work = {}

    def run_restart():
        t0, steps, outs = time.perf_counter(), 0, []
        for fo, E, c, u0, tol, mi in rec:
            w, u = fo.lu, u0.copy()
            sc = max(float(np.max(np.abs(c))), 1e-300)
            steps += rj.jfo_newton_banded(fo.D, E, c, u, tol * sc, mi, w.W, w.piv, w.ext,
                                          fo.vec, w.pat, w.ck, w.ck_ext)
            outs.append(u)
        return time.perf_counter() - t0, steps, outs

    def run_lowrank():
        t0, steps, outs = time.perf_counter(), 0, []
        stats = np.zeros(4, np.int64)
        for fo, E, c, u0, tol, mi in rec:
            w, u = fo.lu, u0.copy()
            sc = max(float(np.max(np.abs(c))), 1e-300)
            if id(fo) not in work:
                work[id(fo)] = (np.empty((kmax, fo.nh)), np.empty(fo.nh, np.int64))
            Z, slot = work[id(fo)]
            steps += newton_lowrank(fo.D, E, c, u, tol * sc, mi, w.W, w.piv, w.ext, fo.vec,
                                    w.pat, w.ck, w.ck_ext, Z, slot, kmax, stats)
            outs.append(u)
        return time.perf_counter() - t0, steps, outs, stats

    run_restart()
    run_lowrank()
    for _ in range(3):
        a, b = run_restart(), run_lowrank()
        dif = max(float(np.max(np.abs(x - y)) / max(np.max(np.abs(x)), 1e-300))
                  for x, y in zip(a[2], b[2]))
        print(f"restart {a[0] * 1e3:.0f} ms ({a[1]} steps), low-rank {b[0] * 1e3:.0f} ms "
              f"({b[1]} steps): {a[0] / b[0]:.2f}x; factorisations {b[3][0]}, correction "
              f"columns {b[3][1]}, first-factor solves {b[3][2]}; largest relative difference "
              f"{dif:.1e}")


if __name__ == "__main__":
    main()
