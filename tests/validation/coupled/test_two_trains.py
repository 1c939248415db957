"""Two tracks and two trains on one deck (issue 28): superposition, reduction, mirror
symmetry, the meeting point and the force balance of each train."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.errors import InputError
from railbridge.params import scenario_from_dict
from railbridge.solver.run import run_scenario
from railbridge.solver.setup import resolve

# Moving forces (a linear system) on the girders' track lines: two CRH380B cars' static
# axle loads, an unfiltered record at the integration step (no decimation, no band
# filter), so that every output is a linear function of the loads.
LINEAR = {
    "train": {"model": "moving_force", "n_cars": 2},
    "track": {"model": "none"},
    "irregularity": {"spectrum": "none"},
    "run": {
        "time_step_s": 2e-3,
        "output_interval_s": 2e-3,
        "deck_acceleration_filter": "none",
        "run_out_time_s": 0.2,
    },
    "second_track": {"offset_m": -2.5},
}
BRIDGE = (
    "bridge_midspan_vertical_displacement",
    "bridge_midspan_lateral_displacement",
    "bridge_midspan_vertical_acceleration",
    "bridge_midspan_lateral_acceleration",
    "bearing_force",
)


def _case(n_spans: int, train: dict | None = None, trains: list | None = None) -> dict:
    data = {**LINEAR, "bridge": {"n_spans": n_spans}}
    data["train"] = {**LINEAR["train"], **(train or {})}
    if trains:
        data["trains"] = trains
    return data


def _assert_close(a, b, name: str, peak: float | None = None, share: float = 1e-9):
    """Equal to round-off: ``share`` of ``peak`` (default: the record's own peak)."""
    peak = float(np.max(np.abs(b))) if peak is None else peak
    np.testing.assert_allclose(a, b, rtol=0, atol=share * peak, err_msg=name)


#: Round-off of the superposed records, as a share of the largest response of their kind:
#: the factored solve's error follows the largest displacement (the vertical) and
#: accumulates over ≈ 1,400 Newmark steps; measured 1.3e-10 (displacements), 8e-9
#: (accelerations, 4/Δt² times the displacements' differences), 4.5e-10 (bearing forces).
_SUPERPOSITION_SHARE = {"displacement": 1e-8, "acceleration": 1e-7, "bearing_force": 1e-8}


@pytest.mark.parametrize("n_spans", [1, 3])
@pytest.mark.parametrize("direction", ["-x", "+x"])
def test_two_trains_superpose(n_spans, direction):
    """Moving forces: the response to both trains is the sum of each alone (the same
    structure, the same time grid: both alone run as long as both together)."""
    both = run_scenario(
        scenario_from_dict(_case(n_spans, trains=[{"track": 2, "direction": direction}]))
    )
    first = run_scenario(scenario_from_dict(_case(n_spans)))
    second = run_scenario(
        scenario_from_dict(_case(n_spans, train={"track": 2, "direction": direction}))
    )
    assert both.time.size == first.time.size == second.time.size
    for name in BRIDGE:
        kind = next(k for k in _SUPERPOSITION_SHARE if k in name)
        ref = {  # the largest response of the kind: the vertical one
            "displacement": both.bridge_midspan_vertical_displacement,
            "acceleration": both.bridge_midspan_vertical_acceleration,
            "bearing_force": both.bearing_force,
        }[kind]
        _assert_close(
            both[name].values,
            first[name].values + second[name].values,
            name,
            peak=float(np.abs(ref).max()),
            share=_SUPERPOSITION_SHARE[kind],
        )


def test_an_empty_second_track_on_a_bare_girder_changes_nothing():
    """With wheels on the girder (no track model) the second track adds no structure: the
    double-track deck with one train is the single-track run, digit for digit."""
    single = {k: v for k, v in LINEAR.items() if k != "second_track"}
    a = run_scenario(scenario_from_dict(single))
    b = run_scenario(scenario_from_dict(LINEAR))
    for name in (*BRIDGE, "wheel_rail_vertical_force"):
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)


# Full 35-DOF cars on slab track (two tracks) and a second train far beyond the bridge: it
# reaches the FE rails only after train 1 has left them. Recorded at the integration step:
# the zero-phase anti-alias filter of a decimated record would reach back from its end.
FULL = {
    "train": {"n_cars": 1},
    "irregularity": {"spectrum": "none"},
    "run": {"run_out_time_s": 0.0, "output_interval_s": 5e-4},
    "second_track": {"offset_m": -2.5},
}


@pytest.fixture(scope="module")
def late_second_train():
    alone = run_scenario(scenario_from_dict(FULL))
    both = run_scenario(
        scenario_from_dict({**FULL, "trains": [{"track": 2, "direction": "-x", "start_m": 260.0}]})
    )
    return alone, both


def test_a_train_not_yet_on_the_bridge_changes_nothing_on_the_first(late_second_train):
    """Until train 2 reaches the FE rails its loads act on the reduced track only: train 1's
    contact forces and the bridge are those of train 1 alone (exactly: its rows are zero)."""
    alone, both = late_second_train
    n = alone.time.size
    assert both.time.size > n
    mine = both.wheel_train.values == 1
    np.testing.assert_array_equal(
        both.wheel_rail_vertical_force.values[mine, :n], alone.wheel_rail_vertical_force.values
    )
    np.testing.assert_array_equal(
        both.bridge_midspan_vertical_displacement.values[:, :n],
        alone.bridge_midspan_vertical_displacement.values,
    )


def test_each_train_carries_its_weight(late_second_train):
    """Force balance per train (no irregularity): the time mean of each train's wheel loads
    is its weight, as for one train (test_full_run.py), while both run over the bridge."""
    _, both = late_second_train
    for k in (1, 2):
        mine = both.wheel_train.values == k
        total = both.wheel_rail_vertical_force.values[mine].sum(axis=0)
        weight = float(both.static_wheel_load.values[mine].sum())
        # start/end transients of the explicit vehicle on the reduced track: 1e-3
        assert float(total.mean()) == pytest.approx(weight, rel=1e-3), k
    assert float(both.max_wheel_unloading_rate_by_train[1]) > 0.0  # train 2 did run


def test_mirror_symmetry_of_the_two_tracks():
    """A laterally symmetric deck (equal bearings per line, linear law): a moving-force
    train on the −e track is the mirror of the same train on the +e track: the same
    vertical response at the girder axis, lateral response of opposite sign.

    The bearing layout (fixed and x-sliding on track 1's side) restrains y at one side of
    each line, but a lateral spring acts on the rigid cross-section the same at +y and −y,
    so the deck is symmetric as a mechanism."""
    base = {**_case(1), "bearings": {"law": "linear"}}
    plus = run_scenario(scenario_from_dict(base))
    minus = run_scenario(scenario_from_dict({**base, "train": {**base["train"], "track": 2}}))
    v_p = plus.bridge_midspan_vertical_displacement.values
    v_m = minus.bridge_midspan_vertical_displacement.values
    _assert_close(v_m, v_p, "vertical")
    y_p = plus.bridge_midspan_lateral_displacement.values
    y_m = minus.bridge_midspan_lateral_displacement.values
    assert np.max(np.abs(y_p)) > 1e-3 * np.max(np.abs(v_p))  # torsion moves the axis sideways
    _assert_close(y_m, -y_p, "lateral")


@pytest.mark.parametrize(("meet", "speed"), [(16.3, 350.0), (2.0, 200.0), (30.0, 300.0)])
def test_fronts_meet_where_meet_at_m_says(meet, speed):
    """The two leading axles are at ``meet_at_m`` at the same time; every train starts clear
    of the FE rails (a slow second train makes both start earlier)."""
    sc = scenario_from_dict(
        {
            **FULL,
            "trains": [{"track": 2, "direction": "-x", "meet_at_m": meet, "speed_km_per_h": speed}],
        }
    )
    setup = resolve(sc)
    first, second = setup.passages
    t_meet = (meet - first.start_m) / first.speed_m_per_s
    # the output time nearest the meeting: within one output step of it
    dt_out = sc.run.output_interval_s
    t_out = round(t_meet / dt_out) * dt_out
    gap = abs(float(first.axle_x_m(t_out)[0]) - float(second.axle_x_m(t_out)[0]))
    assert gap <= (first.speed_m_per_s + second.speed_m_per_s) * dt_out / 2 + 1e-9
    assert float(first.leading_axle_m(t_meet)) == pytest.approx(meet, abs=1e-9)
    assert float(second.leading_axle_m(t_meet)) == pytest.approx(meet, abs=1e-9)
    lo = -sc.track.fe_approach_length_m
    hi = 32.6 + sc.track.fe_approach_length_m
    assert first.start_m <= lo + 1e-9 and second.start_m >= hi - 1e-9


@pytest.mark.parametrize(
    ("extra", "expect"),
    [
        ({"trains": [{"track": 3, "direction": "-x"}]}, "trains[1].track"),
        (
            {"trains": [{"track": 2, "direction": "-x"}], "second_track": None},
            "a [second_track] table adds track 2",
        ),
        ({"trains": [{"track": 2, "direction": "-x", "meet_at_m": 50.0}]}, "off the bridge"),
        ({"trains": [{"track": 1, "direction": "+x"}]}, "overlap at t = 0"),
        ({"trains": [{"track": 1, "direction": "-x"}]}, "run towards each other"),
        ({"trains": [{"track": 2, "direction": "-x", "start_m": 10.0}]}, "at t = 0"),
        ({"second_track": {"offset_m": 1.0}}, "second_track.offset_m"),
    ],
)
def test_bad_train_layouts_are_refused(extra, expect):
    data = {**FULL, **extra}
    data = {k: v for k, v in data.items() if v is not None}
    with pytest.raises(InputError, match=expect.replace("[", r"\[").replace("]", r"\]")):
        resolve(scenario_from_dict(data))


def test_every_trains_time_step_is_checked():
    """A faster second train must not move its loads more than one element a step."""
    from railbridge.solver.preflight import preflight

    data = _case(1)  # Δt = 2 ms: train 1 at 350 km/h moves 0.194 m a step on 0.25 m elements
    preflight(scenario_from_dict(data))
    data["trains"] = [{"track": 2, "direction": "-x", "speed_km_per_h": 500.0}]
    with pytest.raises(InputError, match="at 500 km/h"):
        preflight(scenario_from_dict(data))


def test_a_follower_that_would_drive_through_the_train_ahead_is_refused():
    """Same track, same way: a fast follower that catches up within the run is refused,
    though the two trains are apart at t = 0 and at the end (it has passed through)."""
    data = {
        **FULL,
        "train": {"n_cars": 1, "speed_km_per_h": 60.0},
        "trains": [{"track": 1, "direction": "+x", "speed_km_per_h": 350.0, "start_m": -300.0}],
    }
    with pytest.raises(InputError, match="catches up"):
        resolve(scenario_from_dict(data))


def test_defects_need_a_train_on_track_1():
    from railbridge.solver.preflight import preflight

    defect = {"kind": "dip", "wavelength_m": 1.0, "depth_m": 1e-3, "position_m": 10.0}
    data = {**FULL, "train": {"n_cars": 1, "track": 2}, "irregularity": {"defect": [defect]}}
    with pytest.raises(InputError, match="no train runs on it"):
        preflight(scenario_from_dict(data))


@pytest.mark.parametrize("command", ["assess", "identify"])
def test_assess_and_identify_refuse_several_trains(command, tmp_path):
    """They load track 1 with one train: a scenario with [[trains]] (or train 1 elsewhere)
    is refused in one line before anything is written."""
    from click.testing import CliRunner

    from railbridge.cli import main

    path = tmp_path / "s.toml"
    path.write_text(
        "schema_version = 1\n[second_track]\noffset_m = -2.5\n[[trains]]\ntrack = 2\n"
        'direction = "-x"\n'
    )
    args = {
        "assess": ["assess", str(path), "-o", str(tmp_path / "out"), "-q"],
        "identify": ["identify", "--design", "--scenario", str(path)],
    }[command]
    r = CliRunner().invoke(main, args)
    assert r.exit_code == 2 and "one train on track 1 towards +x" in r.output, r.output
    assert not (tmp_path / "out").exists()


def test_moving_the_meeting_point_keeps_each_tracks_sample():
    """Several trains: each track's random sample is anchored at train 1's own start, so a
    sweep over the meeting point compares the same track (the record is periodic)."""
    from railbridge.solver.run import _track_irregularity

    x = np.linspace(-20.0, 60.0, 801)
    samples = []
    for meet in (4.0, 16.3):
        data = {
            **FULL,
            "irregularity": {"spectrum": "chinese_ballastless"},
            "trains": [{"track": 2, "direction": "-x", "meet_at_m": meet}],
        }
        setup = resolve(scenario_from_dict(data))
        samples.append([_track_irregularity(setup, k).at(x)[0] for k in (1, 2)])
    assert resolve(scenario_from_dict(data)).passages[0].start_m == -20.0
    for k in (0, 1):
        np.testing.assert_array_equal(samples[0][k], samples[1][k])
    assert not np.allclose(samples[0][0], samples[0][1])  # the tracks' own samples
