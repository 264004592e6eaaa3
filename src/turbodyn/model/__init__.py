"""The rotor model: frozen dataclasses (`components`), the TOML reader (`schema`, with `limits`,
`checks`, `_messages`), files (`io`, `overrides`), the summary (`summary`).

Importing the package installs the validation of models built in Python
(`validation.validate`, run by `components.Model` on construction): the components module
itself stays free of the reader, which builds components.
"""
from __future__ import annotations

from . import components as _components
from .validation import validate as _validate

_components.install_validator(_validate)
