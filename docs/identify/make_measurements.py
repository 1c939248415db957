"""Make the blind test's measurement files from coupled runs (issue 17).

Each measurement is a ``railbridge run`` of the default bridge with one damage case and rate,
a track seed the identification never sees, and a long run-out (free vibration), reduced to
a few channels with Gaussian sensor noise, *without* the stored scenario (which would give
the truth away). What the identification may know is written as attributes:
``train_exit_time_s``, ``train_speed_km_per_h`` and ``train_n_cars`` (and, for a single
file, each variable's ``noise_sd``; the blind files leave it out and draw the noise level
from 1-5 % of each channel's RMS — of the free decay for the accelerations and the force, of
the whole record for the quasi-static displacement channels — so the identification knows
neither the seed nor the noise). The truth goes to ``truth.json`` beside the files, which
only the scoring reads.

    python docs/identify/make_measurements.py RESULT.nc OUT.nc --noise 0.02 --seed 5
    python docs/identify/make_measurements.py --blind OUT_DIR      # every case at 40/80 %
    python docs/identify/make_measurements.py --blind OUT_DIR --n-cars 8   # 7 cells, 8 cars
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import xarray as xr

#: The sensors of the blind test. The first three (two mid-span accelerometers and the fixed
#: bearing's longitudinal force, the only channel that sees the x-damage mode well) feed the
#: modal features; their noise draws come first, so adding channels leaves them unchanged.
CHANNELS = {
    "bridge_midspan_vertical_acceleration": None,
    "bridge_midspan_lateral_acceleration": None,
    "bearing_force": ["span1.fixed.x"],
}
#: Quasi-static sensors (the train's weight): a mid-span displacement transducer and one
#: across each vertical bearing of the first span. Their noise is a fraction of the
#: channel's RMS over the whole record (the quasi-static signal, not the free decay).
QUASI_STATIC_CHANNELS = {
    "bridge_midspan_vertical_displacement": None,
    "bearing_deformation": [
        "span1.fixed.z",
        "span1.x_sliding.z",
        "span1.y_sliding.z",
        "span1.xy_sliding.z",
    ],
}
RUN_OUT_S = 2.0  # ≥ 1 s of free decay after the settling; ζ₁ 3-4 %: e-fold in 0.8 s
#: Track seeds of the blind runs: far from the defaults (20221128 …) and from any test's.
BLIND_SEEDS = {(c, r): 900_000 + 10 * c + int(10 * r) for c in range(1, 9) for r in (0.4, 0.8)}


def measurement_from_result(
    result: Path, out: Path, *, noise: float, seed: int, state_noise: bool = True
) -> Path:
    """Reduce a result to CHANNELS, add noise of ``noise`` × each channel's free-decay RMS
    (and say so in ``noise_sd`` if ``state_noise``)."""
    with xr.open_dataset(result, engine="h5netcdf") as opened:
        ds = opened.load()
    sc = tomllib.loads(ds.attrs["scenario"])
    t = ds["time"].values
    exit_s = float(t[-1] - sc["run"]["run_out_time_s"])
    rng = np.random.default_rng(seed)
    out_vars = {}
    for name, sel in CHANNELS.items():
        var = ds[name] if sel is None else ds[name].sel(bearing=sel)
        free = var.values[:, t >= exit_s]
        rms = np.sqrt(np.mean((free - free.mean(axis=1, keepdims=True)) ** 2))
        sd = noise * float(rms)
        noisy = var.copy(data=var.values + sd * rng.standard_normal(var.shape))
        noisy.attrs = {**var.attrs, **({"noise_sd": sd} if state_noise else {})}
        out_vars[name] = noisy
    for name, sel in QUASI_STATIC_CHANNELS.items():
        if name not in ds:
            continue  # a result of a version that did not write it
        var = ds[name] if sel is None else ds[name].sel(bearing=sel)
        rms = np.sqrt(np.mean(var.values**2, axis=-1, keepdims=True))
        sd = noise * rms
        noisy = var.copy(data=var.values + sd * rng.standard_normal(var.shape))
        noisy.attrs = dict(var.attrs)
        if state_noise and sd.size == 1:
            noisy.attrs["noise_sd"] = float(sd.ravel()[0])
        elif state_noise:
            # one noise level per variable in the file format: the largest is stated
            noisy = var.copy(data=var.values + float(sd.max()) * rng.standard_normal(var.shape))
            noisy.attrs = {**var.attrs, "noise_sd": float(sd.max())}
        out_vars[name] = noisy
    m = xr.Dataset(out_vars)
    m.attrs = {
        "train_exit_time_s": exit_s,
        "train_speed_km_per_h": float(sc["train"]["speed_km_per_h"]),
        "train_n_cars": int(sc["train"]["n_cars"]),
        "source": "railbridge run, reduced by docs/identify/make_measurements.py",
    }
    m.to_netcdf(out, engine="h5netcdf")
    return out


#: The 8-car blind set (the default train): a few cases the one-car set's map and blind test
#: found hard or easy, on seeds 9100xx.
TRAIN8_CELLS = ((0, 0.0), (3, 0.8), (5, 0.4), (7, 0.8), (8, 0.4), (2, 0.8), (1, 0.4))


def _blind(out_dir: Path, n_cars: int = 1) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    truth = {}
    cells = [(0, 0.0), *sorted(BLIND_SEEDS)] if n_cars == 1 else list(TRAIN8_CELLS)
    for k, (case, rate) in enumerate(cells):
        if n_cars == 1:
            seed = BLIND_SEEDS.get((case, rate), 900_001)
        else:
            seed = 910_000 + 10 * case + int(10 * rate) + 1
        name = f"m{k:02d}"
        toml = out_dir / f"{name}.toml"
        damage = f"[[damage]]\ncase = {case}\nrate = {rate}\n" if case else ""
        toml.write_text(
            f"schema_version = 1\n[run]\nseed = {seed}\nrun_out_time_s = {RUN_OUT_S}\n"
            f"[train]\nn_cars = {n_cars}\n{damage}",
            encoding="utf-8",
        )
        result = out_dir / f"{name}_run.nc"
        if not result.exists():
            subprocess.run(
                ["railbridge", "run", str(toml), "-o", str(result), "--quiet"], check=True
            )
        stream = k if n_cars == 1 else 100 + k  # other noise draws for the 8-car set
        level = float(np.random.default_rng(2000 + stream).uniform(0.01, 0.05))
        measurement_from_result(
            result, out_dir / f"{name}.nc", noise=level, seed=1000 + stream, state_noise=False
        )
        truth[name] = {"case": case, "rate": rate, "seed": seed, "noise": level}
    (out_dir / "truth.json").write_text(json.dumps(truth, indent=1), encoding="utf-8")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("result", nargs="?", type=Path)
    ap.add_argument("out", nargs="?", type=Path)
    ap.add_argument("--noise", type=float, default=0.02)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--blind", type=Path, help="make every blind measurement in this folder")
    ap.add_argument(
        "--n-cars", type=int, default=1, help="(--blind) 1: every case at 40/80 %%; 8: a few"
    )
    a = ap.parse_args()
    if a.blind:
        _blind(a.blind, a.n_cars)
    else:
        measurement_from_result(a.result, a.out, noise=a.noise, seed=a.seed)


if __name__ == "__main__":
    main()
