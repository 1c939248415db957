r"""Implicit Newmark integration of the linear track–bridge structure, factored once.

The structure is linear (DESIGN §3.7): :math:`M\ddot u + C\dot u + K u = f(t)` with sparse
M, C, K. The constant-average-acceleration Newmark scheme (β = 1/4, γ = 1/2) is
unconditionally stable and adds no numerical damping; its effective stiffness

.. math:: K_\text{eff} = K + \frac{\gamma}{\beta\Delta t} C + \frac{1}{\beta\Delta t^2} M

is constant, so it is factored once (:mod:`railbridge.fem.factor`: sparse Cholesky by
CHOLMOD) and every step costs one pair of triangular solves plus two sparse mat-vecs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

from railbridge.fem.factor import factor_spd
from railbridge.solver.kernels import flushed_copy, newmark_finish, newmark_history

__all__ = ["CoupledLoop", "NewmarkState", "StructuralNewmark", "observation_rows"]

_FLUSH = 1e-150


@dataclass
class NewmarkState:
    """Displacement, velocity and acceleration of the structure at one time."""

    u: NDArray
    v: NDArray
    a: NDArray


class CoupledLoop(Protocol):
    """One train's share of a coupled step (:meth:`StructuralNewmark.coupled_step`)."""

    def load(self, integrator: StructuralNewmark, t: float) -> NDArray:
        """Its explicit predictions to t, and its previous forces at the new positions as a
        nodal load."""
        ...

    def contact(self, integrator: StructuralNewmark, u0: NDArray, state: NewmarkState) -> NDArray:
        """Its contact forces at t from the structure ``u0``; K_eff⁻¹ of their change."""
        ...


class StructuralNewmark:
    """Newmark-β stepping of a constant sparse linear system (factor once, solve per step).

    Parameters
    ----------
    mass, damping, stiffness
        Sparse (n × n) matrices.
    time_step_s
        Constant step Δt.
    method
        Factorisation of K_eff (:func:`railbridge.fem.factor.factor_spd`): ``"auto"``
        (CHOLMOD), ``"cholmod"``, ``"banded"`` or ``"superlu"``.
    dense_blocks
        Index sets whose blocks of M and C are (nearly) full — a reduced structure's modal
        and interface coordinates (:mod:`railbridge.modal.craig_bampton`): their history
        product is done by dense BLAS, the rest by the sparse kernel. The same matrices,
        the same product to round-off.
    """

    def __init__(
        self,
        mass: sp.sparray,
        damping: sp.sparray,
        stiffness: sp.sparray,
        time_step_s: float,
        *,
        beta: float = 0.25,
        gamma: float = 0.5,
        method: str = "auto",
        dense_blocks: tuple[NDArray, ...] = (),
    ) -> None:
        if time_step_s <= 0.0:
            raise ValueError(f"time_step_s = {time_step_s}; allowed: > 0")
        dt = time_step_s
        self.dt = dt
        self.beta, self.gamma = beta, gamma
        self.mass = sp.csr_array(mass)
        self.damping = sp.csr_array(damping)
        self.stiffness = sp.csr_array(stiffness)
        # M and C are symmetric: the history product reads their upper triangles only, and
        # the dense blocks (if any) by BLAS
        sparse_m, sparse_c = self.mass, self.damping
        self._dense = []
        for index in dense_blocks:
            index = np.asarray(index, dtype=np.int64)
            w_m = self.mass[index][:, index].toarray()
            self._dense.append((index, w_m, self.damping[index][:, index].toarray()))
            sparse_m, sparse_c = _without_block(sparse_m, index), _without_block(sparse_c, index)
        self._mass_upper = sp.csr_array(sp.triu(sparse_m, format="csr"))
        self._damping_upper = sp.csr_array(sp.triu(sparse_c, format="csr"))
        self.c = (
            1.0 / (beta * dt**2),  # a0
            gamma / (beta * dt),  # a1
            1.0 / (beta * dt),  # a2
            1.0 / (2.0 * beta) - 1.0,  # a3
            gamma / beta - 1.0,  # a4
            dt * (gamma / (2.0 * beta) - 1.0),  # a5
        )
        k_eff = self.effective_stiffness()
        self.n_dofs = k_eff.shape[0]
        self.factor = factor_spd(k_eff, method)

    def effective_stiffness(self) -> sp.csc_array:
        """K_eff = K + a1 C + a0 M, the matrix :meth:`solve` inverts (formed anew: for
        factors of its parts, :mod:`railbridge.structure.track_lines`)."""
        a0, a1 = self.c[0], self.c[1]
        return sp.csc_array(self.stiffness + a1 * self.damping + a0 * self.mass)

    def solve(self, rhs: NDArray) -> NDArray:
        """K_eff⁻¹ rhs (one right-hand side, or several as columns)."""
        # Waves decaying far from the train leave subnormal numbers (< 1e-308) in the state;
        # a triangular solve over them runs ~8× slower. Values below 1e-150 (of metres and
        # newtons) carry no physics: flush them to zero.
        b = np.asarray(rhs, dtype=float)
        if b.ndim == 1:
            b = flushed_copy(b, _FLUSH)
        else:
            b = np.array(b)
            b[np.abs(b) < _FLUSH] = 0.0
        return self.factor.solve(b)

    def history_load(self, state: NewmarkState) -> NDArray:
        """The part of the step's right-hand side carried by the current state,
        M (a0 u + a2 v + a3 a) + C (a1 u + a4 v + a5 a)."""
        m, c = self._mass_upper, self._damping_upper
        out = newmark_history(
            m.indptr,
            m.indices,
            m.data,
            c.indptr,
            c.indices,
            c.data,
            state.u,
            state.v,
            state.a,
            self.c,
        )
        if self._dense:
            a0, a1, a2, a3, a4, a5 = self.c
            for index, w_m, w_c in self._dense:
                u, v, a = state.u[index], state.v[index], state.a[index]
                out[index] += w_m @ (a0 * u + a2 * v + a3 * a) + w_c @ (a1 * u + a4 * v + a5 * a)
        return out

    def finish(self, state: NewmarkState, u_new: NDArray) -> NewmarkState:
        """Velocity and acceleration that go with the new displacement (subnormals flushed
        as in :meth:`solve`)."""
        return NewmarkState(
            *newmark_finish(state.u, state.v, state.a, u_new, self.c, self.dt, self.gamma, _FLUSH)
        )

    def step(self, state: NewmarkState, load_next: NDArray) -> NewmarkState:
        """One step under the external load at the new time."""
        return self.finish(state, self.solve(load_next + self.history_load(state)))

    def coupled_step(self, state: NewmarkState, loops: Sequence[CoupledLoop], t: float):
        """One step of the structure shared by several trains (DESIGN §3.7; the coupled
        kernels' steps 2 and 5): the one solve under the history and every loop's load at
        t, then the exact update by every loop's response to its force change. Returns the
        new state; each loop keeps what it needs of the step for its own finish."""
        load = self.history_load(state)
        for loop in loops:
            load = load + loop.load(self, t)
        u0 = self.solve(load)
        u_new = u0
        for loop in loops:
            u_new = u_new + loop.contact(self, u0, state)
        return self.finish(state, u_new)

    def initial_acceleration(self, u: NDArray, v: NDArray, load: NDArray) -> NDArray:
        """a₀ from the equation of motion, M a = f − C v − K u (one extra factorisation)."""
        rhs = load - self.damping @ v - self.stiffness @ u
        return spla.spsolve(self.mass.tocsc(), rhs)


def _without_block(a: sp.csr_array, index: NDArray) -> sp.csr_array:
    """``a`` with the entries of its (index × index) block removed."""
    inside = np.zeros(a.shape[0], dtype=bool)
    inside[index] = True
    coo = sp.coo_array(a)
    keep = ~(inside[coo.row] & inside[coo.col])
    return sp.csr_array((coo.data[keep], (coo.row[keep], coo.col[keep])), shape=a.shape)


def observation_rows(observe: ArrayLike | sp.sparray, n_dofs: int) -> sp.csr_array:
    """Observation rows as a sparse (n_observed × n_dofs) matrix.

    ``observe`` is either such a matrix already, or DOF indices to pick (one row each).
    """
    if sp.issparse(observe):
        return sp.csr_array(observe)
    dofs = np.atleast_1d(np.asarray(observe, dtype=np.int64))
    return sp.csr_array(
        (np.ones(dofs.size), (np.arange(dofs.size), dofs)), shape=(dofs.size, n_dofs)
    )
