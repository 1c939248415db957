"""Compiled loops that place points on the structure's track lines (numba).

Where a wheel touches a rail or the girder's track line, and the loads and displacements of
such points (:mod:`railbridge.structure.track_lines`): each kernel does the same
floating-point operations in the same order as the NumPy expression it replaces, so results
do not change; ``cache=True`` keeps the compiled code beside the source.
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = [
    "accumulate_columns",
    "gather_newmark_velocity",
    "gather_rows",
    "locate_on_line",
    "locate_rows",
    "scatter_rows",
    "station_blocks",
]


@numba.njit(cache=True, nogil=True)
def accumulate_columns(
    indptr: NDArray, indices: NDArray, data: NDArray, columns: NDArray, weights: NDArray, n: int
) -> NDArray:
    r"""Σ_k w_k G[:, c_k] of a CSC matrix G, as a dense vector of length n.

    The state update of the coupled step, u ← u + K_eff⁻¹ Rᵀ ΔF, with the stored Green's
    columns (:mod:`railbridge.structure.track_lines`): for the ~20 loaded DOFs of each
    wheelset it adds ~10³ entries each, without building index arrays.
    """
    out = np.zeros(n)
    for k in range(columns.size):
        c = columns[k]
        w = weights[k]
        for p in range(indptr[c], indptr[c + 1]):
            out[indices[p]] += data[p] * w
    return out


@numba.njit(cache=True, nogil=True)
def locate_on_line(x, line_x, line_dofs, y_off, z_off, station0, dofs, vert, lat, station):
    """Contact rows of the points ``x`` that lie on one line (others are left untouched).

    For a point in element [x_e, x_e+1] of length L at ξ = (x − x_e)/L, with cubic Hermite
    functions N₁…N₄ of ξ: vertical w = N₁ u_z,a − N₂ L θ_y,a + N₃ u_z,b − N₄ L θ_y,b
    (θ_y = −dw/dx) plus y_off θ_x interpolated linearly; lateral v = N₁ u_y,a + N₂ L θ_z,a +
    N₃ u_y,b + N₄ L θ_z,b (θ_z = +dv/dx) minus z_off θ_x (:mod:`railbridge.structure.track_lines`).
    Columns per node: 0 u_z, 1 θ_y, 2 u_y, 3 θ_z, 4 θ_x; a removed DOF (−1) gets 0.
    """
    n_nodes = line_x.size
    for k in range(x.size):
        xk = x[k]
        if xk < line_x[0] or xk > line_x[n_nodes - 1]:
            continue
        e = np.searchsorted(line_x, xk, side="right") - 1
        e = min(max(e, 0), n_nodes - 2)
        length = line_x[e + 1] - line_x[e]
        xi = min(max((xk - line_x[e]) / length, 0.0), 1.0)
        x2, x3 = xi * xi, xi * xi * xi
        h0, h1, h2, h3 = 1 - 3 * x2 + 2 * x3, xi - 2 * x2 + x3, 3 * x2 - 2 * x3, -x2 + x3
        for j in range(10):
            dofs[k, j] = line_dofs[e + j // 5, j % 5]
            vert[k, j] = 0.0
            lat[k, j] = 0.0
        vert[k, 0], vert[k, 1] = h0, -h1 * length
        vert[k, 5], vert[k, 6] = h2, -h3 * length
        vert[k, 4], vert[k, 9] = y_off * (1.0 - xi), y_off * xi
        lat[k, 2], lat[k, 3] = h0, h1 * length
        lat[k, 7], lat[k, 8] = h2, h3 * length
        lat[k, 4], lat[k, 9] = -z_off * (1.0 - xi), -z_off * xi
        for j in range(10):
            if dofs[k, j] < 0:
                vert[k, j] = 0.0
                lat[k, j] = 0.0
        station[k] = station0 + e


@numba.njit(cache=True, nogil=True)
def gather_rows(u, dofs, vertical, lateral):
    """Vertical and lateral displacement (n, 2) of the contact points: Σ_k coef · u[dof_k]
    over each row's 20 DOFs (a removed DOF, −1, contributes nothing)."""
    n, n_k = dofs.shape
    w = np.zeros((n, 2))
    y = np.zeros((n, 2))
    for i in range(n):
        for k in range(n_k):
            d = dofs[i, k]
            if d < 0:
                continue
            x = u[d]
            for s in range(2):
                w[i, s] += vertical[i, s, k] * x
                y[i, s] += lateral[i, s, k] * x
    return w, y


@numba.njit(cache=True, nogil=True)
def scatter_rows(dofs, vertical, lateral, vertical_N, lateral_N, n_dofs):
    """Nodal load vector (n_dofs,) of contact forces (n, 2) through the rows' coefficients."""
    f = np.zeros(n_dofs)
    n, n_k = dofs.shape
    for i in range(n):
        for k in range(n_k):
            d = dofs[i, k]
            if d < 0:
                continue
            acc = 0.0
            for s in range(2):
                acc += vertical[i, s, k] * vertical_N[i, s] + lateral[i, s, k] * lateral_N[i, s]
            f[d] += acc
    return f


@numba.njit(cache=True, nogil=True)
def gather_newmark_velocity(u_new, u, v, a, a1, a4, a5, dofs, vertical, lateral):
    """Vertical and lateral velocity (n, 2) of the contact points for the displacement
    ``u_new``: the Newmark velocity a1 (u_new − u) − a4 v − a5 a formed only at the rows'
    DOFs (the same operations as forming it for every DOF and :func:`gather_rows`, at
    ~1/500 of the cost)."""
    n, n_k = dofs.shape
    w = np.zeros((n, 2))
    y = np.zeros((n, 2))
    for i in range(n):
        for k in range(n_k):
            d = dofs[i, k]
            if d < 0:
                continue
            x = a1 * (u_new[d] - u[d]) - a4 * v[d] - a5 * a[d]
            for s in range(2):
                w[i, s] += vertical[i, s, k] * x
                y[i, s] += lateral[i, s, k] * x
    return w, y


@numba.njit(cache=True, nogil=True)
def locate_rows(x, weight, left, right):
    """Contact rows of the points ``x`` on the left and the right lines, scaled by
    ``weight`` (:func:`locate_on_line` line by line, a later line overwriting an earlier
    one). ``left``/``right``: a side's lines packed as (node x, node DOFs (m, 5), line
    starts (n_lines + 1), y_off, z_off, station0 (n_lines each)). Returns DOFs (n, 20),
    vertical and lateral coefficients (n, 2, 20) and the left line's station (n,)."""
    n = x.size
    dofs = -np.ones((n, 20), dtype=np.int64)
    vertical = np.zeros((n, 2, 20))
    lateral = np.zeros((n, 2, 20))
    station = -np.ones(n, dtype=np.int64)
    spare = -np.ones(n, dtype=np.int64)
    for side in range(2):
        line_x, line_dofs, starts, y_off, z_off, station0 = left if side == 0 else right
        d = np.ascontiguousarray(dofs[:, 10 * side : 10 * side + 10])
        v = np.zeros((n, 10))
        w = np.zeros((n, 10))
        st = station if side == 0 else spare
        for li in range(starts.size - 1):
            a, b = starts[li], starts[li + 1]
            locate_on_line(
                x, line_x[a:b], line_dofs[a:b], y_off[li], z_off[li], station0[li], d, v, w, st
            )
        for k in range(n):
            for j in range(10):
                dofs[k, 10 * side + j] = d[k, j]
                vertical[k, side, 10 * side + j] = v[k, j] * weight[k]
                lateral[k, side, 10 * side + j] = w[k, j] * weight[k]
    return dofs, vertical, lateral, station


@numba.njit(cache=True, nogil=True)
def station_blocks(indptr, indices, data, col_of, dofs):
    """G[d_i, d_j] of a CSC matrix of Green's columns (rows sorted within each column) for
    the DOFs ``dofs`` (n_stations, m) of every station element: (n_stations, m, m), 0 where
    a DOF is removed (−1), has no column, or the entry was dropped. A binary search in the
    one column each entry needs, without a key array over all stored entries."""
    n_st, m = dofs.shape
    out = np.zeros((n_st, m, m))
    for st in range(n_st):
        for j in range(m):
            dj = dofs[st, j]
            if dj < 0 or col_of[dj] < 0:
                continue
            c = col_of[dj]
            lo, hi = indptr[c], indptr[c + 1]
            column = indices[lo:hi]
            for i in range(m):
                di = dofs[st, i]
                if di < 0:
                    continue
                k = np.searchsorted(column, di)
                if k < hi - lo and column[k] == di:
                    out[st, i, j] = data[lo + k]
    return out
