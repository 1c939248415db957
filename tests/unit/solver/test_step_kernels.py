"""The step's compiled kernels of issue 27 do the NumPy expressions they replace, to the last
bit: each test holds the NumPy form that was in the time loop before and compares exactly."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from railbridge.contact.wheel_rail import (
    WheelRailLaw,
    law_constants,
    reference_constants,
    wheelset_forces,
)
from railbridge.params import scenario_from_dict
from railbridge.solver.kernels import (
    lateral_newton,
    observe_into,
    support_predict,
    support_update,
)
from railbridge.structure.line_kernels import (
    gather_newmark_velocity,
    gather_rows,
    locate_on_line,
    station_blocks,
)
from railbridge.structure.model import build_structure
from railbridge.structure.track_lines import track_geometry

RNG = np.random.default_rng(27)
N_WS = 12
LAW = WheelRailLaw(
    wheel_radius_m=0.43,
    half_gauge_m=0.7465,
    hertz_constant_m_per_N23=4.6e-8,
    equivalent_conicity=0.15,
    contact_angle_rad=0.025,
    contact_angle_gradient_per_m=0.5,
    flange_clearance_m=0.006,
    flange_stiffness_N_per_m=5e7,
    friction_coefficient=0.3,
)
COEFFICIENTS = (1e8, 1e4, 2e4, 1.0, 1.0, 0.0)  # a0…a5 of Newmark at Δt = 2e-4 s


def _numpy_lateral(law, ref, delta, base, c_dyn, series_y, q_prev, qw, qwd, cpd, yaw_rel, a1, v):
    """The quasi-Newton on Q as the time loop did it in NumPy before issue 27."""
    y_base, yd_base = base
    q_new = q_prev.copy()
    for iteration in range(3):
        dq = q_new - q_prev
        y_rail = y_base + c_dyn * dq + series_y * q_new
        yd_rail = yd_base + a1 * c_dyn * dq
        y_rel = qw[:, 0] - y_rail.mean(axis=1)
        forces = wheelset_forces(
            law, ref, delta, y_rel, cpd[:, :, 1] - yd_rail, yaw_rel, qwd[:, 4], qwd[:, 3], v
        )
        if iteration == 2:
            break
        f22 = ref[1] * (forces.normal_N / ref[3]) ** (2.0 / 3.0)
        q_new = q_new - (q_new - forces.lateral_on_rail_N) / (1.0 + f22 / v * a1 * c_dyn)
    return forces


def test_lateral_newton_equals_the_numpy_iteration():
    v, a1 = 97.2, 1e4
    ref = reference_constants(LAW, 7e4)
    delta = LAW.hertz_constant_m_per_N23 * (7e4 * (1 + 0.2 * RNG.random((N_WS, 2)))) ** (2 / 3)
    delta[0, 1] = -1e-6  # one wheel in flight
    y_base = 1e-3 * RNG.standard_normal((N_WS, 2))
    yd_base = 1e-2 * RNG.standard_normal((N_WS, 2))
    c_dyn = 1e-9 * RNG.random((N_WS, 2))
    series_y = 1e-10 * RNG.random((N_WS, 2))
    q_prev = 3e3 * RNG.standard_normal((N_WS, 2))
    qw = 4e-3 * RNG.standard_normal((N_WS, 5))  # some beyond the 6 mm clearance: flange
    qw[1, 0] = 9e-3
    qwd = 1e-1 * RNG.standard_normal((N_WS, 5))
    cpd = 1e-1 * RNG.standard_normal((N_WS, 2, 3))
    yaw_rel = 1e-3 * RNG.standard_normal(N_WS)
    expected = _numpy_lateral(
        LAW, ref, delta, (y_base, yd_base), c_dyn, series_y, q_prev, qw, qwd, cpd, yaw_rel, a1, v
    )
    wheel = np.column_stack([qw[:, 0], yaw_rel, qwd[:, 4], qwd[:, 3]])
    got = lateral_newton(
        law_constants(LAW, ref, v),
        delta,
        y_base,
        yd_base,
        c_dyn,
        series_y,
        q_prev,
        wheel,
        np.ascontiguousarray(cpd[:, :, 1]),
        a1,
        2,
    )
    assert expected.flange_N[1, 0] > 0.0 and expected.normal_N[0, 1] == 0.0  # both cases met
    for want, have in zip(
        (
            expected.normal_N,
            expected.lateral_on_rail_N,
            expected.longitudinal_on_rail_N,
            expected.flange_N,
        ),
        got,
        strict=True,
    ):
        np.testing.assert_array_equal(have, want)


def test_support_predict_and_update_equal_the_numpy_newmark():
    k, m, c, sign, dt = 6e7, 90.0, 5e4, -1.0, 2e-4
    a0, a1, a2, a3, a4, a5 = COEFFICIENTS
    ys, vs, acc, f_prev, df = (RNG.standard_normal((N_WS, 2)) for _ in range(5))
    alpha = RNG.random(N_WS)
    one_minus = 1.0 - alpha[:, None]
    k_eff = k + a1 * c + a0 * m
    hist = m * (a0 * ys + a2 * vs + a3 * acc) + c * (a1 * ys + a4 * vs + a5 * acc)
    ys_star = (sign * one_minus * f_prev + hist) / k_eff
    vs_star = a1 * (ys_star - ys) - a4 * vs - a5 * acc
    got = support_predict(k, m, c, sign, COEFFICIENTS, ys, vs, acc, f_prev, one_minus, alpha)
    want = (ys_star, vs_star, one_minus**2 / k_eff, 2.0 * alpha[:, None] * one_minus / k)
    for have, expected in zip(got, want, strict=True):
        np.testing.assert_array_equal(have, expected)
    ys_new = ys_star + sign * one_minus * df / k_eff
    acc_new = a0 * (ys_new - ys) - a2 * vs - a3 * acc
    vs_new = vs + 0.5 * dt * (acc + acc_new)
    got = support_update(k, m, c, sign, COEFFICIENTS, dt, ys, vs, acc, ys_star, one_minus, df)
    for have, expected in zip(got, (ys_new, vs_new, acc_new), strict=True):
        np.testing.assert_array_equal(have, expected)


def test_newmark_velocity_at_the_rows_equals_gathering_the_full_velocity():
    n = 300
    u_new, u, v, a = (RNG.standard_normal(n) for _ in range(4))
    dofs = RNG.integers(-1, n, size=(N_WS, 20))
    vertical, lateral = RNG.standard_normal((2, N_WS, 2, 20))
    _, a1, _, _, a4, a5 = COEFFICIENTS
    expected = gather_rows(a1 * (u_new - u) - a4 * v - a5 * a, dofs, vertical, lateral)
    got = gather_newmark_velocity(u_new, u, v, a, a1, a4, a5, dofs, vertical, lateral)
    for have, want in zip(got, expected, strict=True):  # vertical, then lateral
        np.testing.assert_array_equal(have, want)


def test_observe_into_equals_scipys_product():
    n = 400
    obs = sp.csr_array(sp.random(30, n, density=0.05, random_state=4, format="csr"))
    u, v, a = (RNG.standard_normal(n) for _ in range(3))
    out = np.zeros((3, 30))
    observe_into(obs.indptr, obs.indices, obs.data, u, v, a, out[0], out[1], out[2])
    for row, x in zip(out, (u, v, a), strict=True):
        np.testing.assert_array_equal(row, obs @ x)


@pytest.mark.parametrize(
    "changes",
    [{}, {"track": {"model": "none"}, "bridge": {"n_spans": 2}}],
    ids=["rails", "two-span girder lines"],
)
def test_compiled_rows_equal_the_line_by_line_rows_times_the_weight(changes):
    """TrackGeometry.rows (one kernel over both sides' packed lines) equals placing the
    points line by line with ``locate_on_line``, side by side, scaled by the weight."""
    geometry = track_geometry(build_structure(scenario_from_dict(changes)))
    lo, hi = geometry.x_range
    x = np.concatenate([np.linspace(lo - 3.0, hi + 3.0, 57), [lo, hi]])
    weight = RNG.random(x.size)
    n = x.size
    dofs = -np.ones((n, 20), dtype=np.int64)
    vertical, lateral = np.zeros((n, 2, 20)), np.zeros((n, 2, 20))
    station = -np.ones(n, dtype=np.int64)
    for side, lines in enumerate((geometry.left, geometry.right)):
        d, v, w = -np.ones((n, 10), dtype=np.int64), np.zeros((n, 10)), np.zeros((n, 10))
        st = station if side == 0 else -np.ones(n, dtype=np.int64)
        for li in lines:
            locate_on_line(x, li.x, li.dofs, li.y_off, li.z_off, li.station0, d, v, w, st)
        dofs[:, 10 * side : 10 * side + 10] = d
        vertical[:, side, 10 * side : 10 * side + 10] = v * weight[:, None]
        lateral[:, side, 10 * side : 10 * side + 10] = w * weight[:, None]
    got = geometry.rows(x, weight=weight)
    assert (station >= 0).sum() > 40  # most points on a line, some off
    np.testing.assert_array_equal(got.dofs, dofs)
    np.testing.assert_array_equal(got.station, station)
    np.testing.assert_array_equal(got.vertical, vertical)
    np.testing.assert_array_equal(got.lateral, lateral)
    plain = geometry.rows(x)  # no weight: the weight 1
    np.testing.assert_array_equal(plain.vertical * weight[:, None, None], vertical)


def test_station_blocks_read_the_entries_of_the_dense_matrix():
    """The Green's 20 × 20 station blocks, looked up column by column, are the entries of
    the dense matrix: 0 for removed DOFs, DOFs without a column and dropped entries."""
    n, n_cols = 80, 50
    g = sp.csc_array(sp.random(n, n_cols, density=0.3, random_state=9, format="csc"))
    g.sort_indices()
    g = sp.csc_array((g.data, g.indices.astype(np.int32), g.indptr.astype(np.int32)), g.shape)
    support = np.sort(RNG.choice(n, size=n_cols, replace=False))
    col_of = -np.ones(n, dtype=np.int64)
    col_of[support] = np.arange(n_cols)
    dofs = RNG.integers(-1, n, size=(7, 20))
    got = station_blocks(g.indptr, g.indices, g.data, col_of, dofs)
    dense = g.toarray()
    want = np.zeros_like(got)
    for st, i, j in np.ndindex(*got.shape):
        di, dj = dofs[st, i], dofs[st, j]
        if di >= 0 and dj >= 0 and col_of[dj] >= 0:
            want[st, i, j] = dense[di, col_of[dj]]
    assert np.count_nonzero(want) > 100
    np.testing.assert_array_equal(got, want)
