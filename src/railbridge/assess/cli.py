"""``railbridge assess``: the EN 1991-2 dynamic analysis of a bridge (docs/assess.md)."""

from __future__ import annotations

import tomllib
from dataclasses import replace
from pathlib import Path

import click

from railbridge.assess import en_rules
from railbridge.assess.assessment import DEFAULT_TRAINS, AssessOptions
from railbridge.cli_errors import guard
from railbridge.errors import InputError

__all__ = ["assess"]

_MAX_STEP_KM_PER_H = 10.0  # EN 1991-2 6.4.6.2: "small steps"; the bound
_MAX_REFINE_KM_PER_H = 2.0


def _list(value: str | None) -> tuple[str, ...]:
    return tuple(v.strip() for v in (value or "").split(",") if v.strip())


def _speeds(value: str | None) -> tuple[float, ...]:
    try:
        speeds = tuple(float(v) for v in _list(value))
    except ValueError:
        raise InputError(f"--coupled {value!r}: allowed: speeds in km/h, e.g. 300,350") from None
    if any(not 0 < v <= 600 for v in speeds):
        raise InputError(f"--coupled {value!r}: allowed: speeds in (0, 600] km/h")
    return speeds


def _damping_given(scenario: Path | None) -> bool:
    """Whether the scenario file sets ``[bridge] damping_ratio`` itself."""
    if scenario is None:
        return False
    with open(scenario, "rb") as fh:
        data = tomllib.load(fh)
    return "damping_ratio" in data.get("bridge", {})


def _check(opts: AssessOptions) -> None:
    if not 0 < opts.speed_step_km_per_h <= _MAX_STEP_KM_PER_H:
        raise InputError(
            f"--speed-step-km-per-h {opts.speed_step_km_per_h:g}: allowed: 0 < step <= "
            f"{_MAX_STEP_KM_PER_H:g} (EN 1991-2 6.4.6.2 asks for small steps)"
        )
    if not 0 < opts.refine_step_km_per_h <= min(_MAX_REFINE_KM_PER_H, opts.speed_step_km_per_h):
        raise InputError(
            f"--refine-step-km-per-h {opts.refine_step_km_per_h:g}: allowed: 0 < step <= "
            f"{_MAX_REFINE_KM_PER_H:g} and <= --speed-step-km-per-h"
        )
    if opts.damping_ratio is not None and not 0 <= opts.damping_ratio < 0.2:
        raise InputError(f"--damping-ratio {opts.damping_ratio:g}: allowed: 0 <= ratio < 0.2")
    v = opts.line_speed_km_per_h
    if v is not None and not 0 < v <= 600:
        raise InputError(f"--line-speed-km-per-h {v:g}: allowed: 0 < speed <= 600 km/h")
    if not 0 < opts.alpha <= 2:
        raise InputError(f"--alpha {opts.alpha:g}: allowed: 0 < alpha <= 2 (EN: 0.75 … 1.46)")


@click.command()
@click.argument("scenario", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    "out_dir",
    type=click.Path(path_type=Path),
    default=Path("railbridge-assessment"),
    show_default=True,
    help="Output folder: report.html, assessment.nc, figures/, cases/.",
)
@click.option(
    "--trains",
    default=",".join(DEFAULT_TRAINS),
    show_default=True,
    help="Trains: HSLM-A names, library vehicles, vehicle files (comma-separated).",
)
@click.option(
    "--line-speed-km-per-h",
    type=float,
    default=None,
    help="Line's maximum speed; the sweep goes to 1.2 × it [default: the scenario's train speed].",
)
@click.option("--min-speed-km-per-h", type=float, default=144.0, show_default=True)
@click.option("--speed-step-km-per-h", type=float, default=10.0, show_default=True)
@click.option(
    "--refine-step-km-per-h",
    type=float,
    default=2.0,
    show_default=True,
    help="Step within one coarse step of every peak.",
)
@click.option(
    "--material",
    type=click.Choice([m.value for m in en_rules.BridgeMaterial]),
    default="prestressed_concrete",
    show_default=True,
    help="Deck material for the EN 1991-2 Table 6.6 damping.",
)
@click.option(
    "--damping-ratio",
    type=float,
    default=None,
    help="Structural damping ratio [default: the scenario file's bridge.damping_ratio "
    "if it sets one, else EN Table 6.6].",
)
@click.option(
    "--interaction-damping",
    is_flag=True,
    help="Add Δζ of EN 1991-2 eq. (6.13) (spans < 30 m) for vehicle-bridge interaction.",
)
@click.option(
    "--maintenance",
    type=click.Choice([m.value for m in en_rules.TrackMaintenance]),
    default="careful",
    show_default=True,
    help="Track maintenance: Φ2 and φ''/2, or Φ3 and φ''.",
)
@click.option(
    "--alpha", type=float, default=1.0, show_default=True, help="LM71 classification factor α."
)
@click.option(
    "--track-kind",
    type=click.Choice(["ballasted", "direct"]),
    default=None,
    help="Deck acceleration limit 3.5 or 5 m/s² [default: from track.model].",
)
@click.option(
    "--compare-intact",
    is_flag=True,
    help="Also sweep the bridge with the damage removed and report the changes.",
)
@click.option(
    "--coupled",
    "coupled",
    default=None,
    metavar="SPEEDS",
    help="Also run the scenario's own train, coupled, at these speeds (km/h).",
)
@click.option(
    "--workers",
    type=click.IntRange(1, 512),
    default=1,
    show_default=True,
    help="Dask workers (1: in this process).",
)
@click.option("--scheduler", default=None, metavar="ADDRESS", help="An existing Dask cluster.")
@click.option("-q", "--quiet", is_flag=True, help="No progress bar.")
@guard
def assess(
    scenario,
    out_dir,
    trains,
    line_speed_km_per_h,
    min_speed_km_per_h,
    speed_step_km_per_h,
    refine_step_km_per_h,
    material,
    damping_ratio,
    interaction_damping,
    maintenance,
    alpha,
    track_kind,
    compare_intact,
    coupled,
    workers,
    scheduler,
    quiet,
) -> None:
    """EN 1991-2 dynamic analysis of SCENARIO's bridge (default: the built-in case).

    Every train at every speed from --min-speed-km-per-h to 1.2 × the line speed, moving
    forces on the scenario's 3D structure (its damage included) by modal superposition;
    envelopes, EN 1990 A2.4.4 checks and an HTML report in the output folder.
    """
    from railbridge.assess.report import REPORT_FILES
    from railbridge.outputs import check_output_names
    from railbridge.params import load_scenario
    from railbridge.solver.setup import refuse_several_trains

    if scenario is not None and not scenario.exists():
        raise InputError(f"{scenario}: scenario file not found")
    opts = AssessOptions(
        trains=_list(trains),
        line_speed_km_per_h=line_speed_km_per_h,
        min_speed_km_per_h=min_speed_km_per_h,
        speed_step_km_per_h=speed_step_km_per_h,
        refine_step_km_per_h=refine_step_km_per_h,
        material=en_rules.BridgeMaterial(material),
        damping_ratio=damping_ratio,
        interaction_damping=interaction_damping,
        maintenance=en_rules.TrackMaintenance(maintenance),
        alpha=alpha,
        ballasted=None if track_kind is None else track_kind == "ballasted",
    )
    _check(opts)
    if not opts.trains:
        raise InputError("--trains: allowed: one or more train names or vehicle files")
    sc = load_scenario(scenario)
    refuse_several_trains(sc, "railbridge assess")  # before any output folder is made
    check_output_names(out_dir, REPORT_FILES)  # the inputs read so far may not be replaced
    top = 1.2 * opts.line_speed(sc)
    if not 0 < opts.min_speed_km_per_h < top:
        raise InputError(
            f"--min-speed-km-per-h {opts.min_speed_km_per_h:g}: allowed: 0 < min < 1.2 × line "
            f"speed = {top:g} km/h"
        )
    coupled_speeds = _speeds(coupled)
    if compare_intact and not sc.damage:
        raise InputError("--compare-intact: the scenario has no [[damage]] entry to remove")
    given = _damping_given(scenario)
    result = _run(
        sc, opts, out_dir, given, workers, scheduler, quiet, "damaged" if sc.damage else ""
    )
    intact = None
    if compare_intact:
        from railbridge.assess.assessment import compare_checks
        from railbridge.assess.assessment import intact as intact_of

        intact = _run(intact_of(sc), opts, out_dir, given, workers, scheduler, quiet, "intact")
        result = replace(result, checks=compare_checks(result.checks, intact.checks))
    rows = (
        _coupled(result, coupled_speeds, out_dir, workers, scheduler, quiet)
        if coupled_speeds
        else None
    )
    from railbridge.assess.report import write_assessment

    for path in write_assessment(out_dir, result, opts, intact, rows):
        click.echo(f"wrote {path}")
    click.echo(_summary_line(result))


def _run(sc, opts, out_dir, given, workers, scheduler, quiet, what):
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from railbridge.assess.assessment import run_assessment

    bar = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total} trains"),
        TimeElapsedColumn(),
        disable=quiet,
        transient=True,
    )
    with bar:
        task = bar.add_task(f"assessing {what}".strip(), total=None)

        def start(total: int, cached: int) -> None:
            bar.update(task, total=total, completed=cached)
            if cached:
                bar.console.print(f"{cached} of {total} trains from the cache in {out_dir}/cases")

        def done(label: str) -> None:
            bar.update(task, advance=1, description=f"assessing {what} {label}".strip())

        return run_assessment(
            sc,
            opts,
            out_dir,
            damping_given=given,
            workers=workers,
            scheduler=scheduler,
            on_start=start,
            on_done=done,
        )


def _coupled(result, speeds, out_dir, workers, scheduler, quiet) -> list[dict]:
    """Coupled runs of the scenario's own train at ``speeds`` (a study in OUT/coupled), with
    the fast path's moving forces of the same train beside them
    (:func:`railbridge.assess.coupled.compare_coupled`)."""
    from railbridge.assess.coupled import compare_coupled, comparison_rows
    from railbridge.study.api import run_study
    from railbridge.study.plan import plan_from_base
    from railbridge.study.spec import spec_from_dict

    base = result.scenario
    spec = spec_from_dict(
        {
            "schema_version": 1,
            "name": "coupled",
            "parameters": {"train.speed_km_per_h": list(speeds)},
            "mode": "grid",
        }
    )
    plan = plan_from_base(spec, base, source="--coupled")
    click.echo(
        f"coupled: {len(speeds)} run(s) of {base.train.model.value} "
        f"{base.train.vehicle if isinstance(base.train.vehicle, str) else 'vehicle file'}",
        err=True,
    )
    report = run_study(
        plan,
        Path(out_dir) / "coupled",
        workers=max(workers, 1),
        scheduler=scheduler,
        use_dask=workers > 1 or scheduler is not None,
    )
    if report.outcome.failed:
        raise InputError("--coupled: " + "; ".join(report.outcome.failed.values()))
    return comparison_rows(compare_coupled(result, report.combined, speeds))


def _summary_line(result) -> str:
    checks = result.checks
    fails = [
        str(q)
        for q, v in zip(checks.quantity.values, checks.verdict.values, strict=True)
        if v == "fail"
    ]
    return f"verdict: {checks.attrs['verdict']}" + (f" ({'; '.join(fails)})" if fails else "")
