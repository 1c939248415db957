"""The assessment's fast path (modes + static correction) against independent solutions.

1. A train of equal moving forces on a simply supported Euler beam: the series solution of
   Frýba (1999, *Vibration of solids and structures under moving loads*, §1.2), each mode
   with the modal damping ratio and integrated by SciPy's ``lsim`` — no FE, no railbridge
   solver.
2. The full ``railbridge run`` with ``train.model = "moving_force"`` on the default bridge
   (3D girder, slab track, piers and damped bearings), as issue 15 asks: mid-span deflection
   within 1 %, EN-band deck acceleration within 3 %, bearing forces within 1 %.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import lsim

from railbridge.assess.engine import case_for, moving_force_history, prepare
from railbridge.indices.filters import lowpass
from railbridge.params import scenario_from_dict
from railbridge.results import DECK_FILTER_ORDER
from railbridge.solver.run import run_scenario
from railbridge.vehicle.simple import hslm_a


def _beam_scenario(speed_km_per_h: float):
    return scenario_from_dict(
        {
            "bridge": {"supports": "simple", "track_offset_m": 0.0, "damping_ratio": 0.01},
            "track": {"model": "none"},
            "irregularity": {"spectrum": "none"},
            "train": {
                "model": "moving_force",
                "vehicle": "hslm_a1",
                "speed_km_per_h": speed_km_per_h,
            },
        }
    )


def _series_midspan(sc, train, speed, dt=2e-4, n_modes=9):
    """Mid-span deflection and acceleration of the Euler beam by its sine modes, each with
    the modal damping ratio ζ = bridge.damping_ratio (EN 1991-2 6.4.6.3.1)."""
    b = sc.bridge
    length = b.girder_length_m  # supports = "simple": the span is the girder length
    ei, mass = b.youngs_modulus_Pa * b.vertical_second_moment_m4, b.mass_per_length_kg_per_m
    offsets = np.asarray(train.axle_offsets_m)
    t = np.arange(0.0, (length - offsets.min()) / speed + 1.0, dt)
    w = np.zeros_like(t)
    a = np.zeros_like(t)
    for n in range(1, n_modes + 1, 2):  # even modes have a node at mid-span
        om = (n * math.pi / length) ** 2 * math.sqrt(ei / mass)
        zeta = b.damping_ratio
        x = speed * t[:, None] + offsets[None, :]  # the front at the girder's start at t = 0
        on = (x >= 0) & (x <= length)
        p = (np.where(on, np.sin(n * math.pi * x / length), 0.0) * train.axle_loads_N[0]).sum(
            axis=1
        )
        f = -2.0 * p / (mass * length)
        sdof = ([[0.0, 1.0], [-om * om, -2 * zeta * om]], [[0.0], [1.0]], np.eye(2), [[0.0], [0.0]])
        _, states, _ = lsim(sdof, f, t, interp=True)
        q, qd = states[:, 0], states[:, 1]
        qdd = f - 2 * zeta * om * qd - om * om * q
        s = math.sin(n * math.pi / 2)
        w += s * q
        a += s * qdd
    return t, w, a


@pytest.mark.parametrize("speed_km_per_h", [250.0, 310.0])
def test_equal_forces_on_a_simply_supported_beam(speed_km_per_h):
    sc = _beam_scenario(speed_km_per_h)
    engine = prepare(sc)
    train = hslm_a(1)
    case = case_for(engine, sc, 18.0)
    v = speed_km_per_h / 3.6
    fast = moving_force_history(engine, case, v)
    t, w, a = _series_midspan(sc, train, v)
    a_band = lowpass(a, t[1] - t[0], engine.band.cutoff_Hz, order=DECK_FILTER_ORDER)
    # 1e-3, ten times tighter than the 1 %: the same Euler beam, FE-meshed at
    # 0.25 m (seen: 1e-5 off); the bound leaves room for the mesh and the series' 9 modes
    assert -fast["midspan_displacement"][:, 0].min() == pytest.approx(-w.min(), rel=1e-3)
    # 3 %: the bound for EN-band accelerations (seen: ≤ 0.7 %, peaks sampled at
    # Δt ≈ 0.7 ms against the series' 0.2 ms)
    assert np.abs(fast["midspan_acceleration"][:, 0]).max() == pytest.approx(
        np.abs(a_band).max(), rel=3e-2
    )


@pytest.fixture(scope="module")
def default_bridge_runs():
    """HSLM-A1 at 300 km/h on the default bridge: the full run and the fast path."""
    sc = scenario_from_dict(
        {
            "train": {"model": "moving_force", "vehicle": "hslm_a1", "speed_km_per_h": 300.0},
            "irregularity": {"spectrum": "none"},
            # 0.5 ms: the full run's peaks agree with the default 0.2 ms to 1e-4 (checked once)
            "run": {"time_step_s": 5e-4, "output_interval_s": 5e-4},
        }
    )
    full = run_scenario(sc)
    engine = prepare(sc, damping="rayleigh")  # the run's own damping
    # the full run's loop-law bearing damping is the scenario's: ω = 2π v / car_length_m
    case = case_for(engine, sc)
    return full, moving_force_history(engine, case, sc.train.speed_m_per_s)


def test_against_the_full_moving_force_run(default_bridge_runs):
    full, fast = default_bridge_runs
    u_full = float(-full.bridge_midspan_vertical_displacement.min())
    # 1e-3, ten times inside the 1 % (seen: 2e-5): a regression shows
    assert -fast["midspan_displacement"][:, 0].min() == pytest.approx(u_full, rel=1e-3)
    a_full = float(np.abs(full.bridge_midspan_vertical_acceleration).max())
    # 3 %: the bound (seen: 0.3 %)
    assert np.abs(fast["midspan_acceleration"][:, 0]).max() == pytest.approx(a_full, rel=3e-2)
    force = full.bearing_force.values
    peak = np.abs(force).max(axis=1)
    fb = fast["bearing_force"].T
    # 1 % of each spring's peak force: the bound (seen: ≤ 0.9 %, on the rebound
    # side of a z spring; the peak compressions agree to 0.1 %)
    for mine, theirs in ((fb.min(axis=1), force.min(axis=1)), (fb.max(axis=1), force.max(axis=1))):
        np.testing.assert_array_less(np.abs(mine - theirs) / peak, 1e-2)


def test_lm71_deflection_of_a_simply_supported_beam():
    """Φ-less α LM71 at mid-span against the Euler beam's influence line (Roark, Table 8.1
    case 1e): w(L/2) = P b (3L² − 4b²) / (48 EI) for a load at b ≤ L/2 from a support."""
    from scipy.integrate import quad

    from railbridge.assess.assessment import lm71_midspan_deflection
    from railbridge.assess.en_rules import lm71_midspan_layout

    sc = _beam_scenario(300.0)
    engine = prepare(sc)
    b = sc.bridge
    length, ei = b.girder_length_m, b.youngs_modulus_Pa * b.vertical_second_moment_m4
    geo = engine.structure.full.geometry
    x0 = float(geo.entry_bearing_m[0])

    def influence(x):
        d = min(x - x0, x0 + length - x)  # distance to the nearer support
        return d * (3 * length**2 - 4 * d**2) / (48 * ei) if 0 <= d else 0.0

    layout = lm71_midspan_layout(x0, x0 + length, alpha=1.0)
    expected = sum(p * influence(x) for x, p in zip(*layout[:2], strict=True))
    expected += sum(
        seg.load_N_per_m * quad(influence, seg.start_m, seg.end_m)[0] for seg in layout[2]
    )
    # 1e-3: the FE Euler girder is exact for static point loads at nodes; the loads between
    # the 0.25 m nodes and the 0.025 m line grid leave ~1e-5
    assert lm71_midspan_deflection(engine, 1.0)[0] == pytest.approx(expected, rel=1e-3)
