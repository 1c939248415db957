"""The result cache and the study log, without running the study's cases.

A cached case file must be a schema-valid result that carries its own case hash; the files
here are one tiny moving-force result stamped with each case's hash.
"""

from __future__ import annotations

import pytest

from railbridge.study import plan_study, read_log, run_cases, spd_spec
from railbridge.study.execute import _append_line, case_path


def test_cases_with_a_result_file_are_not_submitted(tmp_path, stamp):
    plan = plan_study(spd_spec(cases=(3, 7), rates=(0.0, 0.4)))
    assert len(plan.unique_hashes) == 3
    for digest in plan.unique_hashes:
        stamp(case_path(tmp_path / "cases", digest), digest)
    # a temporary file left by a killed writer is not a result
    (tmp_path / "cases" / f".{plan.unique_hashes[0]}.abc.nc").write_bytes(b"half")
    started = []
    outcome = run_cases(plan, tmp_path, use_dask=False, on_start=lambda *a: started.append(a))
    assert started == [(3, 3)]
    assert outcome.with_status("computed") == () and outcome.failed == {}
    assert set(outcome.with_status("cached")) == set(plan.unique_hashes)
    assert [e["status"] for e in read_log(tmp_path)] == ["cached"] * 3


def test_log_survives_a_half_written_line(tmp_path):
    log = tmp_path / "study_log.jsonl"
    log.write_text('{"status": "computed"}\n{"hash": "x", "sta')  # killed mid-line
    _append_line(log, '{"status": "failed"}')
    assert [e["status"] for e in read_log(tmp_path)] == ["computed", "failed"]


def test_studies_sharing_a_case_folder_reuse_each_others_cases(tmp_path, stamp):
    from railbridge.study import mpd_spec

    shared = tmp_path / "shared-cases"
    spd = plan_study(spd_spec(cases=(2, 3), rates=(0.0, 0.4)))
    mpd = plan_study(mpd_spec(cases=(2, 3), rates=(0.0, 0.4)))
    # intact, #2 alone and #3 alone are the same scenarios in both studies
    common = set(spd.unique_hashes) & set(mpd.unique_hashes)
    assert len(common) == 3 and len(mpd.unique_hashes) == 4
    shared.mkdir()
    for digest in mpd.unique_hashes:
        stamp(case_path(shared, digest), digest)
    started = []
    outcome = run_cases(
        mpd,
        tmp_path / "mpd",
        use_dask=False,
        cases_dir=shared,
        on_start=lambda *a: started.append(a),
    )
    assert started == [(4, 4)]
    assert set(outcome.with_status("cached")) == set(mpd.unique_hashes)
    assert not (tmp_path / "mpd" / "cases").exists()  # nothing written outside the shared folder
    assert len(read_log(tmp_path / "mpd")) == 4


@pytest.mark.parametrize("fault", ["truncated", "another case's file", "not NetCDF"])
def test_a_bad_cached_case_is_moved_aside_and_recomputed(tmp_path, stamp, fault, monkeypatch):
    """Issue 12 item 2: a cached file is checked (opens, schema, own hash), not trusted."""
    plan = plan_study(spd_spec(cases=(3,), rates=(0.0,)))
    (digest,) = plan.unique_hashes
    path = case_path(tmp_path / "cases", digest)
    if fault == "truncated":
        stamp(path, digest)
        path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    elif fault == "another case's file":
        stamp(path, "0" * 64)
    else:
        path.parent.mkdir(parents=True)
        path.write_bytes(b"trusted")
    bad_before = path.read_bytes()
    seen = []
    computed = []

    def fake_compute(plan_, todo, rec):  # stands in for the solver: record what would run
        computed.extend(todo)
        return []  # no case held by another process

    monkeypatch.setattr("railbridge.study.execute._run_serial", fake_compute)
    run_cases(plan, tmp_path, use_dask=False, on_invalid=lambda d, r: seen.append((d, r)))
    assert computed == [digest]
    assert len(seen) == 1 and seen[0][0] == digest and ".nc.bad" in seen[0][1]
    assert not path.exists() and path.with_name(path.name + ".bad").read_bytes() == bad_before
    assert [e["status"] for e in read_log(tmp_path)] == ["invalid"]
