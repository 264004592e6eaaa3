"""The *term* of an integration (diffrax's separation of concerns): three compiled functions with fixed
first-class signatures over a flat float array `pf` and an int array `pi` of parameters

    rhs(t, y, pf, pi, seg, out)          out = f(t, y) on the smooth piece `seg`
    jac(t, y, pf, pi, seg, J)            J[:n] = df/dy; with jac_dt also J[n] = df/dt
    event(t, y, pf, pi, seg) -> float    an up-crossing of zero stops the run

and `CompiledFunction`, the one place that touches numba's private API (see its docstring;
tests/test_transient_term.py checks it against the public path).
"""
from __future__ import annotations

from numba import njit, types

RHS_SIG = types.void(types.float64, types.float64[::1], types.float64[::1], types.int64[::1],
                     types.int64, types.float64[::1])
JAC_SIG = types.void(types.float64, types.float64[::1], types.float64[::1], types.int64[::1],
                     types.int64, types.float64[:, ::1])
EVENT_SIG = types.float64(types.float64, types.float64[::1], types.float64[::1], types.int64[::1],
                          types.int64)
RHS_T = types.FunctionType(RHS_SIG)
JAC_T = types.FunctionType(JAC_SIG)
EVENT_T = types.FunctionType(EVENT_SIG)


@njit(EVENT_SIG, cache=True)
def no_event(t, y, pf, pi, seg):
    """An event function that never fires."""
    return -1.0


def _wrapper_address(dispatcher, sig) -> int:
    """Machine address of the compiled `dispatcher` for `sig` (numba's private helper
    `numba.experimental.function_type._get_wrapper_address`, isolated here; if a numba release
    drops it, `compiled` falls back to passing the dispatcher itself, ~1 ms per chunk slower)."""
    from numba.experimental.function_type import _get_wrapper_address
    return _get_wrapper_address(dispatcher, sig)


class CompiledFunction(types.WrapperAddressProtocol):
    """A compiled function passed to the chunk loop with its machine address resolved once.

    Passing a numba dispatcher as a first-class function costs about 1 ms per call of the
    chunk loop (numba looks up the compile result and its address every time; 0.4 s per
    simulated 0.5 s with 2 ms chunks); this wrapper implements numba's public wrapper-address
    protocol with the address cached.
    """

    def __init__(self, dispatcher, sig):
        self.dispatcher = dispatcher  # keeps the compiled code alive
        self._sig = sig
        self._addr = _wrapper_address(dispatcher, sig)

    def __wrapper_address__(self):
        return self._addr

    def signature(self):
        return self._sig


_WRAPPED: dict = {}


def compiled(fn, sig):
    """`fn` as a `CompiledFunction` (cached per function); wrappers pass through. Without
    numba's private helper (ImportError/AttributeError) the dispatcher itself is returned."""
    if isinstance(fn, types.WrapperAddressProtocol):
        return fn
    key = (id(fn), str(sig))
    w = _WRAPPED.get(key)
    if w is None or w.dispatcher is not fn:
        try:
            w = CompiledFunction(fn, sig)
        except (ImportError, AttributeError):  # pragma: no cover - depends on numba version
            return fn
        _WRAPPED[key] = w
    return w
