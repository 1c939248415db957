"""Benchmark: two default trains meeting on a 10-span double-track viaduct (issue 28).

Ten simply supported 32.6 m girders on piers with slab track on both sides of the girder
axis (+2.5 m and -2.5 m); train 1 (8 x CRH380B, 350 km/h) on track 1 towards +x, train 2
the same on track 2 towards -x, their leading axles meeting at the viaduct's middle
(x = 163.45 m, the gap between spans 5 and 6). Compare with ``viaduct_10_spans.py`` (one
train, one track). Run: ``python benchmarks/viaduct_10_spans_double_track.py``.
"""

from _run_case import main

VIADUCT = {
    "bridge": {"n_spans": 10},
    "second_track": {"offset_m": -2.5},
    "trains": [{"track": 2, "direction": "-x", "meet_at_m": 163.45}],
}

if __name__ == "__main__":
    main("two trains meeting on 10 spans, double-track slab deck", changes=VIADUCT)
