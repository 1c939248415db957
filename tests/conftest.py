"""How the suite runs on several workers (pytest-xdist, on by default through ``addopts``).

Three rules keep ``python3 -m pytest -q`` fast on a 2-core machine without changing any test:

- one BLAS thread per process: OpenBLAS' worker threads spin while they wait, so two pytest
  workers (and the Dask workers and subprocesses they start) with two BLAS threads each
  oversubscribe the cores; the suite's arrays are too small to gain from BLAS threads anyway;
- tests that share a costly module- or session-scoped fixture run on one worker
  (``xdist_group``, honoured by ``--dist loadgroup``), so that the fixture is built once,
  not once per worker;
- tests marked ``slow`` start first, so that no long run is left alone at the end.
"""

from __future__ import annotations

import os

# Before NumPy is imported anywhere in this process; subprocesses inherit it. A value the
# user has set is kept.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest  # noqa: E402

#: Session fixtures worth building once per run; the tests that use any of them form one
#: group. Module-scoped fixtures of the test files are grouped by their module.
_SHARED_SESSION_FIXTURES = {
    "basis": "identify-basis",
    "table": "identify-basis",
    "pairs": "identify-basis",
    "tiny_result": "study-tiny-result",
}


def _group(item: pytest.Item) -> str | None:
    """The xdist group of ``item``: its costly shared fixture's, or None."""
    info = getattr(item, "_fixtureinfo", None)
    if info is None:
        return None
    for name in info.names_closure:
        if name in _SHARED_SESSION_FIXTURES:
            return _SHARED_SESSION_FIXTURES[name]
    for name in info.names_closure:
        for fixturedef in info.name2fixturedefs.get(name, ()):
            # the test files' own module fixtures (pytest's built-ins live outside tests/)
            if fixturedef.scope == "module" and str(fixturedef.baseid).startswith("tests/"):
                return item.module.__name__
    return None


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        group = _group(item)
        if group is not None:
            item.add_marker(pytest.mark.xdist_group(group))
    # stable: within the slow and the other tests, the collection order is kept
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)
