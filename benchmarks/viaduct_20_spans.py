"""Benchmark: the default run on a viaduct of 20 simply supported spans (``bridge.n_spans = 20``).

Issue 27 asks that 20 spans run on this project's 24 GB machine; this prints its wall time
and peak memory. Run: ``python benchmarks/viaduct_20_spans.py``.
"""

from _run_case import main

if __name__ == "__main__":
    main(
        "default run on 20 spans (8 x CRH380B, 350 km/h, slab)", changes={"bridge": {"n_spans": 20}}
    )
