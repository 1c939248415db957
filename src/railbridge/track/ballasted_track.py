"""The ballasted-track builder (Zhai's model, :mod:`railbridge.track.ballasted`).

The FE rails sit on pads at every sleeper; each sleeper is a rigid body (6-DOF node, pitch
and yaw fixed) carrying rail-seat points by rigid links; one ballast block (vertical only)
under each seat, shear springs between neighbouring blocks, and under each block a spring
to a foundation point: fixed ground off the bridge, a deck point rigidly linked to the
girder axis node at the same x on it (so the girder needs a station at every sleeper). FE
approach, buffer and clamped rail ends are as for slab track.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.fem.parts import ModelParts, NodeKind
from railbridge.params.scenario import TrackConfig
from railbridge.track.ballasted import (
    BallastedLayout,
    approach_sleeper_positions,
    ballasted_layout,
    ballasted_springs,
    sleeper_positions_on_girders,
)
from railbridge.track.builder import (
    RAIL_HALF_GAUGE_M,
    DeckLine,
    Girders,
    RailedTrack,
    RailSupportSpec,
    add_rail_elements,
    add_rail_nodes,
    fe_extent,
    index_at,
)
from railbridge.track.rail import rail_by_name, rail_node_positions

__all__ = ["BallastedNodes", "BallastedTrack"]


@dataclass(frozen=True)
class BallastedNodes:
    """Node ids of the ballasted track (side-major like :class:`BallastedLayout`)."""

    layout: BallastedLayout
    sleeper: NDArray  # (n,) sleeper bodies, by x
    seat: NDArray  # (2n,) rail seats (rigid-link slaves of the sleepers)
    ballast: NDArray  # (2n,) ballast blocks
    base: NDArray  # (2n,) foundation points: fixed ground, or deck points on a girder


class BallastedTrack(RailedTrack):
    """Builder of ``track.model = "ballasted"`` (module docstring; interface ``TrackBuilder``)."""

    #: EN 1990 A2.4.4.2.1(4): the deck-acceleration limit of ballasted track
    BALLASTED = True

    #: Fitted to the counted DOFs of 1- and 3-span ballasted bridges (8,598 and 17,922).
    DOFS_PER_BAY = (11.25, 9.5)

    @staticmethod
    def support_spec(track: TrackConfig) -> RailSupportSpec:
        """The pads, per rail seat (half a sleeper)."""
        b = track.ballast
        return RailSupportSpec(
            spacing_m=b.sleeper_spacing_m,
            vertical_stiffness_N_per_m=b.pad_vertical_stiffness_N_per_m,
            vertical_damping_N_s_per_m=b.pad_vertical_damping_N_s_per_m,
            lateral_stiffness_N_per_m=b.pad_lateral_stiffness_N_per_m,
            lateral_damping_N_s_per_m=b.pad_lateral_damping_N_s_per_m,
        )

    def __init__(self, track: TrackConfig, deck: DeckLine) -> None:
        self.track = track
        self.deck = deck
        b = track.ballast
        self.sleeper_x_bridge, self.sleeper_span = sleeper_positions_on_girders(
            deck.girder_start_m, deck.girder_length_m, b.sleeper_spacing_m
        )
        extent = fe_extent(track, deck)
        self.wheel_range_m = extent.wheel_range_m
        ground = approach_sleeper_positions(
            self.sleeper_x_bridge,
            b.sleeper_spacing_m,
            extent.lo_m,
            extent.hi_m,
            deck.bridge_start_m,
            deck.bridge_end_m,
        )
        self.layout = ballasted_layout(
            np.concatenate([self.sleeper_x_bridge, ground]),
            np.concatenate([self.sleeper_span, np.full(ground.size, -1)]),
            track_y_m=deck.track_y_m,
            rail_half_gauge_m=RAIL_HALF_GAUGE_M,
            deck_z_m=deck.deck_z_m,
            ballast_depth_m=b.ballast_depth_m,
            sleeper_height_m=b.sleeper_height_m,
            rail_centroid_above_foot_m=rail_by_name(track.rail).centroid_above_foot_m,
        )
        self.rail_axis_z_m = self.layout.rail_axis_z_m
        self.rail_x_m = rail_node_positions(
            np.concatenate([self.layout.sleeper_x_m, [extent.lo_m, extent.hi_m]]),
            track.rail_element_length_m,
        )
        self.rail_nodes: tuple[NDArray, NDArray] | None = None
        self.nodes: BallastedNodes | None = None
        self.rail_support = self.support_spec(track)

    def girder_stations(self, span: int) -> NDArray:
        """The sleepers on span ``span`` (each deck point of the bed ties to a station)."""
        return self.sleeper_x_bridge[self.sleeper_span == span]

    def add_nodes(self, parts: ModelParts) -> None:
        """Rails, then sleepers (6 DOF), rail seats, ballast blocks and foundation points."""
        self.rail_nodes = add_rail_nodes(
            parts, self.rail_x_m, self.deck.track_y_m, self.rail_axis_z_m
        )
        lay = self.layout
        self.nodes = BallastedNodes(
            layout=lay,
            sleeper=parts.add_nodes(lay.sleeper_xyz_m, 6, NodeKind.SLEEPER),
            seat=parts.add_nodes(lay.seat_xyz_m, 3, NodeKind.SLEEPER),
            ballast=parts.add_nodes(lay.ballast_xyz_m, 3, NodeKind.BALLAST),
            base=parts.add_nodes(lay.base_xyz_m, 3, NodeKind.BALLAST),
        )

    def add_elements(self, parts: ModelParts, girders: Girders) -> None:
        """Rails, sleeper and block masses, their constraints and ties, all spring groups."""
        add_rail_elements(parts, self.track, self.rail_nodes)
        dm, b, nodes, n = parts.dm, self.track.ballast, self.nodes, self.layout.n_sleepers
        # Sleepers: rigid bodies with a lumped mass and roll inertia at the centroid. Pitch
        # and yaw are not in Zhai's model and would have no inertia here: fixed.
        sdofs = dm.node_dofs(nodes.sleeper)
        ms = np.zeros((n, 6, 6))
        ms[:, [0, 1, 2], [0, 1, 2]] = b.sleeper_mass_kg
        ms[:, 3, 3] = b.sleeper_roll_inertia_kg_m2
        parts.mass.append((ms, sdofs))
        parts.fix(sdofs[:, 4:])
        parts.tie(nodes.sleeper[np.arange(2 * n) % n], nodes.seat)
        # ballast blocks move vertically only (Zhai, Wang & Lin 2004)
        bdofs = dm.node_dofs(nodes.ballast)
        parts.mass.append((np.tile(b.ballast_block_mass_kg * np.eye(3), (2 * n, 1, 1)), bdofs))
        parts.fix(bdofs[:, :2])
        self._add_foundation(parts, girders)
        at = index_at(self.rail_x_m, self.layout.sleeper_x_m)
        sets = {
            "rail": np.concatenate([r[at] for r in self.rail_nodes]),
            "sleeper": nodes.sleeper,
            "seat": nodes.seat,
            "ballast": nodes.ballast,
            "base": nodes.base,
        }
        for g in ballasted_springs(self.layout, b):
            di = dm.dofs(sets[g.set_i][g.index_i], g.component_i)
            dj = dm.dofs(sets[g.set_j][g.index_j], g.component_j)
            parts.add_springs(di, dj, g.stiffness, g.damping)

    def _add_foundation(self, parts: ModelParts, girders: Girders) -> None:
        """Foundation points: rigid ground off the bridge; on a girder, deck points tied to
        the girder axis node at the same x, as the slab's mortar is."""
        dm, base = parts.dm, self.nodes.base
        span = self.layout.seat_span
        parts.fix(dm.node_dofs(base[span < 0]))
        for k, (gids, gx) in enumerate(zip(girders.node_ids, girders.x_m, strict=True)):
            pts = base[span == k]
            px = dm.coordinates(pts)[:, 0]
            at = index_at(gx, px)
            if pts.size and not np.allclose(gx[np.minimum(at, gx.size - 1)], px, atol=1e-9):
                raise RuntimeError("ballasted track: a deck point has no girder station at its x")
            parts.tie(gids[at], pts)
