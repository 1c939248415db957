"""Print the bad-input table of docs/reliability.md from the test matrix, as observed now.

Run: ``python docs/reliability/make_table.py`` and paste its output over the table; the test
``tests/unit/cli/test_reliability.py::test_reliability_doc_matches_the_matrix`` fails while
the document and the observed lines differ.
"""

from __future__ import annotations

import importlib.util
import sys
import tempfile
from pathlib import Path
from unittest import mock

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location(
    "reliability_matrix", ROOT / "tests" / "unit" / "cli" / "test_reliability.py"
)
matrix = importlib.util.module_from_spec(spec)
sys.modules[spec.name] = matrix
spec.loader.exec_module(matrix)

print("| id | item | input | exit | expected (in the one error line) | observed |")
print("|---|---|---|---|---|---|")
with mock.patch("railbridge.cost.physical_memory_bytes", lambda: 16 * 2**30):
    for row in matrix.MATRIX:
        with tempfile.TemporaryDirectory() as tmp:
            status, line, _, _ = matrix.run_row(row, Path(tmp))
            shown = matrix._shown(line, Path(tmp))
        print(f"| `{row.id}` | {row.item} | {row.what} | {status} | `{row.expect}` | `{shown}` |")
