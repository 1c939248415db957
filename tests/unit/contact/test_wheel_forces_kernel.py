"""The compiled wheel–rail forces equal the NumPy composition of the validated kernels."""

from __future__ import annotations

import numpy as np

from railbridge.contact.creep import saturate_she
from railbridge.contact.hertz import hertz_force
from railbridge.contact.wheel_rail import WheelRailLaw, reference_constants, wheelset_forces


def _reference(law, reference, compression, y_rel, ydot, yaw, yaw_rate, spin_rate, v):
    """The formulas of the module docstring with hertz_force and saturate_she (NumPy)."""
    n = hertz_force(compression, law.hertz_constant_m_per_N23)
    f11r, f22r, f23r, n_ref = reference
    scale = (np.maximum(n, 0.0) / n_ref) ** (2.0 / 3.0)
    lam, r0, b = law.equivalent_conicity, law.wheel_radius_m, law.half_gauge_m
    y = y_rel[..., None]
    sign = np.array([1.0, -1.0])
    delta = law.contact_angle_rad + sign * law.contact_angle_gradient_per_m * y
    xi_x = -sign * (lam * y / r0) - (sign * b * yaw_rate[..., None] + r0 * spin_rate[..., None]) / v
    xi_y = ydot / v - yaw[..., None]
    spin = yaw_rate[..., None] / v - sign * delta / r0
    fx = -f11r * scale * xi_x
    fy = -f22r * scale * xi_y - f23r * scale**1.5 * spin
    fx, fy = saturate_she(fx, fy, n, law.friction_coefficient)
    flange = law.flange_stiffness_N_per_m * np.maximum(sign * y - law.flange_clearance_m, 0.0)
    fy_wheel = fy - sign * n * np.sin(delta) - sign * flange
    return n, -fy_wheel, -fx, flange


def test_compiled_wheel_forces_equal_the_numpy_formulas():
    law = WheelRailLaw(
        wheel_radius_m=0.46,
        half_gauge_m=0.7465,
        hertz_constant_m_per_N23=5.0e-8,
        equivalent_conicity=0.1,
        contact_angle_rad=0.025,
        contact_angle_gradient_per_m=0.5,
        flange_clearance_m=0.009,
        flange_stiffness_N_per_m=1e8,
        friction_coefficient=0.3,
        rail_head_radius_m=0.3,
    )
    ref = reference_constants(law, 7e4)
    rng = np.random.default_rng(4)
    n_ws = 64
    # compressions from lift-off to heavy load; lateral motion up to flange contact; large
    # creepages so that some wheels saturate (SHE beyond x = 3)
    compression = rng.uniform(-2e-5, 1.5e-4, (n_ws, 2))
    args = (
        compression,
        rng.uniform(-0.012, 0.012, n_ws),
        rng.normal(0.0, 0.5, (n_ws, 2)),
        rng.normal(0.0, 5e-3, n_ws),
        rng.normal(0.0, 0.2, n_ws),
        rng.normal(0.0, 0.5, n_ws),
        97.2,
    )
    got = wheelset_forces(law, ref, *args)
    expected = _reference(law, ref, *args)
    for g, e in zip(
        (got.normal_N, got.lateral_on_rail_N, got.longitudinal_on_rail_N, got.flange_N),
        expected,
        strict=True,
    ):
        # the same formulas in scalar form: equal to the round-off of a few operations
        np.testing.assert_allclose(g, e, rtol=1e-12, atol=1e-9)
    assert (got.normal_N == 0.0).any() and (got.flange_N > 0.0).any()
