"""Benchmark: the default coupled run (8 cars, 350 km/h, slab track, 32 m girder).

Run: ``python benchmarks/default_run.py [--repeat N] [--time-step S]``.
"""

from _run_case import main

if __name__ == "__main__":
    main("default run (8 x CRH380B, 350 km/h, slab, 32.6 m girder)")
