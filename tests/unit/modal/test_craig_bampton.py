"""Craig–Bampton reduction (railbridge.modal.craig_bampton) on a small spring–mass system:
the model hierarchy (all modes kept = the full system), static exactness for loads on the
kept DOFs at any cut-off, and the groups' dense blocks."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from railbridge.modal.craig_bampton import craig_bampton
from railbridge.solver.structural import NewmarkState, StructuralNewmark

RNG = np.random.default_rng(21)
N = 60
BOUNDARY = np.arange(10)  # the "rail": DOFs 0-9, tied to two interior parts


def _system():
    """A chain 0-…-9 (boundary), interior parts 10-34 and 35-59 (no spring 34-35), tied to
    the boundary by springs 9-10 and 4-35 and to ground at their far ends; a damper 20-21."""
    springs = [(i, i + 1) for i in range(N - 1) if i != 34 and i != 9] + [(9, 10), (4, 35)]
    k = sp.lil_array((N, N))
    for i, j in springs:
        kij = 1e6 * (1.0 + RNG.random())
        k[i, i] += kij
        k[j, j] += kij
        k[i, j] -= kij
        k[j, i] -= kij
    for i in (0, 34, 59):  # to ground
        k[i, i] += 2e6
    m = sp.diags(10.0 * (1.0 + RNG.random(N)))
    damper = sp.csr_array(([1.0, -1.0], ([0, 0], [20, 21])), shape=(1, N))
    c = 1e-4 * k + 50.0 * m + 3e3 * (damper.T @ damper)
    return sp.csr_array(m), sp.csr_array(c), sp.csr_array(k), damper


def test_all_modes_kept_reproduce_the_full_eigenfrequencies():
    """With the cut-off above every interior mode the basis spans the whole space: the
    reduced eigenvalues are the full ones (round-off of the transformation)."""
    m, c, k, damper = _system()
    red = craig_bampton(m, c, k, BOUNDARY, cutoff_Hz=1e9, damper_rows=damper)
    assert red.n_dofs == N and red.n_damper_shapes == 0  # a full basis leaves no room
    full = sla.eigh(k.toarray(), m.toarray(), eigvals_only=True)
    reduced = sla.eigh(red.stiffness.toarray(), red.mass.toarray(), eigvals_only=True)
    np.testing.assert_allclose(reduced, full, rtol=1e-9)  # 1e-9: conditioning of K (1e6/10)


def test_static_response_to_loads_on_the_kept_dofs_is_exact_at_any_cutoff():
    """Constraint modes make the reduction exact for static loads on the boundary, whatever
    the modes kept (Craig & Bampton 1968): here one mode per part."""
    m, c, k, damper = _system()
    cutoff = 1.01 * max(
        np.sqrt(sla.eigh(k.toarray()[np.ix_(p, p)], m.toarray()[np.ix_(p, p)])[0][0]) / 2 / np.pi
        for p in (np.arange(10, 35), np.arange(35, 60))
    )
    red = craig_bampton(m, c, k, BOUNDARY, cutoff_Hz=cutoff, damper_rows=damper)
    assert red.mode_frequencies_Hz.size == 2 and red.n_damper_shapes == 1
    f = np.zeros(N)
    f[BOUNDARY] = RNG.standard_normal(BOUNDARY.size)
    u_full = np.linalg.solve(k.toarray(), f)
    q = np.linalg.solve(red.stiffness.toarray(), red.transformation.T @ f)
    scale = abs(u_full).max()
    # 1e-9: the conditioning of K (springs 1e6 N/m, masses 10 kg) over the solves
    np.testing.assert_allclose(red.transformation @ q, u_full, rtol=1e-9, atol=1e-9 * scale)


def test_each_part_has_its_own_dense_block():
    """Two interior parts tied to different boundary DOFs: two disjoint blocks, each with
    its interface DOF and its modal coordinates; together they hold every modal one."""
    m, c, k, damper = _system()
    red = craig_bampton(m, c, k, BOUNDARY, cutoff_Hz=1e9, damper_rows=damper)
    assert len(red.dense_blocks) == 2
    a, b = (set(x.tolist()) for x in red.dense_blocks)
    assert not a & b
    assert {9, 4} <= a | b and 9 in (a if 9 in a else b) and (4 in a) != (9 in a)
    assert set(range(BOUNDARY.size, red.n_dofs)) <= a | b


def test_dense_blocks_give_the_same_history_product():
    """StructuralNewmark with the reduced system's dense blocks (BLAS) gives the product of
    the sparse kernel alone, to round-off."""
    m, c, k, damper = _system()
    red = craig_bampton(m, c, k, BOUNDARY, cutoff_Hz=1e9, damper_rows=damper)
    plain = StructuralNewmark(red.mass, red.damping, red.stiffness, 1e-3)
    blocked = StructuralNewmark(
        red.mass, red.damping, red.stiffness, 1e-3, dense_blocks=red.dense_blocks
    )
    state = NewmarkState(*(RNG.standard_normal(red.n_dofs) for _ in range(3)))
    want = plain.history_load(state)
    got = blocked.history_load(state)
    # the same products summed in another order
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * abs(want).max())


def test_parts_sharing_a_boundary_dof_stay_apart_and_exact():
    """Both interior parts tied to the same boundary DOF 9 (a pier top under two spans):
    still two groups; the shared DOF is in neither dense block, the blocks' history product
    is the sparse one's and all modes kept give the full eigenfrequencies."""
    m, c, k, damper = _system()
    k = sp.lil_array(k)
    kij = k[4, 35]  # move the spring 4-35 to 9-35
    for i, j in ((4, 35), (9, 35)):
        sign = 1.0 if (i, j) == (4, 35) else -1.0
        k[i, i] += sign * kij
        k[j, j] += sign * kij
        k[i, j] -= sign * kij
        k[j, i] -= sign * kij
    k = sp.csr_array(k)
    red = craig_bampton(m, c, k, BOUNDARY, cutoff_Hz=1e9, damper_rows=damper)
    assert len(red.groups) == 2 and all(9 in g for g in red.groups)
    a, b = (set(x.tolist()) for x in red.dense_blocks)
    assert not a & b and 9 not in a | b
    plain = StructuralNewmark(red.mass, red.damping, red.stiffness, 1e-3)
    blocked = StructuralNewmark(
        red.mass, red.damping, red.stiffness, 1e-3, dense_blocks=red.dense_blocks
    )
    state = NewmarkState(*(RNG.standard_normal(red.n_dofs) for _ in range(3)))
    want = plain.history_load(state)
    # the same products summed in another order
    np.testing.assert_allclose(
        blocked.history_load(state), want, rtol=1e-12, atol=1e-12 * abs(want).max()
    )
    full = sla.eigh(k.toarray(), m.toarray(), eigvals_only=True)
    reduced = sla.eigh(red.stiffness.toarray(), red.mass.toarray(), eigvals_only=True)
    np.testing.assert_allclose(reduced, full, rtol=1e-9)  # 1e-9: conditioning of K
