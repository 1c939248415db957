r"""What a reduced-structure feature observes: linear rows over the reduced DOFs.

Every quantity the EN checks of a design assessment read is a linear function of the
structure's displacement, so it is one sparse row over the reduced DOFs (u_obs = O u) and is
computed by the fast path (:mod:`railbridge.modal.response`) without ever forming the full
displacement history. The rows come in named blocks:

* ``standard`` — :attr:`railbridge.structure.model.Structure.observation_rows`: mid-span
  u_z and u_y of the girder axis per span, then d = girder − pier of every bearing spring
  (the layout of a ``railbridge run``, so the bearing forces follow as K d + C ḋ);
* ``deck`` — the vertical displacement of the deck *at the track centre* over every girder
  node, :math:`w_t = u_z + y_t\,\theta_x` (y_t = ``bridge.track_offset_m``; a rotation θ_x
  about the girder axis lifts a point at +y by y θ_x): EN 1990 A2.4.4.2.1 reads deck
  accelerations "along each track";
* ``twist`` — the twist of the track over a base b from the girder's torsion,
  :math:`t(x) = s\,[\theta_x(x + b) - \theta_x(x)]` with the gauge s (EN 1990 A2.4.4.2.2:
  b = 3 m, s = 1.435 m, given by the caller), for window starts every 0.5 m from b before
  the first girder to the end of the last; θ_x is interpolated linearly between girder
  nodes and is 0 off the girders (abutments, girder gaps), so windows across a deck end see
  the end's rotation;
* ``end_rotation`` — θ_y = −dw/dx of the girder axis at both ends of every girder.

Two named slices lie inside ``standard``: ``midspan_vertical`` (u_z at mid-span, per span)
and ``bearing`` (one row per bearing spring, in the order of the structure's labels).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from railbridge.fem import Dof
from railbridge.structure.model import Structure

__all__ = ["TWIST_WINDOW_STEP_M", "Observations", "deck_observations"]

#: Spacing of the twist windows' starts along the track.
TWIST_WINDOW_STEP_M = 0.5


@dataclass(frozen=True)
class Observations:
    """Observation rows (n_obs × n_dofs) and the slice of each named block.

    ``deck_span`` (n_deck,) is the span (0-based) of each deck row; ``midspan_deck_row``
    (n_spans,) the deck row nearest each mid-span;
    ``twist_x_m`` the start of each twist window; ``end_span`` the span of each end row.
    """

    rows: sp.csr_array
    blocks: dict[str, slice]
    deck_span: NDArray
    midspan_deck_row: NDArray
    twist_x_m: NDArray
    end_span: NDArray

    @property
    def n_obs(self) -> int:
        return int(self.rows.shape[0])


def _rows(entries: list[tuple[int, int, float]], n_rows: int, n_dofs: int) -> sp.csr_array:
    if not entries:
        return sp.csr_array((n_rows, n_dofs))
    r, c, v = (np.asarray(a) for a in zip(*entries, strict=True))
    return sp.csr_array(
        (v.astype(float), (r.astype(np.int64), c.astype(np.int64))), (n_rows, n_dofs)
    )


def _dofs(structure: Structure, nodes: NDArray, comp: Dof) -> NDArray:
    red = structure.reduced(structure.full.dofmap.dofs(np.asarray(nodes), comp))
    if np.any(red < 0):
        raise RuntimeError(f"a girder node's {comp.name} DOF is not retained in the reduced model")
    return red


def _twist_rows(
    structure: Structure, n: int, base_m: float, gauge_m: float
) -> tuple[sp.csr_array, NDArray]:
    """Rows s [θ_x(x + b) − θ_x(x)] for the window starts x (module docstring)."""
    full = structure.full
    spans = [
        (np.asarray(x, float), _dofs(structure, ids, Dof.RX))
        for ids, x in zip(full.girder_nodes, full.girder_x_m, strict=True)
    ]
    first, last = spans[0][0][0], spans[-1][0][-1]
    starts = np.arange(first - base_m, last + 1e-9, TWIST_WINDOW_STEP_M)
    entries: list[tuple[int, int, float]] = []

    def add(row: int, x: float, sign: float) -> None:
        for xs, dofs in spans:
            if xs[0] <= x <= xs[-1]:
                e = min(int(np.searchsorted(xs, x, side="right")) - 1, xs.size - 2)
                xi = (x - xs[e]) / (xs[e + 1] - xs[e])
                entries.append((row, int(dofs[e]), sign * gauge_m * (1.0 - xi)))
                entries.append((row, int(dofs[e + 1]), sign * gauge_m * xi))
                return  # off every girder: θ_x = 0

    for i, x in enumerate(starts):
        add(i, float(x + base_m), 1.0)
        add(i, float(x), -1.0)
    return _rows(entries, starts.size, n), starts


def deck_observations(
    structure: Structure, track_offset_m: float, *, twist_base_m: float, gauge_m: float
) -> Observations:
    """The observation blocks of the deck (module docstring): the track ``track_offset_m``
    off the girder axis, twist over ``twist_base_m`` for a track of gauge ``gauge_m``."""
    full, n = structure.full, structure.n_dofs
    standard = structure.observation_rows
    deck_entries, deck_span, mid_rows, end_entries, end_span = [], [], [], [], []
    row = 0
    for s, (ids, xs, xm) in enumerate(
        zip(full.girder_nodes, full.girder_x_m, full.geometry.midspan_m, strict=True)
    ):
        uz, rx = _dofs(structure, ids, Dof.UZ), _dofs(structure, ids, Dof.RX)
        for k in range(ids.size):
            deck_entries += [(row + k, int(uz[k]), 1.0), (row + k, int(rx[k]), track_offset_m)]
        mid_rows.append(row + int(np.argmin(np.abs(np.asarray(xs) - xm))))
        deck_span += [s] * ids.size
        row += ids.size
        ry = _dofs(structure, ids[[0, -1]], Dof.RY)
        end_entries += [(len(end_span), int(ry[0]), 1.0), (len(end_span) + 1, int(ry[1]), 1.0)]
        end_span += [s, s]
    deck = _rows(deck_entries, row, n)
    twist, starts = _twist_rows(structure, n, twist_base_m, gauge_m)
    ends = _rows(end_entries, len(end_span), n)
    parts = {"standard": standard, "deck": deck, "twist": twist, "end_rotation": ends}
    blocks, at = {}, 0
    for name, block in parts.items():
        blocks[name] = slice(at, at + block.shape[0])
        at += block.shape[0]
    # inside ``standard``: mid-span u_z per span, then u_y, then the bearing springs
    n_spans = structure.midspan_vertical_dof.size
    blocks["midspan_vertical"] = slice(0, n_spans)
    blocks["bearing"] = slice(2 * n_spans, standard.shape[0])
    return Observations(
        rows=sp.csr_array(sp.vstack(list(parts.values()))),
        blocks=blocks,
        deck_span=np.asarray(deck_span, dtype=np.int64),
        midspan_deck_row=np.asarray(mid_rows, dtype=np.int64),
        twist_x_m=starts,
        end_span=np.asarray(end_span, dtype=np.int64),
    )
