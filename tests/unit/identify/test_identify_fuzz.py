"""Corrupted measurements through ``railbridge identify`` (issue 25, "done when").

The committed measurement of case #3 at 80 % is corrupted in seeded random ways: attributes
removed or of the wrong type, channels of NaN, inf, zeros, huge or pure noise, wrong dims,
a broken time axis. Each must give exit status 2 with one ``railbridge: error:`` line, or a
verdict — and never "intact" where the corruption took the evidence away; never a traceback.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from railbridge.cli import main

DATA = Path(__file__).resolve().parents[2] / "data" / "identify" / "case3_rate80.nc"
CHANNELS = (
    "bridge_midspan_vertical_acceleration",
    "bridge_midspan_lateral_acceleration",
    "bearing_force",
)


def _drop_attr(ds, rng):
    del ds.attrs[str(rng.choice(["train_exit_time_s", "train_speed_km_per_h"]))]
    return ds


def _bad_attr_type(ds, rng):
    name = str(rng.choice(["train_exit_time_s", "train_speed_km_per_h", "train_n_cars"]))
    ds.attrs[name] = str(rng.choice(["soon", "fast", "[1, 2]"]))
    return ds


def _poison(value):
    def corrupt(ds, rng):
        name = str(rng.choice(CHANNELS))
        data = ds[name].values.copy()
        data[..., rng.integers(0, data.shape[-1], size=5)] = value
        ds[name] = (ds[name].dims, data, ds[name].attrs)
        return ds

    return corrupt


def _scale(factor):
    def corrupt(ds, rng):
        name = str(rng.choice(CHANNELS[:2]))  # an accelerometer: the modes' evidence
        ds[name] = ds[name] * factor
        return ds

    return corrupt


def _zero(ds, rng):
    name = str(rng.choice(CHANNELS))
    ds[name] = ds[name] * 0.0
    return ds


def _noise_only(ds, rng):
    for name in CHANNELS:
        ds[name] = (ds[name].dims, rng.standard_normal(ds[name].shape), ds[name].attrs)
    return ds


def _transpose(ds, rng):
    name = str(rng.choice(CHANNELS))
    return ds.assign({name: ds[name].T})


def _text_channel(ds, rng):
    name = str(rng.choice(CHANNELS))
    return ds.assign({name: (ds[name].dims, np.full(ds[name].shape, "x"))})


def _shuffled_time(ds, rng):
    t = ds.time.values.copy()
    i = int(rng.integers(1, t.size - 1))
    t[i], t[i + 1] = t[i + 1], t[i]
    return ds.assign_coords(time=t)


def _no_channel(ds, rng):
    return ds.drop_vars(list(CHANNELS))


def _short_record(ds, rng):
    return ds.isel(time=slice(0, int(rng.integers(20, 400))))


# corruption, and what must come out: "refuse" (exit 2, one line); "not intact" (exit 2,
# or a verdict that is not intact: the evidence is gone); "refuse or verdict" (either)
CORRUPTIONS = [
    (_drop_attr, "refuse or verdict"),
    (_bad_attr_type, "refuse"),
    (_poison(np.nan), "refuse"),
    (_poison(np.inf), "refuse"),
    (_poison(-np.inf), "refuse"),
    (_scale(1e30), "not intact"),
    (_scale(1e-30), "refuse or verdict"),
    (_zero, "refuse"),
    (_noise_only, "not intact"),
    (_transpose, "refuse"),
    (_text_channel, "refuse"),
    (_shuffled_time, "refuse"),
    (_no_channel, "refuse"),
    (_short_record, "refuse"),
]


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_corrupted_measurements_are_refused_or_not_called_intact(tmp_path, seed):
    rng = np.random.default_rng(20261222 + seed)
    clean = xr.open_dataset(DATA, engine="h5netcdf").load()
    for corrupt, expected in CORRUPTIONS:
        path = tmp_path / f"{corrupt.__name__}.nc"
        corrupt(clean.copy(deep=True), rng).to_netcdf(path, engine="h5netcdf")
        r = CliRunner().invoke(main, ["identify", str(path)])
        what = (corrupt.__name__, seed, r.output[-400:])
        assert r.exception is None or isinstance(r.exception, SystemExit), what  # no traceback
        if r.exit_code == 2:
            lines = [line for line in r.stderr.splitlines() if line.strip()]
            assert len(lines) == 1 and lines[0].startswith("railbridge: error: "), what
            continue
        assert r.exit_code == 0 and expected != "refuse", what
        verdict = next(line for line in r.stdout.splitlines() if line.startswith("**Verdict"))
        if expected == "not intact":
            assert not verdict.startswith("**Verdict: intact"), what
