"""Figure of docs/findings.md: why y damage lowers the lateral mid-span peak in our model.

Reads the one-car smooth-track study made by

    railbridge study spd --set train.n_cars=1 --set irregularity.spectrum=none \
        --cases 1,2,3,4,5,7 --rates 0,0.8 -o smooth1

and draws the lateral mid-span displacement of the intact girder, of #2 (fixed bearing, y)
and #3 (fixed bearing, z) at 80 % damage.

    python docs/findings/lateral_figure.py smooth1 docs/findings/lateral_mechanism.png
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import xarray as xr

_SHOWN = {
    "damage_case=1 damage_rate=0": "intact",
    "damage_case=2 damage_rate=0.8": "#2 fixed-y, 80 %",
    "damage_case=3 damage_rate=0.8": "#3 fixed-z, 80 %",
}


def main(study: Path, out: Path) -> None:
    combined = xr.open_dataset(study / "study.nc")
    fig, ax = plt.subplots(figsize=(7.5, 3.6), layout="constrained")
    for label, digest in zip(combined.case_label.values, combined.case_hash.values, strict=True):
        if str(label) not in _SHOWN:
            continue
        with xr.open_dataset(study / "cases" / f"{digest}.nc") as run:
            uy = run.bridge_midspan_lateral_displacement.isel(span=0)
            ax.plot(run.time, 1e3 * uy, label=_SHOWN[str(label)])
    ax.set_xlabel("time (s)")
    ax.set_ylabel("mid-span lateral displacement (mm)")
    ax.set_title("one car, 350 km/h, smooth track: the lateral motion comes from the weight")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
