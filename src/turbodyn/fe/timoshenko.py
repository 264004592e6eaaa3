"""Timoshenko beam element for a rotating shaft: mass, stiffness and gyroscopic matrices.

Formulation (Friswell et al. 2010, ch. 5; Nelson 1980): interdependent interpolation with the
shear parameter phi = 12 E I / (kappa G A L^2), consistent translational and rotary inertia,
gyroscopic matrix from the spin angular momentum of the section. Each bending plane uses the
standard (w, dw/dz) beam matrices; the y-z plane maps onto them with psi = dy/dz = -alpha.

Angular acceleration (docs/runup.md, "The Omega' term"): with the spin angle phi prescribed
after the rotations beta (about the fixed y axis), then alpha (about the displaced x axis), the
spin part of the kinetic energy is Ip phi' (phi' - alpha beta') / 2 per disk (the distributed
rho Ip for the shaft), and the rotor equation gains Omega' Ga q with Ga the (x, beta)-rows x
(y, alpha)-columns block of G: Ga[beta, alpha] = -Ip for a disk, G = Ga - Ga^T.

Local DOF order of one element: (x1, y1, alpha1, beta1, x2, y2, alpha2, beta2).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# indices of the two bending planes inside the 8 local DOFs
_XZ = np.array([0, 3, 4, 7])  # (x1, beta1, x2, beta2): w = x, theta = beta = dx/dz
_YZ = np.array([1, 2, 5, 6])  # (y1, alpha1, y2, alpha2): w = y, theta = -alpha = dy/dz
_S = np.diag([1.0, -1.0, 1.0, -1.0])  # (y, alpha) -> (y, dy/dz)

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(6)  # exact for the degree-6 integrands


@dataclass(frozen=True)
class Section:
    """Cross-section and material data of one element (SI)."""

    length_m: float
    outer_diameter_m: float
    inner_diameter_m: float
    density_kg_m3: float
    youngs_modulus_pa: float
    shear_modulus_pa: float
    shear_coefficient: float

    def __post_init__(self) -> None:
        # The formulas below divide by L, A, G and kappa: refuse data that would make them
        # 0/0 or inf instead of returning NaN matrices (the model schema enforces stricter
        # limits with user-facing messages; this guards code that builds sections directly).
        checks = (("length_m", self.length_m > 0),
                  ("outer_diameter_m", self.outer_diameter_m > 0),
                  ("inner_diameter_m", 0 <= self.inner_diameter_m < self.outer_diameter_m),
                  ("density_kg_m3", self.density_kg_m3 >= 0),
                  ("youngs_modulus_pa", self.youngs_modulus_pa > 0),
                  ("shear_modulus_pa", self.shear_modulus_pa > 0),
                  ("shear_coefficient", self.shear_coefficient >= 0))
        for name, ok in checks:
            value = getattr(self, name)
            if not (np.isfinite(value) and ok):
                raise ValueError(f"Section.{name}: invalid value {value!r} (lengths and moduli "
                                 f"must be finite and > 0, 0 <= inner < outer diameter)")
        if not (np.isfinite(self.shear_parameter) and self.area_m2 > 0
                and np.isfinite(self.second_moment_m4)):
            raise ValueError(f"Section: degenerate element (L = {self.length_m!r} m, "
                             f"Do = {self.outer_diameter_m!r} m, "
                             f"Di = {self.inner_diameter_m!r} m): the shear parameter is not "
                             f"finite")

    @property
    def area_m2(self) -> float:
        return np.pi / 4.0 * (self.outer_diameter_m**2 - self.inner_diameter_m**2)

    @property
    def second_moment_m4(self) -> float:
        """Diametral second moment of area I = pi (Do^4 - Di^4) / 64."""
        return np.pi / 64.0 * (self.outer_diameter_m**4 - self.inner_diameter_m**4)

    @property
    def shear_parameter(self) -> float:
        """phi = 12 E I / (kappa G A L^2); 0 gives the Euler-Bernoulli element."""
        if self.shear_coefficient == 0.0:
            return 0.0
        denominator = (self.shear_coefficient * self.shear_modulus_pa * self.area_m2
                       * self.length_m**2)
        if not denominator > 0:  # underflow (L ~ 1e-300 m): no finite shear parameter
            return float("inf")
        return 12.0 * self.youngs_modulus_pa * self.second_moment_m4 / denominator


def cowper_shear_coefficient(poisson_ratio: float, outer_diameter_m: float,
                             inner_diameter_m: float) -> float:
    """Cowper (1966) shear coefficient of a hollow circular section.

    kappa = 6 (1+nu) (1+m^2)^2 / ((7+6nu)(1+m^2)^2 + (20+12nu) m^2), m = Di/Do;
    for a solid section this is 6 (1+nu) / (7 + 6 nu).
    """
    if not (outer_diameter_m > 0 and 0 <= inner_diameter_m < outer_diameter_m):
        raise ValueError(f"cowper_shear_coefficient: needs 0 <= inner < outer diameter "
                         f"(got {inner_diameter_m!r}, {outer_diameter_m!r} m)")
    nu = poisson_ratio
    m2 = (inner_diameter_m / outer_diameter_m) ** 2
    return 6.0 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)


def shape_functions(xi: np.ndarray, length_m: float, phi: float) -> tuple[np.ndarray, np.ndarray]:
    """Displacement N_w and rotation N_psi shape functions, each of shape (len(xi), 4).

    Plane DOFs (w1, psi1, w2, psi2), xi = z / L in [0, 1]. The shear strain dw/dz - psi is
    constant over the element and the bending moment is linear, as in the exact static
    Timoshenko solution, which makes the stiffness matrix exact.
    """
    L, f = length_m, phi
    a = 1.0 / (1.0 + f)
    x = np.asarray(xi, dtype=float)
    nw = np.stack([
        a * (1 - 3 * x**2 + 2 * x**3 + f * (1 - x)),
        a * L * (x - 2 * x**2 + x**3 + 0.5 * f * (x - x**2)),
        a * (3 * x**2 - 2 * x**3 + f * x),
        a * L * (-x**2 + x**3 + 0.5 * f * (-x + x**2)),
    ], axis=-1)
    npsi = np.stack([
        6 * a / L * (-x + x**2),
        a * (1 - 4 * x + 3 * x**2 + f * (1 - x)),
        6 * a / L * (x - x**2),
        a * (-2 * x + 3 * x**2 + f * x),
    ], axis=-1)
    return nw, npsi


def plane_stiffness(sec: Section) -> np.ndarray:
    """4x4 Timoshenko bending stiffness in one plane, DOFs (w1, psi1, w2, psi2)."""
    L, f = sec.length_m, sec.shear_parameter
    ei = sec.youngs_modulus_pa * sec.second_moment_m4
    return ei / ((1 + f) * L**3) * np.array([
        [12, 6 * L, -12, 6 * L],
        [6 * L, (4 + f) * L**2, -6 * L, (2 - f) * L**2],
        [-12, -6 * L, 12, -6 * L],
        [6 * L, (2 - f) * L**2, -6 * L, (4 + f) * L**2],
    ])


def plane_mass(sec: Section) -> tuple[np.ndarray, np.ndarray]:
    """(translational, rotary) 4x4 consistent mass matrices in one plane."""
    L, f = sec.length_m, sec.shear_parameter
    xi = 0.5 * (_GAUSS_X + 1.0)
    w = 0.5 * _GAUSS_W * L
    nw, npsi = shape_functions(xi, L, f)
    rho = sec.density_kg_m3
    m_t = rho * sec.area_m2 * (nw.T * w) @ nw
    m_r = rho * sec.second_moment_m4 * (npsi.T * w) @ npsi
    return m_t, m_r


def element_matrices(sec: Section) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, K, G) 8x8 for local DOFs (x1, y1, alpha1, beta1, x2, y2, alpha2, beta2).

    Equation of motion convention: M q'' + (C + Omega G) q' + K q = f, Omega the spin speed
    about +z. G is skew-symmetric; for a disk G[alpha, beta] = +Ip, G[beta, alpha] = -Ip.
    """
    kp = plane_stiffness(sec)
    m_t, m_r = plane_mass(sec)
    mp = m_t + m_r
    # gyroscopic: polar inertia per length rho*Ip = 2 rho I, coupling the two planes
    r_pol = 2.0 * m_r
    M = np.zeros((8, 8))
    K = np.zeros((8, 8))
    G = np.zeros((8, 8))
    ix, iy = np.ix_(_XZ, _XZ), np.ix_(_YZ, _YZ)
    M[ix] = mp
    K[ix] = kp
    M[iy] = _S @ mp @ _S
    K[iy] = _S @ kp @ _S
    G[np.ix_(_YZ, _XZ)] = -_S @ r_pol  # alpha-rows: + rho Ip Omega beta'
    G[np.ix_(_XZ, _YZ)] = r_pol @ _S   # beta-rows:  - rho Ip Omega alpha'
    return M, K, G


def element_gyroscopic_acceleration(sec: Section) -> np.ndarray:
    """Ga 8x8: the angular-acceleration ("Omega'") matrix, M q'' + Omega G q' + (K + Omega' Ga) q.

    The spin kinetic energy of the section, -rho Ip phi' alpha beta' per length (spin angle
    prescribed after beta, then alpha), is Omega q'^T P q with P = -int rho Ip N_beta^T N_alpha dz;
    Lagrange gives Omega (P - P^T) q' + Omega' P q, so G = P - P^T and Ga = P: the same
    distributed rho Ip integral of the rotary-inertia shape functions as G, only its block of
    (x, beta)-rows and (y, alpha)-columns. Ga - Ga^T = G.
    """
    m_r = plane_mass(sec)[1]
    Ga = np.zeros((8, 8))
    Ga[np.ix_(_XZ, _YZ)] = 2.0 * m_r @ _S  # beta-rows: - rho Ip Omega' alpha (with alpha = -psi)
    return Ga


def disk_gyroscopic_acceleration(polar_kg_m2: float) -> np.ndarray:
    """Ga 4x4 of a rigid disk on (x, y, alpha, beta): Ga[beta, alpha] = -Ip (beta-row:
    Id beta'' - Ip Omega alpha' - Ip Omega' alpha = d/dt(Id beta' - Ip Omega alpha))."""
    Ga = np.zeros((4, 4))
    Ga[3, 2] = -polar_kg_m2
    return Ga


def disk_matrices(mass_kg: float, polar_kg_m2: float, transverse_kg_m2: float
                  ) -> tuple[np.ndarray, np.ndarray]:
    """(M, G) 4x4 of a rigid disk on node DOFs (x, y, alpha, beta)."""
    M = np.diag([mass_kg, mass_kg, transverse_kg_m2, transverse_kg_m2])
    G = np.zeros((4, 4))
    G[2, 3] = polar_kg_m2
    G[3, 2] = -polar_kg_m2
    return M, G
