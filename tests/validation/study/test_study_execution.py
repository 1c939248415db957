"""Study execution: Dask equals single runs, resumption after a kill, a failing case.

Cheap scenarios only (a one-car train on the bare girder, no irregularity): the default
scenario takes minutes per run.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner
from distributed import LocalCluster

from railbridge.cli import main
from railbridge.cluster import WORKER_ENV
from railbridge.results import read_result
from railbridge.study import plan_study, read_log, run_study, spec_from_dict
from railbridge.study.execute import case_path, failed_path

# A full 35-DOF car on the bare girder: ~6-9 s a run here.
FULL_CHEAP = {
    "train.n_cars": 1,
    "track.model": "none",
    "irregularity.spectrum": "none",
    "run.lead_in_length_m": 2.0,
    "run.run_out_time_s": 0.0,
}
# Moving axle loads: no explicit subsystem, so a coarse step is allowed; ~0.5-3 s a run.
FORCES_CHEAP = {
    **FULL_CHEAP,
    "train.model": "moving_force",
    "run.time_step_s": 2e-4,
    "run.output_interval_s": 1e-3,
}


def _spec(overrides, parameters, mode="grid"):
    return spec_from_dict(
        {
            "schema_version": 1,
            "name": "t",
            "base_overrides": overrides,
            "mode": mode,
            "parameters": parameters,
        }
    )


def _single_runs_in_fresh_process(tmp_path: Path, cases) -> list[Path]:
    """`run_scenario` + `write_result` in a new interpreter with the workers' BLAS threads.

    Bitwise equality needs the same floating-point path: a multi-threaded BLAS sums in
    another order (differences ~1e-8 relative), so the reference runs use one thread, as
    the Dask workers do.
    """
    paths = []
    for i, case in enumerate(cases):
        (tmp_path / f"single{i}.toml").write_text(case.scenario_toml)
        paths.append(tmp_path / f"single{i}.nc")
    script = textwrap.dedent(
        f"""
        from railbridge.params import load_scenario
        from railbridge.results import write_result
        from railbridge.solver.run import run_scenario
        for i in range({len(cases)}):
            sc = load_scenario(r"{tmp_path}/single%d.toml" % i)
            write_result(run_scenario(sc), r"{tmp_path}/single%d.nc" % i)
        """
    )
    env = {**os.environ, **WORKER_ENV}
    subprocess.run([sys.executable, "-c", script], env=env, check=True, timeout=300)
    return paths


@pytest.mark.slow
def test_two_case_study_on_two_dask_workers_equals_the_single_runs(tmp_path):
    # the mechanism (cases on Dask workers, combined bit for bit) is the train model's
    # business nowhere: moving axle loads keep it a few seconds a run
    spec = _spec(FORCES_CHEAP, {"damage.case": [3], "damage.rate": [0.0, 0.6]})
    plan = plan_study(spec)
    assert len(plan.unique_hashes) == 2
    report = run_study(plan, tmp_path / "study", workers=2)
    assert set(report.outcome.with_status("computed")) == set(plan.unique_hashes)
    workers = {e["worker"] for e in read_log(tmp_path / "study")}
    assert all(not w.endswith(f":{os.getpid()}") for w in workers)  # ran in the workers

    combined = read_result(tmp_path / "study" / "study.nc")
    singles = [read_result(p) for p in _single_runs_in_fresh_process(tmp_path, plan.cases)]
    np.testing.assert_array_equal(combined.damage_rate.values, [0.0, 0.6])
    assert list(combined.case_hash.values) == [c.hash for c in plan.cases]
    scalars = [n for n, v in singles[0].data_vars.items() if v.ndim == 0]
    assert "max_derailment_factor" in scalars and len(scalars) >= 8
    for k, single in enumerate(singles):
        for name in scalars:  # exact (NaN for what moving loads do not produce): copied
            np.testing.assert_array_equal(combined[name].values[k], single[name].values, name)
        for name in spec.histories:
            np.testing.assert_array_equal(combined[name].values[k], single[name].values)
        np.testing.assert_array_equal(combined.time.values, single.time.values)
    # the damage is seen: 60 % vertical damage of the fixed bearing deepens the deflection
    assert (
        combined.max_midspan_vertical_displacement.values[1]
        > (combined.max_midspan_vertical_displacement.values[0])
    )


def _sweep_file(tmp_path: Path, overrides: dict, parameters: dict) -> Path:
    lines = ["schema_version = 1", "mode = 'grid'", "[base_overrides]"]
    lines += [f"'{k}' = {json.dumps(v)}" for k, v in overrides.items()]
    lines += ["[parameters]"] + [f"'{k}' = {json.dumps(v)}" for k, v in parameters.items()]
    path = tmp_path / "sweep.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.slow
def test_killed_study_recomputes_only_the_missing_cases(tmp_path):
    parameters = {"damage.case3.rate": [0.0, 0.2, 0.4, 0.6, 0.8]}
    sweep = _sweep_file(tmp_path, FORCES_CHEAP, parameters)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "railbridge.cli",
            "study",
            str(sweep),
            "-o",
            str(out),
            "--no-dask",
            "-q",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 120
    try:
        while not list((out / "cases").glob("[0-9a-f]*.nc")) and time.monotonic() < deadline:
            time.sleep(0.02)
    finally:
        proc.send_signal(signal.SIGKILL)  # no chance to clean up, as in a crash
        proc.wait()
    # only <hash>.nc counts; a temporary file the kill left half-written must be ignored
    done_before = {p.name.removesuffix(".nc") for p in (out / "cases").glob("[0-9a-f]*.nc")}
    plan = plan_study(
        spec_from_dict(
            {
                "schema_version": 1,
                "name": "sweep",
                "base_overrides": FORCES_CHEAP,
                "mode": "grid",
                "parameters": parameters,
            }
        )
    )
    everything = set(plan.unique_hashes)
    assert 1 <= len(done_before) < len(everything), "the kill came too late to test resumption"
    assert not (out / "study.nc").exists()

    report = run_study(plan, out, use_dask=False)
    assert set(report.outcome.with_status("cached")) == done_before
    assert set(report.outcome.with_status("computed")) == everything - done_before
    assert all(case_path(out / "cases", h).exists() for h in everything)
    assert list(report.combined.case_status.values) == ["ok"] * 5

    # a finished study re-run computes nothing
    t0 = time.perf_counter()
    again = run_study(plan, out, use_dask=False)
    assert again.outcome.with_status("computed") == ()
    assert len(again.outcome.with_status("cached")) == 5
    assert time.perf_counter() - t0 < 30
    # no case computed twice; the killed run may have died before logging its last case
    computed = [e["hash"] for e in read_log(out) if e["status"] == "computed"]
    assert len(computed) == len(set(computed))
    assert everything - done_before <= set(computed)


@pytest.mark.slow
def test_a_failing_case_is_listed_and_does_not_stop_the_others(tmp_path):
    # the full car refuses a 2 ms step inside run_scenario (explicit wheel-rail limit)
    overrides = {k: v for k, v in FORCES_CHEAP.items() if k != "train.model"}
    overrides.update({"run.time_step_s": 2e-3, "run.output_interval_s": 2e-3})
    parameters = {
        "train.model": ["moving_force", "full", "moving_force"],
        "damage.case5.rate": [0.0, 0.0, 0.5],
    }
    spec = _spec(overrides, parameters, mode="zip")
    plan = plan_study(spec)
    bad = plan.cases[1].hash
    # on an "existing" cluster, as with --scheduler ADDRESS
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        report = run_study(plan, tmp_path / "out", scheduler=cluster.scheduler_address)
    assert set(report.outcome.failed) == {bad}
    assert (
        "InputError" in report.outcome.failed[bad] and "time_step_s" in report.outcome.failed[bad]
    )
    assert len(report.outcome.with_status("computed")) == 2
    assert "time_step_s" in failed_path(tmp_path / "out" / "cases", bad).read_text()
    combined = report.combined
    assert list(combined.case_status.values) == ["ok", "failed", "ok"]
    assert np.isnan(combined.max_midspan_vertical_displacement.values[1])
    assert np.all(np.isfinite(combined.max_midspan_vertical_displacement.values[[0, 2]]))
    assert "time_step_s" in str(combined.case_error.values[1])

    # the CLI lists it, exits 1, and a re-run retries only the failed case
    sweep = _sweep_file(tmp_path, overrides, parameters)
    text = sweep.read_text().replace("mode = 'grid'", "mode = 'zip'")
    sweep.write_text(text)
    result = CliRunner().invoke(
        main, ["study", str(sweep), "-o", str(tmp_path / "out"), "--no-dask", "-q"]
    )
    assert result.exit_code == 1
    assert "failed: train_model=full rate_case5=0" in result.stderr
    assert "2 cached, 0 computed, 1 failed" in result.stderr
    assert (tmp_path / "out" / "study.nc").exists()


@pytest.mark.slow
def test_two_studies_on_one_folder_compute_each_case_once(tmp_path):
    """Issue 25 item 12: two real processes on the same study folder; each case is claimed
    by one (railbridge.study.lock), the other reads its result. Both finish complete."""
    parameters = {"damage.case3.rate": [0.0, 0.2, 0.4, 0.6]}
    sweep = _sweep_file(tmp_path, FORCES_CHEAP, parameters)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "railbridge.cli", "study", str(sweep), "-o", str(out),
           "--no-dask", "-q"]  # fmt: skip
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]  # fmt: skip
    for proc in procs:
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err
    spec = {"schema_version": 1, "name": "sweep", "mode": "grid",
            "base_overrides": FORCES_CHEAP, "parameters": parameters}  # fmt: skip
    plan = plan_study(spec_from_dict(spec))
    computed = [e["hash"] for e in read_log(out) if e["status"] == "computed"]
    assert sorted(computed) == sorted(plan.unique_hashes)  # every case once, none twice
    assert not list((out / "cases").glob("*.lock"))  # every claim released
    assert list(read_result(out / "study.nc").case_status.values) == ["ok"] * 4


def test_a_meeting_sweep_keeps_each_trains_indicators(tmp_path):
    """Issue 28: a sweep over the second train's meeting point; study.nc keeps the per-train
    variables on (case, train), each equal to its case file's."""
    base = tmp_path / "meeting.toml"
    base.write_text(
        "schema_version = 1\n[second_track]\noffset_m = -2.5\n[[trains]]\ntrack = 2\n"
        'direction = "-x"\nmeet_at_m = 8.0\n'
    )
    spec = spec_from_dict(
        {
            "schema_version": 1,
            "name": "meet",
            "base": str(base),
            "base_overrides": {**FORCES_CHEAP, "run.time_step_s": 1e-3},
            "parameters": {"trains.1.meet_at_m": [8.0, 24.0]},
        },
        source=str(tmp_path / "sweep.toml"),
    )
    plan = plan_study(spec)
    run_study(plan, tmp_path / "out", use_dask=False)
    with xr.open_dataset(tmp_path / "out" / "study.nc") as ds:
        per_train = ds.train_leading_axle_start.load()
        deflection = ds.max_midspan_vertical_displacement.load()
    assert per_train.dims == ("case", "train")
    for k, case in enumerate(plan.cases):
        one = read_result(case_path(tmp_path / "out" / "cases", case.hash))
        np.testing.assert_array_equal(per_train[k].values, one.train_leading_axle_start.values)
        assert float(deflection[k]) == float(one.max_midspan_vertical_displacement)
    # the later meeting starts train 2 farther out
    assert per_train[1, 1] > per_train[0, 1]
