"""Compiled or interpreted: how the numba kernels of the linear analyses run.

The kernel modules are ordinary numba modules (``from numba import njit``,
``@njit(cache=True)``). They can run two ways:

* **compiled**: the module itself. numba compiles each kernel on its first call and caches the
  machine code on disk (``cache=True``: under ``<cache>/numba/<key>``, a folder per version
  of the kernel sources, `turbodyn.numerics.numba_cache`; or under the user's
  ``NUMBA_CACHE_DIR``). The first call after an install or an edit of the module compiles
  (the static-equilibrium chain: 15-25 s of CPU on the development machine); every later
  process still pays for importing numba and loading the cache (0.5-1 s).
* **interpreted**: a twin of the module, its own source executed by Python with ``njit`` as
  the identity (numba is not imported; `interpreted`). Every kernel is 100-1000x slower, but a
  static equilibrium of the seed rotor at one speed takes about 10 ms: for the one-speed and
  few-speed analyses (``turbodyn modes``, ``check``, a short Campbell) this is far less than
  loading numba at all.

`kernels(name, work_s)` picks one for a call from the caller's estimate of its interpreted run
time `work_s`: interpreted up to `INTERPRETED_MAX_S`, compiled beyond (`compiled(name)`: the
compiled module, for the single-point API functions that users call in loops). The choice
depends on the call alone, never on what ran before in the process, so a result does not
depend on the process's history (a sweep's worker gives the digits of the command run alone).
The environment variable ``TURBODYN_KERNELS`` (``auto``, the default; ``compiled``;
``interpreted``) overrides it. Both ways run the same source; they agree to rounding (the
compiled LU solve reassociates its sums; ``tests/test_jit.py``).

`announce_compilation(callback)` calls `callback()` once, when numba really starts to compile
(numba's ``numba:compile`` event: a kernel missing from the cache or stale), not when a kernel
is loaded from the cache; it does not import numba itself (the CLI uses it for its one-line
"compiling numerical kernels, once" message).
"""
from __future__ import annotations

import builtins
import importlib
import importlib.util
import os
import sys
import threading
import types
from typing import Callable

__all__ = ["kernels", "compiled", "interpreted", "announce_compilation", "INTERPRETABLE",
           "INTERPRETED_MAX_S", "MODE_VARIABLE", "NOTICE_VARIABLE", "COMPILING_MESSAGE",
           "print_compiling_notice", "announce_in_workers", "worker_announcement"]

#: the kernel modules that can run interpreted (their numba use is ``njit`` only); inside an
#: interpreted twin, imports of these modules get their twins too
INTERPRETABLE = frozenset({
    "turbodyn.numerics.lu",
    "turbodyn.bearings._film_kernels",
    "turbodyn.bearings._equilibrium_kernels",
    "turbodyn.bearings._reynolds_patches",
    "turbodyn.bearings._reynolds_kernels",
})

#: a call estimated to take at most this long interpreted [s] runs interpreted (numba's
#: start-up from its cache costs 0.5-1 s, a compilation 15-25 s)
INTERPRETED_MAX_S = 1.0
#: environment variable: auto | compiled | interpreted
MODE_VARIABLE = "TURBODYN_KERNELS"
_MODES = ("auto", "compiled", "interpreted")

_twins: dict[str, types.ModuleType] = {}
_quiet_twins: dict[str, "_QuietTwin"] = {}
_lock = threading.RLock()


def _mode() -> str:
    mode = os.environ.get(MODE_VARIABLE, "auto").strip().lower() or "auto"
    if mode not in _MODES:
        raise ValueError(f"{MODE_VARIABLE}: expected one of {', '.join(_MODES)} (got {mode!r})")
    return mode


def kernels(name: str, work_s: float) -> types.ModuleType:
    """The kernel module `name` (compiled) or its interpreted twin, for a call whose estimated
    interpreted run time is `work_s` seconds (see the module docstring for the rule)."""
    mode = _mode()
    if mode == "compiled" or name not in INTERPRETABLE:
        return importlib.import_module(name)
    if mode == "interpreted" or work_s <= INTERPRETED_MAX_S:
        return _quiet(name)
    return importlib.import_module(name)


def compiled(name: str) -> types.ModuleType:
    """The compiled kernel module `name` (its interpreted twin if ``TURBODYN_KERNELS`` says
    ``interpreted``)."""
    return kernels(name, float("inf"))


# --------------------------------------------------------------------------- interpreted twins
def _identity_njit(*args, **kwargs):
    """``numba.njit`` of an interpreted twin: the function itself."""
    if len(args) == 1 and callable(args[0]) and not kwargs:
        return args[0]
    return lambda f: f


_NUMBA_STUB = types.ModuleType("numba (interpreted twin)")
_NUMBA_STUB.njit = _identity_njit
_NUMBA_STUB.jit = _identity_njit


def _twin_import(name, globals=None, locals=None, fromlist=(), level=0):
    """``__import__`` inside a twin: numba is the stub, interpretable kernel modules are
    twins, everything else is imported as usual."""
    target = name
    if level:
        package = (globals or {}).get("__package__") or ""
        target = importlib.util.resolve_name("." * level + name, package)
    if target == "numba" or target.startswith("numba."):
        if target != "numba" or any(f not in ("njit", "jit") for f in fromlist or ()):
            raise ImportError(f"an interpreted kernel module may use numba.njit only "
                              f"(asked for {target} {tuple(fromlist or ())})")
        return _NUMBA_STUB
    if target in INTERPRETABLE:
        if not fromlist:
            raise ImportError(f"interpreted kernels: use 'from {target} import ...' "
                              f"(plain 'import {target}' is not supported)")
        return interpreted(target)
    if fromlist and any(f"{target}.{f}" in INTERPRETABLE for f in fromlist):
        real = builtins.__import__(name, globals, locals, (), level)
        if level == 0:  # __import__ of a dotted name returns the top package
            for part in target.split(".")[1:]:
                real = getattr(real, part)
        ns = types.SimpleNamespace()
        for f in fromlist:
            full = f"{target}.{f}"
            setattr(ns, f, interpreted(full) if full in INTERPRETABLE
                    else importlib.import_module(full) if importlib.util.find_spec(full)
                    else getattr(real, f))
        return ns
    return builtins.__import__(name, globals, locals, fromlist, level)


_TWIN_BUILTINS = dict(vars(builtins))
_TWIN_BUILTINS["__import__"] = _twin_import


def interpreted(name: str) -> types.ModuleType:
    """The interpreted twin of kernel module `name`: its source (the cached bytecode of the
    module file) executed with ``njit`` as the identity; made once per process, not put in
    ``sys.modules``."""
    if name not in INTERPRETABLE:
        raise ValueError(f"{name}: not an interpretable kernel module ({sorted(INTERPRETABLE)})")
    with _lock:
        mod = _twins.get(name)
        if mod is not None:
            return mod
        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None or not hasattr(spec.loader, "get_code"):
            raise ImportError(f"{name}: source of the kernel module not found")
        code = spec.loader.get_code(name)
        mod = types.ModuleType(name, f"interpreted twin of {name}")
        mod.__file__ = spec.origin
        mod.__package__ = name.rpartition(".")[0]
        mod.__builtins__ = _TWIN_BUILTINS
        mod.__interpreted__ = True
        _twins[name] = mod
        try:
            exec(code, vars(mod))
        except BaseException:
            del _twins[name]
            raise
        return mod


class _QuietTwin:
    """A twin as `kernels` hands it out: its functions called from outside run under
    ``numpy.errstate(all="ignore")``, as silent as the compiled kernels (numpy scalars would
    warn on overflow or 0/0 where the compiled code just produces inf or NaN, which the
    callers check); calls inside the twin are not wrapped (no overhead)."""

    __interpreted__ = True

    def __init__(self, module: types.ModuleType):
        self._module = module

    def __getattr__(self, name: str):
        value = getattr(self._module, name)
        if not isinstance(value, types.FunctionType):
            return value
        import numpy as np

        def quiet(*args, **kwargs):
            with np.errstate(all="ignore"):
                return value(*args, **kwargs)

        quiet.__name__ = quiet.__qualname__ = name
        quiet.__doc__ = value.__doc__
        quiet.__wrapped__ = value
        setattr(self, name, quiet)  # made once per name
        return quiet


def _quiet(name: str) -> _QuietTwin:
    q = _quiet_twins.get(name)
    if q is None:
        q = _quiet_twins[name] = _QuietTwin(interpreted(name))
    return q


# --------------------------------------------------------------------------- announcement
#: environment variable: a path (that does not exist yet) shared by a command's processes;
#: the first process that compiles creates it and announces, the others stay quiet
NOTICE_VARIABLE = "TURBODYN_COMPILE_NOTICE"
#: the one-line notice of the command line (and of its worker processes)
COMPILING_MESSAGE = ("compiling numerical kernels, once (this takes a while; later runs load "
                     "them from numba's cache)")


def print_compiling_notice() -> None:
    """Print `COMPILING_MESSAGE` on stderr (the command line's callback)."""
    print(COMPILING_MESSAGE, file=sys.stderr, flush=True)


def announce_in_workers(path: str) -> None:
    """Make this process and the worker processes it starts (forked or spawned: they inherit
    the environment) announce a compilation once in all: the first to compile creates `path`
    (atomically) and prints the notice, the others find it and stay quiet."""
    os.environ[NOTICE_VARIABLE] = str(path)


def worker_announcement() -> None:
    """In a worker process: announce a compilation there (`print_compiling_notice`) when the
    command that started it asked for it (`announce_in_workers`); otherwise nothing."""
    if os.environ.get(NOTICE_VARIABLE):
        announce_compilation(print_compiling_notice)


def _first_in_command() -> bool:
    path = os.environ.get(NOTICE_VARIABLE)
    if not path:
        return True
    try:
        os.close(os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o600))
        return True
    except FileExistsError:
        return False
    except OSError:  # an unwritable folder: announce (twice at worst) rather than never
        return True


_callbacks: list[Callable[[], None]] = []
_announced = False
_listener_installed = False


def announce_compilation(callback: Callable[[], None]) -> None:
    """Call `callback()` once, at the start of the first real numba compilation in this
    process (not for kernels loaded from numba's cache). Does not import numba: if numba is
    not imported yet, the listener is installed when it is. Registering the same callback
    again does nothing."""
    with _lock:
        if callback in _callbacks:
            return
        _callbacks.append(callback)
    if "numba" in sys.modules:
        _install_listener()
    elif not any(isinstance(f, _NumbaImportHook) for f in sys.meta_path):
        sys.meta_path.insert(0, _NumbaImportHook())


def _notify() -> None:
    global _announced
    with _lock:
        if _announced:
            return
        _announced = True
        callbacks = list(_callbacks)
    if callbacks and not _first_in_command():
        return
    for cb in callbacks:
        cb()


def _install_listener() -> None:
    global _listener_installed
    with _lock:
        if _listener_installed:
            return
        _listener_installed = True
    from numba.core import event

    class _CompileListener(event.Listener):
        def on_start(self, ev):
            _notify()

        def on_end(self, ev):
            pass

    event.register("numba:compile", _CompileListener())


class _NumbaImportHook:
    """Meta-path finder that installs the compile listener right after numba is imported
    (before any module compiles its kernels at import)."""

    def find_spec(self, fullname, path=None, target=None):
        if fullname != "numba":
            return None
        try:
            sys.meta_path.remove(self)
        except ValueError:
            pass
        spec = importlib.util.find_spec("numba")
        if spec is None or spec.loader is None:
            return spec
        exec_module = spec.loader.exec_module

        def exec_then_listen(module):
            exec_module(module)
            _install_listener()

        spec.loader.exec_module = exec_then_listen
        return spec

    def find_module(self, fullname, path=None):  # pragma: no cover - legacy protocol
        return None
