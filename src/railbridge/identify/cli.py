"""``railbridge identify``: which bearing is damaged, in which direction, how much."""

from __future__ import annotations

from pathlib import Path

import click

from railbridge.cli_errors import guard
from railbridge.errors import InputError

__all__ = ["identify"]

_DEFAULT_DESIGN = "bridge_midspan_vertical_acceleration[1],bridge_midspan_lateral_acceleration[1]"


def _design(scenario, channels: str, noise_ratio: float, speed: float | None) -> list[str]:
    from railbridge.identify.api import design_channels, hypothesis_table
    from railbridge.identify.design import sensor_map
    from railbridge.identify.quasistatic import passage_of
    from railbridge.identify.report import design_lines
    from railbridge.identify.table import CHANNEL_VARIABLES

    chans = design_channels([c.strip() for c in channels.split(",") if c.strip()])
    for ch in chans:
        if ch.variable not in CHANNEL_VARIABLES:
            raise InputError(
                f"--channels: {ch.variable!r} is not a channel; allowed: "
                + ", ".join(CHANNEL_VARIABLES)
            )
    table = hypothesis_table(scenario, speed)
    labels = table.basis.structure.bearing_labels
    for ch in chans:
        if ch.variable in ("bearing_force", "bearing_deformation") and ch.index not in labels:
            raise InputError(
                f"--channels: bearing {ch.index!r} unknown; allowed: " + ", ".join(labels)
            )
    # the quasi-static part: the weight of the scenario's train, at its speed
    passage = passage_of(table.basis.scenario, 0.0, speed, None)
    design = sensor_map(table, chans, noise_ratio=noise_ratio, passage=passage)
    head = [f"Identifiability map: {', '.join(ch.label for ch in chans)}", ""]
    return head + design_lines(design)


@click.command("identify")
@click.argument("measurement", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--scenario",
    "scenario_path",
    type=click.Path(dir_okay=False, path_type=Path),
    help="The bridge as designed (its [[damage]] is ignored) [default: the built-in scenario].",
)
@click.option(
    "-o",
    "--out-dir",
    type=click.Path(file_okay=False, path_type=Path),
    help="Write identification.md, identification.json, posterior.png (and quasi_static.png) here.",
)
@click.option(
    "--pairs",
    is_flag=True,
    help="Also weigh two damaged bearings against one (every pair of cases; ~1 min more).",
)
@click.option(
    "--modal-only",
    is_flag=True,
    help="Leave out the displacement and force channels' response to the train's weight.",
)
@click.option(
    "--design", is_flag=True, help="Print the identifiability map of --channels and exit."
)
@click.option(
    "--channels",
    default=_DEFAULT_DESIGN,
    show_default=True,
    help="(--design) Sensor set: variable[span or bearing label], comma-separated.",
)
@click.option(
    "--noise-ratio",
    type=click.FloatRange(0.0, 1.0),
    default=0.05,
    show_default=True,
    help="(--design) Sensor noise over the free decay's RMS (a displacement or force "
    "channel: also over its RMS during the passage).",
)
@guard
def identify(
    measurement: Path | None,
    scenario_path: Path | None,
    out_dir: Path | None,
    pairs: bool,
    modal_only: bool,
    design: bool,
    channels: str,
    noise_ratio: float,
) -> None:
    """Identify a bearing damage from MEASUREMENT (a NetCDF file of result variables).

    The modes of the free vibration after the train has left, and the displacement and
    force channels' low-passed response to the train's weight, are compared with every
    damage case of seed Table 3 at rates 0-90 % (docs/identify.md).
    """
    from railbridge.params import load_scenario

    if design and measurement is not None:
        raise InputError(
            "identify: give MEASUREMENT or --design, not both (a measurement's report has the "
            "map of its own channels; --design maps the channels of --channels)"
        )
    from railbridge.solver.setup import refuse_several_trains

    sc = load_scenario(scenario_path)
    refuse_several_trains(sc, "railbridge identify")
    if design:
        for line in _design(sc, channels, noise_ratio, None):
            click.echo(line)
        return
    if measurement is None:
        raise InputError("identify: give a MEASUREMENT file, or --design for the map")
    from railbridge.identify.api import identify as run_identify
    from railbridge.identify.measurement import read_measurement
    from railbridge.identify.report import REPORT_FILES, identification_lines, write_report

    meas = read_measurement(measurement)
    if out_dir is not None:  # before any work: no report file may replace an input
        from railbridge.outputs import check_output_names

        check_output_names(out_dir, REPORT_FILES)
    result = run_identify(meas, sc, pairs=pairs, quasi_static=not modal_only)
    for line in identification_lines(result):
        click.echo(line)
    if meas.ignored:
        click.echo(f"(ignored {len(meas.ignored)} variables that are not channels)", err=True)
    if out_dir is not None:
        for path in write_report(result, out_dir):
            click.echo(f"wrote {path}", err=True)
