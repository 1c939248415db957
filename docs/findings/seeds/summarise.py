"""Print a seeded study's paired changes as Markdown (issue 16: the numbers of
docs/findings.md's summary come from here).

    python docs/findings/seeds/summarise.py STUDY_DIR [--rates 0.4,0.8]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

INDICATORS = {
    "max_midspan_vertical_displacement": "vert. disp.",
    "max_midspan_vertical_acceleration": "vert. acc.",
    "max_midspan_lateral_displacement": "lat. disp.",
    "max_midspan_lateral_acceleration": "lat. acc.",
    "max_derailment_factor": "Q/P",
    "max_wheel_unloading_rate": "ΔP/P",
    "max_wheelset_lateral_force": "H",
    "max_carbody_vertical_acceleration": "carbody vert.",
    "max_carbody_lateral_acceleration": "carbody lat.",
}


def cell(row: pd.Series, name: str) -> str:
    m, lo, hi = (100 * row[f"{name}_{k}"] for k in ("mean", "low", "high"))
    mark = "" if row[f"{name}_significant"] else " n.s."
    return f"{m:+.1f} [{lo:+.1f}, {hi:+.1f}]{mark}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("study", type=Path)
    ap.add_argument("--rates", default=None, help="keep rows whose every rate is in this list")
    a = ap.parse_args()
    df = pd.read_csv(a.study / "sensitivity_statistics.csv")
    keys = [
        c
        for c in df.columns
        if c.rsplit("_", 1)[-1] not in ("mean", "low", "high", "significant") and c != "n_seeds"
    ]
    if a.rates:
        keep = {float(r) for r in a.rates.split(",")}
        rate_cols = [k for k in keys if "rate" in k]
        df = df[df[rate_cols].isin(keep).all(axis=1)]
    print("| " + " | ".join(keys) + " | n | " + " | ".join(INDICATORS.values()) + " |")
    print("|" + "---|" * (len(keys) + 1 + len(INDICATORS)))
    for _, row in df.iterrows():
        if all(row[k] == 0 for k in keys if "rate" in k):
            continue
        vals = [f"{row[k]:g}" if isinstance(row[k], float) else str(row[k]) for k in keys]
        print(
            "| "
            + " | ".join(vals)
            + f" | {int(row['n_seeds'])} | "
            + " | ".join(cell(row, n) for n in INDICATORS)
            + " |"
        )


if __name__ == "__main__":
    main()
