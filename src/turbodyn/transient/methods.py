"""The registry of Rosenbrock methods by name (`get_method`, `SolverOptions(method=name)`).

The built-in tableaus live one per module (`rodas4p`, `ros34pw2`) and are registered here, so the
method modules import `rosenbrock` (the generic step) and nothing imports back. A new method: a
module with its `RosenbrockMethod`, then `register(METHOD)` (or add it to `_BUILTIN`).
"""
from __future__ import annotations

from .rosenbrock import RosenbrockMethod

_REGISTRY: dict = {}


def register(method: RosenbrockMethod) -> RosenbrockMethod:
    """Make `method` available by name (`get_method`, `SolverOptions(method=name)`)."""
    _REGISTRY[method.name] = method
    return method


def _builtin() -> None:
    if not _REGISTRY.keys() >= {"rodas4p", "ros34pw2"}:
        from .rodas4p import RODAS4P
        from .ros34pw2 import ROS34PW2
        for m in (RODAS4P, ROS34PW2):
            _REGISTRY.setdefault(m.name, m)


def get_method(method) -> RosenbrockMethod:
    """A `RosenbrockMethod` from itself or its name ('rodas4p', 'ros34pw2', registered ones)."""
    if isinstance(method, RosenbrockMethod):
        return method
    _builtin()
    if isinstance(method, str) and method in _REGISTRY:
        return _REGISTRY[method]
    raise ValueError(f"method: expected one of {', '.join(repr(k) for k in _REGISTRY)} or a "
                     f"RosenbrockMethod (got {method!r})")


def method_names() -> tuple:
    """Names of the registered methods, the built-in ones first."""
    _builtin()
    return tuple(_REGISTRY)
