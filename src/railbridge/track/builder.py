"""What every track builder shares: the deck it sits on, its FE rails, and what it tells the solver.

A track type is one builder class (``SlabTrack`` in :mod:`railbridge.track.slab_track`,
``BallastedTrack`` in :mod:`railbridge.track.ballasted_track`, ``NoTrack`` in
:mod:`railbridge.track.no_track`) with the interface of :class:`TrackBuilder`; the coupling
layer (:mod:`railbridge.structure.build`) picks one through its table by ``track.model``.
The builder is made from the track record and the :class:`DeckLine`, tells the bridge
where the girder needs stations, adds its nodes, then its elements, and reports the rails
the wheels run on and the rail-support values the solver's reduced track needs.

Before anything is built, the builder *class* answers what a run's checks ask of its track
type (``railbridge scenario check``, :mod:`railbridge.solver.preflight`): :meth:`check`
refuses a layout it cannot build, :meth:`estimate_dofs` its share of the structure's
size, :meth:`load_line` the element the wheels' loads run along, :meth:`wheel_start_m` where a
wheel may start. :class:`RailedTrack` holds these for the track types with FE rails.

FE rails (both track types with rails): two 3D beams at y = track ± :data:`RAIL_HALF_GAUGE_M`
over the bridge and an FE approach of ``fe_approach_length_m`` + ``fe_buffer_length_m``
beyond each end, clamped at their far ends; wheels use them only inside the approach
(:func:`fe_extent`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from railbridge.errors import InputError
from railbridge.fem.parts import ModelParts, NodeKind
from railbridge.params.scenario import BridgeConfig, TrackConfig
from railbridge.track.rail import rail_beam_section, rail_by_name

__all__ = [
    "RAIL_HALF_GAUGE_M",
    "DeckLine",
    "FeExtent",
    "Girders",
    "RailSupportSpec",
    "RailedTrack",
    "TrackBuilder",
    "add_rail_elements",
    "add_rail_nodes",
    "fe_extent",
    "index_at",
]

#: Lateral position of the rail axes from the track centre: the nominal contact points of
#: the rolling circles (parameters.md §1), so contact forces act on the rail axis line.
RAIL_HALF_GAUGE_M = 0.7465


@dataclass(frozen=True)
class DeckLine:
    """Where the track lies: girder extents along x, the track's lateral offset, deck level."""

    girder_start_m: NDArray  # (n_spans,)
    girder_end_m: NDArray
    girder_length_m: float
    track_y_m: float
    deck_z_m: float = 0.0

    @property
    def bridge_start_m(self) -> float:
        """x of the first girder's start."""
        return float(self.girder_start_m[0])

    @property
    def bridge_end_m(self) -> float:
        """x of the last girder's end."""
        return float(self.girder_end_m[-1])


@dataclass(frozen=True)
class Girders:
    """Girder axis stations the track ties to: per span, node ids and their x, by x."""

    node_ids: tuple[NDArray, ...]
    x_m: tuple[NDArray, ...]


@dataclass(frozen=True)
class RailSupportSpec:
    """Discrete rail supports of a track, per rail: spacing and stiffness/damping per support.

    The solver smears them into a beam on an elastic foundation for the reduced track off
    the FE window (:mod:`railbridge.track.reduced`).
    """

    spacing_m: float
    vertical_stiffness_N_per_m: float
    vertical_damping_N_s_per_m: float
    lateral_stiffness_N_per_m: float
    lateral_damping_N_s_per_m: float


@dataclass(frozen=True)
class FeExtent:
    """FE rail extent: ``wheel_range_m`` the wheels use; rails end at ``lo_m``/``hi_m``."""

    wheel_range_m: tuple[float, float]
    lo_m: float
    hi_m: float


def fe_extent(track: TrackConfig, deck: DeckLine) -> FeExtent:
    """The FE approach beyond each bridge end and the clamped buffer beyond it."""
    wheel_range = (
        deck.bridge_start_m - track.fe_approach_length_m,
        deck.bridge_end_m + track.fe_approach_length_m,
    )
    return FeExtent(
        wheel_range,
        wheel_range[0] - track.fe_buffer_length_m,
        wheel_range[1] + track.fe_buffer_length_m,
    )


class TrackBuilder(Protocol):
    """The interface of a track type's builder (module docstring).

    After :meth:`add_nodes`: ``rail_nodes`` (left, right rail node ids by x, or None for no
    rails) and ``rail_x_m``. Always: ``rail_axis_z_m`` (height of the line the wheels act
    on), ``wheel_range_m`` and ``rail_support`` (None without discrete rail supports).
    """

    rail_nodes: tuple[NDArray, NDArray] | None
    rail_x_m: NDArray | None
    rail_axis_z_m: float
    wheel_range_m: tuple[float, float]
    rail_support: RailSupportSpec | None
    #: the track carries ballast (EN 1990 A2.4.4.2.1(4): deck acceleration ≤ 3.5 m/s², else 5)
    BALLASTED: bool

    def __init__(self, track: TrackConfig, deck: DeckLine) -> None: ...

    # ---- before the build (class level): what a run's checks need of the track type

    @staticmethod
    def check(track: TrackConfig) -> None:
        """Refuse a layout this track type cannot build (``InputError``, one line)."""
        ...

    @staticmethod
    def estimate_dofs(
        track: TrackConfig, bridge: BridgeConfig, deck: DeckLine, pier_nodes: int
    ) -> int:
        """Structural DOFs of the whole model with this track (``pier_nodes``: the piers'
        node count, for a formula that does not already hold it)."""
        ...

    @staticmethod
    def load_line(track: TrackConfig) -> tuple[float, str]:
        """The longest element of the line the loads run along, and its name in messages."""
        ...

    @staticmethod
    def wheel_start_m(track: TrackConfig, deck: DeckLine) -> float | None:
        """The first x where a wheel may stand on the FE model (None: anywhere)."""
        ...

    # ---- the build

    def girder_stations(self, span: int) -> NDArray:
        """x positions where span ``span`` needs a girder node (the track ties there)."""
        ...

    def add_nodes(self, parts: ModelParts) -> None:
        """Phase 1: add the track's nodes."""
        ...

    def add_elements(self, parts: ModelParts, girders: Girders) -> None:
        """Phase 2: add the track's elements, supports and ties to the girders."""
        ...


class RailedTrack:
    """What the track types with FE rails share before the build (module docstring).

    A subclass gives :meth:`support_spec` (its discrete rail supports) and
    :attr:`DOFS_PER_BAY`: the structural DOFs besides the two rails' 12 per rail node, per
    support bay on the bridge and off it, fitted to counted models.
    """

    DOFS_PER_BAY: tuple[float, float]

    @staticmethod
    def support_spec(track: TrackConfig) -> RailSupportSpec:
        """The rail supports of this track type, per rail."""
        raise NotImplementedError

    @staticmethod
    def check(track: TrackConfig) -> None:
        """The FE blend must fit in the FE approach."""
        if track.fe_blend_length_m > track.fe_approach_length_m:
            raise InputError(
                f"[track] fe_blend_length_m = {track.fe_blend_length_m} exceeds "
                f"fe_approach_length_m = {track.fe_approach_length_m}; allowed: "
                "fe_blend_length_m <= fe_approach_length_m"
            )

    @classmethod
    def estimate_dofs(
        cls, track: TrackConfig, bridge: BridgeConfig, deck: DeckLine, pier_nodes: int
    ) -> int:
        """Rails at 12 DOFs per rail node, the rest by :attr:`DOFS_PER_BAY` (piers inside)."""
        extent = fe_extent(track, deck)
        length = extent.hi_m - extent.lo_m
        on_bridge = bridge.n_spans * bridge.girder_length_m + (bridge.n_spans - 1) * (
            bridge.girder_gap_m
        )
        spacing = cls.support_spec(track).spacing_m
        per_bay_on, per_bay_off = cls.DOFS_PER_BAY
        rails = 12.0 * length / track.rail_element_length_m
        return int(rails + (per_bay_on * on_bridge + per_bay_off * (length - on_bridge)) / spacing)

    @staticmethod
    def load_line(track: TrackConfig) -> tuple[float, str]:
        """The rail's elements."""
        return track.rail_element_length_m, "track.rail_element_length_m"

    @staticmethod
    def wheel_start_m(track: TrackConfig, deck: DeckLine) -> float:
        """The start of the FE approach: wheels enter the FE rails from the reduced track."""
        return fe_extent(track, deck).wheel_range_m[0]


def index_at(x_m: NDArray, positions_m: NDArray) -> NDArray:
    """Index in the sorted stations ``x_m`` of each of ``positions_m``, matched to 1e-9 m
    (positions that coincide up to round-off find the same node)."""
    return np.searchsorted(np.round(x_m, 9), np.round(positions_m, 9))


def add_rail_nodes(
    parts: ModelParts, rail_x_m: NDArray, track_y_m: float, axis_z_m: float
) -> tuple[NDArray, NDArray]:
    """Nodes of the left (+y) and right rail at ``rail_x_m``."""
    return tuple(
        parts.add_nodes(
            np.column_stack(
                [
                    rail_x_m,
                    np.full_like(rail_x_m, track_y_m + side),
                    np.full_like(rail_x_m, axis_z_m),
                ]
            ),
            6,
            NodeKind.RAIL,
        )
        for side in (RAIL_HALF_GAUGE_M, -RAIL_HALF_GAUGE_M)
    )


def add_rail_elements(
    parts: ModelParts, track: TrackConfig, rail_nodes: tuple[NDArray, NDArray]
) -> None:
    """Rail beam elements, both far ends clamped."""
    section = rail_beam_section(rail_by_name(track.rail))
    for ids in rail_nodes:
        parts.add_beams(ids, np.array([0.0, 0.0, 1.0]), section)
        parts.fix(parts.dm.node_dofs(ids[[0, -1]]))  # clamped far ends
