"""The ``>>>`` examples in the public docstrings a script author meets first (DESIGN §7) run."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = (
    "railbridge.params.loading",
    "railbridge.vehicle.library",
    "railbridge.solver.run",
    "railbridge.indicators",
)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0, f"{name} has no examples"
    assert result.failed == 0
