"""The builder of ``track.model = "none"``: no rails, fasteners or slab.

Wheels act on the girders' track line (girder axis plus a rigid offset to the deck at the
track position, :mod:`railbridge.structure.track_lines`); with no discrete rail supports the
solver needs no reduced track off the bridge.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from railbridge.fem.parts import ModelParts
from railbridge.params.scenario import BridgeConfig, TrackConfig
from railbridge.track.builder import DeckLine, Girders, fe_extent

__all__ = ["TRACKLESS_GIRDER_ELEMENT_M", "NoTrack"]

#: Girder element length without track. The wheels load the girder itself, and a moving
#: point load's consistent nodal loads have a kink at every node it crosses: at speed v that
#: forces the girder at v / Δx and its harmonics, which with 1 m elements (56 Hz at
#: 200 km/h) lies inside the deck-acceleration band of EN 1990 and added 17 % to the
#: acceleration of verification.md's beam. With 0.25 m the crossing frequency is 4× higher,
#: above the band's filter (tests/validation/coupled/test_deck_acceleration.py).
TRACKLESS_GIRDER_ELEMENT_M = 0.25


class NoTrack:
    """Builder of ``track.model = "none"`` (interface ``TrackBuilder``)."""

    #: EN 1990 A2.4.4.2.1(4): not the ballasted deck-acceleration limit (a bare girder is
    #: taken as direct fastening)
    BALLASTED = False

    rail_nodes = None
    rail_x_m = None
    rail_support = None

    @staticmethod
    def check(track: TrackConfig) -> None:
        """Any layout: the wheels act on the girders, no FE approach is built."""

    @staticmethod
    def estimate_dofs(
        track: TrackConfig, bridge: BridgeConfig, deck: DeckLine, pier_nodes: int
    ) -> int:
        """Girder nodes every :data:`TRACKLESS_GIRDER_ELEMENT_M` (and 6 more a span), the
        piers' and two nodes for each of the four bearings of a span, 6 DOFs each."""
        per_span = math.ceil(bridge.girder_length_m / TRACKLESS_GIRDER_ELEMENT_M) + 6
        return 6 * (bridge.n_spans * per_span + pier_nodes + 4 * bridge.n_spans)

    @staticmethod
    def load_line(track: TrackConfig) -> tuple[float, str]:
        """The girder's elements."""
        return TRACKLESS_GIRDER_ELEMENT_M, "girder element (at most)"

    @staticmethod
    def wheel_start_m(track: TrackConfig, deck: DeckLine) -> None:
        """Anywhere: no FE approach."""
        return None

    def __init__(self, track: TrackConfig, deck: DeckLine) -> None:
        self.rail_axis_z_m = deck.deck_z_m
        self.wheel_range_m = fe_extent(track, deck).wheel_range_m
        self.deck = deck

    def girder_stations(self, span: int) -> NDArray:
        """Stations every :data:`TRACKLESS_GIRDER_ELEMENT_M` along the girder (module note)."""
        start, end = self.deck.girder_start_m[span], self.deck.girder_end_m[span]
        n = int(np.ceil((end - start) / TRACKLESS_GIRDER_ELEMENT_M))
        return np.linspace(start, end, n + 1)

    def add_nodes(self, parts: ModelParts) -> None:
        """No nodes."""

    def add_elements(self, parts: ModelParts, girders: Girders) -> None:
        """No elements."""
