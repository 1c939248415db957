"""Bridges of many spans (issue 12): Rayleigh modes, coupled runs, the modes command.

Bare girders (``track.model = "none"``) keep the 20-span cases cheap (5,460 DOFs against
165,684 with slab track); the modes command runs the 10-span slab-track bridge of the issue.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from click.testing import CliRunner

from railbridge.cli import main
from railbridge.fem import Dof, energy_fractions, lowest_modes, rayleigh_damping_ratio
from railbridge.fem.parts import NodeKind
from railbridge.params import scenario_from_dict
from railbridge.solver.run import run_scenario
from railbridge.structure.model import _rayleigh_modes, build_structure

N_SPANS = 20
OBSERVED = 9  # an interior span (0-based): shared piers on both sides


def _moving_force(n_spans: int, piers: str) -> dict:
    """One car of moving axle loads at 360 km/h (100 m/s) on bare girders.

    At 100 m/s the loads cross one girder pitch (32.6 m + 0.1 m gap) in 327 steps of 1 ms,
    so span j of a long bridge sees the single span's load history 327 j samples later.
    """
    return {
        "train": {"model": "moving_force", "n_cars": 1, "speed_km_per_h": 360.0},
        "track": {"model": "none"},
        "bridge": {"n_spans": n_spans, "piers": piers},
        "irregularity": {"spectrum": "none"},
        "run": {
            "lead_in_length_m": 2.0,
            "run_out_time_s": 0.0,
            "time_step_s": 1e-3,
            "output_interval_s": 1e-3,
        },
    }


@pytest.fixture(scope="module")
def twenty():
    sc = scenario_from_dict(_moving_force(N_SPANS, "beam"))
    return sc, build_structure(sc)


def test_twenty_span_rayleigh_modes_are_the_first_two_bending_orders(twenty):
    sc, st = twenty
    f1, f2 = st.rayleigh_modes_Hz
    modes = lowest_modes(st.stiffness, st.mass, 6 * N_SPANS + 10)  # as build_structure
    f = modes.frequencies_Hz
    vertical = energy_fractions(modes.shapes, st.mass, st.group_dofs(NodeKind.GIRDER, Dof.UZ))
    vertical = vertical >= 0.5
    # the same seeded eigen-solve as in build_structure: equal up to round-off
    i1, i2 = (int(np.argmin(np.abs(f - target))) for target in (f1, f2))
    assert f[i1] == pytest.approx(f1, rel=1e-12) and f[i2] == pytest.approx(f2, rel=1e-12)
    assert vertical[i1] and not vertical[:i1].any()  # f1: the lowest vertical girder mode
    first_order = vertical & (f < 1.5 * f1)
    # one first-order mode per span, all in a narrow band (5.05-5.22 Hz): a second vertical
    # mode would be one of them, hence the search for the second order at ≥ 1.5 f1
    assert first_order.sum() == N_SPANS and f[first_order].max() < 1.05 * f1
    assert vertical[i2] and f2 >= 1.5 * f1
    assert not (vertical & (f >= 1.5 * f1) & (f < f2)).any()  # f2: lowest of the 2nd order
    one = build_structure(scenario_from_dict(_moving_force(1, "beam")))
    # shared piers spread each order over a few %: f1 −0.7 %, f2 −2.5 % found
    assert f1 == pytest.approx(one.rayleigh_modes_Hz[0], rel=0.05)
    assert f2 == pytest.approx(one.rayleigh_modes_Hz[1], rel=0.05)
    zeta = rayleigh_damping_ratio(
        2 * np.pi * np.array([f1, f2]), st.rayleigh_alpha_per_s, st.rayleigh_beta_s
    )
    # α, β solve the 2×2 system ζ(ω1) = ζ(ω2) = ζ exactly: round-off only
    np.testing.assert_allclose(zeta, sc.bridge.damping_ratio, rtol=1e-12)


def _observed_and_single_span(sc, ds_long, ds_one):
    """Mid-span u_z of span OBSERVED on the single span's time axis, and the single span's."""
    lag_s = OBSERVED * (sc.bridge.girder_length_m + sc.bridge.girder_gap_m) / sc.train.speed_m_per_s
    lag = round(lag_s / sc.run.time_step_s)
    # whole steps by the choice of speed; 1e-6 of a step is round-off
    assert lag_s / sc.run.time_step_s == pytest.approx(lag, abs=1e-6)
    u_one = ds_one.bridge_midspan_vertical_displacement.isel(span=0).values
    u_long = ds_long.bridge_midspan_vertical_displacement.isel(span=OBSERVED).values
    return u_long[lag : lag + u_one.size], u_one


@pytest.mark.slow
def test_moving_forces_on_twenty_independent_spans_repeat_the_single_span():
    """Rigid piers and no track: the spans share nothing, so each one is the single span."""
    sc = scenario_from_dict(_moving_force(N_SPANS, "rigid"))
    ds_long = run_scenario(sc)
    ds_one = run_scenario(scenario_from_dict(_moving_force(1, "rigid")))
    u, u_one = _observed_and_single_span(sc, ds_long, ds_one)
    peak = float(np.abs(u_one).max())
    assert peak > 1e-4  # 0.60 mm: a real response, not two zeros
    # only α, β differ: 3e-8 apart (dense eigen-solve for one span, shift-invert Lanczos
    # for 20); 1e-9 of the peak found
    np.testing.assert_allclose(u, u_one, rtol=0.0, atol=1e-7 * peak)


@pytest.mark.slow
def test_moving_forces_on_twenty_spans_on_shared_piers_stay_close_to_one_span(twenty):
    """Beam piers: each interior pier carries two girders, which couples the spans."""
    sc, st = twenty
    ds_long = run_scenario(sc, structure=st)
    ds_one = run_scenario(scenario_from_dict(_moving_force(1, "beam")))
    u, u_one = _observed_and_single_span(sc, ds_long, ds_one)
    assert np.isfinite(ds_long.bridge_midspan_vertical_displacement.values).all()
    peak = float(np.abs(u_one).max())
    # the shared piers add 0.5 % static flexibility and move the spans' first frequencies
    # by −0.7 … +2.8 % (5.05-5.22 Hz against 5.08 Hz), which shifts the dynamic response
    # under the moving loads: peak −2.0 %, largest difference 4.4 % of the peak found
    assert float(np.abs(u).max()) == pytest.approx(peak, rel=0.05)
    np.testing.assert_allclose(u, u_one, rtol=0.0, atol=0.1 * peak)


@pytest.mark.slow
def test_modes_command_on_a_ten_span_bridge(tmp_path):
    """The issue's scenario: ten spans with the default slab track."""
    path = tmp_path / "ten.toml"
    path.write_text("schema_version = 1\n[bridge]\nn_spans = 10\n")
    result = CliRunner().invoke(main, ["modes", str(path), "-n", "4"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0].startswith("84804 DOFs")
    assert len(lines) == 5 and all(" Hz  girder" in line for line in lines[1:])


def _diagonal(frequencies_Hz):
    """K, M of uncoupled unit masses with the given frequencies (mode i = DOF i)."""
    lam = (2 * np.pi * np.asarray(frequencies_Hz)) ** 2
    return sp.csr_array(sp.diags_array(lam)), sp.csr_array(sp.eye_array(lam.size))


@pytest.mark.parametrize(
    ("vertical_Hz", "pair_Hz"),
    [
        ([5.0, 5.2, 18.0], [5.0, 18.0]),  # two spans: f2 is the second order, not 5.2 Hz
        ([5.0, 5.2, 9.4, 18.0], [5.0, 9.4]),  # a short span: second order at 1.88 f1
    ],
)
def test_rayleigh_pair_skips_the_rest_of_the_first_order(vertical_Hz, pair_Hz):
    others = [3.9, 7.0, 21.0]  # lateral, torsion, ... (no girder u_z)
    k, m = _diagonal(others + vertical_Hz)
    girder_z = np.arange(len(others), len(others) + len(vertical_Hz))
    w1, w2 = _rayleigh_modes(k, m, girder_z, n_spans=2)
    # exact eigenvalues of a diagonal system: round-off only
    np.testing.assert_allclose([w1, w2], 2 * np.pi * np.array(pair_Hz), rtol=1e-12)


@pytest.mark.parametrize(
    ("girder_z", "needle"),
    [
        ([0], "no vertical girder mode"),
        ([1, 2], "the lowest vertical girder mode .* is at 5 Hz, but none is at or above 1.5 ×"),
    ],
)
def test_no_second_order_vertical_mode_is_a_clear_error(girder_z, needle):
    k, m = _diagonal([0.0, 5.0, 5.2, 9.0])  # DOF 0: a rigid-body mode
    with pytest.raises(RuntimeError, match=needle):
        _rayleigh_modes(k, m, np.array(girder_z), n_spans=1)
