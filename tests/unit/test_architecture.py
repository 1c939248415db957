"""The shape the code keeps (issue 10, DESIGN §4 and §7): layers, one home per choice, short
functions. These read the source; they do not run the model."""

from __future__ import annotations

import ast
from pathlib import Path

from railbridge.params.scenario import TrackModel, TrainModel

SRC = Path(__file__).resolve().parents[2] / "src" / "railbridge"

#: Layer of every top-level module or package of railbridge: a module may import from its
#: own package, from lower layers, and (layers 1-2) not from another package of its layer.
#: A package's own ``cli.py`` is part of the command line's floor (``cli``), wherever it
#: sits: it fronts its package and may compose any layer below the command line.
LAYERS = {
    # shared plumbing: version, error types, the CLI error handler, atomic output, scenarios,
    # the memory guard
    "__init__": 0,
    "errors": 0,
    "cost": 0,
    "cluster": 0,  # the Dask client of studies, assessments and comparisons
    "fingerprint": 0,  # the computing source's hash, for every cache
    "cli_errors": 0,
    "kernel_cache": 0,
    "cli_options": 0,  # click option types and decorators shared by the command modules
    "outputs": 0,
    "params": 0,
    # kernels
    "fem": 1,
    "vehicle": 1,
    "contact": 1,
    "irregularity": 1,
    "indices": 1,
    "indicators": 1,
    # components
    "bearing": 2,
    "track": 2,
    "bridge": 2,
    # the coupling layer, results, the solver, then what uses runs
    "structure": 3,
    "results": 4,
    "modal": 4,  # the damped modal basis, observation rows, moving forces by modes
    "solver": 5,
    "plot": 6,
    "study": 7,
    "assess": 7,  # the design assessment: the fast modal path, sweeps, EN checks, report
    "identify": 7,  # bearing damage identification: modal forward model, OMA, posterior
    "cli": 8,
    "entry": 9,  # the console script: signal handlers, then the command line
}
#: Same-layer imports that are allowed: the indicator registry uses the gravity constant.
SAME_LAYER_ALLOWED = {("indicators", "indices")}
MAX_FUNCTION_LINES = 120
#: The feature packages: each stands on the layers below, none on another.
FEATURES = ("study", "assess", "identify")


def _top(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _floor(rel: Path) -> str:
    """The LAYERS key of a source file: its top-level package, or ``cli`` for a command
    module (a package's ``cli.py``)."""
    return "cli" if rel.name == "cli.py" else rel.with_suffix("").parts[0]


def _imports() -> list[tuple[str, str, str]]:
    """(file, importing floor, imported top-level name) for every railbridge import."""
    out = []
    for path in SRC.rglob("*.py"):
        rel = path.relative_to(SRC).with_suffix("")
        src = _floor(path.relative_to(SRC))
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            for name in names:
                if name.split(".")[0] == "railbridge" and _top(name) not in (src, rel.parts[0]):
                    out.append((str(rel), src, _top(name)))
    return out


def test_every_module_has_a_layer():
    found = {p.relative_to(SRC).with_suffix("").parts[0] for p in SRC.rglob("*.py")}
    assert found <= set(LAYERS), f"no layer for {sorted(found - set(LAYERS))}"


def test_no_module_imports_from_a_higher_layer():
    up = [(f, s, d) for f, s, d in _imports() if LAYERS[d] > LAYERS[s]]
    assert not up, f"imports up the layers: {up}"


def test_kernels_and_components_do_not_import_each_other():
    side = [
        (f, s, d)
        for f, s, d in _imports()
        if LAYERS[d] == LAYERS[s] and LAYERS[s] in (1, 2) and (s, d) not in SAME_LAYER_ALLOWED
    ]
    assert not side, f"imports between packages of one layer: {side}"


def test_no_function_is_longer_than_the_limit():
    long = []
    for path in SRC.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    long.append(f"{path.relative_to(SRC)}:{node.lineno} {node.name} ({n})")
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines: {long}"


def test_one_builder_per_track_type_and_one_entry_per_train_model():
    from railbridge.solver.trains import TRAIN_MODELS
    from railbridge.structure.build import TRACK_BUILDERS

    assert set(TRACK_BUILDERS) == set(TrackModel)
    assert set(TRAIN_MODELS) == set(TrainModel)


def test_one_law_object_per_bearing_law():
    from railbridge.bearing.law_objects import BEARING_LAWS
    from railbridge.params.scenario import BearingLaw

    assert set(BEARING_LAWS) == set(BearingLaw)


def test_no_feature_package_imports_another():
    """study, assess and identify stand on the layers below; only the command line (their
    cli.py modules included) composes them."""
    side = [(f, s, d) for f, s, d in _imports() if s in FEATURES and d in FEATURES]
    assert not side, f"feature packages importing each other: {side}"


def _documented_layers() -> dict[str, int]:
    """The layer table of docs/architecture.md: module -> layer."""
    doc = (SRC.parents[1] / "docs" / "architecture.md").read_text(encoding="utf-8")
    section = doc.split("## Layers", 1)[1].split("\n## ", 1)[0]
    out = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not cells[0][:1].isdigit():
            continue
        layer = int(cells[0].split()[0])
        for name in cells[1].split(","):
            out[name.strip().strip("`")] = layer
    return out


def test_the_documented_layer_table_is_the_tested_one():
    assert _documented_layers() == LAYERS


def _is_command_module(rel: Path) -> bool:
    """The command line's modules import their packages on first use (start-up time)."""
    return rel.name in ("cli.py", "entry.py")


def test_no_import_inside_a_function_but_a_commented_lazy_one():
    """An import inside a function hides a cycle unless it defers a heavy library: outside
    the command modules it must say so on its line (``# lazy: ...``)."""
    hidden = []
    for path in SRC.rglob("*.py"):
        rel = path.relative_to(SRC)
        if _is_command_module(rel):
            continue
        text = path.read_text(encoding="utf-8")
        lines = text.splitlines()
        for fn in ast.walk(ast.parse(text)):
            if not isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            for node in ast.walk(fn):
                if isinstance(node, ast.ImportFrom) and (node.module or "").startswith(
                    "railbridge"
                ):
                    if "# lazy:" not in lines[node.lineno - 1]:
                        hidden.append(f"{rel}:{node.lineno} {node.module}")
    assert not hidden, f"imports inside functions without a '# lazy:' reason: {hidden}"


def test_every_file_under_examples_is_named_by_a_test_that_runs_it():
    """Each file under examples/ is named in a test file that runs it: not this one, and not
    tests/unit/test_examples.py, whose lists (every example, for ``scenario check``) would
    make the check unable to fail."""
    root = SRC.parents[1]
    skip = {Path(__file__).resolve(), (root / "tests" / "unit" / "test_examples.py").resolve()}
    texts = [
        p.read_text("utf-8") for p in (root / "tests").rglob("*.py") if p.resolve() not in skip
    ]
    files = [p for p in sorted((root / "examples").rglob("*")) if p.is_file()]
    assert files
    unnamed = [p.name for p in files if not any(p.name in t for t in texts)]
    assert not unnamed, f"no test runs these examples: {unnamed}"


def test_every_track_builder_answers_the_checks_before_a_build():
    """Preflight asks the builder class; a new track type must answer every question."""
    from railbridge.structure.build import TRACK_BUILDERS

    asked = ("check", "estimate_dofs", "load_line", "wheel_start_m")
    for model, builder in TRACK_BUILDERS.items():
        missing = [name for name in (*asked, "BALLASTED") if not hasattr(builder, name)]
        assert not missing, f"{model.value}: {builder.__name__} lacks {missing}"
        assert isinstance(builder.BALLASTED, bool)
