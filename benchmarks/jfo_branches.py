"""The two quasi-static branches of the mass-conserving (JFO) film near pure receding squeeze
(docs/film_model.md section 7.11, "The layer about pure squeeze, and a fold"; docs/benchmarks.md,
"Which branch near pure receding squeeze")::

    python benchmarks/jfo_branches.py [--mesh 64x16] [--eps 0.02,0.134,0.5,0.95] [--ld 0.59]

Per eccentricity, on the receding side (b < 0) at z = a / (eps |b|) from 2 down to 0 (pure
squeeze): the film the model takes (Newton from the Swift-Stieber film at every z, as the direct
solver and the tables do) and the film reached by continuation in z from z = 2 (each z started
from the previous one's solution: what a film whose Couette part falls slowly would follow).
Prints the z where the two first differ by more than 1 % (the fold of the Swift-Stieber-started
branch), the jump of the force there, and both forces at pure squeeze, with the ratio of their
radial parts. Unfed film (fed at h_max at ambient pressure), unit drive, R = C = mu = 1; the
force is Psi of the table (line-of-centres frame: real part radial). About 10 s per eccentricity
on 64 x 16.
"""
from __future__ import annotations

import argparse

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", default="64x16")
    ap.add_argument("--eps", default="0.02,0.134,0.5,0.95")
    ap.add_argument("--ld", type=float, default=0.59)
    args = ap.parse_args()
    from turbodyn.bearings._reynolds_jfo import receding_branches

    nt, nz = (int(v) for v in args.mesh.split("x"))
    zs = np.concatenate([np.linspace(2.0, 0.5, 16), np.linspace(0.49, 0.0, 50)])
    print(f"L/D {args.ld}, mesh {nt} x {nz}; receding squeeze, z = a / (eps |b|) from 2 to 0")
    for eps in (float(e) for e in args.eps.split(",")):
        ss, cont = receding_branches(args.ld, eps, nt, nz, zs)
        d = np.abs(ss - cont) / np.abs(cont)
        k = int(np.argmax(d > 0.01)) if (d > 0.01).any() else None
        if k is None:
            fold = "the two agree to 1 % down to pure squeeze"
        else:
            jump = abs(ss[k] - ss[k - 1]) / abs(ss[k - 1]) if k > 0 else float("nan")
            fold = (f"Swift-Stieber-started branch leaves the continued one at z = {zs[k]:.2f} "
                    f"(force jumps by {100 * jump:.0f} % between z = {zs[k - 1]:.2f} and "
                    f"{zs[k]:.2f})")
        print(f"eps {eps:.3f}: {fold}; at pure squeeze Swift-Stieber-started "
              f"{ss[-1].real:+.4f}{ss[-1].imag:+.4f}i, continued {cont[-1].real:+.4f}"
              f"{cont[-1].imag:+.4f}i (radial ratio {cont[-1].real / ss[-1].real:.4f}); "
              f"largest change of the continued film between neighbouring z: "
              f"{100 * np.max(np.abs(np.diff(cont))) / np.max(np.abs(cont)):.2f} %", flush=True)


if __name__ == "__main__":
    main()
