"""Print issue 28's finding as Markdown: what #3 at 80 % (under track 1) changes for the
train on track 2, alone and met by a train on track 1, over the studies' track samples.

    python docs/findings/seeds/other_track.py ALONE_DIR MEETING_DIR

ALONE_DIR and MEETING_DIR are the output folders of ``railbridge study`` on
``other_track_alone_sweep.toml`` and ``other_track_meeting_sweep.toml`` (``--seeds 10``).
The track-2 train is train 1 of both studies: its indicators are ``max_*`` alone and
``max_*_by_train`` at train 1 with the meeting train; the bridge's are ``max_*`` in both
(the maxima of the whole passage). Each cell is the change at 80 % against the intact bridge
under the same track samples, mean [95 % Student-t interval] over the seeds
(:func:`railbridge.study.statistics.t_interval`), "n.s." when the interval holds 0.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr

from railbridge.study.statistics import SEED_COORD, t_interval

TRAIN = {
    "max_derailment_factor": "Q/P",
    "max_wheel_unloading_rate": "ΔP/P",
    "max_wheelset_lateral_force": "H",
    "max_carbody_vertical_acceleration": "carbody vert.",
    "max_carbody_lateral_acceleration": "carbody lat.",
}
BRIDGE = {
    "max_midspan_vertical_displacement": "vert. disp.",
    "max_midspan_vertical_acceleration": "vert. acc.",
    "max_midspan_lateral_displacement": "lat. disp.",
    "max_midspan_lateral_acceleration": "lat. acc.",
}
RATE = "rate_case3"


def _values(ds: xr.Dataset, name: str) -> xr.DataArray:
    """Per case: the track-2 train's indicator (train 1), or the bridge's."""
    per_train = f"{name}_by_train"
    return ds[per_train].sel(train=1) if per_train in ds else ds[name]


def _changes(ds: xr.Dataset, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Paired relative changes (80 % / intact − 1) per seed, and the intact and damaged
    values."""
    y = _values(ds, name)
    seeds = np.unique(ds[SEED_COORD].values)
    intact = np.array([float(y[(ds[RATE] == 0.0) & (ds[SEED_COORD] == s)][0]) for s in seeds])
    damaged = np.array([float(y[(ds[RATE] == 0.8) & (ds[SEED_COORD] == s)][0]) for s in seeds])
    return damaged / intact - 1.0, intact, damaged


def _cell(changes: np.ndarray) -> str:
    mean, half, _ = t_interval(changes)
    lo, hi = mean - half, mean + half
    mark = "" if (lo > 0.0 or hi < 0.0) else " n.s."
    return f"{100 * mean:+.1f} [{100 * lo:+.1f}, {100 * hi:+.1f}]{mark}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("alone", type=Path)
    ap.add_argument("meeting", type=Path)
    a = ap.parse_args()
    studies = {
        "alone": xr.open_dataset(a.alone / "study.nc"),
        "met by a train on track 1": xr.open_dataset(a.meeting / "study.nc"),
    }
    n = {k: np.unique(ds[SEED_COORD].values).size for k, ds in studies.items()}
    print(f"Seeds: {n}\n")
    for title, names in (("train on track 2", TRAIN), ("bridge", BRIDGE)):
        print(f"| {title} | " + " | ".join(names.values()) + " |")
        print("|---" * (len(names) + 1) + "|")
        for label, ds in studies.items():
            cells = [_cell(_changes(ds, name)[0]) for name in names]
            print(f"| {label} | " + " | ".join(cells) + " |")
        print()
    alone, met = studies.values()
    print("What the meeting itself does on the intact bridge (met / alone − 1, same seeds):\n")
    print("| | " + " | ".join({**TRAIN, **BRIDGE}.values()) + " |")
    print("|---" * (len(TRAIN) + len(BRIDGE) + 1) + "|")
    cells = [_cell(_changes(met, n)[1] / _changes(alone, n)[1] - 1.0) for n in {**TRAIN, **BRIDGE}]
    print("| intact | " + " | ".join(cells) + " |\n")
    print("Means over the seeds, intact → 80 % (the track-2 train's; the bridge's):\n")
    print("| | " + " | ".join(studies) + " |")
    print("|---|---|---|")
    for name in (*TRAIN, *BRIDGE):
        pairs = []
        for ds in studies.values():
            _, intact, damaged = _changes(ds, name)
            pairs.append(f"{intact.mean():.4g} → {damaged.mean():.4g}")
        print(f"| {name} | " + " | ".join(pairs) + " |")


if __name__ == "__main__":
    main()
