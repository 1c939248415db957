"""One intact modal basis and hypothesis table of the default bridge for the identification
tests (≈ 15 s to build; the pair table ≈ 40 s more)."""

from __future__ import annotations

import pytest

from railbridge.identify.forward import modal_basis
from railbridge.identify.table import modal_table
from railbridge.params.loading import default_scenario


@pytest.fixture(scope="session")
def basis():
    return modal_basis(default_scenario())


@pytest.fixture(scope="session")
def table(basis):
    return modal_table(basis)


@pytest.fixture(scope="session")
def pairs(table):
    """Every pair of cases on the coarse grid (≈ 40 s)."""
    from railbridge.identify.pairs import pair_table

    return pair_table(table)
