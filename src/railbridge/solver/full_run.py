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
   A = B K_eff⁻¹ Bᵀ per wheelset (:mod:`railbridge.structure.track_lines`), plus the reduced
   track and the blend compliance (:mod:`railbridge.track.reduced`);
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
import scipy.sparse as sp
from numpy.typing import NDArray

from railbridge.contact.wheel_rail import (
    WheelRailForces,
    WheelRailLaw,
    law_constants,
    reference_constants,
)
from railbridge.errors import NumericalError
from railbridge.irregularity.samples import IrregularitySample
from railbridge.solver.kernels import (
    hertz_newton,
    lateral_newton,
    observe_into,
    support_predict,
    support_update,
)
from railbridge.solver.structural import NewmarkState, StructuralNewmark
from railbridge.solver.zhai import ZhaiState, zhai_predict
from railbridge.structure.track_lines import TrackGeometry
from railbridge.track.reduced import RailSupport, blend_weight
from railbridge.vehicle import (
    build_vehicle_system,
    contact_point_transfer,
    generalized_wheelset_forces,
    vehicle_rates,
)
from railbridge.vehicle.train import Train

__all__ = ["FullHistory", "FullRunSetup", "simulate_full", "simulate_full_trains"]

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
    direction: int = 1  # +1: along +x; −1: towards −x (its frame turned 180° about z)


@dataclass(frozen=True)
class FullHistory:
    """Recorded histories; wheel arrays (n_t, n_wheelsets, 2) with sides [left, right]."""

    time_s: NDArray
    structure_displacement: NDArray  # (n_t, n_observed)
    structure_velocity: NDArray
    structure_acceleration: NDArray
    vertical_force_N: NDArray
    lateral_force_N: NDArray
    carbody_vertical_acceleration: NDArray  # (n_t, n_cars, 3): above front, rear bogie, CoG
    carbody_lateral_acceleration: NDArray


#: Rail irregularity from the sample's components (vertical, alignment, cross-level, gauge):
#: rows z_L, z_R, y_L, y_R = (z ± c/2, y ± g/2), left rail +y (irregularity.samples)
_RAIL_SIDES = np.array(
    [[1.0, 0.0, 0.5, 0.0], [1.0, 0.0, -0.5, 0.0], [0.0, 1.0, 0.0, 0.5], [0.0, 1.0, 0.0, -0.5]]
)


def _irregularity_at(setup: FullRunSetup, x: NDArray, travelled: NDArray):
    """Rail irregularity (z_L, z_R, y_L, y_R) and slopes at x, tapered in over the ramp:
    z, y, dz/dx, dy/dx each (n, 2) with columns [left, right]."""
    n = x.size
    if setup.irregularity is None:
        z = np.zeros((n, 2))
        return z, z, z.copy(), z.copy()
    vals, slopes = setup.irregularity.at(x)
    ramp = (
        np.clip(travelled / setup.irregularity_ramp_m, 0.0, 1.0)
        if setup.irregularity_ramp_m > 0
        else np.ones(n)
    )
    rails = (_RAIL_SIDES @ vals).T * ramp[:, None]
    rail_slopes = (_RAIL_SIDES @ slopes).T * ramp[:, None]
    return rails[:, :2], rails[:, 2:], rail_slopes[:, :2], rail_slopes[:, 2:]


def _static_start(train: Train, system, setup: FullRunSetup, p0: NDArray):
    """Vehicle state and rail-support deflection of static equilibrium on the reduced track
    (all wheels start off the FE rails)."""
    kv = setup.vertical_support.stiffness_N_per_m if setup.vertical_support else math.inf
    z_static = -p0 / kv if math.isfinite(kv) else np.zeros_like(p0)
    q = np.zeros(system.n_dof)
    shift = float(z_static.mean())
    for name in ("carbody_z", "bogie_z", "wheelset_z"):
        q[np.asarray(getattr(train.dofs, name)).ravel()] = shift
    return ZhaiState(q, np.zeros_like(q), np.zeros_like(q)), z_static


def _support_terms(sup: RailSupport | None) -> tuple[float, float, float]:
    """Stiffness, mass and damping of a rail support (rigid: k = ∞)."""
    if sup is None:
        return math.inf, 1.0, 0.0
    return sup.stiffness_N_per_m, sup.mass_kg, sup.damping_N_s_per_m


def _vertical_contact(p_prev, comp, series, rail_z_fixed, delta0, cp, g_hertz):
    """Hertz forces by Newton (:func:`railbridge.solver.kernels.hertz_newton`) with the
    wheelsets' vertical compliance block and the contact points' heights."""
    a_vv = np.ascontiguousarray(comp[:, :2, :2])
    wheel_z = np.ascontiguousarray(cp[:, :, 2])
    return hertz_newton(
        p_prev, a_vv, series, rail_z_fixed, delta0, wheel_z, g_hertz, _NEWTON_ITERATIONS
    )


@dataclass
class _ImplicitSupports:
    """SDOF rail supports of the reduced track, integrated implicitly (Newmark, like the
    structure). Laterally the creep force couples them to the wheel like a stiff damper (f22
    / v ≈ 8e4 N s/m on ~70 kg); vertically the Hertz spring (≈ 1.4e9 N/m on ~90 kg) would
    bound an explicit step at ≈ 0.26 ms. ``sign``: +1 when the wheel's force F pushes the
    support in its positive direction (lateral Q), −1 when it pushes it back (vertical P,
    down). State (n_ws, 2): displacement, velocity, acceleration."""

    k: float
    m: float
    c: float
    ys: NDArray
    vs: NDArray
    acc: NDArray
    sign: float = 1.0

    def predict(self, c, f_prev: NDArray, one_minus: NDArray, alpha: NDArray):
        """Support motion under the previous force share, its compliance and series term
        (:func:`railbridge.solver.kernels.support_predict`)."""
        return support_predict(
            self.k, self.m, self.c, self.sign, c, self.ys, self.vs, self.acc, f_prev,
            one_minus, alpha,
        )  # fmt: skip

    def update(self, c, dt: float, ys_star: NDArray, one_minus: NDArray, df: NDArray) -> None:
        """Newmark update with the force change ΔF of the step."""
        self.ys, self.vs, self.acc = support_update(
            self.k, self.m, self.c, self.sign, c, dt, self.ys, self.vs, self.acc, ys_star,
            one_minus, df,
        )  # fmt: skip


def _lateral_contact(constants, delta, base, c_dyn, series_y, q_prev, qw, qwd, cpd, yaw_rel, a1):
    """Quasi-Newton on the lateral forces Q with the rail's lateral compliance at the contact
    (FE Green's functions and the implicit rail supports), compiled
    (:func:`railbridge.solver.kernels.lateral_newton`); returns the wheelset forces of the
    final evaluation. ``base`` = (y, ẏ) of the rail at the contact before ΔQ."""
    y_base, yd_base = base  # (n, 2); series_y may be (n, 1): one support under both rails
    wheel = np.column_stack([qw[:, 0], yaw_rel, qwd[:, 4], qwd[:, 3]])
    normal, lateral, longitudinal, flange = lateral_newton(
        constants,
        delta,
        np.ascontiguousarray(y_base),
        np.ascontiguousarray(yd_base),
        np.ascontiguousarray(c_dyn),
        np.ascontiguousarray(np.broadcast_to(series_y, q_prev.shape), dtype=float),
        q_prev,
        wheel,
        np.ascontiguousarray(cpd[:, :, 1]),
        a1,
        _LATERAL_ITERATIONS,
    )
    return WheelRailForces(normal, lateral, longitudinal, flange)


def _wheel_kinematics(veh: ZhaiState, transfer: NDArray, n_cars: int):
    """Wheelset DOFs (n_ws, 5) and rates, contact-point positions and velocities (n_ws, 2, 3)."""
    n_ws = 4 * n_cars
    qw = veh.x.reshape(n_cars, 7, 5)[:, 3:, :].reshape(n_ws, 5)
    qwd = veh.v.reshape(n_cars, 7, 5)[:, 3:, :].reshape(n_ws, 5)
    cp = np.einsum("sxd,nd->nsx", transfer, qw)
    cpd = np.einsum("sxd,nd->nsx", transfer, qwd)
    return qw, qwd, cp, cpd


def _rail_vertical(vertical, c, comp, p_prev, one_minus, alpha, w_fe):
    """Vertical rail at the contacts before ΔP: the support motion z* under the previous
    force share and the rail's height (1 − α) z* + ``w_fe``; the supports' compliance is
    added to ``comp`` in place. Rigid supports (None): the FE rail's ``w_fe`` only."""
    if vertical is None:
        return 0.0, w_fe
    zs_star, _, c_sup, _ = vertical.predict(c, p_prev, one_minus, alpha)
    comp[:, 0, 0] += c_sup[:, 0]  # one support under each rail, (n_ws, 1)
    comp[:, 1, 1] += c_sup[:, 0]
    return zs_star, one_minus * zs_star + w_fe


def _lateral_rail(lateral, c, comp, q_prev, one_minus, alpha):
    """Lateral rail at the contacts before ΔQ: support motion (ys*, ẏs*), dynamic compliance
    (FE diagonal + support) and the blend's series term; rigid supports (None): FE only."""
    if lateral is None:
        return 0.0, 0.0, comp[:, [2, 3], [2, 3]], np.zeros(q_prev.shape)
    ys_star, vs_star, c_sup, series_y = lateral.predict(c, q_prev, one_minus, alpha)
    return ys_star, vs_star, comp[:, [2, 3], [2, 3]] + c_sup, series_y


def _vehicle_rates(train: Train, system, veh: ZhaiState, s_int: NDArray, forces, transfer):
    """Vehicle accelerations and Maxwell rates under the contact forces (on the wheels:
    −longitudinal, −Q, +P of the forces on the rail)."""
    n_ws = forces.normal_N.shape[0]
    wheel_force = np.zeros((n_ws, 2, 3))
    wheel_force[:, :, 0] = -forces.longitudinal_on_rail_N
    wheel_force[:, :, 1] = -forces.lateral_on_rail_N
    wheel_force[:, :, 2] = forces.normal_N
    gen = generalized_wheelset_forces(train, wheel_force.reshape(train.n_cars, 4, 2, 3), transfer)
    return vehicle_rates(system, veh.x, veh.v, s_int, gen)


@dataclass
class _Recorder:
    """Histories at every step (row 0: the initial state)."""

    rec: dict
    observe: object
    train: Train
    carbody: tuple[NDArray, NDArray, NDArray, NDArray]  # z, pitch, y, yaw DOFs of every car

    @classmethod
    def create(cls, n_steps: int, observe, train: Train, p0: NDArray) -> _Recorder:
        n_rec = n_steps + 1  # every step: the result is filtered and decimated later
        n_obs, n_cars = (0 if observe is None else observe.shape[0]), train.n_cars
        n_ws = 4 * n_cars
        rec = {
            "t": np.zeros(n_rec),
            "u": np.zeros((n_rec, n_obs)),
            "a": np.zeros((n_rec, n_obs)),
            "v": np.zeros((n_rec, n_obs)),
            "p": np.zeros((n_rec, n_ws, 2)),
            "q": np.zeros((n_rec, n_ws, 2)),
            "cv": np.zeros((n_rec, n_cars, 3)),
            "cl": np.zeros((n_rec, n_cars, 3)),
        }
        rec["p"][0] = p0
        dofs = train.dofs
        carbody = tuple(
            np.asarray(getattr(dofs, name))
            for name in ("carbody_z", "carbody_pitch", "carbody_y", "carbody_yaw")
        )
        return cls(rec, None if observe is None else sp.csr_array(observe), train, carbody)

    def store(self, i: int, t: float, state: NewmarkState, p, q, qdd) -> None:
        """Row i: observed structure, wheel forces, carbody accelerations over both bogies
        and at the carbody's centre of gravity."""
        rec, obs = self.rec, self.observe
        l_c = self.train.bogie_half_distances_m  # (n_cars,), each car's own
        rec["t"][i] = t
        if obs is not None:
            observe_into(
                obs.indptr, obs.indices, obs.data, state.u, state.v, state.a,
                rec["u"][i], rec["v"][i], rec["a"][i],
            )  # fmt: skip
        rec["p"][i] = p
        rec["q"][i] = q
        zc, pitch, yc, yaw = (qdd[d] for d in self.carbody)
        # above the front and the rear bogie centre, and at the carbody's centre of gravity
        cv, cl = rec["cv"][i], rec["cl"][i]
        cv[:, 0], cv[:, 1], cv[:, 2] = zc - l_c * pitch, zc + l_c * pitch, zc
        cl[:, 0], cl[:, 1], cl[:, 2] = yc + l_c * yaw, yc - l_c * yaw, yc

    def history(self) -> FullHistory:
        r = self.rec
        return FullHistory(r["t"], r["u"], r["v"], r["a"], r["p"], r["q"], r["cv"], r["cl"])


class _TrainLoop:
    """One train's share of the coupled step (module docstring): its vehicles, contact,
    reduced-track supports and records. The structure is shared: every train's loads enter
    the one solve of step 2 and every train's force change the update of step 5. Trains
    (and tracks) couple through the structure's response to the previous step's forces,
    as distant wheelsets of one train do (track_lines docstring)."""

    def __init__(self, integrator, geometry: TrackGeometry, setup: FullRunSetup, observe):
        train = self.train = setup.train
        self.setup, self.geometry = setup, geometry
        self.system = build_vehicle_system(train)
        self.n_cars = n_cars = train.n_cars
        self.n_ws = n_ws = n_cars * 4
        self.v = train.speed_m_per_s
        self.n = integrator.n_dofs
        law = setup.law
        self.offsets = np.asarray(train.axle_offsets_m, dtype=float).reshape(n_ws)
        p0 = np.asarray(train.static_wheel_loads_N, dtype=float).reshape(n_ws, 2)
        self.g_hertz = law.hertz_constant_m_per_N23
        self.delta0 = self.g_hertz * p0 ** (2.0 / 3.0)
        creep_ref = reference_constants(law, float(p0.mean()))
        self.constants = law_constants(law, creep_ref, self.v)  # for the compiled wheel forces
        self.transfer = contact_point_transfer(train)  # (2 sides, 3 xyz, 5 dofs)
        self.veh, z_static = _static_start(train, self.system, setup, p0)
        self.s_int = np.zeros((n_cars, self.system.n_internal_per_car))
        self.sdot_prev = np.zeros_like(self.s_int)
        self.p_prev = p0.copy()
        self.q_prev = np.zeros((n_ws, 2))
        self.recorder = _Recorder.create(setup.n_steps, observe, train, p0)
        self.sign = setup.direction
        self.x_start = self._positions(0.0)
        kz, mz, cz = _support_terms(setup.vertical_support)
        self.kz = kz
        self.lateral = _ImplicitSupports(
            *_support_terms(setup.lateral_support), *(np.zeros((n_ws, 2)) for _ in range(3))
        )
        self.vertical = _ImplicitSupports(
            kz, mz, cz, z_static.copy(), np.zeros((n_ws, 2)), np.zeros((n_ws, 2)), sign=-1.0
        )
        self.rigid = not math.isfinite(kz)

    def _positions(self, t: float) -> NDArray:
        start = self.setup.leading_axle_start_m
        if self.sign > 0:
            return start + self.v * t + self.offsets
        return start - self.v * t - self.offsets

    def load(self, integrator, t: float) -> NDArray:
        """Steps 1–2: explicit predictions; the previous forces at the new positions."""
        setup, dt = self.setup, integrator.dt
        x = self.x = self._positions(t)
        self.veh = zhai_predict(self.veh, dt)
        # Maxwell relaxation times (≥ 5 ms) ≫ Δt: Euler suffices
        self.s_int = self.s_int + dt * self.sdot_prev
        self.alpha = (
            np.ones(self.n_ws)
            if self.rigid
            else blend_weight(x, setup.fe_range_m[0], setup.fe_range_m[1], setup.blend_length_m)
        )
        rows = self.geometry.rows(x, weight=self.alpha)
        self.rows = rows if self.sign > 0 else rows.mirrored()
        return self.rows.scatter(-self.p_prev, self.q_prev, self.n)

    def _irregularity(self):
        """The rail irregularity under the wheels in the train's own frame."""
        x = self.x
        travelled = (x - self.x_start) * self.sign
        z_irr, y_irr, _, dy_irr = _irregularity_at(self.setup, x, travelled)
        if self.sign > 0:
            return z_irr, y_irr, dy_irr
        # turned by 180° about z: left ↔ right, y → −y; the slope along the travel keeps
        # its sign (d(−y)/d(−x))
        return z_irr[:, ::-1], -y_irr[:, ::-1], dy_irr[:, ::-1]

    def contact(self, integrator, u0: NDArray, state: NewmarkState) -> NDArray:
        """Steps 3–4: the contact forces; returns the structure's response to their change."""
        rows, alpha, n_ws, c = self.rows, self.alpha, self.n_ws, integrator.c
        a1, rigid, kz = c[1], self.rigid, self.kz
        w0, y0 = rows.gather(u0)
        _, yd0 = rows.newmark_velocity(u0, state, c)
        comp = self.geometry.compliance(rows)  # (n_ws, 4, 4), α² included
        # irregularity and wheel kinematics
        z_irr, y_irr, dy_irr = self._irregularity()
        qw, qwd, cp, cpd = _wheel_kinematics(self.veh, self.transfer, self.n_cars)
        one_minus = self.one_minus = 1.0 - alpha[:, None]
        p_prev, q_prev = self.p_prev, self.q_prev
        series = (
            np.zeros((n_ws, 2))
            if rigid
            else np.repeat(2.0 * alpha[:, None] * one_minus / kz, 2, axis=1)
        )
        self.zs_star, rail_z_fixed = _rail_vertical(
            None if rigid else self.vertical, c, comp, p_prev, one_minus, alpha, w0 + z_irr
        )
        # 3. vertical contact forces
        dp, delta = _vertical_contact(
            p_prev, comp, series, rail_z_fixed, self.delta0, cp, self.g_hertz
        )
        # 4. lateral forces, explicit in the rail's lateral motion
        self.ys_star, vs_star, c_dyn, series_y = _lateral_rail(
            None if rigid else self.lateral, c, comp, q_prev, one_minus, alpha
        )
        y_base = (
            one_minus * self.ys_star + y0 + y_irr - np.einsum("nab,nb->na", comp[:, 2:, :2], dp)
        )
        yd_base = one_minus * vs_star + yd0 + self.v * dy_irr
        yaw_rel = qw[:, 4] - dy_irr.mean(axis=1)
        forces = self.forces = _lateral_contact(
            self.constants, delta, (y_base, yd_base), c_dyn, series_y, q_prev, qw, qwd, cpd,
            yaw_rel, a1,
        )  # fmt: skip
        self.q_new = forces.lateral_on_rail_N
        self.p = forces.normal_N
        self.dq = self.q_new - q_prev
        self.dp = self.p - p_prev
        return self.geometry.response(rows, -self.dp, self.dq)

    def finish(self, integrator, step: int, t: float, state: NewmarkState | None) -> None:
        """Step 5 after the structure's update: supports, vehicle, checks and records
        (``state``: the structure to record with this train, None: its forces only)."""
        if not self.rigid:
            c, dt = integrator.c, integrator.dt
            self.vertical.update(c, dt, self.zs_star, self.one_minus, self.dp)
            self.lateral.update(c, dt, self.ys_star, self.one_minus, self.dq)
        qdd, sdot = _vehicle_rates(
            self.train, self.system, self.veh, self.s_int, self.forces, self.transfer
        )
        self.veh.a = qdd
        self.sdot_prev = sdot
        p = self.p
        self.p_prev, self.q_prev = p, self.q_new
        if not (np.isfinite(p).all() and np.isfinite(qdd).all()):
            raise NumericalError("non-finite response (check the time step)", time_s=t, step=step)
        self.recorder.store(step, t, state, p, self.q_new, qdd)


def simulate_full(
    integrator: StructuralNewmark,
    geometry: TrackGeometry,
    setup: FullRunSetup,
    progress: Callable[[int], None] | None = None,
) -> FullHistory:
    """Integrate the coupled system of one train (module docstring)."""
    return simulate_full_trains(integrator, [(geometry, setup)], progress)[0]


def simulate_full_trains(
    integrator: StructuralNewmark,
    trains: list[tuple[TrackGeometry, FullRunSetup]],
    progress: Callable[[int], None] | None = None,
) -> list[FullHistory]:
    """Integrate the coupled system of one or more trains, each on its track's contact
    lines (module docstring); the first train's history holds the observed structure, the
    others' their wheel forces and carbodies. Every setup shares ``n_steps`` and
    ``observe``."""
    first = trains[0][1]
    dt = integrator.dt
    n = integrator.n_dofs
    loops = [
        _TrainLoop(integrator, geo, setup, setup.observe if k == 0 else None)
        for k, (geo, setup) in enumerate(trains)
    ]
    state = NewmarkState(np.zeros(n), np.zeros(n), np.zeros(n))
    for step in range(1, first.n_steps + 1):
        t = step * dt
        # 1–2. predictions, the one solve; 3–4. contact forces; 5. the exact update
        state = integrator.coupled_step(state, loops, t)
        for k, loop in enumerate(loops):  # 5. supports, vehicles, records
            loop.finish(integrator, step, t, state if k == 0 else None)
        if progress is not None:
            progress(step)
    if not np.isfinite(state.u).all():
        raise NumericalError(
            "non-finite structural state", time_s=first.n_steps * dt, step=first.n_steps
        )
    return [loop.recorder.history() for loop in loops]
