"""Benchmark: the peer tool TTB-2D's own default case, as a railbridge scenario.

``../shared/reference/cases/ttb2d_default_smooth.toml`` (Manchester benchmark car at
120 km/h over a 50.1 m beam, ballasted track, smooth). TTB-2D itself runs it in 24.9-27.7 s
in GNU Octave on this machine type, quiet (the file's header).
Run: ``python benchmarks/ttb2d_default.py [--repeat N]``.
"""

from pathlib import Path

from _run_case import main

CASE = Path(__file__).resolve().parents[2] / "shared/reference/cases/ttb2d_default_smooth.toml"

if __name__ == "__main__":
    main("TTB-2D default case (coupled)", path=str(CASE))
