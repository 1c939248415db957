r"""Newmark-β integration of small linear systems, batched over independent cases.

Solves :math:`M \ddot u + C \dot u + K u = f(t)` for a batch of systems that share their size
(for example one bearing model per damage rate) with the constant-average-acceleration
scheme (β = 1/4, γ = 1/2): unconditionally stable, second-order accurate, no numerical
damping, period elongation ≈ Ω²/12 for Ω = ω Δt (verification.md §4). The effective
stiffness of each system is inverted once; a step is then three batched mat-vecs.

This integrator is for the small dense systems of the bearing studies (seed §2–3). The coupled
train–track–bridge solver has its own sparse machinery.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railbridge.errors import NumericalError

__all__ = ["NewmarkHistory", "newmark_linear"]


@dataclass(frozen=True)
class NewmarkHistory:
    """Recorded histories, each shaped (n_steps + 1, n_batch, n_recorded)."""

    time_s: NDArray
    displacement: NDArray
    velocity: NDArray
    acceleration: NDArray


def _batched(matrix: ArrayLike, n_batch: int, n_dof: int, name: str) -> NDArray:
    a = np.asarray(matrix, dtype=float)
    if a.ndim == 2:
        a = np.broadcast_to(a, (n_batch, n_dof, n_dof))
    if a.shape != (n_batch, n_dof, n_dof):
        raise ValueError(f"{name} has shape {a.shape}; expected ({n_batch}, {n_dof}, {n_dof})")
    return a


def _matvec(a: NDArray, x: NDArray) -> NDArray:
    """Batched matrix-vector product (b, n, n) @ (b, n) -> (b, n)."""
    return (a @ x[..., None])[..., 0]


def newmark_linear(
    mass: ArrayLike,
    damping: ArrayLike,
    stiffness: ArrayLike,
    load: NDArray,
    time_step_s: float,
    *,
    record: ArrayLike | None = None,
    beta: float = 0.25,
    gamma: float = 0.5,
) -> NewmarkHistory:
    r"""Integrate batched linear systems from rest with the Newmark-β method.

    Parameters
    ----------
    mass, damping, stiffness
        Arrays (n_batch, n, n), or (n, n) shared by the whole batch.
    load
        External force at every time point, (n_steps + 1, n) shared by the batch or
        (n_steps + 1, n_batch, n).
    time_step_s
        Constant step Δt.
    record
        Indices of the DOFs to record (default: all).
    beta, gamma
        Newmark parameters (default: average acceleration).

    Returns
    -------
    NewmarkHistory
        Displacement, velocity and acceleration of the recorded DOFs at t = 0, Δt, ….

    Raises
    ------
    NumericalError
        If the response becomes non-finite.

    Notes
    -----
    Newmark (1959). With :math:`a_0 = 1/(\beta\Delta t^2)`, :math:`a_1 = \gamma/(\beta\Delta t)`
    the step solves :math:`(K + a_1 C + a_0 M) u_{n+1} = f_{n+1} + M(a_0 u_n + \dot u_n/(\beta
    \Delta t) + (1/(2\beta) - 1)\ddot u_n) + C(a_1 u_n + (\gamma/\beta - 1)\dot u_n +
    \Delta t(\gamma/(2\beta) - 1)\ddot u_n)`.
    """
    load = np.asarray(load, dtype=float)
    n_steps = load.shape[0] - 1
    n_dof = load.shape[-1]
    shapes = [np.asarray(m).shape for m in (mass, damping, stiffness)]
    n_batch = max([s[0] for s in shapes if len(s) == 3] + [load.shape[1] if load.ndim == 3 else 1])
    m = _batched(mass, n_batch, n_dof, "mass")
    c = _batched(damping, n_batch, n_dof, "damping")
    k = _batched(stiffness, n_batch, n_dof, "stiffness")
    if load.ndim == 2:
        load = np.broadcast_to(load[:, None, :], (n_steps + 1, n_batch, n_dof))
    if time_step_s <= 0.0:
        raise ValueError(f"time_step_s = {time_step_s}; allowed: > 0")
    rec = np.arange(n_dof) if record is None else np.asarray(record, dtype=int)

    dt = time_step_s
    a0 = 1.0 / (beta * dt**2)
    a1 = gamma / (beta * dt)
    a2 = 1.0 / (beta * dt)
    a3 = 1.0 / (2.0 * beta) - 1.0
    a4 = gamma / beta - 1.0
    a5 = dt * (gamma / (2.0 * beta) - 1.0)
    k_eff_inv = np.linalg.inv(k + a1 * c + a0 * m)

    u = np.zeros((n_batch, n_dof))
    v = np.zeros((n_batch, n_dof))
    # initial acceleration from the equation of motion at rest: M a = f(0)
    acc = np.linalg.solve(m, load[0][..., None])[..., 0]

    shape = (n_steps + 1, n_batch, rec.size)
    out_u, out_v, out_a = np.empty(shape), np.empty(shape), np.empty(shape)
    out_u[0], out_v[0], out_a[0] = u[:, rec], v[:, rec], acc[:, rec]
    for n in range(1, n_steps + 1):
        rhs = (
            load[n]
            + _matvec(m, a0 * u + a2 * v + a3 * acc)
            + _matvec(c, a1 * u + a4 * v + a5 * acc)
        )
        u_new = _matvec(k_eff_inv, rhs)
        acc_new = a0 * (u_new - u) - a2 * v - a3 * acc
        v = v + dt * ((1.0 - gamma) * acc + gamma * acc_new)
        u, acc = u_new, acc_new
        out_u[n], out_v[n], out_a[n] = u[:, rec], v[:, rec], acc[:, rec]
        if n % 1000 == 0 and not np.all(np.isfinite(u)):
            raise NumericalError("non-finite displacement", time_s=n * dt, step=n)
    if not np.all(np.isfinite(u)):
        raise NumericalError("non-finite displacement", time_s=n_steps * dt, step=n_steps)
    time = dt * np.arange(n_steps + 1)
    return NewmarkHistory(time, out_u, out_v, out_a)
