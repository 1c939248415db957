"""Running a study's cases: result cache, serial or Dask execution, failures kept apart.

Layout of a study folder ``OUT``::

    OUT/cases/<hash>.nc           one finished case (written atomically, checked on re-run)
    OUT/cases/<hash>.nc.bad       a cached file that failed its check, moved aside
    OUT/cases/<hash>.failed.txt   one failed case: its one-line error (retried on re-run)
    OUT/study_log.jsonl           one JSON line per case event (cached / invalid / computed /
                                  failed)

Only cases without a valid ``<hash>.nc`` are submitted, so a study that was stopped or
crashed recomputes only what is missing, and a finished study re-run does nothing but
combine. A cached file is valid when it opens, conforms to the result schema and carries its
own hash in ``study_case_hash`` (:func:`check_cached_case`); a truncated file, or another
case's file under this name, is moved aside and recomputed.

Workers compute and *return* the result; the client writes it. So a remote Dask cluster
needs no file system shared with the client, and a case is on disk as soon as it is done.
"""

from __future__ import annotations

import contextlib
import json
import os
import socket
import time
import tomllib
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import xarray as xr

from railbridge import __version__
from railbridge.cluster import dask_client
from railbridge.errors import InputError
from railbridge.fingerprint import code_fingerprint
from railbridge.outputs import atomic_path, prepare_out_dir
from railbridge.params import scenario_from_dict
from railbridge.results import check_schema, write_result
from railbridge.solver.run import run_scenario
from railbridge.study.lock import claim, claim_path, holder, release
from railbridge.study.plan import StudyPlan

__all__ = [
    "CaseOutcome",
    "CaseRun",
    "StudyOutcome",
    "case_path",
    "cases_folder",
    "check_cached_case",
    "compute_case",
    "failed_path",
    "read_log",
    "run_cases",
]

Status = Literal["cached", "invalid", "computed", "failed"]


@dataclass(frozen=True)
class CaseOutcome:
    """What happened to one unique case (hash) in this invocation."""

    hash: str
    status: Status
    wall_s: float = 0.0
    error: str | None = None
    worker: str = ""


@dataclass(frozen=True)
class StudyOutcome:
    """Per-hash outcomes of one invocation, plus the study folder."""

    out_dir: Path
    outcomes: dict[str, CaseOutcome] = field(default_factory=dict)

    def with_status(self, status: Status) -> tuple[str, ...]:
        """Hashes with ``status``."""
        return tuple(h for h, o in self.outcomes.items() if o.status == status)

    @property
    def failed(self) -> dict[str, str]:
        """Hash -> one-line error of every failed case."""
        return {h: o.error or "" for h, o in self.outcomes.items() if o.status == "failed"}


def cases_folder(out_dir: str | Path, cases_dir: str | Path | None = None) -> Path:
    """Folder of the per-case result files: ``cases_dir``, or ``out_dir/cases`` by default.

    Several studies may share one folder: a case (hash) common to them then runs once.
    """
    return Path(cases_dir) if cases_dir is not None else Path(out_dir) / "cases"


def case_path(cases_dir: str | Path, digest: str) -> Path:
    """Result file of the case with hash ``digest`` in the case folder ``cases_dir``."""
    return Path(cases_dir) / f"{digest}.nc"


def failed_path(cases_dir: str | Path, digest: str) -> Path:
    """Error file of a failed case in the case folder ``cases_dir``."""
    return Path(cases_dir) / f"{digest}.failed.txt"


def check_cached_case(path: str | Path, digest: str) -> str | None:
    """Why the cached result file ``path`` cannot stand for case ``digest``; None if it can.

    It must open as NetCDF, conform to the result schema
    (:func:`railbridge.results.check_schema`) and carry ``study_case_hash = digest``.
    """

    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            stored = ds.attrs.get("study_case_hash")
            if stored != digest:
                return f"its study_case_hash is {stored!r}, not this case's"
            check_schema(ds)
    except Exception as exc:  # any failure to read means: not a usable result
        return f"unreadable ({_one_line(exc)})"
    return None


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or "(no message)"
    return f"{type(exc).__name__}: {text}"


@dataclass(frozen=True)
class CaseRun:
    """What a worker sends back: the result or a one-line error, wall time, where it ran."""

    ok: bool
    payload: xr.Dataset | str
    wall_s: float
    worker: str


def compute_case(scenario_toml: str, client_version: str, client_code: str) -> CaseRun:
    """Run one case (the Dask task) and return its result or its one-line error.

    Any exception is returned as text rather than raised: one failing case must be
    reported without losing the others, and a text error pickles safely back to the
    client whatever exception type the worker met.
    """
    t0 = time.perf_counter()
    worker = f"{socket.gethostname()}:{os.getpid()}"
    if __version__ != client_version:
        msg = f"worker has railbridge {__version__}, the study needs {client_version}"
        return CaseRun(False, msg, 0.0, worker)
    if code_fingerprint() != client_code:
        msg = "worker's railbridge source differs from the client's (code fingerprint)"
        return CaseRun(False, msg, 0.0, worker)
    try:
        scenario = scenario_from_dict(tomllib.loads(scenario_toml), source="case")
        ds = run_scenario(scenario)
    except Exception as exc:  # reported per case by design (issue 6)
        return CaseRun(False, _one_line(exc), time.perf_counter() - t0, worker)
    return CaseRun(True, ds, time.perf_counter() - t0, worker)


def _append_line(path: Path, line: str) -> None:
    """Append one line; first end a line that a killed writer left unfinished."""
    with path.open("a+b") as fh:
        if fh.seek(0, os.SEEK_END) > 0:
            fh.seek(-1, os.SEEK_END)
            if fh.read(1) != b"\n":
                fh.write(b"\n")
        fh.write(line.encode("utf-8") + b"\n")


class _Recorder:
    """Writes each finished case at once and appends to the study log."""

    def __init__(
        self, plan: StudyPlan, out_dir: Path, cases_dir: Path, on_done: Callable[[str], None]
    ):
        self.plan = plan
        self.cases_dir = cases_dir
        self.on_done = on_done
        self.outcomes: dict[str, CaseOutcome] = {}
        self.log = out_dir / "study_log.jsonl"

    def _append_log(self, outcome: CaseOutcome) -> None:
        entry = {
            "time": time.strftime("%Y-%m-%dT%H:%M:%S"),
            "hash": outcome.hash,
            "case": self.plan.case_for(outcome.hash).label,
            "status": outcome.status,
            "wall_s": round(outcome.wall_s, 3),
            "worker": outcome.worker,
            "error": outcome.error,
        }
        _append_line(self.log, json.dumps(entry))

    def cached(self, digest: str) -> None:
        self.outcomes[digest] = CaseOutcome(digest, "cached")
        self._append_log(self.outcomes[digest])

    def failed_elsewhere(self, digest: str, error: str) -> None:
        """A case another process claimed and failed (its ``<hash>.failed`` text)."""
        self.outcomes[digest] = CaseOutcome(digest, "failed", error=error)
        self._append_log(self.outcomes[digest])
        self.on_done(digest)

    def invalid(self, digest: str, reason: str) -> None:
        """Log a cached file that failed its check (it was moved aside; it is recomputed)."""
        self._append_log(CaseOutcome(digest, "invalid", error=reason))

    def finished(self, digest: str, run: CaseRun) -> None:
        ok, payload = run.ok, run.payload
        if ok:
            assert isinstance(payload, xr.Dataset)
            payload.attrs["study_case_hash"] = digest
            try:
                write_result(payload, case_path(self.cases_dir, digest))
            except (OSError, ValueError) as exc:
                ok, payload = False, f"cannot write result: {_one_line(exc)}"
        if ok:
            failed_path(self.cases_dir, digest).unlink(missing_ok=True)
            outcome = CaseOutcome(digest, "computed", run.wall_s, worker=run.worker)
        else:
            with atomic_path(failed_path(self.cases_dir, digest)) as tmp:
                tmp.write_text(f"{payload}\n", encoding="utf-8")
            outcome = CaseOutcome(digest, "failed", run.wall_s, str(payload), run.worker)
        self.outcomes[digest] = outcome
        self._append_log(outcome)
        release(self.cases_dir, digest)
        self.on_done(digest)


def _run_serial(plan: StudyPlan, todo: Iterable[str], rec: _Recorder) -> list[str]:
    """Compute the cases one by one, each claimed just before (so that two serial studies
    share the work); return those another process holds."""
    held = []
    for digest in todo:
        state = _claim(rec, digest)
        if state != "mine":
            if state == "held":
                held.append(digest)
            continue
        rec.finished(
            digest,
            compute_case(plan.case_for(digest).scenario_toml, __version__, code_fingerprint()),
        )
    return held


def _claim(rec: _Recorder, digest: str) -> str:
    """Claim a case to compute: "mine"; "held" when another process holds it; "done" when
    another process has written its result since the study was planned (then read here)."""
    if not claim(rec.cases_dir, digest):
        return "held"
    path = case_path(rec.cases_dir, digest)
    if path.exists() and check_cached_case(path, digest) is None:
        release(rec.cases_dir, digest)
        rec.cached(digest)
        rec.on_done(digest)
        return "done"
    return "mine"


def _await_held(plan: StudyPlan, held: list[str], rec: _Recorder, poll_s: float) -> None:
    """Wait for the cases other processes hold: each is read when its result appears, or
    computed here when its claim goes stale without one (the owner died or failed it)."""
    waiting = list(held)
    while waiting:
        for digest in list(waiting):
            path = case_path(rec.cases_dir, digest)
            if path.exists() and check_cached_case(path, digest) is None:
                rec.cached(digest)
                rec.on_done(digest)
                waiting.remove(digest)
            elif _claim_held(rec, digest):
                continue  # its owner is still at it
            elif (
                failed_path(rec.cases_dir, digest).exists()
                and not claim_path(rec.cases_dir, digest).exists()
            ):  # the owner finished it with a failure: that is its outcome
                waiting.remove(digest)
                text = failed_path(rec.cases_dir, digest).read_text("utf-8").strip()
                rec.failed_elsewhere(digest, text)
            else:  # the owner died or gave it up: computed here (or held by yet another)
                waiting.remove(digest)
                waiting += _run_serial(plan, [digest], rec)
        if waiting:
            time.sleep(poll_s)


def _claim_held(rec: _Recorder, digest: str) -> bool:
    """Whether a live process other than this one holds the case's claim."""
    return holder(claim_path(rec.cases_dir, digest)) is not None


def _run_dask(
    plan: StudyPlan,
    todo: list[str],
    rec: _Recorder,
    *,
    workers: int,
    scheduler: str | None,
) -> None:
    from distributed import as_completed

    with dask_client(workers, scheduler) as client:
        futures = {
            client.submit(
                compute_case,
                plan.case_for(digest).scenario_toml,
                __version__,
                code_fingerprint(),
                key=f"railbridge-case-{digest}",
                pure=False,
            ): digest
            for digest in todo
        }
        for future in as_completed(futures):
            # Drop the client's reference once the case is written: otherwise every finished
            # result (≈ 20 MB for the default run) stays in worker memory until the study
            # ends, and a long study on a cluster fills its workers' memory.
            digest = futures.pop(future)
            try:
                run = future.result()
            except Exception as exc:  # a lost worker fails one case, not all
                run = CaseRun(False, _one_line(exc), 0.0, "")
            future.release()
            rec.finished(digest, run)
            del run


def run_cases(
    plan: StudyPlan,
    out_dir: str | Path,
    *,
    workers: int = 2,
    scheduler: str | None = None,
    use_dask: bool = True,
    on_start: Callable[[int, int], None] | None = None,
    on_done: Callable[[str], None] | None = None,
    cases_dir: str | Path | None = None,
    on_invalid: Callable[[str, str], None] | None = None,
    poll_s: float = 1.0,
) -> StudyOutcome:
    """Compute every case of ``plan`` that has no result file in the case folder yet.

    Parameters
    ----------
    workers
        Local Dask workers (one process, one thread each); ignored with ``scheduler``.
    scheduler
        Address of an existing Dask scheduler (``tcp://host:8786``) to use instead.
    use_dask
        ``False``: run the cases one after another in this process (debugging, baseline).
    on_start
        Called once with (number of unique cases, number already cached).
    on_done
        Called with the hash of each case as it finishes (computed or failed).
    cases_dir
        Folder of the per-case result files (default ``out_dir/cases``), see
        :func:`cases_folder`.
    on_invalid
        Called with (hash, reason) for each cached file that failed
        :func:`check_cached_case`; the file is moved to ``<hash>.nc.bad`` and recomputed.
    poll_s
        How often to look for the results of cases another process has claimed
        (:mod:`railbridge.study.lock`); they are read when they appear, or computed here
        when their claim goes stale.
    """
    out_dir = Path(out_dir)
    folder = cases_folder(out_dir, cases_dir)
    created = [p for p in dict.fromkeys((out_dir, folder)) if not p.exists()]
    for path in (out_dir, folder):
        prepare_out_dir(path)
    rec = _Recorder(plan, out_dir, folder, on_done or (lambda _digest: None))
    todo = []
    for digest in plan.unique_hashes:
        path = case_path(folder, digest)
        reason = check_cached_case(path, digest) if path.exists() else "missing"
        if reason is None:
            rec.cached(digest)
            continue
        if reason != "missing":
            bad = path.with_name(path.name + ".bad")
            os.replace(path, bad)
            rec.invalid(digest, reason)
            if on_invalid is not None:
                on_invalid(digest, f"{reason}; moved to {bad}")
        todo.append(digest)
    if on_start is not None:
        on_start(len(plan.unique_hashes), len(plan.unique_hashes) - len(todo))
    try:
        held = []
        if todo and use_dask:
            states = {d: _claim(rec, d) for d in todo}
            mine = [d for d, state in states.items() if state == "mine"]
            held = [d for d, state in states.items() if state == "held"]
            try:
                if mine:
                    _run_dask(plan, mine, rec, workers=workers, scheduler=scheduler)
            except InputError:  # e.g. an unreachable scheduler: leave no empty folders
                for digest in mine:
                    release(folder, digest)
                for path in reversed(created):
                    with contextlib.suppress(OSError):
                        path.rmdir()  # only if still empty
                raise
        elif todo:
            held = _run_serial(plan, todo, rec)
        _await_held(plan, held, rec, poll_s)
    finally:  # an interrupt or a failure leaves no claim of this process behind
        for digest in todo:
            release(folder, digest)
    return StudyOutcome(out_dir=out_dir, outcomes=rec.outcomes)


def read_log(out_dir: str | Path) -> list[dict]:
    """The study log's entries (oldest first); empty if there is none.

    The log is informational: the result files are the truth. A study killed between writing
    a result and logging it leaves no (or half a) log line for that case.
    """
    path = Path(out_dir) / "study_log.jsonl"
    if not path.exists():
        return []
    entries = []
    for line in path.read_text("utf-8", errors="replace").splitlines():
        try:
            entries.append(json.loads(line))
        except json.JSONDecodeError:
            continue  # half a line from a study that was killed while logging
    return entries
