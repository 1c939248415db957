"""Compiled kernels do the NumPy expressions they replace, to the last bit (issue 11)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from railbridge.solver.kernels import (
    accumulate_columns,
    flushed_copy,
    newmark_finish,
    newmark_history,
)
from railbridge.solver.structural import StructuralNewmark

RNG = np.random.default_rng(11)


def _spd(n):
    a = sp.random(n, n, density=0.05, random_state=3, format="csr")
    return sp.csr_array(a @ a.T + n * sp.eye(n))


def test_newmark_history_and_finish_equal_the_numpy_expressions_bitwise():
    n = 60
    m, c, k = _spd(n), 0.1 * _spd(n), 1e3 * _spd(n)
    integ = StructuralNewmark(m, c, k, 1e-3)
    u, v, a = (RNG.standard_normal(n) for _ in range(3))
    a0, a1, a2, a3, a4, a5 = integ.c
    expected = m @ (a0 * u + a2 * v + a3 * a) + c @ (a1 * u + a4 * v + a5 * a)
    got = newmark_history(
        m.indptr, m.indices, m.data, c.indptr, c.indices, c.data, u, v, a, integ.c
    )
    np.testing.assert_array_equal(got, expected)
    u_new = RNG.standard_normal(n)
    u_new[3] = 1e-200  # flushed
    a_exp = a0 * (u_new - u) - a2 * v - a3 * a
    v_exp = v + integ.dt * ((1.0 - integ.gamma) * a + integ.gamma * a_exp)
    un, vn, an = newmark_finish(u, v, a, u_new.copy(), integ.c, integ.dt, integ.gamma, 1e-150)
    np.testing.assert_array_equal(vn, v_exp)
    np.testing.assert_array_equal(an, a_exp)
    assert un[3] == 0.0 and un[4] == u_new[4]


def test_accumulate_columns_equals_bincount_over_the_columns():
    g = sp.random(200, 40, density=0.2, random_state=5, format="csc")
    cols = np.array([3, 7, 8, 30])
    w = RNG.standard_normal(4)
    expected = np.asarray(g[:, cols] @ w).ravel()
    got = accumulate_columns(g.indptr, g.indices, g.data, cols, w, 200)
    # same products, summed per row in column order: equal to round-off of 4 terms
    np.testing.assert_allclose(got, expected, rtol=1e-14, atol=1e-15)


def test_flushed_copy_zeroes_only_the_tiny_values():
    x = np.array([1.0, -1e-200, 1e-149, 0.0, -2.0])
    out = flushed_copy(x, 1e-150)
    np.testing.assert_array_equal(out, [1.0, 0.0, 1e-149, 0.0, -2.0])
    assert x[1] == -1e-200  # a copy
