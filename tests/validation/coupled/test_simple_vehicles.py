"""Coupled solver with simple vehicles on the 3D bridge model vs closed forms (issue 5).

The bridge is the verification beam of verification.md §1-2 built by the full structure
builder: track "none", rigid piers, bearings of 1e13 N/m at the girder ends, the track on the
girder axis. Moving loads go through the same contact rows, local compliance and Green's
functions as the full train.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from railbridge.params import scenario_from_dict
from railbridge.solver.simple_run import simulate_simple
from railbridge.solver.structural import StructuralNewmark
from railbridge.structure.model import build_structure
from railbridge.structure.track_lines import track_geometry

L, E, I_M4, M_PER_L = 25.0, 2.943e10, 2.90, 2303.0
F1 = math.pi / (2 * L**2) * math.sqrt(E * I_M4 / M_PER_L)
P = 5750 * 9.81


@pytest.fixture(scope="module")
def beam():
    sc = scenario_from_dict(
        {
            "track": {"model": "none"},
            "bridge": {
                "piers": "rigid",
                "girder_length_m": L,
                "span_length_m": L,
                "centroid_to_bearing_m": 0.0,
                "damping_ratio": 0.0,
                "youngs_modulus_Pa": E,
                "vertical_second_moment_m4": I_M4,
                "mass_per_length_kg_per_m": M_PER_L,
                "track_offset_m": 0.0,
            },
            "bearings": {
                "longitudinal_stiffness_N_per_m": 1e13,
                "lateral_stiffness_N_per_m": 1e13,
                "vertical_stiffness_N_per_m": 1e13,
                "law": "linear",
            },
        }
    )
    return build_structure(sc)


def _run(structure, speed, steps_per_period, *, t_end=None, sprung=False):
    dt = 1.0 / F1 / steps_per_period
    integ = StructuralNewmark(structure.mass, structure.damping, structure.stiffness, dt)
    geometry = track_geometry(structure)
    geometry.use_integrator(integ)
    t_end = t_end if t_end is not None else L / speed + 2.0 / F1
    kw = (
        dict(
            sprung_mass_kg=np.array([5750.0]),
            stiffness_N_per_m=np.array([1595e3]),
            damping_N_s_per_m=np.array([0.0]),
        )
        if sprung
        else dict(axle_loads_N=np.array([P]))
    )
    return simulate_simple(
        integ,
        geometry,
        axle_offsets_m=np.array([0.0]),
        speed_m_per_s=speed,
        front_start_m=0.0,
        n_steps=math.ceil(t_end / dt),
        observe=structure.midspan_vertical_dof,
        **kw,
    )


@pytest.mark.parametrize(
    ("alpha", "daf"), [(0.1, 1.09645), (0.3, 1.41049), (0.617, 1.73167), (1.0, 1.54807)]
)
def test_moving_force_dynamic_amplification(beam, alpha, daf):
    speed = alpha * 2 * F1 * L
    hist = _run(beam, speed, 400)
    static = P * L**3 / (48 * E * I_M4)
    # issue 5 asks for 1 %; the beam mesh and Newmark at 400 steps/T1 are good to ~1e-4
    assert np.max(-hist.structure_displacement[:, 0]) / static == pytest.approx(daf, rel=1e-2)


def test_moving_sprung_mass_yang_yau(beam):
    hist = _run(beam, 100 / 3.6, 400, t_end=L / (100 / 3.6), sprung=True)
    # reference values to 7 digits from the converged 30-mode solution; issue 5 asks for 1 %
    assert np.max(-hist.structure_displacement[:, 0]) == pytest.approx(2.230826e-4, rel=1e-2)
    assert np.max(np.abs(hist.vehicle_acceleration_m_per_s2)) == pytest.approx(
        1.627966e-2, rel=1e-2
    )
    assert np.max(np.abs(hist.vehicle_displacement_m)) == pytest.approx(2.500770e-4, rel=1e-2)


def test_time_step_convergence_is_second_order(beam):
    """Halving Δt divides the RMS error of the sprung mass's history by ~4 (2nd order).

    The vehicle response is used: the beam's mid-span history also converges, but less
    regularly, because the consistent nodal load of a moving point has a kink in time
    whenever the load crosses a node (noted in docs/solver.md).
    """
    speed = 100 / 3.6
    steps = (100, 200, 1600)
    runs = {}
    for s in steps:
        n = int(s * F1 * 0.8 * L / speed)
        dt = 1.0 / F1 / s
        runs[s] = _run(beam, speed, s, t_end=n * dt + 0.5 * dt, sprung=True)
    ref = runs[1600].vehicle_displacement_m[:, 0]

    def rms_error(s):
        y = runs[s].vehicle_displacement_m[:, 0]
        r = ref[:: 1600 // s]
        m = min(y.size, r.size)
        return np.sqrt(np.mean((y[:m] - r[:m]) ** 2))

    ratio = rms_error(100) / rms_error(200)
    # second order gives 4; the first (ψ = φ = 0) Zhai step and the reference's own error
    # blur it slightly
    assert ratio == pytest.approx(4.0, rel=0.15)
