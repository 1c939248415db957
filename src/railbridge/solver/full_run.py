r"""Coupled time integration of a train of 35-DOF vehicles on the track–bridge structure.

Scheme (DESIGN §3.7): Zhai's explicit two-step method for the vehicles and the reduced
track, Newmark (average acceleration, K_eff factored once) for the structure, and the
wheel–rail contact solved at t_{n+1} with the exact local compliance of the contact points.
Per step:

1. advance the vehicles, the Maxwell states (Adams–Bashforth 2) and the reduced-track
   supports explicitly to t_{n+1};
2. solve the structure under the *previous* contact forces placed at the new wheel
   positions: u⁰ (the only sparse solve of the step);
3. Newton on the vertical forces P (Hertz): rail displacement w = w⁰ − A ΔP with
   A = B K_eff⁻¹ Bᵀ per wheelset (:mod:`railbridge.solver.track_lines`), plus the reduced
   track and the blend compliance (:mod:`railbridge.solver.reduced_track`);
4. lateral forces from creepages (Kalker + Shen–Hedrick–Elkins), flange contact and the
   normal force's lateral component (:mod:`railbridge.contact.wheel_rail`), explicit in the
   rail's lateral motion;
5. u_{n+1} = u⁰ + K_eff⁻¹ Bᵀ ΔF from the stored Green's functions (exact), Newmark velocity
   and acceleration, vehicle accelerations from the contact forces.

Vertical positions: the vehicle's q = 0 is static equilibrium on rigid track with static
Hertz compression δ₀ = G P₀^{2/3}; a wheel's compression is δ = δ₀ + w_rail + r − w_wheel,
with r the vertical irregularity of its rail (up positive). The structure's u = 0 is its
dead-load state, so bridge outputs are the train's effect.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.contact.wheel_rail import WheelRailLaw, reference_constants, wheelset_forces
from railbridge.errors import NumericalError
from railbridge.irregularity.samples import IrregularitySample
from railbridge.solver.reduced_track import RailSupport, blend_weight
from railbridge.solver.structural import NewmarkState, StructuralNewmark
from railbridge.solver.track_lines import TrackGeometry
from railbridge.solver.zhai import ZhaiState, zhai_predict
from railbridge.vehicle import (
    build_vehicle_system,
    contact_point_transfer,
    generalized_wheelset_forces,
    vehicle_rates,
)
from railbridge.vehicle.train import Train

__all__ = ["FullHistory", "FullRunSetup", "simulate_full"]

_NEWTON_ITERATIONS = 4
_LATERAL_ITERATIONS = 2  # quasi-Newton on Q; a third evaluation gives the final forces


@dataclass(frozen=True)
class FullRunSetup:
    """Everything the time loop needs besides the integrator and geometry."""

    train: Train
    law: WheelRailLaw
    vertical_support: RailSupport | None  # None: rigid outside the structure
    lateral_support: RailSupport | None
    fe_range_m: tuple[float, float]
    blend_length_m: float
    irregularity: IrregularitySample | None
    irregularity_ramp_m: float
    leading_axle_start_m: float
    n_steps: int
    observe: object  # sparse (n_observed × n_dofs) observation rows


@dataclass(frozen=True)
class FullHistory:
    """Recorded histories; wheel arrays (n_t, n_wheelsets, 2) with sides [left, right]."""

    time_s: NDArray
    structure_displacement: NDArray  # (n_t, n_observed)
    structure_velocity: NDArray
    structure_acceleration: NDArray
    vertical_force_N: NDArray
    lateral_force_N: NDArray
    carbody_vertical_acceleration: NDArray  # (n_t, n_cars, 2): above front, rear bogie
    carbody_lateral_acceleration: NDArray


def _irregularity_at(setup: FullRunSetup, x: NDArray, travelled: NDArray):
    """Rail irregularity (z_L, z_R, y_L, y_R) and slopes at x, tapered in over the ramp."""
    n = x.size
    if setup.irregularity is None:
        z = np.zeros((n, 2))
        return z, z, z.copy(), z.copy()
    r = setup.irregularity.rails(x)
    ramp = (
        np.clip(travelled / setup.irregularity_ramp_m, 0.0, 1.0)
        if setup.irregularity_ramp_m > 0
        else np.ones(n)
    )
    z = np.column_stack([r.z_left_m, r.z_right_m]) * ramp[:, None]
    y = np.column_stack([r.y_left_m, r.y_right_m]) * ramp[:, None]
    dz = np.column_stack([r.dz_left_dx, r.dz_right_dx]) * ramp[:, None]
    dy = np.column_stack([r.dy_left_dx, r.dy_right_dx]) * ramp[:, None]
    return z, y, dz, dy


def simulate_full(
    integrator: StructuralNewmark,
    geometry: TrackGeometry,
    setup: FullRunSetup,
    progress: Callable[[int], None] | None = None,
) -> FullHistory:
    """Integrate the coupled system (module docstring)."""
    train = setup.train
    system = build_vehicle_system(train)
    dofs = train.dofs
    n_cars = train.n_cars
    n_ws = n_cars * 4
    v = train.speed_m_per_s
    dt = integrator.dt
    n = integrator.n_dofs
    a0, a1, a2, a3, a4, a5 = integrator.c
    law = setup.law
    offsets = np.asarray(train.axle_offsets_m, dtype=float).reshape(n_ws)
    p0 = np.asarray(train.static_wheel_loads_N, dtype=float).reshape(n_ws, 2)
    g_hertz = law.hertz_constant_m_per_N23
    delta0 = g_hertz * p0 ** (2.0 / 3.0)
    creep_ref = reference_constants(law, float(p0.mean()))
    transfer = contact_point_transfer(train)  # (2 sides, 3 xyz, 5 dofs)

    # ---- initial state: static equilibrium on the reduced track (all wheels off the FE)
    kv = setup.vertical_support.stiffness_N_per_m if setup.vertical_support else math.inf
    z_static = -p0 / kv if math.isfinite(kv) else np.zeros_like(p0)
    q = np.zeros(system.n_dof)
    shift = float(z_static.mean())
    for name in ("carbody_z", "bogie_z", "wheelset_z"):
        q[np.asarray(getattr(dofs, name)).ravel()] = shift
    veh = ZhaiState(q, np.zeros_like(q), np.zeros_like(q))
    s_int = np.zeros((n_cars, system.n_internal_per_car))
    sdot_prev = np.zeros_like(s_int)
    sup_z = ZhaiState(z_static.copy(), np.zeros((n_ws, 2)), np.zeros((n_ws, 2)))
    # lateral rail supports: implicit (Newmark, like the structure), because the creep force
    # couples them to the wheel like a stiff damper (f22 / v ≈ 8e4 N s/m on ~70 kg)
    ys, vs, acc_s = (np.zeros((n_ws, 2)) for _ in range(3))
    state = NewmarkState(np.zeros(n), np.zeros(n), np.zeros(n))
    p_prev = p0.copy()
    q_prev = np.zeros((n_ws, 2))

    obs = setup.observe
    n_obs = obs.shape[0]
    n_rec = setup.n_steps + 1  # every step: the result is filtered and decimated later
    rec = {
        "t": np.zeros(n_rec),
        "u": np.zeros((n_rec, n_obs)),
        "a": np.zeros((n_rec, n_obs)),
        "v": np.zeros((n_rec, n_obs)),
        "p": np.zeros((n_rec, n_ws, 2)),
        "q": np.zeros((n_rec, n_ws, 2)),
        "cv": np.zeros((n_rec, n_cars, 2)),
        "cl": np.zeros((n_rec, n_cars, 2)),
    }
    rec["p"][0] = p0
    l_c = train.vehicle.geometry.bogie_half_distance_m
    x_start = setup.leading_axle_start_m + offsets

    def support_terms(sup: RailSupport | None) -> tuple[float, float, float]:
        if sup is None:
            return math.inf, 1.0, 0.0
        return sup.stiffness_N_per_m, sup.mass_kg, sup.damping_N_s_per_m

    kz, mz, cz = support_terms(setup.vertical_support)
    ky, my, cy = support_terms(setup.lateral_support)
    rigid = not math.isfinite(kz)

    for step in range(1, setup.n_steps + 1):
        t = step * dt
        x = setup.leading_axle_start_m + v * t + offsets
        # 1. explicit predictions
        veh = zhai_predict(veh, dt)
        s_int = s_int + dt * sdot_prev  # Maxwell relaxation times (≥ 5 ms) ≫ Δt: Euler suffices
        if not rigid:
            sup_z = zhai_predict(sup_z, dt)
        alpha = (
            np.ones(n_ws)
            if rigid
            else blend_weight(x, setup.fe_range_m[0], setup.fe_range_m[1], setup.blend_length_m)
        )
        rows = geometry.rows(x, weight=alpha)
        # 2. structure under the previous forces at the new positions
        u0 = integrator.solve(integrator.history_load(state) + rows.scatter(-p_prev, q_prev, n))
        w0, y0 = rows.gather(u0)
        vel0 = a1 * (u0 - state.u) - a4 * state.v - a5 * state.a
        _, yd0 = rows.gather(vel0)
        comp = geometry.compliance(rows)  # (n_ws, 4, 4), α² included
        a_vv = comp[:, :2, :2]
        a_lv = comp[:, 2:, :2]
        # irregularity and wheel kinematics
        z_irr, y_irr, _, dy_irr = _irregularity_at(setup, x, x - x_start)
        qw = veh.x.reshape(n_cars, 7, 5)[:, 3:, :].reshape(n_ws, 5)
        qwd = veh.v.reshape(n_cars, 7, 5)[:, 3:, :].reshape(n_ws, 5)
        cp = np.einsum("sxd,nd->nsx", transfer, qw)  # (n_ws, 2, 3)
        cpd = np.einsum("sxd,nd->nsx", transfer, qwd)
        one_minus = 1.0 - alpha[:, None]
        series = (
            np.zeros((n_ws, 2))
            if rigid
            else np.repeat(2.0 * alpha[:, None] * one_minus / kz, 2, axis=1)
        )
        series_l, series_r = series[:, 0], series[:, 1]
        rail_z_fixed = (0.0 if rigid else one_minus * sup_z.x) + w0 + z_irr
        # 3. vertical Newton (per wheelset, 2 × 2, inverted in closed form)
        p = p_prev.copy()
        a11, a12, a21, a22 = a_vv[:, 0, 0], a_vv[:, 0, 1], a_vv[:, 1, 0], a_vv[:, 1, 1]
        for _ in range(_NEWTON_ITERATIONS):
            dp = p - p_prev
            w_rail = rail_z_fixed - np.einsum("nab,nb->na", a_vv, dp) - series * p
            delta = delta0 + w_rail - cp[:, :, 2]
            pos = np.maximum(delta, 0.0)
            h = (pos / g_hertz) ** 1.5
            dh = 1.5 * np.sqrt(pos) / g_hertz**1.5
            # J = I + diag(dh) (A + diag(series)); solve J Δ = p − h
            j11 = 1.0 + dh[:, 0] * (a11 + series_l)
            j12 = dh[:, 0] * a12
            j21 = dh[:, 1] * a21
            j22 = 1.0 + dh[:, 1] * (a22 + series_r)
            r1, r2 = p[:, 0] - h[:, 0], p[:, 1] - h[:, 1]
            det = j11 * j22 - j12 * j21
            p = np.maximum(
                p - np.column_stack([(j22 * r1 - j12 * r2) / det, (j11 * r2 - j21 * r1) / det]), 0.0
            )
        dp = p - p_prev
        w_rail = rail_z_fixed - np.einsum("nab,nb->na", a_vv, dp) - series * p
        delta = delta0 + w_rail - cp[:, :, 2]
        # 4. lateral forces: Newton on Q with the rail's lateral compliance at the contact
        #    (FE Green's functions and the implicit rail supports)
        if rigid:
            ys_star = vs_star = 0.0
            c_dyn = comp[:, [2, 3], [2, 3]]
            series_y = np.zeros((n_ws, 2))
        else:
            k_eff_y = ky + a1 * cy + a0 * my
            hist_y = my * (a0 * ys + a2 * vs + a3 * acc_s) + cy * (a1 * ys + a4 * vs + a5 * acc_s)
            ys_star = (one_minus * q_prev + hist_y) / k_eff_y
            vs_star = a1 * (ys_star - ys) - a4 * vs - a5 * acc_s
            c_dyn = comp[:, [2, 3], [2, 3]] + one_minus**2 / k_eff_y
            series_y = 2.0 * alpha[:, None] * one_minus / ky
        y_base = one_minus * ys_star + y0 + y_irr - np.einsum("nab,nb->na", a_lv, dp)
        yd_base = one_minus * vs_star + yd0 + v * dy_irr
        yaw_rel = qw[:, 4] - dy_irr.mean(axis=1)
        q_new = q_prev.copy()
        # _LATERAL_ITERATIONS quasi-Newton updates of Q, then the final evaluation's forces
        for iteration in range(_LATERAL_ITERATIONS + 1):
            dq = q_new - q_prev
            y_rail = y_base + c_dyn * dq + series_y * q_new
            yd_rail = yd_base + a1 * c_dyn * dq
            y_rel = qw[:, 0] - y_rail.mean(axis=1)
            ydot_c_rel = cpd[:, :, 1] - yd_rail
            forces = wheelset_forces(
                law, creep_ref, delta, y_rel, ydot_c_rel, yaw_rel, qwd[:, 4], qwd[:, 3], v
            )
            if iteration == _LATERAL_ITERATIONS:
                break
            # dQ/dẏ_rail = −f22 / v (unsaturated creep); saturation only slows convergence
            f22 = creep_ref[1] * (forces.normal_N / creep_ref[3]) ** (2.0 / 3.0)
            jac = 1.0 + f22 / v * a1 * c_dyn
            q_new = q_new - (q_new - forces.lateral_on_rail_N) / jac
        q_new = forces.lateral_on_rail_N
        p = forces.normal_N
        dq = q_new - q_prev
        dp = p - p_prev
        # 5. exact structural update, Newmark, supports, vehicle
        u_new = u0 + geometry.response(rows, -dp, dq)
        state = integrator.finish(state, u_new)
        if not rigid:
            sup_z.a = (-kz * sup_z.x - cz * sup_z.v - one_minus * p) / mz
            ys_new = ys_star + one_minus * dq / k_eff_y
            acc_new = a0 * (ys_new - ys) - a2 * vs - a3 * acc_s
            vs = vs + 0.5 * dt * (acc_s + acc_new)
            ys, acc_s = ys_new, acc_new
        wheel_force = np.zeros((n_ws, 2, 3))
        wheel_force[:, :, 0] = -forces.longitudinal_on_rail_N
        wheel_force[:, :, 1] = -q_new
        wheel_force[:, :, 2] = p
        gen = generalized_wheelset_forces(train, wheel_force.reshape(n_cars, 4, 2, 3))
        qdd, sdot = vehicle_rates(system, veh.x, veh.v, s_int, gen)
        veh.a = qdd
        sdot_prev = sdot
        p_prev, q_prev = p, q_new
        if not (np.isfinite(p).all() and np.isfinite(qdd).all()):
            raise NumericalError("non-finite response (check the time step)", time_s=t, step=step)
        i = step
        rec["t"][i] = t
        rec["u"][i] = obs @ state.u
        rec["v"][i] = obs @ state.v
        rec["a"][i] = obs @ state.a
        rec["p"][i] = p
        rec["q"][i] = q_new
        zc = qdd[np.asarray(dofs.carbody_z)]
        pitch = qdd[np.asarray(dofs.carbody_pitch)]
        yc = qdd[np.asarray(dofs.carbody_y)]
        yaw = qdd[np.asarray(dofs.carbody_yaw)]
        rec["cv"][i] = np.column_stack([zc - l_c * pitch, zc + l_c * pitch])
        rec["cl"][i] = np.column_stack([yc + l_c * yaw, yc - l_c * yaw])
        if progress is not None:
            progress(step)
    if not np.isfinite(state.u).all():
        raise NumericalError(
            "non-finite structural state", time_s=setup.n_steps * dt, step=setup.n_steps
        )
    return FullHistory(
        rec["t"], rec["u"], rec["v"], rec["a"], rec["p"], rec["q"], rec["cv"], rec["cl"]
    )
