"""Compiled kernels do the NumPy expressions they replace, to the last bit (issue 11)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from railbridge.solver.kernels import (
    flushed_copy,
    hertz_newton,
    newmark_finish,
    newmark_history,
)
from railbridge.solver.structural import StructuralNewmark
from railbridge.structure.line_kernels import accumulate_columns

RNG = np.random.default_rng(11)


class _State:
    def __init__(self, u, v, a):
        self.u, self.v, self.a = u, v, a


def _spd(n):
    a = sp.random(n, n, density=0.05, random_state=3, format="csr")
    return sp.csr_array(a @ a.T + n * sp.eye(n))


def test_newmark_history_and_finish_equal_the_numpy_expressions():
    n = 60
    m, c, k = _spd(n), 0.1 * _spd(n), 1e3 * _spd(n)
    integ = StructuralNewmark(m, c, k, 1e-3)
    u, v, a = (RNG.standard_normal(n) for _ in range(3))
    a0, a1, a2, a3, a4, a5 = integ.c
    expected = m @ (a0 * u + a2 * v + a3 * a) + c @ (a1 * u + a4 * v + a5 * a)
    mu, cu = sp.csr_array(sp.triu(m, format="csr")), sp.csr_array(sp.triu(c, format="csr"))
    got = newmark_history(
        mu.indptr, mu.indices, mu.data, cu.indptr, cu.indices, cu.data, u, v, a, integ.c
    )
    # upper triangles, each entry used twice: the same products summed in another order
    np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-13 * np.abs(expected).max())
    np.testing.assert_allclose(
        integ.history_load(_State(u, v, a)),
        expected,
        rtol=1e-13,
        atol=1e-13 * np.abs(expected).max(),
    )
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


def _newton_reference(p_prev, a_vv, series, rail_z_fixed, delta0, wheel_z, g_hertz, iterations):
    """The NumPy form of the vertical contact Newton (per wheelset, 2 × 2 closed form)."""
    p = p_prev.copy()
    for _ in range(iterations):
        dp = p - p_prev
        w_rail = rail_z_fixed - np.einsum("nab,nb->na", a_vv, dp) - series * p
        pos = np.maximum(delta0 + w_rail - wheel_z, 0.0)
        h = (pos / g_hertz) ** 1.5
        dh = 1.5 * np.sqrt(pos) / g_hertz**1.5
        j11 = 1.0 + dh[:, 0] * (a_vv[:, 0, 0] + series[:, 0])
        j12 = dh[:, 0] * a_vv[:, 0, 1]
        j21 = dh[:, 1] * a_vv[:, 1, 0]
        j22 = 1.0 + dh[:, 1] * (a_vv[:, 1, 1] + series[:, 1])
        r1, r2 = p[:, 0] - h[:, 0], p[:, 1] - h[:, 1]
        det = j11 * j22 - j12 * j21
        step = np.column_stack([(j22 * r1 - j12 * r2) / det, (j11 * r2 - j21 * r1) / det])
        p = np.maximum(p - step, 0.0)
    dp = p - p_prev
    w_rail = rail_z_fixed - np.einsum("nab,nb->na", a_vv, dp) - series * p
    return dp, delta0 + w_rail - wheel_z


def test_hertz_newton_equals_the_numpy_form():
    n = 32
    g = 5e-8
    p_prev = RNG.uniform(5e4, 9e4, (n, 2))
    a = RNG.uniform(1e-10, 3e-10, (n, 2, 2))
    a_vv = 0.5 * (a + a.transpose(0, 2, 1))
    series = RNG.uniform(0.0, 1e-9, (n, 2))
    delta0 = g * p_prev ** (2.0 / 3.0)
    rail = RNG.normal(0.0, 2e-5, (n, 2))
    wheel = RNG.normal(0.0, 2e-5, (n, 2))
    wheel[0] = 1e-3  # one wheelset lifts off: P = 0
    got = hertz_newton(p_prev, a_vv, series, rail, delta0, wheel, g, 4)
    expected = _newton_reference(p_prev, a_vv, series, rail, delta0, wheel, g, 4)
    # the same iteration in scalar form: round-off of a few operations per step
    np.testing.assert_allclose(got[0], expected[0], rtol=1e-12, atol=1e-8)
    np.testing.assert_allclose(got[1], expected[1], rtol=1e-12, atol=1e-18)
    assert np.all(got[0][0] == -p_prev[0])
