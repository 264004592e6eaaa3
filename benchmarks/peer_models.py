"""The rotors of the ROSS peer comparison, built once in turbodyn and once in ROSS.

Each case is a pair of builders: ``turbodyn_<case>()`` returns a `turbodyn.model.Model` built
from `turbodyn.model.components` (no TOML, so the comparison does not depend on the loader),
``ross_<case>()`` returns a `ross.Rotor` with the same data. ROSS is imported lazily, inside the
ROSS builders only, so this module imports in an environment without ROSS.

Node numbering: turbodyn node n (1-based) is ROSS node n - 1.

Cases
-----
seed            3 Timoshenko elements 33/39/33 mm, solid 11 mm, steel rho 7860, E 200 GPa,
                G = E / 2.6 (nu = 0.3); compressor disk at node 1, turbine disk at node 4;
                linear bearings kxx = kyy = 1 MN/m, cxx = cyy = 100 N s/m at nodes 2 and 3.
ross_example    `ross.rotor_example()`: 6 elements of 0.25 m, solid 50 mm, ROSS steel
                (rho 7810, E 211 GPa, G 81.2 GPa); disks 70 mm wide, bore 50 mm, outer 280 mm at
                ROSS nodes 2 and 4; bearings kxx = 1 MN/m, kyy = 0.8 MN/m (anisotropic), no damping.
ross_example_cc `rotor_example()` geometry with anisotropic, cross-coupled bearings:
                K = [[1e6, 2e5], [-2.5e5, 0.8e6]] N/m, C = [[300, 20], [20, 150]] N s/m at both
                ends,
                plus a 2 kg point mass at turbodyn node 4 (a massless-inertia DiskElement in ROSS);
                exercises the kxy / kyx / cxy signs and point masses.
"""
from __future__ import annotations

import numpy as np

from turbodyn.model.components import (
    Disk,
    Gravity,
    LinearBearing,
    Material,
    Model,
    PointMass,
    ShaftSection,
    Unbalance,
)

# --------------------------------------------------------------------------------------------
# data
SEED_STEEL = {"rho": 7860.0, "E": 200e9, "G": 200e9 / 2.6}
SEED_LENGTHS_M = (0.033, 0.039, 0.033)
SEED_D_M = 0.011
SEED_DISKS = (  # (name, turbodyn node, m, Ip, It)
    ("compressor", 1, 0.118, 44e-6, 32.7e-6),
    ("turbine", 4, 0.326, 81e-6, 77e-6),
)
SEED_BEARING_NODES = (2, 3)
SEED_K_N_M = 1e6
SEED_C_N_S_M = 100.0
SEED_UNBALANCE_OFFSET_M = 5e-6  # same offset on both disks, phase 0 (dissertation eq. 2.2)

ROSS_STEEL = {"rho": 7810.0, "E": 211e9, "G": 81.2e9}  # ross.materials.steel
EX_N_EL, EX_L_M, EX_D_M = 6, 0.25, 0.05
EX_DISK_NODES = (3, 5)  # turbodyn nodes (ROSS nodes 2 and 4)
EX_DISK_WIDTH_M, EX_DISK_ID_M, EX_DISK_OD_M = 0.07, 0.05, 0.28
EX_BEARING_NODES = (1, 7)
EX_K = np.array([[1e6, 0.0], [0.0, 0.8e6]])
EX_C = np.zeros((2, 2))
CC_K = np.array([[1e6, 2e5], [-2.5e5, 0.8e6]])
CC_C = np.array([[300.0, 20.0], [20.0, 150.0]])
CC_POINT_MASS = (4, 2.0)  # (turbodyn node, kg)


def disk_from_geometry(rho: float, width: float, i_d: float, o_d: float
                       ) -> tuple[float, float, float]:
    """(m, Ip, Id) of a uniform annular disk, as ROSS `DiskElement.from_geometry`.

    m = rho pi w (Do^2 - Di^2) / 4, Ip = m (Do^2 + Di^2) / 8, Id = Ip / 2 + m w^2 / 12.
    """
    m = rho * np.pi * width * (o_d**2 - i_d**2) / 4.0
    ip = m * (o_d**2 + i_d**2) / 8.0
    return m, ip, 0.5 * ip + m * width**2 / 12.0


def _iso(k: float) -> np.ndarray:
    return k * np.eye(2)


# --------------------------------------------------------------------------------------------
# turbodyn builders
def turbodyn_seed(shear_coefficient: str | float = "cowper") -> Model:
    steel = Material("steel", SEED_STEEL["rho"], SEED_STEEL["E"], SEED_STEEL["G"])
    sections = tuple(ShaftSection(L, SEED_D_M, 0.0, steel, 1) for L in SEED_LENGTHS_M)
    disks = tuple(Disk(n, node, m, ip, it) for n, node, m, ip, it in SEED_DISKS)
    bearings = tuple(LinearBearing(f"B{i + 1}", node, _iso(SEED_K_N_M), _iso(SEED_C_N_S_M))
                     for i, node in enumerate(SEED_BEARING_NODES))
    unb = tuple(Unbalance(n, n, m * SEED_UNBALANCE_OFFSET_M, 0.0) for n, _, m, _, _ in SEED_DISKS)
    return Model("seed_linear", sections, disks, (), bearings, unb, Gravity(enabled=False),
                 shear_coefficient=shear_coefficient,
                 description="seed rotor on linear bearings k = 1 MN/m, c = 100 N s/m")


def _turbodyn_example(name: str, K: np.ndarray, C: np.ndarray, point_mass=None) -> Model:
    steel = Material("ross_steel", ROSS_STEEL["rho"], ROSS_STEEL["E"], ROSS_STEEL["G"])
    sections = (ShaftSection(EX_N_EL * EX_L_M, EX_D_M, 0.0, steel, EX_N_EL),)
    m, ip, idd = disk_from_geometry(ROSS_STEEL["rho"], EX_DISK_WIDTH_M, EX_DISK_ID_M, EX_DISK_OD_M)
    disks = tuple(Disk(f"disk{i}", node, m, ip, idd) for i, node in enumerate(EX_DISK_NODES))
    bearings = tuple(LinearBearing(f"B{i}", node, K.copy(), C.copy())
                     for i, node in enumerate(EX_BEARING_NODES))
    pms = () if point_mass is None else (PointMass("pm", point_mass[0], point_mass[1]),)
    return Model(name, sections, disks, pms, bearings, (), Gravity(enabled=False))


def turbodyn_ross_example() -> Model:
    return _turbodyn_example("ross_rotor_example", EX_K, EX_C)


def turbodyn_ross_example_cc() -> Model:
    return _turbodyn_example("ross_rotor_example_cc", CC_K, CC_C, CC_POINT_MASS)


# --------------------------------------------------------------------------------------------
# ROSS builders (ROSS nodes = turbodyn nodes - 1)
def _ross_bearing(rs, node: int, K: np.ndarray, C: np.ndarray):
    return rs.BearingElement(n=node - 1, kxx=K[0, 0], kxy=K[0, 1], kyx=K[1, 0], kyy=K[1, 1],
                             cxx=C[0, 0], cxy=C[0, 1], cyx=C[1, 0], cyy=C[1, 1])


def ross_seed():
    import ross as rs

    steel = rs.Material(name="seed_steel", rho=SEED_STEEL["rho"], E=SEED_STEEL["E"],
                        G_s=SEED_STEEL["G"])
    shafts = [rs.ShaftElement(L=L, idl=0.0, odl=SEED_D_M, material=steel, shear_effects=True,
                              rotary_inertia=True, gyroscopic=True) for L in SEED_LENGTHS_M]
    disks = [rs.DiskElement(n=node - 1, m=m, Id=it, Ip=ip, tag=n)
             for n, node, m, ip, it in SEED_DISKS]
    bearings = [_ross_bearing(rs, node, _iso(SEED_K_N_M), _iso(SEED_C_N_S_M))
                for node in SEED_BEARING_NODES]
    return rs.Rotor(shafts, disks, bearings)


def _ross_example(K: np.ndarray, C: np.ndarray, point_mass=None):
    import ross as rs
    from ross.materials import steel

    shafts = [rs.ShaftElement(EX_L_M, 0.0, EX_D_M, material=steel, shear_effects=True,
                              rotary_inertia=True, gyroscopic=True) for _ in range(EX_N_EL)]
    disks = [rs.DiskElement.from_geometry(n=node - 1, material=steel, width=EX_DISK_WIDTH_M,
                                          i_d=EX_DISK_ID_M, o_d=EX_DISK_OD_M)
             for node in EX_DISK_NODES]
    bearings = [_ross_bearing(rs, node, K, C) for node in EX_BEARING_NODES]
    if point_mass is not None:
        # ROSS point masses sit on bearing-linked nodes only; on a shaft node a DiskElement
        # with Ip = Id = 0 is the same lumped mass
        disks.append(rs.DiskElement(n=point_mass[0] - 1, m=point_mass[1], Id=0.0, Ip=0.0,
                                    tag="pm"))
    return rs.Rotor(shafts, disks, bearings)


def ross_ross_example():
    import ross as rs

    return rs.rotor_example()  # the library's own factory: the data above must reproduce it


def ross_ross_example_cc():
    return _ross_example(CC_K, CC_C, CC_POINT_MASS)


CASES = {
    "seed": (turbodyn_seed, ross_seed),
    "ross_example": (turbodyn_ross_example, ross_ross_example),
    "ross_example_cc": (turbodyn_ross_example_cc, ross_ross_example_cc),
}
