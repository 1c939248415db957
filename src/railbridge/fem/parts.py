"""A collector of nodes, element groups, supports and rigid links, shared by component builders.

Building a structure has two phases, because element assembly needs integer equation
numbers and those exist only once every node is known:

1. each component adds its nodes (:meth:`ModelParts.add_nodes`); the order in which nodes
   are added is the DOF numbering (:class:`railbridge.fem.dofmap.DofMap`), so components
   that lie along the track are added in track order to keep the matrices banded;
2. :meth:`ModelParts.freeze` builds the DOF map, then each component adds its element
   groups, fixed DOFs and rigid links, and :meth:`ModelParts.assemble` sums them into sparse
   matrices.

Element groups are summed in the order they are added (duplicates of a COO triplet list
are accumulated in order), so the same sequence of calls gives bit-identical matrices.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from railbridge.fem.assembly import assemble_groups
from railbridge.fem.beam import BeamSection, beam_mass, beam_stiffness
from railbridge.fem.constraints import Reduction, RigidLinks, build_reduction, rigid_links
from railbridge.fem.dofmap import DofMap, NodeSet
from railbridge.fem.springs import point_spring_matrices

__all__ = ["AssembledParts", "ModelParts", "NodeKind", "spring_group"]


class NodeKind:
    """Integer codes of the node groups of the track–bridge model (for modes and outputs).

    A new component reuses a group where its nodes play that part (a new track type's
    support bodies are ``SLEEPER``/``BALLAST``-like), or adds a code and a name here.
    """

    RAIL = 0
    SLAB = 1
    GIRDER = 2
    PIER = 3
    BEARING = 4
    SLEEPER = 5  # sleeper bodies and their rail seats (ballasted track)
    BALLAST = 6  # ballast blocks and their foundation points (ballasted track)
    NAMES = ("rail", "slab", "girder", "pier", "bearing", "sleeper", "ballast")


_Group = tuple[NDArray, NDArray]


def spring_group(dof_i: ArrayLike, dof_j: ArrayLike, coefficient: ArrayLike) -> _Group:
    """Element matrices and DOFs of 1-D springs (or dampers) i–j; j may be ground (−1).

    The matrices are c·[1, −1; −1, 1] (:func:`railbridge.fem.springs.point_spring_matrices`).
    """
    i = np.asarray(dof_i)
    c = np.broadcast_to(np.asarray(coefficient, dtype=float), np.shape(i))
    return point_spring_matrices(c), np.column_stack([i, np.asarray(dof_j)])


@dataclass(frozen=True)
class AssembledParts:
    """Sparse matrices (full DOFs) and the reduction of a finished :class:`ModelParts`."""

    dofmap: DofMap
    reduction: Reduction
    stiffness: sp.csr_array
    mass: sp.csr_array
    damping: sp.csr_array  # discrete dampers and material damping (no Rayleigh part)
    rayleigh_stiffness: sp.csr_array  # the elements that take Rayleigh damping
    rayleigh_mass: sp.csr_array
    node_kind: NDArray  # per node in DofMap order


@dataclass
class ModelParts:
    """Nodes, element groups, fixed DOFs and rigid links collected while building."""

    _sets: list[NodeSet] = field(default_factory=list)
    _kinds: list[NDArray] = field(default_factory=list)
    _next_id: int = 0
    dofmap: DofMap | None = None
    stiffness: list[_Group] = field(default_factory=list)
    mass: list[_Group] = field(default_factory=list)
    damping: list[_Group] = field(default_factory=list)
    rayleigh_stiffness: list[_Group] = field(default_factory=list)
    rayleigh_mass: list[_Group] = field(default_factory=list)
    fixed: list[NDArray] = field(default_factory=list)
    links: list[RigidLinks] = field(default_factory=list)

    # ---- phase 1: nodes
    def add_nodes(self, xyz: ArrayLike, dofs_per_node: int, kind: int) -> NDArray:
        """Add nodes at ``xyz`` (n, 3) with 3 or 6 DOF each; return their ids."""
        if self.dofmap is not None:
            raise RuntimeError("ModelParts: nodes are added before freeze()")
        xyz = np.atleast_2d(np.asarray(xyz, dtype=float))
        ids = self._next_id + np.arange(xyz.shape[0])
        self._next_id += xyz.shape[0]
        self._sets.append(NodeSet(ids, xyz, dofs_per_node))
        self._kinds.append(np.full(xyz.shape[0], kind))
        return ids

    def freeze(self) -> DofMap:
        """End phase 1: number the DOFs node by node in the order the nodes were added."""
        self.dofmap = DofMap.from_node_sets(self._sets)
        return self.dofmap

    # ---- phase 2: elements, supports, ties
    @property
    def dm(self) -> DofMap:
        """The DOF map (after :meth:`freeze`)."""
        if self.dofmap is None:
            raise RuntimeError("ModelParts: freeze() before adding elements")
        return self.dofmap

    def add_beams(
        self, node_ids: NDArray, up: NDArray, section: BeamSection, *, rayleigh: bool = False
    ) -> None:
        """3D beam elements between consecutive nodes of ``node_ids``.

        ``rayleigh`` marks elements whose mass and stiffness take the Rayleigh damping.
        """
        dm = self.dm
        conn = np.column_stack([node_ids[:-1], node_ids[1:]])
        x1 = dm.coordinates(conn[:, 0])
        x2 = dm.coordinates(conn[:, 1])
        dofs = dm.node_dofs(conn).reshape(conn.shape[0], 12)
        k = (beam_stiffness(x1, x2, up, section), dofs)
        m = (beam_mass(x1, x2, up, section), dofs)
        self.stiffness.append(k)
        self.mass.append(m)
        if rayleigh:
            self.rayleigh_stiffness.append(k)
            self.rayleigh_mass.append(m)

    def add_springs(
        self,
        dof_i: ArrayLike,
        dof_j: ArrayLike,
        stiffness: ArrayLike,
        damping: ArrayLike | None = None,
    ) -> None:
        """Spring–dampers between DOFs i and j (j = −1: ground); no damper if ``damping``
        is None."""
        self.stiffness.append(spring_group(dof_i, dof_j, stiffness))
        if damping is not None:
            self.damping.append(spring_group(dof_i, dof_j, damping))

    def fix(self, dofs: ArrayLike) -> None:
        """Fixed (zero) DOFs."""
        self.fixed.append(np.asarray(dofs, dtype=np.int64).ravel())

    def tie(self, master_ids: ArrayLike, slave_ids: ArrayLike) -> None:
        """Rigid links: each slave node follows its master node as a rigid body."""
        self.links.append(rigid_links(self.dm, master_ids, slave_ids))

    def assemble(self) -> AssembledParts:
        """Sum every group into CSR matrices and build the reduction (fixed DOFs, links)."""
        dm = self.dm
        n = dm.n_dofs
        reduction = build_reduction(
            n,
            fixed=np.concatenate(self.fixed) if self.fixed else np.empty(0, dtype=int),
            links=RigidLinks.concatenate(self.links) if self.links else None,
        )
        return AssembledParts(
            dofmap=dm,
            reduction=reduction,
            stiffness=assemble_groups(self.stiffness, n),
            mass=assemble_groups(self.mass, n),
            damping=assemble_groups(self.damping, n) if self.damping else sp.csr_array((n, n)),
            rayleigh_stiffness=assemble_groups(self.rayleigh_stiffness, n),
            rayleigh_mass=assemble_groups(self.rayleigh_mass, n),
            node_kind=np.concatenate(self._kinds),
        )
