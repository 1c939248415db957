r"""Coupled runs of the simplified vehicles: moving forces and sprung masses (verification).

Each axle acts at the middle of the track (half its force on each rail, or on the girder's
track line) and sees the mean vertical displacement of both rails. The structure is
integrated by Newmark with K_eff factored once; a sprung mass (Yang & Yau 1997: mass M on a
spring k and damper c, rigid massless wheel, no separation) by Zhai's explicit method. Its
contact force at t_{n+1},

.. math:: P = M g + k (w_c - y) + c (\dot w_c - \dot y),

depends on the rail displacement w_c at t_{n+1}, which in turn depends on P: with the local
compliance A = B K_eff⁻¹ Bᵀ of the contact points the coupled equations are solved exactly
(they are linear here), u_{n+1} = u⁰ + K_eff⁻¹ Bᵀ ΔP, one structural solve per step.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from railbridge.errors import NumericalError
from railbridge.solver.structural import NewmarkState, StructuralNewmark, observation_rows
from railbridge.solver.zhai import ZhaiState, zhai_predict
from railbridge.structure.track_lines import TrackGeometry
from railbridge.vehicle.static import GRAVITY_M_PER_S2

__all__ = ["SimpleHistory", "simulate_simple"]


@dataclass(frozen=True)
class SimpleHistory:
    """Recorded histories of a simple-vehicle run."""

    time_s: NDArray
    structure_displacement: NDArray  # (n_t, n_observed)
    structure_velocity: NDArray
    structure_acceleration: NDArray
    contact_force_N: NDArray  # (n_t, n_axles), downward on the track
    vehicle_displacement_m: NDArray  # (n_t, n_axles), sprung masses (zeros for forces)
    vehicle_acceleration_m_per_s2: NDArray


def simulate_simple(
    integrator: StructuralNewmark,
    geometry: TrackGeometry,
    *,
    axle_offsets_m: NDArray,
    speed_m_per_s: float,
    front_start_m: float,
    n_steps: int,
    observe: NDArray | sp.sparray,
    axle_loads_N: NDArray | None = None,
    sprung_mass_kg: NDArray | None = None,
    stiffness_N_per_m: NDArray | None = None,
    damping_N_s_per_m: NDArray | None = None,
    progress: Callable[[int], None] | None = None,
) -> SimpleHistory:
    """Run moving forces (``axle_loads_N``) or sprung masses (``sprung_mass_kg`` & c.).

    ``observe``: sparse observation rows (n_observed × n_dofs), or reduced DOF indices;
    their displacement, velocity and acceleration are recorded at every step.
    ``progress(step)`` is called after every step.
    """
    sprung = sprung_mass_kg is not None
    offsets = np.asarray(axle_offsets_m, dtype=float)
    n_ax = offsets.size
    if sprung:
        mass = np.broadcast_to(np.asarray(sprung_mass_kg, float), (n_ax,))
        k = np.broadcast_to(np.asarray(stiffness_N_per_m, float), (n_ax,))
        c = np.broadcast_to(np.asarray(damping_N_s_per_m, float), (n_ax,))
        p_static = mass * GRAVITY_M_PER_S2
    else:
        p_static = np.broadcast_to(np.asarray(axle_loads_N, float), (n_ax,))
    dt = integrator.dt
    n = integrator.n_dofs
    a1 = integrator.c[1]
    state = NewmarkState(np.zeros(n), np.zeros(n), np.zeros(n))
    veh = ZhaiState(np.zeros(n_ax), np.zeros(n_ax), np.zeros(n_ax))  # from static equilibrium
    p_prev = p_static.copy()

    n_rec = n_steps + 1
    obs = observation_rows(observe, n)
    rec_u = np.zeros((n_rec, obs.shape[0]))
    rec_v = np.zeros((n_rec, obs.shape[0]))
    rec_a = np.zeros((n_rec, obs.shape[0]))
    rec_p = np.zeros((n_rec, n_ax))
    rec_y = np.zeros((n_rec, n_ax))
    rec_ya = np.zeros((n_rec, n_ax))
    rec_p[0] = p_static
    times = np.zeros(n_rec)

    half = np.full((n_ax, 2), 0.5)
    zeros = np.zeros((n_ax, 2))
    for step in range(1, n_steps + 1):
        t = step * dt
        x = front_start_m + speed_m_per_s * t + offsets
        rows = geometry.rows(x)
        history = integrator.history_load(state)
        # previous forces at the new positions; the load on the structure is downward
        u0 = integrator.solve(history + rows.scatter(-half * p_prev[:, None], zeros, n))
        w_sides, _ = rows.gather(u0)
        wd_sides, _ = rows.newmark_velocity(u0, state, integrator.c)
        w0, wd0 = w_sides.mean(axis=1), wd_sides.mean(axis=1)
        if sprung:
            veh = zhai_predict(veh, dt)
            # mean deflection of both contact points per unit axle force, split half/half
            comp = geometry.compliance(rows)[:, :2, :2].sum(axis=(1, 2)) * 0.25
            # P = Mg + k (w − y) + c (ẇ − ẏ), w = w0 − A ΔP, ẇ = ẇ0 − a1 A ΔP (Newmark);
            # axles ≥ 2.5 m apart are uncoupled in A (track_lines docstring)
            stiff = k + a1 * c
            rhs = p_static + k * (w0 - veh.x) + c * (wd0 - veh.v) - p_prev
            dp = rhs / (1.0 + stiff * comp)
            p_new = p_prev + dp
        else:
            p_new = p_static
            dp = p_new - p_prev
        u_new = u0 + geometry.response(rows, -half * dp[:, None], zeros)
        state = integrator.finish(state, u_new)
        if sprung:
            # the vehicle feels the spring force: M ÿ = P − M g (P on the track = −force on M)
            veh.a = (p_new - p_static) / mass
        p_prev = p_new
        if not np.isfinite(u_new).all() or not np.isfinite(p_new).all():
            raise NumericalError(
                "non-finite response in the simple-vehicle run", time_s=t, step=step
            )
        times[step] = t
        rec_u[step] = obs @ state.u
        rec_v[step] = obs @ state.v
        rec_a[step] = obs @ state.a
        rec_p[step] = p_new
        rec_y[step] = veh.x
        rec_ya[step] = veh.a
        if progress is not None:
            progress(step)
    return SimpleHistory(times, rec_u, rec_v, rec_a, rec_p, rec_y, rec_ya)
