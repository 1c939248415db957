"""How far the quasi-static amplitudes of coupled runs stray from the static prediction
(issue 17): the model error ε of :class:`railbridge.identify.quasistatic.QuasiStaticUncertainty`.

Coupled runs of the default bridge (one car, 350 km/h, 2 s run-out, as the blind test) over
track seeds 800001… — never the blind test's 9000xx — intact and with damage. For each run
and each quasi-static channel, the amplitude a_c of the low-passed record against the
intact template is compared with the static prediction p_c of the run's true damage; the
table gives a_c / p_c − 1, first raw, then after the common scale s of the run (what the
identification profiles out) is taken off.

    python docs/identify/quasi_static_spread.py RUN_DIR            # runs what is missing
    python docs/identify/quasi_static_spread.py RUN_DIR --n-cars 8 # the 8-car train
    python docs/identify/quasi_static_spread.py RUN_DIR --guard    # + the waveform guard

With ``--guard`` it also prints the median waveform misfit (the guard of
:func:`railbridge.identify.quasistatic.quasi_static_evidence`) of every run with 5 % noise,
at the true passage and at wrong ones (2 or 8 cars for the run's, the exit time ±0.05 s or
+0.1 s off), for the fixed bearing's x force alone and for six channels.
"""

from __future__ import annotations

import argparse
import subprocess
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import xarray as xr

from railbridge.identify.api import hypothesis_table
from railbridge.identify.forward import modal_basis, scenario_with_damage, spring_coefficients
from railbridge.identify.measurement import Measurement
from railbridge.identify.quasistatic import (
    measured_features,
    passage_of,
    predicted_amplitudes,
    quasi_static_evidence,
    quasi_static_model,
)
from railbridge.identify.table import Channel
from railbridge.params import scenario_from_dict

#: (case, rate, seed) of the runs; case 0 is the intact bridge.
RUNS = (
    (0, 0.0, 800001),
    (0, 0.0, 800002),
    (0, 0.0, 800003),
    (0, 0.0, 800004),
    (3, 0.8, 800011),
    (3, 0.8, 800012),
    (7, 0.8, 800021),
    (7, 0.8, 800022),
    (1, 0.8, 800031),
    (5, 0.4, 800041),
)
CHANNELS = (
    Channel("bridge_midspan_vertical_displacement", 1),
    Channel("bridge_midspan_lateral_displacement", 1),
    Channel("bearing_deformation", "span1.fixed.z"),
    Channel("bearing_deformation", "span1.x_sliding.z"),
    Channel("bearing_deformation", "span1.y_sliding.z"),
    Channel("bearing_deformation", "span1.xy_sliding.z"),
    Channel("bearing_deformation", "span1.fixed.x"),
    Channel("bearing_force", "span1.fixed.x"),
    Channel("bearing_force", "span1.fixed.z"),
)


def _run(out_dir: Path, case: int, rate: float, seed: int, n_cars: int) -> Path:
    name = f"c{case}_r{int(100 * rate)}_s{seed}_n{n_cars}"
    result = out_dir / f"{name}.nc"
    if result.exists():
        return result
    damage = f"[[damage]]\ncase = {case}\nrate = {rate}\n" if case else ""
    toml = out_dir / f"{name}.toml"
    toml.write_text(
        f"schema_version = 1\n[run]\nseed = {seed}\nrun_out_time_s = 2.0\n"
        f"[train]\nn_cars = {n_cars}\n{damage}",
        encoding="utf-8",
    )
    subprocess.run(["railbridge", "run", str(toml), "-o", str(result), "--quiet"], check=True)
    return result


def _values(ds: xr.Dataset, ch: Channel) -> np.ndarray:
    dim = "span" if "midspan" in ch.variable else "bearing"
    return ds[ch.variable].sel({dim: ch.index}).values


#: Wrong passages of the guard's check: (cars, exit-time error in s); the first is the truth.
GUARD_PASSAGES = ((None, 0.0), (2, 0.0), (8, 0.0), (None, 0.05), (None, -0.05), (None, 0.1))
GUARD_SETS = {"x force": CHANNELS[7:8], "six channels": (CHANNELS[0], *CHANNELS[2:6], CHANNELS[7])}


def _guard(paths: list[Path], n_cars: int) -> None:
    """The median misfit of the identification's own guard
    (:func:`~railbridge.identify.quasistatic.quasi_static_evidence`) for each run with 5 %
    noise, read as measured by the true passage and by wrong ones."""
    rng = np.random.default_rng(0)
    heads = " | ".join(f"{c or n_cars} cars, {dt:+.2f} s" for c, dt in GUARD_PASSAGES)
    print(f"\n| run | set | {heads} |")
    print("|" + "---|" * (2 + len(GUARD_PASSAGES)))
    for path in paths:
        with xr.open_dataset(path, engine="h5netcdf") as opened:
            ds = opened.load()
        d = tomllib.loads(ds.attrs["scenario"])
        table = hypothesis_table(scenario_from_dict(d), None)
        t = ds["time"].values
        exit_s = float(t[-1] - d["run"]["run_out_time_s"])
        for set_name, chans in GUARD_SETS.items():
            data = np.array([_values(ds, ch) for ch in chans])
            rms = np.sqrt(np.mean(data**2, axis=1, keepdims=True))
            data = data + 0.05 * rms * rng.standard_normal(data.shape)
            record = Measurement(
                path, t, chans, data, np.full(len(chans), np.nan), exit_s, None, (), n_cars
            )
            cells = []
            for cars, dt in GUARD_PASSAGES:
                as_read = replace(record, exit_time_s=exit_s + dt, n_cars=cars or n_cars)
                evidence = quasi_static_evidence(as_read, table)
                cells.append(float(np.median(evidence.misfit)))
            print(f"| {path.stem} | {set_name} | " + " | ".join(f"{c:.3f}" for c in cells) + " |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--n-cars", type=int, default=1)
    ap.add_argument("--guard", action="store_true", help="also check the waveform guard")
    a = ap.parse_args()
    a.run_dir.mkdir(parents=True, exist_ok=True)
    model = passage_base = None
    raw_rows, scaled_rows, paths = [], [], []
    print("| case | rate | seed | s | " + " | ".join(ch.label for ch in CHANNELS) + " |")
    print("|" + "---|" * (4 + len(CHANNELS)))
    for case, rate, seed in RUNS:
        path = _run(a.run_dir, case, rate, seed, a.n_cars)
        paths.append(path)
        with xr.open_dataset(path, engine="h5netcdf") as opened:
            ds = opened.load()
        d = tomllib.loads(ds.attrs["scenario"])
        sc = scenario_from_dict(d)
        if model is None:
            passage_base = sc
            model = quasi_static_model(modal_basis(sc), CHANNELS)
        t = ds["time"].values
        passage = passage_of(passage_base, float(t[-1] - d["run"]["run_out_time_s"]), None, None)
        data = np.array([_values(ds, ch) for ch in CHANNELS])
        feat = measured_features(model, passage, t, data, np.zeros(len(CHANNELS)))
        k, _ = spring_coefficients(scenario_with_damage(passage_base, ((case, rate),)))
        p = predicted_amplitudes(model, feat, k)
        ratio = feat.amplitude / p
        s = float(np.sum(feat.amplitude * p) / np.sum(p * p))
        raw_rows.append(ratio - 1.0)
        scaled_rows.append(feat.amplitude / (s * p) - 1.0)
        cells = " | ".join(f"{100 * (r - 1):+.1f} %" for r in ratio)
        print(f"| {case} | {rate:.1f} | {seed} | {s:.3f} | {cells} |")
    for title, rows in (("raw", raw_rows), ("after the run's scale", scaled_rows)):
        rms = np.sqrt(np.mean(np.square(rows), axis=0))
        cells = " | ".join(f"{100 * v:.1f} %" for v in rms)
        print(f"| RMS {title} | | | | {cells} |")
    if a.guard:
        _guard(paths, a.n_cars)


if __name__ == "__main__":
    main()
