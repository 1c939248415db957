r"""Implicit Newmark integration of the linear track–bridge structure, factored once.

The structure is linear (DESIGN §3.7): :math:`M\ddot u + C\dot u + K u = f(t)` with sparse
M, C, K. The constant-average-acceleration Newmark scheme (β = 1/4, γ = 1/2) is
unconditionally stable and adds no numerical damping; its effective stiffness

.. math:: K_\text{eff} = K + \frac{\gamma}{\beta\Delta t} C + \frac{1}{\beta\Delta t^2} M

is constant, so it is factored once and every step costs one pair of triangular solves plus
two sparse mat-vecs. K_eff is symmetric positive definite: it is reordered by reverse
Cuthill–McKee and factored by banded Cholesky (LAPACK ``dpbtrf``/``dpbtrs``) when its
bandwidth is small (a track–bridge model is long and slender: ~120 for the default, 12k
DOF), which solves about 1.6× faster than SuperLU here; wide systems use SuperLU with a
symmetric ordering.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray
from scipy.linalg.lapack import dpbtrs
from scipy.sparse.csgraph import reverse_cuthill_mckee

__all__ = ["NewmarkState", "StructuralNewmark", "observation_rows"]

_MAX_BANDWIDTH = 400  # above this a banded factor costs more than SuperLU's sparse one
_FLUSH = 1e-150


@dataclass
class NewmarkState:
    """Displacement, velocity and acceleration of the structure at one time."""

    u: NDArray
    v: NDArray
    a: NDArray


class StructuralNewmark:
    """Newmark-β stepping of a constant sparse linear system (factor once, solve per step).

    Parameters
    ----------
    mass, damping, stiffness
        Sparse (n × n) matrices.
    time_step_s
        Constant step Δt.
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
    ) -> None:
        if time_step_s <= 0.0:
            raise ValueError(f"time_step_s = {time_step_s}; allowed: > 0")
        dt = time_step_s
        self.dt = dt
        self.beta, self.gamma = beta, gamma
        self.mass = sp.csr_array(mass)
        self.damping = sp.csr_array(damping)
        self.stiffness = sp.csr_array(stiffness)
        self.c = (
            1.0 / (beta * dt**2),  # a0
            gamma / (beta * dt),  # a1
            1.0 / (beta * dt),  # a2
            1.0 / (2.0 * beta) - 1.0,  # a3
            gamma / beta - 1.0,  # a4
            dt * (gamma / (2.0 * beta) - 1.0),  # a5
        )
        a0, a1 = self.c[0], self.c[1]
        k_eff = (self.stiffness + a1 * self.damping + a0 * self.mass).tocsc()
        self.n_dofs = k_eff.shape[0]
        perm = reverse_cuthill_mckee(sp.csr_matrix(k_eff), symmetric_mode=True)
        kp = sp.coo_matrix(sp.csr_matrix(k_eff)[perm][:, perm])
        bandwidth = int(np.max(kp.row - kp.col)) if kp.nnz else 0
        self.bandwidth = bandwidth
        self._lu = None
        if bandwidth <= _MAX_BANDWIDTH:
            lower = kp.row >= kp.col
            ab = np.zeros((bandwidth + 1, self.n_dofs))
            ab[(kp.row - kp.col)[lower], kp.col[lower]] = kp.data[lower]
            self._chol = sla.cholesky_banded(ab, lower=True)
            self._perm = perm
            self._inverse_perm = np.argsort(perm)
        else:
            # a symmetric fill-reducing order without pivoting: about a third of SuperLU's
            # default fill on SPD track models (benchmarks/fem_assembly.py)
            self._lu = spla.splu(
                k_eff,
                permc_spec="MMD_AT_PLUS_A",
                diag_pivot_thresh=0.0,
                options={"SymmetricMode": True},
            )

    def solve(self, rhs: NDArray) -> NDArray:
        """K_eff⁻¹ rhs (one or several right-hand sides as columns)."""
        b = np.array(rhs, dtype=float)
        # Waves decaying far from the train leave subnormal numbers (< 1e-308) in the state;
        # a triangular solve over them runs ~8× slower. Values below 1e-150 (of metres and
        # newtons) carry no physics: flush them to zero.
        b[np.abs(b) < _FLUSH] = 0.0
        if self._lu is not None:
            return self._lu.solve(b)
        x, info = dpbtrs(self._chol, b[self._perm], lower=1)
        if info != 0:
            raise RuntimeError(f"banded Cholesky solve failed (info = {info})")
        return x[self._inverse_perm]

    def history_load(self, state: NewmarkState) -> NDArray:
        """The part of the step's right-hand side carried by the current state."""
        a0, a1, a2, a3, a4, a5 = self.c
        return self.mass @ (a0 * state.u + a2 * state.v + a3 * state.a) + self.damping @ (
            a1 * state.u + a4 * state.v + a5 * state.a
        )

    def finish(self, state: NewmarkState, u_new: NDArray) -> NewmarkState:
        """Velocity and acceleration that go with the new displacement."""
        a0, _, a2, a3, _, _ = self.c
        a_new = a0 * (u_new - state.u) - a2 * state.v - a3 * state.a
        v_new = state.v + self.dt * ((1.0 - self.gamma) * state.a + self.gamma * a_new)
        for x in (u_new, v_new, a_new):  # see solve(): keep subnormals out of the state
            x[np.abs(x) < _FLUSH] = 0.0
        return NewmarkState(u_new, v_new, a_new)

    def step(self, state: NewmarkState, load_next: NDArray) -> NewmarkState:
        """One step under the external load at the new time."""
        return self.finish(state, self.solve(load_next + self.history_load(state)))

    def initial_acceleration(self, u: NDArray, v: NDArray, load: NDArray) -> NDArray:
        """a₀ from the equation of motion, M a = f − C v − K u (one extra factorisation)."""
        rhs = load - self.damping @ v - self.stiffness @ u
        return spla.spsolve(self.mass.tocsc(), rhs)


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
