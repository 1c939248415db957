r"""Component-mode synthesis of the structure for coupled runs: rails kept, the rest in modes.

The wheels move along the rails, so every rail DOF stays a coordinate of its own (the
*boundary* b). Everything else (slab, mortar, girder, piers, bearings: the *interior* i) is
replaced by Craig & Bampton's basis (Craig & Bampton 1968, AIAA J. 6:1313; Craig &
Kurdila 2006, *Fundamentals of Structural Dynamics*, ch. 19):

.. math::
   u_i = \Psi\, u_b + \Phi\, \eta, \qquad \Psi = -K_{ii}^{-1} K_{ib},

with Ψ the static *constraint modes* (the interior's static response to each boundary DOF
it is tied to — in the track, the rail DOFs at the fasteners) and Φ the *fixed-interface
modes* of the interior with the rails held, M_ii-normalised, up to a cut-off frequency.
The bearing dampers (≈ 7·10⁷ N s/m across stiff bearings on the default bridge) are far from
proportional: their forces' static shapes K_ii⁻¹ B_iᵀ are added to Φ (load-dependent Ritz
vectors, Wilson, Yuan & Dickens 1982, as :mod:`railbridge.modal.basis` does for the
assessment), made M_ii-orthonormal to it. Without them the bearing forces were off by 1 %
at 500 Hz and 0.4 % at 1.5 kHz; with them 2e-5 at 500 Hz (docs/solver.md).

u = T q with q = [u_b, η] and T = [[I, 0], [Ψ, Φ]]; the reduced matrices are Tᵀ M T,
Tᵀ C T and Tᵀ K T (the damping projected in full, bearing dampers included). They stay
sparse: the rail–rail blocks are the rails' own, and the dense part couples only the
interface DOFs and the modal coordinates. The interior's eigen-analysis is done per connected
component (one per span when the spans share nothing but kept DOFs: the run keeps every rail
DOF and the piers, which each carry two spans' bearings), so that modes of identical spans
do not mix and each span has its own dense block; a boundary DOF tied to two components (a
pier top) stays in the sparse part. What stays FE besides the rails and piers is the
caller's choice: the run keeps a ballasted track's sleepers and ballast blocks too, whose
many local modes near 80–200 Hz would fill the basis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray
from scipy.sparse.csgraph import connected_components

from railbridge.fem.factor import factor_spd

__all__ = ["ReducedStructure", "craig_bampton"]

_FIRST_MODE_COUNT = 160  # modes asked of the first eigen-solve of a component
_GROWTH = 1.6  # more modes asked while the cut-off is not yet passed
_RITZ_RANK_TOL = 1e-10  # damper shapes below this share of the largest are dependent
_START_SEED = 20221128  # of the start vector of the eigen-solver (reproducible bases)


@dataclass(frozen=True)
class ReducedStructure:
    """The structure in coordinates q = [u_b, η] (module docstring).

    ``transformation`` T (n × n_q) gives the full DOFs u = T q; ``boundary`` the full DOF of
    each of the first ``boundary.size`` coordinates; ``mass``, ``damping``, ``stiffness``
    the reduced sparse matrices; ``mode_frequencies_Hz`` the fixed-interface modes kept;
    ``n_damper_shapes`` the Ritz vectors added; ``n_interface`` the boundary DOFs tied to
    the interior. ``groups`` holds each interior group's coordinates (the interface DOFs it
    is tied to, then its modal ones); ``dense_blocks`` the part of each that no other group
    shares, whose M and C blocks are full.
    """

    transformation: sp.csr_array
    boundary: NDArray
    mass: sp.csr_array
    damping: sp.csr_array
    stiffness: sp.csr_array
    mode_frequencies_Hz: NDArray
    n_damper_shapes: int
    n_interface: int
    cutoff_Hz: float
    dense_blocks: tuple[NDArray, ...] = ()  # per group: the coordinates only it holds
    groups: tuple[NDArray, ...] = ()  # per group: its coordinates (interface and modal)

    @property
    def n_dofs(self) -> int:
        return self.transformation.shape[1]

    def describe(self) -> str:
        """One line for the result's attributes."""
        return (
            f"Craig-Bampton: {self.boundary.size} DOFs kept FE, {self.n_interface} tied to "
            f"the rest by constraint modes, {self.mode_frequencies_Hz.size} fixed-interface "
            f"modes up to {self.cutoff_Hz:g} Hz and {self.n_damper_shapes} bearing-damper "
            f"shapes: {self.n_dofs} coordinates"
        )


def _modes_below(k_ii: sp.csc_array, m_ii: sp.csc_array, cutoff_Hz: float, factor):
    """Fixed-interface modes of one interior component up to ``cutoff_Hz`` (shift-invert
    Lanczos at 0 with ``factor`` of ``k_ii``; asked again with more modes until the cut-off
    is passed)."""
    n = k_ii.shape[0]
    if n <= _FIRST_MODE_COUNT + 2:  # small: all modes, densely
        w2, phi = sla.eigh(k_ii.toarray(), m_ii.toarray())
        f = np.sqrt(np.abs(w2)) / (2.0 * np.pi)
        keep = f <= cutoff_Hz
        return phi[:, keep], f[keep]
    k = _FIRST_MODE_COUNT
    inverse = spla.LinearOperator((n, n), matvec=factor.solve, dtype=float)
    while True:
        w2, phi = spla.eigsh(
            k_ii, k=k, M=m_ii, sigma=0.0, which="LM", OPinv=inverse, v0=_start_vector(n)
        )
        f = np.sqrt(np.abs(w2)) / (2.0 * np.pi)
        if f.max() > cutoff_Hz or k >= n - 2:
            order = np.argsort(f)
            f, phi = f[order], phi[:, order]
            keep = f <= cutoff_Hz
            return phi[:, keep], f[keep]
        k = min(n - 2, int(k * _GROWTH))


def _groups(k_ii: sp.csc_array) -> NDArray:
    """A group label per interior DOF: its connected component of K_ii (the interior parts
    that only boundary DOFs join: the spans of a viaduct, whose piers the run keeps FE)."""
    return connected_components(k_ii, directed=False)[1]


def _exclusive(q_c: NDArray, n_b: int, shared: NDArray) -> NDArray:
    """A group's coordinates for its dense block: its modal ones and the interface DOFs no
    other group is tied to. A boundary DOF tied to two groups (a pier top under two spans'
    bearings) stays in the sparse part, so that no entry is in two blocks."""
    modal = q_c >= n_b
    keep = modal.copy()
    keep[~modal] = ~shared[q_c[~modal]]
    return q_c[keep]


def _start_vector(n: int) -> NDArray:
    """ARPACK's starting vector, fixed: its default is random, and the basis (so the run's
    last digits) would change from run to run. Random entries, not ones: a start orthogonal
    to the antisymmetric modes of a symmetric structure would never find them."""
    return np.random.default_rng(_START_SEED).standard_normal(n)


def _with_damper_shapes(phi: NDArray, shapes: NDArray, m_ii: sp.csc_array) -> NDArray:
    """The damper shapes made M-orthogonal to Φ and M-orthonormal among themselves
    (dependent ones dropped)."""
    if shapes.shape[1] == 0:
        return np.zeros((phi.shape[0], 0))
    size = np.max(np.einsum("ij,ij->j", shapes, m_ii @ shapes))  # before Φ is taken out
    shapes = shapes - phi @ (phi.T @ (m_ii @ shapes))
    gram = shapes.T @ (m_ii @ shapes)
    w, v = np.linalg.eigh(0.5 * (gram + gram.T))
    keep = w > _RITZ_RANK_TOL * size  # what Φ (nearly) holds already adds nothing
    return shapes @ (v[:, keep] / np.sqrt(w[keep]))


def craig_bampton(
    mass: sp.sparray,
    damping: sp.sparray,
    stiffness: sp.sparray,
    boundary: NDArray,
    cutoff_Hz: float,
    damper_rows: sp.sparray | None = None,
) -> ReducedStructure:
    """Reduce (M, C, K) to the ``boundary`` DOFs plus modes of the rest (module docstring).

    Parameters
    ----------
    mass, damping, stiffness
        Sparse (n × n) matrices of the structure.
    boundary
        DOFs kept as coordinates (the rails'), in the order they take in q.
    cutoff_Hz
        Highest fixed-interface mode kept.
    damper_rows
        Rows (n_dampers × n) of the non-proportional dampers' relative displacements (the
        bearings'); their static shapes are added to the basis.
    """
    m_all, c_all, k_all = (sp.csr_array(a) for a in (mass, damping, stiffness))
    n = m_all.shape[0]
    boundary = np.asarray(boundary, dtype=np.int64)
    interior = np.setdiff1d(np.arange(n), boundary)
    if interior.size == 0:  # nothing to reduce (wheels on every DOF's line)
        return _kept_as_is(m_all, c_all, k_all, boundary, cutoff_Hz)
    k_ii = sp.csc_array(k_all[interior][:, interior])
    m_ii = sp.csc_array(m_all[interior][:, interior])
    tie = abs(k_all[interior][:, boundary]) + abs(c_all[interior][:, boundary])
    tie = sp.csc_array(tie + abs(m_all[interior][:, boundary]))
    interface = np.flatnonzero(np.diff(tie.indptr) > 0)  # positions in ``boundary``
    label = _groups(k_ii)
    n_b = boundary.size
    comps, freqs, n_shapes, next_q = [], [], 0, n_b
    tied = sp.csc_array(tie[:, interface])
    k_ib = sp.csc_array(k_all[interior][:, boundary[interface]])
    has_dampers = damper_rows is not None and damper_rows.shape[0] > 0
    dampers = sp.csc_array(sp.csr_array(damper_rows)[:, interior]) if has_dampers else None
    # boundary DOFs tied to more than one group (no dense block may hold them twice): the
    # groups of an interface column's interior rows differ (each column has at least one)
    row_group, starts = label[tied.indices], tied.indptr[:-1]
    shared = np.zeros(n_b, dtype=bool)
    if interface.size:
        shared[interface] = np.minimum.reduceat(row_group, starts) != np.maximum.reduceat(
            row_group, starts
        )
    # K_ii is block diagonal over the groups: each is factored, solved and reduced alone
    for group in range(label.max() + 1 if label.size else 0):
        idx = np.flatnonzero(label == group)
        k_c, m_c = sp.csc_array(k_ii[idx][:, idx]), sp.csc_array(m_ii[idx][:, idx])
        factor = factor_spd(k_c)
        ties = np.flatnonzero(np.diff(sp.csc_array(tied[idx]).indptr) > 0)  # its interface
        psi = -factor.solve(sp.csc_array(k_ib[idx][:, ties]).toarray())
        phi_c, f_c = _modes_below(k_c, m_c, cutoff_Hz, factor)
        if dampers is not None:  # the static shapes of the dampers acting on this group
            on_group = sp.csr_array(dampers[:, idx])
            own = np.diff(on_group.indptr) > 0
            shapes = factor.solve(on_group[own].toarray().T)
        else:
            shapes = np.zeros((idx.size, 0))
        extra = _with_damper_shapes(phi_c, shapes, m_c)
        n_shapes += extra.shape[1]
        n_modal = phi_c.shape[1] + extra.shape[1]
        x_c = np.hstack([psi, phi_c, extra])
        q_c = np.concatenate([interface[ties], next_q + np.arange(n_modal)])
        comps.append((idx, x_c, q_c))
        freqs.append(f_c)
        next_q += n_modal
    n_q = next_q
    t = _transformation(n, boundary, interior, comps, n_q)
    reduced = [_project(a, boundary, interior, comps, n_q) for a in (m_all, c_all, k_all)]
    return ReducedStructure(
        transformation=t,
        boundary=boundary,
        mass=reduced[0],
        damping=reduced[1],
        stiffness=reduced[2],
        mode_frequencies_Hz=np.concatenate(freqs) if freqs else np.zeros(0),
        n_damper_shapes=n_shapes,
        n_interface=int(interface.size),
        cutoff_Hz=float(cutoff_Hz),
        dense_blocks=tuple(_exclusive(q, n_b, shared) for _, _, q in comps),
        groups=tuple(q for _, _, q in comps),
    )


def _kept_as_is(m_all, c_all, k_all, boundary, cutoff_Hz) -> ReducedStructure:
    """Every DOF is a boundary DOF: T only orders them."""
    n = boundary.size
    t = sp.csr_array((np.ones(n), (boundary, np.arange(n))), shape=(n, n))
    m, c, k = (sp.csr_array(t.T @ (a @ t)) for a in (m_all, c_all, k_all))
    return ReducedStructure(t, boundary, m, c, k, np.zeros(0), 0, 0, float(cutoff_Hz))


def _transformation(n, boundary, interior, comps, n_q) -> sp.csr_array:
    """T (n × n_q): identity on the boundary, each component's [Ψ, Φ] on its coordinates."""
    rows, cols, vals = [boundary], [np.arange(boundary.size)], [np.ones(boundary.size)]
    for idx, x, q in comps:
        r, c = np.nonzero(x)
        rows.append(interior[idx][r])
        cols.append(q[c])
        vals.append(x[r, c])
    return sp.csr_array(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n_q)
    )


def _project(a: sp.csr_array, boundary, interior, comps, n_q) -> sp.csr_array:
    """Tᵀ A T block by block: the boundary's own block, each component's boundary–basis
    block A_bi X and basis block Xᵀ A_ii X (components share no interior DOF)."""
    a_bb = sp.coo_array(a[boundary][:, boundary])
    a_bi = sp.csr_array(a[boundary][:, interior])
    a_ii = sp.csr_array(a[interior][:, interior])
    rows, cols, vals = [a_bb.row], [a_bb.col], [a_bb.data]
    for idx, x, q in comps:
        sub = sp.csc_array(a_bi[:, idx])
        touched = np.unique(sub.indices)  # boundary DOFs tied to this component at all
        if touched.size:
            bi = sp.csr_array(sub)[touched] @ x  # (n_touched × d) dense
            r = np.repeat(touched, q.size)
            c = np.tile(q, touched.size)
            rows += [r, c]
            cols += [c, r]
            vals += [bi.ravel(), bi.ravel()]
        ii = x.T @ (a_ii[idx][:, idx] @ x)
        rows.append(np.repeat(q, q.size))
        cols.append(np.tile(q, q.size))
        vals.append((0.5 * (ii + ii.T)).ravel())
    out = sp.csr_array(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n_q, n_q)
    )
    out.sum_duplicates()
    return out
