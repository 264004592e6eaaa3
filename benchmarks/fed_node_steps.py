"""The node solves of a fed mass-conserving table row (docs/film_model.md sections 7.8, 7.11):
LU steps per row (deterministic: the Newton starts and the layer rule decide them), and the
Newton solves of one row timed with the banded LU restarted from its checkpoints
(`_reynolds_band_lu`, as the tables run) and refactored from scratch at every step, on the
same recorded problems, alternated::

    python benchmarks/fed_node_steps.py [--feed groove|holes] [--rows 16,28] [--mesh 96x32]

The seed's FRB1 inner film (R 5.5 mm, L 6.5 mm), a central 1 mm groove or 4 holes of 1 mm, at
the table's hole positions (`N_HOLE_AVG_CAV`); rows are eccentricity nodes of the table.
"""
from __future__ import annotations

import argparse
import math
import time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--feed", default="holes", choices=("groove", "holes"))
    ap.add_argument("--rows", default="16,28")
    ap.add_argument("--mesh", default="96x32")
    ap.add_argument("--repeats", type=int, default=4)
    args = ap.parse_args()

    import numpy as np
    from numba import njit

    from turbodyn.bearings import _reynolds_fed as rf
    from turbodyn.bearings import _reynolds_fed_nodes as fn
    from turbodyn.bearings import _reynolds_jfo as rj
    from turbodyn.bearings import reynolds_table as rt
    from turbodyn.bearings._reynolds_band_lu import (band_lu_factor, band_lu_substitute,
                                                     checkpoint_interval)
    from turbodyn.model.components import Feed

    R, L = 0.0055, 0.0065
    ld = L / (2 * R)
    nt, nz = (int(v) for v in args.mesh.split("x"))
    feed = (Feed("groove", 0.0, 1.0e-3) if args.feed == "groove"
            else Feed("holes", 0.0, None, 4, 1.0e-3, 0.0))
    f = rt.nondimensional_feed(feed, R)
    n_theta = rt.N_THETA // 2 + 1
    sigma = math.pi * (np.arange(n_theta) - n_theta // 2) / (n_theta - 1)
    sigma[n_theta // 2] = 0.0
    s_nodes = rf.s_nodes_cav(rf.N_S_CAV)
    u = np.linspace(math.log(math.acos(rt.EPS_MAX)), math.log(0.5 * math.pi), rt.N_U)

    counts = {"solves": 0, "steps": 0, "failed": 0}
    recorded = []
    newton = fn.FedFoldedJFO._newton

    def counting(self, E, c, uu, tol, max_iter):
        if len(recorded) < 200 and counts["solves"] % 5 == 0:
            recorded.append((self, E.copy(), c.copy(), uu.copy(), tol, max_iter))
        it = newton(self, E, c, uu, tol, max_iter)
        counts["solves"] += 1
        if it >= 0:
            counts["steps"] += it
        else:
            counts["failed"] += 1
        return it

    fn.FedFoldedJFO._newton = counting
    print(f"{args.feed}, mesh {nt} x {nz}"
          + ("" if args.feed == "groove" else f", {rf.N_HOLE_AVG_CAV} hole positions"))
    for i in (int(v) for v in args.rows.split(",")):
        eps = math.cos(math.exp(u[i]))
        cap = 0.5 * math.pi - rt.JFO_Z_MIN * max(eps, rt.JFO_EPS_MIN)
        th = np.clip(rt.jfo_theta_of_sigma(eps, sigma), -cap, cap)
        th[n_theta // 2] = 0.0
        before = dict(counts)
        t0 = time.perf_counter()
        rf._fed_row((ld, eps, nt, nz, th, s_nodes, f, "mass_conserving", rf.N_HOLE_AVG_CAV))
        d = {k: counts[k] - before[k] for k in counts}
        print(f"  row {i} (eps {eps:.3f}): {d['solves']} Newton solves, {d['steps']} LU steps "
              f"({d['steps'] / max(d['solves'], 1):.2f} per solve; {d['failed']} did not converge "
              f"and fell back), {time.perf_counter() - t0:.2f} s")
    print(f"  all rows: {counts['steps']} LU steps")
    fn.FedFoldedJFO._newton = newton

    @njit(cache=False, nogil=True)
    def newton_from_scratch(D, E, c, uu, tol, max_iter, W, piv, ext, vec, pat, ck, ck_ext):
        n = uu.size
        r, du = vec[0], vec[1]
        K = checkpoint_interval((D.shape[1] - 1) // 2)
        norm = rj._residual(D, E, c, uu, r)
        for it in range(max_iter + 1):
            if norm <= tol:
                return it
            if it == max_iter or not math.isfinite(norm):
                break
            for k in range(n):
                r[k] = -r[k]
            if not band_lu_factor(D, E, uu, W, piv, ext, 0, ck, ck_ext, K):
                return -1
            band_lu_substitute(W, piv, ext, r, du)
            for k in range(n):
                uu[k] += du[k]
            norm = rj._residual(D, E, c, uu, r)
        return -1

    def run(fun):
        t0, steps = time.perf_counter(), 0
        for fo, E, c, u0, tol, max_iter in recorded:
            w, uu = fo.lu, u0.copy()
            scale = max(float(np.max(np.abs(c))), 1e-300)
            steps += fun(fo.D, E, c, uu, tol * scale, max_iter, w.W, w.piv, w.ext, fo.vec,
                         w.pat, w.ck, w.ck_ext)
        return time.perf_counter() - t0, steps

    run(newton_from_scratch)
    run(rj.jfo_newton_banded)
    print(f"  {len(recorded)} recorded Newton solves:")
    for _ in range(args.repeats):
        a, b = run(newton_from_scratch), run(rj.jfo_newton_banded)
        print(f"    from scratch {a[0] * 1e3:6.0f} ms, restarted {b[0] * 1e3:6.0f} ms "
              f"({a[1]} and {b[1]} steps): {a[0] / b[0]:.2f}x")


if __name__ == "__main__":
    main()
