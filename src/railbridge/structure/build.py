"""The coupled track–bridge FE model: a short dispatch over the component builders.

This is the coupling layer of DESIGN §4: the one place that sees the track, the bridge and
the bearing records together and ties them into one sparse linear system

    M ü + C u̇ + K u = f(t)

in full DOFs (fixed supports and rigid links are removed by the reduction it returns). Each
part is built by its own builder, in two phases (:mod:`railbridge.fem.parts`): nodes
(girders, track, piers, bearing points — the DOF numbering), then elements (girders and
piers, bearings, track).

* **Track** by ``track.model``, through :data:`TRACK_BUILDERS`: ``"slab"``
  (:mod:`railbridge.track.slab_track`: rails on fasteners on slab and mortar solids),
  ``"ballasted"`` (:mod:`railbridge.track.ballasted_track`: Zhai's sleepers and ballast),
  ``"none"`` (:mod:`railbridge.track.no_track`: wheels act on the girders' track line).
  Rails of both railed types run over the bridge and an FE approach of
  ``fe_approach_length_m`` + ``fe_buffer_length_m`` beyond each end, clamped at their far
  ends (:mod:`railbridge.track.builder`); the rest of the run is handled by the coupled
  solver's reduced track.
* **Girders and piers**: :mod:`railbridge.bridge.builder`.
* **Bearings**: one point pair per bearing (:mod:`railbridge.bearing.builder`), springs in
  the restrained directions with the (damaged) stiffness and damping of
  :func:`railbridge.bearing.bearing_elements`.
* **Damping**: fastener, pad/ballast and bearing dampers; the mortar's stiffness-proportional
  damping; Rayleigh damping α M + β K of the girders and piers only
  (:mod:`railbridge.structure.model`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from railbridge.bearing import BearingElement, GirderEnd
from railbridge.bearing.builder import BearingSprings, add_bearing_nodes, add_bearing_springs
from railbridge.bridge.builder import (
    BridgeNodes,
    add_bridge_elements,
    add_girder_nodes,
    add_pier_nodes,
)
from railbridge.bridge.girder import SpanGeometry, span_geometry
from railbridge.fem import DofMap, Reduction, assemble_groups
from railbridge.fem.parts import ModelParts, spring_group
from railbridge.params.scenario import BridgeConfig, TrackConfig, TrackModel
from railbridge.track.ballasted_track import BallastedNodes, BallastedTrack
from railbridge.track.builder import DeckLine, Girders, RailSupportSpec
from railbridge.track.no_track import NoTrack
from railbridge.track.slab_track import SlabTrack

__all__ = [
    "TRACK_BUILDERS",
    "FullModel",
    "TrackRails",
    "assemble_full_model",
]

#: One builder class per track type (interface: :class:`railbridge.track.builder.TrackBuilder`).
TRACK_BUILDERS = {
    TrackModel.SLAB: SlabTrack,
    TrackModel.BALLASTED: BallastedTrack,
    TrackModel.NONE: NoTrack,
}


@dataclass(frozen=True)
class TrackRails:
    """One track of the deck: its rails' node ids (left, right, by x; None without rails),
    their x, the track centre's lateral offset from the girder axis."""

    rail_nodes: tuple[NDArray, NDArray] | None
    rail_x_m: NDArray | None
    track_y_m: float


@dataclass(frozen=True)
class FullModel:
    """Assembled full-DOF matrices and the bookkeeping the reduced model and outputs need."""

    dofmap: DofMap
    reduction: Reduction
    stiffness: sp.csr_array  # full DOFs, without Rayleigh damping
    mass: sp.csr_array
    track_damping: sp.csr_array  # fasteners or pads/ballast/subgrade, mortar (no bearings)
    bridge_stiffness: sp.csr_array  # girder + pier elements only (Rayleigh part)
    bridge_mass: sp.csr_array
    node_kind: NDArray  # per node in DofMap order
    geometry: SpanGeometry
    rail_nodes: tuple[NDArray, NDArray] | None  # node ids of left and right rail, by x
    rail_x_m: NDArray | None
    girder_nodes: tuple[NDArray, ...]  # per span, node ids by x
    girder_x_m: tuple[NDArray, ...]
    bearings: BearingSprings
    track_y_m: float
    rail_axis_z_m: float
    wheel_range_m: tuple[float, float]
    rail_support: RailSupportSpec | None  # discrete rail supports (None: no rails)
    ballasted: BallastedNodes | None = None  # ballasted track only (track 1's)
    #: every track on the deck, track 1 first (its rails are also ``rail_nodes``, …)
    tracks: tuple[TrackRails, ...] = ()

    def bearing_damping_matrix(self, damping_N_s_per_m: NDArray | None = None) -> sp.csr_array:
        """Full-DOF damping of the bearing dampers (default: their own coefficients).

        The bearing points carry no other damper, so ``track_damping`` plus this matrix is
        exact entry by entry (the sum the first version assembled in one go).
        """
        b = self.bearings.springs
        c = b.damping_N_s_per_m if damping_N_s_per_m is None else damping_N_s_per_m
        return assemble_groups([spring_group(b.dof_i, b.dof_j, c)], self.dofmap.n_dofs)


def _bearing_anchors(
    geo: SpanGeometry, bearings: tuple[BearingElement, ...]
) -> tuple[NDArray, list[int]]:
    """x of every bearing and the index of the pier under it (entry end: pier k, exit: k+1)."""
    x, pier = [], []
    for el in bearings:
        k = el.span - 1
        entry = el.end is GirderEnd.ENTRY
        x.append(geo.entry_bearing_m[k] if entry else geo.exit_bearing_m[k])
        pier.append(k if entry else k + 1)
    return np.asarray(x, dtype=float), pier


def assemble_full_model(
    track: TrackConfig,
    bridge: BridgeConfig,
    bearings: tuple[BearingElement, ...],
    track_offsets_m: tuple[float, ...] | None = None,
) -> FullModel:
    """Build and assemble the track–bridge model in full DOFs (see module docstring).

    ``track_offsets_m``: the lateral offset of every track the deck carries (default: the
    one track at ``bridge.track_offset_m``); each is built by the same track builder, its
    slab or ballast tied to the girders at its own stations.
    """
    geo = span_geometry(bridge)
    offsets = (bridge.track_offset_m,) if track_offsets_m is None else tuple(track_offsets_m)
    builders = [
        TRACK_BUILDERS[track.model](
            track, DeckLine(geo.girder_start_m, geo.girder_end_m, bridge.girder_length_m, y)
        )
        for y in offsets
    ]
    track_part = builders[0]
    parts = ModelParts()
    # phase 1: nodes (their order is the DOF numbering)
    stations = [
        np.concatenate([b.girder_stations(k) for b in builders]) for k in range(bridge.n_spans)
    ]
    girder_ids, girder_x = add_girder_nodes(parts, geo, stations)
    for builder in builders:
        builder.add_nodes(parts)
    nodes = BridgeNodes(girder_ids, girder_x, add_pier_nodes(parts, geo, bridge))
    bearing_x, bearing_pier = _bearing_anchors(geo, bearings)
    points = add_bearing_nodes(parts, bearings, bearing_x, geo.bearing_z_m)
    parts.freeze()
    # phase 2: elements, supports, ties
    add_bridge_elements(parts, bridge, nodes)
    bearing_springs = add_bearing_springs(
        parts,
        points,
        np.array(
            [
                nodes.girder_node_at(el.span - 1, x)
                for el, x in zip(bearings, bearing_x, strict=True)
            ]
        ),
        [nodes.pier_top(p) for p in bearing_pier],
    )
    for builder in builders:
        builder.add_elements(parts, Girders(girder_ids, girder_x))
    asm = parts.assemble()
    return FullModel(
        dofmap=asm.dofmap,
        reduction=asm.reduction,
        stiffness=asm.stiffness,
        mass=asm.mass,
        track_damping=asm.damping,
        bridge_stiffness=asm.rayleigh_stiffness,
        bridge_mass=asm.rayleigh_mass,
        node_kind=asm.node_kind,
        geometry=geo,
        rail_nodes=track_part.rail_nodes,
        rail_x_m=track_part.rail_x_m,
        girder_nodes=girder_ids,
        girder_x_m=girder_x,
        bearings=bearing_springs,
        track_y_m=bridge.track_offset_m,
        rail_axis_z_m=track_part.rail_axis_z_m,
        wheel_range_m=track_part.wheel_range_m,
        rail_support=track_part.rail_support,
        # only the ballasted builder has support bodies that tests and outputs address
        ballasted=getattr(track_part, "nodes", None),
        tracks=tuple(
            TrackRails(b.rail_nodes, b.rail_x_m, y) for b, y in zip(builders, offsets, strict=True)
        ),
    )
