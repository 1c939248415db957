"""Compiled loops of the time-stepping hot path (numba), each a plain function of arrays.

Only what a profile showed to matter is here (docs/performance.md). Each kernel does the
same floating-point operations in the same order as the NumPy expression it replaces, so
results do not change; ``cache=True`` keeps the compiled code beside the source, so only
the first run on a machine pays the compilation (about a second per kernel).
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = ["accumulate_columns", "flushed_copy", "newmark_finish", "newmark_history"]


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
    r"""M (a0 u + a2 v + a3 a) + C (a1 u + a4 v + a5 a) for CSR M and C, in one pass.

    The Newmark right-hand side carried by the state (Newmark 1959; Bathe 2014 §9.2.4),
    with the sums of each row taken in the order of SciPy's CSR product.
    """
    a0, a1, a2, a3, a4, a5 = coefficients
    n = u.size
    x1 = np.empty(n)
    x2 = np.empty(n)
    for i in range(n):
        x1[i] = a0 * u[i] + a2 * v[i] + a3 * a[i]
        x2[i] = a1 * u[i] + a4 * v[i] + a5 * a[i]
    out = np.empty(n)
    for i in range(n):
        s = 0.0
        for p in range(m_indptr[i], m_indptr[i + 1]):
            s += m_data[p] * x1[m_indices[p]]
        t = 0.0
        for p in range(c_indptr[i], c_indptr[i + 1]):
            t += c_data[p] * x2[c_indices[p]]
        out[i] = s + t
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
