"""The assessment's outputs: a self-contained HTML report, PNG figures and NetCDF files.

:func:`write_assessment` writes into one folder

* ``assessment.nc`` — the envelopes over (train, speed[, span | bearing]) and the checks over
  ``check``, with the basis, the options, the software version and the full scenario in the
  attrs;
* ``report.html`` — one file with its figures embedded (base64 PNG), no script, no network;
* ``figures/*.png`` — the same figures as files.

Every file is written atomically (:func:`railbridge.outputs.atomic_path`).
"""

from __future__ import annotations

import base64
import datetime as _dt
import html
import io
import json
from dataclasses import asdict
from pathlib import Path

import numpy as np
import xarray as xr

from railbridge import __version__
from railbridge.assess.assessment import Assessment, AssessOptions
from railbridge.assess.figures import Intact, assessment_figures
from railbridge.outputs import atomic_path
from railbridge.params import scenario_to_toml
from railbridge.params.units import km_per_h
from railbridge.plot.save import FIGURE_DPI, save_figure
from railbridge.structure.model import structure_modes

__all__ = [
    "REPORT_FILES",
    "assessment_dataset",
    "format_value",
    "report_html",
    "write_assessment",
]

#: The files of the output folder with fixed names (the figures' names follow the checks).
REPORT_FILES = ("assessment.nc", "report.html")


def format_value(value: float, units: str) -> str:
    """A check value in the units an engineer reads (mm, kN, mrad, m/s²)."""
    if value is None or not np.isfinite(value):
        return "–"
    scaled = {"m": (1e3, "mm"), "N": (1e-3, "kN"), "rad": (1e3, "mrad"), "m/s2": (1.0, "m/s²")}
    factor, unit = scaled.get(units, (1.0, ""))
    return f"{value * factor:.4g} {unit}".strip()


def _speed(v: float) -> str:
    return "–" if not np.isfinite(v) else f"{km_per_h(v):.1f} km/h"


def assessment_dataset(
    result: Assessment, opts: AssessOptions, intact: Assessment | None
) -> xr.Dataset:
    """Envelopes and checks (``check_*`` over ``check``) in one dataset, the intact
    envelopes as ``intact_*`` variables over ``intact_speed``."""
    checks = result.checks.rename({n: f"check_{n}" for n in result.checks.data_vars})
    ds = xr.merge([result.envelopes, checks], combine_attrs="drop")
    # the dataset attrs are set below; each variable and coordinate keeps its own units and
    # long_name (xarray's combine_attrs applies to the variables' attrs too)
    for source in (result.envelopes, checks):
        for name in source.variables:
            ds[name].attrs.update(source[name].attrs)
    if intact is not None:
        for name, da in intact.envelopes.data_vars.items():
            ds[f"intact_{name}"] = (
                da.rename({"speed": "intact_speed"}) if "speed" in da.dims else da
            )
            ds[f"intact_{name}"].attrs.update(
                da.attrs, long_name=f"intact bridge: {da.attrs.get('long_name', name)}"
            )
        ds = ds.assign_coords(
            intact_speed=(
                "intact_speed",
                intact.envelopes.speed.values,
                {"units": "m/s", "long_name": "train speed (intact sweep)"},
            )
        )
    b = result.basis
    ds.attrs.update(
        railbridge_version=__version__,
        scenario=scenario_to_toml(result.scenario),
        seed=result.scenario.run.seed,
        verdict=result.checks.attrs["verdict"],
        damping_ratio=result.scenario.bridge.damping_ratio,
        damping_source=result.damping_source,
        f1_Hz=b.f1_Hz,
        f3_Hz=b.f3_Hz,
        deck_band_max_Hz=b.band_max_Hz,
        lm71_midspan_deflection_m=list(b.lm71_midspan_deflection_m),
        dynamic_factor=list(b.dynamic_factor),
        dynamic_factor_name=b.dynamic_factor_name,
        irregularity_share=list(b.irregularity_share),
        n_modes=result.engine.modal.n_modes,
        mode_cutoff_Hz=result.engine.modal.cutoff_Hz,
        time_step_s=result.engine.time_step_s,
        options=json.dumps(asdict(opts)),
        method="moving forces by modal superposition with static correction (docs/assess.md)",
    )
    return ds


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=FIGURE_DPI)
    return buf.getvalue()


_CSS = """
body{font-family:"DejaVu Sans",Arial,sans-serif;max-width:74em;margin:2em auto;color:#222;
line-height:1.4;padding:0 1em}
h1{font-size:1.5em;border-bottom:2px solid #345;padding-bottom:.3em}
h2{font-size:1.15em;color:#345;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.86em;width:100%}
th,td{border:1px solid #bbb;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#e8edf2}
td.num{text-align:right;white-space:nowrap}
.pass,.covered{color:#1a6b1a;font-weight:bold}.fail{color:#b00;font-weight:bold}
.governs{color:#a65c00;font-weight:bold}.info{color:#555}
.banner{padding:.6em 1em;border-radius:4px;font-weight:bold;margin:1em 0}
.banner.pass{background:#e3f4e3;border:1px solid #1a6b1a}
.banner.fail{background:#fbe3e3;border:1px solid #b00}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.85em;color:#555}
pre{background:#f6f6f6;border:1px solid #ddd;padding:.6em;font-size:.78em;overflow-x:auto}
.meta{color:#555;font-size:.9em}
"""


def _table(header: list[str], rows: list[list[str]], numeric: set[int] = frozenset()) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = []
    for row in rows:
        cells = []
        for i, cell in enumerate(row):
            cls = ' class="num"' if i in numeric else ""
            cells.append(f"<td{cls}>{cell}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return f"<table><tr>{head}</tr>{''.join(body)}</table>"


def _check_rows(checks: xr.Dataset) -> tuple[list[str], list[list[str]]]:
    compare = "intact_value" in checks
    header = ["check", "clause", "value", "limit", "margin", "governing train", "speed", "verdict"]
    if compare:
        header[2], header[4] = "value (damaged)", "margin (damaged)"
        header += ["intact value", "intact margin", "change of margin"]
    rows = []
    for i in range(checks.check.size):
        c = checks.isel(check=i)
        units = str(c.units.values)
        verdict = str(c.verdict.values)
        row = [
            html.escape(str(c.quantity.values)),
            html.escape(str(c.clause.values)),
            format_value(float(c.value), units),
            format_value(float(c.limit), units),
            format_value(float(c.margin), units),
            html.escape(str(c.train.values)),
            _speed(float(c.speed)),
            f'<span class="{verdict}">{verdict}</span>',
        ]
        if compare:
            row += [
                format_value(float(c.intact_value), units),
                format_value(float(c.intact_margin), units),
                format_value(float(c.margin_change), units),
            ]
        rows.append(row)
    return header, rows


def _summary(result: Assessment) -> str:
    sc = result.scenario
    b = sc.bridge
    damage = (
        ", ".join(f"case {d.case} (rate {d.rate:g}, span {d.span})" for d in sc.damage)
        or "none (intact bearings)"
    )
    items = [
        (
            "bridge",
            f"{b.n_spans} simply supported span(s) of {b.span_length_m:g} m "
            f"(girder {b.girder_length_m:g} m), supports: {b.supports}, piers: {b.piers}",
        ),
        (
            "track",
            f"{sc.track.model.value}, rail {sc.track.rail}; track centre {b.track_offset_m:g} m "
            "beside the girder axis",
        ),
        ("bearings", f"law {sc.bearings.law.value}; damage: {damage}"),
        ("structural damping", f"ζ = {100 * b.damping_ratio:.3g} % ({result.damping_source})"),
        (
            "frequencies",
            f"f1 = {result.basis.f1_Hz:.3f} Hz, f3 = {result.basis.f3_Hz:.3f} Hz; "
            f"deck band up to {result.basis.band_max_Hz:.3g} Hz",
        ),
    ]
    return _table(["item", "value"], [[html.escape(k), html.escape(v)] for k, v in items])


def report_html(
    result: Assessment,
    opts: AssessOptions,
    figures: dict[str, bytes],
    intact: Assessment | None = None,
    coupled: list[dict] | None = None,
) -> str:
    """The report page (module docstring)."""
    env, checks = result.envelopes, result.checks
    verdict = checks.attrs["verdict"]
    header, rows = _check_rows(checks)
    modes = structure_modes(result.engine.structure, 8)
    mode_rows = [
        [str(int(m)), f"{float(f):.3f}", html.escape(str(d))]
        for m, f, d in zip(
            modes.mode.values, modes.frequency_Hz.values, modes.description.values, strict=True
        )
    ]
    res_rows = [
        [
            html.escape(r["train"]),
            str(r["order"]),
            f"{r['coach_length_m']:g} m",
            _speed(r["speed"]),
            _speed(r["peak_speed"]),
        ]
        for r in result.resonances
    ]
    sweep = opts.sweep(result.scenario)
    n_speeds = int(np.isfinite(env.deck_acceleration.max("span")).sum())
    figs = "".join(
        f'<figure><img alt="{html.escape(name)}" src="data:image/png;base64,'
        f'{base64.b64encode(png).decode("ascii")}"><figcaption>Figure {i + 1}: '
        f"{html.escape(name.replace('_', ' '))}"
        + (" — dotted: the intact bridge." if intact else ".")
        + "</figcaption></figure>"
        for i, (name, png) in enumerate(figures.items())
    )
    coupled_html = ""
    if coupled:
        keys = list(coupled[0])
        coupled_html = "<h2>Coupled runs (sprung vehicle model)</h2>" + _table(
            keys, [[html.escape(str(r[k])) for k in keys] for r in coupled]
        )
    method = (
        f"Trains: {', '.join(html.escape(str(t)) for t in env.train.values)}. Speeds "
        f"{_speed(sweep.min_speed_m_per_s)} to {_speed(sweep.max_speed_m_per_s)} (1.2 × line speed "
        f"{opts.line_speed(result.scenario):g} km/h) in steps of "
        f"{opts.speed_step_km_per_h:g} km/h, "
        f"refined to {opts.refine_step_km_per_h:g} km/h within one step of every peak: "
        f"{n_speeds} train-speed cases. Moving axle loads on the 3D track–bridge FE model by "
        f"modal superposition ({result.engine.modal.n_modes} vectors: the modes up to "
        f"{result.engine.modal.cutoff_Hz:.3g} Hz and the bearing dampers' static shapes) with a "
        f"static correction, time step {1e3 * result.engine.time_step_s:.3g} ms or less; deck "
        "accelerations filtered to the EN band. Method and limits: docs/assess.md."
    )
    today = _dt.date.today().isoformat()
    verdicts = checks.verdict.values.astype(str)
    n_fail = int(np.sum(verdicts == "fail"))
    n_limits = int(np.isin(verdicts, ["pass", "fail"]).sum())
    seed = result.scenario.run.seed
    modes_table = _table(["mode", "frequency (Hz)", "description"], mode_rows, {1})
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>railbridge dynamic assessment</title><style>{_CSS}</style></head><body>
<h1>Dynamic assessment of a railway bridge (EN 1991-2 §6.4.6, EN 1990 A2.4.4)</h1>
<p class="meta">railbridge {html.escape(__version__)} · {today} · seed {seed}</p>
<div class="banner {verdict}">Verdict: {verdict.upper()} — {n_fail} of {n_limits} limit checks
fail.</div>
<h2>Bridge and scenario</h2>{_summary(result)}
<h2>First modes of the structure</h2>{modes_table}
<h2>Method</h2><p>{method}</p>
<h2>Checks</h2>{_table(header, rows, {2, 3, 4, 8, 9, 10})}
<h2>Envelopes</h2>{figs}
<h2>Resonance speeds v = f1 · D / i</h2>
{_table(["train", "i", "coach length D", "resonance speed", "nearest peak found"], res_rows)}
{coupled_html}
<h2>What this assessment leaves out</h2><ul>
<li>Moving forces carry no vehicle–bridge interaction: the sprung masses of real trains lower
resonant peaks; use <code>--coupled</code> for chosen speeds.</li>
<li>No track irregularity in the sweep; φ'' (EN 1991-2 Annex C) stands for it in the
dynamic-enhancement check.</li>
<li>Twist from the HSLM runs only (not LM71 × Φ, not the track's own twist).</li>
<li>Bearing friction is not modelled; bearing forces are those of the scenario's bearing law.</li>
</ul>
<h2>Scenario (resolved)</h2><pre>{html.escape(scenario_to_toml(result.scenario))}</pre>
</body></html>
"""


def write_assessment(
    out_dir: str | Path,
    result: Assessment,
    opts: AssessOptions,
    intact: Assessment | None = None,
    coupled: list[dict] | None = None,
) -> list[Path]:
    """Write the NetCDF file, the PNG figures and the report (module docstring)."""
    out = Path(out_dir)
    reference = Intact(intact.envelopes, intact.basis) if intact else None
    figures = assessment_figures(result.envelopes, result.basis, reference)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    written = []
    pngs = {}
    for name, fig in figures.items():
        written.append(save_figure(fig, out / "figures" / f"{name}.png"))
        pngs[name] = _png(fig)
    ds = assessment_dataset(result, opts, intact)
    nc, html = (out / name for name in REPORT_FILES)
    with atomic_path(nc) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf")
    written.append(nc)
    with atomic_path(html) as tmp:
        tmp.write_text(report_html(result, opts, pngs, intact, coupled), encoding="utf-8")
    written.append(html)
    return written
