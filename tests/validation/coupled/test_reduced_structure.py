"""The reduced structure (``[run] structure = "reduced"``: rails kept, the rest in
Craig–Bampton modes up to 500 Hz plus the bearing dampers' shapes) against the full one, the
reference (issue 27): every ``max_*`` summary within 0.5 % and the mid-span and bearing-force
histories within 1 % of their peaks, on the cases the issue names."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from railbridge.params import scenario_from_dict
from railbridge.solver.preflight import preflight
from railbridge.solver.run import _structure_model, run_scenario
from railbridge.structure.model import build_structure
from railbridge.structure.track_lines import track_geometry

TTB2D_CASE = (
    Path(__file__).resolve().parents[4] / "shared/reference/cases/ttb2d_default_smooth.toml"
)

CASES = {
    "one car, slab": {"train": {"n_cars": 1}},
    "ballasted one car, #3 at 80 %": {
        "train": {"n_cars": 1},
        "track": {"model": "ballasted"},
        "damage": [{"case": 3, "rate": 0.8, "span": 1}],
    },
    "three spans, one car": {
        "train": {"n_cars": 1},
        "bridge": {"n_spans": 3},
        "run": {"run_out_time_s": 0.1},
    },
    "TTB-2D's case": "ttb2d",
}
#: below these a value is round-off of a response nothing excites (a nanometre is 1e-6 of the
#: mid-span deflection, a millinewton 1e-8 of a wheel load)
ROUND_OFF = {"m": 1e-9, "m/s2": 1e-9, "N": 1e-3, "1": 1e-9}
HISTORIES = (
    "bridge_midspan_vertical_displacement",
    "bridge_midspan_vertical_acceleration",
    "bridge_midspan_lateral_acceleration",
    "bearing_force",
)


def _scenario(changes, structure):
    if changes == "ttb2d":
        data = tomllib.loads(TTB2D_CASE.read_text())
        data["run"]["time_step_s"] = 5e-4  # the default step; below the case's 0.904 ms limit
        data["run"]["structure"] = structure
        return scenario_from_dict(data)
    data = {
        key: (dict(value) if isinstance(value, dict) else value) for key, value in changes.items()
    }
    data.setdefault("run", {})["structure"] = structure
    return scenario_from_dict(data)


@pytest.mark.slow
@pytest.mark.parametrize("name", list(CASES))
def test_reduced_structure_gives_the_full_answers(name):
    full = run_scenario(_scenario(CASES[name], "full"))
    reduced = run_scenario(_scenario(CASES[name], "reduced"))
    assert reduced.attrs["structure_model"].startswith("Craig-Bampton")
    summaries = sorted(str(v) for v in full.data_vars if str(v).startswith("max_"))
    assert len(summaries) >= 8
    for key in summaries:
        want, got = float(full[key]), float(reduced[key])
        floor = ROUND_OFF[full[key].attrs.get("units", "1")]
        if abs(want) < floor:  # nothing excites it (TTB-2D's case has no lateral input)
            assert abs(got) < floor, key
            continue
        # the bar for the same answer; seen ≤ 6e-5 on the one-car case
        np.testing.assert_allclose(got, want, rtol=5e-3, err_msg=key)
    for key in HISTORIES:
        want, got = full[key].values, reduced[key].values
        peak = np.nanmax(np.abs(want))
        # within 1 % of the history's peak (the bar; seen ≤ 2.4e-4 of it)
        floor = ROUND_OFF[full[key].attrs.get("units", "1")]
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-2 * peak + floor, err_msg=key)


@pytest.mark.parametrize("n_spans", [1, 4])
def test_auto_reduces_any_bridge_one_part_per_span(n_spans):
    """``structure = "auto"`` (the default) reduces a bridge of any length, each span its
    own interior part (rails and piers kept: moving forces, cheap)."""
    sc = scenario_from_dict(
        {
            "bridge": {"n_spans": n_spans},
            "track": {"model": "none"},
            "irregularity": {"spectrum": "none"},
            "train": {"model": "moving_force", "vehicle": "hslm_a1"},
            "run": {"run_out_time_s": 0.0, "lead_in_length_m": 0.0},
        }
    )
    assert sc.run.structure == "auto"
    assert run_scenario(sc).attrs["structure_model"].startswith("Craig-Bampton")


@pytest.mark.slow
def test_a_viaducts_spans_are_reduced_apart():
    """On a slab-track viaduct the rails (all their DOFs) and the piers stay, so the spans
    share no interior DOF: one group and one dense block per span, of equal sizes for the
    inner spans."""
    sc = scenario_from_dict({"bridge": {"n_spans": 4}, "run": {"structure": "reduced"}})
    structure = build_structure(sc, preflight(sc).setup.bearings)
    geometry = track_geometry(structure, sc.track.rail)
    _, _, reduction = _structure_model(sc, structure, geometry)
    assert len(reduction.groups) == len(reduction.dense_blocks) == 4
    sizes = [g.size for g in reduction.groups]
    assert sizes[1] == sizes[2]
    blocks = [set(b.tolist()) for b in reduction.dense_blocks]
    assert all(not (a & b) for i, a in enumerate(blocks) for b in blocks[i + 1 :])
