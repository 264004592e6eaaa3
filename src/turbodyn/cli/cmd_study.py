"""`turbodyn study seed --out DIR [--speeds-rpm START:STOP:COUNT] [--quick] [--set ...]`.

The seed study (`turbodyn.report.seed_study`): the dissertation's four oil-viscosity cases on
the seed turbocharger, one folder of figures, CSV tables and NetCDF datasets per case, and the
summary page ``DIR/summary.md`` comparing the cases and our natural frequencies with the
dissertation's Tables 4-1..4-4.
"""
from __future__ import annotations

import argparse
import sys

from ..errors import AnalysisInputError
from .common import (add_strict_argument, emit_json, make_output_folder, parse_speeds_rpm,
                     report_model_warnings)

STUDIES = ("seed",)


def register(subparsers) -> None:
    """Add the ``study`` subcommand to `subparsers` (of ``argparse``)."""
    p = subparsers.add_parser(
        "study", help="run a built-in study (seed: the dissertation's viscosity study)",
        description="Run the seed study: the four oil-viscosity cases of the dissertation "
                    "(FRB1 / FRB2 6.4/4.9, 6.4/6.4, 4.9/6.4, 4.9/4.9 mPa s) on the seed "
                    "turbocharger; per case the static equilibrium, Campbell diagram, modes, "
                    "unbalance response (figures, CSV, NetCDF), and DIR/summary.md comparing "
                    "the cases and the dissertation's Tables 4-1..4-4.")
    p.add_argument("study", choices=STUDIES, help="the study to run")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created)")
    p.add_argument("--speeds-rpm", dest="speeds_rpm", metavar="START:STOP:COUNT",
                   help="rotor speed grid [rpm] (default 1000:200000:200; with --quick "
                        "4000:200000:15)")
    p.add_argument("--detail-speeds-rpm", dest="detail_speeds_rpm", metavar="A,B,C",
                   help="speeds of the mode shape and orbit figures [rpm] (default "
                        "30000,100000,160000; with --quick 100000)")
    p.add_argument("--quick", action="store_true",
                   help="a coarse speed grid, one detail speed, four modes per mode figure "
                        "(for tests)")
    p.add_argument("--model", default="seed",
                   help="the model the cases start from (default: the built-in 'seed')")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                   help="override a model field in every case (repeatable); the cases set the "
                        "film viscosities themselves")
    add_strict_argument(p)
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="worker processes for the cases (default: min(4, CPUs))")
    p.add_argument("--json", action="store_true",
                   help="print a JSON digest (files, best-matching speeds) instead of text")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the study and print where the summary is."""
    from ..model.io import load_model
    from ..report.seed_study import run_seed_study

    speeds = parse_speeds_rpm(args.speeds_rpm) if args.speeds_rpm else None
    if speeds is not None and (speeds.size < 2 or speeds.min() <= 0):
        raise AnalysisInputError(f"--speeds-rpm: the study needs at least 2 speeds, all > 0 rpm "
                                 f"(got {args.speeds_rpm!r})")
    detail = None
    if args.detail_speeds_rpm:
        detail = tuple(parse_speeds_rpm(args.detail_speeds_rpm, "--detail-speeds-rpm"))
        if min(detail) <= 0:
            raise AnalysisInputError(f"--detail-speeds-rpm: speeds must be > 0 rpm "
                                     f"(got {args.detail_speeds_rpm!r})")
    if args.jobs is not None and args.jobs < 1:
        raise AnalysisInputError(f"--jobs: must be >= 1 (got {args.jobs})")
    # validate once, before the workers start
    report_model_warnings(load_model(args.model, overrides=args.overrides), args.model,
                          strict=args.strict)
    make_output_folder(args.out)
    study = run_seed_study(args.out, speeds, detail, quick=args.quick, source=args.model,
                           extra_overrides=args.overrides, jobs=args.jobs)
    if args.json:
        emit_json({
            "summary": str(study.summary_path),
            "runtime_s": study.runtime_s,
            "cases": [{"name": r.case.name, "label": r.case.label,
                       "dissertation_table": r.case.table.table,
                       "frb1_viscosity_pa_s": r.case.frb1_viscosity_pa_s,
                       "frb2_viscosity_pa_s": r.case.frb2_viscosity_pa_s,
                       "best_matching_speed_rpm": r.match.best_speed_rpm,
                       "median_relative_difference": r.match.best_score,
                       "instability_onset_rpm": float(r.campbell.attrs.get(
                           "instability_onset_rpm", float("nan"))),
                       "folder": str(r.out_dir)} for r in study.cases]})
        return 0
    w = sys.stdout.write
    w(f"seed study: {len(study.cases)} cases in {study.runtime_s:.0f} s -> {study.out_dir}\n")
    for r in study.cases:
        w(f"  {r.case.label:<28} Table {r.case.table.table}: best-matching speed "
          f"{r.match.best_speed_rpm:,.0f} rpm (median difference {100 * r.match.best_score:.1f} %"
          f" over 8 rows{_whole_table_note(r)})  -> {r.out_dir}\n")
    w(f"summary: {study.summary_path}\n")
    return 0


def _whole_table_note(r) -> str:
    """'; no speed reproduces the whole table' when the film and rotor rows need different speeds."""
    from ..report.summary import GOOD_MATCH, joint_match
    _, worst = joint_match(r.match)
    return "; no single speed reproduces the whole table, see summary" if worst > GOOD_MATCH else ""
