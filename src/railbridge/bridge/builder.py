"""The bridge builder: girders on their axis, piers, and where the bearings attach.

* **Girders**: 3D beams on their axis, stations at the girder ends, bearing lines and
  mid-span, wherever the track ties to the girder (its ``girder_stations``), and at most
  :data:`MAX_GIRDER_ELEMENT_M` apart.
* **Piers**: vertical 3D beams of :data:`PIER_ELEMENTS` elements fixed at their base
  (``bridge.piers = "beam"``), or none (``"rigid"``: the bearings stand on rigid ground).

Girder and pier elements take the Rayleigh damping of the structure
(:func:`railbridge.structure.model.build_structure`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.bridge.girder import SpanGeometry, girder_section, pier_section
from railbridge.fem.parts import ModelParts, NodeKind
from railbridge.params.scenario import BridgeConfig

__all__ = [
    "MAX_GIRDER_ELEMENT_M",
    "PIER_ELEMENTS",
    "BridgeNodes",
    "add_bridge_elements",
    "add_girder_nodes",
    "add_pier_nodes",
    "girder_stations",
    "pier_node_count",
]

MAX_GIRDER_ELEMENT_M = 1.0
PIER_ELEMENTS = 10


@dataclass(frozen=True)
class BridgeNodes:
    """Node ids: per span the girder stations by x (and their x); per pier its nodes,
    base first (empty for rigid piers)."""

    girder_ids: tuple[NDArray, ...]
    girder_x_m: tuple[NDArray, ...]
    pier_ids: tuple[NDArray, ...]

    def girder_node_at(self, span: int, x_m: float) -> int:
        """The girder station of span ``span`` (0-based) nearest to ``x_m``."""
        gx = self.girder_x_m[span]
        return int(self.girder_ids[span][int(np.argmin(np.abs(gx - x_m)))])

    def pier_top(self, pier: int) -> int | None:
        """The top node of pier ``pier`` (0-based), None for rigid piers."""
        return int(self.pier_ids[pier][-1]) if self.pier_ids else None


def girder_stations(geo: SpanGeometry, span: int, track_stations: NDArray) -> NDArray:
    """Station x of one girder: ends, bearing lines, mid-span and the track's stations,
    subdivided to at most :data:`MAX_GIRDER_ELEMENT_M`."""
    k = span
    pts = [
        geo.girder_start_m[k],
        geo.girder_end_m[k],
        geo.entry_bearing_m[k],
        geo.exit_bearing_m[k],
        geo.midspan_m[k],
    ]
    pts = np.concatenate([pts, track_stations])
    xs = np.unique(np.round(np.asarray(pts, dtype=float), 9))
    gaps = np.diff(xs)
    n_sub = np.maximum(1, np.ceil(gaps / MAX_GIRDER_ELEMENT_M - 1e-9).astype(int))
    return np.concatenate(
        [*(xs[i] + gaps[i] * np.arange(n_sub[i]) / n_sub[i] for i in range(gaps.size)), xs[-1:]]
    )


def add_girder_nodes(
    parts: ModelParts, geo: SpanGeometry, track_stations: list[NDArray]
) -> tuple[tuple[NDArray, ...], tuple[NDArray, ...]]:
    """Girder axis nodes span by span; returns (node ids, x) per span."""
    ids, xs_all = [], []
    for k, extra in enumerate(track_stations):
        xs = girder_stations(geo, k, extra)
        xyz = np.column_stack([xs, np.zeros_like(xs), np.full_like(xs, geo.axis_z_m)])
        ids.append(parts.add_nodes(xyz, 6, NodeKind.GIRDER))
        xs_all.append(xs)
    return tuple(ids), tuple(xs_all)


def pier_node_count(bridge: BridgeConfig) -> int:
    """Nodes :func:`add_pier_nodes` adds: one pier a girder end, ``PIER_ELEMENTS + 1`` each."""
    return (bridge.n_spans + 1) * (PIER_ELEMENTS + 1) if bridge.piers == "beam" else 0


def add_pier_nodes(parts: ModelParts, geo: SpanGeometry, bridge: BridgeConfig) -> tuple:
    """Pier nodes, base to top (none for rigid piers)."""
    if bridge.piers != "beam":
        return ()
    out = []
    for xp in geo.pier_x_m:
        z = np.linspace(geo.bearing_z_m - bridge.pier_height_m, geo.bearing_z_m, PIER_ELEMENTS + 1)
        out.append(
            parts.add_nodes(
                np.column_stack([np.full_like(z, xp), np.zeros_like(z), z]), 6, NodeKind.PIER
            )
        )
    return tuple(out)


def add_bridge_elements(parts: ModelParts, bridge: BridgeConfig, nodes: BridgeNodes) -> None:
    """Girder and pier beams (Rayleigh-damped); pier bases fixed."""
    gsec = girder_section(bridge)
    for ids in nodes.girder_ids:
        parts.add_beams(ids, np.array([0.0, 0.0, 1.0]), gsec, rayleigh=True)
    if nodes.pier_ids:
        psec = pier_section(bridge)
        for ids in nodes.pier_ids:
            parts.add_beams(ids, np.array([1.0, 0.0, 0.0]), psec, rayleigh=True)
            parts.fix(parts.dm.node_dofs(ids[:1]))  # pier base fixed
