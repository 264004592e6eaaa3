"""Linear(ised) analyses of a rotor model, each returning an `xarray.Dataset`.

| module          | entry point                                                        |
|-----------------|--------------------------------------------------------------------|
| `linear_system` | `linear_systems(model, speeds)`, `linear_system(model, speed)` -> M, C, K |
| `modal`         | `modes(model, speed)`: complex modes at one speed                   |
| `campbell`      | `campbell(model, speeds)`: tracked modes, criticals, stability onset |
| `unbalance`     | `unbalance_response(model, speeds)`: synchronous response           |
| `static`        | `static_deflection(model, speed)`: deflection under gravity         |
| `critical_map`  | `critical_speed_map(model)`: undamped criticals vs support stiffness |
| `coefficients`  | `film_coefficients(model, speeds)`: K, C of every film              |
| `equilibrium`   | `equilibrium_dataset(sweep)`: the bearings' equilibrium sweep        |
| `threads`       | `batched(fn, *arrays)`: per-speed dense problems on a few threads    |

Users take these from the facade (``import turbodyn as td; td.campbell(...)``). The entry
points whose names differ from their module's are also re-exported here, imported on first use
(PEP 562) so that ``import turbodyn.analysis`` (and every light submodule such as
`linear_system`) does not pull in xarray, scipy or numba. `campbell` and `linear_system` are not
re-exported here (``turbodyn.analysis.campbell`` is the module); ``td.campbell`` is the function.
"""
from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover - for type checkers and IDEs only
    from .critical_map import critical_speed_map as critical_speed_map
    from .linear_system import BearingCoefficients as BearingCoefficients
    from .linear_system import FilmCoefficients as FilmCoefficients
    from .linear_system import LinearSystem as LinearSystem
    from .modal import modes as modes
    from .static import static_deflection as static_deflection
    from .unbalance import unbalance_response as unbalance_response

_EXPORTS = {
    "critical_speed_map": "critical_map",
    "BearingCoefficients": "linear_system",
    "FilmCoefficients": "linear_system",
    "LinearSystem": "linear_system",
    "modes": "modal",
    "static_deflection": "static",
    "unbalance_response": "unbalance",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # later look-ups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
