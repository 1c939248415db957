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

__all__ = ["SimpleHistory", "SimpleTrain", "simulate_simple", "simulate_simple_trains"]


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


@dataclass(frozen=True)
class SimpleTrain:
    """One train of simple vehicles: its track's contact lines, axle offsets behind the
    leading axle, the leading axle's x at t = 0, its velocity along x (negative: towards
    −x), and either its axle loads or its sprung masses (mass, stiffness, damping)."""

    geometry: TrackGeometry
    axle_offsets_m: NDArray
    front_start_m: float
    velocity_m_per_s: float
    axle_loads_N: NDArray | None = None
    sprung_mass_kg: NDArray | None = None
    stiffness_N_per_m: NDArray | None = None
    damping_N_s_per_m: NDArray | None = None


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
    train = SimpleTrain(
        geometry,
        axle_offsets_m,
        front_start_m,
        speed_m_per_s,
        axle_loads_N,
        sprung_mass_kg,
        stiffness_N_per_m,
        damping_N_s_per_m,
    )
    return simulate_simple_trains(integrator, [train], n_steps, observe, progress)[0]


class _SimpleLoop:
    """One train's share of the simple-vehicle step (module docstring)."""

    def __init__(self, train: SimpleTrain, n_rec: int):
        self.train = train
        self.sprung = train.sprung_mass_kg is not None
        self.offsets = np.asarray(train.axle_offsets_m, dtype=float)
        # behind the leading axle in the travel direction (a −x train's lie at larger x)
        self.signed_offsets = self.offsets * np.sign(train.velocity_m_per_s)
        n_ax = self.offsets.size
        if self.sprung:
            self.mass = np.broadcast_to(np.asarray(train.sprung_mass_kg, float), (n_ax,))
            self.k = np.broadcast_to(np.asarray(train.stiffness_N_per_m, float), (n_ax,))
            self.c = np.broadcast_to(np.asarray(train.damping_N_s_per_m, float), (n_ax,))
            self.p_static = self.mass * GRAVITY_M_PER_S2
        else:
            self.p_static = np.broadcast_to(np.asarray(train.axle_loads_N, float), (n_ax,))
        # from static equilibrium
        self.veh = ZhaiState(np.zeros(n_ax), np.zeros(n_ax), np.zeros(n_ax))
        self.p_prev = self.p_static.copy()
        self.rec_p = np.zeros((n_rec, n_ax))
        self.rec_y = np.zeros((n_rec, n_ax))
        self.rec_ya = np.zeros((n_rec, n_ax))
        self.rec_p[0] = self.p_static
        self.half = np.full((n_ax, 2), 0.5)
        self.zeros = np.zeros((n_ax, 2))

    def load(self, integrator: StructuralNewmark, t: float) -> NDArray:
        """The previous forces at the new positions; the load on the structure is downward."""
        tr = self.train
        x = tr.front_start_m + tr.velocity_m_per_s * t + self.signed_offsets
        self.rows = tr.geometry.rows(x)
        return self.rows.scatter(-self.half * self.p_prev[:, None], self.zeros, integrator.n_dofs)

    def contact(self, integrator, u0: NDArray, state: NewmarkState) -> NDArray:
        """The axles' forces at t_{n+1}; the structure's response to their change."""
        rows, geometry = self.rows, self.train.geometry
        w_sides, _ = rows.gather(u0)
        wd_sides, _ = rows.newmark_velocity(u0, state, integrator.c)
        w0, wd0 = w_sides.mean(axis=1), wd_sides.mean(axis=1)
        if self.sprung:
            k, c, a1 = self.k, self.c, integrator.c[1]
            self.veh = zhai_predict(self.veh, integrator.dt)
            # mean deflection of both contact points per unit axle force, split half/half
            comp = geometry.compliance(rows)[:, :2, :2].sum(axis=(1, 2)) * 0.25
            # P = Mg + k (w − y) + c (ẇ − ẏ), w = w0 − A ΔP, ẇ = ẇ0 − a1 A ΔP (Newmark);
            # axles ≥ 2.5 m apart are uncoupled in A (track_lines docstring)
            stiff = k + a1 * c
            rhs = self.p_static + k * (w0 - self.veh.x) + c * (wd0 - self.veh.v) - self.p_prev
            dp = rhs / (1.0 + stiff * comp)
            self.p_new = self.p_prev + dp
        else:
            self.p_new = self.p_static
            dp = self.p_new - self.p_prev
        return geometry.response(rows, -self.half * dp[:, None], self.zeros)

    def finish(self, step: int, t: float) -> None:
        if self.sprung:
            # the vehicle feels the spring force: M ÿ = P − M g (P on the track = −force on M)
            self.veh.a = (self.p_new - self.p_static) / self.mass
        self.p_prev = self.p_new
        if not np.isfinite(self.p_new).all():
            raise NumericalError(
                "non-finite response in the simple-vehicle run", time_s=t, step=step
            )
        self.rec_p[step] = self.p_new
        self.rec_y[step] = self.veh.x
        self.rec_ya[step] = self.veh.a


def simulate_simple_trains(
    integrator: StructuralNewmark,
    trains: list[SimpleTrain],
    n_steps: int,
    observe: NDArray | sp.sparray,
    progress: Callable[[int], None] | None = None,
) -> list[SimpleHistory]:
    """Run one or more trains of simple vehicles together (:func:`simulate_simple`); one
    history per train, each with the observed structure."""
    dt = integrator.dt
    n = integrator.n_dofs
    state = NewmarkState(np.zeros(n), np.zeros(n), np.zeros(n))
    n_rec = n_steps + 1
    obs = observation_rows(observe, n)
    rec_u = np.zeros((n_rec, obs.shape[0]))
    rec_v = np.zeros((n_rec, obs.shape[0]))
    rec_a = np.zeros((n_rec, obs.shape[0]))
    times = np.zeros(n_rec)
    loops = [_SimpleLoop(train, n_rec) for train in trains]
    for step in range(1, n_steps + 1):
        t = step * dt
        state = integrator.coupled_step(state, loops, t)
        if not np.isfinite(state.u).all():
            raise NumericalError(
                "non-finite response in the simple-vehicle run", time_s=t, step=step
            )
        for loop in loops:
            loop.finish(step, t)
        times[step] = t
        rec_u[step] = obs @ state.u
        rec_v[step] = obs @ state.v
        rec_a[step] = obs @ state.a
        if progress is not None:
            progress(step)
    return [
        SimpleHistory(times, rec_u, rec_v, rec_a, lp.rec_p, lp.rec_y, lp.rec_ya) for lp in loops
    ]
