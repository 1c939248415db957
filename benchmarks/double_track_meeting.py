"""Benchmark: two default trains meeting at mid-span on the double-track default bridge.

Train 1 (8 x CRH380B, 350 km/h) on track 1 towards +x, train 2 the same on track 2 (the
girder's other side, -2.5 m) towards -x; their leading axles meet at mid-span
(``examples/double_track_meeting.toml``). Compare with ``default_run.py`` (one train, one
track). Run: ``python benchmarks/double_track_meeting.py [--repeat N]``.
"""

from _run_case import main

MEETING = {
    "second_track": {"offset_m": -2.5},
    "trains": [{"track": 2, "direction": "-x", "meet_at_m": 16.3}],
}

if __name__ == "__main__":
    main("two trains meeting at mid-span, double-track slab deck, 1 span", changes=MEETING)
