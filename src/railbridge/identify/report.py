"""The identification's text: the verdict, the measured against the fitted modes, the
identifiability map (printed, and written as Markdown and JSON by ``-o DIR``)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from railbridge.bearing.types import DAMAGE_CASES
from railbridge.identify.api import MIN_MODAL_SNR
from railbridge.identify.design import Identifiability
from railbridge.identify.figures import posterior_figure, quasi_static_figure
from railbridge.identify.inverse import INTACT_BELOW
from railbridge.identify.quasistatic import LOWPASS_HZ
from railbridge.outputs import atomic_path
from railbridge.params.units import km_per_h

__all__ = [
    "JSON_VARIABLES",
    "REPORT_FILES",
    "design_lines",
    "identification_json",
    "identification_lines",
    "quasi_static_lines",
    "write_report",
]


def _case_name(case: int) -> str:
    bearing, direction = DAMAGE_CASES[case]
    return f"#{case} ({bearing.value.replace('_', '-')} bearing, {direction.name.lower()})"


def design_lines(design: Identifiability) -> list[str]:
    """The map as a Markdown table: per true case and rate, detected or not and the cases it
    cannot be told apart from."""
    head = "| case | " + " | ".join(f"{r:.0%}" for r in design.rates) + " |"
    lines = [head, "|---|" + "---|" * len(design.rates)]
    for ci, case in enumerate(design.cases):
        cells = []
        for k in range(len(design.rates)):
            if not design.detected[ci, k]:
                cells.append("not detected")
            elif design.confused[ci][k]:
                cells.append("≈ " + ", ".join(f"#{c}" for c in design.confused[ci][k]))
            else:
                cells.append("**identified**")
        lines.append(f"| #{case} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(
        f"Families the channels see: {', '.join(design.seen) or 'none'}; noise-to-signal "
        f"ratio {design.noise_ratio:.3g}. '≈ #k': not identifiable from these channels "
        "against case #k at any of its rates."
    )
    return lines


def identification_lines(ident) -> list[str]:
    """The verdict and the modes, as Markdown."""

    v, m = ident.verdict, ident.measurement
    lines = [f"# Bearing identification: {m.path.name}", ""]
    chans = ", ".join(ch.label for ch in m.channels)
    lines.append(f"Channels: {chans}.")
    left_out = [ch.label for ch in m.channels if ch not in ident.modal_channels]
    if left_out:
        lines.append(
            "Not in the modal analysis (a displacement beside accelerometers, or a free decay "
            f"within {MIN_MODAL_SNR:g} × the noise): " + ", ".join(left_out) + "."
        )
    speed = m.speed_km_per_h or ident.scenario.train.speed_km_per_h
    lines.append(
        f"Free decay from {m.exit_time_s + 0.05:.3f} s to {m.time_s[-1]:.3f} s; train speed "
        f"{speed:g} km/h."
    )
    lines.append("")
    if v.no_evidence is not None:
        lines.append(
            f"**Verdict: no evidence** — {v.no_evidence}. No finding on the bearings: neither "
            "intact nor damaged."
        )
    elif v.intact:
        lines.append(
            f"**Verdict: intact** — P(no damage of {INTACT_BELOW:.0%} or more) = {v.p_intact:.3f}."
        )
    else:
        lo, hi = v.rate_interval
        names = " or ".join(_case_name(c) for c in v.cases)
        lines.append(
            f"**Verdict: damaged** — {names}; rate {v.rate_map:.0%}, "
            f"90 % interval [{lo:.0%}, {hi:.0%}]."
        )
        if len(v.cases) > 1:
            lines.append(
                "These cases are **not identifiable from these channels**: together they hold "
                "90 % of the damaged posterior."
            )
            if ident.separating:
                names = ", ".join(ch.label for ch in ident.separating)
                lines.append(f"One more channel that would tell them apart: {names}.")
            else:
                lines.append("No single added channel would tell them apart.")
        probs = ", ".join(f"#{c} {p:.3f}" for c, p in v.case_probability.items())
        lines.append(f"P(case | damaged): {probs}. P(intact) = {v.p_intact:.3g}.")
        if ident.pairs is not None:
            pv = ident.pairs
            (la, ha), (lb, hb) = pv.rate_interval
            a, b = pv.pair
            lines.append(
                f"Two damaged bearings: P = {pv.p_two:.3f} against one. Most probable pair "
                f"#{a} at {pv.rate_map[0]:.0%} [{la:.0%}, {ha:.0%}] with #{b} at "
                f"{pv.rate_map[1]:.0%} [{lb:.0%}, {hb:.0%}] (P {pv.pair_probability:.2f} "
                "of the two-damage mass)."
            )
    lines += ["", "| measured f (Hz) | ζ (%) | energy share | family |", "|---|---|---|---|"]
    for mode, fam in zip(ident.modes, ident.matched_families(), strict=True):
        lines.append(
            f"| {mode.frequency_Hz:.3f} ± {mode.frequency_sd_Hz:.3f} | "
            f"{100 * mode.damping_ratio:.2f} ± {100 * mode.damping_sd:.2f} | "
            f"{mode.energy_share:.3f} | {fam or 'spurious'} |"
        )
    if not ident.modes:
        lines.append("| (no stable mode in the free decay) | | | |")
    lines += quasi_static_lines(ident)
    lines += ["", "## Identifiability of these channels", ""]
    lines += design_lines(ident.design)
    return lines


def quasi_static_lines(ident) -> list[str]:
    """The amplitudes of the displacement and force channels against the intact bridge and
    the verdict's hypothesis (none: a line saying what was not measured)."""
    qs = ident.quasi_static
    if qs is None:
        return [
            "",
            "No displacement or force channel covers the passage: the quasi-static features "
            "(the response to the train's weight) are not used.",
        ]
    if not qs.used:
        return ["", f"Quasi-static features not used: {qs.rejected}."]
    best = ident.best()
    s = float(qs.scale[best])
    fitted = qs.fitted(best)
    lines = [
        "",
        f"## Quasi-static features (low-passed at {LOWPASS_HZ:g} Hz, {qs.passage.axle_loads_N.size}"
        f" axles at {km_per_h(qs.passage.speed_m_per_s):g} km/h)",
        "",
        f"Amplitude against the intact prediction; the verdict's hypothesis with the train's "
        f"weight scaled by s = {s:.3f}.",
        "",
        "| channel | measured | intact | verdict's hypothesis |",
        "|---|---|---|---|",
    ]
    for i, ch in enumerate(qs.channels):
        a, sd = qs.features.amplitude[i], qs.features.noise_sd[i]
        lines.append(f"| {ch.label} | {a:.3f} ± {sd:.3f} | 1 | {fitted[i]:.3f} |")
    return lines


#: Units and long name of every field of identification.json (its ``variables`` entry,
#: the CF attributes of a JSON document): ``a.b`` is field b of the table (or of each
#: record of the list) a.
JSON_VARIABLES: dict[str, tuple[str, str]] = {
    "measurement": ("1", "the measurement file"),
    "channels": ("1", "channels used: variable[span or bearing]"),
    "verdict": ("1", "intact | damaged | no evidence"),
    "no_evidence": ("1", "why the record carries no evidence (null: it does)"),
    "intact": ("1", "true: the intact bridge explains the record"),
    "p_intact": ("1", "posterior probability of the intact bridge"),
    "cases": ("1", "damage cases (seed Table 3) in the reported set"),
    "case_probability": ("1", "posterior probability of each damage case, by case number"),
    "rate_map": ("1", "most probable damage rate (mu, seed eq 11)"),
    "rate_interval": ("1", "95 % credible interval of the damage rate"),
    "modes": ("1", "identified modes of the free vibration"),
    "modes.frequency_Hz": ("Hz", "natural frequency"),
    "modes.damping_ratio": ("1", "modal damping ratio"),
    "modes.frequency_sd_Hz": ("Hz", "standard deviation of the frequency"),
    "modes.damping_sd": ("1", "standard deviation of the damping ratio"),
    "modes.energy_share": ("1", "share of the record's energy"),
    "modes.family": ("1", "mode family matched in the model (e.g. vertical 1)"),
    "quasi_static": ("1", "the quasi-static features used (null: none)"),
    "quasi_static.channels": ("1", "channels of the quasi-static features"),
    "quasi_static.amplitude": ("N | m (by channel)", "feature amplitude per channel"),
    "quasi_static.amplitude_sd": ("N | m (by channel)", "noise standard deviation"),
    "quasi_static.predicted_at_verdict": ("N | m (by channel)", "amplitude the verdict predicts"),
    "two_damages": ("1", "two damaged bearings weighed against one (null: not asked)"),
    "two_damages.p_two": ("1", "posterior probability of two damaged bearings"),
    "two_damages.pair": ("1", "the most probable pair of damage cases"),
    "two_damages.rate_map": ("1", "most probable rate of each of the pair"),
    "two_damages.rate_interval": ("1", "95 % credible interval of each rate of the pair"),
    "posterior": ("1", "posterior over (case, rate)"),
    "posterior.cases": ("1", "damage cases, rows of probability"),
    "posterior.rates": ("1", "damage rates, columns of probability"),
    "posterior.probability": ("1", "posterior probability of (case, rate)"),
    "posterior.intact": ("1", "posterior probability of the intact bridge"),
    "variables": ("1", "units and long name of every field"),
}


def identification_json(ident) -> dict:
    """The identification as a JSON document, with the units and long name of every field
    (``variables``, :data:`JSON_VARIABLES`)."""
    return {
        **_identification_fields(ident),
        "variables": {k: {"units": u, "long_name": n} for k, (u, n) in JSON_VARIABLES.items()},
    }


def _identification_fields(ident) -> dict:
    v = ident.verdict
    return {
        "measurement": str(ident.measurement.path),
        "channels": [ch.label for ch in ident.measurement.channels],
        "verdict": "no evidence"
        if v.no_evidence is not None
        else ("intact" if v.intact else "damaged"),
        "no_evidence": v.no_evidence,
        "intact": v.intact,
        "p_intact": None if v.no_evidence is not None else v.p_intact,
        "cases": list(v.cases),
        "case_probability": {str(k): p for k, p in v.case_probability.items()},
        "rate_map": v.rate_map,
        "rate_interval": list(v.rate_interval),
        "modes": [
            {
                "frequency_Hz": m.frequency_Hz,
                "damping_ratio": m.damping_ratio,
                "frequency_sd_Hz": m.frequency_sd_Hz,
                "damping_sd": m.damping_sd,
                "energy_share": m.energy_share,
                "family": fam,
            }
            for m, fam in zip(ident.modes, ident.matched_families(), strict=True)
        ],
        "quasi_static": None
        if ident.quasi_static is None or not ident.quasi_static.used
        else {
            "channels": [ch.label for ch in ident.quasi_static.channels],
            "amplitude": ident.quasi_static.features.amplitude.tolist(),
            "amplitude_sd": ident.quasi_static.features.noise_sd.tolist(),
            "predicted_at_verdict": ident.quasi_static.fitted(ident.best()).tolist(),
        },
        "two_damages": None
        if ident.pairs is None
        else {
            "p_two": ident.pairs.p_two,
            "pair": list(ident.pairs.pair),
            "rate_map": list(ident.pairs.rate_map),
            "rate_interval": [list(i) for i in ident.pairs.rate_interval],
        },
        "posterior": {
            "cases": list(ident.posterior.cases),
            "rates": np.asarray(ident.posterior.rates).tolist(),
            "probability": np.asarray(ident.posterior.probability).tolist(),
            "intact": ident.posterior.intact,
        },
    }


#: Every file :func:`write_report` may write into its folder.
REPORT_FILES = ("identification.md", "identification.json", "posterior.png", "quasi_static.png")


def write_report(ident, out_dir: Path) -> list[Path]:
    """identification.md, identification.json, posterior.png (and quasi_static.png when a
    displacement or force channel covers the passage) in ``out_dir``."""

    out_dir.mkdir(parents=True, exist_ok=True)
    md, js, png, qs = (out_dir / n for n in REPORT_FILES)
    with atomic_path(md) as tmp:
        Path(tmp).write_text("\n".join([*identification_lines(ident), ""]), encoding="utf-8")
    with atomic_path(js) as tmp:
        Path(tmp).write_text(json.dumps(identification_json(ident), indent=1), encoding="utf-8")
    posterior_figure(ident, png)
    out = [md, js, png]
    if ident.quasi_static is not None and ident.quasi_static.used:
        out.append(quasi_static_figure(ident, qs))
    return out
