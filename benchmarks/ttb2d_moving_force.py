"""Benchmark: TTB-2D's default case with moving forces (TTB-2D's own Δt of 1 ms), side by
side with TTB-2D's moving-force run where ``TTB2D_DIR`` and Octave are present
(:mod:`ttb2d_default`).

Run: ``python benchmarks/ttb2d_moving_force.py [--repeat N]``.
"""

from ttb2d_default import side_by_side

if __name__ == "__main__":
    side_by_side(
        "TTB-2D default case, moving forces",
        changes={"train": {"model": "moving_force"}, "run": {"time_step_s": 1e-3}},
        moving_force=True,
    )
