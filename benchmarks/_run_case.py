"""Shared by the run benchmarks (one script per case): time one coupled run, print the figures.

Prints wall time, set-up before the first step, per-step cost and steps per second, the
structural DOF count, peak memory and every ``max_*`` summary. Each benchmark script names its
case (a scenario file or changes to the default); ``--time-step``, ``--structure full|reduced``
and ``--repeat N`` (N runs in one process, the first one pays numba's compilation if its
cache is cold) are common.
Note the machine load when you report the figures (printed, and ``uptime``).
"""

from __future__ import annotations

import argparse
import os
import resource
import time
import tomllib

from railbridge.params import load_scenario, scenario_from_dict, scenario_to_toml
from railbridge.solver.run import run_scenario


def case_scenario(
    path: str | None, changes: dict | None, time_step: float | None, structure: str | None = None
):
    """The scenario of ``path`` (None: the built-in default) with nested ``changes``, and
    the time step and structure model if given."""
    data = tomllib.loads(scenario_to_toml(load_scenario(path)))
    for table, values in (changes or {}).items():
        if isinstance(values, list):  # an array of tables ([[trains]]): replaced whole
            data[table] = values
        else:
            data.setdefault(table, {}).update(values)
    if time_step is not None:
        data["run"]["time_step_s"] = time_step
    if structure is not None:
        data["run"]["structure"] = structure
    return scenario_from_dict(data)


def main(label: str, path: str | None = None, changes: dict | None = None) -> None:
    """Parse the common options and time the case ``repeat`` times."""
    parser = argparse.ArgumentParser(description=f"benchmark: {label}")
    parser.add_argument("--time-step", type=float, default=None)
    parser.add_argument("--structure", choices=("full", "reduced"), default=None)
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args()
    sc = case_scenario(path, changes, args.time_step, args.structure)
    print(f"case: {label}")
    for i in range(args.repeat):
        if args.repeat > 1:
            print(f"-- run {i + 1} of {args.repeat}")
        time_one(sc)


def time_one(sc):
    """Run ``sc`` once and print its figures; returns (wall time in s, the result)."""
    marks = {}

    def progress(step: int, total: int) -> None:
        marks.setdefault("first", (time.perf_counter(), step))
        marks["last"] = (time.perf_counter(), step, total)

    t0 = time.perf_counter()
    ds = run_scenario(sc, progress=progress)
    wall = time.perf_counter() - t0
    if "first" not in marks:  # too few steps for a progress report
        marks["first"] = (t0, 0)
        marks["last"] = (t0 + wall, 0, 0)
    t_first, s_first = marks["first"]
    t_last, s_last, total = marks["last"]
    rate = (s_last - s_first) / (t_last - t_first) if s_last > s_first else float("nan")
    print(f"load average: {os.getloadavg()[0]:.2f}")
    print(f"structural DOFs: {ds.attrs['n_structure_dofs']}")
    print(
        f"time step: {sc.run.time_step_s:g} s, steps: {total}, simulated: "
        f"{float(ds.time[-1]):.3f} s"
    )
    print(f"wall time: {wall:.1f} s (set-up before the first step ≈ {t_first - t0:.1f} s)")
    step_s = (t0 + wall - t_first) / max(total - s_first, 1)
    print(f"integration rate: {rate:.0f} steps/s ({1e3 * step_s:.2f} ms/step incl. recording)")
    print(
        f"peak memory (max RSS): {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB"
    )
    for name in sorted(str(v) for v in ds.data_vars if str(v).startswith("max_")):
        values = ds[name].values  # per train (``*_by_train``) in a run of several
        shown = (
            f"{float(values):.5g}" if values.ndim == 0 else ", ".join(f"{x:.5g}" for x in values)
        )
        print(f"{name}: {shown} {ds[name].attrs.get('units', '')}")
    for name in ("sperling_index_vertical", "sperling_index_lateral"):
        if name in ds:
            print(f"{name}: {ds[name].values.round(3).tolist()}")
    return wall, ds
