"""Validation of models built in Python, with the rules of the model files.

`validate(model)` writes the model in the file format (`turbodyn.model.io.dump_model`), reads it
back with `turbodyn.model.schema.model_from_dict` and returns its plausibility warnings; an
invalid model raises the reader's `~turbodyn.errors.ModelError`, every problem named by its file
path and shown in file units (``bearings.FRB1.inner.clearance_um: must be >= 1 um and <= 100000
um (100 mm) (got -20)``). There is no second set of rules: a model is valid in Python exactly
when its file is. `Model.__post_init__` calls it (installed by ``turbodyn/model/__init__.py``).

A model whose fields are not even of the right kind (a string for a length, a list for a
material) cannot be written; that is reported as one problem naming the model.
"""
from __future__ import annotations

import tomllib

from ..errors import ModelError, Problem
from .components import Model
from .io import dump_for_validation
from .schema import model_from_dict

__all__ = ["validate"]


def _label(model: Model) -> str:
    return f"{getattr(model, 'name', '?')!r} (built in Python)"


def validate(model: Model) -> tuple[Problem, ...]:
    """Raise ModelError if `model` breaks a rule of the model files; else its warnings."""
    try:
        text = dump_for_validation(model)
    except (TypeError, ValueError, AttributeError, KeyError, IndexError, OverflowError) as exc:
        raise ModelError([Problem("model", f"cannot be written as a model file: fields of the "
                                           f"wrong kind ({type(exc).__name__}: {exc})")],
                         _label(model)) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:  # pragma: no cover - dump_model writes valid TOML
        raise ModelError([Problem("model", f"cannot be written as a model file ({exc})")],
                         _label(model)) from None
    return tuple(model_from_dict(data, source=_label(model)).warnings)
