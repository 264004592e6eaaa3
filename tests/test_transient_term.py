"""`transient.term`: the compiled-function wrapper (numba's private address helper, isolated)
and the method registry of the integrator."""
from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from turbodyn.transient import methods as rosenbrock  # the registry of methods by name
from turbodyn.transient.integrate import solve
from turbodyn.transient.rodas4p import RODAS4P
from turbodyn.transient.ros34pw2 import ROS34PW2
from turbodyn.transient.term import EVENT_SIG, RHS_SIG, CompiledFunction, compiled, no_event


@njit(RHS_SIG, cache=True)
def decay(t, y, pf, pi, seg, out):
    out[0] = -y[0]


@njit
def call_event(ev, y):
    return ev(0.0, y, y, np.zeros(1, dtype=np.int64), 0)


def test_wrapper_address_is_the_dispatchers_code():
    """The cached address (private helper) calls the same compiled code as the dispatcher
    passed the public way; wrappers are cached and pass through."""
    w = compiled(no_event, EVENT_SIG)
    assert isinstance(w, CompiledFunction) and compiled(w, EVENT_SIG) is w
    assert compiled(no_event, EVENT_SIG) is w
    assert w.signature() == EVENT_SIG and isinstance(w.__wrapper_address__(), int)
    assert call_event(w, np.zeros(1)) == call_event(no_event, np.zeros(1)) == -1.0


def test_generic_step_reproduces_the_method_properties():
    """Tableau checks: shapes, stiff accuracy of Rodas4P (m = last row of a + e), the
    transformed ROS34PW2 against its standard form (m Gamma = b)."""
    from turbodyn.transient import ros34pw2 as w
    for m in (RODAS4P, ROS34PW2):
        assert m.a.shape == (m.stages, m.stages)
    G = w._GAMMA + np.diag([w._G] * 4)
    np.testing.assert_allclose(ROS34PW2.m @ G, w._B, rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(ROS34PW2.e @ G, w._B - w._BHAT, rtol=1e-13, atol=1e-14)
    np.testing.assert_array_equal(RODAS4P.m, RODAS4P.a[5] + RODAS4P.e)
    assert ROS34PW2.w_method and not RODAS4P.w_method


def test_method_by_name_object_and_errors():
    assert rosenbrock.get_method("ros34pw2") is ROS34PW2
    assert rosenbrock.get_method(RODAS4P) is RODAS4P
    assert set(rosenbrock.method_names()) >= {"rodas4p", "ros34pw2"}
    with pytest.raises(ValueError, match="method: expected one of 'rodas4p', 'ros34pw2'"):
        rosenbrock.get_method("rk45")
    with pytest.raises(ValueError, match="not a W-method"):
        solve(decay, decay, np.ones(1), 0.0, 1.0, pf=np.zeros(1), pi=np.zeros(1, np.int64),
              sample_dt=0.1, method="rodas4p", jac_reuse=(5, 1.0, 1.5))
    with pytest.raises(ValueError, match="strictly lower triangular"):
        rosenbrock.RosenbrockMethod(name="bad", gamma=0.5, a=np.ones((2, 2)), c=np.zeros((2, 2)),
                                    alpha=np.zeros(2), d=np.zeros(2), m=np.zeros(2),
                                    e=np.zeros(2), error_order=2)


def test_a_new_method_plugs_in_as_data():
    """ROS34PW2 rebuilt from its standard form under another name integrates identically."""
    from turbodyn.transient import ros34pw2 as w
    clone = rosenbrock.RosenbrockMethod.from_standard_form(
        "ros34pw2-clone", w._G, w._ALPHA, w._GAMMA, w._B, w._BHAT, error_order=3,
        dense="hermite", w_method=True)
    kw = dict(pf=np.zeros(1), pi=np.zeros(1, np.int64), sample_dt=0.1, rtol=1e-6, atol=1e-9,
              autonomous=True)
    from turbodyn.transient.term import JAC_SIG

    @njit(JAC_SIG)
    def jac(t, y, pf, pi, seg, J):
        J[0, 0] = -1.0

    t1, y1, i1 = solve(decay, jac, np.ones(1), 0.0, 2.0, method=clone, **kw)
    t2, y2, i2 = solve(decay, jac, np.ones(1), 0.0, 2.0, method="ros34pw2", **kw)
    np.testing.assert_array_equal(y1, y2)
    assert i1.method == "ros34pw2-clone"
    np.testing.assert_allclose(y1[:, 0], np.exp(-t1), rtol=1e-5)
