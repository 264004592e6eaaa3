"""The Rosenbrock family: a method is a tableau (data), one generic step kernel runs them all.

One step with the linearly implicit stages (Hairer & Wanner, Solving ODEs II, sec. IV.7, in
the transformed variables u_i of their RODAS code)

    W = I / (gamma h) - J,       J = df/dy at (t0, y0) (any matrix for a W-method)
    W u_i = f(t0 + alpha_i h, y0 + sum_j a_ij u_j) + h d_i f_t + sum_j (c_ij / h) u_j
    y1 = y0 + sum_j m_j u_j,     local error estimate  sum_j e_j u_j

A method module (`rodas4p.py`, `ros34pw2.py`) defines one `RosenbrockMethod`: the transformed
tableau (a, c, alpha, d, m, e, gamma), the order of its error estimate (for the controller)
and its dense output, either from the stages (`dense="stages"`: k1 = H[0] . u, k2 = H[1] . u,
y(t0 + theta h) = (1-theta) y0 + theta (y1 + (1-theta)(k1 + theta k2))) or the cubic Hermite
interpolant from y and f at both ends (`dense="hermite"`, f at the end is the next step's
f(t0, y0): first same as last). `RosenbrockMethod.from_standard_form` transforms the
(alpha_ij, gamma_ij, b, b_hat) form of the literature. A new Rosenbrock or W method plugs in as
one such object (docs/runup.md, "Integrator").

`rosenbrock_step` evaluates the stages from the packed tableau (`RosenbrockMethod.packed`) with
the same arithmetic order as the hand-unrolled kernels it replaced (each combination summed left
to right in one pass over the state), so both methods reproduce them bit for bit.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from .term import EVENT_SIG, JAC_SIG, RHS_SIG  # noqa: F401  (re-exported: older imports)
from .wmatrix import w_factor, w_solve

# indices of the statistics array
N_ACCEPTED, N_REJECTED, N_RHS, N_JAC, N_LU = 0, 1, 2, 3, 4
STAT_NAMES = ("n_accepted", "n_rejected", "n_rhs", "n_jacobian", "n_lu")

DENSE_STAGES, DENSE_HERMITE = 0, 1
_DENSE_KINDS = {"stages": DENSE_STAGES, "hermite": DENSE_HERMITE}


@dataclass(frozen=True, eq=False)
class RosenbrockMethod:
    """A Rosenbrock (or W-) method as data, in the transformed form of Hairer & Wanner IV.7.

    a, c : (s, s) strictly lower triangular; alpha, d, m, e : (s,); h_dense : (2, s) for
    dense="stages" (unused for "hermite"). `error_order`: the local order of the error
    estimate (the controller's exponent). `w_method`: the order holds for any matrix in
    place of J, so the Jacobian may be reused over steps (`JacobianReuse`).
    """

    name: str
    gamma: float
    a: np.ndarray
    c: np.ndarray
    alpha: np.ndarray
    d: np.ndarray
    m: np.ndarray
    e: np.ndarray
    error_order: int
    dense: str = "stages"
    h_dense: np.ndarray | None = None
    w_method: bool = False
    order: int = 0  # order of the solution (documentation, tests)
    reference: str = ""
    _packed: tuple = field(init=False, repr=False, default=())

    def __post_init__(self):
        s = len(self.alpha)
        for name in ("a", "c"):
            v = np.asarray(getattr(self, name), dtype=float)
            if v.shape != (s, s) or np.any(np.triu(v) != 0.0):
                raise ValueError(f"{self.name}.{name}: must be strictly lower triangular "
                                 f"({s} x {s}), got shape {v.shape}")
        for name in ("d", "m", "e"):
            if np.shape(getattr(self, name)) != (s,):
                raise ValueError(f"{self.name}.{name}: must have {s} entries "
                                 f"(got shape {np.shape(getattr(self, name))})")
        if self.dense not in _DENSE_KINDS:
            raise ValueError(f"{self.name}.dense: must be 'stages' or 'hermite' "
                             f"(got {self.dense!r})")
        if self.alpha[0] != 0.0:
            raise ValueError(f"{self.name}.alpha[0]: the first stage is at t0 (got "
                             f"{self.alpha[0]})")
        hd = np.zeros((2, s)) if self.h_dense is None else np.asarray(self.h_dense, float)
        if hd.shape != (2, s):
            raise ValueError(f"{self.name}.h_dense: must have shape (2, {s}) (got {hd.shape})")
        # rows: a (s), c (s), alpha, d, m, e, h_dense[0], h_dense[1]
        coef = np.ascontiguousarray(np.vstack([self.a, self.c, self.alpha, self.d, self.m,
                                               self.e, hd]), dtype=np.float64)
        info = np.array([self.gamma, float(self.error_order), float(_DENSE_KINDS[self.dense])])
        info.flags.writeable = False
        coef.flags.writeable = False
        object.__setattr__(self, "_packed", (coef, info))

    @property
    def stages(self) -> int:
        return len(self.alpha)

    def packed(self):
        """(coef, info) for the compiled loop: coef rows a | c | alpha | d | m | e | h_dense,
        info = [gamma, error_order, dense kind]."""
        return self._packed

    @classmethod
    def from_standard_form(cls, name, gamma, alpha_ij, gamma_ij, b, b_hat, *, error_order,
                           **kw):
        """From y1 = y0 + sum b_i k_i with (I - h gamma J) k_i = h f(y0 + sum alpha_ij k_j)
        + h J sum gamma_ij k_j (+ h^2 gamma_i f_t) and the embedded weights b_hat:
        a = A Gamma^-1, c = diag(1/gamma) - Gamma^-1, m = b Gamma^-1, e = (b - b_hat) Gamma^-1
        (Gamma = the full gamma_ij with gamma on the diagonal)."""
        A = np.asarray(alpha_ij, dtype=float)
        G = np.asarray(gamma_ij, dtype=float).copy()
        np.fill_diagonal(G, gamma)
        Gi = np.linalg.inv(G)
        b = np.asarray(b, dtype=float)
        bh = np.asarray(b_hat, dtype=float)
        return cls(name=name, gamma=gamma, a=np.tril(A @ Gi, -1),
                   c=np.tril(np.diag(1.0 / np.diag(G)) - Gi, -1), alpha=A.sum(axis=1),
                   d=G.sum(axis=1), m=b @ Gi, e=(b - bh) @ Gi, error_order=error_order, **kw)


# --- the compiled step ------------------------------------------------------------------------
@njit(cache=True)
def rosenbrock_step(rhs, J, pf, pi, seg, t, y0, h, coef, info, W, piv, f0, ft, tmp, ys, U, y1,
                    err, stats, n2, scratch, refactor):
    """One step of the method `coef, info` (`RosenbrockMethod.packed`) from (t, y0) with the
    matrix J (df/dt in ft, f(t, y0) in f0). Stages go to U (s x n), the solution to y1, the
    error estimate to err. refactor=False reuses the LU of W (same h, same J). Returns False
    if W is singular."""
    n = np.uint64(y0.shape[0])  # unsigned: vectorised stage loops (see numerics.lu)
    s = U.shape[0]
    gamma = info[0]
    fac = 1.0 / (gamma * h)
    if refactor:
        stats[N_LU] += 1
        if not w_factor(J, fac, n2, W, piv):
            return False
    ih = 1.0 / h
    ra, rc, ral, rd, rm, re_ = 0, s, 2 * s, 2 * s + 1, 2 * s + 2, 2 * s + 3
    for st in range(s):
        u = U[st]
        hd = h * coef[rd, st]
        if st == 0:  # alpha_0 = 0, no earlier stages: f(t0, y0)
            for i in range(n):
                u[i] = f0[i] + hd * ft[i]
        else:
            for i in range(n):  # y0 + a_st0 u_0 + a_st1 u_1 + ... (left to right)
                acc = y0[i]
                for j in range(st):
                    acc += coef[ra + st, j] * U[j, i]
                ys[i] = acc
            rhs(t + coef[ral, st] * h, ys, pf, pi, seg, u)
            for i in range(n):
                acc = coef[rc + st, 0] * U[0, i]
                for j in range(1, st):
                    acc += coef[rc + st, j] * U[j, i]
                if hd != 0.0:
                    u[i] = (u[i] + hd * ft[i]) + ih * acc
                else:
                    u[i] = u[i] + ih * acc
        w_solve(J, fac, n2, W, piv, u, scratch)
    stats[N_RHS] += s - 1
    for i in range(n):
        acc = y0[i]
        e = coef[re_, 0] * U[0, i]
        for j in range(s):
            acc += coef[rm, j] * U[j, i]
        for j in range(1, s):
            e += coef[re_, j] * U[j, i]
        y1[i] = acc
        err[i] = e
    return True


@njit(cache=True)
def dense_coefficients(coef, U, k1, k2):
    """k1 = H[0] . u, k2 = H[1] . u of a dense="stages" method."""
    n = np.uint64(k1.shape[0])
    s = U.shape[0]
    r0 = 2 * s + 4
    for i in range(n):
        a1 = coef[r0, 0] * U[0, i]
        a2 = coef[r0 + 1, 0] * U[0, i]
        for j in range(1, s):
            a1 += coef[r0, j] * U[j, i]
            a2 += coef[r0 + 1, j] * U[j, i]
        k1[i] = a1
        k2[i] = a2


@njit(cache=True)
def dense_eval(kind, theta, h, y0, y1, k1, k2, f0, f1, out):
    """The dense output at t0 + theta h: from the stages (k1, k2) or cubic Hermite (f0, f1)."""
    if kind == DENSE_STAGES:
        t1 = 1.0 - theta
        for i in range(np.uint64(y0.shape[0])):
            out[i] = t1 * y0[i] + theta * (y1[i] + t1 * (k1[i] + theta * k2[i]))
    else:
        t2 = theta * theta
        t3 = t2 * theta
        h00 = 2.0 * t3 - 3.0 * t2 + 1.0
        h10 = t3 - 2.0 * t2 + theta
        h01 = -2.0 * t3 + 3.0 * t2
        h11 = t3 - t2
        for i in range(np.uint64(y0.shape[0])):
            out[i] = h00 * y0[i] + h01 * y1[i] + h * (h10 * f0[i] + h11 * f1[i])
