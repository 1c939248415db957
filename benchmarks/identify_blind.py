"""Benchmark: ``railbridge identify`` on a blind measurement (issue 17).

Times the steps of one identification of ``tests/data/identify/blind/m06.nc`` (#3 at 80 %,
one car, eight channels): the hypothesis table (modal basis and 8 × 46 eigen-solutions,
once per bridge and speed), the quasi-static model (one factorisation and the influence
lines), and then the identification itself with the modal features alone and with both,
once the table is built. Prints wall times, hypotheses per second of the quasi-static cost,
peak memory and the machine load.

    python benchmarks/identify_blind.py

Note the machine load when you report the figures.
"""

from __future__ import annotations

import os
import resource
import time
from pathlib import Path

from railbridge.identify.api import hypothesis_table, identify
from railbridge.identify.measurement import read_measurement
from railbridge.identify.quasistatic import (
    measured_features,
    passage_of,
    predicted_amplitudes,
    quasi_static_channels,
    quasi_static_model,
)
from railbridge.params.loading import default_scenario

MEASUREMENT = Path(__file__).resolve().parents[1] / "tests/data/identify/blind/m06.nc"


def _timed(fn, *args, **kw):
    t0 = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t0


def main() -> None:
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    scenario = default_scenario()
    m = read_measurement(MEASUREMENT)
    table, t_table = _timed(hypothesis_table, scenario, m.speed_km_per_h)
    idx = quasi_static_channels(m.channels)
    chans = tuple(m.channels[i] for i in idx)
    model, t_model = _timed(quasi_static_model, table.basis, chans)
    passage = passage_of(table.basis.scenario, m.exit_time_s, m.speed_km_per_h, m.n_cars)
    feat, t_feat = _timed(measured_features, model, passage, m.time_s, m.data[idx], m.noise_sd[idx])
    _, t_pred = _timed(predicted_amplitudes, model, feat, table.spring_stiffness)
    n_hyp = table.spring_stiffness.shape[0] * table.spring_stiffness.shape[1]
    modal, t_modal = _timed(identify, m, scenario, table=table, quasi_static=False)
    both, t_both = _timed(identify, m, scenario, table=table)
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    print(f"channels: {len(m.channels)} ({len(chans)} quasi-static), samples: {m.time_s.size}")
    print(f"hypothesis table (basis + {n_hyp} eigen-solutions): {t_table:.1f} s")
    print(f"quasi-static model (factorisation, influence and inertia lines): {t_model:.2f} s")
    print(f"quasi-static features of the record: {1e3 * t_feat:.0f} ms")
    print(
        f"predicted amplitudes of {n_hyp} hypotheses: {1e3 * t_pred:.1f} ms "
        f"({n_hyp / t_pred:.0f} hypotheses per second)"
    )
    print(f"identify, modal features only: {t_modal:.1f} s -> {modal.verdict.cases}")
    print(f"identify, modal + quasi-static: {t_both:.1f} s -> {both.verdict.cases}")
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak memory (max RSS of this process): {rss:.0f} MB")


if __name__ == "__main__":
    main()
