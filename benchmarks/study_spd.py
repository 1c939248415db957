"""Benchmark: the single-point damage study (seed §5.2) on local Dask workers.

By default: the full default study (cases #1-#8 x rates 0-0.8: 40 cases, 33 unique runs of
the default 8-car scenario) on 2 workers, in a fresh temporary folder so nothing is cached.
Prints wall time, per-run time, load average and, with ``--compare``, the speed-up from 1
to 2 workers (the study is run once per worker count, each time from scratch).

    python benchmarks/study_spd.py                         # full study, ~50 min here
    python benchmarks/study_spd.py --workers 1 --out-dir studies/spd   # and keep it
    python benchmarks/study_spd.py --cars 1 --cases 1,3 --rates 0,0.4,0.8 --compare
    python benchmarks/study_spd.py --cars 1 --set track.model=none --compare

Note the machine load when you report the figures.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
import tomllib

from railbridge.study import plan_study, read_log, run_study, spd_spec


def _settings(items: list[str]) -> dict:
    out = {}
    for item in items:
        key, _, text = item.partition("=")
        try:
            out[key] = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            out[key] = text
    return out


def _timed(plan, out, workers: int, use_dask: bool) -> tuple[float, list[float]]:
    t0 = time.perf_counter()
    report = run_study(plan, out, workers=workers, use_dask=use_dask)
    wall = time.perf_counter() - t0
    if report.outcome.failed:
        raise SystemExit(f"failed cases: {report.outcome.failed}")
    per_run = [e["wall_s"] for e in read_log(out) if e["status"] == "computed"]
    return wall, per_run


def _once(plan, workers: int, use_dask: bool, keep: str | None) -> tuple[float, list[float]]:
    if keep is not None:
        # Keep the study folder (its results are the study itself); it must start empty so
        # that nothing is cached and the time is that of a full computation.
        if os.path.exists(keep) and os.listdir(keep):
            raise SystemExit(f"--out-dir {keep} is not empty: the timing would use its cache")
        return _timed(plan, keep, workers, use_dask)
    with tempfile.TemporaryDirectory(prefix="study-bench-") as out:
        return _timed(plan, out, workers, use_dask)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", default="1,2,3,4,5,6,7,8")
    parser.add_argument("--rates", default="0,0.2,0.4,0.6,0.8")
    parser.add_argument("--cars", type=int, default=None, help="train.n_cars override")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--compare", action="store_true", help="also run on 1 worker")
    parser.add_argument("--serial", action="store_true", help="also run without Dask")
    parser.add_argument(
        "--out-dir", default=None, help="keep the first variant's study folder here (must be empty)"
    )
    args = parser.parse_args()
    overrides = _settings(args.set)
    if args.cars is not None:
        overrides["train.n_cars"] = args.cars
    spec = spd_spec(
        cases=tuple(int(c) for c in args.cases.split(",")),
        rates=tuple(float(r) for r in args.rates.split(",")),
        base_overrides=overrides,
    )
    plan = plan_study(spec)
    n_runs = len(plan.unique_hashes)
    print(f"cores: {os.cpu_count()}, load average before: {os.getloadavg()}")
    print(f"overrides: {overrides or 'none (default scenario)'}")
    print(f"{len(plan.cases)} cases, {n_runs} unique runs")
    variants = [("dask", args.workers)]
    if args.compare and args.workers != 1:
        variants.append(("dask", 1))
    if args.serial:
        variants.append(("serial", 1))
    walls = {}
    for i, (kind, workers) in enumerate(variants):
        keep = args.out_dir if i == 0 else None
        wall, per_run = _once(plan, workers, use_dask=kind == "dask", keep=keep)
        walls[(kind, workers)] = wall
        print(
            f"{kind} {workers} worker(s): wall {wall:.1f} s, {wall / n_runs:.2f} s per run "
            f"(per-run compute mean {statistics.mean(per_run):.2f} s, "
            f"min {min(per_run):.2f}, max {max(per_run):.2f}); "
            f"load average now {os.getloadavg()[0]:.2f}"
        )
    if args.workers != 1 and ("dask", 1) in walls and ("dask", args.workers) in walls:
        speedup = walls[("dask", 1)] / walls[("dask", args.workers)]
        print(f"speed-up 1 -> {args.workers} workers: {speedup:.2f}x")


if __name__ == "__main__":
    main()
