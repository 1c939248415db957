"""``railbridge plot``: the PNG figures of a result file."""

from __future__ import annotations

from pathlib import Path

import click

from railbridge.cli_errors import guard
from railbridge.errors import InputError

__all__ = ["plot"]


@click.command()
@click.argument("result", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--out-dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("railbridge-plots"),
    show_default=True,
    help="Folder for the PNGs.",
)
@guard
def plot(result: Path, out_dir: Path) -> None:
    """PNG figures (mid-span histories and spectra, wheel-rail forces, carbody) of RESULT."""
    from railbridge.outputs import prepare_out_dir
    from railbridge.plot.results import plot_result
    from railbridge.results import read_result, schema_problems

    if not result.exists():
        raise InputError(f"{result}: result file not found")
    try:
        ds = read_result(result)
    except (OSError, ValueError) as exc:
        raise InputError(f"{result}: not a railbridge result file ({exc})") from None
    problems = schema_problems(ds)
    if "railbridge_version" not in ds.attrs:
        raise InputError(
            f"{result}: not a railbridge result file (no railbridge_version attribute; "
            f"{len(problems)} departures from the result schema, e.g. {problems[0]})"
        )
    if problems:
        more = f" and {len(problems) - 3} more" if len(problems) > 3 else ""
        raise InputError(
            f"{result}: the result file breaks the result schema: " + "; ".join(problems[:3]) + more
        )
    prepare_out_dir(out_dir)
    for path in plot_result(ds, out_dir):
        click.echo(f"wrote {path}")
