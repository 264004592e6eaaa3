"""Peer comparison of turbodyn's linear rotor model with ROSS (ross-rotordynamics 2.3).

Run in the ROSS environment (see docs/ross_comparison.md):

    .venv-ross/bin/python benchmarks/ross_peer.py            # table on stdout
    .venv-ross/bin/python benchmarks/ross_peer.py --markdown # the tables of docs/ross_comparison.md

What is compared, for each case of `peer_models.CASES` and each speed:

1. the matrices: ROSS `Rotor.M()`, `K(w)`, `C(w)`, `G()` restricted to the lateral DOFs
   (x, y, alpha, beta) against turbodyn `assemble_rotor` / `linear_system`;
2. the damped natural frequencies wd [rad/s] and logarithmic decrements of every lateral mode:
   ROSS `run_modal(speed, sparse=False)` (axial and torsional modes filtered out by their
   eigenvectors) against turbodyn's `analysis.modal.modes` (when present) and against a plain
   state-space eigen-solution of `linear_system` (always);
3. the steady unbalance response: ROSS `run_unbalance_response` against turbodyn
   `analysis.unbalance.unbalance_response`, complex x and y amplitudes at every node.

ROSS has 6 DOF per node (x, y, z, alpha, beta, theta); the axial (z) and torsional (theta) DOFs
are uncoupled from the lateral ones in both libraries' linear shaft elements, so a mode is
lateral when its eigenvector has (to round-off) no z/theta component. ROSS's default shear
coefficient is Cowper's (`ShaftElement(shear_method_calc="cowper")`), the same formula as
turbodyn's `fe.timoshenko.cowper_shear_coefficient`; both models use it and the script checks
that the two kappa values agree.
"""
from __future__ import annotations

import argparse
import logging
import os
import sys
import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer_models

from turbodyn.analysis.linear_system import linear_system
from turbodyn.fe.assemble import assemble_rotor, element_sections

RPM = np.pi / 30.0
SPEEDS_RPM = {
    "seed": (0.0, 50_000.0, 100_000.0, 200_000.0),
    "ross_example": (0.0, 4_000.0, 10_000.0),
    "ross_example_cc": (0.0, 4_000.0, 10_000.0),
}
TOLERANCE = 1e-6
LATERAL_LOCAL = (0, 1, 3, 4)  # ROSS local DOFs x, y, alpha, beta (z = 2, theta = 5)
# log decs are compared relative to max(|log dec|, LOGDEC_FLOOR): an undamped mode (the plain
# rotor_example has no damping) has a log dec of round-off size (~1e-12), meaningless relatively
LOGDEC_FLOOR = 1e-3

log = logging.getLogger(__name__)


def quiet_import_ross():
    """Import ross without the REFPROP / ccp chatter its import writes to stdout and stderr.

    Part of it is written by a C library straight to file descriptors 1 and 2, so those are
    redirected (to /dev/null) for the duration of the import.
    """
    if "ross" in sys.modules:
        return sys.modules["ross"]
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import ross  # noqa: F401
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)
    return sys.modules["ross"]


def ross_lateral_dofs(rotor) -> np.ndarray:
    nd = rotor.number_dof
    assert nd == 6, f"expected 6 DOF per node in ROSS, got {nd}"
    return np.array([nd * n + d for n in range(rotor.ndof // nd) for d in LATERAL_LOCAL])


@dataclass
class Modes:
    wd: np.ndarray       # damped natural frequencies [rad/s], ascending
    log_dec: np.ndarray  # logarithmic decrements


def ross_modes(rotor, speed_rad_s: float) -> Modes:
    """Lateral, under-damped modes of a ROSS rotor (ROSS's own wd and log_dec)."""
    n_all = 2 * rotor.ndof
    modal = rotor.run_modal(speed=speed_rad_s, num_modes=2 * n_all, sparse=False)
    lat = ross_lateral_dofs(rotor)
    other = np.setdiff1d(np.arange(rotor.ndof), lat)
    disp = modal.evectors[: rotor.ndof]
    keep = []
    for i in range(disp.shape[1]):
        v = disp[:, i]
        frac_other = np.linalg.norm(v[other]) / np.linalg.norm(v)
        if modal.wd[i] > 0 and frac_other < 1e-6:
            keep.append(i)
    keep = np.asarray(keep)
    order = np.argsort(modal.wd[keep])
    return Modes(np.asarray(modal.wd)[keep][order], np.asarray(modal.log_dec)[keep][order])


def statespace_modes(model, speed_rad_s: float) -> Modes:
    """Plain eigen-solution of turbodyn's `linear_system` (independent of analysis.modal)."""
    ls = linear_system(model, speed_rad_s)
    n = ls.M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(ls.M, ls.K), -np.linalg.solve(ls.M, ls.C)]])
    lam = sla.eigvals(A)
    lam = lam[lam.imag > 0]
    lam = lam[np.argsort(lam.imag)]
    return Modes(lam.imag, -2.0 * np.pi * lam.real / lam.imag)


def turbodyn_modes(model, speed_rad_s: float) -> Modes | None:
    """turbodyn.analysis.modal.modes, reduced to its under-damped modes; None if absent."""
    try:
        from turbodyn.analysis.modal import modes
    except ImportError:
        return None
    ds = modes(model, speed_rad_s)
    wd, ld = _dataset_wd_logdec(ds)
    keep = wd > 0
    order = np.argsort(wd[keep])
    return Modes(wd[keep][order], ld[keep][order])


def _dataset_wd_logdec(ds) -> tuple[np.ndarray, np.ndarray]:
    """(wd [rad/s], log dec) of a modes() dataset (docs/datasets.md names)."""
    wd = np.asarray(ds["eigenvalue_imag_rad_s"].values, dtype=float)
    return wd, np.asarray(ds["log_decrement"].values, dtype=float)


def rel_diff(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a - b) / np.abs(b)


def logdec_diff(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|a - b| / max(|b|, LOGDEC_FLOOR): relative for damped modes, absolute/1e-3 else."""
    scale = np.maximum(np.abs(b), LOGDEC_FLOOR)
    return np.abs(a - b) / scale


def matrix_diffs(model, rotor, speed_rad_s: float) -> dict[str, float]:
    lat = ross_lateral_dofs(rotor)
    ix = np.ix_(lat, lat)
    rm = assemble_rotor(model)
    ls = linear_system(model, speed_rad_s)
    pairs = {
        "M": (rotor.M(speed_rad_s)[ix], rm.M),
        "K": (rotor.K(speed_rad_s)[ix], ls.K),
        "G": (rotor.G()[ix], rm.G),
        "C": (rotor.C(speed_rad_s)[ix], ls.C - speed_rad_s * rm.G),
    }
    out = {}
    for k, (r, t) in pairs.items():
        scale = np.abs(r).max()
        out[k] = float(np.abs(r - t).max() / scale) if scale > 0 else float(np.abs(t).max())
    return out


def shear_coefficients(model, rotor) -> tuple[float, float]:
    k_ross = np.array([sh.kappa for sh in rotor.shaft_elements])
    k_td = np.array([s.shear_coefficient for s in element_sections(model)])
    return float(k_ross[0]), float(np.abs(k_ross - k_td).max())


@dataclass
class CaseResult:
    case: str
    speed_rpm: float
    ross: Modes
    statespace: Modes
    modal: Modes | None
    matrices: dict[str, float]

    def diffs(self, which: str) -> tuple[float, float]:
        t = self.statespace if which == "statespace" else self.modal
        if t is None:
            return float("nan"), float("nan")
        n = len(self.ross.wd)
        if len(t.wd) != n:
            return float("inf"), float("inf")
        return (float(rel_diff(t.wd, self.ross.wd).max()),
                float(logdec_diff(t.log_dec, self.ross.log_dec).max()))


def compare_case(case: str, speeds_rpm=None) -> tuple[list[CaseResult], tuple[float, float]]:
    quiet_import_ross()
    build_td, build_ross = peer_models.CASES[case]
    model, rotor = build_td(), build_ross()
    out = []
    for rpm in (speeds_rpm or SPEEDS_RPM[case]):
        w = rpm * RPM
        out.append(CaseResult(case, rpm, ross_modes(rotor, w), statespace_modes(model, w),
                              turbodyn_modes(model, w), matrix_diffs(model, rotor, w)))
    return out, shear_coefficients(model, rotor)


def compare_all() -> dict[str, tuple[list[CaseResult], tuple[float, float]]]:
    return {case: compare_case(case) for case in peer_models.CASES}


UNBALANCE_SPEEDS_RPM = {
    "seed": np.linspace(0.0, 200_000.0, 41),
    "ross_example": np.linspace(0.0, 10_000.0, 41),
    "ross_example_cc": np.linspace(0.0, 10_000.0, 41),
}


def _example_unbalances():
    from turbodyn.model.components import Unbalance

    return (Unbalance("u0", "disk0", 1e-4, 0.0), Unbalance("u1", "disk1", 2e-4, np.pi / 3))


def unbalance_diffs(case: str, speeds_rpm=None) -> dict:
    """turbodyn `unbalance_response` against ROSS `run_unbalance_response`.

    Both use F_x = m e Omega^2 e^{i delta}, F_y = -i F_x and x(t) = Re(X e^{i Omega t}), so the
    complex amplitudes compare directly. Difference at each speed: max over the nodes' x, y of
    |X_turbodyn - X_ROSS| / max |X_ROSS| (norm-wise relative; speed 0 skipped).
    Unbalances: the seed's own (5 um on both disks); the examples get 1e-4 kg m at 0 deg on
    disk0 and 2e-4 kg m at 60 deg on disk1.
    """
    from turbodyn.analysis.unbalance import unbalance_response

    quiet_import_ross()
    build_td, build_ross = peer_models.CASES[case]
    model, rotor = build_td(), build_ross()
    unb = model.unbalances if model.unbalances else _example_unbalances()
    w = np.asarray(UNBALANCE_SPEEDS_RPM[case] if speeds_rpm is None else speeds_rpm) * RPM
    ds = unbalance_response(model, w, unbalances=unb)
    q_td = np.asarray(ds["response"].values)  # (speed, node, direction)
    nodes = [model.disk(u.disk).node - 1 for u in unb]
    with warnings.catch_warnings():  # ROSS at 0 rad/s: singular (free axial and torsion DOFs)
        warnings.simplefilter("ignore")
        resp = rotor.run_unbalance_response(nodes, [u.magnitude_kg_m for u in unb],
                                            [u.phase_rad for u in unb], w)
    fr = np.asarray(resp.forced_resp)  # (ndof, speed)
    nd = rotor.number_dof
    q_r = np.stack([fr[0::nd][: model.n_nodes].T, fr[1::nd][: model.n_nodes].T], axis=-1)
    moving = w > 0
    num = np.abs(q_td - q_r)[moving].reshape(moving.sum(), -1).max(axis=1)
    den = np.abs(q_r)[moving].reshape(moving.sum(), -1).max(axis=1)
    rel = num / den
    return {"max_rel": float(rel.max()), "n_speeds": int(moving.sum()),
            "max_amplitude_m": float(den.max())}


def versions() -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    out = {"python": sys.version.split()[0]}
    for p in ("ross-rotordynamics", "turbodyn", "numpy", "scipy", "numba", "xarray", "plotly",
              "pandas"):
        try:
            out[p] = version(p)
        except PackageNotFoundError:  # pragma: no cover
            out[p] = "absent"
    return out


# --------------------------------------------------------------------------------------------
def _fmt_row(cells) -> str:
    return "| " + " | ".join(cells) + " |"


def markdown(results, n_modes_shown: int = 8) -> str:
    lines = []
    for case, (rows, (kappa, dk)) in results.items():
        lines.append(f"### {case}\n")
        lines.append(f"Shear coefficient (Cowper, both libraries): kappa = {kappa:.12f}; "
                     f"max |kappa_ROSS - kappa_turbodyn| = {dk:.1e}.\n")
        lines.append(_fmt_row(["rpm", "matrices max rel diff (M, K, C, G)", "modes",
                               "wd max rel diff (modes())", "log dec max rel diff (modes())",
                               "wd max rel diff (state space)",
                               "log dec max rel diff (state space)"]))
        lines.append(_fmt_row(["---"] * 7))
        for r in rows:
            md = max(r.matrices.values())
            wm, lm = r.diffs("modal")
            ws, lsd = r.diffs("statespace")
            lines.append(_fmt_row([f"{r.speed_rpm:,.0f}", f"{md:.1e}", str(len(r.ross.wd)),
                                   f"{wm:.1e}", f"{lm:.1e}", f"{ws:.1e}", f"{lsd:.1e}"]))
        lines.append("")
        lines.append("Damped natural frequencies wd [rad/s] and log decrements, "
                     f"lowest {n_modes_shown} lateral modes (ROSS / turbodyn modes()):\n")
        lines.append(_fmt_row(["rpm", "mode", "wd ROSS", "wd turbodyn", "log dec ROSS",
                               "log dec turbodyn"]))
        lines.append(_fmt_row(["---"] * 6))
        for r in rows:
            t = r.modal if r.modal is not None else r.statespace
            for i in range(min(n_modes_shown, len(r.ross.wd))):
                lines.append(_fmt_row([f"{r.speed_rpm:,.0f}", str(i + 1),
                                       f"{r.ross.wd[i]:.9g}", f"{t.wd[i]:.9g}",
                                       f"{r.ross.log_dec[i]:.9g}", f"{t.log_dec[i]:.9g}"]))
        lines.append("")
    return "\n".join(lines)


def markdown_unbalance(ub: dict) -> str:
    lines = ["### Unbalance response\n",
             _fmt_row(["case", "speeds (0 excluded)", "range [rpm]", "largest amplitude ROSS [m]",
                       "max rel diff (complex x, y at all nodes)"]),
             _fmt_row(["---"] * 5)]
    for c, d in ub.items():
        r = UNBALANCE_SPEEDS_RPM[c]
        lines.append(_fmt_row([c, str(d["n_speeds"]), f"{r[0]:,.0f}..{r[-1]:,.0f}",
                               f"{d['max_amplitude_m']:.3e}", f"{d['max_rel']:.1e}"]))
    return "\n".join(lines) + "\n"


def summary(results) -> dict[str, float]:
    out = {}
    for which in ("modal", "statespace"):
        w = l = 0.0
        for rows, _ in results.values():
            for r in rows:
                a, b = r.diffs(which)
                w, l = max(w, a), max(l, b)
        out[f"{which}_wd"] = w
        out[f"{which}_log_dec"] = l
    out["matrices"] = max(max(r.matrices.values()) for rows, _ in results.values() for r in rows)
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--markdown", action="store_true", help="print Markdown tables")
    args = p.parse_args(argv)
    results = compare_all()
    if args.markdown:
        print(markdown(results))
    else:
        for case, (rows, (kappa, dk)) in results.items():
            print(f"{case}: kappa = {kappa:.12f} (|dkappa| {dk:.1e})")
            for r in rows:
                print(f"  {r.speed_rpm:>9,.0f} rpm  modes {len(r.ross.wd):2d}  matrices "
                      f"{max(r.matrices.values()):.1e}  modes(): wd {r.diffs('modal')[0]:.1e} "
                      f"logdec {r.diffs('modal')[1]:.1e}  state space: wd "
                      f"{r.diffs('statespace')[0]:.1e} logdec {r.diffs('statespace')[1]:.1e}")
    s = summary(results)
    try:
        ub = {c: unbalance_diffs(c) for c in peer_models.CASES}
    except ImportError:
        ub = {}
    if args.markdown and ub:
        print(markdown_unbalance(ub))
    for c, d in ub.items():
        if not args.markdown:
            print(f"unbalance response {c}: max rel diff {d['max_rel']:.1e} over "
                  f"{d['n_speeds']} speeds")
        s[f"unbalance_{c}"] = d["max_rel"]
    print("\nmax over all cases/speeds:", {k: f"{v:.2e}" for k, v in s.items()})
    print("versions:", versions())
    ok = all(v <= TOLERANCE for k, v in s.items() if not np.isnan(v))
    print("PASS" if ok else "FAIL", f"(tolerance {TOLERANCE:g})")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
