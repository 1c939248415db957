"""Benchmark: the peer tool TTB-2D's own default case, as a railbridge scenario, side by side.

``../shared/reference/cases/ttb2d_default_smooth.toml`` (Manchester benchmark car at
120 km/h over a 50.1 m beam, ballasted track, smooth). With ``TTB2D_DIR`` pointing at a copy
of TTB-2D and GNU Octave on the PATH, TTB-2D runs the same case in turn with railbridge
(:mod:`_ttb2d`), and the script prints both walls, their ratio pair by pair and the two
mid-span deflections; without them it says so and times railbridge alone.
Run: ``python benchmarks/ttb2d_default.py [--repeat N] [--time-step S]``.
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

from _run_case import case_scenario, time_one
from _ttb2d import run_ttb2d, ttb2d_folder

CASE = Path(__file__).resolve().parents[2] / "shared/reference/cases/ttb2d_default_smooth.toml"


def side_by_side(label: str, changes: dict | None = None, moving_force: bool = False) -> None:
    """railbridge and (where present) TTB-2D in turn, ``--repeat`` pairs after one warm-up."""
    parser = argparse.ArgumentParser(description=f"benchmark: {label}")
    parser.add_argument("--time-step", type=float, default=None)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    sc = case_scenario(str(CASE), changes, args.time_step)
    folder = ttb2d_folder()
    print(f"case: {label}")
    pairs = []
    for i in range(args.repeat + 1):
        print(f"-- {'warm-up' if i == 0 else f'pair {i} of {args.repeat}'}")
        wall, ds = time_one(sc)
        ours = float(ds.max_midspan_vertical_displacement)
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


if __name__ == "__main__":
    side_by_side("TTB-2D default case (coupled)")
