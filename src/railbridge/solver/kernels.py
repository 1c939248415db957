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
from railbridge.contact.wheel_rail import wheel_force

__all__ = [
    "flushed_copy",
    "hertz_newton",
    "lateral_newton",
    "newmark_finish",
    "newmark_history",
    "observe_into",
    "support_predict",
    "support_update",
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


@numba.njit(cache=True, nogil=True)
def lateral_newton(
    constants, delta, y_base, yd_base, c_dyn, series_y, q_prev, wheel, contact_ydot, a1, iterations
):
    r"""Quasi-Newton on the lateral forces Q of every wheelset, then the final forces.

    The rail's lateral position at a contact follows Q through its compliance,
    y = y_base + c_dyn ΔQ + s_y Q, and its velocity ẏ = ẏ_base + a1 c_dyn ΔQ (Newmark);
    the creep force falls with the rail's velocity as dQ/dẏ = −f22/v (unsaturated), so
    each update divides the residual by J = 1 + (f22/v) a1 c_dyn (saturation only slows
    convergence). ``wheel`` (n, 4): the wheelset's lateral displacement, yaw relative to the
    track, yaw rate and spin rate; ``contact_ydot`` (n, 2): the contact points' lateral
    velocities. Wheel forces by :func:`railbridge.contact.wheel_rail.wheel_force`.
    Returns P, Q on the rail, longitudinal on the rail and flange force, each (n, 2).
    """
    n = delta.shape[0]
    f22_ref, n_ref, v = constants[2], constants[4], constants[13]
    normal = np.zeros((n, 2))
    lateral = np.zeros((n, 2))
    longitudinal = np.zeros((n, 2))
    flange = np.zeros((n, 2))
    q = np.empty(2)
    y_rail = np.empty(2)
    yd_rail = np.empty(2)
    for i in range(n):
        q[0], q[1] = q_prev[i, 0], q_prev[i, 1]
        for iteration in range(iterations + 1):
            for s in range(2):
                dq = q[s] - q_prev[i, s]
                y_rail[s] = y_base[i, s] + c_dyn[i, s] * dq + series_y[i, s] * q[s]
                yd_rail[s] = yd_base[i, s] + a1 * c_dyn[i, s] * dq
            y_rel = wheel[i, 0] - (y_rail[0] + y_rail[1]) / 2.0
            for s in range(2):
                p_s, q_s, fx_s, fl_s = wheel_force(
                    delta[i, s],
                    y_rel,
                    contact_ydot[i, s] - yd_rail[s],
                    wheel[i, 1],
                    wheel[i, 2],
                    wheel[i, 3],
                    s,
                    constants,
                )
                normal[i, s], lateral[i, s] = p_s, q_s
                longitudinal[i, s], flange[i, s] = fx_s, fl_s
            if iteration == iterations:
                break
            for s in range(2):
                f22 = f22_ref * (normal[i, s] / n_ref) ** (2.0 / 3.0)
                jac = 1.0 + f22 / v * a1 * c_dyn[i, s]
                q[s] = q[s] - (q[s] - lateral[i, s]) / jac
    return normal, lateral, longitudinal, flange


@numba.njit(cache=True, nogil=True)
def support_predict(k, m, c, sign, coefficients, ys, vs, acc, f_prev, one_minus, alpha):
    r"""Newmark prediction of SDOF rail supports (k, m, c) under the previous force share.

    k_eff = k + a1 c + a0 m; y* = (sign (1 − α) F_prev + m (a0 y + a2 ẏ + a3 ÿ)
    + c (a1 y + a4 ẏ + a5 ÿ)) / k_eff and ẏ* = a1 (y* − y) − a4 ẏ − a5 ÿ (Newmark 1959).
    ``ys, vs, acc, f_prev`` (n, 2); ``one_minus`` = 1 − α (n, 1); ``alpha`` (n,). Returns
    y*, ẏ*, the support's compliance (1 − α)²/k_eff (n, 1) and the blend's series
    compliance 2 α (1 − α)/k (n, 1).
    """
    a0, a1, a2, a3, a4, a5 = coefficients
    k_eff = k + a1 * c + a0 * m
    n = ys.shape[0]
    ys_star = np.empty((n, 2))
    vs_star = np.empty((n, 2))
    compliance = np.empty((n, 1))
    series = np.empty((n, 1))
    for i in range(n):
        om = one_minus[i, 0]
        for s in range(2):
            hist = m * (a0 * ys[i, s] + a2 * vs[i, s] + a3 * acc[i, s]) + c * (
                a1 * ys[i, s] + a4 * vs[i, s] + a5 * acc[i, s]
            )
            y_new = (sign * om * f_prev[i, s] + hist) / k_eff
            ys_star[i, s] = y_new
            vs_star[i, s] = a1 * (y_new - ys[i, s]) - a4 * vs[i, s] - a5 * acc[i, s]
        compliance[i, 0] = om * om / k_eff
        series[i, 0] = 2.0 * alpha[i] * om / k
    return ys_star, vs_star, compliance, series


@numba.njit(cache=True, nogil=True)
def support_update(k, m, c, sign, coefficients, dt, ys, vs, acc, ys_star, one_minus, df):
    """Newmark update of the supports of :func:`support_predict` with the step's force
    change ΔF: y = y* + sign (1 − α) ΔF / k_eff, then ÿ and ẏ (average acceleration).
    Returns the new y, ẏ, ÿ (n, 2)."""
    a0, a1, a2, a3, _, _ = coefficients
    k_eff = k + a1 * c + a0 * m
    n = ys.shape[0]
    ys_new = np.empty((n, 2))
    vs_new = np.empty((n, 2))
    acc_new = np.empty((n, 2))
    for i in range(n):
        om = one_minus[i, 0]
        for s in range(2):
            y = ys_star[i, s] + sign * om * df[i, s] / k_eff
            a_new = a0 * (y - ys[i, s]) - a2 * vs[i, s] - a3 * acc[i, s]
            ys_new[i, s] = y
            acc_new[i, s] = a_new
            vs_new[i, s] = vs[i, s] + 0.5 * dt * (acc[i, s] + a_new)
    return ys_new, vs_new, acc_new


@numba.njit(cache=True, nogil=True)
def observe_into(indptr, indices, data, u, v, a, out_u, out_v, out_a):
    """Observation rows (CSR) applied to u, v and a at once, written into the given rows of
    the history (the sums in the order of SciPy's CSR product, so the values are the same)."""
    for r in range(indptr.size - 1):
        su = 0.0
        sv = 0.0
        sa = 0.0
        for p in range(indptr[r], indptr[r + 1]):
            j = indices[p]
            su += data[p] * u[j]
            sv += data[p] * v[j]
            sa += data[p] * a[j]
        out_u[r], out_v[r], out_a[r] = su, sv, sa
