"""The mass-conserving film's table and quasi-static direct solver against the transient film
(the fill as a state, `bearings.reynolds_transient.film_transient`) along a recorded seed
run-up (docs/film_model.md section 7.12; docs/benchmarks.md, "The transient film at the states
a run-up visits")::

    python benchmarks/jfo_transient_fold.py [--fed] [--every-ms 0.5] [--window-ms 2] [--step-us 4]

The run-up of `test_jfo_table_force_error_along_a_recorded_runup_trajectory` (seed, all four
films mass-conserving on 64 x 16, 1000 -> 2000 Hz in 20 ms, 5 um unbalance), sampled densely.
At film states every `--every-ms` from 4 ms on, the table's force (`film_model_forces_reference`)
and the quasi-static direct solver's (`solve_reynolds`) are compared, and at the states in the
layer about pure squeeze (|a| < 5 eps |b|, docs 7.11) on its receding side with |z| < 1 (where
the quasi-static film folds), at a few on its approaching side and a few outside it also the
transient film's: from the quasi-static film `--window-ms` before, one implicit Euler step per
sample
(`--step-us`). Prints one line per state (differences relative to the quasi-static
force) and a summary. Takes about ten minutes.
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--every-ms", type=float, default=0.5)
    ap.add_argument("--window-ms", type=float, default=2.0)
    ap.add_argument("--step-us", type=float, default=4.0)
    ap.add_argument("--fed", action="store_true",
                    help="inner films fed through 4 ring holes of 1 mm, outer films by a central "
                         "1 mm housing groove, at the oil's 3 bar (else the classic feed at h_max "
                         "at ambient pressure)")
    ap.add_argument("--controls", type=int, default=6,
                    help="states approaching in the layer, and outside it")
    args = ap.parse_args()

    from turbodyn.bearings.film import FilmGeometry, film_model_forces_reference
    from turbodyn.bearings.reynolds import solve_reynolds
    from turbodyn.bearings.reynolds_transient import film_transient
    from turbodyn.model.io import load_model
    from turbodyn.transient import LinearProfile, run_up
    from turbodyn.units import hz

    mesh = (64, 16)
    ov = []
    for b in ("FRB1", "FRB2"):
        for f in ("inner", "outer"):
            p = f"bearings.{b}.{f}"
            ov += [f'{p}.film_model="reynolds"', f'{p}.cavitation="mass_conserving"',
                   f"{p}.mesh=[{mesh[0]}, {mesh[1]}]"]
            if args.fed and f == "inner":
                ov += [f'{p}.feed="holes"', f"{p}.feed_holes=4", f"{p}.feed_hole_diameter_mm=1.0"]
            elif args.fed:
                ov += [f'{p}.feed="groove"', f"{p}.feed_groove_width_mm=1.0"]
    m = load_model("seed", overrides=ov)
    t0 = time.perf_counter()
    r = run_up(m, LinearProfile(hz(1000.0), hz(2000.0), 0.02), duration_s=0.02, rtol=1e-4,
               unbalance_offset_m=5e-6, sample_rate_hz=1e6 / args.step_us, store_state=True,
               eccentricity_limit=None)
    print(f"run-up: {r.status}, {time.perf_counter() - t0:.1f} s, "
          f"{r.dataset.time_s.size} samples")
    s, ds = r.system, r.dataset
    Y, t = ds.state.values, ds.time_s.values
    q, v = Y[:, s.sl_q], Y[:, s.sl_v]
    omega = 2 * np.pi * ds.speed_hz.values
    zero = np.zeros(omega.size)
    dt = t[1] - t[0]
    every = int(round(args.every_ms * 1e-3 / dt))
    win = int(round(args.window_ms * 1e-3 / dt))
    picks = np.arange(max(win, int(round(4e-3 / dt))), t.size, every)
    rows = []
    for f in s.films.films:
        mo = s.film_motion(f, (q, v), Y, omega, (zero,) * 4)
        g = FilmGeometry(*f.geometry)
        wo = mo[5]
        # the feed: its pressure (a turning ring's inner film: less the centrifugal drop) and
        # angle (holes through a ring turn with it: the ring angle from its speed, 0 at t = 0)
        ring_angle = np.concatenate([[0.0], np.cumsum(0.5 * (wo[1:] + wo[:-1]) * np.diff(t))])
        feed = dict(feed=f.feed,
                    supply_pressure_pa=np.asarray(f.supply_pressure_at(wo)) * np.ones(t.size),
                    feed_angle_rad=(ring_angle
                                    if f.centrifugal_head_kg_m > 0.0 else np.zeros(t.size)))
        fx, fy, _, _ = film_model_forces_reference(f, *(a[picks] for a in mo))
        for j, k in enumerate(picks):
            x, y, vx, vy, wi, wo = (float(a[k]) for a in mo)
            e = math.hypot(x, y)
            eps = e / f.clearance_m
            vr, vt = (x * vx + y * vy) / e, (x * vy - y * vx) / e
            a = eps * (wi + wo) - 2 * vt / f.clearance_m
            b = 2 * vr / f.clearance_m
            rows.append(dict(film=f"{f.bearing}.{f.film}", k=int(k), eps=eps,
                             z=a / (eps * abs(b)) if b else math.inf,
                             receding=b < 0, layer=abs(a) < 5 * eps * abs(b),
                             table=complex(fx[j], fy[j]), mo=mo, g=g, feed=feed))
    for row in rows:
        k, fd = row["k"], row["feed"]
        d = solve_reynolds(*(float(a[k]) for a in row["mo"]), row["g"],
                           cavitation="mass_conserving", mesh=mesh, feed=fd["feed"],
                           supply_pressure_pa=float(fd["supply_pressure_pa"][k]),
                           feed_angle_rad=float(fd["feed_angle_rad"][k]))
        row["qs"] = complex(d.fx_n, d.fy_n)
    def spread(sel, n):
        if not sel:
            return []
        return [sel[i] for i in np.unique(np.linspace(0, len(sel) - 1, n).astype(int))]

    near = [r_ for r_ in rows if r_["layer"] and r_["receding"] and abs(r_["z"]) < 1.0]
    approach = spread([r_ for r_ in rows if r_["layer"] and not r_["receding"]], args.controls)
    others = spread([r_ for r_ in rows if not r_["layer"]], args.controls)
    print(f"{len(rows)} film states, {sum(r_['layer'] for r_ in rows)} in the layer "
          f"|a| < 5 eps |b|, {len(near)} of them receding with |z| < 1; the transient film at "
          f"those, at {len(approach)} approaching ones and {len(others)} outside the layer "
          f"({args.window_ms} ms from the quasi-static film, steps of {args.step_us} us)")
    chosen = near + approach + others
    for row in chosen:
        k = row["k"]
        sl = slice(k - win, k + 1)
        fd = row["feed"]
        tr = film_transient(row["g"], t[sl], *(a[sl] for a in row["mo"]), mesh=mesh,
                            feed=fd["feed"], supply_pressure_pa=fd["supply_pressure_pa"][sl],
                            feed_angle_rad=fd["feed_angle_rad"][sl])
        row["tr"] = complex(tr.force_x_n.values[-1], tr.force_y_n.values[-1])
        row["status"] = tr.attrs["status"]

    def rel(u, w, scale):
        return abs(u - w) / abs(scale)

    print("differences relative to the quasi-static direct solver's force |qs|")
    print("film          t [ms]   eps     z      side       table-qs  table-tr  qs-tr   |tr|/|qs|")
    for row in chosen:
        if "tr" not in row or not np.isfinite(row["tr"]):
            print(f"{row['film']:<12} {1e3 * t[row['k']]:7.2f}  transient: {row.get('status')}")
            continue
        print(f"{row['film']:<12} {1e3 * t[row['k']]:7.2f} {row['eps']:6.3f} {row['z']:+7.2f}  "
              f"{'receding ' if row['receding'] else 'approach.'}  "
              f"{100 * rel(row['table'], row['qs'], row['qs']):7.1f} % "
              f"{100 * rel(row['table'], row['tr'], row['qs']):7.1f} % "
              f"{100 * rel(row['qs'], row['tr'], row['qs']):6.1f} %  "
              f"{abs(row['tr']) / abs(row['qs']):7.3f}")
    for name, sel in (("layer, receding", [r_ for r_ in chosen if r_["layer"] and r_["receding"]]),
                      ("layer, approaching",
                       [r_ for r_ in chosen if r_["layer"] and not r_["receding"]]),
                      ("outside the layer", [r_ for r_ in chosen if not r_["layer"]])):
        sel = [r_ for r_ in sel if "tr" in r_ and np.isfinite(r_["tr"])]
        if sel:
            tq = [rel(r_["table"], r_["qs"], r_["qs"]) for r_ in sel]
            tt = [rel(r_["table"], r_["tr"], r_["qs"]) for r_ in sel]
            qt = [rel(r_["qs"], r_["tr"], r_["qs"]) for r_ in sel]
            print(f"{name}: {len(sel)} states; largest table vs quasi-static "
                  f"{100 * max(tq):.1f} %, "
                  f"table vs transient {100 * max(tt):.1f} %, quasi-static vs transient "
                  f"{100 * max(qt):.1f} % (medians {100 * np.median(tq):.2f} / "
                  f"{100 * np.median(tt):.2f} / {100 * np.median(qt):.2f} %)")


if __name__ == "__main__":
    main()
