"""Benchmark: TTB-2D's default case with moving forces (TTB-2D's own Δt of 1 ms).

TTB-2D runs its moving-force variant in 12.2 s (side by side with railbridge, under load).
Run: ``python benchmarks/ttb2d_moving_force.py [--repeat N]``.
"""

from _run_case import main
from ttb2d_default import CASE

if __name__ == "__main__":
    main(
        "TTB-2D default case, moving forces",
        path=str(CASE),
        changes={"train": {"model": "moving_force"}, "run": {"time_step_s": 1e-3}},
    )
