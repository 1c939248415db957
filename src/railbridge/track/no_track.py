"""The builder of ``track.model = "none"``: no rails, fasteners or slab.

Wheels act on the girders' track line (girder axis plus a rigid offset to the deck at the
track position, :mod:`railbridge.solver.track_lines`); with no discrete rail supports the
solver needs no reduced track off the bridge.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from railbridge.fem.parts import ModelParts
from railbridge.params.scenario import TrackConfig
from railbridge.track.builder import DeckLine, Girders, fe_extent

__all__ = ["NoTrack"]


class NoTrack:
    """Builder of ``track.model = "none"`` (interface ``TrackBuilder``)."""

    rail_nodes = None
    rail_x_m = None
    rail_support = None

    def __init__(self, track: TrackConfig, deck: DeckLine) -> None:
        self.rail_axis_z_m = deck.deck_z_m
        self.wheel_range_m = fe_extent(track, deck).wheel_range_m

    def girder_stations(self, span: int) -> NDArray:
        """No station beyond the bridge's own."""
        return np.empty(0)

    def add_nodes(self, parts: ModelParts) -> None:
        """No nodes."""

    def add_elements(self, parts: ModelParts, girders: Girders) -> None:
        """No elements."""
