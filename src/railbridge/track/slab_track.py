"""The slab-track builder: FE rails on fasteners on CRTS slab units and CA mortar solids.

* **Rails**: :func:`railbridge.track.builder.add_rail_nodes`, nodes at every fastener and
  ≤ ``rail_element_length_m`` in between.
* **Fasteners**: linear spring–dampers rail ↔ slab-top node (on the bridge) or rail ↔ rigid
  base (approach) in x, y, z, plus a roll spring of the rail to ground.
* **Slab and CA mortar**: incompatible-modes hexahedra (:mod:`railbridge.track.slab`); the
  mortar's bottom face is tied rigidly to the girder axis node at the same x (the concrete
  base is lumped into the girder, seed §4), so the girder needs a station at every mesh
  line; stiffness-proportional damping of the mortar, β = η / (2π · 50 Hz).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from railbridge.fem import GROUND, Dof, hexa_mass, hexa_stiffness
from railbridge.fem.parts import ModelParts, NodeKind
from railbridge.params.scenario import TrackConfig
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
from railbridge.track.slab import slab_mesh, slab_units

__all__ = ["MORTAR_REFERENCE_FREQUENCY_HZ", "SlabTrack"]

MORTAR_REFERENCE_FREQUENCY_HZ = 50.0


class SlabTrack(RailedTrack):
    """Builder of ``track.model = "slab"`` (module docstring; interface: ``TrackBuilder``)."""

    #: EN 1990 A2.4.4.2.1(4): not the ballasted deck-acceleration limit (direct fastening)
    BALLASTED = False

    #: Fitted to the counted DOFs of 1- and 3-span slab bridges (12,012 and 28,188); they
    #: predict the 50-span slab bridge's 408,324 to 0.01 %.
    DOFS_PER_BAY = (78.5, 12.2)

    @staticmethod
    def support_spec(track: TrackConfig) -> RailSupportSpec:
        """The fasteners, per rail seat."""
        return RailSupportSpec(
            spacing_m=track.fastener_spacing_m,
            vertical_stiffness_N_per_m=track.fastener_vertical_stiffness_N_per_m,
            vertical_damping_N_s_per_m=track.fastener_vertical_damping_N_s_per_m,
            lateral_stiffness_N_per_m=track.fastener_lateral_stiffness_N_per_m,
            lateral_damping_N_s_per_m=track.fastener_lateral_damping_N_s_per_m,
        )

    def __init__(self, track: TrackConfig, deck: DeckLine) -> None:
        self.track = track
        self.deck = deck
        base_top_z = deck.deck_z_m + track.base_thickness_m
        self.slabs = [
            slab_mesh(
                slab_units(start, deck.girder_length_m, track.slab_length_m, track.slab_joint_m),
                track.fastener_spacing_m,
                track_y_m=deck.track_y_m,
                rail_half_gauge_m=RAIL_HALF_GAUGE_M,
                width_m=track.slab_width_m,
                bottom_z_m=base_top_z,
                mortar_thickness_m=track.mortar_thickness_m,
                slab_thickness_m=track.slab_thickness_m,
            )
            for start in deck.girder_start_m
        ]
        slab_top_z = base_top_z + track.mortar_thickness_m + track.slab_thickness_m
        self.rail_axis_z_m = slab_top_z + rail_by_name(track.rail).centroid_above_foot_m
        extent = fe_extent(track, deck)
        self.wheel_range_m = extent.wheel_range_m
        on_bridge = np.concatenate([s.fastener_x_m for s in self.slabs])
        s = track.fastener_spacing_m
        lo, hi = extent.lo_m, extent.hi_m
        before = on_bridge.min() - s * np.arange(1, int((on_bridge.min() - lo) / s) + 1)
        after = on_bridge.max() + s * np.arange(1, int((hi - on_bridge.max()) / s) + 1)
        self.fastener_x_ground = np.concatenate(
            [before[before < deck.bridge_start_m], after[after > deck.bridge_end_m]]
        )
        supports = np.concatenate([on_bridge, self.fastener_x_ground])
        self.rail_x_m = rail_node_positions(
            np.concatenate([supports, [lo, hi]]), track.rail_element_length_m
        )
        self.rail_nodes: tuple[NDArray, NDArray] | None = None
        self.slab_ids: list[NDArray] = []
        self.rail_support = self.support_spec(track)

    def girder_stations(self, span: int) -> NDArray:
        """The mortar's bottom mesh lines on span ``span`` (each ties to a girder node)."""
        mesh = self.slabs[span]
        return mesh.nodes_m[mesh.bottom_nodes, 0]

    def add_nodes(self, parts: ModelParts) -> None:
        """Rail nodes (left, right), then the slab nodes span by span."""
        self.rail_nodes = add_rail_nodes(
            parts, self.rail_x_m, self.deck.track_y_m, self.rail_axis_z_m
        )
        self.slab_ids = [parts.add_nodes(sm.nodes_m, 3, NodeKind.SLAB) for sm in self.slabs]

    def add_elements(self, parts: ModelParts, girders: Girders) -> None:
        """Rails, slab and mortar solids tied to the girders, fasteners."""
        add_rail_elements(parts, self.track, self.rail_nodes)
        for sm, ids, gids, gx in zip(
            self.slabs, self.slab_ids, girders.node_ids, girders.x_m, strict=True
        ):
            self._add_solids(parts, sm, ids)
            bottom = ids[sm.bottom_nodes]
            parts.tie(gids[index_at(gx, parts.dm.coordinates(bottom)[:, 0])], bottom)
        self._add_fasteners(parts)

    def _add_solids(self, parts: ModelParts, sm, ids: NDArray) -> None:
        track = self.track
        conn = ids[sm.connectivity]
        coords = parts.dm.coordinates(conn.reshape(-1)).reshape(-1, 8, 3)
        e = np.where(sm.is_mortar, track.mortar_youngs_modulus_Pa, track.slab_youngs_modulus_Pa)
        nu = np.where(sm.is_mortar, track.mortar_poisson_ratio, track.slab_poisson_ratio)
        rho = np.where(sm.is_mortar, track.mortar_density_kg_per_m3, track.slab_density_kg_per_m3)
        ke = hexa_stiffness(coords, e, nu)
        dofs = parts.dm.node_dofs(conn).reshape(conn.shape[0], 24)
        parts.stiffness.append((ke, dofs))
        parts.mass.append((hexa_mass(coords, rho), dofs))
        beta_m = track.mortar_loss_factor / (2 * np.pi * MORTAR_REFERENCE_FREQUENCY_HZ)
        parts.damping.append((beta_m * ke[sm.is_mortar], dofs[sm.is_mortar]))

    def _add_fasteners(self, parts: ModelParts) -> None:
        track, dm = self.track, parts.dm
        for side, ids in enumerate(self.rail_nodes):
            fx = np.concatenate([sm.fastener_x_m for sm in self.slabs])
            top = np.concatenate(
                [
                    sids[sm.rail_top_nodes[side]]
                    for sm, sids in zip(self.slabs, self.slab_ids, strict=True)
                ]
            )
            r_on = ids[index_at(self.rail_x_m, fx)]
            r_off = ids[index_at(self.rail_x_m, self.fastener_x_ground)]
            for comp, kk, cc in (
                (
                    Dof.UX,
                    track.fastener_longitudinal_stiffness_N_per_m,
                    track.fastener_longitudinal_damping_N_s_per_m,
                ),
                (
                    Dof.UY,
                    track.fastener_lateral_stiffness_N_per_m,
                    track.fastener_lateral_damping_N_s_per_m,
                ),
                (
                    Dof.UZ,
                    track.fastener_vertical_stiffness_N_per_m,
                    track.fastener_vertical_damping_N_s_per_m,
                ),
            ):
                di = np.concatenate([dm.dofs(r_on, comp), dm.dofs(r_off, comp)])
                dj = np.concatenate([dm.dofs(top, comp), np.full(r_off.size, GROUND)])
                parts.add_springs(di, dj, kk, cc)
            rr = dm.dofs(np.concatenate([r_on, r_off]), Dof.RX)
            parts.add_springs(
                rr, np.full(rr.size, GROUND), track.fastener_roll_stiffness_N_m_per_rad
            )
