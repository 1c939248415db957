r"""Where the wheels touch the structure: contact rows, local compliance, Green's functions.

A wheelset at position x touches the left and the right rail (``track.model = "slab"``) or
the girder's track line (``"none"``) inside one *station element* [x_k, x_{k+1}] of a line.
The displacement of each contact point is an interpolation over the 10 DOFs (u_z, θ_y, u_y,
θ_z, θ_x at both element nodes) of its line:

* vertical: cubic Hermite in (u_z, θ_y) with θ_y = −dw/dx, plus ``y_off`` θ_x (linear) for a
  point ``y_off`` beside the beam axis (the girder's track line; 0 on a rail);
* lateral: cubic Hermite in (u_y, θ_z) with θ_z = +dv/dx, minus ``z_off`` θ_x for a point
  ``z_off`` above the axis (the rail head, or the deck over the girder axis).

Rows are kept as dense (points × 20) coefficient arrays over the station's 20 DOFs (left
10, right 10) — no sparse matrices are built in the time loop.

Green's functions: after K_eff is factored, K_eff⁻¹ e_i is computed for every DOF a row can
touch (stored sparse, entries below 1e-8 of a column's largest dropped). They give
(1) per station element the 20 × 20 block of K_eff⁻¹, from which the local compliance of a
wheelset's contact points A = R K_eff⁻¹ Rᵀ follows exactly, and (2) the structural response
to a change of contact forces, u ← u + K_eff⁻¹ Rᵀ ΔF, without a second solve. Coupling of
different wheelsets through K_eff⁻¹ (≥ 2.5 m apart) is neglected in A: at Δt ~ 1e-4 s the
effective stiffness is dominated by inertia and the cross terms are below 1e-3 of the
diagonal (they are still in the state update, which uses the full columns). On a long
reduced structure the columns are computed window by window (:func:`green_windows`), each
from the K_eff of the spans and rails around its DOF: a span's solve, not the viaduct's.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from railbridge.fem import Dof
from railbridge.fem.factor import factor_spd
from railbridge.structure.line_kernels import (
    accumulate_columns,
    gather_newmark_velocity,
    gather_rows,
    locate_rows,
    scatter_rows,
    station_blocks,
)
from railbridge.structure.model import Structure
from railbridge.track.builder import RAIL_HALF_GAUGE_M
from railbridge.track.rail import rail_by_name

__all__ = ["ContactRows", "Locality", "TrackGeometry", "green_windows", "track_geometry"]


class EffectiveStiffness(Protocol):
    """What the Green's functions need of an integrator: solves with its K_eff and the
    matrix itself (:class:`railbridge.solver.structural.StructuralNewmark`)."""

    def solve(self, rhs: NDArray) -> NDArray: ...

    def effective_stiffness(self) -> sp.csc_array: ...


@dataclass(frozen=True)
class Locality:
    """Where the coordinates of the integrated system lie along the track, so that the
    Green's functions can be computed window by window on a long structure.

    ``x_m`` (n,) is each coordinate's x (its node's), NaN for a modal coordinate;
    ``groups`` are the coordinate sets that enter a window whole or not at all (a reduced
    structure's interior groups: their interface DOFs and modal coordinates,
    :class:`railbridge.modal.craig_bampton.ReducedStructure`).
    """

    x_m: NDArray
    groups: tuple[NDArray, ...]


_GREEN_DROP = 1e-8
_GREEN_CHUNK = 256
_WHOLE_SHARE = 0.9  # a window holding this share of the system uses the run's own factor
#: A window holds the track this far beyond the groups it holds: the dynamic Green's
#: function of a rail on its fasteners decays by e every 0.3–0.75 m (Δt = 0.5 ms … static),
#: so 10 m leaves ≤ e⁻¹³ of it outside.
_WINDOW_MARGIN_M = 10.0
#: A group's modes enter the window of a column whose DOF lies within this distance of the
#: group's DOFs (its slab is then loaded through the rail; farther, by less than 1e-6 of
#: the column's largest displacement, tests/validation/structure/test_green_windows.py).
_GROUP_REACH_M = 12.0
_COMPONENTS = (Dof.UZ, Dof.RY, Dof.UY, Dof.RZ, Dof.RX)


@dataclass(frozen=True)
class ContactRows:
    """Rows of the contact points of n wheelsets at their current positions.

    ``dofs`` (n, 20): left element's 10 DOFs then the right's (−1 → removed, coefficient 0);
    ``vertical``/``lateral`` (n, 2, 20): coefficients of the left and right contact point;
    ``station`` (n,): global station-element index (−1 off the lines).
    """

    dofs: NDArray
    vertical: NDArray
    lateral: NDArray
    station: NDArray

    def mirrored(self) -> ContactRows:
        """The rows seen by a train running towards −x: its frame is the track's turned by
        180° about z, so its left wheel touches the track's right rail and its lateral
        axis is −y (sides swapped, lateral coefficients negated). Gathered displacements
        and scattered forces are then in the train's own frame."""
        return ContactRows(
            self.dofs,
            np.ascontiguousarray(self.vertical[:, ::-1, :]),
            np.ascontiguousarray(-self.lateral[:, ::-1, :]),
            self.station,
        )

    def gather(self, u: NDArray) -> tuple[NDArray, NDArray]:
        """Vertical and lateral displacement (n, 2) of the contact points."""
        return gather_rows(u, self.dofs, self.vertical, self.lateral)

    def newmark_velocity(self, u_new: NDArray, state, coefficients) -> tuple[NDArray, NDArray]:
        """Vertical and lateral velocity (n, 2) of the contact points when the structure
        moves from ``state`` (u, v, a) to ``u_new`` in one Newmark step (a0…a5)."""
        _, a1, _, _, a4, a5 = coefficients
        return gather_newmark_velocity(
            u_new, state.u, state.v, state.a, a1, a4, a5, self.dofs, self.vertical, self.lateral
        )

    def scatter(self, vertical_N: NDArray, lateral_N: NDArray, n_dofs: int) -> NDArray:
        """Nodal load vector of forces (n, 2) on the structure at the contact points."""
        return scatter_rows(
            self.dofs,
            self.vertical,
            self.lateral,
            np.ascontiguousarray(vertical_N, dtype=float),
            np.ascontiguousarray(lateral_N, dtype=float),
            n_dofs,
        )


@dataclass(frozen=True)
class _Line:
    x: NDArray  # node x (increasing)
    dofs: NDArray  # (n_nodes, 5) reduced DOFs in _COMPONENTS order (−1 removed)
    y_off: float
    z_off: float
    station0: int  # global index of this line's first station element


class TrackGeometry:
    """Lines of the left and right contact points and their Green's functions."""

    def __init__(self, left: list[_Line], right: list[_Line], n_dofs: int, on_rails: bool):
        self.left, self.right = left, right
        self.n_dofs = n_dofs
        self.on_rails = on_rails
        self.x_range = (min(li.x[0] for li in left), max(li.x[-1] for li in left))
        self._packed = (_pack(left), _pack(right))  # for the compiled rows
        self.green: sp.csc_array | None = None
        self.blocks: NDArray | None = None
        self._integrator: EffectiveStiffness | None = None
        self._locality: Locality | None = None

    def contact_dofs(self) -> NDArray:
        """Every DOF a contact row can touch (sorted): the rails', or the girder lines'."""
        return np.unique(np.concatenate([li.dofs[li.dofs >= 0] for li in self.left + self.right]))

    def on_coordinates(self, kept_dofs: NDArray, n_coordinates: int) -> TrackGeometry:
        """The same lines over reduced coordinates whose first ``kept_dofs.size`` entries are
        the DOFs ``kept_dofs`` (:mod:`railbridge.modal.craig_bampton`); every DOF a line
        touches must be among them."""
        index = -np.ones(self.n_dofs, dtype=np.int64)
        index[np.asarray(kept_dofs, dtype=np.int64)] = np.arange(len(kept_dofs))

        def moved(lines: list[_Line]) -> list[_Line]:
            out = []
            for li in lines:
                dofs = np.where(li.dofs >= 0, index[np.maximum(li.dofs, 0)], -1)
                if np.any(dofs[li.dofs >= 0] < 0):
                    raise ValueError("a contact line touches a DOF that is not kept")
                out.append(_Line(li.x, dofs, li.y_off, li.z_off, li.station0))
            return out

        return TrackGeometry(moved(self.left), moved(self.right), n_coordinates, self.on_rails)

    # ------------------------------------------------------------------ rows
    def rows(self, x_m: NDArray, weight: NDArray | None = None) -> ContactRows:
        """Contact rows of wheelsets at ``x_m``; ``weight`` (n,) scales them (FE blend α),
        one compiled kernel over both sides' lines (:func:`line_kernels.locate_rows`)."""
        x = np.ascontiguousarray(x_m, dtype=float)
        w = np.ones(x.size) if weight is None else np.asarray(weight, dtype=float)
        return ContactRows(*locate_rows(x, w, *self._packed))

    # ------------------------------------------------------------------ Green's functions
    def use_integrator(
        self, integrator: EffectiveStiffness, locality: Locality | None = None
    ) -> None:
        """Attach the integrator whose K_eff⁻¹ the Green's functions are of.

        They are computed on first need (:meth:`compliance`, or :meth:`response` of a
        nonzero force change): a moving-force run, whose forces never change, never pays
        for them. With ``locality`` they are computed window by window
        (:func:`green_windows`), each window's K_eff factored on its own: on a viaduct a
        column then costs a span's solve, not the whole structure's.
        """
        self._integrator = integrator
        self._locality = locality
        self.green = self.blocks = None

    def ensure_green(self) -> None:
        """Compute the Green's functions now (part of a run's set-up), if not done yet."""
        if self.green is None:
            if self._integrator is None:
                raise RuntimeError("use_integrator(integrator) must come first")
            self._compute_green(self._integrator)

    def _compute_green(self, integrator: EffectiveStiffness) -> None:
        """Compute the Green's columns and the 20 × 20 station blocks (once per run)."""
        support = np.unique(
            np.concatenate([li.dofs[li.dofs >= 0] for li in self.left + self.right])
        )
        n = self.n_dofs
        windows = (
            [(support, np.arange(n))]
            if self._locality is None
            else green_windows(support, self._locality)
        )
        data, rows, counts, columns = [], [], [], []
        k_eff = None
        for cols, coords in windows:
            if coords.size >= _WHOLE_SHARE * n:  # nearly all of it: the run's own factor
                solve, coords = integrator.solve, np.arange(n)
            else:
                if k_eff is None:
                    k_eff = integrator.effective_stiffness()
                solve = factor_spd(sp.csc_array(k_eff[coords][:, coords])).solve
            at = np.searchsorted(coords, cols)  # the columns' DOFs within the window
            for start in range(0, cols.size, _GREEN_CHUNK):
                block = at[start : start + _GREEN_CHUNK]
                rhs = np.zeros((coords.size, block.size))
                rhs[block, np.arange(block.size)] = 1.0
                g = solve(rhs).T  # one Green's function per row (level-3 block solves)
                mag = np.abs(g)
                keep = mag > _GREEN_DROP * mag.max(axis=1, keepdims=True)
                col, row = np.nonzero(keep)  # by column, then by row: CSC order
                # n < 2³¹: int32 takes a third less memory to store and read
                rows.append(coords[row].astype(np.int32))  # ``coords`` ascend: order kept
                data.append(g[col, row])
                counts.append(keep.sum(axis=1))
                del g, mag, keep, col, row  # the next chunk's dense block takes their place
            columns.append(cols)
        col_of = -np.ones(n, dtype=np.int64)
        col_of[np.concatenate(columns)] = np.arange(support.size)  # columns in window order
        self._col_of = col_of
        colptr = np.concatenate([[0], np.cumsum(np.concatenate(counts))])
        # joined one array at a time, each list freed at once: the peak stays near one copy
        all_data = np.concatenate(data)
        data.clear()
        all_rows = np.concatenate(rows)
        rows.clear()
        index_type = np.int32 if colptr[-1] < 2**31 else np.int64
        self.green = sp.csc_array(
            (all_data, all_rows.astype(index_type, copy=False), colptr.astype(index_type)),
            shape=(n, support.size),
        )
        self.blocks = self._station_blocks()

    def _station_blocks(self) -> NDArray:
        """G[i, j] for the 20 DOFs of every station element (0 for removed DOFs), symmetrised
        (K_eff⁻¹ is symmetric; the dropped tails make G so only to 1e-8)."""
        g = self.green
        d = np.concatenate(
            [
                np.concatenate(
                    [li_l.dofs[:-1], li_l.dofs[1:], li_r.dofs[:-1], li_r.dofs[1:]], axis=1
                )
                for li_l, li_r in zip(self.left, self.right, strict=True)
            ]
        )  # (n_stations, 20), stations in line order as station0 numbers them
        blocks = station_blocks(g.indptr, g.indices, g.data, self._col_of, d)
        return 0.5 * (blocks + blocks.transpose(0, 2, 1))

    def compliance(self, rows: ContactRows) -> NDArray:
        """Local compliance (n, 4, 4) of [w_L, w_R, v_L, v_R] to [F_zL, F_zR, F_yL, F_yR]."""
        n = rows.station.size
        r = np.concatenate([rows.vertical, rows.lateral], axis=1)  # (n, 4, 20)
        out = np.zeros((n, 4, 4))
        on = rows.station >= 0
        if on.any():
            self.ensure_green()
            g = self.blocks[rows.station[on]]
            r_on = r[on]
            out[on] = r_on @ g @ r_on.transpose(0, 2, 1)
        return out

    def response(self, rows: ContactRows, vertical_N: NDArray, lateral_N: NDArray) -> NDArray:
        """K_eff⁻¹ f for the nodal load f of contact forces (n, 2): the exact state update.

        Each loaded DOF's Green's column is added with its load, straight from the rows (no
        dense load vector); a DOF loaded from two rows (both sides on one girder line) gets
        its column twice, which equals one column with the summed load to round-off.
        """
        w = np.einsum("nsk,ns->nk", rows.vertical, vertical_N) + np.einsum(
            "nsk,ns->nk", rows.lateral, lateral_N
        )
        keep = (rows.dofs >= 0) & (w != 0.0)
        if not keep.any():
            return np.zeros(self.n_dofs)
        self.ensure_green()
        cols = self._col_of[rows.dofs[keep]]
        if np.any(cols < 0):
            raise ValueError("a contact force acts on a DOF without a Green's function")
        g = self.green
        return accumulate_columns(g.indptr, g.indices, g.data, cols, w[keep], self.n_dofs)


def green_windows(
    support: NDArray,
    locality: Locality,
    reach_m: float = _GROUP_REACH_M,
    margin_m: float = _WINDOW_MARGIN_M,
) -> list[tuple[NDArray, NDArray]]:
    """Windows (columns, coordinates) whose K_eff blocks give the Green's columns of
    ``support``, each column in one window.

    A column's DOF at x reaches the groups whose DOFs come within ``reach_m`` of x; columns
    reaching the same groups (and lying within 2 ``margin_m`` of one another) share a
    window: those groups whole, and every positioned coordinate from ``margin_m`` before to
    ``margin_m`` after them and the columns. The rest of the structure is held still, so the
    window gives K_eff⁻¹'s columns to within what the margin and the reach leave out
    (tests/validation/structure/test_green_windows.py).
    """
    x = np.asarray(locality.x_m, dtype=float)
    xs = x[support]
    if np.any(np.isnan(xs)):
        raise ValueError("a contact DOF without a position along the track")
    placed = ~np.isnan(x)
    # a group tied to no positioned DOF (only to the ground) is reached by none
    lo = np.array([np.min(x[g][placed[g]], initial=np.inf) for g in locality.groups])
    hi = np.array([np.max(x[g][placed[g]], initial=-np.inf) for g in locality.groups])
    reached = (xs[:, None] >= lo[None, :] - reach_m) & (xs[:, None] <= hi[None, :] + reach_m)
    keys, which = np.unique(reached, axis=0, return_inverse=True)
    windows = []
    for k, key in enumerate(keys):
        cols = support[which.ravel() == k]
        cols = cols[np.argsort(x[cols], kind="stable")]
        breaks = np.flatnonzero(np.diff(x[cols]) > 2.0 * margin_m) + 1
        for run in np.split(cols, breaks):
            a = np.min(lo[key], initial=x[run].min()) - margin_m
            b = np.max(hi[key], initial=x[run].max()) + margin_m
            inside = placed & (x >= a) & (x <= b)
            for g in np.flatnonzero(key):
                inside[locality.groups[g]] = True
            windows.append((run, np.flatnonzero(inside)))
    return windows


def _pack(lines: list[_Line]) -> tuple:
    """One side's lines as flat arrays for :func:`line_kernels.locate_rows`."""
    starts = np.concatenate([[0], np.cumsum([li.x.size for li in lines])]).astype(np.int64)
    return (
        np.ascontiguousarray(np.concatenate([li.x for li in lines]), dtype=float),
        np.ascontiguousarray(np.concatenate([li.dofs for li in lines]), dtype=np.int64),
        starts,
        np.array([li.y_off for li in lines], dtype=float),
        np.array([li.z_off for li in lines], dtype=float),
        np.array([li.station0 for li in lines], dtype=np.int64),
    )


def _line(
    structure: Structure, node_ids: NDArray, x: NDArray, y_off: float, z_off: float, station0: int
) -> _Line:
    dm = structure.full.dofmap
    dofs = np.column_stack([structure.reduced(dm.dofs(node_ids, c)) for c in _COMPONENTS])
    return _Line(np.asarray(x, float), dofs, y_off, z_off, station0)


def track_geometry(structure: Structure, rail_name: str = "chn60", track: int = 1) -> TrackGeometry:
    """Contact lines of track ``track`` (1, or 2 on a double-track deck) of the structure
    (module docstring)."""
    full = structure.full
    rails = full.tracks[track - 1] if full.tracks else None
    rail_nodes = full.rail_nodes if rails is None else rails.rail_nodes
    rail_x = full.rail_x_m if rails is None else rails.rail_x_m
    track_y = full.track_y_m if rails is None else rails.track_y_m
    if rail_nodes is not None:
        head = rail_by_name(rail_name).head_above_axis_m
        left = _line(structure, rail_nodes[0], rail_x, 0.0, head, 0)
        right = _line(structure, rail_nodes[1], rail_x, 0.0, head, 0)
        return TrackGeometry([left], [right], structure.n_dofs, on_rails=True)
    # Without rails nothing bridges a girder end: wheels run on the girder only between its
    # bearing lines (where it barely moves vertically) and on rigid ground elsewhere, so they
    # do not drop off a deflected overhang.
    deck_above_axis = -full.geometry.axis_z_m
    geo = full.geometry
    left, right, station0 = [], [], 0
    for k, (ids, xs) in enumerate(zip(full.girder_nodes, full.girder_x_m, strict=True)):
        keep = (xs >= geo.entry_bearing_m[k] - 1e-9) & (xs <= geo.exit_bearing_m[k] + 1e-9)
        ids_k, xs_k = ids[keep], xs[keep]
        for side, sign in ((left, 1.0), (right, -1.0)):
            y_rail = track_y + sign * RAIL_HALF_GAUGE_M
            side.append(_line(structure, ids_k, xs_k, y_rail, deck_above_axis, station0))
        station0 += xs_k.size - 1
    return TrackGeometry(left, right, structure.n_dofs, on_rails=False)
