"""Study specs: sweep-file format, override-path validation, damage semantics, case hashes."""

from __future__ import annotations

import pytest

from railbridge.errors import InputError
from railbridge.study import load_sweep, mpd_spec, plan_study, spd_spec, spec_from_dict
from railbridge.study.spec import check_path


def _sweep(tmp_path, text, name="sweep.toml"):
    path = tmp_path / name
    path.write_text("schema_version = 1\n" + text)
    return path


def test_default_spd_study_is_cases_1_to_8_by_paper_rates_with_one_intact_run():
    plan = plan_study(spd_spec())
    assert len(plan.cases) == 40
    # the intact case (rate 0) is one scenario, whatever damage case it belongs to
    intact = {c.hash for c in plan.cases if dict(c.values)["damage.rate"] == 0.0}
    assert len(intact) == 1
    assert len(plan.unique_hashes) == 8 * 4 + 1
    for case in plan.cases:
        values = dict(case.values)
        expected = (
            () if values["damage.rate"] == 0 else ((values["damage.case"], values["damage.rate"]),)
        )
        assert tuple((d.case, d.rate) for d in case.scenario.damage) == expected


def test_mpd_study_is_a_rate_grid_of_two_cases():
    plan = plan_study(mpd_spec(cases=(2, 3), rates=(0.0, 0.4)))
    got = [tuple((d.case, d.rate) for d in c.scenario.damage) for c in plan.cases]
    assert got == [(), ((3, 0.4),), ((2, 0.4),), ((2, 0.4), (3, 0.4))]
    assert [c.label for c in plan.cases][-1] == "rate_case2=0.4 rate_case3=0.4"


def test_quoted_and_bare_dotted_keys_mean_the_same(tmp_path):
    bare = load_sweep(
        _sweep(tmp_path, "mode='grid'\n[parameters]\ntrain.speed_km_per_h = [300, 350]\n")
    )
    quoted = load_sweep(
        _sweep(
            tmp_path, "mode='grid'\n[parameters]\n\"train.speed_km_per_h\" = [300, 350]\n", "q.toml"
        )
    )
    assert bare.axes() == quoted.axes() == ((("train.speed_km_per_h", (300, 350)),),)


def test_grid_zip_and_axis_forms(tmp_path):
    grid = {
        "schema_version": 1,
        "mode": "grid",
        "parameters": {"train.n_cars": [1, 2], "damage.case3.rate": [0.0, 0.2, 0.4]},
    }
    assert len(plan_study(spec_from_dict(grid)).cases) == 6
    zipped = {
        **grid,
        "mode": "zip",
        "parameters": {"train.n_cars": [1, 2], "damage.case3.rate": [0.0, 0.4]},
    }
    plan = plan_study(spec_from_dict(zipped))
    assert [(c.scenario.train.n_cars, len(c.scenario.damage)) for c in plan.cases] == [
        (1, 0),
        (2, 1),
    ]
    axes = {
        "schema_version": 1,
        "axis": [
            {"train.n_cars": [1, 2], "train.speed_km_per_h": [300.0, 350.0]},
            {"damage.case7.rate": [0.0, 0.6]},
        ],
    }
    plan = plan_study(spec_from_dict(axes))
    got = [
        (c.scenario.train.n_cars, c.scenario.train.speed_km_per_h, len(c.scenario.damage))
        for c in plan.cases
    ]
    assert got == [(1, 300.0, 0), (1, 300.0, 1), (2, 350.0, 0), (2, 350.0, 1)]


@pytest.mark.parametrize(
    ("key", "needles"),
    [
        (
            "train.sped_km_per_h",
            ["unknown key 'train.sped_km_per_h'", "allowed keys in [train]", "speed_km_per_h"],
        ),
        ("trian.n_cars", ["unknown key 'trian.n_cars'", "allowed keys in [top level]", "bridge"]),
        ("track.ballast.sleeper_mas_kg", ["[track.ballast]", "sleeper_mass_kg"]),
        ("train", ["'train' is a table", "n_cars"]),
        ("train.n_cars.x", ["'train.n_cars' is a value"]),
        ("damage.case9.rate", ["unknown damage key 'damage.case9.rate'", "damage.case<N>.rate"]),
        ("schema_version", ["unknown key 'schema_version'"]),
    ],
)
def test_unknown_path_is_one_line_naming_file_path_and_allowed_keys(tmp_path, key, needles):
    path = _sweep(tmp_path, f"mode = 'grid'\n[parameters]\n\"{key}\" = [1, 2]\n")
    with pytest.raises(InputError) as info:
        load_sweep(path)
    message = str(info.value)
    assert "\n" not in message and message.startswith(str(path))
    for needle in needles:
        assert needle in message


def test_unknown_path_in_base_overrides_is_caught_too(tmp_path):
    path = _sweep(
        tmp_path, "[base_overrides]\nrun.time_stp_s = 1e-4\n[[axis]]\n'train.n_cars' = [1]\n"
    )
    with pytest.raises(InputError, match=r"unknown key 'run.time_stp_s'.*time_step_s"):
        load_sweep(path)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        (
            "mode='grid'\n[parameters]\n'damage.rate' = [0.2]\n",
            "'damage.case' and 'damage.rate' go together",
        ),
        (
            "mode='grid'\n[parameters]\n'damage.case' = [9]\n'damage.rate' = [0.2]\n",
            "allowed: integers 1..8",
        ),
        ("mode='grid'\n[parameters]\n'damage.case2.rate' = [1.0]\n", "allowed: 0 <= rate < 1"),
        (
            "mode='zip'\n[parameters]\n'train.n_cars' = [1, 2]\n'damage.case2.rate' = [0.2]\n",
            "lists of lengths [1, 2]",
        ),
        ("[parameters]\n'train.n_cars' = [1]\n[[axis]]\n'train.n_cars' = [1]\n", "exactly one of"),
        (
            "mode='grid'\n[parameters]\n'train.n_cars' = [1]\n"
            "[base_overrides]\n'train.n_cars' = 2\n",
            "both in [base_overrides]",
        ),
        ("mode='grid'\nspeed = 3\n[parameters]\n'train.n_cars' = [1]\n", "unknown key 'speed'"),
        (
            "mode='grid'\nhistories = ['bridge_deflection']\n[parameters]\n'train.n_cars' = [1]\n",
            "unknown variable",
        ),
    ],
)
def test_inconsistent_study_is_refused_in_one_line(tmp_path, text, needle):
    with pytest.raises(InputError) as info:
        load_sweep(_sweep(tmp_path, text))
    assert needle in str(info.value) and "\n" not in str(info.value)


def test_bad_value_names_the_case_and_the_key(tmp_path):
    spec = load_sweep(_sweep(tmp_path, "mode='grid'\n[parameters]\n'train.n_cars' = [1, 0]\n"))
    with pytest.raises(InputError, match=r"\[case train.n_cars=0\]: train.n_cars = 0: allowed"):
        plan_study(spec, source="sweep.toml")


def test_study_damage_replaces_base_damage_and_base_is_relative_to_sweep(tmp_path):
    (tmp_path / "base.toml").write_text("schema_version = 1\n[[damage]]\ncase = 5\nrate = 0.3\n")
    touched = load_sweep(
        _sweep(
            tmp_path,
            "base='base.toml'\nmode='grid'\n[parameters]\n'damage.case3.rate' = [0.0, 0.4]\n",
        )
    )
    plan = plan_study(touched)
    assert [tuple((d.case, d.rate) for d in c.scenario.damage) for c in plan.cases] == [
        (),
        ((3, 0.4),),
    ]
    untouched = load_sweep(
        _sweep(
            tmp_path,
            "base='base.toml'\nmode='grid'\n[parameters]\n'train.n_cars' = [1]\n",
            "u.toml",
        )
    )
    assert [(d.case, d.rate) for d in plan_study(untouched).cases[0].scenario.damage] == [(5, 0.3)]


def test_hash_depends_on_package_version_and_code(monkeypatch):
    spec = spd_spec(cases=(3,), rates=(0.4,))
    before = plan_study(spec).cases[0].hash
    monkeypatch.setattr("railbridge.study.plan.__version__", "9.9.9")
    after_version = plan_study(spec).cases[0].hash
    monkeypatch.setattr("railbridge.study.plan.code_fingerprint", lambda: "edited")
    after_code = plan_study(spec).cases[0].hash
    assert len({before, after_version, after_code}) == 3


def test_code_fingerprint_ignores_the_study_layer():
    from railbridge.fingerprint import _NOT_COMPUTING, code_fingerprint

    assert "study" in _NOT_COMPUTING and len(code_fingerprint()) == 64


@pytest.mark.parametrize(
    ("edited", "changes"),
    [
        ("study/report.py", False),
        ("plot/results.py", False),
        ("cli.py", False),
        ("cli_options.py", False),
        ("solver/cli.py", False),  # a command module, wherever it is
        ("bearing/cli.py", False),
        ("assess/checks.py", False),  # no run imports the assessment
        ("assess/engine.py", False),
        ("modal/response.py", True),  # the modal layer is below the solver
        ("solver/run.py", True),
        ("params/default_scenario.toml", True),
    ],
)
def test_only_computing_files_change_the_fingerprint(tmp_path, edited, changes):
    import shutil
    from pathlib import Path

    import railbridge
    from railbridge.fingerprint import tree_fingerprint

    root = tmp_path / "railbridge"
    shutil.copytree(
        Path(railbridge.__file__).parent, root, ignore=shutil.ignore_patterns("__pycache__")
    )
    before = tree_fingerprint(root)
    with open(root / edited, "a", encoding="utf-8") as fh:
        fh.write("\n# edited\n")
    assert (tree_fingerprint(root) != before) is changes


def test_equal_scenarios_share_a_hash_however_they_are_reached():
    a = plan_study(mpd_spec(cases=(2, 3), rates=(0.0, 0.4))).cases[1]  # case 3 at 0.4 only
    b = plan_study(spd_spec(cases=(3,), rates=(0.4,))).cases[0]
    assert a.hash == b.hash


def test_check_path_accepts_every_damage_form_and_nested_optional_tables():
    for path in (
        "damage.case",
        "damage.rate",
        "damage.case8.rate",
        "damage.case1.span2.rate",
        "bearings.measured_loop.z.area_J",
        "track.ballast.sleeper_mass_kg",
    ):
        check_path(path)


def test_a_further_trains_keys_are_addressed_by_its_entry_number(tmp_path):
    """``trains.1.meet_at_m``: the first ``[[trains]]`` entry (issue 28's meeting sweep)."""
    check_path("trains.1.meet_at_m")
    check_path("trains.2.speed_km_per_h")
    check_path("second_track.offset_m")
    for bad, expect in [
        ("trains.meet_at_m", "addressed by number"),
        ("trains.1", "addressed by number"),
        ("trains.1.sped_km_per_h", "unknown key 'trains.1.sped_km_per_h'"),
    ]:
        with pytest.raises(InputError, match=expect):
            check_path(bad)
    base = tmp_path / "base.toml"
    base.write_text(
        "schema_version = 1\n[second_track]\noffset_m = -2.5\n[[trains]]\ntrack = 2\n"
        'direction = "-x"\nmeet_at_m = 10.0\n'
    )
    sweep = _sweep(
        tmp_path,
        'base = "base.toml"\nmode = "zip"\n[parameters]\n'
        '"trains.1.meet_at_m" = [4.0, 16.3]\n"trains.1.speed_km_per_h" = [250, 300]\n',
    )
    plan = plan_study(load_sweep(sweep))
    got = [
        (c.scenario.trains[0].meet_at_m, c.scenario.trains[0].speed_km_per_h) for c in plan.cases
    ]
    assert got == [(4.0, 250.0), (16.3, 300.0)]
    beyond = _sweep(
        tmp_path, 'base = "base.toml"\n[parameters]\n"trains.2.meet_at_m" = [4.0]\n', "b.toml"
    )
    with pytest.raises(InputError, match=r"has 1 \[\[trains\]\] entries"):
        plan_study(load_sweep(beyond))
