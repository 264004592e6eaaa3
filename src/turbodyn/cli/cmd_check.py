"""`turbodyn check MODEL [--set PATH=VALUE ...] [--strict] [--json]`: validate a model and
summarise it.

An invalid model raises `~turbodyn.errors.ModelError`; `turbodyn.cli.main` prints every problem
(path, rule, value) and exits with status 2. Plausibility warnings go to stderr (one line each),
are counted in the text summary and listed in the JSON (``warnings``); ``--strict`` makes them
errors.
"""
from __future__ import annotations

import argparse
import sys

from ..model.summary import format_summary, summary
from .common import add_model_arguments, add_output_arguments, emit_json, load_model_from_args


def register(subparsers) -> None:
    """Add the ``check`` subcommand to `subparsers` (of ``argparse``)."""
    p = subparsers.add_parser(
        "check", help="validate a model file and print a summary",
        description="Load and validate a model (all problems are reported at once), then print "
                    "its mesh, masses, disks, bearings, unbalances and gravity.")
    add_model_arguments(p)
    add_output_arguments(p, out=False)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Load the model of `args` (raising ModelError if invalid) and print its summary."""
    model = load_model_from_args(args)
    s = summary(model)
    if args.json:
        emit_json(s)
    else:
        sys.stdout.write(format_summary(s) + "\n")
    return 0
