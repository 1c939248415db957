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
    "flushed_copy",
    "hertz_newton",
    "newmark_finish",
    "newmark_history",
]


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
