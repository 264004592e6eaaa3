"""Every option of every analysis command of the CLI with a pool of hostile values
(deterministic): an exit status and a message, never a traceback or an exception out of
`main()`. (Found: `critical-map --stiffness-n-m 1e308` and `--modes 1e22`, both numpy
ValueErrors; tests/test_hostile_input.py has the message of each class of bad input.)"""
from __future__ import annotations

import argparse

import pytest

from turbodyn.cli.main import build_parser, main

POOL = ("nan", "inf", "-1", "0", "1e308", "x", "", "1:2:0", "1e-300",
        "9999999999999999999999")
#: commands that need other inputs than a model (a sweep spec, a cluster, a results folder)
#: or run whole studies; their options are tested where they are
SKIP = {"sweep", "worker", "scheduler", "report", "study"}


def _cases():
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for cmd, sp in sub.choices.items():
        if cmd in SKIP:
            continue
        dests = {a.dest for a in sp._actions}
        for act in sp._actions:
            if act.option_strings and act.nargs != 0 and act.dest not in ("help", "out"):
                yield cmd, act.option_strings[-1], "out" in dests


@pytest.mark.parametrize("cmd, option, has_out", list(_cases()),
                         ids=[f"{c} {o}" for c, o, _ in _cases()])
def test_hostile_option_values_end_in_a_message(cmd, option, has_out, tmp_path, capsys):
    for i, value in enumerate(POOL):
        argv = [cmd, "seed", option, value] + (["--out", str(tmp_path / str(i))] if has_out
                                               else [])
        try:
            code = main(argv)
        except SystemExit as exc:     # argparse's own usage errors
            code = exc.code
        out, err = capsys.readouterr()
        assert "Traceback" not in out + err, (argv, err[-500:])
        assert code in (0, 2, 3), (argv, code)
        if code:
            assert err.strip(), argv
