"""The bearings' part of the structure: one girder-side and one pier-side point per bearing.

Each bearing is a pair of 3-DOF points at the bearing's position: the girder-side point is
rigidly linked to the girder axis, the pier-side point to the pier top (or fixed: rigid
piers). Between them act linear springs in the restrained directions with the (damaged)
stiffness of :class:`railbridge.bearing.elements.BearingElement` (DESIGN §3.1), as one
labelled :class:`railbridge.fem.springs.PointSprings`; d = girder − pier, so F < 0 in z is
compression. Their dampers are kept out of the assembled damping so that the structure can
take a new bearing damping without being rebuilt (a speed sweep changes the loop law's
reference frequency only).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.bearing.elements import BearingElement
from railbridge.fem import Dof, PointSprings
from railbridge.fem.parts import ModelParts, NodeKind

__all__ = ["BearingPoints", "BearingSprings", "add_bearing_nodes", "add_bearing_springs"]


@dataclass(frozen=True)
class BearingPoints:
    """Node ids of the bearing points, in the order of the bearing elements."""

    elements: tuple[BearingElement, ...]
    girder_side: NDArray
    pier_side: NDArray


@dataclass(frozen=True)
class BearingSprings:
    """The bearings' springs (full DOFs), one per restrained direction of every bearing.

    ``labels`` like ``span1.fixed.z``; ``axis`` 0/1/2 for x/y/z; ``springs.dof_i`` on the
    girder side, ``springs.dof_j`` on the pier side.
    """

    labels: tuple[str, ...]
    axis: NDArray
    springs: PointSprings


def add_bearing_nodes(
    parts: ModelParts,
    elements: tuple[BearingElement, ...],
    x_m: NDArray,
    z_m: float,
) -> BearingPoints:
    """Two points per bearing at (x, lateral offset, z): girder side, then pier side."""
    g, p = [], []
    for el, x in zip(elements, x_m, strict=True):
        xyz = np.array([[x, el.lateral_offset_m, z_m]])
        g.append(parts.add_nodes(xyz, 3, NodeKind.BEARING)[0])
        p.append(parts.add_nodes(xyz, 3, NodeKind.BEARING)[0])
    return BearingPoints(elements, np.asarray(g, dtype=np.int64), np.asarray(p, dtype=np.int64))


def add_bearing_springs(
    parts: ModelParts,
    points: BearingPoints,
    girder_masters: NDArray,
    pier_masters: list[int | None],
) -> BearingSprings:
    """Rigid links of the points to their masters (``None``: pier side fixed) and the
    springs in the restrained directions (stiffness only; module docstring)."""
    dm = parts.dm
    labels, axes, dof_i, dof_j, k, c = [], [], [], [], [], []
    for el, g_id, p_id, master, pier in zip(
        points.elements,
        points.girder_side,
        points.pier_side,
        girder_masters,
        pier_masters,
        strict=True,
    ):
        parts.tie(int(master), np.array([g_id]))
        if pier is not None:
            parts.tie(pier, np.array([p_id]))
        else:
            parts.fix(dm.node_dofs(np.array([p_id])))
        for axis, comp in enumerate((Dof.UX, Dof.UY, Dof.UZ)):
            if not el.restrained[axis]:
                continue
            dg = int(dm.dofs(np.array([g_id]), comp)[0])
            dp = int(dm.dofs(np.array([p_id]), comp)[0])
            labels.append(f"{el.label}.{'xyz'[axis]}")
            axes.append(axis)
            dof_i.append(dg)
            dof_j.append(dp)
            k.append(el.stiffness_N_per_m[axis])
            c.append(el.damping_N_s_per_m[axis])
    parts.add_springs(np.asarray(dof_i, dtype=np.int64), np.asarray(dof_j, dtype=np.int64), k)
    springs = PointSprings(
        np.asarray(dof_i, dtype=np.int64),
        np.asarray(dof_j, dtype=np.int64),
        np.asarray(k, dtype=float),
        np.asarray(c, dtype=float),
    )
    return BearingSprings(tuple(labels), np.asarray(axes, dtype=np.int64), springs)
