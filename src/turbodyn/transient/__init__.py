"""Nonlinear time integration (run-ups): equations, Rosenbrock integrator, speed profiles.

See docs/runup.md for the equations, the integrator and the dataset schema.
"""
from __future__ import annotations

from .interrupts import DeferredInterrupts
from .options import JacobianReuse, OutputOptions, SolverOptions, StopConditions
from .profile import ConstantSpeed, LinearProfile, SpeedProfile, TableProfile, hz, rpm
from .rosenbrock import RosenbrockMethod
from .runup import RunUpResult, equilibrium_state, modal_convergence, run_up, save_runup
from .system import HousingExcitation, build_system

__all__ = ["ConstantSpeed", "LinearProfile", "SpeedProfile", "TableProfile", "RunUpResult",
           "run_up", "save_runup", "modal_convergence", "equilibrium_state", "HousingExcitation",
           "build_system", "DeferredInterrupts", "SolverOptions", "OutputOptions",
           "StopConditions", "JacobianReuse", "RosenbrockMethod", "hz", "rpm"]
