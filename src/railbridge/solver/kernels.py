"""Compiled loops of the time-stepping hot path (numba), each a plain function of arrays.

Only what a profile showed to matter is here (docs/performance.md). Each kernel does the
same floating-point operations in the same order as the NumPy expression it replaces, so
results do not change; ``cache=True`` keeps the compiled code beside the source, so only
the first run on a machine pays the compilation (about a second per kernel).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

from railbridge.contact.hertz import hertz_point

__all__ = [
    "accumulate_columns",
    "flushed_copy",
    "gather_rows",
    "hertz_newton",
    "locate_on_line",
    "newmark_finish",
    "newmark_history",
    "scatter_rows",
]


@numba.njit(cache=True, nogil=True)
def accumulate_columns(
    indptr: NDArray, indices: NDArray, data: NDArray, columns: NDArray, weights: NDArray, n: int
) -> NDArray:
    r"""Σ_k w_k G[:, c_k] of a CSC matrix G, as a dense vector of length n.

    The state update of the coupled step, u ← u + K_eff⁻¹ Rᵀ ΔF, with the stored Green's
    columns (:mod:`railbridge.solver.track_lines`): for the ~20 loaded DOFs of each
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
def flushed_copy(x: NDArray, tiny: float) -> NDArray:
    """A copy of the 1-D array ``x`` with every |x_i| < ``tiny`` set to 0."""
    out = np.empty_like(x)
    for i in range(x.size):
        out[i] = 0.0 if abs(x[i]) < tiny else x[i]
    return out


@numba.njit(cache=True, nogil=True)
def newmark_history(
    m_indptr, m_indices, m_data, c_indptr, c_indices, c_data, u, v, a, coefficients
) -> NDArray:
    r"""M (a0 u + a2 v + a3 a) + C (a1 u + a4 v + a5 a), M and C symmetric, given by their
    upper triangles (CSR, diagonal included).

    The Newmark right-hand side carried by the state (Newmark 1959; Bathe 2014 §9.2.4).
    Each stored entry a_ij is read once and used for row i and row j: half the memory
    traffic of two full products, which is what this step costs.
    """
    a0, a1, a2, a3, a4, a5 = coefficients
    n = u.size
    x1 = np.empty(n)
    x2 = np.empty(n)
    for i in range(n):
        x1[i] = a0 * u[i] + a2 * v[i] + a3 * a[i]
        x2[i] = a1 * u[i] + a4 * v[i] + a5 * a[i]
    out = np.zeros(n)
    for i in range(n):
        acc = 0.0
        for p in range(m_indptr[i], m_indptr[i + 1]):
            j = m_indices[p]
            acc += m_data[p] * x1[j]
            if j != i:
                out[j] += m_data[p] * x1[i]
        for p in range(c_indptr[i], c_indptr[i + 1]):
            j = c_indices[p]
            acc += c_data[p] * x2[j]
            if j != i:
                out[j] += c_data[p] * x2[i]
        out[i] += acc
    return out


@numba.njit(cache=True, nogil=True)
def newmark_finish(u, v, a, u_new, coefficients, dt, gamma, tiny):
    """Newmark velocity and acceleration of the new displacement; |x| < ``tiny`` → 0 in
    all three (returns u, v, a at the new time; ``u_new`` is flushed in place)."""
    a0, _, a2, a3, _, _ = coefficients
    n = u.size
    v_new = np.empty(n)
    a_new = np.empty(n)
    for i in range(n):
        acc = a0 * (u_new[i] - u[i]) - a2 * v[i] - a3 * a[i]
        vel = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * acc)
        a_new[i] = 0.0 if abs(acc) < tiny else acc
        v_new[i] = 0.0 if abs(vel) < tiny else vel
        if abs(u_new[i]) < tiny:
            u_new[i] = 0.0
    return u_new, v_new, a_new


@numba.njit(cache=True, nogil=True)
def hertz_newton(p_prev, a_vv, series, rail_z_fixed, delta0, wheel_z, g_hertz, iterations):
    r"""Newton on the Hertz forces P of every wheelset (2 × 2, inverted in closed form).

    Rail displacement w = w_fixed − A ΔP − s P (A: the wheelset's 2 × 2 vertical compliance,
    s: the blend's series compliance), compression δ = δ₀ + w − z_wheel, P = (δ⁺/G)^{3/2}
    (Zhai 2020 §2.4); P is kept ≥ 0. Returns ΔP = P − P_prev and δ at the final P.
    """
    n = p_prev.shape[0]
    dp = np.empty((n, 2))
    delta = np.empty((n, 2))
    g15 = g_hertz**1.5
    for i in range(n):
        p0, p1 = p_prev[i, 0], p_prev[i, 1]
        a11, a12, a21, a22 = a_vv[i, 0, 0], a_vv[i, 0, 1], a_vv[i, 1, 0], a_vv[i, 1, 1]
        s0, s1 = series[i, 0], series[i, 1]
        for _ in range(iterations):
            d0 = p0 - p_prev[i, 0]
            d1 = p1 - p_prev[i, 1]
            e0 = delta0[i, 0] + (rail_z_fixed[i, 0] - (a11 * d0 + a12 * d1) - s0 * p0)
            e0 -= wheel_z[i, 0]
            e1 = delta0[i, 1] + (rail_z_fixed[i, 1] - (a21 * d0 + a22 * d1) - s1 * p1)
            e1 -= wheel_z[i, 1]
            q0, q1 = max(e0, 0.0), max(e1, 0.0)
            h0, h1 = hertz_point(e0, g_hertz), hertz_point(e1, g_hertz)
            dh0, dh1 = 1.5 * math.sqrt(q0) / g15, 1.5 * math.sqrt(q1) / g15
            # J = I + diag(dh) (A + diag(s)); solve J Δ = p − h
            j11 = 1.0 + dh0 * (a11 + s0)
            j12 = dh0 * a12
            j21 = dh1 * a21
            j22 = 1.0 + dh1 * (a22 + s1)
            r1, r2 = p0 - h0, p1 - h1
            det = j11 * j22 - j12 * j21
            p0 = max(p0 - (j22 * r1 - j12 * r2) / det, 0.0)
            p1 = max(p1 - (j11 * r2 - j21 * r1) / det, 0.0)
        d0 = p0 - p_prev[i, 0]
        d1 = p1 - p_prev[i, 1]
        dp[i, 0], dp[i, 1] = d0, d1
        delta[i, 0] = delta0[i, 0] + (rail_z_fixed[i, 0] - (a11 * d0 + a12 * d1) - s0 * p0)
        delta[i, 0] -= wheel_z[i, 0]
        delta[i, 1] = delta0[i, 1] + (rail_z_fixed[i, 1] - (a21 * d0 + a22 * d1) - s1 * p1)
        delta[i, 1] -= wheel_z[i, 1]
    return dp, delta


@numba.njit(cache=True, nogil=True)
def locate_on_line(x, line_x, line_dofs, y_off, z_off, station0, dofs, vert, lat, station):
    """Contact rows of the points ``x`` that lie on one line (others are left untouched).

    For a point in element [x_e, x_e+1] of length L at ξ = (x − x_e)/L, with cubic Hermite
    functions N₁…N₄ of ξ: vertical w = N₁ u_z,a − N₂ L θ_y,a + N₃ u_z,b − N₄ L θ_y,b
    (θ_y = −dw/dx) plus y_off θ_x interpolated linearly; lateral v = N₁ u_y,a + N₂ L θ_z,a +
    N₃ u_y,b + N₄ L θ_z,b (θ_z = +dv/dx) minus z_off θ_x (:mod:`railbridge.solver.track_lines`).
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
