"""Shared finite-element machinery: DOF maps, element matrices, assembly, constraints, modes,
and a dense Newmark integrator for small batched systems.

Element kernels are pure functions of arrays, vectorised over elements
(``(n_el, m, m)`` outputs); the DOF map turns node labels into integer equation numbers once;
assembly goes from element matrices and integer connectivity to CSR in one step.
"""

from railbridge.fem.assembly import SparsityPattern, assemble, assemble_groups, assemble_vector
from railbridge.fem.beam import (
    BeamSection,
    beam_axes,
    beam_local_mass,
    beam_local_stiffness,
    beam_mass,
    beam_stiffness,
    beam_to_global,
)
from railbridge.fem.constraints import Reduction, RigidLinks, build_reduction, rigid_links
from railbridge.fem.damping import (
    first_modes_of_kind,
    rayleigh_coefficients,
    rayleigh_damping_ratio,
    rayleigh_for_modes,
    rayleigh_matrix,
)
from railbridge.fem.dofmap import (
    BEAM_COMPONENTS,
    SOLID_COMPONENTS,
    Dof,
    DofMap,
    NodeSet,
    expand_free,
    free_dofs,
)
from railbridge.fem.hexa import (
    HexFormulation,
    box_mesh,
    hexa_jacobian_determinants,
    hexa_mass,
    hexa_stiffness,
    hexa_strains,
    hexa_volume,
    isotropic_elasticity,
)
from railbridge.fem.modal import (
    Modes,
    direction_fractions,
    energy_fractions,
    lowest_modes,
    modes_near,
)
from railbridge.fem.newmark import NewmarkHistory, newmark_linear
from railbridge.fem.springs import (
    GROUND,
    PointSprings,
    directional_spring_matrices,
    point_spring_matrices,
)

__all__ = [
    "BEAM_COMPONENTS",
    "GROUND",
    "SOLID_COMPONENTS",
    "BeamSection",
    "Dof",
    "DofMap",
    "HexFormulation",
    "Modes",
    "NewmarkHistory",
    "NodeSet",
    "PointSprings",
    "Reduction",
    "RigidLinks",
    "SparsityPattern",
    "assemble",
    "assemble_groups",
    "assemble_vector",
    "beam_axes",
    "beam_local_mass",
    "beam_local_stiffness",
    "beam_mass",
    "beam_stiffness",
    "beam_to_global",
    "box_mesh",
    "build_reduction",
    "direction_fractions",
    "directional_spring_matrices",
    "energy_fractions",
    "expand_free",
    "first_modes_of_kind",
    "free_dofs",
    "hexa_jacobian_determinants",
    "hexa_mass",
    "hexa_stiffness",
    "hexa_strains",
    "hexa_volume",
    "isotropic_elasticity",
    "lowest_modes",
    "modes_near",
    "newmark_linear",
    "point_spring_matrices",
    "rayleigh_coefficients",
    "rayleigh_damping_ratio",
    "rayleigh_for_modes",
    "rayleigh_matrix",
    "rigid_links",
]
