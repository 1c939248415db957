"""The result cache and the study log, without running the solver."""

from __future__ import annotations

from railbridge.study import plan_study, read_log, run_cases, spd_spec
from railbridge.study.execute import _append_line, case_path


def test_cases_with_a_result_file_are_not_submitted(tmp_path):
    plan = plan_study(spd_spec(cases=(3, 7), rates=(0.0, 0.4)))
    assert len(plan.unique_hashes) == 3
    for digest in plan.unique_hashes:
        case_path(tmp_path / "cases", digest).parent.mkdir(parents=True, exist_ok=True)
        case_path(tmp_path / "cases", digest).write_bytes(b"trusted")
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


def test_studies_sharing_a_case_folder_reuse_each_others_cases(tmp_path):
    from railbridge.study import mpd_spec

    shared = tmp_path / "shared-cases"
    spd = plan_study(spd_spec(cases=(2, 3), rates=(0.0, 0.4)))
    mpd = plan_study(mpd_spec(cases=(2, 3), rates=(0.0, 0.4)))
    # intact, #2 alone and #3 alone are the same scenarios in both studies
    common = set(spd.unique_hashes) & set(mpd.unique_hashes)
    assert len(common) == 3 and len(mpd.unique_hashes) == 4
    shared.mkdir()
    for digest in mpd.unique_hashes:
        case_path(shared, digest).write_bytes(b"trusted")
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
