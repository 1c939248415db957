"""Two damages together against the sum of each alone (issue 16, MPD at 10 seeds):
per seed s, the interaction ι_s = δ_ab,s − δ_a,s − δ_b,s of the paired changes δ against the
intact run of the same seed; its mean and 95 % Student-t interval. With ``--difference``,
the paired difference δ_a,s − δ_b,s of two single damages instead (does bearing a matter
more than bearing b?).

    python docs/findings/seeds/interaction.py CASES_DIR 2,3 0.8
    python docs/findings/seeds/interaction.py CASES_DIR 2,4 0.8 --difference
"""

from __future__ import annotations

import argparse
import glob
import tomllib
from collections import defaultdict

import numpy as np
import xarray as xr

from railbridge.study.statistics import t_interval

INDICATORS = {
    "max_midspan_vertical_displacement": "vert. disp.",
    "max_midspan_vertical_acceleration": "vert. acc.",
    "max_midspan_lateral_displacement": "lat. disp.",
    "max_midspan_lateral_acceleration": "lat. acc.",
}


def _read(cases_dir: str, n_cars: int) -> dict:
    """{damage tuple: {seed: {indicator: value}}} of the finished cases of one train."""
    out: dict = defaultdict(dict)
    for path in glob.glob(f"{cases_dir}/*.nc"):
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            sc = tomllib.loads(ds.attrs["scenario"])
            if sc["train"]["n_cars"] != n_cars:
                continue
            damage = tuple(sorted((d["case"], d["rate"]) for d in sc.get("damage", [])))
            out[damage][sc["run"]["seed"]] = {k: float(ds[k].max()) for k in INDICATORS}
    return out


def _interval(x: np.ndarray) -> str:
    mean, hw, _ = (float(v) for v in t_interval(x))
    mark = "" if abs(mean) > hw else " n.s."
    return f"{mean:+.1f} [{mean - hw:+.1f}, {mean + hw:+.1f}]{mark}"


def _changes(runs, intact, seeds, key, damages) -> dict:
    """Per damage, the paired change in % of indicator ``key`` against the intact run of
    each seed."""
    return {
        d: np.array([100 * (runs[d][s][key] / intact[s][key] - 1) for s in seeds]) for d in damages
    }


def _difference(runs, intact, da, db, cases) -> None:
    seeds = sorted(set(intact) & set(runs[da]) & set(runs[db]))
    print(f"#{cases[0]} − #{cases[1]}, {len(seeds)} seeds: difference of the changes in % points")
    print("| indicator | #a alone | #b alone | #a − #b |")
    print("|---|---|---|---|")
    for k, name in INDICATORS.items():
        rel = _changes(runs, intact, seeds, k, (da, db))
        cells = [_interval(rel[da]), _interval(rel[db]), _interval(rel[da] - rel[db])]
        print(f"| {name} | " + " | ".join(cells) + " |")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("cases_dir")
    ap.add_argument("cases", help="a,b")
    ap.add_argument("rate", type=float)
    ap.add_argument("--cars", type=int, default=8)
    ap.add_argument("--difference", action="store_true")
    a = ap.parse_args()
    ca, cb = (int(c) for c in a.cases.split(","))
    runs = _read(a.cases_dir, a.cars)
    intact = runs[()]
    da, db = ((ca, a.rate),), ((cb, a.rate),)
    if a.difference:
        _difference(runs, intact, da, db, (ca, cb))
        return
    both = tuple(sorted(((ca, a.rate), (cb, a.rate))))
    seeds = sorted(set(intact) & set(runs[da]) & set(runs[db]) & set(runs[both]))
    print(f"#{ca} + #{cb} at {a.rate:.0%} each, {len(seeds)} seeds: change in % [95 % interval]")
    print("| indicator | #a alone | #b alone | both | both − sum (interaction) |")
    print("|---|---|---|---|---|")
    for k, name in INDICATORS.items():
        rel = _changes(runs, intact, seeds, k, (da, db, both))
        inter = rel[both] - rel[da] - rel[db]
        cells = [_interval(rel[da]), _interval(rel[db]), _interval(rel[both]), _interval(inter)]
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
