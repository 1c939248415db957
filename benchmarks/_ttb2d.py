"""Run the peer tool TTB-2D (Cantero 2022, SoftwareX 20, 101253) on its default case, headless.

TTB-2D is GPL code: it is never part of this repository. Point the environment variable
``TTB2D_DIR`` at a copy of it (github.com/DanielCanteroNTNU/TTB-2D) and have GNU Octave on the
PATH (``apt-get install -y octave``); without either, :func:`run_ttb2d` says so and returns
None. The case is TTB-2D's shipped default (``A01``–``A04`` as they come) with a smooth
profile (``Calc.Profile.Type = 0``) and no plots; ``moving_force`` switches its vehicle–bridge
interaction off (``Calc.Options.VBI = 0``). The wall time is the whole Octave process, as a
user sees it; the answer is the largest mid-span deflection.

GNU Octave, unlike MATLAB, refuses to join a 1×2 and a 0×2 array, which TTB-2D's
``B55_ModelBC.m`` does for the rail's empty list of fixed DOFs. The run therefore uses a copy
of the folder in a temporary directory with that one line made to join a row
(:data:`_OCTAVE_FIX`); the user's copy is not touched. TTB-2D also rounds to N digits by
MATLAB's ``round(x, N)`` and lists a structure's fields by MATLAB's ``fields``, which Octave 7
lacks: a two-argument ``round`` and a ``fields`` (:data:`_SHIMS`) are put on the path.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

#: our own driver: TTB-2D's four input scripts, then our changes, then its calculation
_DRIVER = """\
A01_Train; A02_Track; A03_Bridge; A04_Options;
Calc.Profile.Type = 0;
if isfield(Calc, 'Plot'), Calc = rmfield(Calc, 'Plot'); end
{vbi}
B00_Calculations;
mid = Sol.Beam.U.sections_t(1, :);
printf('TTB2D_MIDSPAN_MIN_M %.10e\\n', min(mid));
"""


#: (file, what it says, what the temporary copy says instead)
_OCTAVE_FIX = (
    "B55_ModelBC.m",
    "Model.Mesh.DOF.rail(Track.Rail.BC.DOF_fixed)]",
    "reshape(Model.Mesh.DOF.rail(Track.Rail.BC.DOF_fixed), 1, [])]",
)


#: MATLAB functions Octave 7 lacks, as files on the driver's path (round shadows the built-in)
_SHIMS = {
    "round.m": """\
function y = round(x, n)
  if nargin < 2
    y = builtin('round', x);
  else
    y = builtin('round', x * 10^n) / 10^n;
  end
end
""",
    "fields.m": "function f = fields(s)\n  f = fieldnames(s);\nend\n",
}


def ttb2d_folder() -> Path | None:
    """The TTB-2D copy named by ``TTB2D_DIR``, or None (with the reason printed)."""
    folder = os.environ.get("TTB2D_DIR")
    if not folder:
        print("TTB-2D: not run (set TTB2D_DIR to a copy of TTB-2D to run it side by side)")
        return None
    if not (Path(folder) / "B00_Calculations.m").is_file():
        print(f"TTB-2D: not run ({folder} holds no B00_Calculations.m)")
        return None
    if _octave() is None:
        print("TTB-2D: not run (GNU Octave is not on the PATH: apt-get install -y octave)")
        return None
    return Path(folder)


def _octave() -> str | None:
    return shutil.which("octave-cli") or shutil.which("octave")


def run_ttb2d(folder: Path, *, moving_force: bool = False) -> tuple[float, float]:
    """Run TTB-2D once in ``folder``: (wall time in s, largest mid-span deflection in m)."""
    vbi = "Calc.Options.VBI = 0;" if moving_force else ""
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / "ttb2d"
        shutil.copytree(folder, copy, ignore=shutil.ignore_patterns(".git", "*.pdf"))
        name, old, new = _OCTAVE_FIX
        text = (copy / name).read_text()
        if old in text:
            (copy / name).write_text(text.replace(old, new))
        folder = copy
        shims = Path(tmp) / "shims"
        shims.mkdir()
        for shim, text in _SHIMS.items():
            (shims / shim).write_text(text)
        driver = Path(tmp) / "railbridge_ttb2d_driver.m"
        driver.write_text(_DRIVER.format(vbi=vbi))
        t0 = time.perf_counter()
        out = subprocess.run(
            [_octave(), "--no-gui", "--quiet", "--no-window-system", "--eval",
             f"addpath('{folder}'); addpath('{shims}'); cd('{folder}'); run('{driver}');"],
            capture_output=True, text=True, check=False,
        )  # fmt: skip
        wall = time.perf_counter() - t0
    found = re.search(r"TTB2D_MIDSPAN_MIN_M (\S+)", out.stdout)
    if out.returncode != 0 or found is None:
        raise RuntimeError(f"TTB-2D failed ({out.returncode}): {out.stderr[-2000:]}")
    return wall, abs(float(found.group(1)))
