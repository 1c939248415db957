"""Suspension kinematics, linear element assembly and the nonlinear element laws.

Small-angle rigid-body kinematics (Zhai's 35-DOF vehicle: Zhai 2020, "Vehicle–Track Coupled
Dynamics", Springer; Shabana, Zaazaa & Sugiyama 2008, "Railroad Vehicle Dynamics"): a point
at r = (r_x, r_y, r_z) from a body's CoG moves by

    u = (0, y, z) + θ × r,   θ = (φ, β, ψ) = (roll, pitch, yaw)

    u_x =          β r_z − ψ r_y
    u_y = y − φ r_z        + ψ r_x
    u_z = z + φ r_y − β r_x

i.e. u = T(r) q_body with the 3×5 matrix of :func:`point_transfer` (DOF order y, z, roll,
pitch, yaw). An element of direction e between a point on an *upper* body (carbody above
bogie, bogie above wheelset) and a point on the *lower* body has elongation

    Δ = e · (u_upper − u_lower) = b q,        b = e · [T(r_upper) | −T(r_lower)]

and a linear spring–damper contributes k bᵀb to K and c bᵀb to C (symmetric by
construction). Nonlinear elements use the same rows b: the generalised force of an element
force F is bᵀF.

**Longitudinal elements and pitch.** The 35-DOF model has no longitudinal translation.
Longitudinal elements (primary and secondary x springs, yaw dampers) therefore act through
yaw only (u_x = −ψ r_y): the β r_z term is dropped for them. In the real vehicle the
longitudinal translations of the bodies are free (traction rods and couplers are soft in
the frequency range of interest) and absorb the uniform x motion that β r_z would impose on
all the elements at one height; keeping the term without the x DOF would add a spurious
pitch stiffness (≈ 20 % of the bogie pitch stiffness here). This is the usual reduction in
Zhai's model. Wheel–rail forces (see :mod:`railbridge.vehicle.equations`) keep the full
kinematics, since there β is the wheelset's spin perturbation.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from railbridge.vehicle.dofs import (
    BOGIES,
    CARBODY,
    N_BODIES_PER_CAR,
    N_DOF_PER_BODY,
    N_DOF_PER_CAR,
    ROLL,
    WHEELSETS,
)
from railbridge.vehicle.records import (
    BumpStop,
    LinearDamper,
    MaxwellDamper,
    PiecewiseLinearDamperLaw,
    Vehicle,
)

__all__ = [
    "MaxwellGroup",
    "SuspensionLayout",
    "body_positions",
    "bump_stop_force",
    "bump_stop_stiffness",
    "car_mass_vector",
    "damper_force",
    "damper_velocity",
    "linear_matrices",
    "point_transfer",
    "suspension_layout",
]

_X, _Y, _Z = 0, 1, 2
_SIDES = ((+1.0, "left"), (-1.0, "right"))


def point_transfer(r: np.ndarray, *, pitch_height_coupling: bool = True) -> np.ndarray:
    """Matrix T (3×5) mapping body DOFs (y, z, roll, pitch, yaw) to the motion of point r.

    Parameters
    ----------
    r
        Point relative to the body's CoG, (r_x, r_y, r_z) in m.
    pitch_height_coupling
        Keep the β r_z term of u_x (True for wheel–rail contact points; False for the
        suspension's longitudinal elements, see the module docstring).
    """
    rx, ry, rz = (float(c) for c in r)
    return np.array(
        [
            [0.0, 0.0, 0.0, rz if pitch_height_coupling else 0.0, -ry],
            [1.0, 0.0, -rz, 0.0, rx],
            [0.0, 1.0, ry, -rx, 0.0],
        ]
    )


def body_positions(vehicle: Vehicle) -> np.ndarray:
    """CoG positions (7×3) of the bodies in the car frame (x from car centre, z from rail).

    Order as in :data:`railbridge.vehicle.dofs.BODY_NAMES`; bogie 1 and axle 1 lead (+x).
    """
    g = vehicle.geometry
    positions = np.zeros((N_BODIES_PER_CAR, 3))
    positions[CARBODY] = (
        g.carbody_cog_offset_x_m,
        g.carbody_cog_offset_y_m,
        vehicle.carbody.cog_height_m,
    )
    for k, body in enumerate(BOGIES):
        positions[body] = (_bogie_x(vehicle, k), 0.0, vehicle.bogie_frame.cog_height_m)
    for a, body in enumerate(WHEELSETS):
        positions[body] = (_axle_x(vehicle, a), 0.0, g.wheel_radius_m)
    return positions


def _bogie_x(vehicle: Vehicle, bogie: int) -> float:
    """x of bogie centre ``bogie`` (0 leading) from the car centre."""
    return vehicle.geometry.bogie_half_distance_m * (1.0 if bogie == 0 else -1.0)


def _axle_x(vehicle: Vehicle, axle: int) -> float:
    """x of axle ``axle`` (0..3, 0 leading) from the car centre."""
    lead = 1.0 if axle % 2 == 0 else -1.0
    return _bogie_x(vehicle, axle // 2) + lead * vehicle.geometry.half_wheelbase_m


def car_mass_vector(vehicle: Vehicle) -> np.ndarray:
    """Diagonal of the car's mass matrix (35,): (m, m, I_xx, I_yy, I_zz) per body."""
    bodies = (vehicle.carbody, vehicle.bogie_frame, vehicle.bogie_frame) + (vehicle.wheelset,) * 4
    return np.concatenate(
        [
            (b.mass_kg, b.mass_kg, b.roll_inertia_kg_m2, b.pitch_inertia_kg_m2,
             b.yaw_inertia_kg_m2)
            for b in bodies
        ]
    )  # fmt: skip


def _translational_row(
    positions: np.ndarray, point: np.ndarray, direction: int, upper: int, lower: int
) -> np.ndarray:
    """Row b (35,) of an element along axis ``direction`` acting at absolute ``point``."""
    coupling = direction != _X  # longitudinal elements: yaw only (module docstring)
    row = np.zeros(N_DOF_PER_CAR)
    for body, sign in ((upper, 1.0), (lower, -1.0)):
        t = point_transfer(point - positions[body], pitch_height_coupling=coupling)
        row[body * N_DOF_PER_BODY : (body + 1) * N_DOF_PER_BODY] += sign * t[direction]
    return row


@dataclass(frozen=True)
class MaxwellGroup:
    """Consecutive Maxwell elements sharing one damper record (columns of the state s)."""

    name: str
    columns: slice
    damper: MaxwellDamper


@dataclass(frozen=True)
class SuspensionLayout:
    """All suspension elements of one car as rows b into its 35 DOFs.

    Attributes
    ----------
    linear_rows, linear_stiffness_N_per_m, linear_damping_N_s_per_m, linear_labels
        Linear spring–dampers (the anti-roll bar is a rotational row, k in N m/rad).
    bump_stop_rows, bump_stop, bump_stop_labels
        Lateral bump stops (carbody − bogie), one per bogie; zero rows if there are none.
    maxwell_rows, maxwell_groups, maxwell_labels
        Maxwell elements (yaw dampers, optionally the lateral dampers); their series-spring
        deflections are the internal states s, one column per row.
    """

    linear_rows: np.ndarray
    linear_stiffness_N_per_m: np.ndarray
    linear_damping_N_s_per_m: np.ndarray
    linear_labels: tuple[str, ...]
    bump_stop_rows: np.ndarray
    bump_stop: BumpStop | None
    bump_stop_labels: tuple[str, ...]
    maxwell_rows: np.ndarray
    maxwell_groups: tuple[MaxwellGroup, ...]
    maxwell_labels: tuple[str, ...]


def suspension_layout(vehicle: Vehicle) -> SuspensionLayout:
    """Place every suspension element of ``vehicle`` at its real position (DESIGN §3.2)."""
    pos = body_positions(vehicle)
    p, s = vehicle.primary, vehicle.secondary
    rows: list[np.ndarray] = []
    k: list[float] = []
    c: list[float] = []
    labels: list[str] = []

    def add(row: np.ndarray, stiffness: float, damping: float, label: str) -> None:
        rows.append(row)
        k.append(stiffness)
        c.append(damping)
        labels.append(label)

    # Primary: two axle boxes per wheelset, coil spring ∥ positioning node, vertical damper.
    primary = (
        (_X, p.longitudinal_stiffness_N_per_m + p.axle_box_longitudinal_stiffness_N_per_m, 0.0),
        (_Y, p.lateral_stiffness_N_per_m + p.axle_box_lateral_stiffness_N_per_m, 0.0),
        (_Z, p.vertical_stiffness_N_per_m, p.vertical_damping_N_s_per_m),
    )
    for a, wheelset in enumerate(WHEELSETS):
        bogie = BOGIES[a // 2]
        for side, side_name in _SIDES:
            point = np.array([pos[wheelset, 0], side * p.half_lateral_span_m, p.height_m])
            for direction, stiffness, damping in primary:
                row = _translational_row(pos, point, direction, bogie, wheelset)
                label = f"wheelset{a + 1}.{side_name}.primary_{'xyz'[direction]}"
                add(row, stiffness, damping, label)

    # Secondary: air spring and vertical damper per bogie side.
    secondary = (
        (_X, s.longitudinal_stiffness_N_per_m, 0.0),
        (_Y, s.lateral_stiffness_N_per_m, 0.0),
        (_Z, s.vertical_stiffness_N_per_m, s.vertical_damping_N_s_per_m),
    )
    for b, bogie in enumerate(BOGIES):
        for side, side_name in _SIDES:
            point = np.array([pos[bogie, 0], side * s.half_lateral_span_m, s.height_m])
            for direction, stiffness, damping in secondary:
                row = _translational_row(pos, point, direction, CARBODY, bogie)
                label = f"bogie{b + 1}.{side_name}.secondary_{'xyz'[direction]}"
                add(row, stiffness, damping, label)
        # Anti-roll bar: exact for small angles, since it resists the antisymmetric part of
        # the vertical carbody–bogie motion at its two links, (Δz_L − Δz_R)/2l = φ_c − φ_b.
        row = np.zeros(N_DOF_PER_CAR)
        row[CARBODY * N_DOF_PER_BODY + ROLL] = 1.0
        row[bogie * N_DOF_PER_BODY + ROLL] = -1.0
        add(row, s.anti_roll_bar_stiffness_N_m_per_rad, 0.0, f"bogie{b + 1}.anti_roll_bar")
        if isinstance(s.lateral_damper, LinearDamper):
            point = np.array([pos[bogie, 0], 0.0, s.lateral_damper_height_m])
            row = _translational_row(pos, point, _Y, CARBODY, bogie)
            add(row, 0.0, s.lateral_damper.damping_N_s_per_m, f"bogie{b + 1}.lateral_damper")

    bump_rows, bump_labels = [], []
    if s.bump_stop is not None:
        for b, bogie in enumerate(BOGIES):
            point = np.array([pos[bogie, 0], 0.0, s.bump_stop.height_m])
            bump_rows.append(_translational_row(pos, point, _Y, CARBODY, bogie))
            bump_labels.append(f"bogie{b + 1}.bump_stop")

    maxwell_rows, maxwell_labels, groups = [], [], []
    if s.yaw_damper is not None:
        for b, bogie in enumerate(BOGIES):
            for side, side_name in _SIDES:
                point = np.array(
                    [pos[bogie, 0], side * s.yaw_damper_half_lateral_span_m, s.height_m]
                )
                maxwell_rows.append(_translational_row(pos, point, _X, CARBODY, bogie))
                maxwell_labels.append(f"bogie{b + 1}.{side_name}.yaw_damper")
        groups.append(MaxwellGroup("yaw_damper", slice(0, len(maxwell_rows)), s.yaw_damper))
    if isinstance(s.lateral_damper, MaxwellDamper):
        start = len(maxwell_rows)
        for b, bogie in enumerate(BOGIES):
            point = np.array([pos[bogie, 0], 0.0, s.lateral_damper_height_m])
            maxwell_rows.append(_translational_row(pos, point, _Y, CARBODY, bogie))
            maxwell_labels.append(f"bogie{b + 1}.lateral_damper")
        groups.append(
            MaxwellGroup("lateral_damper", slice(start, len(maxwell_rows)), s.lateral_damper)
        )

    def stack(r: list[np.ndarray]) -> np.ndarray:
        return np.array(r) if r else np.zeros((0, N_DOF_PER_CAR))

    return SuspensionLayout(
        linear_rows=stack(rows),
        linear_stiffness_N_per_m=np.array(k),
        linear_damping_N_s_per_m=np.array(c),
        linear_labels=tuple(labels),
        bump_stop_rows=stack(bump_rows),
        bump_stop=s.bump_stop,
        bump_stop_labels=tuple(bump_labels),
        maxwell_rows=stack(maxwell_rows),
        maxwell_groups=tuple(groups),
        maxwell_labels=tuple(maxwell_labels),
    )


def linear_matrices(
    layout: SuspensionLayout, *, maxwell_as_spring: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness K and damping C (35×35) of the linear elements: K = Σ k bᵀb, C = Σ c bᵀb.

    With ``maxwell_as_spring`` the Maxwell elements add their series stiffness to K (their
    high-frequency limit; used only for linearised modal analysis).
    """
    rows = layout.linear_rows
    stiffness = rows.T @ (layout.linear_stiffness_N_per_m[:, None] * rows)
    damping = rows.T @ (layout.linear_damping_N_s_per_m[:, None] * rows)
    if maxwell_as_spring:
        for group in layout.maxwell_groups:
            r = layout.maxwell_rows[group.columns]
            stiffness = stiffness + group.damper.series_stiffness_N_per_m * (r.T @ r)
    return stiffness, damping


def _odd_piecewise(x: np.ndarray, knots_x: np.ndarray, knots_f: np.ndarray) -> np.ndarray:
    """Odd piecewise-linear function through (knots_x, knots_f) of |x|, zero below the first
    knot, extrapolated linearly past the last one."""
    ax = np.abs(x)
    slope_end = (knots_f[-1] - knots_f[-2]) / (knots_x[-1] - knots_x[-2])
    inner = np.interp(ax, knots_x, knots_f, left=0.0)
    beyond = knots_f[-1] + slope_end * (ax - knots_x[-1])
    return np.sign(x) * np.where(ax > knots_x[-1], beyond, inner)


def bump_stop_force(stop: BumpStop, deflection_m: np.ndarray) -> np.ndarray:
    """Bump-stop force F(Δ) (tension-positive, i.e. resisting Δ): zero for |Δ| ≤ gap.

    F = sign(Δ) f(|Δ|) with f the piecewise-linear curve of :class:`BumpStop`
    (parameters.md §1: 0→2→5→11→25.5→49 kN at 20/26/32/38/44/48 mm for the seed vehicle).
    """
    return _odd_piecewise(
        np.asarray(deflection_m, dtype=float),
        np.asarray(stop.deflections_m),
        np.asarray(stop.forces_N),
    )


def bump_stop_stiffness(stop: BumpStop, deflection_m: np.ndarray) -> np.ndarray:
    """Tangent stiffness dF/dΔ of :func:`bump_stop_force` (segment slope; 0 inside the gap)."""
    d = np.asarray(stop.deflections_m)
    f = np.asarray(stop.forces_N)
    slopes = np.diff(f) / np.diff(d)
    ax = np.abs(np.asarray(deflection_m, dtype=float))
    segment = np.clip(np.searchsorted(d, ax, side="right") - 1, 0, len(slopes) - 1)
    return np.where(ax > d[0], slopes[segment], 0.0)


@functools.lru_cache(maxsize=64)  # the time loop asks for the same law's knots every step
def _law_knots(law: PiecewiseLinearDamperLaw) -> tuple[np.ndarray, np.ndarray]:
    velocities = np.concatenate(([0.0], law.knee_velocities_m_per_s))
    forces = np.concatenate(([0.0], law.knee_forces_N))
    # One more knot on the last segment so that the end slope is defined even with no knee.
    v_end = velocities[-1] + 1.0
    f_end = forces[-1] + law.damping_N_s_per_m[-1] * 1.0
    knots = np.append(velocities, v_end), np.append(forces, f_end)
    for array in knots:
        array.setflags(write=False)  # shared by every caller through the cache
    return knots


def damper_force(law: PiecewiseLinearDamperLaw, velocity_m_per_s: np.ndarray) -> np.ndarray:
    """Damper force F_d(v) of a piecewise-linear law (odd, continuous)."""
    velocities, forces = _law_knots(law)
    return _odd_piecewise(np.asarray(velocity_m_per_s, dtype=float), velocities, forces)


def damper_velocity(law: PiecewiseLinearDamperLaw, force_N: np.ndarray) -> np.ndarray:
    """Inverse law v = F_d⁻¹(F): the damper stroke rate that carries force F.

    The law is strictly increasing (all slopes > 0), so the inverse is again odd and
    piecewise linear; a Maxwell element therefore needs no iteration:
    ṡ = Δ̇ − F_d⁻¹(k_s s).
    """
    velocities, forces = _law_knots(law)
    return _odd_piecewise(np.asarray(force_N, dtype=float), forces, velocities)
