"""The shape the code keeps (issue 10, DESIGN §4 and §7): layers, one home per choice, short
functions. These read the source; they do not run the model."""

from __future__ import annotations

import ast
from pathlib import Path

from railbridge.params.scenario import TrackModel, TrainModel

SRC = Path(__file__).resolve().parents[2] / "src" / "railbridge"

#: Layer of every top-level module or package of railbridge: a module may import from its
#: own package, from lower layers, and (layers 1-2) not from another package of its layer.
LAYERS = {
    # shared plumbing: version, error types, the CLI error handler, atomic output, scenarios,
    # the memory guard
    "__init__": 0,
    "errors": 0,
    "cost": 0,
    "cli_errors": 0,
    "kernel_cache": 0,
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


def _top(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _imports() -> list[tuple[str, str, str]]:
    """(file, importing top-level name, imported top-level name) for every railbridge import."""
    out = []
    for path in SRC.rglob("*.py"):
        rel = path.relative_to(SRC).with_suffix("")
        src = rel.parts[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            for name in names:
                if name.split(".")[0] == "railbridge" and _top(name) != src:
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
