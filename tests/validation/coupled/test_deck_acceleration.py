"""The deck acceleration of EN 1990 A2.4.4.2.1(4), up to max(30 Hz, 1.5 f1, f3) (issue 14).

A train of equal moving forces on verification.md's simply supported beam (f1 = 15.3 Hz,
f3 = 9 f1 = 137.7 Hz): the filtered FE acceleration at mid-span against the modal solution
of modes 1 and 3 (at mid-span the even modes are at rest), the modes the rule keeps.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from railbridge.params import scenario_from_dict
from railbridge.solver.run import run_scenario
from railbridge.structure.model import build_structure

L, E, I_M4, M_PER_L = 25.0, 2.943e10, 2.90, 2303.0
EI = E * I_M4
AXLES = [-18.0 * k for k in range(12)]
LOAD = 170e3
BEAM = {
    "track": {"model": "none"},
    "bridge": {
        "piers": "rigid", "girder_length_m": L, "span_length_m": L, "centroid_to_bearing_m": 0.0,
        "damping_ratio": 0.0, "youngs_modulus_Pa": E, "vertical_second_moment_m4": I_M4,
        "mass_per_length_kg_per_m": M_PER_L, "track_offset_m": 0.0,
    },
    "bearings": {
        "law": "linear", "longitudinal_stiffness_N_per_m": 1e13,
        "lateral_stiffness_N_per_m": 1e13, "vertical_stiffness_N_per_m": 1e13,
    },
    "irregularity": {"spectrum": "none"},
}  # fmt: skip


def _modal_midspan_acceleration(speed, t, modes=(1, 3)) -> np.ndarray:
    """d²w/dt² at mid-span of the undamped beam under the moving forces (Frýba 1999 §1.1),
    from the listed modes: forced phase A[−Ω² sin Ωτ + Ωω sin ωτ], then free vibration."""
    acc = np.zeros_like(t)
    for n in modes:
        omega = (n * math.pi / L) ** 2 * math.sqrt(EI / M_PER_L)
        big = n * math.pi * speed / L
        shape = math.sin(n * math.pi / 2.0)
        a = 2.0 * LOAD / (M_PER_L * L * (omega**2 - big**2))
        t_exit = L / speed
        q_e = a * (math.sin(big * t_exit) - big / omega * math.sin(omega * t_exit))
        v_e = a * big * (math.cos(big * t_exit) - math.cos(omega * t_exit))
        for x0 in AXLES:
            tau = t - (-x0) / speed
            on = (tau >= 0) & (tau <= t_exit)
            after = tau > t_exit
            s = tau[after] - t_exit
            acc[on] += (
                shape
                * a
                * (-(big**2) * np.sin(big * tau[on]) + big * omega * np.sin(omega * tau[on]))
            )
            acc[after] += (
                shape * -(omega**2) * (q_e * np.cos(omega * s) + v_e / omega * np.sin(omega * s))
            )
    return acc


@pytest.fixture(scope="module")
def forces_run(tmp_path_factory):
    folder: Path = tmp_path_factory.mktemp("deck")
    offsets = ", ".join(repr(x) for x in AXLES)
    (folder / "train.toml").write_text(
        'schema_version = 1\nkind = "moving_force"\nname = "twelve"\n'
        f"axle_offsets_m = [{offsets}]\naxle_loads_N = [{', '.join(['170e3'] * 12)}]\n"
    )
    scenario = {
        **BEAM,
        "train": {"model": "moving_force", "vehicle": "train.toml", "speed_km_per_h": 200.0},
        "run": {"lead_in_length_m": 0.0, "run_out_time_s": 0.0, "time_step_s": 1.6e-4,
                "output_interval_s": 1.6e-4},
    }  # fmt: skip
    sc = scenario_from_dict(scenario, base_dir=folder)
    return sc, run_scenario(sc)


def test_f3_of_the_simply_supported_beam_is_nine_times_f1():
    structure = build_structure(scenario_from_dict(BEAM))
    f1 = structure.rayleigh_modes_Hz[0]
    f1_beam = math.pi / (2 * L**2) * math.sqrt(EI / M_PER_L)
    # the FE beam's modes against Euler-Bernoulli: mesh of ≤ 1 m elements, ~1e-4
    assert f1 == pytest.approx(f1_beam, rel=1e-3)
    assert structure.third_vertical_mode_Hz == pytest.approx(9 * f1_beam, rel=1e-3)


def test_deck_acceleration_matches_the_modes_up_to_f3(forces_run):
    sc, ds = forces_run
    speed = sc.train.speed_m_per_s
    modal = _modal_midspan_acceleration(speed, ds.time.values)
    fe_peak = float(ds.max_midspan_vertical_acceleration)
    # issue 14 asks for 3 % (found −1.3 %). The loads cross girder nodes 0.25 m apart at
    # 222 Hz, above the filter's cutoff (184 Hz); at 100 km/h (111 Hz, inside the band) the
    # node-crossing artefact of the consistent nodal loads would dominate (docs/solver.md)
    assert fe_peak == pytest.approx(np.max(np.abs(modal)), rel=3e-2)
    assert "f3 = 137.7 Hz" in ds.attrs["deck_acceleration_filter"]


def test_dropping_f3_underreports_and_none_gives_the_raw_acceleration(forces_run):
    """Without mode 3 the modal peak is lower: the rule's f3 matters for this span."""
    sc, ds = forces_run
    t = ds.time.values
    speed = sc.train.speed_m_per_s
    only_first = np.max(np.abs(_modal_midspan_acceleration(speed, t, modes=(1,))))
    with_third = np.max(np.abs(_modal_midspan_acceleration(speed, t)))
    assert with_third > 1.02 * only_first  # 2.9 % at this speed
    raw = run_scenario(
        scenario_from_dict(
            {**sc.model_dump(mode="json", exclude_none=True),
             "run": {**sc.run.model_dump(), "deck_acceleration_filter": "none"}}
        )
    )  # fmt: skip
    assert raw.attrs["deck_acceleration_filter"] == "none (raw)"
    assert float(raw.max_midspan_vertical_acceleration) >= float(
        ds.max_midspan_vertical_acceleration
    )
