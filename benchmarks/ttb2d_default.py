"""Benchmark: the peer tool TTB-2D's own default case, as a railbridge scenario, side by side.

``../shared/reference/cases/ttb2d_default_smooth.toml`` (Manchester benchmark car at
120 km/h over a 50.1 m beam, ballasted track, smooth). With ``TTB2D_DIR`` pointing at a copy
of TTB-2D and GNU Octave on the PATH, TTB-2D runs the same case in turn with railbridge
(:mod:`_ttb2d`), and the script prints both walls, their ratio pair by pair and the two
mid-span deflections; without them it says so and times railbridge alone. Both walls are of
a whole process, as a user starts it: ``railbridge run`` (interpreter start and imports
included) against ``octave-cli``.
Run: ``python benchmarks/ttb2d_default.py [--repeat N] [--time-step S] [--structure M]``.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import xarray as xr
from _run_case import case_scenario
from _ttb2d import run_ttb2d, ttb2d_folder

from railbridge.params import scenario_to_toml

CASE = Path(__file__).resolve().parents[2] / "shared/reference/cases/ttb2d_default_smooth.toml"


def side_by_side(label: str, changes: dict | None = None, moving_force: bool = False) -> None:
    """railbridge and (where present) TTB-2D in turn, ``--repeat`` pairs after one warm-up."""
    parser = argparse.ArgumentParser(description=f"benchmark: {label}")
    parser.add_argument("--time-step", type=float, default=None)
    parser.add_argument("--structure", choices=("full", "reduced"), default=None)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    sc = case_scenario(str(CASE), changes, args.time_step, args.structure)
    folder = ttb2d_folder()
    structure = getattr(sc.run, "structure", "full")  # code before issue 27 has no choice
    print(f"case: {label}, time step {sc.run.time_step_s:g} s, structure {structure}")
    pairs = []
    for i in range(args.repeat + 1):
        print(f"-- {'warm-up' if i == 0 else f'pair {i} of {args.repeat}'}")
        wall, ours = _railbridge_process(scenario_to_toml(sc))
        print(f"railbridge wall time: {wall:.1f} s, max mid-span deflection {ours * 1e3:.5f} mm")
        if folder is None:
            continue
        ttb_wall, ttb = run_ttb2d(folder, moving_force=moving_force)
        print(f"TTB-2D wall time: {ttb_wall:.1f} s, max mid-span deflection {ttb * 1e3:.5f} mm")
        if i > 0:
            pairs.append((wall, ttb_wall))
    if pairs:
        ours_med = statistics.median(w for w, _ in pairs)
        ttb_med = statistics.median(t for _, t in pairs)
        ratios = sorted(w / t for w, t in pairs)
        print(
            f"median wall: railbridge {ours_med:.1f} s, TTB-2D {ttb_med:.1f} s; "
            f"ratio railbridge / TTB-2D {statistics.median(ratios):.3f} "
            f"({ratios[0]:.3f}-{ratios[-1]:.3f})"
        )
        print(
            f"max mid-span deflection: railbridge {ours * 1e3:.5f} mm, TTB-2D {ttb * 1e3:.5f} mm "
            f"({(ours / ttb - 1) * 100:+.2f} %)"
        )


def _railbridge_process(toml_text: str) -> tuple[float, float]:
    """``railbridge run`` of the scenario as its own process: (wall in s, max deflection in m)."""
    exe = shutil.which("railbridge", path=str(Path(sys.executable).parent)) or "railbridge"
    with tempfile.TemporaryDirectory() as tmp:
        scenario, out = Path(tmp) / "case.toml", Path(tmp) / "result.nc"
        scenario.write_text(toml_text)
        t0 = time.perf_counter()
        subprocess.run(
            [exe, "run", str(scenario), "-o", str(out), "--quiet"], check=True, capture_output=True
        )
        wall = time.perf_counter() - t0
        with xr.open_dataset(out) as ds:
            return wall, float(ds.max_midspan_vertical_displacement)


if __name__ == "__main__":
    side_by_side("TTB-2D default case (coupled)")
