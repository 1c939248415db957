"""How fast the command line answers before any work (issue 25 item 13).

    python3 benchmarks/cli_startup.py [--repeat N]

Times, as whole processes (``python3 -m railbridge.cli ...``), the top-level help, a bad
scenario refused by ``run`` and by ``scenario check`` (an unknown key), ``scenario check``
of the default case (the preflight imports the solver's tables), and ``vehicle list``.
Prints the median and the range of each over N runs (default 5) and the machine's load
average, so that a figure is read with the load it was measured under.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _time(args: list[str], cwd: Path) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "railbridge.cli", *args], cwd=cwd,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)  # fmt: skip
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    n = parser.parse_args().repeat
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "bad.toml").write_text("schema_version = 1\n[train]\nsped_km_per_h = 3\n")
        (folder / "ok.toml").write_text("schema_version = 1\n")
        cases = {
            "railbridge --help": ["--help"],
            "run bad.toml (unknown key, refused)": ["run", "bad.toml", "-o", "r.nc"],
            "scenario check bad.toml (refused)": ["scenario", "check", "bad.toml"],
            "scenario check ok.toml (preflight)": ["scenario", "check", "ok.toml"],
            "vehicle list": ["vehicle", "list"],
        }
        _time(["--help"], folder)  # a warm-up: the file cache, .pyc files
        print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        print(f"{'command':40s} {'median s':>9s} {'min':>6s} {'max':>6s}  ({n} runs)")
        for label, args in cases.items():
            runs = [_time(args, folder) for _ in range(n)]
            print(f"{label:40s} {statistics.median(runs):9.3f} {min(runs):6.3f} {max(runs):6.3f}")
        print(f"load average after:  {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
