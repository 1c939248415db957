"""Benchmark: the default run on a viaduct of 10 simply supported spans (``bridge.n_spans = 10``).

The default train (8 cars, 350 km/h) and slab track over ten 32.6 m girders on piers.
Compare its wall time and memory with ``default_run.py`` (issue 27's target: ≤ 3× the
single span's wall, ≤ 4 GB). Run: ``python benchmarks/viaduct_10_spans.py [--repeat N]``.
"""

from _run_case import main

if __name__ == "__main__":
    main(
        "default run on 10 spans (8 x CRH380B, 350 km/h, slab)", changes={"bridge": {"n_spans": 10}}
    )
