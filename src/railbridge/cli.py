"""The ``railbridge`` command line: a thin layer over the Python API.

Bad input (scenario or options) prints one line naming the file or option, the key, the value
and what is allowed, and exits with status 2. Numerical failures exit with status 1.
"""

from __future__ import annotations

import dataclasses
import enum
import math
import typing
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from railbridge import __version__
from railbridge.cli_errors import RailbridgeGroup, guard, raise_if_interrupted
from railbridge.errors import InputError

__all__ = ["main"]


class _CommaList(click.ParamType):
    """A comma-separated list, e.g. ``0,0.2,0.4`` or ``loop,linear``."""

    name = "LIST"

    def __init__(self, item: Callable[[str], Any], what: str) -> None:
        self.item = item
        self.what = what

    def convert(self, value: Any, param: Any, ctx: Any) -> tuple[Any, ...]:
        if isinstance(value, tuple):
            return value
        try:
            return tuple(self.item(v.strip()) for v in str(value).split(",") if v.strip())
        except ValueError:
            self.fail(f"{value!r} is not a comma-separated list of {self.what}", param, ctx)


def _option_name(field: str) -> str:
    return "--" + field.replace("_", "-")


def setup_options(setup_cls: type) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Add one ``--field-name`` option per field of a frozen setup dataclass.

    Options default to "not given", so the dataclass default (shown in ``--help``) applies and
    the command passes only what the user set.
    """
    hints = typing.get_type_hints(setup_cls)
    defaults = setup_cls()

    def decorate(func: Callable[..., Any]) -> Callable[..., Any]:
        for field in reversed(dataclasses.fields(setup_cls)):
            hint = hints[field.name]
            default = getattr(defaults, field.name)
            if isinstance(hint, type) and issubclass(hint, enum.Enum):
                kind: Any = click.Choice([m.value for m in hint])
                shown = default.value
            elif typing.get_origin(hint) is tuple:
                item = typing.get_args(hint)[0]
                if isinstance(item, type) and issubclass(item, enum.Enum):
                    kind = _CommaList(item, "|".join(m.value for m in item))
                    shown = ",".join(v.value for v in default)
                else:
                    kind = _CommaList(float, "numbers")
                    shown = ",".join(f"{v:g}" for v in default)
            else:
                kind = hint
                shown = default
            func = click.option(
                _option_name(field.name),
                field.name,
                type=kind,
                default=None,
                help=f"[default: {shown}]",
            )(func)
        return func

    return decorate


def _build_setup(setup_cls: type, given: dict[str, Any]) -> Any:
    """The setup with the user's options applied; a bad value is an input error."""
    hints = typing.get_type_hints(setup_cls)
    changes = {}
    for name, value in given.items():
        if value is None:
            continue
        hint = hints[name]
        if isinstance(hint, type) and issubclass(hint, enum.Enum):
            value = hint(value)
        changes[name] = value
    try:
        return setup_cls(**changes) if changes else setup_cls()
    except ValueError as exc:
        message = str(exc)
        for field in dataclasses.fields(setup_cls):
            if message.startswith(field.name + " "):
                message = _option_name(field.name) + message[len(field.name) :]
        raise InputError(message) from None


def _print_table(df: Any) -> None:
    click.echo(df.to_string(index=False, float_format=lambda v: f"{v:.6g}"))


_OUT_DIR = click.option(
    "-o",
    "--out-dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("railbridge-output"),
    show_default=True,
    help="Folder for the PNG and CSV files.",
)


class _LazyGroup(RailbridgeGroup):
    """The top-level group: the feature commands (study, assess, identify) are imported when
    they are run, not when the command line starts, so that ``railbridge --help`` and the
    light commands answer at once. Their one-line help is given here, checked against each
    command's own by tests/unit/cli/test_cli.py."""

    #: name -> (module, attribute, one-line help)
    lazy: typing.ClassVar[dict[str, tuple[str, str, str]]] = {
        "study": (
            "railbridge.study.cli",
            "study",
            "Parameter studies: single- and multi-point bearing damage sweeps (seed §5).",
        ),
        "assess": (
            "railbridge.assess.cli",
            "assess",
            "EN 1991-2 dynamic analysis of SCENARIO's bridge (default: the built-in case).",
        ),
        "identify": (
            "railbridge.identify.cli",
            "identify",
            "Identify a bearing damage from MEASUREMENT (a NetCDF file of result variables).",
        ),
    }

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted({*super().list_commands(ctx), *self.lazy})

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name in self.lazy and name not in self.commands:
            import importlib

            module, attribute, _ = self.lazy[name]
            self.add_command(getattr(importlib.import_module(module), attribute), name)
        return super().get_command(ctx, name)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = []
        for name in self.list_commands(ctx):
            limit = formatter.width - 6 - len(name)  # as click's own help listing
            if name in self.lazy and name not in self.commands:
                stand_in = click.Command(name, help=self.lazy[name][2])  # shortened alike
                rows.append((name, stand_in.get_short_help_str(limit)))
            else:
                cmd = self.get_command(ctx, name)
                if cmd is not None and not cmd.hidden:
                    rows.append((name, cmd.get_short_help_str(limit)))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


@click.group(
    name="railbridge", cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]}
)
@click.version_option(__version__, prog_name="railbridge")
def main() -> None:
    """railbridge: a high-speed train crossing a railway bridge with damaged bearings."""


class _ByteSize(click.ParamType):
    """A memory size: bytes, or a number with a unit, e.g. ``8GiB``, ``500MB``, ``2e9``."""

    name = "SIZE"
    _UNITS: typing.ClassVar[dict[str, float]] = {
        **{"": 1, "b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12},
        **{"kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40},
    }

    def convert(self, value: Any, param: Any, ctx: Any) -> float:
        if isinstance(value, float):
            return value
        text = str(value).strip().lower().replace(" ", "")
        number = text.rstrip("kmgtib")
        unit = text[len(number) :]
        try:
            size = float(number) * self._UNITS[unit]
        except (ValueError, KeyError):
            self.fail(f"{value!r}: allowed: a size such as 8GiB, 500MB or 2e9 (bytes)", param, ctx)
        if not (size > 0 and size < float("inf")):
            self.fail(f"{value!r}: allowed: a finite size > 0", param, ctx)
        return size


_MAX_MEMORY = click.option(
    "--max-memory",
    type=_ByteSize(),
    default=None,
    help="Refuse a run whose estimated peak memory exceeds SIZE, e.g. 8GiB "
    "[default: half of this machine's memory].",
)

#: Runs estimated to take longer than this many steps print their estimate first.
_LONG_RUN_STEPS = 50_000


def _describe_estimate(estimate: Any) -> str:
    from railbridge.cost import format_bytes

    return (
        f"{estimate.plan.n_steps:,} steps, ≈ {estimate.n_dofs:,} structural DOFs, peak memory "
        f"≈ {format_bytes(estimate.memory_bytes)} (estimate)"
    )


def _preflight(sc: Any, source: Path | None, max_memory: float | None) -> Any:
    """The run's checks and estimate; an error line names the scenario file."""
    from railbridge.solver.preflight import preflight

    try:
        return preflight(sc, max_memory_bytes=max_memory)
    except InputError as exc:
        raise InputError(f"{source or '<built-in default>'}: {exc}") from None


def _train_summary(sc: Any) -> str:
    """``8 x full``, or the name of a train of axle loads (HSLM-A, a file), whose length is
    its own and not ``n_cars``."""
    from railbridge.vehicle.catalog import vehicle_kind

    vehicle = sc.train.vehicle
    if sc.train.model.value == "moving_force" and vehicle_kind(vehicle) == "moving_force":
        name = vehicle if isinstance(vehicle, str) else getattr(vehicle, "name", "from a file")
        return f"the moving-force train {name}"
    return f"{sc.train.n_cars} x {sc.train.model.value}"


def _percent(rate: float) -> str:
    """A damage rate in %, rounded down to 0.1 %: 0.999999 is 99.9 %, never 100 %."""
    return f"{math.floor(rate * 1000) / 10:g}%"


def _announce_compilation() -> None:
    """One line before a first run after an install, while numba compiles the kernels."""
    from railbridge.kernel_cache import cold_kernel_sources

    if cold_kernel_sources():
        click.echo(
            "first run after an install: numba compiles the kernels this run needs (a few "
            "seconds before the progress bar; later runs load them from its cache)",
            err=True,
        )


@main.command()
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path),
    default=Path("railbridge-results.nc"),
    show_default=True,
    help="Result file (NetCDF): a new path or a regular file that is not the scenario.",
)
@click.option(
    "--from",
    "from_result",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Re-run the case a result file stores (instead of SCENARIO).",
)
@_MAX_MEMORY
@click.option("--quiet", is_flag=True, help="No progress bar.")
@guard
def run(
    scenario: Path | None,
    output: Path,
    from_result: Path | None,
    max_memory: float | None,
    quiet: bool,
) -> None:
    """Run the coupled train-track-bridge simulation of SCENARIO (default: built-in case)."""
    # the light imports first: a bad scenario is refused before the solver is imported
    from railbridge.outputs import atomic_path, check_output_path
    from railbridge.params import load_scenario

    if from_result is not None and scenario is not None:
        raise InputError("give SCENARIO or --from RESULT, not both")
    check_output_path(output, inputs=[scenario, from_result], what="result")
    sc = _stored_scenario(from_result) if from_result is not None else load_scenario(scenario)
    scenario = scenario or from_result
    estimate = _preflight(sc, scenario, max_memory)
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from railbridge.indicators import indicator_table
    from railbridge.results import write_result
    from railbridge.solver.run import run_scenario

    click.echo(
        f"scenario {scenario or '<built-in default>'}: {_train_summary(sc)} at "
        f"{sc.train.speed_km_per_h:g} km/h, track {sc.track.model.value}, "
        f"{sc.bridge.n_spans} span(s), damage: "
        + (", ".join(f"#{d.case} {_percent(d.rate)}" for d in sc.damage) or "none"),
        err=True,
    )
    if estimate.plan.n_steps > _LONG_RUN_STEPS:
        click.echo(f"a long run: {_describe_estimate(estimate)}", err=True)
    _announce_compilation()
    # the result's temporary file is opened before the run: a folder that cannot take it
    # fails now, not after the simulation
    with (
        atomic_path(output) as tmp,
        Progress(
            TextColumn("[progress.description]{task.description}"),
            BarColumn(),
            TextColumn("{task.completed}/{task.total} steps"),
            TimeRemainingColumn(),
            disable=quiet,
            transient=True,
        ) as bar,
    ):
        task = bar.add_task("integrating", total=None)

        def progress(step: int, total: int) -> None:
            raise_if_interrupted()
            bar.update(task, completed=step, total=total)

        ds = run_scenario(sc, progress=progress, max_memory_bytes=max_memory)
        write_result(ds, tmp, atomic=False)
    click.echo(indicator_table(ds))
    for warning in filter(None, ds.attrs.get("validity_warnings", "").split("\n")):
        click.echo(f"warning: {warning}", err=True)
    click.echo(f"wrote {output}")


@main.command()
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


@main.command()
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option(
    "-n",
    "--n-modes",
    type=click.IntRange(1, 200),
    default=12,
    show_default=True,
    help="Number of modes.",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Also write frequencies, descriptions and energy shares to this NetCDF file.",
)
@guard
def modes(scenario: Path | None, n_modes: int, output: Path | None) -> None:
    """Natural frequencies and mode descriptions of the track-bridge structure."""
    from railbridge.outputs import atomic_path, check_output_path
    from railbridge.params import load_scenario, scenario_to_toml
    from railbridge.solver.preflight import check_structure_size
    from railbridge.structure.model import build_structure, structure_modes

    if output is not None:
        check_output_path(output, inputs=[scenario], what="modes")
    sc = load_scenario(scenario)
    try:
        check_structure_size(sc)
    except InputError as exc:
        raise InputError(f"{scenario or '<built-in default>'}: {exc}") from None
    structure = build_structure(sc)
    ds = structure_modes(structure, n_modes)
    click.echo(
        f"{structure.n_dofs} DOFs; damage: "
        + (", ".join(f"#{d.case} {d.rate:.0%} (span {d.span})" for d in sc.damage) or "none")
    )
    for mode, freq, text in zip(
        ds.mode.values, ds.frequency_Hz.values, ds.description.values, strict=True
    ):
        click.echo(f"{mode:3d}  {freq:8.3f} Hz  {text}")
    if output is not None:
        ds.attrs["scenario"] = scenario_to_toml(sc)
        with atomic_path(output) as tmp:
            ds.to_netcdf(tmp, engine="h5netcdf")
        click.echo(f"wrote {output}")


@main.group()
def scenario() -> None:
    """Scenario files: print the default, check a file."""


@scenario.command("default")
@click.option(
    "--track",
    type=click.Choice(["slab", "ballasted"]),
    default="slab",
    show_default=True,
    help="slab: CRTS slab track, Chinese ballastless spectrum 2-200 m; ballasted: ballasted "
    "track, German low interference 2-120 m.",
)
def scenario_default(track: str) -> None:
    """Print the built-in default scenario (TOML), a starting point to edit."""
    from railbridge.params import default_scenario_text

    click.echo(default_scenario_text(track), nl=False)


def _stored_scenario(result: Path) -> Any:
    """The resolved scenario a result file stores (its ``scenario`` attribute)."""
    import tomllib

    from railbridge.params import scenario_from_dict
    from railbridge.results import read_result

    if not result.is_file():
        raise InputError(f"{result}: result file not found")
    try:
        ds = read_result(result)
    except (OSError, ValueError) as exc:
        raise InputError(f"{result}: not a railbridge result file ({exc})") from None
    text = ds.attrs.get("scenario")
    if not isinstance(text, str):
        raise InputError(f"{result}: no stored scenario (attribute 'scenario' missing)")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{result}: its stored scenario is not valid TOML ({exc})") from None
    # a resolved scenario names its schema and every table: an empty or cut attribute would
    # otherwise run the built-in default case without a word
    if "schema_version" not in data:
        shown = "empty" if not text.strip() else "without schema_version"
        raise InputError(
            f"{result}: its stored scenario is {shown}; allowed: the full resolved scenario "
            "that railbridge run stores"
        )
    return scenario_from_dict(data, source=f"{result} (stored scenario)")


@scenario.command("from")
@click.argument("result", type=click.Path(dir_okay=False, path_type=Path))
@guard
def scenario_from(result: Path) -> None:
    """Print the resolved scenario stored in RESULT (a result file re-runs its case)."""
    from railbridge.params import scenario_to_toml

    click.echo(scenario_to_toml(_stored_scenario(result)), nl=False)


@scenario.command("check")
@click.argument("path", type=click.Path(path_type=Path))
@_MAX_MEMORY
@guard
def scenario_check(path: Path, max_memory: float | None) -> None:
    """Validate PATH, run every check that needs no simulation, print the resolved scenario.

    The checks are those ``railbridge run`` makes before it builds anything: the schema, the
    vehicle of the train model, the layout, the time-step limits and the memory estimate.
    """
    from railbridge.params import load_scenario, scenario_to_toml

    sc = load_scenario(path)
    estimate = _preflight(sc, path, max_memory)
    click.echo(scenario_to_toml(sc), nl=False)
    click.echo(f"{path}: ok: {_describe_estimate(estimate)}", err=True)


class _BearingGroup(click.Group):
    """``railbridge bearing``: its studies' options come from their setup records, which
    import the studies; they are registered when the group is used, not at start-up."""

    _registered = False

    def _register(self) -> None:
        if not self._registered:
            type(self)._registered = True
            _register_loop()
            _register_impact()
            _register_compare()

    def list_commands(self, ctx: click.Context) -> list[str]:
        self._register()
        return super().list_commands(ctx)

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        self._register()
        return super().get_command(ctx, name)


@main.group(cls=_BearingGroup)
def bearing() -> None:
    """Bearing-model studies of the seed paper, §2-3."""


def _register_loop() -> None:
    from railbridge.bearing.studies.loop import LoopSetup

    @bearing.command("loop")
    @setup_options(LoopSetup)
    @_OUT_DIR
    @guard
    def bearing_loop(out_dir: Path, **given: Any) -> None:
        """Hysteresis loops of each law for damage rates 0-80 % (seed Figs 2 and 6)."""
        from railbridge.bearing.studies.loop import run_loops
        from railbridge.bearing.studies.report import loop_summary
        from railbridge.outputs import prepare_out_dir, write_csv
        from railbridge.plot.bearing import plot_force_vs_displacement, plot_loops

        setup = _build_setup(LoopSetup, given)
        prepare_out_dir(out_dir)  # before any work: a bad folder fails now
        ds = run_loops(setup)
        table = loop_summary(ds)
        _print_table(table)
        loops = ds[["displacement", "force"]].to_dataframe().reset_index()
        paths = [
            write_csv(table, out_dir / "bearing_loops_summary.csv"),
            write_csv(loops, out_dir / "bearing_loops.csv"),
            plot_loops(ds, out_dir),
            plot_force_vs_displacement(ds, out_dir),
        ]
        click.echo("wrote " + ", ".join(str(p) for p in paths))


def _register_impact() -> None:
    from railbridge.bearing.studies.impact import ImpactSetup

    @bearing.command("impact")
    @setup_options(ImpactSetup)
    @_OUT_DIR
    @guard
    def bearing_impact(out_dir: Path, **given: Any) -> None:
        """Impact on a mass on a damaged rubber bearing: frequency and decay (seed §2.3)."""
        from railbridge.bearing.studies.impact import run_impact
        from railbridge.bearing.studies.report import impact_summary
        from railbridge.outputs import prepare_out_dir, write_csv
        from railbridge.plot.bearing import plot_impact

        setup = _build_setup(ImpactSetup, given)
        prepare_out_dir(out_dir)  # before any work: a bad folder fails now
        ds = run_impact(setup)
        table = impact_summary(ds)
        click.echo(
            f"law = {setup.law.value}, K0 = {setup.intact_stiffness_N_per_m:.4g} N/m, "
            f"m = {setup.mass_kg:g} kg, loss factor at the {setup.reference.value} frequency"
        )
        _print_table(table)
        history = ds[["displacement", "velocity"]].to_dataframe().reset_index()
        paths = [
            write_csv(table, out_dir / "bearing_impact_summary.csv"),
            write_csv(history, out_dir / "bearing_impact_history.csv"),
            plot_impact(ds, out_dir),
        ]
        click.echo("wrote " + ", ".join(str(p) for p in paths))


def _register_compare() -> None:
    from railbridge.bearing.studies.compare import CompareSetup

    @bearing.command("compare")
    @setup_options(CompareSetup)
    @click.option(
        "--plot-damage-rate",
        type=float,
        default=None,
        help="Damage rate shown in the time-history and spectrum figures, one of "
        "--damage-rates.  [default: the middle one, 0.4]",
    )
    @_OUT_DIR
    @guard
    def bearing_compare(out_dir: Path, plot_damage_rate: float | None, **given: Any) -> None:
        """Beam on two bearings under F0 sin(wt): proposed vs linear law (seed §3, Figs 7-10)."""
        from railbridge.bearing.studies.compare import run_compare
        from railbridge.bearing.studies.report import compare_summary
        from railbridge.outputs import prepare_out_dir, write_csv
        from railbridge.plot.bearing import (
            computed_damage_rate,
            plot_compare_peaks,
            plot_compare_spectra,
            plot_compare_time,
        )

        setup = _build_setup(CompareSetup, given)
        prepare_out_dir(out_dir)  # before any work: a bad folder fails now
        rates = sorted(setup.damage_rates)
        try:  # refused before computing: a nearest-rate pick would draw another case
            plot_rate = computed_damage_rate(
                rates, rates[len(rates) // 2] if plot_damage_rate is None else plot_damage_rate
            )
        except ValueError as exc:
            message = str(exc).replace("damage_rate", "--plot-damage-rate", 1)
            raise InputError(f"{message} (--damage-rates)") from None
        ds = run_compare(setup)
        table = compare_summary(ds)
        _print_table(table)
        series = ["displacement_B", "acceleration_B", "force_A", "force_C"]
        history = ds[series].to_dataframe().reset_index()
        spectra = ds[[f"{s}_spectrum" for s in series]].to_dataframe().reset_index()
        paths = [
            write_csv(table, out_dir / "bearing_compare_peaks.csv"),
            write_csv(history, out_dir / "bearing_compare_time.csv"),
            write_csv(spectra, out_dir / "bearing_compare_spectra.csv"),
            plot_compare_time(ds, out_dir, plot_rate),
            plot_compare_spectra(ds, out_dir, plot_rate),
            plot_compare_peaks(ds, out_dir),
        ]
        click.echo("wrote " + ", ".join(str(p) for p in paths))


@main.group()
def vehicle() -> None:
    """Vehicles: the library, vehicle files, natural frequencies on rigid track."""


def _vehicle_object(ref: str) -> Any:
    """A library name or a vehicle file (a path) as its vehicle object; bad input → one line."""
    from railbridge.params.loading import _is_path
    from railbridge.params.vehicle_file import load_vehicle_file
    from railbridge.vehicle.catalog import resolve_vehicle
    from railbridge.vehicle.files import check_definition, vehicle_from_spec

    if _is_path(ref):
        if not Path(ref).is_file():
            raise InputError(f"{ref}: vehicle file not found")
        spec = load_vehicle_file(ref)
        check_definition(spec.model_dump(mode="json"), source=ref)
        return vehicle_from_spec(spec)
    try:
        return resolve_vehicle(ref)
    except ValueError as exc:
        raise InputError(f"vehicle {ref!r}: {exc}") from None


@vehicle.command("list")
def vehicle_list() -> None:
    """The library's vehicles: name, kind and description."""
    from railbridge.vehicle.catalog import LIBRARY_NAMES, resolve_vehicle

    for name, kind in LIBRARY_NAMES.items():
        obj = resolve_vehicle(name)
        text = getattr(obj, "description", "") or (
            f"{len(obj.axle_loads_N)} axles" if kind == "moving_force" else ""
        )
        click.echo(f"{name:32s} {kind:13s} {text}")


@vehicle.command("show")
@click.argument("name")
@guard
def vehicle_show(name: str) -> None:
    """Print library vehicle NAME as a vehicle file, commented with its sources.

    \b
    railbridge vehicle show seed_crh380b > my_car.toml   # edit, then in the scenario:
    [train] vehicle = "my_car.toml"
    """
    from railbridge.vehicle.catalog import vehicle_show_text

    try:
        click.echo(vehicle_show_text(name), nl=False)
    except ValueError as exc:
        raise InputError(f"vehicle {name!r}: {exc}") from None


@vehicle.command("modes")
@click.argument("vehicle_ref", metavar="[NAME|FILE]", required=False)
@click.option(
    "--vehicle",
    "name",
    default="seed_crh380b",
    show_default=True,
    help="Library vehicle name or vehicle file (the argument, if given, wins).",
)
@click.option(
    "--clamp",
    type=click.Choice(["wheelsets", "bogies_and_wheelsets"]),
    default="wheelsets",
    show_default=True,
    help="Bodies held fixed.",
)
@click.option(
    "--maxwell-as-spring",
    is_flag=True,
    help="Replace each Maxwell damper by its series spring (stiff limit).",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Also write the modes (frequencies, shapes) to this NetCDF file.",
)
@guard
def vehicle_modes_cmd(
    vehicle_ref: str | None, name: str, clamp: str, maxwell_as_spring: bool, output: Path | None
) -> None:
    """Natural frequencies and mode descriptions of one car on rigid track."""
    from railbridge.outputs import atomic_path, check_output_path
    from railbridge.vehicle import Vehicle, vehicle_modes

    ref = vehicle_ref or name
    if output is not None:
        check_output_path(output, inputs=[ref], what="modes")
    car = _vehicle_object(ref)
    if not isinstance(car, Vehicle):
        raise InputError(f"vehicle {ref!r} is not a full vehicle; allowed: kind = 'full'")
    ds = vehicle_modes(car, clamp=clamp, maxwell_as_spring=maxwell_as_spring)
    click.echo(
        f"{car.name}: {ds.attrs['clamp']} held, Maxwell elements {ds.attrs['maxwell_elements']}"
    )
    for mode, freq, text in zip(
        ds.mode.values, ds.frequency_Hz.values, ds.description.values, strict=True
    ):
        click.echo(f"{mode:3d}  {freq:8.3f} Hz  {text}")
    if output is not None:
        with atomic_path(output) as tmp:
            ds.to_netcdf(tmp, engine="h5netcdf")
        click.echo(f"wrote {output}")


if __name__ == "__main__":  # pragma: no cover
    main()
