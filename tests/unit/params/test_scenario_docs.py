"""docs/scenario.md documents every key the scenario schema accepts (issue 14 item 5)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def _generator():
    spec = importlib.util.spec_from_file_location(
        "scenario_tables", ROOT / "docs" / "scenario_tables.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_the_key_tables_of_docs_scenario_md_are_the_generated_ones():
    gen = _generator()
    doc = (ROOT / "docs" / "scenario.md").read_text("utf-8")
    assert gen.BEGIN in doc and gen.END in doc
    part = doc[doc.index(gen.BEGIN) : doc.index(gen.END) + len(gen.END)] + "\n"
    assert part == gen.tables(), "docs/scenario.md is stale: run python docs/scenario_tables.py"


def test_every_schema_key_has_a_row():
    """Independent of the generator: walk the schema and look for each key's row."""
    import typing

    from railbridge.params.scenario import Scenario

    doc = (ROOT / "docs" / "scenario.md").read_text("utf-8")

    def keys(model, prefix=""):
        for key, field in model.model_fields.items():
            flat = []
            for arg in typing.get_args(field.annotation) or (field.annotation,):
                flat += list(typing.get_args(arg)) or [arg]
            nested = [
                a for a in flat
                if isinstance(a, type) and hasattr(a, "model_fields") and "Spec" not in a.__name__
            ]  # fmt: skip
            yield prefix + key
            if key != "vehicle":
                for sub in nested:
                    yield from keys(sub, f"{prefix}{key}.")

    # a key is documented by its row, or (a table) by its section heading
    missing = [
        k
        for k in keys(Scenario)
        if f"| {k.rsplit('.', 1)[-1]} |" not in doc and f"### `{k}`" not in doc
    ]
    assert not missing, missing
