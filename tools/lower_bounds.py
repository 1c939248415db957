"""Install the declared lower bounds of every dependency and run the suite against them.

    python3 tools/lower_bounds.py [PYTEST ARGS ...]

Reads ``pyproject.toml``: every ``name>=X`` of ``[project] dependencies`` and of the ``dev``
extra becomes ``name==X`` in a constraints file, installed with ``pip install -c`` into a
virtual environment made for this run alone (in a temporary folder, removed afterwards);
packages we do not declare resolve as a newcomer's would. Then ``python3 -m pytest -q`` runs
in it (extra arguments are passed on). Prints the constraints, the versions pip chose for
them, the install and test times and the suite's closing line; exits with pytest's status.

Not part of ``.ci/run`` (a second install and suite cost ≈ 10 min): run it when a bound in
``pyproject.toml`` changes, and report what it printed.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def lower_bounds(pyproject: dict) -> dict[str, str]:
    """``{name: minimum}`` of every requirement with a ``>=`` bound (extras stripped)."""
    project = pyproject["project"]
    requirements = list(project["dependencies"]) + list(project["optional-dependencies"]["dev"])
    bounds = {}
    for requirement in requirements:
        match = re.match(r"^\s*([A-Za-z0-9_.-]+)(\[[^\]]*\])?\s*([^;]*)", requirement)
        name, spec = match.group(1), match.group(3)
        low = re.search(r">=\s*([0-9][^,\s]*)", spec)
        if low is None:
            raise SystemExit(f"{requirement!r} has no >= lower bound: declare one")
        bounds[name.lower().replace("_", "-")] = low.group(1)
    return bounds


def _run(cmd: list[str], **kwargs) -> subprocess.CompletedProcess:
    print("$", " ".join(cmd), flush=True)
    return subprocess.run(cmd, check=False, **kwargs)


def main(pytest_args: list[str]) -> int:
    bounds = lower_bounds(tomllib.loads((ROOT / "pyproject.toml").read_text()))
    with tempfile.TemporaryDirectory(prefix="railbridge-lower-bounds-") as tmp:
        venv, constraints = Path(tmp) / "venv", Path(tmp) / "constraints.txt"
        constraints.write_text("".join(f"{name}=={low}\n" for name, low in bounds.items()))
        print(f"constraints ({constraints}):\n{constraints.read_text()}", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
        python = str(venv / "bin" / "python3")
        start = time.perf_counter()
        install = _run([python, "-m", "pip", "install", "-q", "-c", str(constraints),
                        "-e", f"{ROOT}[dev]"], cwd=ROOT)  # fmt: skip
        install_s = time.perf_counter() - start
        if install.returncode != 0:
            print(f"the lower bounds do not install together (pip exit {install.returncode})")
            return install.returncode
        frozen = subprocess.run([python, "-m", "pip", "list", "--format=freeze"],
                                capture_output=True, text=True, check=True).stdout  # fmt: skip
        chosen = dict(
            line.lower().replace("_", "-").split("==", 1)
            for line in frozen.splitlines()
            if "==" in line
        )
        print("installed:", ", ".join(f"{n}=={chosen.get(n, '?')}" for n in bounds), flush=True)
        print("beside them:", ", ".join(f"{n}=={chosen[n]}" for n in ("pandas", "llvmlite",
              "pydantic-core") if n in chosen), flush=True)  # fmt: skip
        start = time.perf_counter()
        tests = _run([python, "-m", "pytest", "-q", *pytest_args], cwd=ROOT)
        print(f"install {install_s:.0f} s, suite {time.perf_counter() - start:.0f} s, "
              f"pytest exit {tests.returncode}")  # fmt: skip
        return tests.returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
